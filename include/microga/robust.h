/* A plan's success under the real robot's spread (spread.h): N perturbed
 * executions, each simulated in full by the evaluation pool.
 *
 * A sample succeeds when it ends within the goal tolerance without touching
 * an obstacle; failed simulations (crash, timeout, ...) count as failures. */
#ifndef MICROGA_ROBUST_H
#define MICROGA_ROBUST_H

#include "microga/pool.h"
#include "microga/spread.h"

#define MG_ROBUST_SAMPLES_MAX 100000 /* --spread N above this is a typo */

typedef struct mgRobustStats {
  long n;                 /* executions */
  long successes;         /* ended within tolerance, no contact */
  long collisions;        /* touched an obstacle */
  long failed;            /* simulations that failed (counted as failures) */
  double rate;            /* successes / n */
  double wilson_lo, wilson_hi; /* 95 % interval of the rate */
  double distance_q50_m, distance_q90_m, distance_max_m; /* final distance to the goal */
} mgRobustStats;

/* simulates samples 0..n-1 of stream for plan through pool and fills st;
 * each[] (n entries) receives every sample's evaluation when not NULL.
 * -1 only when the pool fails (an interrupt included), as mgPool_evaluate */
int mgRobust_run(mgPool *pool, const mgSpread *spread, const mgPlan *plan, uint64_t stream,
                 long n, mgRobustStats *st, mgEvaluation *each, mgError *err);

#endif
