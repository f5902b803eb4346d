/* The paper's micro-GA (its Algorithm 3) as an explicit state machine.
 *
 * One generation, population P of 5 with known fitness (after the first
 * evaluation):
 *
 *   rank P ──> r0 r1 r2 r3 r4        (stable: fitness, then index)
 *   pairs (a < b) in rank order ──> 10 children, dominant = r_a
 *       child = r_a; serial bits of block `fragment` and serial bits of a
 *       second random block come from r_b; then per-bit mutation
 *   evaluate the 10 ──> rank the 15 (parents first, then children in pair order)
 *   self-regulation ──> best, best bitwise-distinct, 3 random others
 *   end of cycle: keep those first 2, replace 3 with random chromosomes
 *
 * Random draws happen in a fixed order (fragment, then per child: block
 * positions, second block, its positions, mutation; then the 3 selection
 * draws; then noise), so a seed fixes the whole run regardless of how the
 * evaluator computes fitness. */
#include "microga/ga.h"

#include "ga_improved.h"
#include "microga/checkpoint.h"

#include <float.h>
#include <limits.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MG_GA_CHILDREN 10                   /* pairs of 5 */
#define MG_GA_POOL (MG_GA_POPULATION + MG_GA_CHILDREN)
#define MG_GA_KEEP 2                        /* elites kept at a cycle end */
#define MG_GA_SERIAL_LOW 6                  /* the paper's crossover range 6..23 */
#define MG_GA_SERIAL_HIGH 23

struct mgGa {
  mgGaImp *imp;                     /* MG_GA_MICROGA: every call forwards here */
  mgGaDef def;
  mgGaEvaluateFn evaluate;
  void *user;
  mgRng rng;
  int nbits;
  int block_bits;
  double rate;                      /* mutation probability per bit */
  int total;                        /* generation budget */
  mgChromosome pop[MG_GA_POPULATION];
  double fit[MG_GA_POPULATION];
  int known[MG_GA_POPULATION];
  int generation;                   /* generations completed */
  int cycle;                        /* current cycle (0-based) */
  int gic;                          /* generations completed in the current cycle */
  long evaluations;
  mgChromosome best;
  double best_fit;
  int have_best;
  int reached;                      /* stop_at_goal fired */
  int broken;                       /* the evaluator failed */
  /* scratch for one generation */
  mgChromosome pool[MG_GA_POOL];
  double pool_fit[MG_GA_POOL];
};

mgGaDef mgGa_defaultDef(void) {
  mgGaDef d;
  memset(&d, 0, sizeof d);
  d.algorithm = MG_GA_PAPER;
  d.population = MG_GA_POPULATION;
  d.cycles = 30;
  d.generations_per_cycle = 10;
  d.generations = 0;
  d.codec = mgCodec_default();
  d.mutation_rate = -1.0;
  d.collision_penalty_radii = 3.0;
  d.restart = MG_GA_RESTART_NONE;
  d.diversity_min = 0.05;
  d.stop_at_goal = 0;
  d.goal_tolerance_m = 0.2;
  d.seed = 0;
  return d;
}

int mgGa_totalGenerations(const mgGaDef *def) {
  if (def->generations > 0) return def->generations;
  return def->cycles * def->generations_per_cycle;
}

int mgGa_validate(const mgGaDef *def, mgError *err) {
  if (def->algorithm != MG_GA_PAPER && def->algorithm != MG_GA_MICROGA)
    return mgError_set(err, MG_EXIT_USAGE, "unknown algorithm %d", (int)def->algorithm);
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
  return 0;
}

