/* Micro-GA building blocks shared by every algorithm (see
 * include/microga/ga.h). Random draws happen in a fixed order inside each
 * operator, so an algorithm that calls them in a fixed order is fixed by
 * its seed whatever the evaluator does. */
#include "microga/ga.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "microga/fitness.h"

mgGaDef mgGa_defaultDef(void) {
  mgGaDef d;
  memset(&d, 0, sizeof d);
  d.population = MG_GA_POPULATION;
  d.cycles = 30;
  d.generations_per_cycle = 10;
  d.generations = 0;
  d.codec = mgCodec_default();
  d.mutation_rate = -1.0;
  d.collision_penalty_radii = MG_FITNESS_COLLISION_PENALTY_RADII;
  d.restart = MG_GA_RESTART_NONE;
  d.diversity_min = 0.05;
  d.stop_at_goal = 0;
  d.goal_tolerance_m = 0.2;
  d.seed = 0;
  d.route = NULL;
  return d;
}

int mgGa_totalGenerations(const mgGaDef *def) {
  if (def->generations > 0) return def->generations;
  return def->cycles * def->generations_per_cycle;
}

int mgGa_validate(const mgGaDef *def, mgError *err) {
  if (def->population != MG_GA_POPULATION)
    return mgError_set(err, MG_EXIT_USAGE, "the micro-GA population must be %d",
                       MG_GA_POPULATION);
  if (def->generations_per_cycle < 1)
    return mgError_set(err, MG_EXIT_USAGE, "generations per cycle must be at least 1");
  if (def->generations < 0 || (def->generations == 0 && def->cycles < 1))
    return mgError_set(err, MG_EXIT_USAGE, "the run needs at least one generation");
  if (mgCodec_validate(&def->codec, err) != 0) return -1;
  if (def->mutation_rate > 1.0 || isnan(def->mutation_rate))
    return mgError_set(err, MG_EXIT_USAGE, "mutation rate must be at most 1");
  if (!(def->diversity_min >= 0.0 && def->diversity_min <= 1.0))
    return mgError_set(err, MG_EXIT_USAGE, "diversity threshold must be in [0, 1]");
  if (def->stop_at_goal && !(def->goal_tolerance_m > 0.0))
    return mgError_set(err, MG_EXIT_USAGE, "goal tolerance must be positive");
  if (def->route && def->route->nbits != mgCodec_bits(&def->codec))
    return mgError_set(err, MG_EXIT_USAGE, "the route has %d bits, the codec %d",
                       def->route->nbits, mgCodec_bits(&def->codec));
  return 0;
}

double mgGa_mutationRate(const mgGaDef *def) {
  return def->mutation_rate < 0.0 ? 1.0 / mgCodec_bits(&def->codec) : def->mutation_rate;
}

void mgGa_randomChromosome(mgRng *rng, int nbits, mgChromosome *c) {
  c->nbits = nbits;
  for (int i = 0; i < nbits; i++) c->bit[i] = (uint8_t)(mgRng_next(rng) >> 63);
}

void mgGa_mutate(mgChromosome *c, double rate, mgRng *rng) {
  if (rate <= 0.0) return;
  for (int i = 0; i < c->nbits; i++)
    if (mgRng_double(rng) < rate) c->bit[i] ^= 1u;
}

void mgGa_rank(const double *fitness, int n, int *order) {
  /* insertion sort: n <= 15, stable, so equal fitness keeps index order */
  for (int i = 0; i < n; i++) order[i] = i;
  for (int i = 1; i < n; i++) {
    int k = order[i], j = i - 1;
    while (j >= 0 && fitness[order[j]] > fitness[k]) {
      order[j + 1] = order[j];
      j--;
    }
    order[j + 1] = k;
  }
}

static int sameBits(const mgChromosome *a, const mgChromosome *b) {
  return a->nbits == b->nbits && memcmp(a->bit, b->bit, (size_t)a->nbits) == 0;
}

