/* The optimiser handle (see include/microga/optimiser.h): a class and its
 * state; every call goes through the class's function table. */
#include "microga/optimiser.h"

#include <stdlib.h>

struct mgOptimiser {
  const mgOptimiserClass *cls;
  void *state;
  int nbits; /* chromosome length, for the diversity measure */
};

int mgOptimiser_create(const mgOptimiserClass *cls, const mgGaDef *def, mgGaEvaluateFn evaluate,
                       void *user, mgOptimiser **out, mgError *err) {
  *out = NULL;
  if (!cls) return mgError_set(err, MG_EXIT_USAGE, "no optimiser algorithm given");
  if (mgGa_validate(def, err) != 0) return -1;
  if (!evaluate) return mgError_set(err, MG_EXIT_RUNTIME, "the optimiser needs an evaluator");
  mgOptimiser *opt = calloc(1, sizeof *opt);
  if (!opt) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  opt->cls = cls;
  opt->nbits = mgCodec_bits(&def->codec);
  if (cls->create(def, evaluate, user, &opt->state, err) != 0) {
    free(opt);
    return -1;
  }
  *out = opt;
  return 0;
}

void mgOptimiser_free(mgOptimiser *opt) {
  if (!opt) return;
  opt->cls->destroy(opt->state);
  free(opt);
}

const mgOptimiserClass *mgOptimiser_class(const mgOptimiser *opt) { return opt->cls; }

int mgOptimiser_step(mgOptimiser *opt, mgGaReport *report, mgError *err) {
  if (opt->cls->done(opt->state))
    return mgError_set(err, MG_EXIT_RUNTIME, "the optimiser run is already finished");
  return opt->cls->step(opt->state, report, err);
}

int mgOptimiser_done(const mgOptimiser *opt) { return opt->cls->done(opt->state); }

int mgOptimiser_run(mgOptimiser *opt, void (*progress)(void *user, const mgGaReport *r),
                    void *user, mgError *err) {
  while (!mgOptimiser_done(opt)) {
    mgGaReport r;
    if (mgOptimiser_step(opt, &r, err) != 0) return -1;
    if (progress) progress(user, &r);
  }
  return 0;
}

void mgOptimiser_best(const mgOptimiser *opt, mgChromosome *best, double *fitness) {
  opt->cls->best(opt->state, best, fitness);
}

mgOptimiserCounters mgOptimiser_counters(const mgOptimiser *opt) {
  mgOptimiserCounters c = {0, 0, 0};
  opt->cls->counters(opt->state, &c);
  return c;
}

void mgOptimiser_population(const mgOptimiser *opt, mgChromosome *pop, double *fitness,
                            int *known) {
  opt->cls->population(opt->state, pop, fitness, known);
}

double mgOptimiser_diversity(const mgOptimiser *opt) {
  mgChromosome pop[MG_GA_POPULATION];
  opt->cls->population(opt->state, pop, NULL, NULL);
  return mgGa_populationDiversity(pop, opt->nbits);
}

void mgOptimiser_save(const mgOptimiser *opt, FILE *fp) { opt->cls->save(opt->state, fp); }

int mgOptimiser_load(mgOptimiser *opt, mgStateDoc *doc, mgError *err) {
  return opt->cls->load(opt->state, doc, err);
}

int mgOptimiser_budget(const mgOptimiserClass *cls, const mgGaDef *def) {
  if (def->generations > 0) return def->generations;
  if (cls->default_generations > 0) return cls->default_generations;
  return def->cycles * def->generations_per_cycle;
}
