/* The spread model, its perturbed executions and the success rate of
 * constructed plans on obstacle1. */
#include <math.h>
#include <string.h>

#include "ensure.h"
#include "microga/robust.h"
#include "world_fixture.h"

static void testModel(void) {
  mgSpread s = mgSpread_default();
  ENSURE(mgSpread_valid(&s));
  mgCommand t360 = {MG_CMD_TURN, -360}, t5 = {MG_CMD_TURN, 5}, a100 = {MG_CMD_ADVANCE, 100};
  ENSURE_NEAR(mgSpread_halfWidth(&s, &t360), 6.32, 1e-12); /* Table 2: 354..366 */
  ENSURE_NEAR(mgSpread_halfWidth(&s, &t5), 2.06, 1e-12);   /* Table 2: 3..8 */
  ENSURE_NEAR(mgSpread_halfWidth(&s, &a100), 7.0, 1e-12);  /* Table 3: 94..107 */
  mgSpread bad = s;
  bad.advance_rel = -0.1;
  ENSURE(!mgSpread_valid(&bad));
  bad = s;
  bad.turn_abs_deg = NAN;
  ENSURE(!mgSpread_valid(&bad));
}

static void testPerturb(void) {
  mgSpread s = mgSpread_default();
  mgPlan p = {0};
  p.n = 3;
  p.cmd[0] = (mgCommand){MG_CMD_TURN, 90};
  p.cmd[1] = (mgCommand){MG_CMD_ADVANCE, 50};
  p.cmd[2] = (mgCommand){MG_CMD_ADVANCE, 0};
  uint64_t opt = mgSpread_stream(7, MG_SPREAD_STREAM_OPTIMISE);
  uint64_t val = mgSpread_stream(7, MG_SPREAD_STREAM_VALIDATE);
  ENSURE(opt != val && opt != mgSpread_stream(8, MG_SPREAD_STREAM_OPTIMISE));
  /* a pure function of (stream, sample, command) */
  mgPlan a, b;
  mgSpread_perturb(&s, &p, opt, 3, &a);
  mgSpread_perturb(&s, &p, opt, 3, &b);
  ENSURE(memcmp(&a.cmd, &b.cmd, sizeof a.cmd[0] * 3) == 0);
  mgSpread_perturb(&s, &p, opt, 4, &b);
  ENSURE(a.cmd[0].value != b.cmd[0].value);
  ENSURE(a.cmd[2].value == 0); /* a skipped move stays skipped */
  /* uniform within the half-width: extremes near it, mean near 0 */
  double lo = 1e9, hi = -1e9, sum = 0;
  const long n = 20000;
  for (long k = 0; k < n; k++) {
    mgSpread_perturb(&s, &p, val, k, &a);
    double e = a.cmd[0].value - 90;
    ENSURE(fabs(e) <= 3.08 + 1e-12);
    lo = fmin(lo, e);
    hi = fmax(hi, e);
    sum += e;
    ENSURE(fabs(a.cmd[1].value - 50) <= 4.5 + 1e-12);
  }
  ENSURE(lo < -3.05 && hi > 3.05);
  ENSURE(fabs(sum / n) < 0.05);
}

static void testWilson(void) {
  double lo, hi;
  mgSpread_wilson(0, 10, &lo, &hi);
  ENSURE_NEAR(lo, 0, 1e-12);
  ENSURE_NEAR(hi, 0.27753, 1e-5);
  mgSpread_wilson(50, 100, &lo, &hi);
  ENSURE_NEAR(lo, 0.40383, 1e-5);
  ENSURE_NEAR(hi, 0.59617, 1e-5);
  mgSpread_wilson(200, 200, &lo, &hi);
  ENSURE_NEAR(lo, 0.98116, 1e-5);
  ENSURE_NEAR(hi, 1, 1e-12);
}

/* around obstacle1's wall end (x 0.5, y up to 0.375) by way of (0.5, y_pass) */
static void aroundTheEnd(double y_pass, mgPlan *p) {
  double h1 = atan2(y_pass, 0.5), d1 = hypot(0.5, y_pass);
  double h2 = atan2(-y_pass, 1.5), d2 = hypot(1.5, y_pass);
  p->n = 4;
  p->cmd[0] = (mgCommand){MG_CMD_TURN, h1 * MG_DEG_PER_RAD};
  p->cmd[1] = (mgCommand){MG_CMD_ADVANCE, d1 * 100};
  p->cmd[2] = (mgCommand){MG_CMD_TURN, (h2 - h1) * MG_DEG_PER_RAD};
  p->cmd[3] = (mgCommand){MG_CMD_ADVANCE, d2 * 100};
}

static void testSuccessRate(void) {
  mgWorld *w = loadBundledWorld("obstacle1.world");
  mgFitnessDef fd = mgFitness_def(w->goal, w->goal_tolerance_m, 3.0 /* the paper's penalty */,
                                  w->robot.bounding_radius_m);
  mgPoolDef pd = mgPool_defaultDef();
  pd.jobs = 2;
  mgPool *pool;
  mgError err = {0};
  ENSURE(mgPool_create(w, &fd, &pd, &pool, &err) == 0);
  mgSpread s = mgSpread_default();
  uint64_t stream = mgSpread_stream(1, MG_SPREAD_STREAM_VALIDATE);
  mgRobustStats graze, clear, again;
  mgPlan p;
  /* the robot's 0.106 m radius passes the wall end by about 1 cm */
  aroundTheEnd(0.375 + 0.106 + 0.012, &p);
  ENSURE(mgRobust_run(pool, &s, &p, stream, 40, &graze, NULL, &err) == 0);
  aroundTheEnd(0.75, &p);
  ENSURE(mgRobust_run(pool, &s, &p, stream, 40, &clear, NULL, &err) == 0);
  ENSURE(mgRobust_run(pool, &s, &p, stream, 40, &again, NULL, &err) == 0);
  fprintf(stderr, "graze %ld/40 (%ld collisions), clear %ld/40 (%ld collisions)\n",
          graze.successes, graze.collisions, clear.successes, clear.collisions);
  ENSURE(graze.rate <= 0.75 && graze.collisions >= 10);
  ENSURE(clear.rate >= 0.95 && clear.collisions == 0);
  ENSURE(memcmp(&clear, &again, sizeof clear) == 0); /* reproducible by stream */
  ENSURE(clear.wilson_lo < clear.rate && clear.rate <= clear.wilson_hi);
  mgPool_free(pool);
  mgWorld_free(w);
}

int main(void) {
  testModel();
  testPerturb();
  testWilson();
  testSuccessRate();
  return 0;
}
