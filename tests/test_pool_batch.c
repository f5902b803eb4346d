/* pool: a batch smaller than the pool's jobs. A batch of one plan on 8
 * jobs, 100 times: every evaluation succeeds on the first try and equals
 * the single-job result, so no worker closed a descriptor it was not given
 * (small enough to run under valgrind memcheck). */
#include <errno.h>
#include <string.h>
#include <sys/wait.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/pool.h"

int main(void) {
  mgWorld *world = loadBundledWorld("maze2.world");
  mgError err = {0};
  mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m, 3.0,
                                   world->robot.bounding_radius_m);
  static mgPlan plan;
  ENSURE(mgPlan_parse("turn 30; advance 20", "short", &plan, &err) == 0);
  mgPoolDef def = mgPool_defaultDef();
  mgPool *pool;
  mgEvaluation ref, ev;
  def.jobs = 1;
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
  ENSURE(mgPool_evaluate(pool, &plan, 1, &ref, &err) == 0);
  ENSURE(ref.failure == MG_EVAL_OK);
  mgPool_free(pool);
  def.jobs = 8;
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
  for (int k = 0; k < 100; k++) {
    ENSURE(mgPool_evaluate(pool, &plan, 1, &ev, &err) == 0);
    ENSURE(ev.failure == MG_EVAL_OK && memcmp(&ev, &ref, sizeof ev) == 0);
  }
  const mgPoolStats *s = mgPool_stats(pool);
  ENSURE(s->simulations == 100 && s->retried == 0 && s->failed_total == 0);
  mgPool_free(pool);
  int status;
  errno = 0;
  ENSURE(waitpid(-1, &status, WNOHANG) == -1 && errno == ECHILD);
  mgWorld_free(world);
  return 0;
}
