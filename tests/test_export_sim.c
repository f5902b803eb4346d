/* The text export is the plan itself: the plan decoded from a chromosome
 * and the same plan written by the text export and read back with
 * mgPlan_read drive the simulated robot to a bit-identical final pose. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/export.h"
#include "microga/sim.h"
#include "microga/world.h"

int main(void) {
  mgWorld *world = loadBundledWorld("maze2.world");
  const char *srcdir = getenv("MICROGA_SOURCE_DIR");
  mgError err = {0};
  char bitsPath[4096];
  snprintf(bitsPath, sizeof bitsPath, "%s/tests/data/export/sample.chromosome", srcdir);
  mgChromosome c;
  ENSURE(mgChromosome_read(bitsPath, &c, &err) == 0);
  mgCodec codec = mgCodec_default();
  ENSURE(c.nbits == mgCodec_bits(&codec));
  static mgPlan decoded, back;
  mgCodec_decode(&codec, &c, &decoded);

  const char *out = "test_export_sim.plan";
  ENSURE(mgExport_writeFile(MG_EXPORT_TEXT, &decoded, NULL, NULL, out, &err) == 0);
  ENSURE(mgPlan_read(out, &back, &err) == 0);
  unlink(out);

  mgSimDef def = mgSim_defaultDef();
  mgSimResult a, b;
  if (mgSim_run(world, &decoded, &def, NULL, &a, &err) != 0 ||
      mgSim_run(world, &back, &def, NULL, &b, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    ENSURE(0);
  }
  fprintf(stderr, "final pose %.6f %.6f yaw %.6f rad, collided %d, %.3f s\n", a.final_pos[0],
          a.final_pos[1], a.final_rpy[2], a.collided, a.sim_seconds);
  ENSURE(memcmp(a.final_pos, b.final_pos, sizeof a.final_pos) == 0);
  ENSURE(memcmp(a.final_rpy, b.final_rpy, sizeof a.final_rpy) == 0);
  ENSURE(a.collided == b.collided && a.sim_seconds == b.sim_seconds);
  /* a real trajectory, not two robots that never moved */
  ENSURE(fabs(a.final_pos[0]) + fabs(a.final_pos[1]) > 0.01);
  mgWorld_free(world);
  return 0;
}
