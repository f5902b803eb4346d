/* pool: forked simulations of maze2 plans. Results come back in input order
 * and are identical with 1 and 2 jobs; injected faults (crash, hang, abort,
 * garbage and truncated logs, NaN pose, kill, non-zero exit) become failed
 * evaluations of the right kind when they repeat on the retry, and are
 * retried away when they do not, while the other candidates still score; the
 * workers live from their first batch to mgPool_free, which leaves no child
 * unreaped and no scratch file. */
#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/pool.h"
#include "microga/rng.h"

#define NPLANS 10

static int entries(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

static void noChildren(void) {
  int status;
  errno = 0;
  ENSURE(waitpid(-1, &status, WNOHANG) == -1 && errno == ECHILD);
}

int main(void) {
  mgWorld *world = loadBundledWorld("maze2.world");
  mgError err = {0};
  mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m, 3.0,
                                   world->robot.bounding_radius_m);
  /* random chromosomes, and a plan that does nothing (ends at the start) */
  mgCodec codec = mgCodec_default();
  static mgPlan plans[NPLANS];
  mgRng rng;
  mgRng_seed(&rng, 31);
  for (int i = 0; i < NPLANS; i++) {
    mgChromosome c;
    c.nbits = mgCodec_bits(&codec);
    for (int k = 0; k < c.nbits; k++) c.bit[k] = (uint8_t)(mgRng_next(&rng) >> 63);
    mgCodec_decode(&codec, &c, &plans[i]);
  }
  mgError perr = {0};
  ENSURE(mgPlan_parse("turn 0; advance 0", "still", &plans[0], &perr) == 0);

  static mgEvaluation one[NPLANS], two[NPLANS], bad[NPLANS];
  mgPoolDef def = mgPool_defaultDef();
  mgPool *pool;
  def.jobs = 1;
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
  ENSURE(mgPool_evaluate(pool, plans, NPLANS, one, &err) == 0);
  ENSURE(mgPool_stats(pool)->simulations == NPLANS && mgPool_stats(pool)->failed_total == 0);
  ENSURE(entries(mgPool_scratchDir(pool)) == 0);
  char scratch[4096];
  snprintf(scratch, sizeof scratch, "%s", mgPool_scratchDir(pool));
  mgPool_free(pool);
  struct stat st;
  ENSURE(stat(scratch, &st) != 0); /* scratch directory removed */
  noChildren();
  for (int i = 0; i < NPLANS; i++) {
    ENSURE(one[i].failure == MG_EVAL_OK);
    ENSURE(one[i].fitness >= 0 && one[i].fitness < 10.0);
  }
  /* the empty plan stays at the start (0, 0): 2 m from the goal (2, 0) */
  ENSURE_NEAR(one[0].distance_m, 2.0, 0.01);
  ENSURE(!one[0].collided);

  /* two jobs: the same bytes, in input order */
  def.jobs = 2;
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
  ENSURE(mgPool_jobs(pool) == 2);
  ENSURE(mgPool_evaluate(pool, plans, NPLANS, two, &err) == 0);
  for (int i = 0; i < NPLANS; i++) ENSURE(memcmp(&one[i], &two[i], sizeof one[i]) == 0);
  /* the workers live for the pool's life: still running between batches,
   * and the next batch is fed to the same two, with the same results */
  int status;
  ENSURE(waitpid(-1, &status, WNOHANG) == 0);
  ENSURE(mgPool_stats(pool)->workers_forked == 2);
  ENSURE(mgPool_evaluate(pool, plans, NPLANS, two, &err) == 0);
  ENSURE(mgPool_evaluate(pool, plans, 1, two, &err) == 0);
  ENSURE(mgPool_stats(pool)->workers_forked == 2 && mgPool_stats(pool)->simulations == 2 * NPLANS + 1);
  for (int i = 0; i < NPLANS; i++) ENSURE(memcmp(&one[i], &two[i], sizeof one[i]) == 0);
  mgPool_free(pool);
  noChildren();

  /* faults: simulation N is the Nth launched, a batch's plans in input
   * order, then its retries (11..18 here) in input order; each fault repeats
   * on the retry, so the failure is the result */
  def.faults = "crash:2,hang:3,abort:4,garbage:5,truncate:6,nan:7,kill:8,exit:9,"
               "crash:11,hang:12,abort:13,garbage:14,truncate:15,nan:16,kill:17,exit:18,limit:1";
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
  ENSURE(mgPool_evaluate(pool, plans, NPLANS, bad, &err) == 0);
  const mgEvalFailure want[NPLANS] = {MG_EVAL_OK,  MG_EVAL_CRASH, MG_EVAL_TIMEOUT, MG_EVAL_CRASH,
                                      MG_EVAL_LOG, MG_EVAL_LOG,   MG_EVAL_NAN,     MG_EVAL_CRASH,
                                      MG_EVAL_EXIT, MG_EVAL_OK};
  for (int i = 0; i < NPLANS; i++) {
    ENSURE(bad[i].failure == want[i]);
    if (want[i] == MG_EVAL_OK)
      ENSURE(memcmp(&bad[i], &one[i], sizeof bad[i]) == 0);
    else
      ENSURE(bad[i].fitness == MG_FITNESS_FAILED);
  }
  const mgPoolStats *s = mgPool_stats(pool);
  ENSURE(s->simulations == NPLANS + 8 && s->failed_total == 8 && s->retried == 8);
  ENSURE(s->failed[MG_EVAL_CRASH] == 3 && s->failed[MG_EVAL_TIMEOUT] == 1 &&
         s->failed[MG_EVAL_LOG] == 2 && s->failed[MG_EVAL_NAN] == 1 &&
         s->failed[MG_EVAL_EXIT] == 1);
  ENSURE(entries(mgPool_scratchDir(pool)) == 0);
  noChildren();
  /* the counter goes on across batches: no fault is numbered 19..28 */
  ENSURE(mgPool_evaluate(pool, plans, NPLANS, bad, &err) == 0);
  for (int i = 0; i < NPLANS; i++) ENSURE(memcmp(&bad[i], &one[i], sizeof bad[i]) == 0);
  ENSURE(s->simulations == 2 * NPLANS + 8 && s->retried == 8);
  mgPool_free(pool);
  noChildren();

  /* a transient failure (no fault on the retry) is not the result: the
   * candidates score as without faults; only the retries are counted */
  def.faults = "crash:2,hang:3,kill:10,limit:1";
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
  ENSURE(mgPool_evaluate(pool, plans, NPLANS, bad, &err) == 0);
  for (int i = 0; i < NPLANS; i++) ENSURE(memcmp(&bad[i], &one[i], sizeof bad[i]) == 0);
  s = mgPool_stats(pool);
  ENSURE(s->simulations == NPLANS + 3 && s->retried == 3 && s->failed_total == 0);
  ENSURE(entries(mgPool_scratchDir(pool)) == 0);
  mgPool_free(pool);
  noChildren();

  /* two pools alive at once: the second one's worker holds a copy of the
   * first one's socket, yet freeing the first ends its worker at once */
  alarm(60); /* a hang fails the test */
  mgPool *other;
  def.jobs = 1;
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
  ENSURE(mgPool_evaluate(pool, plans, 1, bad, &err) == 0);
  ENSURE(mgPool_create(world, &fit, &def, &other, &err) == 0);
  ENSURE(mgPool_evaluate(other, plans, 1, bad, &err) == 0);
  mgPool_free(pool);
  ENSURE(mgPool_evaluate(other, plans, 2, bad, &err) == 0);
  for (int i = 0; i < 2; i++) ENSURE(memcmp(&bad[i], &one[i], sizeof bad[i]) == 0);
  mgPool_free(other);
  noChildren();
  alarm(0);

  /* a batch of MG_POOL_ALL_FAILED_MIN plans that all fail the same way,
   * retries included, is the machine's failure: an error, every worker
   * reaped; one plan fewer, or all_failed_min 0 (eval), is a result */
  {
    static char spec[512];
    int at = 0;
    for (int s = 1; s <= 2 * MG_POOL_ALL_FAILED_MIN; s++)
      at += snprintf(spec + at, sizeof spec - (size_t)at, "%sexit:%d", s > 1 ? "," : "", s);
    for (int k = 0; k < 3; k++) {
      mgPoolDef fd = mgPool_defaultDef();
      fd.jobs = 2;
      fd.faults = spec;
      if (k == 2) fd.all_failed_min = 0;
      int n = k == 1 ? MG_POOL_ALL_FAILED_MIN - 1 : MG_POOL_ALL_FAILED_MIN;
      ENSURE(mgPool_create(world, &fit, &fd, &pool, &err) == 0);
      int rc = mgPool_evaluate(pool, plans, n, bad, &err);
      if (k == 0) {
        ENSURE(rc == -1 && err.status == MG_EXIT_RUNTIME && strstr(err.msg, "(exit)"));
        noChildren();
      } else {
        ENSURE(rc == 0);
        for (int i = 0; i < n; i++) ENSURE(bad[i].failure == MG_EVAL_EXIT);
      }
      mgPool_free(pool);
    }
    noChildren();
  }

  /* a malformed fault spec is refused */
  def.faults = "explode:1";
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == -1 && err.status == MG_EXIT_USAGE);
  def.faults = NULL;
  /* an unusable scratch parent is an error, not a crash */
  def.scratch_parent = "/nonexistent/dir";
  ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == -1 && err.status == MG_EXIT_RUNTIME);
  /* the default limit grows with the plan and is generous */
  ENSURE(mgPool_timeLimit(&plans[0]) >= 10.0 && mgPool_timeLimit(&plans[1]) > mgPool_timeLimit(&plans[0]));
  mgWorld_free(world);
  return 0;
}
