/* stoprule: the sequential test's error rates and sample counts on
 * synthetic Bernoulli plans (seeded, no simulation) against the exact
 * operating characteristic; the Beta helpers against closed forms; the
 * race's chance of answering with a plan a point worse than the best; the
 * sample ranges; the budget. Prints the figures docs/optimiser.md quotes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ensure.h"
#include "microga/rng.h"
#include "microga/stoprule.h"

#define DECISIONS 20000 /* synthetic plans per true rate */
#define RACES 1000

/* one synthetic test of a plan with true rate p, simulated `batch` samples
 * at a time as a caller with a pool would */
static void runTest(const mgStopRuleDef *def, mgRng *rng, double p, int batch, int64_t *next,
                    mgStopTest *t) {
  unsigned char ok[64];
  mgStopRule_begin(def, next, t);
  int want;
  while ((want = mgStopRule_want(def, t, batch)) > 0) {
    for (int i = 0; i < want; i++) ok[i] = mgRng_double(rng) < p;
    mgStopRule_add(def, t, ok, want);
  }
}

/* P(X_a > X_b) for Beta posteriors with integer parameters: the finite sum
 * over the first parameter of X_a */
static double beatsExact(int s_a, int n_a, int s_b, int n_b) {
  double aa = 1 + s_a, ba = 1 + n_a - s_a, ab = 1 + s_b, bb = 1 + n_b - s_b, sum = 0.0;
#define LB(x, y) (lgamma(x) + lgamma(y) - lgamma((x) + (y)))
  for (int i = 0; i < (int)aa; i++)
    sum += exp(LB(ab + i, ba + bb) - log(ba + i) - LB(1.0 + i, ba) - LB(ab, bb));
#undef LB
  return sum;
}

static void testBeta(void) {
  ENSURE_NEAR(mgStopRule_betaCdf(0.3, 1, 1), 0.3, 1e-12);
  ENSURE_NEAR(mgStopRule_betaCdf(0.9, 5, 1), pow(0.9, 5), 1e-12);
  ENSURE_NEAR(mgStopRule_betaCdf(0.2, 1, 7), 1.0 - pow(0.8, 7), 1e-12);
  /* I_p(k, n - k + 1) = P(Binomial(n, p) >= k), both sides of the switch */
  const int n = 200;
  const double ps[3] = {0.95, 0.97, 0.99};
  for (int j = 0; j < 3; j++)
    for (int k = 185; k <= n; k += 5) {
      double tail = 0.0;
      for (int i = k; i <= n; i++)
        tail += exp(lgamma(n + 1.0) - lgamma(i + 1.0) - lgamma(n - i + 1.0) + i * log(ps[j]) +
                    (n - i) * log1p(-ps[j]));
      ENSURE_NEAR(mgStopRule_betaCdf(ps[j], k, n - k + 1), tail, 1e-10);
    }
  /* the race's comparison against the finite sum, at margin 0 */
  const int cases[4][4] = {
      {18, 20, 15, 20}, {95, 100, 97, 100}, {390, 400, 196, 200}, {50, 50, 199, 200}};
  for (int c = 0; c < 4; c++) {
    const int *k = cases[c];
    ENSURE_NEAR(mgStopRule_beats(k[0], k[1], k[2], k[3], 0.0), beatsExact(k[0], k[1], k[2], k[3]),
                1e-6);
  }
  /* equal evidence: a coin at margin 0, less with a margin */
  ENSURE_NEAR(mgStopRule_beats(196, 200, 196, 200, 0.0), 0.5, 1e-6);
  double m1 = mgStopRule_beats(196, 200, 196, 200, 0.01);
  ENSURE(m1 > 0.2 && m1 < 0.4);
  ENSURE(mgStopRule_beats(200, 200, 150, 200, 0.01) > 0.999999);
  ENSURE(mgStopRule_beats(150, 200, 200, 200, 0.01) < 1e-9);
}

