/* The run module's internals, shared by run.c (set-up, loop, finish) and
 * run_resume.c (the entry point, --resume, the checkpoint's definition). */
#ifndef MICROGA_RUN_INT_H
#define MICROGA_RUN_INT_H

#include <signal.h>

#include "microga/cache.h"
#include "microga/checkpoint.h"
#include "microga/clearmap.h"
#include "microga/distfield.h"
#include "microga/robust_policy.h"
#include "microga/run.h"
#include "microga/rundir.h"

typedef struct RunEval {
  const mgCodec *codec;
  mgCache *cache;
  mgPool *pool;
  mgPlan *plans;          /* MG_RUN_BATCH_MAX */
  mgEvaluation *evs;      /* MG_RUN_BATCH_MAX */
  int *slot;              /* per request: index into plans/evs of its miss, or -1 (cache hit) */
  mgDistfield *field;     /* --algorithm microga: selection by geodesic distance; else NULL */
  mgClearmap *clear;      /* field's clearance, for the kinematic spread; NULL without field */
  double penalty_m;       /* collision penalty for the geodesic fitness (m) */
  mgRobustDef robust;     /* robust.samples 0: the nominal search; robust.spread: the run's */
  mgRobustPoolSampler bind;
  mgSampler sampler;      /* the optimise stream's samples through the pool */
} RunEval;

/* the run's checkpoint: its definition, its path, and the checkpoint a
 * --resume continues from (NULL for a new run) */
typedef struct RunCheckpoint {
  mgCheckpointDef def;
  char path[4200];
  mgCheckpoint *resume;
} RunCheckpoint;

/* one optimiser run: what its phases share */
typedef struct Run {
  const mgRunOptions *opt;
  const mgRunHooks *hooks;
  const mgWorld *world;
  mgSpread robot_spread;  /* the spread every sample uses: --calibration's, else the default */
  const char *dir;
  uint64_t seed;
  double start_s;
  RunCheckpoint *ck;
  mgGaDef def;
  double goal[2];         /* m */
  mgFitnessDef fit;       /* the pool keeps a pointer to it */
  mgPoolDef pdef;
  RunEval re;
  mgPolicy policy;
  mgOptimiser *ga;
  mgConvergence conv;
  double prog_start_s;    /* elapsed time's origin (a resumed run's goes on) */
  double before_s;        /* a resumed run's elapsed time at its checkpoint (s), else 0 */
  mgError prog_err;       /* a convergence row that could not be kept */
  int prog_failed;
  mgPoolStats pstats;     /* the pool's counters once it is gone */
  int jobs;
  int stopped;            /* the stop signal that interrupted the run, else 0 */
  mgRobustStats spread;   /* the best plan under the run's spread (spread.n 0: not run) */
  mgChromosome route;     /* the first population's way to the goal (def.route) */
  int route_moves;        /* the moves that way needs (0: no way found) */
  int moves_auto;         /* the run chose its moves (no --moves): run.moves says why */
  mgPolicyMoves moves;
  mgPolicyKin kin;        /* a robust run's kinematic spread (mgPolicy_moves, the race's prior) */
  int confirmed;          /* the run stopped on a confirmed best plan */
  int ck_written;         /* this process wrote a checkpoint */
  mgGaReport last;        /* the last generation's report (has_report) */
  int has_report;
  double stop_alpha, stop_beta; /* the stop rule's exact error rates */
} Run;

/* set-up, loop and finish of run (its opt, world, dir, seed, ck filled);
 * frees what it made. -1 with err; run->stopped tells a stop signal */
int mgRun_optimise(Run *run, mgError *err);

#endif