void mgGa_selfRegulate(const mgChromosome *ranked, int n, mgRng *rng, int chosen[5]) {
  int taken[MG_GA_POOL_MAX] = {0};
  int nchosen = 0;
  chosen[nchosen++] = 0;
  taken[0] = 1;
  int second = n > 1 ? 1 : 0;
  for (int j = 1; j < n; j++)
    if (!sameBits(&ranked[j], &ranked[0])) {
      second = j;
      break;
    }
  chosen[nchosen++] = second;
  taken[second] = 1;
  while (nchosen < MG_GA_POPULATION) {
    int cand[MG_GA_POOL_MAX], ncand = 0;
    /* genetic drift: prefer candidates unlike every member chosen so far */
    for (int j = 0; j < n; j++) {
      if (taken[j]) continue;
      int distinct = 1;
      for (int k = 0; k < nchosen && distinct; k++)
        if (sameBits(&ranked[j], &ranked[chosen[k]])) distinct = 0;
      if (distinct) cand[ncand++] = j;
    }
    if (ncand == 0)
      for (int j = 0; j < n; j++)
        if (!taken[j]) cand[ncand++] = j;
    if (ncand == 0) break; /* n < 5: cannot happen with 15 candidates */
    int pick = cand[mgRng_below(rng, (uint64_t)ncand)];
    chosen[nchosen++] = pick;
    taken[pick] = 1;
  }
}

double mgGa_regulate(const mgChromosome *cand, const double *cand_fit, int n, mgRng *rng,
                     mgChromosome pop[5], double fit[5]) {
  mgChromosome ranked[MG_GA_POOL_MAX];
  double ranked_fit[MG_GA_POOL_MAX];
  int order[MG_GA_POOL_MAX], chosen[MG_GA_POPULATION];
  /* fewer than 5 cannot fill the population (self-regulation would leave
   * chosen[] short): the callers always rank 15 */
  if (n < MG_GA_POPULATION || n > MG_GA_POOL_MAX) return NAN;
  mgGa_rank(cand_fit, n, order);
  for (int i = 0; i < n; i++) {
    ranked[i] = cand[order[i]];
    ranked_fit[i] = cand_fit[order[i]];
  }
  mgGa_selfRegulate(ranked, n, rng, chosen);
  double sum = 0.0;
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    pop[i] = ranked[chosen[i]];
    fit[i] = ranked_fit[chosen[i]];
    sum += fit[i];
  }
  return sum / MG_GA_POPULATION;
}

double mgGa_populationDiversity(const mgChromosome *pop, int nbits) {
  long differ = 0;
  for (int i = 1; i < MG_GA_POPULATION; i++)
    for (int b = 0; b < nbits; b++) differ += pop[i].bit[b] != pop[0].bit[b];
  return (double)differ / ((double)(MG_GA_POPULATION - 1) * nbits);
}

void mgGaTrack_init(mgGaTrack *t, mgGaEvaluateFn evaluate, void *user) {
  memset(t, 0, sizeof *t);
  t->evaluate = evaluate;
  t->user = user;
  t->best_fit = DBL_MAX;
}

int mgGaTrack_evaluate(mgGaTrack *t, const mgChromosome *c, int n, double *fit, mgError *err) {
  if (n == 0) return 0;
  if (t->evaluate(t->user, c, n, fit, err) != 0) {
    t->broken = 1;
    return -1;
  }
  t->evaluations += n;
  for (int i = 0; i < n; i++) {
    if (!isfinite(fit[i])) fit[i] = DBL_MAX; /* an evaluator bug must not poison ranking */
    if (!t->have_best || fit[i] < t->best_fit) {
      t->best = c[i];
      t->best_fit = fit[i];
      t->have_best = 1;
    }
  }
  return 0;
}

int mgGaTrack_evaluateUnknown(mgGaTrack *t, const mgChromosome pop[5], double fit[5],
                              int known[5], int idx[5], mgError *err) {
  mgChromosome fresh[MG_GA_POPULATION];
  double fresh_fit[MG_GA_POPULATION];
  int n = 0;
  for (int i = 0; i < MG_GA_POPULATION; i++)
    if (!known[i]) {
      idx[n] = i;
      fresh[n++] = pop[i];
    }
  if (mgGaTrack_evaluate(t, fresh, n, fresh_fit, err) != 0) return -1;
  for (int k = 0; k < n; k++) {
    fit[idx[k]] = fresh_fit[k];
    known[idx[k]] = 1;
  }
  return n;
}