static void testSequential(void) {
  mgStopRuleDef def = mgStopRule_default();
  mgError err;
  ENSURE(mgStopRule_validate(&def, &err) == 0);
  mgStopRuleDef bad = def;
  bad.p1 = 0.9;
  ENSURE(mgStopRule_validate(&bad, &err) == -1 && err.status == 2);
  bad = def;
  bad.n_max = 0;
  ENSURE(mgStopRule_validate(&bad, &err) == -1);

  /* with no failure, acceptance takes ceil(ln 19 / ln(0.985 / 0.95)) = 82 samples */
  int64_t next = 16; /* samples 0..15 were scored */
  mgStopTest t;
  mgStopRule_begin(&def, &next, &t);
  ENSURE(t.first == 16 && next == 16 + def.n_max);
  ENSURE(mgStopRule_want(&def, &t, 1000) == 82 && mgStopRule_want(&def, &t, 16) == 16);
  unsigned char all[100];
  memset(all, 1, sizeof all);
  ENSURE(mgStopRule_add(&def, &t, all, 81) == MG_STOP_UNDECIDED &&
         mgStopRule_want(&def, &t, 16) == 1);
  ENSURE(mgStopRule_add(&def, &t, all, 6) == MG_STOP_ACCEPT && t.n == 82);
  ENSURE(mgStopRule_want(&def, &t, 16) == 0);
  /* three failures at once reject: 3 ln(0.3) is below ln(0.05 / 0.95) */
  mgStopTest r;
  mgStopRule_begin(&def, &next, &r);
  ENSURE(r.first == 16 + def.n_max && next == 16 + 2 * (int64_t)def.n_max);
  const unsigned char fails[5] = {0, 0, 0, 0, 0};
  ENSURE(mgStopRule_add(&def, &r, fails, 2) == MG_STOP_UNDECIDED);
  ENSURE(mgStopRule_add(&def, &r, fails, 3) == MG_STOP_REJECT && r.n == 3 && r.failures == 3);

  /* the decision does not depend on the batch sizes: one recorded sequence
   * fed one at a time and 37 at a time */
  mgRng rng;
  mgRng_seed(&rng, 2026);
  for (int rep = 0; rep < 200; rep++) {
    unsigned char seq[800];
    double p = 0.94 + 0.0002 * rep;
    for (int i = 0; i < def.n_max; i++) seq[i] = mgRng_double(&rng) < p;
    mgStopTest a, b;
    int64_t na = 0, nb = 0;
    mgStopRule_begin(&def, &na, &a);
    mgStopRule_begin(&def, &nb, &b);
    for (int i = 0; i < def.n_max && !a.decision; i++) mgStopRule_add(&def, &a, seq + i, 1);
    for (int i = 0; i < def.n_max && !b.decision; i += 37)
      mgStopRule_add(&def, &b, seq + i, i + 37 > def.n_max ? def.n_max - i : 37);
    ENSURE(a.decision != MG_STOP_UNDECIDED && a.decision == b.decision);
    ENSURE(a.n == b.n && a.failures == b.failures);
    /* and the counts alone give the decision back */
    ENSURE(mgStopRule_decision(&def, a.n, a.failures) == a.decision);
  }

  /* error rates: 20,000 synthetic plans per rate against the exact values */
  const double rates[4] = {0.93, 0.95, 0.98, 0.99};
  printf("sequential test p0 %.3f p1 %.3f alpha %.2f beta %.2f n_max %d, %d decisions a rate\n",
         def.p0, def.p1, def.alpha, def.beta, def.n_max, DECISIONS);
  printf(
      "| true rate | accepted (exact) | accepted (measured) | mean samples (exact) | mean samples "
      "(measured) | max samples |\n");
  double exact_acc[4];
  for (int j = 0; j < 4; j++) {
    double acc, mean_n;
    ENSURE(mgStopRule_operating(&def, rates[j], &acc, &mean_n) == 0);
    exact_acc[j] = acc;
    long accepted = 0, samples = 0;
    int most = 0;
    int64_t first = 0;
    mgRng_seed(&rng, 1000 + (uint64_t)j);
    for (int d = 0; d < DECISIONS; d++) {
      runTest(&def, &rng, rates[j], 16, &first, &t);
      ENSURE(t.decision != MG_STOP_UNDECIDED && t.n <= def.n_max);
      accepted += t.decision == MG_STOP_ACCEPT;
      samples += t.n;
      if (t.n > most) most = t.n;
    }
    ENSURE(first == (int64_t)DECISIONS * def.n_max); /* disjoint ranges, in order */
    double share = (double)accepted / DECISIONS, mean = (double)samples / DECISIONS;
    printf("| %.2f | %.4f | %.4f | %.1f | %.1f | %d |\n", rates[j], acc, share, mean_n, mean, most);
    /* measured within 4.5 standard errors of the exact chance and 3 % of the mean */
    double se = sqrt(acc * (1.0 - acc) / DECISIONS);
    ENSURE(fabs(share - acc) <= 4.5 * se + 1e-4);
    ENSURE(fabs(mean - mean_n) <= 0.03 * mean_n);
    if (rates[j] <= def.p0)
      ENSURE(share <= def.alpha + 4.5 * sqrt(def.alpha * (1 - def.alpha) / DECISIONS));
    if (rates[j] >= def.p1)
      ENSURE(1.0 - share <= def.beta + 4.5 * sqrt(def.beta * (1 - def.beta) / DECISIONS));
  }
  /* exact, about Wald's nominal rates at p0 (95 %: 5.0001 %, his bounds are
   * approximations) and within them beyond p1 (99 %) */
  ENSURE(def.p0 == rates[1] && def.p1 > rates[2] && def.p1 < rates[3]);
  ENSURE(exact_acc[0] < exact_acc[1] && exact_acc[1] <= def.alpha + 1e-4);
  ENSURE(1.0 - exact_acc[3] <= def.beta && 1.0 - exact_acc[3] < 1.0 - exact_acc[2]);
  /* the stated rates, at 95 and 98 %: 5.0 % and 12.2 % */
  double alpha, beta;
  ENSURE(mgStopRule_rates(&def, &alpha, &beta) == 0);
  ENSURE(alpha == exact_acc[1] && beta == 1.0 - exact_acc[2]);
  ENSURE(alpha > 0.049 && alpha < 0.051 && beta > 0.12 && beta < 0.125);
  printf("alpha (a 95 %% plan accepted) %.4f, beta (a 98 %% plan not accepted) %.4f\n", alpha,
         beta);
}

