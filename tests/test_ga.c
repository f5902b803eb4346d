/* ga: the paper's operators and schedule on a synthetic fitness (no ODE):
 * a plan is dead-reckoned in the plane and scored by its distance to (2, 0).
 * Covers the serial schedule over 300 generations, crossover locality with
 * and without mutation, self-regulation, cycle-end elitism and noise,
 * evaluation counting, determinism, stop-at-goal, diversity restart, and
 * that the fitness cache never changes a run. */
#include <math.h>
#include <string.h>

#include "ensure.h"
#include "microga/cache.h"
#include "search/ga_paper.h"
#include "microga/algorithms.h"
#include "microga/ga.h"
#include "microga/optimiser.h"

#define PI 3.14159265358979323846

typedef struct Synth {
  mgCodec codec;
  long calls;          /* evaluator calls */
  long requests;       /* chromosomes asked for */
  long computed;       /* chromosomes actually scored (cache misses) */
  int last_n;          /* size of the latest batch */
  mgCache *cache;      /* NULL = no cache */
  mgChromosome first[16]; /* latest batch */
} Synth;

static double deadReckon(const mgCodec *codec, const mgChromosome *c) {
  mgPlan plan;
  mgCodec_decode(codec, c, &plan);
  double x = 0, y = 0, yaw = 0;
  for (int i = 0; i < plan.n; i++) {
    if (plan.cmd[i].type == MG_CMD_TURN) {
      yaw += plan.cmd[i].value * PI / 180.0;
    } else {
      x += plan.cmd[i].value / 100.0 * cos(yaw);
      y += plan.cmd[i].value / 100.0 * sin(yaw);
    }
  }
  return hypot(x - 2.0, y);
}

static int synthEval(void *user, const mgChromosome *c, int n, double *fit, mgError *err) {
  Synth *s = user;
  s->calls++;
  s->requests += n;
  s->last_n = n;
  for (int i = 0; i < n && i < 16; i++) s->first[i] = c[i];
  for (int i = 0; i < n; i++) {
    const mgEvaluation *hit = s->cache ? mgCache_find(s->cache, &c[i]) : NULL;
    if (hit) {
      fit[i] = hit->fitness;
      continue;
    }
    fit[i] = deadReckon(&s->codec, &c[i]);
    s->computed++;
    if (s->cache) {
      mgEvaluation ev;
      memset(&ev, 0, sizeof ev);
      ev.fitness = fit[i];
      if (mgCache_insert(s->cache, &c[i], &ev, err) != 0) return -1;
    }
  }
  return 0;
}

static mgChromosome filled(int nbits, int v) {
  mgChromosome c;
  c.nbits = nbits;
  memset(c.bit, v, sizeof c.bit);
  return c;
}

static int hamming(const mgChromosome *a, const mgChromosome *b) {
  int d = 0;
  for (int i = 0; i < a->nbits; i++) d += a->bit[i] != b->bit[i];
  return d;
}

