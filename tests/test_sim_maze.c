/* Random plans in maze2 (walls: outer x = -0.5, 2.5 and y = +-0.75; inner
 * x = 0.5 for y in [-0.75, 0] and x = 1.0 for y in [0, 0.75]; 1 cm thick).
 *
 *   test_sim_maze optimiser  200 random chromosomes, stop at first contact:
 *                            finite, upright, on the ground, inside the walls
 *   test_sim_maze replay     60 of them run to the end with a record every
 *                            step: at every record upright, not sunk, inside
 *                            the outer walls, crossing an inner wall's line
 *                            only through its opening, and (libccd) never
 *                            more than 3 mm into any wall
 *
 * Plans come from a fixed xorshift seed, so a failure names a reproducible
 * plan. MICROGA_TEST_PLANS=N overrides the count; the sanitizer build runs
 * 12 replay-mode plans (compile definition in tests/sim.cmake).
 *
 *   test_sim_maze bench      not a test (speed is never asserted): for steps
 *                            of 1, 2 and 5 ms prints the Table 2 / 3 errors,
 *                            step convergence, CPU cost per step, per simulated
 *                            second and per evaluation in both modes, and
 *                            the deepest wall penetration of replayed plans */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/clearance.h"
#include "microga/sim.h"

#ifndef MG_TEST_OPTIMISER_PLANS
#define MG_TEST_OPTIMISER_PLANS 200
#endif
#ifndef MG_TEST_REPLAY_PLANS
#define MG_TEST_REPLAY_PLANS 60
#endif

#define DEG (3.14159265358979323846 / 180.0)
#define TIP_LIMIT (45 * DEG)
#define SINK_LIMIT_M 0.003  /* model origin below the ground */
#define LIFT_LIMIT_M 0.01   /* model origin above the ground (climbing) */
#define PENETRATION_LIMIT_M 0.003

static unsigned long long rngState = 0x9e3779b97f4a7c15ull;

static unsigned long long xorshift(void) {
  rngState ^= rngState << 13;
  rngState ^= rngState >> 7;
  rngState ^= rngState << 17;
  return rngState;
}

static void randomPlan(mgPlan *plan) {
  mgCodec codec = mgCodec_default();
  mgChromosome c;
  c.nbits = mgCodec_bits(&codec);
  for (int i = 0; i < c.nbits; i++) c.bit[i] = (uint8_t)(xorshift() >> 63);
  mgCodec_decode(&codec, &c, plan);
}

static int insideOuter(const double p[3]) {
  return p[0] > -0.5 && p[0] < 2.5 && fabs(p[1]) < 0.75;
}

static void report(int k, const mgPlan *plan, const char *what) {
  fprintf(stderr, "plan %d: %s\n", k, what);
  mgPlan_write(plan, stderr);
}

static int countFrom(const char *env, int fallback) {
  const char *v = getenv(env);
  return v && atoi(v) > 0 ? atoi(v) : fallback;
}

static void optimiserMode(const mgWorld *w) {
  int n = countFrom("MICROGA_TEST_PLANS", MG_TEST_OPTIMISER_PLANS), collided = 0;
  double sim_s = 0;
  for (int k = 0; k < n; k++) {
    mgPlan plan;
    randomPlan(&plan);
    mgSimDef def = mgSim_defaultDef();
    def.stop_at_contact = 1;
    mgSimResult r;
    mgError err = {0};
    if (mgSim_run(w, &plan, &def, NULL, &r, &err) != 0) {
      report(k, &plan, err.msg);
      exit(1);
    }
    int ok = isfinite(r.final_pos[0]) && isfinite(r.final_pos[1]) && isfinite(r.final_pos[2]) &&
             isfinite(r.final_rpy[0]) && isfinite(r.final_rpy[1]) && isfinite(r.final_rpy[2]);
    if (!ok) report(k, &plan, "not finite");
    ENSURE(ok);
    if (r.tipped || fabs(r.final_rpy[0]) > TIP_LIMIT || fabs(r.final_rpy[1]) > TIP_LIMIT)
      report(k, &plan, "tipped");
    ENSURE(!r.tipped);
    ENSURE(r.final_pos[2] > -SINK_LIMIT_M && r.final_pos[2] < LIFT_LIMIT_M);
    ENSURE(insideOuter(r.final_pos));
    ENSURE(r.collided == r.stopped_at_contact);
    if (r.collided) {
      ENSURE(r.sim_seconds == r.contact_t_s && r.final_pos[0] == r.contact_pos[0]);
      collided++;
    }
    sim_s += r.sim_seconds;
  }
  printf("optimiser mode: %d plans, %d ended at a contact, %.1f s simulated\n", n, collided, sim_s);
  /* random plans in a closed maze mostly hit something; all of them is suspicious too */
  ENSURE(collided > n / 4 && collided < n);
}

