/* The improved micro-GA (--algorithm microga; see src/ga_improved.h).
 *
 * Same shape as the paper's (DESIGN.md section 5): 5 individuals of 144-bit
 * binary chromosomes, 10 children a generation, the paper's ranking and
 * self-regulation (elitism + genetic drift), restarts with stochastic
 * noise. What changed, each for a measured reason (the decision log is in
 * the improved-algorithm README section):
 *
 *   rank P ──> r0..r4
 *   children 0..5  gene-boundary crossover of pairs (r0,r1) (r0,r2) (r0,r3)
 *                  (r0,r4) (r1,r2) (r1,r3): whole genes from the other parent,
 *                  then the paper's per-bit mutation (1/144)
 *   children 6..9  local refinement of the anchor (the best initial plan,
 *                  then its best refinement so far): 1-3 genes crept by a
 *                  normal step of sigma x range; the best child replaces the
 *                  anchor when better, sigma grows x1.3 when one is and
 *                  shrinks x0.85 when none is (a (1+4) evolution strategy)
 *   rank the 15 ──> self-regulation ──> 5
 *   stall: no gain of the best or the anchor for IMP_STALL generations ──>
 *          true restart: keep only the best, 4 random chromosomes, the
 *          anchor becomes the best of those 4 (not the plan that stalled),
 *          sigma reset
 *
 * The fitness comes from the caller's evaluator, which for this algorithm
 * scores the geodesic distance to the goal (distfield.h) instead of the
 * straight line. Random draws happen in a fixed order, so a seed fixes the
 * run whatever the evaluator does. */
#include "ga_improved.h"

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
#define IMP_STALL 25           /* generations without gain before a true restart */
#define IMP_GAIN_M 1e-4        /* a smaller gain is no gain (m) */

static const int kPairs[IMP_CROSS][2] = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {1, 3}};

struct mgGaImp {
  mgGaDef def;
  mgGaEvaluateFn evaluate;
  void *user;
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
  long evaluations;
  mgChromosome best;
  double best_fit;
  int have_best, reached, broken;
  mgChromosome pool[IMP_POOL];
  double pool_fit[IMP_POOL];
};

int mgGaImp_geneSpan(const mgCodec *codec, int g, int *first, int *nbits) {
  int block = codec->turn_bits + codec->advance_bits, turn = (g % 2) == 0;
  *first = (g / 2) * block + (turn ? 0 : codec->turn_bits);
  *nbits = turn ? codec->turn_bits : codec->advance_bits;
  return turn;
}

void mgGaImp_setGene(const mgCodec *codec, mgChromosome *c, int g, uint32_t v) {
  int first, nbits;
  mgGaImp_geneSpan(codec, g, &first, &nbits);
  for (int i = 0; i < nbits; i++) c->bit[first + i] = (uint8_t)((v >> i) & 1u);
}

int mgGaImp_geneCrossover(const mgCodec *codec, const mgChromosome *dominant,
                          const mgChromosome *other, double take, mgRng *rng,
                          mgChromosome *child) {
  int ngenes = 2 * codec->moves, taken = 0;
  *child = *dominant;
  for (int g = 0; g < ngenes; g++)
    if (mgRng_double(rng) < take) {
      int first, nbits;
      mgGaImp_geneSpan(codec, g, &first, &nbits);
      memcpy(&child->bit[first], &other->bit[first], (size_t)nbits);
      taken++;
    }
  if (taken == 0 && take > 0) {
    int g = (int)mgRng_below(rng, (uint64_t)ngenes), first, nbits;
    mgGaImp_geneSpan(codec, g, &first, &nbits);
    memcpy(&child->bit[first], &other->bit[first], (size_t)nbits);
    taken = 1;
  }
  return taken;
}

void mgGaImp_creep(const mgCodec *codec, mgChromosome *c, int g, long delta) {
  int first, nbits;
  int turn = mgGaImp_geneSpan(codec, g, &first, &nbits);
  long span = 1L << nbits, v = (long)mgChromosome_gene(c, first, nbits) + delta;
  if (turn) {
    v %= span;
    if (v < 0) v += span;
  } else {
    if (v < 0) v = 0;
    if (v > span - 1) v = span - 1;
  }
  mgGaImp_setGene(codec, c, g, (uint32_t)v);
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
    mgGaImp_geneSpan(codec, g, &first, &nbits);
    double step = gaussian(rng) * sigma * (double)((1L << nbits) - 1);
    long delta = lround(step);
    if (delta == 0) delta = step < 0 ? -1 : 1; /* a refinement always moves */
    uint32_t before = mgChromosome_gene(child, first, nbits);
    mgGaImp_creep(codec, child, g, delta);
    /* an advance already at its limit moves back inside instead */
    if (mgChromosome_gene(child, first, nbits) == before) mgGaImp_creep(codec, child, g, -delta);
  }
}