static void testCrossover(void) {
  const int bb = 24, nb = 6, nbits = 144;
  mgRng rng;
  mgRng_seed(&rng, 5);
  mgChromosome dom = filled(nbits, 0), oth = filled(nbits, 1), child;
  for (int trial = 0; trial < 200; trial++) {
    int fragment = trial % nb, serial = 6 + trial % 18, second = -1;
    mgGa_crossover(&dom, &oth, bb, nb, fragment, serial, 0.0, &rng, &child, &second);
    ENSURE(second >= 0 && second < nb && second != fragment);
    /* without mutation: exactly serial bits of each chosen block come from
     * the other parent, nothing outside them changes */
    for (int blk = 0; blk < nb; blk++) {
      int ones = 0;
      for (int k = 0; k < bb; k++) ones += child.bit[blk * bb + k];
      if (blk == fragment || blk == second)
        ENSURE(ones == serial);
      else
        ENSURE(ones == 0);
    }
  }
  /* random parents: every changed bit lies in the two blocks and equals
   * the other parent's bit */
  mgChromosome a, b;
  a.nbits = b.nbits = nbits;
  for (int i = 0; i < nbits; i++) {
    a.bit[i] = (uint8_t)(mgRng_next(&rng) >> 63);
    b.bit[i] = (uint8_t)(mgRng_next(&rng) >> 63);
  }
  for (int trial = 0; trial < 100; trial++) {
    int second;
    mgGa_crossover(&a, &b, bb, nb, 2, 23, 0.0, &rng, &child, &second);
    for (int i = 0; i < nbits; i++)
      if (child.bit[i] != a.bit[i]) {
        int blk = i / bb;
        ENSURE(blk == 2 || blk == second);
        ENSURE(child.bit[i] == b.bit[i]);
      }
  }
  /* with mutation: bits outside the blocks flip at about the rate (1/144) */
  long flips = 0, outside = 0;
  for (int trial = 0; trial < 4000; trial++) {
    int second;
    mgGa_crossover(&dom, &dom, bb, nb, 0, 12, 1.0 / nbits, &rng, &child, &second);
    for (int i = 0; i < nbits; i++) {
      int blk = i / bb;
      if (blk == 0 || blk == second) continue;
      outside++;
      flips += child.bit[i];
    }
  }
  double rate = (double)flips / (double)outside;
  ENSURE(rate > 0.7 / nbits && rate < 1.3 / nbits);
  /* rate 1: every bit outside the blocks flips */
  int second;
  mgGa_crossover(&dom, &dom, bb, nb, 0, 12, 1.0, &rng, &child, &second);
  for (int i = 0; i < nbits; i++)
    if (i / bb != 0 && i / bb != second) ENSURE(child.bit[i] == 1);
  /* a single block: both takes hit it */
  mgChromosome one_d = filled(bb, 0), one_o = filled(bb, 1);
  mgGa_crossover(&one_d, &one_o, bb, 1, 0, 6, 0.0, &rng, &child, &second);
  ENSURE(second == 0);
  ENSURE(hamming(&child, &one_d) >= 6 && hamming(&child, &one_d) <= 12);
}

static void testRankAndSelfRegulation(void) {
  double f[6] = {3.0, 1.0, 2.0, 1.0, 0.5, 2.0};
  int order[6];
  mgGa_rank(f, 6, order);
  const int want[6] = {4, 1, 3, 2, 5, 0};
  for (int i = 0; i < 6; i++) ENSURE(order[i] == want[i]);

  /* ranked pool of 15 where candidates 1 and 2 copy the best: the second
   * chosen must be 3, the first bitwise-distinct one */
  mgChromosome ranked[15];
  mgRng rng;
  mgRng_seed(&rng, 11);
  for (int i = 0; i < 15; i++) {
    ranked[i].nbits = 144;
    for (int k = 0; k < 144; k++) ranked[i].bit[k] = (uint8_t)(mgRng_next(&rng) >> 63);
  }
  ranked[1] = ranked[0];
  ranked[2] = ranked[0];
  ranked[7] = ranked[5]; /* a duplicate among the rest */
  for (int trial = 0; trial < 200; trial++) {
    int chosen[5];
    mgGa_selfRegulate(ranked, 15, &rng, chosen);
    ENSURE(chosen[0] == 0);
    ENSURE(chosen[1] == 3);
    for (int i = 2; i < 5; i++) {
      ENSURE(chosen[i] > 0 && chosen[i] < 15 && chosen[i] != 3);
      /* drawn distinct from those chosen: never a copy of the best */
      ENSURE(chosen[i] != 1 && chosen[i] != 2);
      for (int j = 0; j < i; j++) ENSURE(hamming(&ranked[chosen[i]], &ranked[chosen[j]]) > 0);
    }
  }
  /* all 15 identical: still 5 distinct indices, best first */
  for (int i = 1; i < 15; i++) ranked[i] = ranked[0];
  int chosen[5];
  mgGa_selfRegulate(ranked, 15, &rng, chosen);
  ENSURE(chosen[0] == 0 && chosen[1] == 1);
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < i; j++) ENSURE(chosen[i] != chosen[j]);
}

