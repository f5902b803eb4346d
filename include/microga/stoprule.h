/* The stop rule of a robust run: sequential decisions on a plan's success
 * samples (1 = the perturbed execution reached the goal, 0 = it did not), as
 * they arrive. Pure statistics: nothing here simulates, allocates state the
 * caller cannot copy, or reads the clock, so every struct below can be
 * checkpointed as it is.
 *
 * SAMPLE RANGES. Every test draws its own fresh samples: a test reserves a
 * range [first, first + n_max) of the stream's sample indices from a counter
 * the caller keeps (`next_sample`; the run derives it from the number of
 * plans its cache holds as tested, so its checkpoint needs no field), so no
 * two tests ever share a sample, whether they used their whole range or not.
 *
 *   stream indices:  0 .. K-1   | first_1 .. +n_max | first_2 .. +n_max | ...
 *                    scored (K)  | confirmation 1    | confirmation 2    |
 *
 * CONFIRMATION (mgStopTest). Wald's sequential probability ratio test of
 * H0: p <= p0 against H1: p >= p1 on the samples in index order. After n
 * samples with f failures the log likelihood ratio is
 *   llr = (n - f) ln(p1 / p0) + f ln((1 - p1) / (1 - p0))
 * and the test accepts once llr >= ln((1 - beta) / alpha), rejects once
 * llr <= ln(beta / (1 - alpha)), and ends undecided (not accepted) at
 * n_max samples. The decision is a pure function of the outcomes in index
 * order: outcomes after the deciding one are ignored, so the batch sizes a
 * caller simulates (and so --jobs) never change it. mgStopRule_operating
 * gives the exact chance of acceptance and the mean sample count for any
 * true rate (a dynamic programme over (samples, failures)); those are the
 * stated error rates, not Wald's approximations alpha and beta.
 *
 * RACE (mgStopRace). The finalists of a run, each on its own range. Each
 * first draws n_min samples; then the leader is the arm with the highest
 * posterior mean under a uniform prior, Beta(1 + successes, 1 + failures),
 * and the race samples the leader or the challenger most likely to beat it
 * by `margin` (a point, 0.01), whichever has fewer samples. It ends when no
 * challenger beats the leader by the margin with a posterior chance above
 * delta, or every such pair is at n_max.
 *
 * BUDGET (mgStopRule_budget). A search budget in simulations from how hard
 * the world is: the number of moves and how far the start already is from
 * a good plan. */
#ifndef MICROGA_STOPRULE_H
#define MICROGA_STOPRULE_H

#include <stdint.h>

#include "microga/common.h"

#define MG_STOPRULE_N_MAX 100000 /* samples a test may reserve */
#define MG_STOPRULE_N_DEFAULT 800 /* mgStopRule_default's n_max */
/* the rates the stated error rates are given at: a plan at or below BAD
 * is one to reject, one at or above GOOD one to keep */
#define MG_STOPRULE_BAD 0.95
#define MG_STOPRULE_GOOD 0.98

typedef struct mgStopRuleDef {
  double p0;    /* a plan at or below this rate is bad (0.95) */
  double p1;    /* a plan at or above this rate is good (0.985); p0 < p1 */
  double alpha; /* Wald's nominal chance of accepting a plan at p0 */
  double beta;  /* Wald's nominal chance of not accepting a plan at p1 */
  int n_max;    /* samples at which an undecided test ends, not accepted */
} mgStopRuleDef;

/* p0 0.95, p1 0.985, alpha = beta = 0.05, n_max 800 (docs/optimiser.md:
 * a plan at 95 % accepted with a chance of 5.00 %, one at 98 % not
 * accepted with 12.2 %; p1 0.98 would make that 4.2 % but spend 224
 * samples, not 195, on a 98 % plan, and accept a 97 % one with 63 %, not
 * 49 %) */
mgStopRuleDef mgStopRule_default(void);
/* 0 < p0 < p1 < 1, 0 < alpha, beta < 0.5, 1 <= n_max <= MG_STOPRULE_N_MAX */
int mgStopRule_validate(const mgStopRuleDef *def, mgError *err);

typedef enum mgStopDecision {
  MG_STOP_UNDECIDED = 0, /* more samples wanted */
  MG_STOP_ACCEPT,        /* good enough: llr reached the upper bound */
  MG_STOP_REJECT,        /* cannot be: llr reached the lower bound */
  MG_STOP_TRUNCATED      /* n_max samples without a decision: not accepted */
} mgStopDecision;

typedef struct mgStopTest {
  int64_t first; /* sample index of the range's first sample */
  int n;         /* samples counted (index first + n is the next one) */
  int failures;  /* of those */
  mgStopDecision decision;
} mgStopTest;

/* starts a test on the range [*next_sample, *next_sample + n_max), which
 * it reserves by advancing *next_sample past it */
void mgStopRule_begin(const mgStopRuleDef *def, int64_t *next_sample, mgStopTest *t);
/* samples worth simulating now: those until acceptance if every one
 * succeeds, at most batch_max (>= 1) and at most the range's rest; 0 once
 * decided. Simulate samples t->first + t->n onwards */
