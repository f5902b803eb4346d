/* The improved micro-GA (--algorithm microga; see src/search/ga_improved.h).
 *
 * Same shape as the paper's (src/search/ga_paper.c): 5 individuals of 144-bit
 * binary chromosomes, 10 children a generation, the paper's ranking and
 * self-regulation (elitism + genetic drift), restarts with stochastic
 * noise. What changed, each for a measured reason (the decision log is in
 * docs/optimiser.md):
 *
 *   rank P ──> r0..r4
 *   children 0..5  gene-boundary crossover of pairs (r0,r1) (r0,r2) (r0,r3)
 *                  (r0,r4) (r1,r2) (r1,r3): whole genes from the other parent,
 *                  then the per-bit mutation (1/144, the authors' program's)
 *   children 6..9  local refinement of the anchor (the best initial plan,
 *                  then its best refinement so far). Child 6 compacts it:
 *                  a run of 1-2 moves that gets the robot least far (of two
 *                  drawn) is dropped, its turns folded into the next, later
 *                  moves shifted up, the freed last moves straight on with
 *                  any advance. Children 7..9 (and 6 for a one-move codec)
 *                  creep 1-3 genes by a normal step of sigma x range. The
 *                  best child replaces the anchor when better, sigma grows
 *                  x1.3 when one is and shrinks x0.85 when none is (a (1+4)
 *                  evolution strategy)
 *   rank the 15 ──> self-regulation ──> 5
 *   stall: neither the best nor the anchor 1 cm better for IMP_STALL
 *          generations ──> true restart: keep only the best, 4 random
 *          chromosomes, the anchor becomes the best of those 4 (not the
 *          plan that stalled), sigma reset
 *   budget: a run stops before a generation that would pass 10 x
 *          generations evaluations (restarts included; the first
 *          generation's 15 always run)
 *
 * The fitness comes from the caller's evaluator, which for this algorithm
 * scores the geodesic distance to the goal (distfield.h) instead of the
 * straight line. Random draws happen in a fixed order, so a seed fixes the
 * run whatever the evaluator does. */
#include "ga_improved.h"

#include "microga/statedoc.h"

#include <float.h>
#include <limits.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define IMP_CROSS 6            /* crossover children a generation */
#define IMP_REFINE 4           /* refinement children a generation */
#define IMP_CHILDREN (IMP_CROSS + IMP_REFINE)
#define IMP_POOL (MG_GA_POPULATION + IMP_CHILDREN)
#define IMP_TAKE 0.25          /* chance a gene comes from the other parent */
#define IMP_SIGMA0 0.1         /* initial refinement step, fraction of a gene's range */
#define IMP_SIGMA_MIN 0.002
#define IMP_SIGMA_MAX 0.3
#define IMP_SIGMA_UP 1.3
#define IMP_SIGMA_DOWN 0.85
#define IMP_STALL 25           /* generations without progress before a true restart */
#define IMP_GAIN_M 1e-4        /* a smaller gain of the anchor does not grow sigma (m) */
#define IMP_PROGRESS_M 0.01    /* progress: the best or the anchor 1 cm better than at the last progress */

static const int kPairs[IMP_CROSS][2] = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {1, 3}};

_Static_assert(IMP_POOL <= MG_GA_POOL_MAX, "the shared operators rank at most 15");

typedef struct mgGaImp {
  mgGaDef def;
  mgGaTrack track;             /* evaluator, evaluations, best so far */
  mgRng rng;
  int nbits, total;
  double rate;                 /* per-bit mutation probability */
  double sigma;                /* refinement step (fraction of range) */
  mgChromosome anchor;         /* the plan the refinement works on */
  double anchor_fit;
  int anchor_known;            /* 0 right after a restart: the best fresh member becomes it */
  mgChromosome pop[MG_GA_POPULATION];
  double fit[MG_GA_POPULATION];
  int known[MG_GA_POPULATION];
  int generation, restarts, since_restart, stall;
  int reached;
  long budget;                 /* evaluations a run may spend: IMP_CHILDREN x generations, >= 15 */
  double stall_best, stall_anchor; /* best_fit and anchor_fit at the last progress (m) */
  mgChromosome pool[IMP_POOL];
  double pool_fit[IMP_POOL];
} mgGaImp;