/* runs a whole default GA, checking the schedule, elitism and noise each
 * generation; returns the evaluations and fills the reports */
static long runChecked(uint64_t seed, mgCache *cache, mgGaReport *reports, mgChromosome *best,
                       double *best_fit, long *computed) {
  Synth s;
  memset(&s, 0, sizeof s);
  s.codec = mgCodec_default();
  s.cache = cache;
  mgGaDef def = mgGa_defaultDef();
  def.seed = seed;
  mgOptimiser *ga;
  mgError err = {0};
  ENSURE(mgOptimiser_create(&mgGaPaper_class, &def, synthEval, &s, &ga, &err) == 0);
  ENSURE(mgGa_totalGenerations(&def) == 300);
  int g = 0;
  double prev_best = INFINITY;
  while (!mgOptimiser_done(ga)) {
    mgGaReport r;
    long before = s.requests;
    ENSURE(mgOptimiser_step(ga, &r, &err) == 0);
    long asked = s.requests - before;
    /* 5 fresh at the start, 3 fresh after a cycle end, then 10 children */
    ENSURE(asked == (g == 0 ? 15 : (g % 10 == 0 ? 13 : 10)));
    ENSURE(s.last_n == 10);
    ENSURE(r.generation == g && r.cycle == g / 10 && r.generation_in_cycle == g % 10);
    int h = g / 10, i = g % 10;
    ENSURE(r.serial == (((h + 1) % 2 == 0) ? 6 + i : 23 - i));
    ENSURE(r.fragment >= 0 && r.fragment < 6);
    ENSURE(r.best <= prev_best); /* elitism: the best never gets worse */
    prev_best = r.best;
    ENSURE(r.cycle_ended == (i == 9));
    mgChromosome pop[5];
    double fit[5];
    int known[5];
    mgOptimiser_population(ga, pop, fit, known);
    double bf;
    mgOptimiser_best(ga, NULL, &bf);
    ENSURE(fit[0] == bf); /* the best member is the best so far */
    if (r.cycle_ended && !mgOptimiser_done(ga)) {
      /* cycle end: the 2 best kept (known), 3 new random (unknown) */
      ENSURE(known[0] && known[1] && !known[2] && !known[3] && !known[4]);
      ENSURE(fit[1] >= fit[0]);
    } else {
      for (int k = 0; k < 5; k++) ENSURE(known[k]);
      for (int k = 1; k < 5; k++) ENSURE(fit[k] >= fit[0]);
    }
    if (reports) reports[g] = r;
    g++;
  }
  ENSURE(g == 300);
  long evals = mgOptimiser_counters(ga).evaluations;
  ENSURE(evals == s.requests);
  mgOptimiser_best(ga, best, best_fit);
  ENSURE(fabs(deadReckon(&s.codec, best) - *best_fit) == 0.0);
  if (computed) *computed = s.computed;
  ENSURE(mgOptimiser_step(ga, NULL, &err) == -1); /* done: no more steps */
  mgOptimiser_free(ga);
  return evals;
}

static void testWholeRun(void) {
  static mgGaReport r1[300], r2[300], r3[300];
  mgChromosome b1, b2, b3;
  double f1, f2, f3;
  long c1, c2;
  long e1 = runChecked(2024, NULL, r1, &b1, &f1, &c1);
  ENSURE(e1 == 5 + 300 * 10 + 29 * 3);
  ENSURE(c1 == e1);
  /* the synthetic problem is easy: the paper's GA gets near the goal */
  ENSURE(f1 < 0.2);
  /* the same run with a cache: identical reports and best, fewer computations */
  mgCache *cache;
  mgError err = {0};
  ENSURE(mgCache_create(144, &cache, &err) == 0);
  long e2 = runChecked(2024, cache, r2, &b2, &f2, &c2);
  ENSURE(e2 == e1);
  ENSURE(c2 < c1);
  ENSURE(c2 == mgCache_count(cache));
  ENSURE(f2 == f1 && hamming(&b1, &b2) == 0);
  ENSURE(memcmp(r1, r2, sizeof r1) == 0);
  mgCache_free(cache);
  /* another seed: another run */
  runChecked(2025, NULL, r3, &b3, &f3, NULL);
  ENSURE(memcmp(r1, r3, sizeof r1) != 0);
}

