/* legs_bench: the time of the moves' choice (mgPolicy_moves) on a world,
 * without and with the kinematic spread's ranking and polish, back to back
 * (not a test; speed is never asserted anywhere):
 *
 *   legs_bench WORLD...
 *
 * One line per world and variant: the wall time of the choice, the moves,
 * the legs' clearance and, with the kinematic spread, its count. No
 * sampler: a long maze's three best candidates are not simulated here. */
#include <stdio.h>
#include <time.h>

#include "microga/robust_policy.h"
#include "microga/spread.h"
#include "microga/world.h"

static double wallSeconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: legs_bench WORLD...\n");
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
