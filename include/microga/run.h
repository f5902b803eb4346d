/* One optimiser run, start to finish (docs/optimiser.md): the library under
 * `microga --world FILE ...` and every run of `microga batch`.
 *
 *   load world (or the checkpoint's, for --resume) -> run directory, locked
 *   -> distance field, start route, cache, pool, optimiser (the checkpoint's
 *   state put back) -> generations with progress, confirmations and
 *   checkpoints -> the robust policy's re-test, validation -> best.log,
 *   summary.json, convergence.csv, best.chromosome, best.plan, --export,
 *   --png -> the report (the caller prints it)
 *
 * The GA's evaluator asks the fitness cache first; the misses of a batch
 * (duplicates inside the batch counted once) go to the forked pool in one
 * call, so all jobs are busy and results never depend on --jobs. A robust
 * run (--robust K) scores each miss on perturbed executions (robust.h) and
 * asks its policy (robust_policy.h) when to stop and what to answer.
 *
 * Checkpoints and interrupts: after every cycle end (a restart for
 * --algorithm microga), and at least every MG_RUN_CHECKPOINT_EVERY
 * generations, the whole run state goes to <dir>/checkpoint (checkpoint.h);
 * a resumed run continues exactly as the uninterrupted one. SIGINT, SIGTERM
 * and SIGHUP stay blocked for the whole run; the pool notices them, kills
 * and reaps its workers, and the run then writes the best so far
 * ("interrupted": true) and ends with 128 + signal. The signals are
 * unblocked while that is written, so a second one ends the process at
 * once; every file is renamed into place whole. A finished run removes its
 * checkpoint. */
#ifndef MICROGA_RUN_H
#define MICROGA_RUN_H

#include <stdint.h>

#include "microga/common.h"
#include "microga/fitness.h"
#include "microga/ga.h"
#include "microga/optimiser.h"
#include "microga/plan.h"
#include "microga/pool.h"
#include "microga/robust.h"
#include "microga/rundir.h"

#define MG_RUN_GENERATIONS_MAX 10000000L
#define MG_RUN_TOLERANCE_MAX_M 1000.0
#define MG_RUN_CYCLE_DEFAULT 10
#define MG_RUN_CHECKPOINT_EVERY 10 /* generations between checkpoints at most */
#define MG_RUN_SPREAD_SAMPLES 200  /* validation of a robust run's best plan */
#define MG_RUN_ROBUST_DEFAULT 16   /* --robust K of --algorithm microga */
/* the race of a robust candidate: its first samples, and the failures among
 * them that end it (measured on maze2 tuning seeds: docs/optimiser.md) */
#define MG_RUN_ROBUST_RACE 4
#define MG_RUN_ROBUST_RACE_FAIL 1
/* a robust run's budget: twice the nominal generations, so that a seed that
 * reaches the goal late still has a robust phase (the policy's simulation
 * budget bounds its time, whichever comes first) */
#define MG_RUN_ROBUST_GENERATIONS 900

/* what defines a run, and how it is shown; mgRun_defaultOptions first */
typedef struct mgRunOptions {
  const char *world;
  int has_seed;
  uint64_t seed;
  int jobs;                /* 0 = online CPUs */
  const char *out;         /* NULL = runs/<world>-<seed> */
  long generations;        /* 0 = the algorithm's default (mgRun_generations) */
  long cycle;
  long moves;
  int has_goal;
  double goal[2];          /* m */
  int has_tolerance;
  double tolerance_m;
  int stop_at_goal;
  const mgOptimiserClass *algorithm;
  mgGaRestart restart;
  const char *export_format; /* NULL = none */
  int png;
  int quiet;
  const char *resume;      /* --resume RUN_DIR: the definition comes from its checkpoint */
  long robust;             /* --robust K; -1 = the algorithm's default (mgRun_resolve) */
  long spread_samples;     /* validation of the best; -1 = the default */
  const char *robot;       /* --robot URI in place of the world's robot, or NULL */
  const char *calibration; /* --calibration FILE: its speeds and spread, or NULL */
} mgRunOptions;

