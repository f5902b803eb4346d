/* The micro genetic algorithm (the paper's Algorithm 3).
 *
 * The GA knows nothing of ODE: it hands batches of chromosomes to an
 * evaluator callback and gets one fitness each back (minimised). The run is
 * an explicit state object, so a caller can drive it one generation at a
 * time and a checkpoint of (population, fitnesses, RNG, counters) can be
 * taken between generations:
 *
 *   mgGaDef def = mgGa_defaultDef();       (edit fields)
 *   mgGa *ga;  mgGa_create(&def, eval, user, &ga, &err);
 *   while (!mgGa_done(ga)) mgGa_step(ga, &report, &err);   (or mgGa_run)
 *   mgGa_best(ga, &best, &fitness);  mgGa_free(ga);
 *
 * Counting. A generation is one pass of: evaluate the members whose fitness
 * is unknown, breed 10 children, evaluate them, rank 15, self-regulate to 5.
 * Evaluations count every chromosome handed to the evaluator (fitness
 * requests, cache hits included): 5 at the start, 10 per generation, and 3
 * after every cycle end that is followed by another generation. The default
 * 300 generations in 30 cycles make 5 + 3000 + 29 x 3 = 3092 evaluations.
 * Parents keep their known fitness and are never re-evaluated. */
#ifndef MICROGA_GA_H
#define MICROGA_GA_H

#include <stdint.h>

#include "microga/common.h"
#include "microga/plan.h"
#include "microga/rng.h"

#define MG_GA_POPULATION 5 /* the paper's micro population (fixed) */

typedef enum mgGaAlgorithm {
  MG_GA_PAPER = 0, /* the paper's algorithm exactly as src/ga.c describes */
  MG_GA_MICROGA    /* the improved micro-GA of the same shape (src/ga_improved.c); its
                      evaluator should score the geodesic distance (distfield.h).
                      10 children a generation, 4 fresh members after a restart */
} mgGaAlgorithm;

typedef enum mgGaRestart {
  MG_GA_RESTART_NONE = 0,  /* cycles always last generations_per_cycle */
  MG_GA_RESTART_DIVERSITY  /* end a cycle early when diversity < diversity_min */
} mgGaRestart;

typedef struct mgGaDef {
  mgGaAlgorithm algorithm;
  int population;             /* must be MG_GA_POPULATION (the operators assume 5) */
  int cycles;                 /* 30: the paper's stop condition */
  int generations_per_cycle;  /* 10: the paper's nominal convergence */
  int generations;            /* total budget; 0 = cycles x generations_per_cycle.
                                 When not a multiple of the cycle the last cycle is short */
  mgCodec codec;              /* chromosome layout; one block = one move */
  double mutation_rate;       /* per-bit flip probability; < 0 = 1 / bits (1/144) */
  double collision_penalty_radii; /* 3: read by the evaluator (fitness.h), not the GA */
  mgGaRestart restart;
  double diversity_min;       /* 0.05: restart threshold (see mgGa_diversity) */
  int stop_at_goal;           /* stop once the best fitness <= goal_tolerance_m */
  double goal_tolerance_m;    /* m */
  uint64_t seed;              /* the only source of randomness */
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
  int cycle;             /* 0-based */
  int generation_in_cycle;
  int serial;            /* crossover bits used this generation */
  int fragment;          /* first crossover block (move index) */
  double best;           /* best fitness found so far (m) */
  double mean;           /* mean fitness of the new population of 5 (m) */
  double diversity;      /* mgGa_diversity after self-regulation */
  long evaluations;      /* fitness requests so far */
  int cycle_ended;       /* this generation closed a cycle (noise injected next) */
} mgGaReport;

typedef struct mgGa mgGa;

/* validates def, seeds the RNG, draws the random initial population (its
 * evaluation happens in the first mgGa_step). The evaluator is kept. */
int mgGa_create(const mgGaDef *def, mgGaEvaluateFn evaluate, void *user, mgGa **out,
                mgError *err);
void mgGa_free(mgGa *ga);
/* runs one generation; fills report when not NULL. -1 when the evaluator
 * failed (the state is then unusable) or when the run is already done */
int mgGa_step(mgGa *ga, mgGaReport *report, mgError *err);
/* 1 once the budget is spent or (stop_at_goal) the goal was reached */
int mgGa_done(const mgGa *ga);
/* steps until done, calling progress (when not NULL) after each generation */
int mgGa_run(mgGa *ga, void (*progress)(void *user, const mgGaReport *r), void *user,
             mgError *err);

/* the best chromosome so far and its fitness (earliest found wins ties) */
void mgGa_best(const mgGa *ga, mgChromosome *best, double *fitness);
long mgGa_evaluations(const mgGa *ga);
int mgGa_generation(const mgGa *ga); /* generations completed */
/* the current population (5) and fitnesses; known[i] = 0 for members not yet
 * evaluated (fresh noise). Any pointer may be NULL. */
void mgGa_population(const mgGa *ga, mgChromosome *pop, double *fitness, int *known);
/* fraction of bits, over the 4 non-best members, that differ from the best
 * member: sum_i hamming(best, pop[i]) / (4 x bits). 0 = all copies. */
double mgGa_diversity(const mgGa *ga);

/* --- checkpoints (the file format is in src/checkpoint.c) --- */

typedef struct mgStateDoc mgStateDoc; /* checkpoint.h */
/* writes the run's whole state between generations as "ga." lines
 * (population, fitnesses, known flags, RNG, counters, best), and for
 * MG_GA_MICROGA the improved algorithm's state as "imp." lines */
void mgGa_saveState(const mgGa *ga, FILE *fp);
/* puts a saved state into ga, created from the same definition, so that
 * it continues exactly as the saved run would; MG_EXIT_INPUT "file:line:"
 * on a missing or malformed value */
int mgGa_loadState(mgGa *ga, mgStateDoc *doc, mgError *err);

/* --- the paper's operators, exposed for tests --- */

/* crossover bits of generation gic within cycle: 6 + gic when (cycle + 1)
 * is even, else 23 - gic; clamped to the block size */
int mgGa_serial(int cycle, int generation_in_cycle, int block_bits);
/* copies dominant into child, takes serial random distinct positions of
 * block fragment and serial of a second random block (different from the
 * first when there is more than one) from other, then flips each bit with
 * probability rate. Writes the second block to *second when not NULL. */
void mgGa_crossover(const mgChromosome *dominant, const mgChromosome *other, int block_bits,
                    int nblocks, int fragment, int serial, double rate, mgRng *rng,
                    mgChromosome *child, int *second);
/* self-regulation over n ranked candidates (best first): writes 5 indices:
 * 0, the first that differs bitwise from candidate 0 (or 1 when none does),
 * then 3 random others, bitwise-distinct from those chosen where possible */
void mgGa_selfRegulate(const mgChromosome *ranked, int n, mgRng *rng, int chosen[5]);
/* stable ranking: order[] = indices sorted by fitness, ties by index */
void mgGa_rank(const double *fitness, int n, int *order);
/* ranks n (<= 15) candidates and self-regulates them into the 5 members pop[]
 * with their fitnesses fit[]; returns the members' mean fitness */
double mgGa_regulate(const mgChromosome *cand, const double *cand_fit, int n, mgRng *rng,
                     mgChromosome pop[5], double fit[5]);

#endif
