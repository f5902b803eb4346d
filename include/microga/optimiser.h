/* One interface for every optimiser algorithm (--algorithm NAME).
 *
 * An algorithm is a class: a struct of function pointers over its own
 * state (mgOptimiserClass), defined in its own file (src/search/ga_paper.c,
 * src/search/ga_improved.c) and listed by name in the table of algorithms.h.
 * Callers drive any of them through a handle, one generation at a time, so
 * a checkpoint can be taken between generations:
 *
 *   const mgOptimiserClass *cls = mgAlgorithms_find("paper");
 *   mgOptimiser *opt;  mgOptimiser_create(cls, &def, eval, user, &opt, &err);
 *   while (!mgOptimiser_done(opt)) mgOptimiser_step(opt, &report, &err);
 *   mgOptimiser_best(opt, &best, &fitness);  mgOptimiser_free(opt);
 *
 * Every class keeps the shape of the paper's micro-GA (5 members; the
 * operators of ga.h) but breeds as it likes. Its save and load cover every
 * field that changes between generations, as state-document lines under
 * the class's own prefix (statedoc.h), so a loaded run continues exactly
 * as the saved one would have. */
#ifndef MICROGA_OPTIMISER_H
#define MICROGA_OPTIMISER_H

#include <stdio.h>

#include "microga/ga.h"
#include "microga/statedoc.h"

typedef struct mgOptimiserCounters {
  long evaluations; /* fitness requests so far (cache hits included) */
  int generation;   /* generations completed */
  int restarts;     /* cycle ends / restarts so far */
} mgOptimiserCounters;

typedef struct mgOptimiserClass {
  const char *name;        /* --algorithm NAME, the summary's and the checkpoint's "algorithm" */
  const char *prefix;      /* of its state lines ("ga."); its fields "pop", "fit", "best",
                              "best_fit" and "evaluations" are the ones checkpoints check */
  int geodesic;            /* its evaluator should score the geodesic distance (distfield.h) */
  int default_generations; /* budget without --generations; 0 = cycles x generations_per_cycle */
  /* def is valid (mgGa_validate); seeds the RNG and draws the initial
   * population (evaluated in the first step); keeps the evaluator */
  int (*create)(const mgGaDef *def, mgGaEvaluateFn evaluate, void *user, void **state,
                mgError *err);
  void (*destroy)(void *state);
  /* one generation; -1 when the evaluator failed or the run is done */
  int (*step)(void *state, mgGaReport *report, mgError *err);
  int (*done)(const void *state);
  void (*best)(const void *state, mgChromosome *best, double *fitness); /* either may be NULL */
  void (*counters)(const void *state, mgOptimiserCounters *c);
  /* the 5 members, their fitness and known flags; any pointer may be NULL */
  void (*population)(const void *state, mgChromosome *pop, double *fitness, int *known);
  void (*save)(const void *state, FILE *fp);
  /* the saved fields into a state created from the same definition; the
   * state is unchanged on error (MG_EXIT_INPUT "path:line:") */
  int (*load)(void *state, mgStateDoc *doc, mgError *err);
} mgOptimiserClass;

typedef struct mgOptimiser mgOptimiser;

/* validates def and creates cls's state */
int mgOptimiser_create(const mgOptimiserClass *cls, const mgGaDef *def, mgGaEvaluateFn evaluate,
                       void *user, mgOptimiser **out, mgError *err);
void mgOptimiser_free(mgOptimiser *opt);
const mgOptimiserClass *mgOptimiser_class(const mgOptimiser *opt);
/* one generation; fills report when not NULL. -1 when the evaluator failed
 * (the state is then unusable) or when the run is already done */
int mgOptimiser_step(mgOptimiser *opt, mgGaReport *report, mgError *err);
/* 1 once the budget is spent or (stop_at_goal) the goal was reached */
int mgOptimiser_done(const mgOptimiser *opt);
/* steps until done, calling progress (when not NULL) after each generation */
int mgOptimiser_run(mgOptimiser *opt, void (*progress)(void *user, const mgGaReport *r),
                    void *user, mgError *err);
/* the best chromosome so far and its fitness (earliest found wins ties) */
void mgOptimiser_best(const mgOptimiser *opt, mgChromosome *best, double *fitness);
mgOptimiserCounters mgOptimiser_counters(const mgOptimiser *opt);
void mgOptimiser_population(const mgOptimiser *opt, mgChromosome *pop, double *fitness,
                            int *known);
/* mgGa_populationDiversity of the current population */
double mgOptimiser_diversity(const mgOptimiser *opt);
/* the class's state lines, and back (see mgOptimiserClass) */
void mgOptimiser_save(const mgOptimiser *opt, FILE *fp);
int mgOptimiser_load(mgOptimiser *opt, mgStateDoc *doc, mgError *err);
/* the generation budget of def for cls (default_generations, else the product) */
int mgOptimiser_budget(const mgOptimiserClass *cls, const mgGaDef *def);

#endif
