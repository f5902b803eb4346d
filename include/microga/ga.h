/* Micro-GA building blocks shared by every algorithm (optimiser.h): the
 * run's definition, the evaluator callback, the per-generation report, and
 * the operators that more than one algorithm uses: ranking,
 * self-regulation, evaluate-and-track, diversity, random chromosomes and
 * bit mutation with its default rate.
 *
 * A GA knows nothing of ODE: it hands batches of chromosomes to an
 * evaluator callback and gets one fitness each back (minimised). */
#ifndef MICROGA_GA_H
#define MICROGA_GA_H

#include <stdint.h>

#include "microga/common.h"
#include "microga/plan.h"
#include "microga/rng.h"

#define MG_GA_POPULATION 5 /* the paper's micro population (fixed) */
#define MG_GA_POOL_MAX 15  /* candidates ranked at once: 5 members + 10 children */

typedef enum mgGaRestart {
  MG_GA_RESTART_NONE = 0,  /* cycles always last generations_per_cycle */
  MG_GA_RESTART_DIVERSITY  /* end a cycle early when diversity < diversity_min */
} mgGaRestart;

typedef struct mgGaDef {
  int population;             /* must be MG_GA_POPULATION (the operators assume 5) */
  int cycles;                 /* 30: the paper's stop condition */
  int generations_per_cycle;  /* 10: the paper's nominal convergence */
  int generations;            /* total budget; 0 = cycles x generations_per_cycle.
                                 When not a multiple of the cycle the last cycle is short */
  mgCodec codec;              /* chromosome layout; one block = one move */
  double mutation_rate;       /* per-bit flip probability; < 0 = 1 / bits (1/144) */
  double collision_penalty_radii; /* 3: read by the evaluator (fitness.h), not the GA */
  mgGaRestart restart;
  double diversity_min;       /* 0.05: restart threshold (see mgGa_populationDiversity) */
  int stop_at_goal;           /* stop once the best fitness <= goal_tolerance_m */
  double goal_tolerance_m;    /* m */
  uint64_t seed;              /* the only source of randomness */
  const mgChromosome *route;  /* NULL, or a plan (codec bits) the improved micro-GA's first
                                 population holds in place of its last random member
                                 (route.h); not owned, outlives the run */
} mgGaDef;

/* the paper's parameters, seed 0, restart off, stop-at-goal off */
mgGaDef mgGa_defaultDef(void);
/* checks the definition; MG_EXIT_USAGE with a message when invalid */
int mgGa_validate(const mgGaDef *def, mgError *err);
/* the generations the run will make at most (def->generations or the product) */
int mgGa_totalGenerations(const mgGaDef *def);

/* evaluates n chromosomes into fitness[0..n-1] (minimised, finite); returns
 * 0, or -1 with err set to abort the run (a failed single simulation should
 * not abort: give it a bad fitness instead) */
typedef int (*mgGaEvaluateFn)(void *user, const mgChromosome *chroms, int n, double *fitness,
                              mgError *err);

/* what one generation did, for progress and convergence.csv */
typedef struct mgGaReport {
  int generation;        /* 0-based, over the whole run */
  int cycle;             /* 0-based (restarts so far for algorithms without cycles) */
  int generation_in_cycle;
  int serial;            /* crossover bits used this generation (0 when not bitwise) */
  int fragment;          /* first crossover block (move index); -1 when none */
  double best;           /* best fitness found so far (m) */
  double mean;           /* mean fitness of the new population of 5 (m) */
  double diversity;      /* mgGa_populationDiversity after self-regulation */
  long evaluations;      /* fitness requests so far */
  int cycle_ended;       /* this generation closed a cycle (noise injected next) */
} mgGaReport;

/* ------------------------------------------------------------ operators */

/* the per-bit mutation probability: def->mutation_rate, or 1 / bits when
 * negative (1/144; the authors' program's `rand()%144 <= 0`) */
double mgGa_mutationRate(const mgGaDef *def);
/* nbits uniform random bits (one RNG draw each) */
void mgGa_randomChromosome(mgRng *rng, int nbits, mgChromosome *c);
/* flips each bit with probability rate (one draw per bit; none when rate <= 0) */
void mgGa_mutate(mgChromosome *c, double rate, mgRng *rng);
/* stable ranking: order[] = indices sorted by fitness, ties by index */
void mgGa_rank(const double *fitness, int n, int *order);
/* self-regulation over n ranked candidates (best first): writes 5 indices:
 * 0, the first that differs bitwise from candidate 0 (or 1 when none does),
 * then 3 random others, bitwise-distinct from those chosen where possible */
void mgGa_selfRegulate(const mgChromosome *ranked, int n, mgRng *rng, int chosen[5]);
/* ranks n (5..MG_GA_POOL_MAX) candidates and self-regulates them into the 5
 * members pop[] with their fitnesses fit[]; returns the members' mean
 * fitness, or NaN (pop and fit untouched) for another n */
double mgGa_regulate(const mgChromosome *cand, const double *cand_fit, int n, mgRng *rng,
                     mgChromosome pop[5], double fit[5]);
/* fraction of bits, over the 4 non-best members, that differ from member 0:
 * sum_i hamming(pop[0], pop[i]) / (4 x bits). 0 = all copies */
double mgGa_populationDiversity(const mgChromosome *pop, int nbits);

/* evaluate-and-track: the evaluator, the fitness requests made and the
 * best chromosome seen (the earliest found wins ties) */
typedef struct mgGaTrack {
  mgGaEvaluateFn evaluate;
  void *user;
  long evaluations;      /* chromosomes handed to the evaluator */
  mgChromosome best;
  double best_fit;       /* DBL_MAX until have_best */
  int have_best;
  int broken;            /* the evaluator failed: the run is unusable */
} mgGaTrack;

void mgGaTrack_init(mgGaTrack *t, mgGaEvaluateFn evaluate, void *user);
/* hands n chromosomes to the evaluator (nothing when n is 0), replaces
 * non-finite answers by DBL_MAX, counts them and keeps the first strictly
 * better one as the best; -1 (and broken) when the evaluator failed */
int mgGaTrack_evaluate(mgGaTrack *t, const mgChromosome *c, int n, double *fit, mgError *err);
/* evaluates the members of pop whose known[] is 0 in one batch and marks
 * them known; writes their indices to idx[] and returns how many, or -1 */
int mgGaTrack_evaluateUnknown(mgGaTrack *t, const mgChromosome pop[5], double fit[5],
                              int known[5], int idx[5], mgError *err);

#endif