static void testRace(void) {
  mgStopRaceDef def = mgStopRace_default();
  mgError err;
  ENSURE(mgStopRace_validate(&def, &err) == 0);
  mgStopRaceDef bad = def;
  bad.delta = 0.0;
  ENSURE(mgStopRace_validate(&bad, &err) == -1);

  /* each arm its own range after the confirmations' */
  mgStopArm arms[MG_STOPRACE_ARMS_MAX];
  int64_t next = 1000;
  mgStopRace_begin(&def, &next, arms, 3);
  ENSURE(arms[0].first == 1000 && arms[1].first == 1000 + def.n_max &&
         arms[2].first == 1000 + 2 * def.n_max && next == 1000 + 3 * def.n_max);
  /* the first round: every arm up to n_min, the fewest first */
  unsigned char ok[64];
  memset(ok, 1, sizeof ok);
  int arm, count;
  ENSURE(mgStopRace_next(&def, arms, 3, &arm, &count) == 1 && arm == 0 && count == def.batch);
  mgStopRace_add(&arms[0], ok, count);
  ENSURE(mgStopRace_next(&def, arms, 3, &arm, &count) == 1 && arm == 1);
  /* then a leader far ahead ends it: 32 of 32 against 20 of 32 */
  arms[0].n = arms[1].n = arms[2].n = def.n_min;
  arms[0].successes = def.n_min, arms[1].successes = arms[2].successes = 20;
  ENSURE(mgStopRace_leader(arms, 3) == 0 && mgStopRace_next(&def, arms, 3, &arm, &count) == 0);
  /* and a close challenger gets samples: the one with fewer first */
  arms[2].successes = def.n_min - 1;
  ENSURE(mgStopRace_next(&def, arms, 3, &arm, &count) == 1 && arm == 2 && count == def.batch);
  arms[2].n += def.batch, arms[2].successes += def.batch;
  ENSURE(mgStopRace_next(&def, arms, 3, &arm, &count) == 1 && arm == 0);
  /* a pair both at n_max stays undecided and ends the race */
  arms[0].n = arms[2].n = def.n_max, arms[0].successes = arms[2].successes = def.n_max - 8;
  ENSURE(mgStopRace_next(&def, arms, 3, &arm, &count) == 0);
  /* a test's samples count: a plan tested on 300 (290 passed) needs no
   * first round, leads a fresh arm's clean 32, and the fresh arm is drawn on */
  mgStopRace_begin(&def, &next, arms, 2);
  arms[0].prior_n = 300, arms[0].prior_successes = 290;
  ENSURE(mgStopRace_next(&def, arms, 2, &arm, &count) == 1 && arm == 1);
  arms[1].n = arms[1].successes = def.n_min;
  ENSURE(mgStopRace_leader(arms, 2) == 1); /* 33/34 against 291/302 */
  arms[1].successes = def.n_min - 2;       /* 31/34: the tested plan leads */
  ENSURE(mgStopRace_leader(arms, 2) == 0);
  ENSURE(mgStopRace_next(&def, arms, 2, &arm, &count) == 1 && arm == 1);

  /* finalists at 95, 97, 98 and 99 %: a miss is an answer more than a point
   * below the best (95 or 97 %) */
  const double p[4] = {0.97, 0.95, 0.99, 0.98};
  mgRng rng;
  mgRng_seed(&rng, 77);
  long misses = 0, samples = 0, capped = 0;
  for (int r = 0; r < RACES; r++) {
    mgStopRace_begin(&def, &next, arms, 4);
    int steps = 0;
    while (mgStopRace_next(&def, arms, 4, &arm, &count)) {
      ENSURE(arm >= 0 && arm < 4 && count >= 1 && count <= def.batch &&
             arms[arm].n + count <= def.n_max);
      for (int i = 0; i < count; i++) ok[i] = mgRng_double(&rng) < p[arm];
      mgStopRace_add(&arms[arm], ok, count);
      ENSURE(++steps <= 4 * def.n_max);
    }
    int lead = mgStopRace_leader(arms, 4);
    misses += p[lead] < 0.99 - def.margin - 1e-9;
    for (int i = 0; i < 4; i++) samples += arms[i].n, capped += arms[i].n == def.n_max;
  }
  /* today's re-test for comparison: 200 samples each, the best share */
  long fixed_misses = 0;
  for (int r = 0; r < RACES; r++) {
    int best = 0, best_s = -1;
    for (int a = 0; a < 4; a++) {
      int s = 0;
      for (int i = 0; i < 200; i++) s += mgRng_double(&rng) < p[a];
      if (s > best_s) best_s = s, best = a;
    }
    fixed_misses += p[best] < 0.99 - def.margin - 1e-9;
  }
  double miss = (double)misses / RACES, mean = (double)samples / RACES;
  printf(
      "race of 4 finalists at 97, 95, 99, 98 %%, margin %.2f, delta %.2f, n_max %d, batch %d, %d "
      "races:\n"
      "answer more than a point below the best %.4f, mean samples a race %.1f, arms at n_max %ld;\n"
      "200 samples each, the best share: %.4f, 800 samples\n",
      def.margin, def.delta, def.n_max, def.batch, RACES, miss, mean, capped,
      (double)fixed_misses / RACES);
  /* the race's miss rate is about 10 % (4.5 % at n_max 400, which costs
   * twice the samples): 0.13 is 3 standard errors above */
  ENSURE(miss <= 0.13);
  ENSURE(mean < 450.0);
}