static void testOptions(void) {
  mgError err = {0};
  Synth s;
  memset(&s, 0, sizeof s);
  s.codec = mgCodec_default();
  mgOptimiser *ga;
  /* the table of algorithms: both by name, an unknown name is not there,
   * and no class is a usage error */
  ENSURE(mgAlgorithms_find("paper") == &mgGaPaper_class);
  ENSURE(mgAlgorithms_find("microga") != NULL && mgAlgorithms_find("microga")->geodesic);
  ENSURE(mgAlgorithms_find("Paper") == NULL && mgAlgorithms_find("") == NULL);
  char names[64];
  mgAlgorithms_names(names, sizeof names);
  ENSURE(strcmp(names, "paper or microga") == 0);
  ENSURE(strcmp(mgAlgorithms_find(MG_ALGORITHM_DEFAULT)->name, "microga") == 0);
  mgGaDef def = mgGa_defaultDef();
  ENSURE(mgOptimiser_create(NULL, &def, synthEval, &s, &ga, &err) == -1 &&
         err.status == MG_EXIT_USAGE);
  /* the paper's budget without --generations is its 30 cycles */
  def.generations_per_cycle = 4;
  ENSURE(mgOptimiser_budget(&mgGaPaper_class, &def) == 120);
  ENSURE(mgOptimiser_budget(mgAlgorithms_find("microga"), &def) == 450);

  /* a short last cycle: 25 generations with cycles of 10 */
  def = mgGa_defaultDef();
  def.generations = 25;
  def.seed = 3;
  ENSURE(mgOptimiser_create(&mgGaPaper_class, &def, synthEval, &s, &ga, &err) == 0);
  int ends = 0;
  mgGaReport r;
  while (!mgOptimiser_done(ga)) {
    ENSURE(mgOptimiser_step(ga, &r, &err) == 0);
    ends += r.cycle_ended;
  }
  ENSURE(mgOptimiser_counters(ga).generation == 25 && r.cycle == 2 && r.generation_in_cycle == 4);
  ENSURE(ends == 2);
  ENSURE(mgOptimiser_counters(ga).evaluations == 5 + 250 + 2 * 3);
  mgOptimiser_free(ga);

  /* stop at goal: ends as soon as the best is within the tolerance */
  def = mgGa_defaultDef();
  def.seed = 2024;
  def.stop_at_goal = 1;
  def.goal_tolerance_m = 0.3;
  ENSURE(mgOptimiser_create(&mgGaPaper_class, &def, synthEval, &s, &ga, &err) == 0);
  ENSURE(mgOptimiser_run(ga, NULL, NULL, &err) == 0);
  double bf;
  mgOptimiser_best(ga, NULL, &bf);
  ENSURE(bf <= 0.3);
  ENSURE(mgOptimiser_counters(ga).generation < 300);
  mgOptimiser_free(ga);

  /* diversity restart: with a threshold of 1 every generation is "converged",
   * so every cycle lasts one generation and noise arrives each time */
  def = mgGa_defaultDef();
  def.seed = 9;
  def.generations = 20;
  def.restart = MG_GA_RESTART_DIVERSITY;
  def.diversity_min = 1.0;
  ENSURE(mgOptimiser_create(&mgGaPaper_class, &def, synthEval, &s, &ga, &err) == 0);
  int g = 0;
  while (!mgOptimiser_done(ga)) {
    ENSURE(mgOptimiser_step(ga, &r, &err) == 0);
    ENSURE(r.cycle == g && r.generation_in_cycle == 0 && r.cycle_ended);
    ENSURE(r.serial == ((g + 1) % 2 == 0 ? 6 : 23));
    g++;
  }
  ENSURE(mgOptimiser_counters(ga).evaluations == 5 + 200 + 19 * 3);
  mgOptimiser_free(ga);
  /* threshold 0: never restarts early (diversity is never negative) */
  def.diversity_min = 0.0;
  ENSURE(mgOptimiser_create(&mgGaPaper_class, &def, synthEval, &s, &ga, &err) == 0);
  ENSURE(mgOptimiser_run(ga, NULL, NULL, &err) == 0);
  ENSURE(mgOptimiser_counters(ga).evaluations == 5 + 200 + 1 * 3);
  ENSURE(mgOptimiser_diversity(ga) >= 0.0 && mgOptimiser_diversity(ga) <= 1.0);
  mgOptimiser_free(ga);

  /* --moves 3 and narrower genes: fragments stay inside 3 blocks of 12 bits */
  def = mgGa_defaultDef();
  def.codec.moves = 3;
  def.codec.turn_bits = 7;
  def.codec.advance_bits = 5;
  def.generations = 20;
  s.codec = def.codec;
  ENSURE(mgOptimiser_create(&mgGaPaper_class, &def, synthEval, &s, &ga, &err) == 0);
  while (!mgOptimiser_done(ga)) {
    ENSURE(mgOptimiser_step(ga, &r, &err) == 0);
    ENSURE(r.fragment >= 0 && r.fragment < 3 && r.serial <= 12);
    ENSURE(s.first[0].nbits == 36);
  }
  mgOptimiser_free(ga);
  ENSURE(mgGa_serial(0, 0, 12) == 12 && mgGa_serial(1, 0, 24) == 6 && mgGa_serial(0, 9, 24) == 14);
}