int mgGaImp_geneCrossover(const mgCodec *codec, const mgChromosome *dominant,
                          const mgChromosome *other, double take, mgRng *rng,
                          mgChromosome *child) {
  int ngenes = 2 * codec->moves, taken = 0;
  *child = *dominant;
  for (int g = 0; g < ngenes; g++)
    if (mgRng_double(rng) < take) {
      int first, nbits;
      mgCodec_geneSpan(codec, g, &first, &nbits);
      memcpy(&child->bit[first], &other->bit[first], (size_t)nbits);
      taken++;
    }
  if (taken == 0 && take > 0) {
    int g = (int)mgRng_below(rng, (uint64_t)ngenes), first, nbits;
    mgCodec_geneSpan(codec, g, &first, &nbits);
    memcpy(&child->bit[first], &other->bit[first], (size_t)nbits);
    taken = 1;
  }
  return taken;
}

void mgGaImp_creep(const mgCodec *codec, mgChromosome *c, int g, long delta) {
  int first, nbits;
  int turn = mgCodec_geneSpan(codec, g, &first, &nbits);
  long span = 1L << nbits, v = (long)mgChromosome_gene(c, first, nbits) + delta;
  if (turn) {
    v %= span;
    if (v < 0) v += span;
  } else {
    if (v < 0) v = 0;
    if (v > span - 1) v = span - 1;
  }
  mgCodec_setGene(codec, c, g, (uint32_t)v);
}