int mgStopRule_want(const mgStopRuleDef *def, const mgStopTest *t, int batch_max);
/* counts outcomes ok[0..n-1] (nonzero = success) of the next samples in
 * index order, up to the one that decides; returns t->decision */
mgStopDecision mgStopRule_add(const mgStopRuleDef *def, mgStopTest *t, const unsigned char *ok,
                              int n);
/* the decision of a test that stopped at n samples with `failures` (the
 * test stops at its first crossing, so a cache entry's counts give it
 * back: no decision needs storing) */
mgStopDecision mgStopRule_decision(const mgStopRuleDef *def, int n, int failures);
/* the test's log likelihood ratio and its two bounds */
double mgStopRule_llr(const mgStopRuleDef *def, int n, int failures);
void mgStopRule_bounds(const mgStopRuleDef *def, double *reject_llr, double *accept_llr);

/* for a plan whose true rate is p: the chance that the test accepts it and
 * the mean number of samples to its decision, exactly; -1 when out of memory */
int mgStopRule_operating(const mgStopRuleDef *def, double p, double *accept, double *mean_n);
/* the stated error rates: the exact chance of accepting a plan at
 * MG_STOPRULE_BAD (alpha) and of not accepting one at MG_STOPRULE_GOOD
 * (beta); -1 when out of memory */
int mgStopRule_rates(const mgStopRuleDef *def, double *alpha, double *beta);

/* P(rate_a > rate_b + margin) for independent posteriors Beta(1 + s, 1 + n - s)
 * of two plans with s_a of n_a and s_b of n_b successes (numerical
 * integration; accurate to about 1e-6) */
double mgStopRule_beats(int s_a, int n_a, int s_b, int n_b, double margin);
/* the regularised incomplete beta function I_x(a, b), a, b > 0 */
double mgStopRule_betaCdf(double x, double a, double b);

#define MG_STOPRACE_ARMS_MAX 8

typedef struct mgStopRaceDef {
  double margin; /* a better rate by less than this does not matter (0.01) */
  double delta;  /* the race ends when no challenger beats the leader by
                    the margin with a chance above this (0.05) */
  int n_min;     /* samples every arm draws before any is ruled out (32):
                    with few, a uniform prior makes every challenger of a
                    leader with a clean first batch look hopeless */
  int n_max;     /* samples an arm may draw (160) */
  int batch;     /* samples an arm draws at a time (16) */
} mgStopRaceDef;

typedef struct mgStopArm {
  int64_t first; /* sample index of its range's first sample */
  int n;         /* samples counted */
  int successes;
  /* fresh samples of the same plan drawn before the race (its test's):
   * they count in the leader and the chances, and towards n_min, but the
   * range (first + n, at most n_max) is the race's own */
  int prior_n, prior_successes;
} mgStopArm;

mgStopRaceDef mgStopRace_default(void);
int mgStopRace_validate(const mgStopRaceDef *def, mgError *err);
/* arms[0..n_arms-1] start with no samples (and no prior: set it after),
 * each on its own range of n_max samples reserved from *next_sample;
 * 1 <= n_arms <= MG_STOPRACE_ARMS_MAX */
void mgStopRace_begin(const mgStopRaceDef *def, int64_t *next_sample, mgStopArm *arms, int n_arms);
/* the arm with the highest posterior mean (the lowest index among equals) */
int mgStopRace_leader(const mgStopArm *arms, int n_arms);
/* 1 with the arm to sample next and how many samples (from arms[*arm].first
 * + arms[*arm].n on), 0 when the race is over (the answer is the leader) */
int mgStopRace_next(const mgStopRaceDef *def, const mgStopArm *arms, int n_arms, int *arm,
                    int *count);
/* counts outcomes ok[0..n-1] of an arm's next samples */
void mgStopRace_add(mgStopArm *arm, const unsigned char *ok, int n);

typedef struct mgStopBudgetDef {
  long per_move; /* simulations per plan move at full difficulty (200) */
  long min, max; /* clamp (200 and 12,000 simulations) */
  int moves;     /* the plan's moves */
  int start_n, start_successes; /* the start's fresh samples (its confirmation) */
  double p1;     /* the good rate (mgStopRuleDef.p1) */
  double floor;  /* a start surely below this rate leaves the least (0: none) */
} mgStopBudgetDef;

/* per_move x moves x P(start's rate < p1 | its samples) x P(start's rate
 * > floor | its samples), clamped to [min, max]: a start that is nearly
 * good leaves a short search, one that missed or never reached the goal
 * (start_n 0: the uniform prior, and no floor) the whole of it, a plan of
 * many moves more than one of few; and a start far below any good rate
 * (a long maze, where open loop fails most of the time) the least: the
 * search near it cannot bring it to p1, and its K samples a candidate
 * cannot tell one poor plan from another */
long mgStopRule_budget(const mgStopBudgetDef *def);

#endif