static void testCache(void) {
  mgError err = {0};
  mgCache *cache;
  ENSURE(mgCache_create(144, &cache, &err) == 0);
  mgRng rng;
  mgRng_seed(&rng, 77);
  enum { N = 5000 };
  static mgChromosome cs[N];
  for (int i = 0; i < N; i++) {
    cs[i].nbits = 144;
    for (int k = 0; k < 144; k++) cs[i].bit[k] = (uint8_t)(mgRng_next(&rng) >> 63);
    mgEvaluation ev;
    memset(&ev, 0, sizeof ev);
    ev.fitness = i;
    ENSURE(mgCache_insert(cache, &cs[i], &ev, &err) == 0);
  }
  ENSURE(mgCache_count(cache) == N);
  for (int i = 0; i < N; i++) {
    const mgEvaluation *ev = mgCache_find(cache, &cs[i]);
    ENSURE(ev && ev->fitness == i);
  }
  /* a one-bit neighbour is a different key */
  mgChromosome c = cs[0];
  c.bit[143] ^= 1;
  ENSURE(mgCache_find(cache, &c) == NULL);
  /* overwrite keeps the count */
  mgEvaluation ev;
  memset(&ev, 0, sizeof ev);
  ev.fitness = -1;
  ENSURE(mgCache_insert(cache, &cs[1], &ev, &err) == 0);
  ENSURE(mgCache_count(cache) == N && mgCache_find(cache, &cs[1])->fitness == -1);
  /* another size is refused */
  c.nbits = 100;
  ENSURE(mgCache_find(cache, &c) == NULL);
  ENSURE(mgCache_insert(cache, &c, &ev, &err) == -1);
  /* FNV-1a of the packed bytes: 144 zero bits = 18 zero bytes */
  mgChromosome z = filled(144, 0);
  uint64_t h = 0xcbf29ce484222325ull;
  for (int i = 0; i < 18; i++) h *= 0x100000001b3ull;
  ENSURE(mgCache_hash(&z) == h);
  mgCache_free(cache);
}

int main(void) {
  testCrossover();
  testRankAndSelfRegulation();
  testOptions();
  testCache();
  testWholeRun();
  return 0;
}