static void randomChromosome(mgRng *rng, int nbits, mgChromosome *c) {
  c->nbits = nbits;
  for (int i = 0; i < nbits; i++) c->bit[i] = (uint8_t)(mgRng_next(rng) >> 63);
}

int mgGaImp_create(const mgGaDef *def, mgGaEvaluateFn evaluate, void *user, mgGaImp **out,
                   mgError *err) {
  *out = NULL;
  mgGaImp *ga = calloc(1, sizeof *ga);
  if (!ga) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  ga->def = *def;
  ga->evaluate = evaluate;
  ga->user = user;
  ga->nbits = mgCodec_bits(&def->codec);
  ga->rate = def->mutation_rate < 0.0 ? 1.0 / ga->nbits : def->mutation_rate;
  ga->total = mgGa_totalGenerations(def);
  ga->sigma = IMP_SIGMA0;
  ga->best_fit = DBL_MAX;
  ga->anchor_known = 0;
  mgRng_seed(&ga->rng, def->seed);
  for (int i = 0; i < MG_GA_POPULATION; i++) randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
  *out = ga;
  return 0;
}

void mgGaImp_free(mgGaImp *ga) { free(ga); }

/* evaluates n chromosomes, sanitises the answers, tracks the best; returns
 * 1 when the best improved by more than IMP_GAIN_M */
static int evaluateBatch(mgGaImp *ga, const mgChromosome *c, int n, double *fit, int *gain,
                         mgError *err) {
  if (n == 0) return 0;
  if (ga->evaluate(ga->user, c, n, fit, err) != 0) {
    ga->broken = 1;
    return -1;
  }
  ga->evaluations += n;
  for (int i = 0; i < n; i++) {
    if (!isfinite(fit[i])) fit[i] = DBL_MAX;
    if (!ga->have_best || fit[i] < ga->best_fit) {
      if (!ga->have_best || fit[i] < ga->best_fit - IMP_GAIN_M) *gain = 1;
      ga->best = c[i];
      ga->best_fit = fit[i];
      ga->have_best = 1;
    }
  }
  return 0;
}

static int hamming(const mgChromosome *a, const mgChromosome *b) {
  int d = 0;
  for (int i = 0; i < a->nbits; i++) d += a->bit[i] != b->bit[i];
  return d;
}

double mgGaImp_diversity(const mgGaImp *ga) {
  long differ = 0;
  for (int i = 1; i < MG_GA_POPULATION; i++) differ += hamming(&ga->pop[i], &ga->pop[0]);
  return (double)differ / ((double)(MG_GA_POPULATION - 1) * ga->nbits);
}

int mgGaImp_done(const mgGaImp *ga) {
  return ga->broken || ga->reached || ga->generation >= ga->total;
}