/* standard normal (Box-Muller; one draw of two uniforms) */
static double gaussian(mgRng *rng) {
  double u = 1.0 - mgRng_double(rng), v = mgRng_double(rng);
  return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

void mgGaImp_refine(const mgCodec *codec, const mgChromosome *best, double sigma, mgRng *rng,
                    mgChromosome *child) {
  int ngenes = 2 * codec->moves;
  *child = *best;
  int k = 1;
  while (k < 3 && mgRng_double(rng) < 0.33) k++;
  int picked[MG_CHROM_MAX / 2] = {0};
  if (k > ngenes) k = ngenes;
  for (int i = 0; i < k; i++) {
    int g = (int)mgRng_below(rng, (uint64_t)ngenes), first, nbits;
    while (picked[g]) g = (g + 1) % ngenes; /* distinct genes */
    picked[g] = 1;
    mgCodec_geneSpan(codec, g, &first, &nbits);
    double step = gaussian(rng) * sigma * (double)((1L << nbits) - 1);
    long delta = lround(step);
    if (delta == 0) delta = step < 0 ? -1 : 1; /* a refinement always moves */
    uint32_t before = mgChromosome_gene(child, first, nbits);
    mgGaImp_creep(codec, child, g, delta);
    /* an advance already at its limit moves back inside instead */
    if (mgChromosome_gene(child, first, nbits) == before) mgGaImp_creep(codec, child, g, -delta);
  }
}

/* gene g's value in its unit (deg or cm) */
static double geneValue(const mgCodec *codec, const mgChromosome *c, int g) {
  return mgCodec_level(codec, g, mgCodec_gene(codec, c, g));
}

/* the length (cm) of the straight line from the start to the end of moves
 * m..m+len-1 as the plan commands them (turns in place, straight advances) */
static double netAdvanceCm(const mgCodec *codec, const mgChromosome *c, int m, int len) {
  double heading = 0.0, x = 0.0, y = 0.0;
  for (int i = m; i < m + len; i++) {
    heading += geneValue(codec, c, 2 * i) * MG_PI / 180.0;
    double a = geneValue(codec, c, 2 * i + 1);
    x += a * cos(heading);
    y += a * sin(heading);
  }
  return hypot(x, y);
}

int mgGaImp_compact(const mgCodec *codec, const mgChromosome *src, double sigma, mgRng *rng,
                    mgChromosome *child, int *dropped) {
  int n = codec->moves, drop = -1, len = 0;
  *dropped = 0;
  if (n < 2) return -1;
  /* a tournament of two runs of 1 or 2 moves among moves 0..n-2: the run
   * that gets the robot least far is dropped (a short advance, or an
   * advance and its way back), so dead moves go first but any may go */
  double shortest = 0.0;
  for (int k = 0; k < 2; k++) {
    int l = n > 2 ? 1 + (int)mgRng_below(rng, 2) : 1;
    int m = (int)mgRng_below(rng, (uint64_t)(n - l));
    double d = netAdvanceCm(codec, src, m, l);
    if (drop < 0 || d < shortest) drop = m, len = l, shortest = d;
  }
  *child = *src;
  /* the dropped moves' turns are folded into the next turn, wrapped to the
   * shorter way round (+-180 deg): the heading after them is unchanged */
  double t = 0.0;
  for (int i = drop; i <= drop + len; i++) t += geneValue(codec, src, 2 * i);
  t = remainder(t, 360.0);
  int block = codec->turn_bits + codec->advance_bits;
  memmove(&child->bit[drop * block], &src->bit[(drop + len) * block],
          (size_t)((n - len - drop) * block));
  mgCodec_setGene(codec, child, 2 * drop, mgCodec_nearest(codec, 0, t));
  /* the freed last moves: about straight on, any length */
  double levels = (double)((1L << codec->turn_bits) - 1);
  uint32_t straight = mgCodec_nearest(codec, 0, 0.0);
  for (int j = n - len; j < n; j++) {
    mgCodec_setGene(codec, child, 2 * j, straight);
    mgGaImp_creep(codec, child, 2 * j, lround(gaussian(rng) * sigma * levels));
    mgCodec_setGene(codec, child, 2 * j + 1,
                    (uint32_t)mgRng_below(rng, 1ull << codec->advance_bits));
  }
  *dropped = len;
  return drop;
}

static int impCreate(const mgGaDef *def, mgGaEvaluateFn evaluate, void *user, void **state,
                     mgError *err) {
  mgGaImp *ga = calloc(1, sizeof *ga);
  if (!ga) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  ga->def = *def;
  mgGaTrack_init(&ga->track, evaluate, user);
  ga->nbits = mgCodec_bits(&def->codec);
  ga->rate = mgGa_mutationRate(def);
  ga->total = mgGa_totalGenerations(def);
  ga->sigma = IMP_SIGMA0;
  ga->anchor_known = 0;
  /* at least the first generation (its 5 initial plans and 10 children) */
  ga->budget = (long)IMP_CHILDREN * ga->total;
  if (ga->budget < MG_GA_POPULATION + IMP_CHILDREN) ga->budget = MG_GA_POPULATION + IMP_CHILDREN;
  ga->stall_best = ga->stall_anchor = DBL_MAX;
  mgRng_seed(&ga->rng, def->seed);
  for (int i = 0; i < MG_GA_POPULATION; i++)
    mgGa_randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
  /* drawn all the same, so the random stream is the same with or without */
  if (def->route && def->route->nbits == ga->nbits) ga->pop[MG_GA_POPULATION - 1] = *def->route;
  *state = ga;
  return 0;
}

static void impDestroy(void *state) { free(state); }

static int impDone(const void *state) {
  const mgGaImp *ga = state;
  if (ga->track.broken || ga->reached || ga->generation >= ga->total) return 1;
  /* the next step must fit in the budget: its fresh members and 10 children */
  long next = IMP_CHILDREN;
  for (int i = 0; i < MG_GA_POPULATION; i++) next += !ga->known[i];
  return ga->track.evaluations + next > ga->budget;
}

/* the 10 children after the 5 ranked parents in pool[]: 6 by gene
 * crossover and mutation, then 4 refinements of the anchor */
static void breed(mgGaImp *ga) {
  int c = MG_GA_POPULATION;
  for (int p = 0; p < IMP_CROSS; p++, c++) {
    mgChromosome *child = &ga->pool[c];
    mgGaImp_geneCrossover(&ga->def.codec, &ga->pool[kPairs[p][0]], &ga->pool[kPairs[p][1]],
                          IMP_TAKE, &ga->rng, child);
    mgGa_mutate(child, ga->rate, &ga->rng);
  }
  int dropped;
  /* the first refinement child compacts the anchor when it has a short
   * advance to drop, freeing its last move for the rest of the way */
  for (int k = 0; k < IMP_REFINE; k++, c++)
    if (k > 0 || mgGaImp_compact(&ga->def.codec, &ga->anchor, ga->sigma, &ga->rng, &ga->pool[c],
                                 &dropped) < 0)
      mgGaImp_refine(&ga->def.codec, &ga->anchor, ga->sigma, &ga->rng, &ga->pool[c]);
}

static void evolveAnchor(mgGaImp *ga) {
  /* (1+4) evolution strategy on the anchor: the best refinement replaces
   * it when better; the step size follows that success */
  int refined = 0;
  for (int k = IMP_POOL - IMP_REFINE; k < IMP_POOL; k++)
    if (ga->pool_fit[k] < ga->anchor_fit) {
      if (ga->pool_fit[k] < ga->anchor_fit - IMP_GAIN_M) refined = 2;
      else if (!refined) refined = 1;
      ga->anchor = ga->pool[k];
      ga->anchor_fit = ga->pool_fit[k];
    }
  ga->sigma *= refined ? IMP_SIGMA_UP : IMP_SIGMA_DOWN;
  if (ga->sigma < IMP_SIGMA_MIN) ga->sigma = IMP_SIGMA_MIN;
  if (ga->sigma > IMP_SIGMA_MAX) ga->sigma = IMP_SIGMA_MAX;
}

/* counters, stall and stop-at-goal after a generation whose population has
 * diversity; returns 1 when it ends in a restart (new members drawn) */
static int endGeneration(mgGaImp *ga, double diversity) {
  ga->generation++;
  ga->since_restart++;
  /* stall counts generations since the best or the anchor last got 1 cm
   * better: creeping gains of a fraction of a millimetre do not hold off a
   * restart (measured: runs sat within 5 cm for 200-400 generations) */
  if (ga->track.best_fit < ga->stall_best - IMP_PROGRESS_M ||
      ga->anchor_fit < ga->stall_anchor - IMP_PROGRESS_M) {
    ga->stall = 0;
    ga->stall_best = ga->track.best_fit;
    ga->stall_anchor = ga->anchor_fit;
  } else {
    ga->stall++;
  }
  if (ga->def.stop_at_goal && ga->track.best_fit <= ga->def.goal_tolerance_m) ga->reached = 1;
  int restart = ga->stall >= IMP_STALL ||
                (ga->def.restart == MG_GA_RESTART_DIVERSITY && diversity < ga->def.diversity_min);
  if (restart) {
    ga->restarts++;
    ga->since_restart = 0;
    ga->stall = 0;
    ga->stall_anchor = DBL_MAX; /* the fresh anchor's climb counts as progress */
    ga->sigma = IMP_SIGMA0;
    ga->anchor_known = 0;
    if (!impDone(ga)) {
      /* a true restart: only the best survives */
      ga->pop[0] = ga->track.best;
      ga->fit[0] = ga->track.best_fit;
      for (int i = 1; i < MG_GA_POPULATION; i++) {
        mgGa_randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
        ga->known[i] = 0;
      }
    }
  }
  return restart;
}

static int impStep(void *state, mgGaReport *report, mgError *err) {
  mgGaImp *ga = state;
  if (impDone(ga)) return mgError_set(err, MG_EXIT_RUNTIME, "the GA run is already finished");
  int fresh_idx[MG_GA_POPULATION];
  int nfresh = mgGaTrack_evaluateUnknown(&ga->track, ga->pop, ga->fit, ga->known, fresh_idx, err);
  if (nfresh < 0) return -1;
  for (int k = 0; k < nfresh; k++) {
    /* at the start and after a restart the refinement starts over from
     * the best fresh plan, not from the plan that stalled */
    const int i = fresh_idx[k];
    if (!ga->anchor_known && (k == 0 || ga->fit[i] < ga->anchor_fit)) {
      ga->anchor = ga->pop[i];
      ga->anchor_fit = ga->fit[i];
    }
  }
  if (nfresh > 0) ga->anchor_known = 1;

  int order[IMP_POOL];
  mgGa_rank(ga->fit, MG_GA_POPULATION, order);
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    ga->pool[i] = ga->pop[order[i]];
    ga->pool_fit[i] = ga->fit[order[i]];
  }
  breed(ga);
  if (mgGaTrack_evaluate(&ga->track, &ga->pool[MG_GA_POPULATION], IMP_CHILDREN,
                         &ga->pool_fit[MG_GA_POPULATION], err) != 0)
    return -1;

  evolveAnchor(ga);

  double mean = mgGa_regulate(ga->pool, ga->pool_fit, IMP_POOL, &ga->rng, ga->pop, ga->fit);
  for (int i = 0; i < MG_GA_POPULATION; i++) ga->known[i] = 1;

  mgGaReport r;
  memset(&r, 0, sizeof r);
  r.generation = ga->generation;
  r.cycle = ga->restarts;
  r.generation_in_cycle = ga->since_restart;
  r.serial = 0;
  r.fragment = -1;
  r.best = ga->track.best_fit;
  r.mean = mean;
  r.diversity = mgGa_populationDiversity(ga->pop, ga->nbits);

  r.cycle_ended = endGeneration(ga, r.diversity);
  r.evaluations = ga->track.evaluations;
  if (report) *report = r;
  return 0;
}

