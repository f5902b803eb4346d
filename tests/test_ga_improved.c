/* Improved micro-GA (src/search/ga_improved.c): each operator on chromosomes whose
 * answer is known by construction, then whole runs on a synthetic fitness
 * (no ODE): the distance of the decoded plan from a hidden target plan.
 * Checks convergence, the evaluation count, restarts and determinism. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ensure.h"
#include "search/ga_improved.h"

static mgCodec codec6(void) { return mgCodec_default(); }

static void fill(mgChromosome *c, int nbits, uint8_t v) {
  c->nbits = nbits;
  memset(c->bit, v, (size_t)nbits);
}

static uint32_t gene(const mgCodec *k, const mgChromosome *c, int g) {
  int first, nbits;
  mgCodec_geneSpan(k, g, &first, &nbits);
  return mgChromosome_gene(c, first, nbits);
}

static void testGenes(void) {
  mgCodec k = codec6();
  int first, nbits;
  ENSURE(mgCodec_geneSpan(&k, 0, &first, &nbits) == 1 && first == 0 && nbits == 14);
  ENSURE(mgCodec_geneSpan(&k, 1, &first, &nbits) == 0 && first == 14 && nbits == 10);
  ENSURE(mgCodec_geneSpan(&k, 3, &first, &nbits) == 0 && first == 38 && nbits == 10);
  ENSURE(mgCodec_geneSpan(&k, 11, &first, &nbits) == 0 && first == 134 && nbits == 10);
  mgChromosome c;
  fill(&c, 144, 0);
  mgCodec_setGene(&k, &c, 2, 12345);
  ENSURE(gene(&k, &c, 2) == 12345 && gene(&k, &c, 1) == 0 && gene(&k, &c, 3) == 0);
  ENSURE(c.bit[24] == 1 && c.bit[25] == 0); /* 12345 is odd: first bit is the LSB */

  /* creep: turns wrap round, advances clamp */
  mgCodec_setGene(&k, &c, 0, 16380);
  mgGaImp_creep(&k, &c, 0, 10);
  ENSURE(gene(&k, &c, 0) == 6);
  mgGaImp_creep(&k, &c, 0, -7);
  ENSURE(gene(&k, &c, 0) == 16383);
  mgCodec_setGene(&k, &c, 1, 1020);
  mgGaImp_creep(&k, &c, 1, 10);
  ENSURE(gene(&k, &c, 1) == 1023);
  mgCodec_setGene(&k, &c, 1, 5);
  mgGaImp_creep(&k, &c, 1, -10);
  ENSURE(gene(&k, &c, 1) == 0);
  ENSURE(gene(&k, &c, 2) == 12345); /* neighbours untouched */
}

static void testCrossover(void) {
  mgCodec k = codec6();
  mgChromosome zero, one, child;
  fill(&zero, 144, 0);
  fill(&one, 144, 1);
  mgRng rng;
  mgRng_seed(&rng, 7);
  ENSURE(mgGaImp_geneCrossover(&k, &zero, &one, 1.0, &rng, &child) == 12);
  ENSURE(memcmp(child.bit, one.bit, 144) == 0);
  ENSURE(mgGaImp_geneCrossover(&k, &zero, &one, 0.0, &rng, &child) == 0);
  ENSURE(memcmp(child.bit, zero.bit, 144) == 0);
  long taken_total = 0;
  for (int trial = 0; trial < 200; trial++) {
    int taken = mgGaImp_geneCrossover(&k, &zero, &one, 0.25, &rng, &child);
    ENSURE(taken >= 1);
    int ones = 0;
    for (int g = 0; g < 12; g++) {
      int first, nbits;
      mgCodec_geneSpan(&k, g, &first, &nbits);
      uint32_t v = gene(&k, &child, g);
      ENSURE(v == 0 || v == (1u << nbits) - 1u); /* whole genes only */
      ones += v != 0;
    }
    ENSURE(ones == taken);
    taken_total += taken;
  }
  /* 0.25 x 12 = 3 genes a child on average (a little more: at least one) */
  ENSURE(taken_total > 200 * 2.5 && taken_total < 200 * 3.6);
}

static void testRefine(void) {
  mgCodec k = codec6();
  mgChromosome best, child;
  mgRng rng;
  mgRng_seed(&rng, 11);
  best.nbits = 144;
  for (int i = 0; i < 144; i++) best.bit[i] = (uint8_t)(mgRng_next(&rng) >> 63);
  int counts[4] = {0};
  for (int trial = 0; trial < 300; trial++) {
    mgGaImp_refine(&k, &best, 0.002, &rng, &child);
    int changed = 0;
    for (int g = 0; g < 12; g++) {
      int first, nbits;
      mgCodec_geneSpan(&k, g, &first, &nbits);
      long a = gene(&k, &best, g), b = gene(&k, &child, g), span = 1L << nbits;
      long d = labs(a - b);
      if (g % 2 == 0 && d > span / 2) d = span - d; /* turns wrap */
      if (d) changed++;
      /* a small step: within 6 sigma of the range (or one step) */
      ENSURE(d <= (long)(6 * 0.002 * (span - 1)) + 1);
    }
    ENSURE(changed >= 1 && changed <= 3);
    counts[changed]++;
  }
  ENSURE(counts[1] > counts[2] && counts[2] > 0); /* mostly one gene, sometimes more */
}