int mgGaImp_step(mgGaImp *ga, mgGaReport *report, mgError *err) {
  if (mgGaImp_done(ga)) return mgError_set(err, MG_EXIT_RUNTIME, "the GA run is already finished");
  int gain = 0;
  mgChromosome fresh[MG_GA_POPULATION];
  double fresh_fit[MG_GA_POPULATION];
  int fresh_idx[MG_GA_POPULATION], nfresh = 0;
  for (int i = 0; i < MG_GA_POPULATION; i++)
    if (!ga->known[i]) {
      fresh_idx[nfresh] = i;
      fresh[nfresh++] = ga->pop[i];
    }
  if (evaluateBatch(ga, fresh, nfresh, fresh_fit, &gain, err) != 0) return -1;
  for (int k = 0; k < nfresh; k++) {
    ga->fit[fresh_idx[k]] = fresh_fit[k];
    ga->known[fresh_idx[k]] = 1;
    /* at the start and after a restart the refinement starts over from
     * the best fresh plan, not from the plan that stalled */
    if (!ga->anchor_known && (k == 0 || fresh_fit[k] < ga->anchor_fit)) {
      ga->anchor = fresh[k];
      ga->anchor_fit = fresh_fit[k];
    }
  }
  if (nfresh > 0) ga->anchor_known = 1;

  int order[IMP_POOL];
  mgGa_rank(ga->fit, MG_GA_POPULATION, order);
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    ga->pool[i] = ga->pop[order[i]];
    ga->pool_fit[i] = ga->fit[order[i]];
  }
  int c = MG_GA_POPULATION;
  for (int p = 0; p < IMP_CROSS; p++, c++) {
    mgChromosome *child = &ga->pool[c];
    mgGaImp_geneCrossover(&ga->def.codec, &ga->pool[kPairs[p][0]], &ga->pool[kPairs[p][1]],
                          IMP_TAKE, &ga->rng, child);
    for (int b = 0; b < ga->nbits; b++)
      if (mgRng_double(&ga->rng) < ga->rate) child->bit[b] ^= 1u;
  }
  for (int k = 0; k < IMP_REFINE; k++, c++)
    mgGaImp_refine(&ga->def.codec, &ga->anchor, ga->sigma, &ga->rng, &ga->pool[c]);
  if (evaluateBatch(ga, &ga->pool[MG_GA_POPULATION], IMP_CHILDREN,
                    &ga->pool_fit[MG_GA_POPULATION], &gain, err) != 0)
    return -1;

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

  double mean = mgGa_regulate(ga->pool, ga->pool_fit, IMP_POOL, &ga->rng, ga->pop, ga->fit);
  for (int i = 0; i < MG_GA_POPULATION; i++) ga->known[i] = 1;

  mgGaReport r;
  memset(&r, 0, sizeof r);
  r.generation = ga->generation;
  r.cycle = ga->restarts;
  r.generation_in_cycle = ga->since_restart;
  r.serial = 0;
  r.fragment = -1;
  r.best = ga->best_fit;
  r.mean = mean;
  r.diversity = mgGaImp_diversity(ga);

  ga->generation++;
  ga->since_restart++;
  ga->stall = (gain || refined == 2) ? 0 : ga->stall + 1;
  if (ga->def.stop_at_goal && ga->best_fit <= ga->def.goal_tolerance_m) ga->reached = 1;
  int restart = ga->stall >= IMP_STALL ||
                (ga->def.restart == MG_GA_RESTART_DIVERSITY && r.diversity < ga->def.diversity_min);
  if (restart) {
    r.cycle_ended = 1;
    ga->restarts++;
    ga->since_restart = 0;
    ga->stall = 0;
    ga->sigma = IMP_SIGMA0;
    ga->anchor_known = 0;
    if (!mgGaImp_done(ga)) {
      /* a true restart: only the best survives */
      ga->pop[0] = ga->best;
      ga->fit[0] = ga->best_fit;
      for (int i = 1; i < MG_GA_POPULATION; i++) {
        randomChromosome(&ga->rng, ga->nbits, &ga->pop[i]);
        ga->known[i] = 0;
      }
    }
  }
  r.evaluations = ga->evaluations;
  if (report) *report = r;
  return 0;
}

void mgGaImp_best(const mgGaImp *ga, mgChromosome *best, double *fitness) {
  if (best) *best = ga->best;
  if (fitness) *fitness = ga->best_fit;
}

long mgGaImp_evaluations(const mgGaImp *ga) { return ga->evaluations; }

int mgGaImp_generation(const mgGaImp *ga) { return ga->generation; }

int mgGaImp_restarts(const mgGaImp *ga) { return ga->restarts; }

void mgGaImp_population(const mgGaImp *ga, mgChromosome *pop, double *fitness, int *known) {
  for (int i = 0; i < MG_GA_POPULATION; i++) {
    if (pop) pop[i] = ga->pop[i];
    if (fitness) fitness[i] = ga->fit[i];
    if (known) known[i] = ga->known[i];
  }
}

/* ---------------------------------------------------------------------
 * Checkpoint state: one row per field of struct mgGaImp that changes
 * between generations (def, evaluator and derived sizes come from
 * mgGaImp_create; pool/pool_fit are one generation's scratch). A new
 * state field needs one row here, nothing else. */
#include "microga/checkpoint.h"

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
    IMP_FIELD(evaluations, MG_STATE_LONG, 1, 0, LONG_MAX),
    IMP_FIELD(best, MG_STATE_CHROM, 1, 0, 0),
    IMP_FIELD(best_fit, MG_STATE_DOUBLE, 1, 0, 0),
    IMP_FIELD(have_best, MG_STATE_INT, 1, 0, 1),
    IMP_FIELD(reached, MG_STATE_INT, 1, 0, 1),
};
#undef IMP_FIELD
#define IMP_NSTATE ((int)(sizeof kImpState / sizeof kImpState[0]))

void mgGaImp_saveState(const mgGaImp *ga, FILE *fp) {
  mgState_write(fp, "imp.", kImpState, IMP_NSTATE, ga);
}

int mgGaImp_loadState(mgGaImp *ga, mgStateDoc *doc, mgError *err) {
  mgGaImp tmp = *ga; /* ga stays as it was when a value is bad */
  if (mgState_read(doc, "imp.", kImpState, IMP_NSTATE, ga->nbits, &tmp, err) != 0) return -1;
  if (tmp.generation > tmp.total)
    return mgState_fail(doc, "imp.generation", "beyond the run's generation budget", err);
  *ga = tmp;
  return 0;
}
