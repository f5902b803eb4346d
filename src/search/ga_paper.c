/* The paper's micro-GA (--algorithm paper; its Algorithm 3) as an explicit state machine.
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
#include "ga_paper.h"

#include "microga/statedoc.h"

#include <limits.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define MG_GA_CHILDREN 10                   /* pairs of 5 */
#define MG_GA_POOL (MG_GA_POPULATION + MG_GA_CHILDREN)
#define MG_GA_KEEP 2                        /* elites kept at a cycle end */
#define MG_GA_SERIAL_LOW 6                  /* the paper's crossover range 6..23 */
#define MG_GA_SERIAL_HIGH 23

_Static_assert(MG_GA_POOL <= MG_GA_POOL_MAX, "the shared operators rank at most 15");

typedef struct Paper {
  mgGaDef def;
  mgGaTrack track;                  /* evaluator, evaluations, best so far */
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
  int reached;                      /* stop_at_goal fired */
  /* scratch for one generation */
  mgChromosome pool[MG_GA_POOL];
  double pool_fit[MG_GA_POOL];
} Paper;

int mgGa_serial(int cycle, int generation_in_cycle, int block_bits) {
  int s = ((cycle + 1) % 2 == 0) ? MG_GA_SERIAL_LOW + generation_in_cycle
                                 : MG_GA_SERIAL_HIGH - generation_in_cycle;
  /* beyond the paper's 10 generations a cycle would leave 6..23: keep it there */
  if (s < MG_GA_SERIAL_LOW) s = MG_GA_SERIAL_LOW;
  if (s > MG_GA_SERIAL_HIGH) s = MG_GA_SERIAL_HIGH;
  if (s > block_bits) s = block_bits;
  return s;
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
  mgGa_mutate(child, rate, rng);
}

static int paperCreate(const mgGaDef *def, mgGaEvaluateFn evaluate, void *user, void **state,
                       mgError *err) {
  Paper *ga = calloc(1, sizeof *ga);
  if (!ga) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  ga->def = *def;
  mgGaTrack_init(&ga->track, evaluate, user);
  ga->nbits = mgCodec_bits(&def->codec);
  ga->block_bits = def->codec.turn_bits + def->codec.advance_bits;
  ga->rate = mgGa_mutationRate(def);
  ga->total = mgGa_totalGenerations(def);
  mgRng_seed(&ga->rng, def->seed);
  for (int i = 0; i < MG_GA_POPULATION; i++)
    mgGa_randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
  *state = ga;
  return 0;
}

static void paperDestroy(void *state) { free(state); }

static int paperDone(const void *state) {
  const Paper *ga = state;
  return ga->track.broken || ga->reached || ga->generation >= ga->total;
}

static int paperStep(void *state, mgGaReport *report, mgError *err) {
  Paper *ga = state;
  if (paperDone(ga)) return mgError_set(err, MG_EXIT_RUNTIME, "the GA run is already finished");
  const int nblocks = ga->def.codec.moves;

  /* evaluate members whose fitness is unknown (initial population, noise) */
  int fresh_idx[MG_GA_POPULATION];
  if (mgGaTrack_evaluateUnknown(&ga->track, ga->pop, ga->fit, ga->known, fresh_idx, err) < 0)
    return -1;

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
  if (mgGaTrack_evaluate(&ga->track, &ga->pool[MG_GA_POPULATION], MG_GA_CHILDREN,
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
  r.best = ga->track.best_fit;
  r.mean = mean;
  r.diversity = mgGa_populationDiversity(ga->pop, ga->nbits);

  ga->generation++;
  ga->gic++;
  if (ga->def.stop_at_goal && ga->track.best_fit <= ga->def.goal_tolerance_m) ga->reached = 1;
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
    if (!paperDone(ga))
      for (int i = MG_GA_KEEP; i < MG_GA_POPULATION; i++) {
        mgGa_randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
        ga->known[i] = 0;
      }
  }
  r.evaluations = ga->track.evaluations;
  if (report) *report = r;
  return 0;
}

static void paperBest(const void *state, mgChromosome *best, double *fitness) {
  const Paper *ga = state;
  if (best) *best = ga->track.best;
  if (fitness) *fitness = ga->track.best_fit;
}

static void paperCounters(const void *state, mgOptimiserCounters *c) {
  const Paper *ga = state;
  c->evaluations = ga->track.evaluations;
  c->generation = ga->generation;
  c->restarts = ga->cycle;
}

static void paperPopulation(const void *state, mgChromosome *pop, double *fitness, int *known) {
  const Paper *ga = state;
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    if (pop) pop[i] = ga->pop[i];
    if (fitness) fitness[i] = ga->fit[i];
    if (known) known[i] = ga->known[i];
  }
}

/* checkpoint state: every field that changes between generations (the
 * definition, evaluator and derived sizes come from paperCreate) */
static const mgStateField kPaperState[] = {
    {"rng", MG_STATE_RNG, offsetof(Paper, rng), 1, 0, 0},
    {"pop", MG_STATE_CHROM, offsetof(Paper, pop), MG_GA_POPULATION, 0, 0},
    {"fit", MG_STATE_DOUBLE, offsetof(Paper, fit), MG_GA_POPULATION, 0, 0},
    {"known", MG_STATE_INT, offsetof(Paper, known), MG_GA_POPULATION, 0, 1},
    {"generation", MG_STATE_INT, offsetof(Paper, generation), 1, 0, INT_MAX},
    {"cycle", MG_STATE_INT, offsetof(Paper, cycle), 1, 0, INT_MAX},
    {"gic", MG_STATE_INT, offsetof(Paper, gic), 1, 0, INT_MAX},
    {"evaluations", MG_STATE_LONG, offsetof(Paper, track.evaluations), 1, 0, LONG_MAX},
    {"best", MG_STATE_CHROM, offsetof(Paper, track.best), 1, 0, 0},
    {"best_fit", MG_STATE_DOUBLE, offsetof(Paper, track.best_fit), 1, 0, 0},
    {"have_best", MG_STATE_INT, offsetof(Paper, track.have_best), 1, 0, 1},
    {"reached", MG_STATE_INT, offsetof(Paper, reached), 1, 0, 1},
};
#define PAPER_NSTATE ((int)(sizeof kPaperState / sizeof kPaperState[0]))

static void paperSave(const void *state, FILE *fp) {
  mgState_write(fp, "ga.", kPaperState, PAPER_NSTATE, state);
}

static int paperLoad(void *state, mgStateDoc *doc, mgError *err) {
  Paper *ga = state;
  return mgState_readState(doc, "ga.", kPaperState, PAPER_NSTATE, ga->nbits, ga, sizeof *ga,
                           offsetof(Paper, generation), offsetof(Paper, total), err);
}

const mgOptimiserClass mgGaPaper_class = {
    .name = "paper",
    .prefix = "ga.",
    .geodesic = 0,
    .default_generations = 0, /* 30 cycles of --cycle */
    .create = paperCreate,
    .destroy = paperDestroy,
    .step = paperStep,
    .done = paperDone,
    .best = paperBest,
    .counters = paperCounters,
    .population = paperPopulation,
    .save = paperSave,
    .load = paperLoad,
};