int mgGa_serial(int cycle, int generation_in_cycle, int block_bits) {
  int s = ((cycle + 1) % 2 == 0) ? MG_GA_SERIAL_LOW + generation_in_cycle
                                 : MG_GA_SERIAL_HIGH - generation_in_cycle;
  /* beyond the paper's 10 generations a cycle would leave 6..23: keep it there */
  if (s < MG_GA_SERIAL_LOW) s = MG_GA_SERIAL_LOW;
  if (s > MG_GA_SERIAL_HIGH) s = MG_GA_SERIAL_HIGH;
  if (s > block_bits) s = block_bits;
  return s;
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

static void randomChromosome(mgRng *rng, int nbits, mgChromosome *c) {
  c->nbits = nbits;
  for (int i = 0; i < nbits; i++) c->bit[i] = (uint8_t)(mgRng_next(rng) >> 63);
}

/* copies serial distinct random positions of block from src into child
 * (partial Fisher-Yates over the block's positions) */
static void takeBits(const mgChromosome *src, int block, int block_bits, int serial, mgRng *rng,
                     mgChromosome *child) {
  int pos[MG_CHROM_MAX];
  for (int i = 0; i < block_bits; i++) pos[i] = i;
  for (int i = 0; i < serial; i++) {
    int j = i + (int)mgRng_below(rng, (uint64_t)(block_bits - i));
    int t = pos[i];
    pos[i] = pos[j];
    pos[j] = t;
    int at = block * block_bits + pos[i];
    child->bit[at] = src->bit[at];
  }
}

void mgGa_crossover(const mgChromosome *dominant, const mgChromosome *other, int block_bits,
                    int nblocks, int fragment, int serial, double rate, mgRng *rng,
                    mgChromosome *child, int *second) {
  *child = *dominant;
  if (serial > block_bits) serial = block_bits;
  takeBits(other, fragment, block_bits, serial, rng, child);
  int b2 = fragment;
  if (nblocks > 1) {
    /* a block other than the first, uniformly */
    b2 = (int)mgRng_below(rng, (uint64_t)(nblocks - 1));
    if (b2 >= fragment) b2++;
  }
  takeBits(other, b2, block_bits, serial, rng, child);
  if (second) *second = b2;
  if (rate > 0.0)
    for (int i = 0; i < child->nbits; i++)
      if (mgRng_double(rng) < rate) child->bit[i] ^= 1u;
}

void mgGa_selfRegulate(const mgChromosome *ranked, int n, mgRng *rng, int chosen[5]) {
  int taken[MG_GA_POOL] = {0};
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
    int cand[MG_GA_POOL], ncand = 0;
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
  mgChromosome ranked[MG_GA_POOL];
  double ranked_fit[MG_GA_POOL];
  int order[MG_GA_POOL], chosen[MG_GA_POPULATION];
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

int mgGa_create(const mgGaDef *def, mgGaEvaluateFn evaluate, void *user, mgGa **out,
                mgError *err) {
  *out = NULL;
  if (mgGa_validate(def, err) != 0) return -1;
  if (!evaluate) return mgError_set(err, MG_EXIT_RUNTIME, "the GA needs an evaluator");
  mgGa *ga = calloc(1, sizeof *ga);
  if (!ga) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  ga->def = *def;
  if (def->algorithm == MG_GA_MICROGA && mgGaImp_create(def, evaluate, user, &ga->imp, err) != 0) {
    free(ga);
    return -1;
  }
  ga->evaluate = evaluate;
  ga->user = user;
  ga->nbits = mgCodec_bits(&def->codec);
  ga->block_bits = def->codec.turn_bits + def->codec.advance_bits;
  ga->rate = def->mutation_rate < 0.0 ? 1.0 / ga->nbits : def->mutation_rate;
  ga->total = mgGa_totalGenerations(def);
  ga->best_fit = DBL_MAX;
  mgRng_seed(&ga->rng, def->seed);
  for (int i = 0; i < MG_GA_POPULATION; i++) randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
  *out = ga;
  return 0;
}

void mgGa_free(mgGa *ga) {
  if (ga) mgGaImp_free(ga->imp);
  free(ga);
}

/* evaluates n chromosomes, sanitises the answers and tracks the best */
int mgGa_evaluateTracked(mgGaEvaluateFn evaluate, void *user, const mgChromosome *c, int n,
                         double *fit, long *evaluations, mgChromosome *best, double *best_fit,
                         int *have_best, mgError *err) {
  if (n == 0) return 0;
  if (evaluate(user, c, n, fit, err) != 0) return -1;
  *evaluations += n;
  for (int i = 0; i < n; i++) {
    if (!isfinite(fit[i])) fit[i] = DBL_MAX; /* an evaluator bug must not poison ranking */
    if (!*have_best || fit[i] < *best_fit) {
      *best = c[i];
      *best_fit = fit[i];
      *have_best = 1;
    }
  }
  return 0;
}

double mgGa_populationDiversity(const mgChromosome *pop, int nbits) {
  long differ = 0;
  for (int i = 1; i < MG_GA_POPULATION; i++)
    for (int b = 0; b < nbits; b++) differ += pop[i].bit[b] != pop[0].bit[b];
  return (double)differ / ((double)(MG_GA_POPULATION - 1) * nbits);
}

static int evaluateBatch(mgGa *ga, const mgChromosome *c, int n, double *fit, mgError *err) {
  if (mgGa_evaluateTracked(ga->evaluate, ga->user, c, n, fit, &ga->evaluations, &ga->best,
                           &ga->best_fit, &ga->have_best, err) == 0)
    return 0;
  ga->broken = 1;
  return -1;
}

double mgGa_diversity(const mgGa *ga) {
  if (ga->imp) return mgGaImp_diversity(ga->imp);
  return mgGa_populationDiversity(ga->pop, ga->nbits);
}

int mgGa_done(const mgGa *ga) {
  if (ga->imp) return mgGaImp_done(ga->imp);
  return ga->broken || ga->reached || ga->generation >= ga->total;
}

int mgGa_step(mgGa *ga, mgGaReport *report, mgError *err) {
  if (ga->imp) return mgGaImp_step(ga->imp, report, err);
  if (mgGa_done(ga)) return mgError_set(err, MG_EXIT_RUNTIME, "the GA run is already finished");
  const int nblocks = ga->def.codec.moves;

  /* evaluate members whose fitness is unknown (initial population, noise) */
  mgChromosome fresh[MG_GA_POPULATION];
  double fresh_fit[MG_GA_POPULATION];
  int fresh_idx[MG_GA_POPULATION], nfresh = 0;
  for (int i = 0; i < MG_GA_POPULATION; i++)
    if (!ga->known[i]) {
      fresh_idx[nfresh] = i;
      fresh[nfresh++] = ga->pop[i];
    }
  if (evaluateBatch(ga, fresh, nfresh, fresh_fit, err) != 0) return -1;
  for (int k = 0; k < nfresh; k++) {
    ga->fit[fresh_idx[k]] = fresh_fit[k];
    ga->known[fresh_idx[k]] = 1;
  }

  /* rank the parents; they open the pool of 15 in rank order */
  int order[MG_GA_POOL];
  mgGa_rank(ga->fit, MG_GA_POPULATION, order);
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    ga->pool[i] = ga->pop[order[i]];
    ga->pool_fit[i] = ga->fit[order[i]];
  }

  const int serial = mgGa_serial(ga->cycle, ga->gic, ga->block_bits);
  const int fragment = (int)mgRng_below(&ga->rng, (uint64_t)nblocks);
  int c = MG_GA_POPULATION;
  for (int a = 0; a < MG_GA_POPULATION; a++)
    for (int b = a + 1; b < MG_GA_POPULATION; b++, c++)
      mgGa_crossover(&ga->pool[a], &ga->pool[b], ga->block_bits, nblocks, fragment, serial,
                     ga->rate, &ga->rng, &ga->pool[c], NULL);
  if (evaluateBatch(ga, &ga->pool[MG_GA_POPULATION], MG_GA_CHILDREN,
                    &ga->pool_fit[MG_GA_POPULATION], err) != 0)
    return -1;

  /* rank the 15 and self-regulate back to 5 */
  double mean = mgGa_regulate(ga->pool, ga->pool_fit, MG_GA_POOL, &ga->rng, ga->pop, ga->fit);
  for (int i = 0; i < MG_GA_POPULATION; i++) ga->known[i] = 1;

  mgGaReport r;
  memset(&r, 0, sizeof r);
  r.generation = ga->generation;
  r.cycle = ga->cycle;
  r.generation_in_cycle = ga->gic;
  r.serial = serial;
  r.fragment = fragment;
  r.best = ga->best_fit;
  r.mean = mean;
  r.diversity = mgGa_diversity(ga);

  ga->generation++;
  ga->gic++;
  if (ga->def.stop_at_goal && ga->best_fit <= ga->def.goal_tolerance_m) ga->reached = 1;
  int cycle_end = ga->gic >= ga->def.generations_per_cycle ||
                  (ga->def.restart == MG_GA_RESTART_DIVERSITY &&
                   r.diversity < ga->def.diversity_min);
  if (cycle_end) {
    r.cycle_ended = 1;
    ga->cycle++;
    ga->gic = 0;
    /* stochastic noise: self-regulation put the best and the best distinct
     * member first; keep them, draw 3 new (evaluated next generation, and
     * only if there is one) */
    if (!mgGa_done(ga))
      for (int i = MG_GA_KEEP; i < MG_GA_POPULATION; i++) {
        randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
        ga->known[i] = 0;
      }
  }
  r.evaluations = ga->evaluations;
  if (report) *report = r;
  return 0;
}

int mgGa_run(mgGa *ga, void (*progress)(void *user, const mgGaReport *r), void *user,
             mgError *err) {
  while (!mgGa_done(ga)) {
    mgGaReport r;
    if (mgGa_step(ga, &r, err) != 0) return -1;
    if (progress) progress(user, &r);
  }
  return 0;
}

void mgGa_best(const mgGa *ga, mgChromosome *best, double *fitness) {
  if (ga->imp) {
    mgGaImp_best(ga->imp, best, fitness);
    return;
  }
  if (best) *best = ga->best;
  if (fitness) *fitness = ga->best_fit;
}

long mgGa_evaluations(const mgGa *ga) {
  return ga->imp ? mgGaImp_evaluations(ga->imp) : ga->evaluations;
}

int mgGa_generation(const mgGa *ga) { return ga->imp ? mgGaImp_generation(ga->imp) : ga->generation; }

void mgGa_population(const mgGa *ga, mgChromosome *pop, double *fitness, int *known) {
  if (ga->imp) {
    mgGaImp_population(ga->imp, pop, fitness, known);
    return;
  }
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    if (pop) pop[i] = ga->pop[i];
    if (fitness) fitness[i] = ga->fit[i];
    if (known) known[i] = ga->known[i];
  }
}

