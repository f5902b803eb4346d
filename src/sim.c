/* placeholder until the ODE simulation lands */
#include "microga/sim.h"

mgSimDef mgSim_defaultDef(void) {
  mgSimDef d = {0.0, 0, 10};
  return d;
}

int mgSim_run(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
              mgStatelogWriter *log, mgSimResult *res, mgError *err) {
  (void)world; (void)plan; (void)def; (void)log; (void)res;
  return mgError_set(err, MG_EXIT_RUNTIME, "simulation is not implemented yet");
}