void mgRun_defaultOptions(mgRunOptions *o);
/* the most moves a plan may have: 85 of the default gene widths in
 * MG_CHROM_MAX, and never more than a plan's commands allow */
long mgRun_maxMoves(void);
/* the default --robust of an algorithm: MG_RUN_ROBUST_DEFAULT for the
 * improved search, 0 for the paper's */
long mgRun_defaultRobust(const mgOptimiserClass *algorithm);
/* the generation budget o resolves to: --generations, else the algorithm's
 * default (microga 450, MG_RUN_ROBUST_GENERATIONS when robust; paper 30
 * cycles of --cycle). o->robust must be resolved */
long mgRun_generations(const mgRunOptions *o);
/* the directory name of a world: its file name without directory and
 * extension ("worlds/maze2.world" -> "maze2") */
void mgRun_worldName(const char *world, char *out, size_t size);

/* the default run directory of o (o->robust resolved): runs/<world>-<seed>,
 * and a part for each option that changes the result away from its
 * default, in this order: the algorithm (-paper), -movesN, -genN, -cycleN,
 * -robustK, -restart-diversity, -stop-at-goal, -goalX,Y, -tolR. So
 * runs/maze2-7 is the default run, runs/maze2-7-paper-moves24 another,
 * and a run replaces only a run of the same definition */
void mgRun_defaultDir(const mgRunOptions *o, char *out, size_t size);

/* what the run is doing, for the progress line */
typedef enum mgRunPhase {
  MG_RUN_PHASE_ROUTE,    /* the start's route and the distance fields */
  MG_RUN_PHASE_SEARCH,   /* the generations */
  MG_RUN_PHASE_CONFIRM,  /* the stop rule's test of a plan on fresh samples */
  MG_RUN_PHASE_RETEST,   /* the finalists' race */
  MG_RUN_PHASE_VALIDATE  /* the answer on the validate stream */
} mgRunPhase;

/* the run's progress, for the caller to show */
typedef struct mgRunProgress {
  mgRunPhase phase;
  const mgGaReport *report; /* the last generation's (NULL before the first) */
  int total;               /* generations in the budget */
  double best_m;           /* the best's plain fitness: what the summary reports */
  double elapsed_s;
  long simulations;        /* so far, retries aside */
  long budget;             /* a robust search's simulation budget (0: none) */
  int done, of;            /* confirm, retest, validate: samples drawn, and the most; route: the
                            * start's legs' steps done (each margin, each best candidate's
                            * polish and simulation), and their most (0: none) */
  double left_s;           /* an estimate of the time left (< 0: unknown) */
} mgRunProgress;

/* a finished (or interrupted) run, for the caller to print */
typedef struct mgRunReport {
  const char *dir;
  const mgEvaluation *best;
  const mgPlan *plan;
  long evaluations;
  const mgPoolStats *stats;
  const mgRobustStats *spread; /* the best's validation, or NULL */
  int confirmed;               /* the stop rule ended the run */
  const mgRunSummary *summary; /* what summary.json holds */
  double wall_s;
} mgRunReport;

typedef struct mgRunHooks {
  /* after each generation and before each batch of the other phases, and
   * with p NULL once the run's simulations end (may be NULL) */
  void (*progress)(void *user, const mgRunProgress *p);
  int (*report)(void *user, const mgRunReport *r, mgError *err); /* unless quiet; may be NULL */
  void *user;
} mgRunHooks;

/* the whole run of o (o->seed set, or o->resume): returns the exit status,
 * with err's message set when something failed (128 + signal after a stop,
 * when its best so far was written or could not be). o is completed from
 * the checkpoint for --resume. start_s: the monotonic clock at the start */
int mgRun_main(mgRunOptions *o, double start_s, const mgRunHooks *hooks, mgError *err);

#endif