static double turnDeg(const mgCodec *k, uint32_t v) {
  return k->turn_min_deg + v * (k->turn_max_deg - k->turn_min_deg) / ((1 << k->turn_bits) - 1.0);
}

static uint32_t turnCode0(const mgCodec *k, double deg) {
  return (uint32_t)lround((deg - k->turn_min_deg) / (k->turn_max_deg - k->turn_min_deg) *
                          ((1 << k->turn_bits) - 1.0));
}

static void testCompact(void) {
  mgCodec k = codec6();
  const double level_deg = 720.0 / 16383.0;
  mgChromosome src, child;
  src.nbits = 144;
  /* turns of 100 deg and more; advances 7, 107, ..., 507 levels (0.3 to 25 cm) */
  for (int m = 0; m < 6; m++) {
    mgCodec_setGene(&k, &src, 2 * m, 8192u + 2300u * (uint32_t)m);
    mgCodec_setGene(&k, &src, 2 * m + 1, 100u * (uint32_t)m + 7u);
  }
  mgRng rng;
  mgRng_seed(&rng, 5);
  int drops[6][3] = {{0}};
  for (int trial = 0; trial < 600; trial++) {
    int len;
    int m = mgGaImp_compact(&k, &src, 0.01, &rng, &child, &len);
    ENSURE(len == 1 || len == 2);
    ENSURE(m >= 0 && m + len <= 5);
    drops[m][len]++;
    for (int g = 0; g < 2 * m; g++) ENSURE(gene(&k, &child, g) == gene(&k, &src, g));
    /* the dropped moves' turns fold into the next: the heading is kept (to a level) */
    double folded = 0;
    for (int i = m; i <= m + len; i++) folded += turnDeg(&k, gene(&k, &src, 2 * i));
    folded = remainder(folded, 360.0);
    double got = turnDeg(&k, gene(&k, &child, 2 * m));
    ENSURE(fabs(got - folded) <= level_deg && fabs(got) <= 180.0 + level_deg);
    ENSURE(gene(&k, &child, 2 * m + 1) == gene(&k, &src, 2 * (m + len) + 1));
    for (int g = 2 * m + 2; g < 12 - 2 * len; g++) ENSURE(gene(&k, &child, g) == gene(&k, &src, g + 2 * len));
    /* the new last moves: about straight on (6 sigma of 720 deg), any advance */
    for (int j = 6 - len; j < 6; j++)
      ENSURE(fabs(turnDeg(&k, gene(&k, &child, 2 * j))) <= 6 * 0.01 * 720.0 + level_deg);
  }
  /* a tournament of two: the shortest advance (move 0) goes most often,
   * the longest of moves 0..4 least; the last move is never dropped */
  ENSURE(drops[0][1] > drops[2][1] && drops[2][1] > drops[4][1] && drops[4][1] > 0);
  ENSURE(drops[5][1] == 0 && drops[4][2] == 0);

  /* an advance and its way back (0.3 cm net) goes before a 1 cm advance */
  mgCodec_setGene(&k, &src, 2, turnCode0(&k, 0.0));
  mgCodec_setGene(&k, &src, 3, 1000u);                /* move 1: 48.9 cm */
  mgCodec_setGene(&k, &src, 4, turnCode0(&k, 180.0));
  mgCodec_setGene(&k, &src, 5, 994u);                 /* move 2: 48.6 cm back */
  for (int m = 0; m < 6; m++)
    if (m != 1 && m != 2) mgCodec_setGene(&k, &src, 2 * m + 1, 20u + (uint32_t)m); /* ~1 cm */
  int pair = 0, single_short = 0;
  for (int trial = 0; trial < 400; trial++) {
    int len, m = mgGaImp_compact(&k, &src, 0.01, &rng, &child, &len);
    if (m == 1 && len == 2) pair++;
    if (len == 1 && m != 1 && m != 2) single_short++;
  }
  ENSURE(pair > 0 && single_short > 0);
  /* the back-and-forth pair wins every tournament it is in (drawn in ~23%) */
  ENSURE(pair > 400 / 10);

  mgCodec one = k;
  one.moves = 1;
  src.nbits = 24;
  int len;
  ENSURE(mgGaImp_compact(&one, &src, 0.01, &rng, &child, &len) == -1 && len == 0);
}

/* a fitness that creeps 0.02 mm better with every evaluation: 0.2 mm a
 * generation, never 1 cm in 25 generations */
