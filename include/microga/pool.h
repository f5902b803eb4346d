/* Evaluation pool: runs simulations in forked workers.
 *
 * The pool forks at most `jobs` workers, the first time a batch needs them,
 * and feeds them one plan at a time. A worker inherits the immutable world,
 * runs mgSim_run in optimiser mode, writes the result as a state log
 * (header + final record) into the pool's private scratch directory and
 * says so; the parent reads the final record back with
 * mgStatelog_readResult and removes the file. Workers live until
 * mgPool_free (or until a batch fails or is interrupted, which kills them).
 * Results are stored by input index, so they never depend on jobs or on
 * completion order.
 *
 * A worker that crashes, exits, runs past a simulation's time limit (then
 * it is killed with SIGKILL), reports a non-finite pose, or leaves a missing
 * or broken log costs that simulation only: it is reaped and a new worker
 * takes the next plan. After the batch each failed plan runs once more in a
 * fresh worker (a timeout on a loaded machine is not the plan's fault); a
 * failure that repeats gives its candidate MG_FITNESS_FAILED and is counted
 * by kind. Between batches every worker is idle; no worker and no scratch
 * file outlives mgPool_free, and an mgPool_evaluate that fails has reaped
 * every worker before it returns.
 *
 * A plan resumes from the longest prefix of its commands simulated before
 * (prefix reuse, include/microga/prefix.h), bit-identical to a run from
 * t = 0; the stats count the physics steps simulated and reused. */
#ifndef MICROGA_POOL_H
#define MICROGA_POOL_H

#include "microga/common.h"
#include "microga/fitness.h"
#include "microga/plan.h"
#include "microga/prefix.h"
#include "microga/sim.h"
#include "microga/world.h"

#define MG_POOL_JOBS_MAX 256

typedef struct mgPoolDef {
  int jobs;                   /* workers at once, 1..MG_POOL_JOBS_MAX; 0 = online CPUs */
  mgSimDef sim;               /* simulation settings (stop_at_contact = 1: optimiser mode) */
  double time_limit_s;        /* wall-clock limit per simulation (s); 0 = mgPool_timeLimit */
  const char *scratch_parent; /* where the scratch directory is made; NULL = $TMPDIR or /tmp */
  const char *faults;         /* test-only fault spec (see src/sim/pool.c), NULL in normal use */
  size_t prefix_cache_bytes;  /* prefix reuse (include/microga/prefix.h): the cache's bound; 0 = off */
  int all_failed_min;         /* MG_POOL_ALL_FAILED_MIN: a batch of at least this many plans that
                               * all fail the same way, retry included, is an error; 0 = never */
} mgPoolDef;

/* a batch this large whose every plan fails the same way twice is the
 * machine's failure (no simulation can run), not the plans' */
#define MG_POOL_ALL_FAILED_MIN 8

/* jobs 0 (online CPUs), optimiser-mode simulation, limit from the plan,
 * prefix reuse with MG_PREFIX_DEFAULT_BYTES (off when the environment has
 * MICROGA_PREFIX_REUSE=0) */
mgPoolDef mgPool_defaultDef(void);

/* the default wall-clock limit for one simulation of plan (s): a generous
 * multiple of the plan's duration bound, so only a hung simulation reaches it */
double mgPool_timeLimit(const mgPlan *plan);

typedef struct mgPoolStats {
  long simulations;                   /* simulations started */
  long failed[MG_EVAL_FAILURE_KINDS]; /* by kind; failed[MG_EVAL_OK] stays 0 */
  long failed_total;                  /* failures that repeated on the retry (the results) */
  long retried;                       /* failed simulations run a second time */
  long simulated_steps;               /* physics steps the workers ran */
  long reused_steps;                  /* physics steps taken from the prefix cache instead */
  long workers_forked;                /* workers started, replacements included (not checkpointed) */
} mgPoolStats;

typedef struct mgPool mgPool;

/* makes the scratch directory; world and fit must outlive the pool */
int mgPool_create(const mgWorld *world, const mgFitnessDef *fit, const mgPoolDef *def,
                  mgPool **out, mgError *err);
/* ends and reaps the workers, removes the scratch directory */
void mgPool_free(mgPool *pool);
/* simulates plans[0..n-1] and scores them into out[0..n-1] (input order).
 * Failed simulations are results, not errors; -1 only when the pool itself
 * cannot work (fork, socket or scratch I/O failing, a worker unable to
 * write its log, every plan of a batch of def.all_failed_min or more
 * failing the same way) or a stop signal came, with every worker reaped */
int mgPool_evaluate(mgPool *pool, const mgPlan *plans, int n, mgEvaluation *out, mgError *err);
const mgPoolStats *mgPool_stats(const mgPool *pool);
int mgPool_jobs(const mgPool *pool);
/* the stop signal (SIGINT, SIGTERM, SIGHUP) that ended the last batch with
 * mgStop_fail's "interrupted by SIGINT" (status 128 + signal), or 0 */
int mgPool_stopSignal(const mgPool *pool);
/* sets the counters, for a run resumed from a checkpoint (simulation
 * numbers, and so test faults, continue where they stopped) */
void mgPool_restoreStats(mgPool *pool, const mgPoolStats *stats);
/* the prefix cache, NULL when reuse is off (for tests and the benchmark) */
const mgPrefixCache *mgPool_prefixCache(const mgPool *pool);
/* the scratch directory (for tests) */
const char *mgPool_scratchDir(const mgPool *pool);

#endif
