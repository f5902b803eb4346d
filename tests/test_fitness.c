/* fitness: the paper's distance, the collision rule (distance at first
 * contact + 3 bounding radii), the goal test, and failed evaluations. */
#include <math.h>
#include <string.h>

#include "ensure.h"
#include "microga/fitness.h"
#include "microga/ga.h"

int main(void) {
  const double goal[2] = {2.0, 0.0};
  /* the paper's penalty, one constant, the runs' default */
  ENSURE(MG_FITNESS_COLLISION_PENALTY_RADII == 3.0);
  ENSURE(mgGa_defaultDef().collision_penalty_radii == MG_FITNESS_COLLISION_PENALTY_RADII);
  mgFitnessDef def = mgFitness_def(goal, 0.2, MG_FITNESS_COLLISION_PENALTY_RADII, 0.1);
  ENSURE_NEAR(def.penalty_m, 0.3, 1e-15);
  mgSimResult r;
  mgEvaluation ev;

  /* free run ending at (1.7, 0.4, z 0.05): planar distance 0.5, height ignored */
  memset(&r, 0, sizeof r);
  r.final_pos[0] = 1.7;
  r.final_pos[1] = 0.4;
  r.final_pos[2] = 0.05;
  r.sim_seconds = 4.0;
  mgFitness_score(&def, &r, &ev);
  ENSURE(ev.failure == MG_EVAL_OK && !ev.collided && !ev.reached);
  ENSURE_NEAR(ev.fitness, 0.5, 1e-12);
  ENSURE(ev.fitness == ev.distance_m);
  ENSURE(ev.sim.sim_seconds == 4.0);

  /* inside the tolerance: reached */
  r.final_pos[0] = 1.9;
  r.final_pos[1] = 0.1;
  mgFitness_score(&def, &r, &ev);
  ENSURE(ev.reached && ev.fitness <= 0.2);

  /* contact at (0.45, 0): the contact distance plus the penalty, whatever
   * the final position; a collided plan never counts as reaching the goal */
  r.collided = 1;
  r.contact_pos[0] = 0.45;
  mgFitness_score(&def, &r, &ev);
  ENSURE(ev.collided && !ev.reached);
  ENSURE_NEAR(ev.fitness, 1.55 + 0.3, 1e-12);
  ENSURE_NEAR(ev.distance_m, hypot(0.1, 0.1), 1e-12);

  /* a NaN anywhere the fitness reads makes a failed evaluation */
  r.contact_pos[1] = NAN;
  mgFitness_score(&def, &r, &ev);
  ENSURE(ev.failure == MG_EVAL_NAN && ev.fitness == MG_FITNESS_FAILED);
  r.collided = 0; /* the contact position no longer matters */
  mgFitness_score(&def, &r, &ev);
  ENSURE(ev.failure == MG_EVAL_OK);
  r.final_rpy[2] = INFINITY;
  mgFitness_score(&def, &r, &ev);
  ENSURE(ev.failure == MG_EVAL_NAN);

  mgFitness_failed(MG_EVAL_TIMEOUT, &ev);
  ENSURE(ev.failure == MG_EVAL_TIMEOUT && ev.fitness == MG_FITNESS_FAILED && !ev.reached);
  ENSURE(strcmp(mgEvalFailure_name(MG_EVAL_TIMEOUT), "timeout") == 0);
  ENSURE(strcmp(mgEvalFailure_name(MG_EVAL_LOG), "log") == 0);
  return 0;
}