static void impBest(const void *state, mgChromosome *best, double *fitness) {
  const mgGaImp *ga = state;
  if (best) *best = ga->track.best;
  if (fitness) *fitness = ga->track.best_fit;
}

static void impCounters(const void *state, mgOptimiserCounters *c) {
  const mgGaImp *ga = state;
  c->evaluations = ga->track.evaluations;
  c->generation = ga->generation;
  c->restarts = ga->restarts;
}

static void impPopulation(const void *state, mgChromosome *pop, double *fitness, int *known) {
  const mgGaImp *ga = state;
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    if (pop) pop[i] = ga->pop[i];
    if (fitness) fitness[i] = ga->fit[i];
    if (known) known[i] = ga->known[i];
  }
}

/* ---------------------------------------------------------------------
 * Checkpoint state: one row per field of struct mgGaImp that changes
 * between generations (def, evaluator and derived sizes come from
 * impCreate; pool/pool_fit are one generation's scratch). A new
 * state field needs one row here, nothing else. */

#define IMP_FIELD(name, type, count, min, max) \
  {#name, type, offsetof(mgGaImp, name), count, min, max}
static const mgStateField kImpState[] = {
    IMP_FIELD(rng, MG_STATE_RNG, 1, 0, 0),
    IMP_FIELD(sigma, MG_STATE_DOUBLE, 1, 0, 0),
    IMP_FIELD(anchor, MG_STATE_CHROM, 1, 0, 0),
    IMP_FIELD(anchor_fit, MG_STATE_DOUBLE, 1, 0, 0),
    IMP_FIELD(anchor_known, MG_STATE_INT, 1, 0, 1),
    IMP_FIELD(pop, MG_STATE_CHROM, MG_GA_POPULATION, 0, 0),
    IMP_FIELD(fit, MG_STATE_DOUBLE, MG_GA_POPULATION, 0, 0),
    IMP_FIELD(known, MG_STATE_INT, MG_GA_POPULATION, 0, 1),
    IMP_FIELD(generation, MG_STATE_INT, 1, 0, INT_MAX),
    IMP_FIELD(restarts, MG_STATE_INT, 1, 0, INT_MAX),
    IMP_FIELD(since_restart, MG_STATE_INT, 1, 0, INT_MAX),
    IMP_FIELD(stall, MG_STATE_INT, 1, 0, INT_MAX),
    IMP_FIELD(stall_best, MG_STATE_DOUBLE, 1, 0, 0),
    IMP_FIELD(stall_anchor, MG_STATE_DOUBLE, 1, 0, 0),
    {"evaluations", MG_STATE_LONG, offsetof(mgGaImp, track.evaluations), 1, 0, LONG_MAX},
    {"best", MG_STATE_CHROM, offsetof(mgGaImp, track.best), 1, 0, 0},
    {"best_fit", MG_STATE_DOUBLE, offsetof(mgGaImp, track.best_fit), 1, 0, 0},
    {"have_best", MG_STATE_INT, offsetof(mgGaImp, track.have_best), 1, 0, 1},
    IMP_FIELD(reached, MG_STATE_INT, 1, 0, 1),
};
#undef IMP_FIELD
#define IMP_NSTATE ((int)(sizeof kImpState / sizeof kImpState[0]))

static void impSave(const void *state, FILE *fp) {
  mgState_write(fp, "imp.", kImpState, IMP_NSTATE, state);
}

static int impLoad(void *state, mgStateDoc *doc, mgError *err) {
  mgGaImp *ga = state;
  return mgState_readState(doc, "imp.", kImpState, IMP_NSTATE, ga->nbits, ga, sizeof *ga,
                           offsetof(mgGaImp, generation), offsetof(mgGaImp, total), err);
}

const mgOptimiserClass mgGaImproved_class = {
    .name = "microga",
    .prefix = "imp.",
    .geodesic = 1,            /* selection by the way round the walls */
    .default_generations = 450, /* at most 4,500 evaluations */
    .create = impCreate,
    .destroy = impDestroy,
    .step = impStep,
    .done = impDone,
    .best = impBest,
    .counters = impCounters,
    .population = impPopulation,
    .save = impSave,
    .load = impLoad,
};