static int creepEval(void *user, const mgChromosome *c, int n, double *fit, mgError *err) {
  (void)c;
  (void)err;
  long *calls = user;
  for (int i = 0; i < n; i++) fit[i] = 1.0 - 2e-5 * (double)(++*calls);
  return 0;
}

static void testStallRestart(void) {
  mgGaDef def = mgGa_defaultDef();
  def.generations = 100;
  def.seed = 1;
  long calls = 0;
  mgOptimiser *ga;
  mgError err = {0};
  ENSURE(mgOptimiser_create(&mgGaImproved_class, &def, creepEval, &calls, &ga, &err) == 0);
  while (!mgOptimiser_done(ga)) ENSURE(mgOptimiser_step(ga, NULL, &err) == 0);
  /* creeping gains do not hold off a restart: one every ~26 generations,
   * and the restarts' fresh plans still fit the 1,000-evaluation budget */
  ENSURE(mgOptimiser_counters(ga).restarts >= 3);
  ENSURE(mgOptimiser_counters(ga).evaluations == calls && calls <= 1000 && calls > 985);
  mgOptimiser_free(ga);
  /* one generation is 15 evaluations (the 5 initial plans and 10 children),
   * more than 10 x 1: the first generation always runs */
  def.generations = 1;
  calls = 0;
  ENSURE(mgOptimiser_create(&mgGaImproved_class, &def, creepEval, &calls, &ga, &err) == 0);
  while (!mgOptimiser_done(ga)) ENSURE(mgOptimiser_step(ga, NULL, &err) == 0);
  ENSURE(mgOptimiser_counters(ga).generation == 1 && calls == 15);
  mgOptimiser_free(ga);
}

/* synthetic fitness: how far the decoded plan is from a target plan, in
 * metres-like units (turns / 360 deg, advances / 50 cm) */
typedef struct Synth {
  mgCodec codec;
  mgPlan target;
  long calls;
} Synth;

static int synthEval(void *user, const mgChromosome *c, int n, double *fit, mgError *err) {
  (void)err;
  Synth *s = user;
  for (int i = 0; i < n; i++) {
    mgPlan p;
    mgCodec_decode(&s->codec, &c[i], &p);
    double d = 0;
    for (int j = 0; j < p.n; j++)
      d += fabs(p.cmd[j].value - s->target.cmd[j].value) / (j % 2 ? 50.0 : 360.0);
    fit[i] = d;
  }
  s->calls += n;
  return 0;
}

static void runSynth(uint64_t seed, int gens, mgChromosome *best, double *fit, long *evals,
                     int *restarts) {
  Synth s = {codec6(), {0}, 0};
  mgRng rng;
  mgRng_seed(&rng, 99);
  mgChromosome t;
  t.nbits = 144;
  for (int i = 0; i < 144; i++) t.bit[i] = (uint8_t)(mgRng_next(&rng) >> 63);
  mgCodec_decode(&s.codec, &t, &s.target);
  mgGaDef def = mgGa_defaultDef();
  def.generations = gens;
  def.seed = seed;
  mgOptimiser *ga;
  mgError err = {0};
  ENSURE(mgOptimiser_create(&mgGaImproved_class, &def, synthEval, &s, &ga, &err) == 0);
  double last = 1e9;
  while (!mgOptimiser_done(ga)) {
    mgGaReport r;
    ENSURE(mgOptimiser_step(ga, &r, &err) == 0);
    ENSURE(r.best <= last); /* elitism: the best never gets worse */
    last = r.best;
  }
  ENSURE(mgOptimiser_step(ga, NULL, &err) != 0); /* finished */
  mgOptimiser_best(ga, best, fit);
  *evals = mgOptimiser_counters(ga).evaluations;
  *restarts = mgOptimiser_counters(ga).restarts;
  ENSURE(*evals == s.calls);
  /* the budget is 10 evaluations a generation, never overspent */
  ENSURE(mgOptimiser_counters(ga).generation <= gens);
  ENSURE(*evals <= 10L * gens && *evals > 10L * gens - 15);
  mgOptimiser_free(ga);
}

static void testRuns(void) {
  mgChromosome a, b;
  double fa, fb;
  long ea, eb;
  int ra, rb;
  runSynth(3, 300, &a, &fa, &ea, &ra);
  /* twelve genes to match: the refinement homes in (random plans score ~6) */
  fprintf(stderr, "synthetic best %.4f after %ld evaluations, %d restarts\n", fa, ea, ra);
  ENSURE(fa < 0.05);
  runSynth(3, 300, &b, &fb, &eb, &rb);
  ENSURE(fa == fb && ea == eb && ra == rb && memcmp(a.bit, b.bit, 144) == 0);
  runSynth(4, 300, &b, &fb, &eb, &rb);
  ENSURE(memcmp(a.bit, b.bit, 144) != 0 && fb < 0.05);
}

int main(void) {
  testGenes();
  testCrossover();
  testRefine();
  testCompact();
  testStallRestart();
  testRuns();
  puts("ga_improved: ok");
  return 0;
}