static void replayMode(const mgWorld *w) {
  int n = countFrom("MICROGA_TEST_PLANS", MG_TEST_REPLAY_PLANS), collided = 0;
  double worst_m = 1.0, sim_s = 0;
  char path[512];
  const char *t = getenv("TMPDIR");
  snprintf(path, sizeof path, "%s/mg-sim-maze-%ld.log", t && *t ? t : "/tmp", (long)getpid());
  for (int k = 0; k < n; k++) {
    mgPlan plan;
    randomPlan(&plan);
    mgSimDef def = mgSim_defaultDef();
    def.record_period = 1;
    mgSimResult r;
    mgError err = {0};
    FILE *fp = fopen(path, "w");
    ENSURE(fp != NULL);
    mgStatelogWriter lw = {.fp = fp};
    if (mgSim_run(w, &plan, &def, &lw, &r, &err) != 0) {
      report(k, &plan, err.msg);
      exit(1);
    }
    ENSURE(fclose(fp) == 0);
    mgLog log;
    if (mgStatelog_read(path, &log, &err) != 0) {
      report(k, &plan, err.msg);
      exit(1);
    }
    collided += r.collided;
    sim_s += r.sim_seconds;
    for (int i = 0; i < log.nrecords; i++) {
      const mgLogRecord *rec = &log.records[i];
      char what[160];
      snprintf(what, sizeof what, "at t %.3f: x %.4f y %.4f z %.4f roll %.1f pitch %.1f deg",
               rec->t_s, rec->pos[0], rec->pos[1], rec->pos[2], rec->rpy[0] / DEG, rec->rpy[1] / DEG);
      int ok = fabs(rec->rpy[0]) < TIP_LIMIT && fabs(rec->rpy[1]) < TIP_LIMIT &&
               rec->pos[2] > -SINK_LIMIT_M && rec->pos[2] < LIFT_LIMIT_M && insideOuter(rec->pos);
      if (i > 0) {
        const double *a = log.records[i - 1].pos, *b = rec->pos;
        /* crossing x = 0.5 only where wall 1 is open (y > 0), x = 1.0 only where wall 2 is (y < 0) */
        if ((a[0] < 0.5) != (b[0] < 0.5) && !(b[1] > 0)) ok = 0;
        if ((a[0] < 1.0) != (b[0] < 1.0) && !(b[1] < 0)) ok = 0;
      }
      double v[6] = {rec->pos[0], rec->pos[1], rec->pos[2], rec->rpy[0], rec->rpy[1], rec->rpy[2]};
      mgPose pose = mgPose_fromXyzRpy(v);
      mgClearanceResult c;
      /* max_m 0: only touching pairs cost a libccd query */
      ENSURE(mgClearance_robot(w, &pose, 0.0, &c, &err) == 0);
      if (c.distance_m < worst_m) worst_m = c.distance_m;
      if (c.distance_m < -PENETRATION_LIMIT_M) ok = 0;
      if (!ok) {
        char msg[300];
        snprintf(msg, sizeof msg, "%s, %.2f mm into an obstacle", what, -c.distance_m * 1000);
        report(k, &plan, msg);
      }
      ENSURE(ok);
    }
    ENSURE(r.final_pos[0] == log.records[log.nrecords - 1].pos[0]);
    mgLog_free(&log);
  }
  unlink(path);
  printf("replay mode: %d plans, %d with contacts, %.1f s simulated, deepest %.2f mm into a wall\n",
         n, collided, sim_s, worst_m < 0 ? -worst_m * 1000 : 0.0);
  ENSURE(collided > 0);
}

