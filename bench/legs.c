/* legs_bench: the time of the moves' choice (mgPolicy_moves) on a world,
 * without and with the kinematic spread's ranking and polish, back to back
 * (not a test; speed is never asserted anywhere):
 *
 *   legs_bench WORLD...
 *
 * One line per world and variant: the wall time of the choice, the moves,
 * the legs' clearance and, with the kinematic spread, its count. No
 * sampler: a long maze's three best candidates are not simulated here.
 *
 *   legs_bench --plans N WORLD PLAN...
 *
 * The kinematic spread's count for each plan file on N samples of the
 * stream `microga replay --spread N` executes (--spread-seed 0), so its
 * rate sets beside the simulated one sample by sample, and the legs'
 * clearance. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "microga/clearmap.h"
#include "microga/distfield.h"
#include "microga/robust_policy.h"
#include "microga/run.h"
#include "microga/spread.h"
#include "microga/world.h"

static double wallSeconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* --plans: each plan's kinematic count on samples [0, n) of replay's stream */
static int kinPlans(int n, const char *world_path, char **plans, int n_plans) {
  mgWorld *w;
  mgError err = {0};
  if (mgWorld_load(world_path, &w, &err) != 0) {
    fprintf(stderr, "legs_bench: %s\n", err.msg);
    return 1;
  }
  mgCodec codec = mgCodec_default();
  codec.moves = (int)mgRun_maxMoves(); /* the field reaches as far as any plan */
  mgDistfieldDef fdef = mgDistfield_planDef(w, &codec);
  mgDistfield *field = NULL;
  mgClearmap *clear = NULL;
  int status = mgDistfield_build(w, w->goal, &fdef, &field, &err) != 0 ||
               mgClearmap_build(field, &clear, &err) != 0;
  const mgSpread spread = mgSpread_default();
  const double *s = w->start_xyzrpy, start[3] = {s[0], s[1], s[5]};
  for (int i = 0; i < n_plans && !status; i++) {
    mgPlan plan;
    if ((status = mgPlan_read(plans[i], &plan, &err) != 0)) break;
    int moves = 0;
    for (int c = 0; c < plan.n; c++) moves += plan.cmd[c].type == MG_CMD_ADVANCE;
    int k = mgClearmap_spread(clear, start, &plan, &spread,
                              mgSpread_stream(0, MG_SPREAD_STREAM_VALIDATE), 0, n, w->goal,
                              w->goal_tolerance_m);
    printf("%s: %d moves, %.1f cm of clearance, %d of %d kinematic executions reach the goal (%.1f%%)\n",
           plans[i], moves, 100.0 * mgClearmap_plan(clear, start[0], start[1], start[2], &plan), k, n,
           100.0 * k / n);
  }
  if (status) fprintf(stderr, "legs_bench: %s\n", err.msg);
  mgClearmap_free(clear);
  mgDistfield_free(field);
  mgWorld_free(w);
  return status;
}

int main(int argc, char **argv) {
  if (argc >= 5 && strcmp(argv[1], "--plans") == 0 && atoi(argv[2]) > 0)
    return kinPlans(atoi(argv[2]), argv[3], &argv[4], argc - 4);
  if (argc < 2 || argv[1][0] == '-') {
    fprintf(stderr, "usage: legs_bench WORLD...\n       legs_bench --plans N WORLD PLAN...\n");
    return 2;
  }
  for (int a = 1; a < argc; a++) {
    mgWorld *w;
    mgError err = {0};
    if (mgWorld_load(argv[a], &w, &err) != 0) {
      fprintf(stderr, "legs_bench: %s\n", err.msg);
      return 1;
    }
    mgCodec codec = mgCodec_default();
    codec.short_turns = 1;
    mgSpread spread = mgSpread_default();
    mgPolicyKin kin = {&spread, mgSpread_stream(0, MG_SPREAD_STREAM_LEGS), w->goal_tolerance_m,
                       NULL, 0, NULL, NULL};
    for (int k = 0; k < 2; k++) {
      mgPolicyMoves m;
      double t0 = wallSeconds();
      if (mgPolicy_moves(w, w->goal, &codec, 85, NULL, 16, k ? &kin : NULL, &m, &err) != 0) {
        fprintf(stderr, "legs_bench: %s\n", err.msg);
        mgWorld_free(w);
        return 1;
      }
      printf("%s: %s: %.3f s, %d moves, %.1f cm of clearance", argv[a],
             k ? "kinematic spread" : "widest legs", wallSeconds() - t0, m.moves,
             100.0 * m.clearance_m);
      if (k) printf(", %d of %d kinematic executions reach the goal", m.kin_successes, m.kin_samples);
      printf("\n");
    }
    mgWorld_free(w);
  }
  return 0;
}
