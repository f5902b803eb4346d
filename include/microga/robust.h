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

/* SAMPLING. Every perturbed execution goes through one function: plans[0..n)
 * each on samples [first, end) of stream under spread, perturbed
 * (mgSpread_perturb) and evaluated MG_ROBUST_BATCH at a time, plan after
 * plan, and handed to visit in that order. A sampler is that function bound
 * to a pool, a spread and a stream (mgRobust_poolSampler), or a test's fake
 * that answers without simulating. */
#define MG_ROBUST_BATCH 256 /* perturbed plans per pool batch: bounds memory (8 KB a plan) */

typedef void (*mgRobustVisit)(void *user, int plan, long k, const mgEvaluation *ev);

typedef struct mgSampler {
  /* -1 only when the evaluations fail (an interrupt included) */
  int (*sample)(void *ctx, const mgPlan *const *plans, int n, long first, long end,
                mgRobustVisit visit, void *user, mgError *err);
  void *ctx;
} mgSampler;

/* the pool's sampler: what it binds must outlive it */
typedef struct mgRobustPoolSampler {
  mgPool *pool;
  const mgSpread *spread;
  uint64_t stream;
} mgRobustPoolSampler;
mgSampler mgRobust_poolSampler(mgRobustPoolSampler *ps);

/* that function itself, through pool */
int mgRobust_sample(mgPool *pool, const mgSpread *spread, uint64_t stream,
                    const mgPlan *const *plans, int n, long first, long end, mgRobustVisit visit,
                    void *user, mgError *err);

/* simulates samples 0..n-1 of stream for plan through pool and fills st;
 * each[] (n entries) receives every sample's evaluation when not NULL.
 * -1 only when the pool fails (an interrupt included), as mgPool_evaluate */
int mgRobust_run(mgPool *pool, const mgSpread *spread, const mgPlan *plan, uint64_t stream,
                 long n, mgRobustStats *st, mgEvaluation *each, mgError *err);


/* ROBUST OPTIMISATION (--robust K). A candidate whose nominal execution
 * does not reach the goal keeps its nominal guide fitness (always above the
 * tolerance). One that does is scored on perturbed executions of the
 * optimise stream: first `race` samples, and all `samples` only when at most
 * `race_fail` of those failed, so a fragile plan costs few simulations.
 * Each sample costs
 *   reached:        max(0, distance - tolerance / 2)   (drift toward the centre)
 *   missed/contact: its guide fitness                  (>= tolerance)
 * and the candidate's fitness is tolerance x c / (c + MG_ROBUST_SCALE_M) for
 * the mean cost c: below the tolerance, so every plan that reaches the goal
 * ranks above every plan that does not, and 0 only when every sample ends
 * within half the tolerance. All of it is a pure function of the plan. */
#define MG_ROBUST_SCALE_M 0.05

typedef struct mgDistfield mgDistfield;

typedef struct mgRobustDef {
  mgSpread spread;
  int samples;      /* K, 1..MG_ROBUST_K_MAX */
  int race;         /* first samples, 1..samples */
  int race_fail;    /* failures among them that end the race */
  uint64_t stream;  /* mgSpread_stream(seed, MG_SPREAD_STREAM_OPTIMISE) */
  double tolerance_m;
  const mgDistfield *field; /* guide fitness by geodesic distance, or NULL (plain) */
  double penalty_m;
} mgRobustDef;

#define MG_ROBUST_K_MAX 256

typedef struct mgRobustScore {
  int samples;   /* perturbed executions simulated (0: nominal missed) */
  int successes;
  double cost_m; /* mean sample cost (m) */
} mgRobustScore;

/* scores n candidates whose nominal plans[] were evaluated into nominal[];
 * writes score[] and the GA's fitness[]; samples come from sampler (bound
 * to def's spread and stream); -1 only when it fails */
int mgRobust_score(const mgSampler *sampler, const mgRobustDef *def, const mgPlan *plans,
                   const mgEvaluation *nominal, int n, mgRobustScore *score, double *fitness,
                   mgError *err);
/* CONFIRMATION (the stop rule of a robust run, and the final race). A
 * plan is tried on samples first..first+n-1 of the sampler's stream
 * (first >= K: samples no candidate was selected on, so their outcomes are
 * an unbiased estimate of the plan's rate; the K it was selected on are
 * not). ok[i] is 1 when sample first + i reached the goal, else 0, for the
 * sequential tests of stoprule.h; -1 only when the sampler fails */
int mgRobust_outcomes(const mgSampler *sampler, const mgPlan *plan, long first, int n,
                      unsigned char *ok, mgError *err);
/* the GA fitness of a nominal evaluation and its score (see above) */
double mgRobust_fitness(const mgRobustDef *def, const mgEvaluation *nominal,
                        const mgRobustScore *score);

#endif