/* checkpoint state: every field that changes between generations (the
 * definition, evaluator and derived sizes come from mgGa_create) */
static const mgStateField kGaState[] = {
    {"rng", MG_STATE_RNG, offsetof(mgGa, rng), 1, 0, 0},
    {"pop", MG_STATE_CHROM, offsetof(mgGa, pop), MG_GA_POPULATION, 0, 0},
    {"fit", MG_STATE_DOUBLE, offsetof(mgGa, fit), MG_GA_POPULATION, 0, 0},
    {"known", MG_STATE_INT, offsetof(mgGa, known), MG_GA_POPULATION, 0, 1},
    {"generation", MG_STATE_INT, offsetof(mgGa, generation), 1, 0, INT_MAX},
    {"cycle", MG_STATE_INT, offsetof(mgGa, cycle), 1, 0, INT_MAX},
    {"gic", MG_STATE_INT, offsetof(mgGa, gic), 1, 0, INT_MAX},
    {"evaluations", MG_STATE_LONG, offsetof(mgGa, evaluations), 1, 0, LONG_MAX},
    {"best", MG_STATE_CHROM, offsetof(mgGa, best), 1, 0, 0},
    {"best_fit", MG_STATE_DOUBLE, offsetof(mgGa, best_fit), 1, 0, 0},
    {"have_best", MG_STATE_INT, offsetof(mgGa, have_best), 1, 0, 1},
    {"reached", MG_STATE_INT, offsetof(mgGa, reached), 1, 0, 1},
};

void mgGa_saveState(const mgGa *ga, FILE *fp) {
  if (ga->imp) {
    mgGaImp_saveState(ga->imp, fp);
    return;
  }
  mgState_write(fp, "ga.", kGaState, (int)(sizeof kGaState / sizeof kGaState[0]), ga);
}

int mgGa_loadState(mgGa *ga, mgStateDoc *doc, mgError *err) {
  if (ga->imp) return mgGaImp_loadState(ga->imp, doc, err);
  mgGa tmp = *ga; /* ga stays as it was when a value is bad */
  if (mgState_read(doc, "ga.", kGaState, (int)(sizeof kGaState / sizeof kGaState[0]), ga->nbits,
                   &tmp, err) != 0)
    return -1;
  if (tmp.generation > tmp.total)
    return mgState_fail(doc, "ga.generation", "beyond the run's generation budget", err);
  *ga = tmp;
  return 0;
}
