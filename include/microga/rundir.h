/* The run directory (docs/optimiser.md): what an optimiser run leaves.
 *
 *   <dir>/summary.json      one JSON object (fields below)
 *   <dir>/convergence.csv   generation,cycle,best_distance_m,mean_distance_m,evaluations,elapsed_s
 *   <dir>/best.chromosome   the codec's header line (mgChromosome_writeCodec), then the best bits
 *   <dir>/best.plan         the best plan (plan file form, '#' header: world, seed, distance)
 *   <dir>/best.log          the best plan re-simulated in optimiser mode with every step recorded
 *   <dir>/checkpoint        the run's state for --resume (checkpoint.h); removed when the run finishes
 *   <dir>/.lock             empty; locked by the run writing the directory (mgRundir_lock),
 *                           removed when it ends (mgRundir_unlock)
 *
 * Every file is written atomically (mgAtomicFile). Doubles are printed with
 * %.17g so they read back exactly. best_distance_m is the best fitness: the
 * final distance to the goal when the plan does not collide (then it equals
 * what `microga replay` reports for best.chromosome); when it collides it is
 * the distance at first contact plus the collision penalty, and replay,
 * which runs on past the contact, reports wherever the robot ends up. */
#ifndef MICROGA_RUNDIR_H
#define MICROGA_RUNDIR_H

#include <stdint.h>

#include "microga/common.h"
#include "microga/robust_policy.h"
#include "microga/robust.h"
#include "microga/fitness.h"
#include "microga/plan.h"
#include "microga/sim.h"
#include "microga/world.h"

/* one convergence.csv row */
typedef struct mgConvergenceRow {
  int generation;          /* 1-based: generations completed */
  int cycle;               /* 0-based cycle the generation belongs to */
  double best_distance_m;  /* best fitness so far (m) */
  double mean_distance_m;  /* mean fitness of the population after the generation (m) */
  long evaluations;        /* fitness requests so far */
  double elapsed_s;        /* wall time since the run started (s) */
} mgConvergenceRow;

typedef struct mgConvergence {
  int n, cap;
  mgConvergenceRow *rows;
} mgConvergence;

int mgConvergence_add(mgConvergence *conv, const mgConvergenceRow *row, mgError *err);
void mgConvergence_free(mgConvergence *conv);

/* what summary.json records */
typedef struct mgRunSummary {
  const char *world;          /* the world as named on the command line */
  uint64_t seed;
  const char *algorithm;      /* "paper" */
  const char *restart;        /* "none" | "diversity" */
  int stop_at_goal;
  int jobs;
  int generations;            /* generations completed */
  long evaluations;           /* fitness requests */
  long simulations;           /* simulations actually run (cache misses) */
  long simulated_steps;       /* physics steps those simulations ran */
  long reused_steps;          /* physics steps resumed from the prefix cache instead */
  double goal[2];             /* m */
  double goal_tolerance_m;
  const mgChromosome *best_chromosome;
  const mgPlan *best_plan;
  const mgEvaluation *best;   /* the best chromosome's evaluation */
  double wall_seconds;
  long failed_total;
  const long *failed_by_kind; /* MG_EVAL_FAILURE_KINDS counts, index = mgEvalFailure */
  const char *version;
  int interrupted;            /* a stop signal ended the run early: the best so far */
  long retried;               /* failed simulations run once more (a repeat is the result) */
  long robust;                /* --robust K (0: the nominal search) */
  const mgCodec *codec;       /* how best_chromosome decodes (its moves, turn mapping) */
  const mgPolicyMoves *moves;  /* how the run chose its moves, NULL: --moves (or the paper's 6) */
  const mgRobustStats *spread; /* the best plan's validation under the spread, or NULL */
  /* a robust run's stop rule (stop_rule NULL: none): how the run ended
   * ("accepted", "raced", "interrupted"), the answer's own test
   * ("accepted", "rejected", "truncated", "untested"), its fresh samples and
   * failures, and the test's exact error rates */
  const char *stop_rule, *stop_test;
  int stop_samples, stop_failures;
  double stop_p0, stop_p1, stop_alpha, stop_beta;
  long stop_budget;            /* the search budget (simulations) */
} mgRunSummary;

/* why the run has its moves, in words ("6 moves keep 9.0 cm of clearance
 * from the walls", "--moves 24"), into buf */
void mgRundir_movesReason(const mgRunSummary *s, char *buf, size_t size);

/* creates dir and its parents (like mkdir -p); an existing directory is fine */
int mgRundir_create(const char *dir, mgError *err);
#define MG_RUNDIR_LOCK_NAME ".lock"

/* locks dir for the rest of this process's life (a lock on <dir>/.lock;
 * its descriptor stays open until exit), so two runs cannot write one
 * directory: the second gets "DIR is in use by process N" (MG_EXIT_RUNTIME).
 * The kernel drops the lock with its process, so a run that was killed
 * (even with SIGKILL) leaves nothing that blocks the next one, only the
 * empty file */
int mgRundir_lock(const char *dir, mgError *err);
/* ends mgRundir_lock's lock and removes <dir>/.lock, so that a finished
 * run leaves no lock file; call it once every output is written. A lock
 * taken again afterwards (also by this process) works as before */
void mgRundir_unlock(const char *dir);
/* <dir>/<name> into buf; -1 when it does not fit */
int mgRundir_path(const char *dir, const char *name, char *buf, size_t size, mgError *err);

int mgRundir_writeSummary(const char *dir, const mgRunSummary *s, mgError *err);
int mgRundir_writeConvergence(const char *dir, const mgConvergence *conv, mgError *err);
/* best.chromosome and best.plan */
int mgRundir_writeBest(const char *dir, const mgRunSummary *s, mgError *err);
/* re-simulates plan with def (per-step records) into <dir>/best.log and
 * returns the result in *res (so the caller can check it against the
 * evaluation that made the plan the best) */
int mgRundir_writeBestLog(const char *dir, const mgWorld *world, const mgPlan *plan,
                          const mgSimDef *def, mgSimResult *res, mgError *err);

#endif