/* CPU time of this process: a loaded machine inflates wall time, not this */
static double nowS(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static mgSimResult benchRun(const mgWorld *w, const mgPlan *plan, double step_s, int stop,
                            mgStatelogWriter *log) {
  mgSimDef def = mgSim_defaultDef();
  def.step_s = step_s;
  def.stop_at_contact = stop;
  def.record_period = 1;
  mgSimResult r;
  mgError err = {0};
  if (mgSim_run(w, plan, &def, log, &r, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  return r;
}

/* the worst |error| over the paper's Table 2 turns (deg) and Table 3 advances (cm) */
static void benchTables(const mgWorld *empty, double step_s, double *turn_deg, double *adv_cm) {
  static const double turns[] = {360, 180, 90, 45, 10, 5}, advances[] = {100, 50, 25, 15, 10, 5};
  *turn_deg = *adv_cm = 0;
  for (int i = 0; i < 6; i++) {
    mgPlan p = {.n = 1, .cmd = {{MG_CMD_TURN, turns[i]}}};
    mgSimResult r = benchRun(empty, &p, step_s, 0, NULL);
    double yaw = r.final_rpy[2] / DEG;
    yaw += 360.0 * round((turns[i] - yaw) / 360.0);
    *turn_deg = fmax(*turn_deg, fabs(yaw - turns[i]));
    p.cmd[0] = (mgCommand){MG_CMD_ADVANCE, advances[i]};
    r = benchRun(empty, &p, step_s, 0, NULL);
    *adv_cm = fmax(*adv_cm, fabs(r.final_pos[0] * 100 - advances[i]));
  }
}

static void bench(const mgWorld *w, const mgWorld *empty) {
  const int opt_plans = 200, replay_plans = 30;
  const double steps_s[] = {0.001, 0.002, 0.003, 0.005};
  char path[512];
  const char *t = getenv("TMPDIR");
  snprintf(path, sizeof path, "%s/mg-sim-bench-%ld.log", t && *t ? t : "/tmp", (long)getpid());
  {
    mgPlan none = {.n = 1, .cmd = {{MG_CMD_TURN, 0}}};
    double t0 = nowS();
    for (int i = 0; i < 200; i++) benchRun(w, &none, 0.002, 1, NULL);
    printf("set-up and tear-down of one run (dInitODE2 .. dCloseODE, maze2): %.3f ms\n",
           (nowS() - t0) / 200 * 1e3);
  }
  for (size_t k = 0; k < sizeof steps_s / sizeof steps_s[0]; k++) {
    double dt = steps_s[k], turn_err, adv_err;
    benchTables(empty, dt, &turn_err, &adv_err);
    mgPlan through;
    mgError err = {0};
    ENSURE(mgPlan_parse("turn 35; advance 45; turn -35; advance 30; turn -70; advance 45;"
                        " turn 70; advance 40", "bench", &through, &err) == 0);
    mgSimResult a = benchRun(w, &through, dt, 0, NULL), b = benchRun(w, &through, dt / 4, 0, NULL);
    double conv_mm = hypot(a.final_pos[0] - b.final_pos[0], a.final_pos[1] - b.final_pos[1]) * 1e3;
    printf("dt %.0f ms: worst Table 2 error %.3f deg, Table 3 %.3f cm; maze2 path vs dt/4: %.2f mm\n",
           dt * 1e3, turn_err, adv_err, conv_mm);
    for (int stop = 1; stop >= 0; stop--) {
      int n = stop ? opt_plans : replay_plans;
      double wall = 0, sim = 0, worst = 1;
      long steps = 0;
      rngState = 0x9e3779b97f4a7c15ull;
      for (int i = 0; i < n; i++) {
        mgPlan plan;
        randomPlan(&plan);
        double t0 = nowS();
        mgSimResult r = benchRun(w, &plan, dt, stop, NULL);
        wall += nowS() - t0;
        sim += r.sim_seconds;
        steps += lround(r.sim_seconds / dt);
        if (stop) continue;
        /* the same run again with a record every step, for the penetration */
        FILE *fp = fopen(path, "w");
        ENSURE(fp != NULL);
        mgStatelogWriter lw = {.fp = fp};
        benchRun(w, &plan, dt, stop, &lw);
        ENSURE(fclose(fp) == 0);
        mgLog log;
        ENSURE(mgStatelog_read(path, &log, &err) == 0);
        for (int j = 0; j < log.nrecords; j++) {
          const mgLogRecord *rec = &log.records[j];
          double v[6] = {rec->pos[0], rec->pos[1], rec->pos[2], rec->rpy[0], rec->rpy[1], rec->rpy[2]};
          mgPose pose = mgPose_fromXyzRpy(v);
          mgClearanceResult c;
          ENSURE(mgClearance_robot(w, &pose, 0.0, &c, &err) == 0);
          worst = fmin(worst, c.distance_m);
        }
        mgLog_free(&log);
      }
      printf("  %-9s %3d plans: %6.2f ms/eval, %5.2f s simulated/eval, %5.2f us/step, "
             "%5.2f ms per simulated s",
             stop ? "optimiser" : "replay", n, wall / n * 1e3, sim / n, wall / steps * 1e6,
             wall / sim * 1e3);
      if (stop)
        printf("\n");
      else
        printf(", deepest %.2f mm into a wall\n", worst < 0 ? -worst * 1e3 : 0.0);
    }
  }
  unlink(path);
}

int main(int argc, char **argv) {
  ENSURE(argc == 2);
  mgWorld *w = loadBundledWorld("maze2.world");
  if (strcmp(argv[1], "bench") == 0) {
    mgWorld *empty = loadBundledWorld("empty.world");
    bench(w, empty);
    mgWorld_free(empty);
  } else if (strcmp(argv[1], "optimiser") == 0) {
    optimiserMode(w);
  } else {
    ENSURE(strcmp(argv[1], "replay") == 0);
    replayMode(w);
  }
  mgWorld_free(w);
  puts("sim maze ok");
  return 0;
}