static void testBudget(void) {
  mgStopBudgetDef b = {.per_move = 1000,
                       .min = 1000,
                       .max = 12000,
                       .moves = 6,
                       .start_n = 0,
                       .start_successes = 0,
                       .p1 = 0.98};
  /* no evidence: the uniform prior leaves 98 % room */
  ENSURE(mgStopRule_budget(&b) == 5880);
  b.start_n = 300, b.start_successes = 300; /* a start clearly good */
  ENSURE(mgStopRule_budget(&b) == 1000);
  b.start_n = 200, b.start_successes = 180; /* 90 %: surely below 98 % */
  ENSURE(mgStopRule_budget(&b) == 6000);
  b.moves = 24;
  ENSURE(mgStopRule_budget(&b) == 12000);
  b.moves = 6, b.start_n = 250, b.start_successes = 245; /* near the target */
  long mid = mgStopRule_budget(&b);
  printf("budget, 6 moves: no start 5880, start 245/250 %ld, start 180/200 6000 simulations\n",
         mid);
  ENSURE(mid > 1000 && mid < 6000);
  /* a floor: a start surely below half leaves the least, one near the
   * target keeps its budget, and no evidence (start_n 0) ignores it */
  b.floor = 0.5;
  ENSURE(mgStopRule_budget(&b) == mid);
  b.start_n = 128, b.start_successes = 40;
  ENSURE(mgStopRule_budget(&b) == 1000);
  b.start_n = 0, b.start_successes = 0;
  ENSURE(mgStopRule_budget(&b) == 5880);
}

int main(void) {
  testBeta();
  testSequential();
  testRace();
  testBudget();
  return 0;
}
