/* Sequential stop rule on Bernoulli success samples (include/microga/stoprule.h). */
#include "microga/stoprule.h"

#include <math.h>
#include <stdlib.h>

/* mgStopRule_beats: Simpson intervals over the challenged posterior's
 * window of +-MG_BEATS_SD standard deviations around its mean (a Beta near
 * 1 has a long left tail: 9 sd left 4e-6 of Beta(200, 2) out) */
#define MG_BEATS_INTERVALS 384
#define MG_BEATS_SD 16.0
/* continued fraction of the incomplete beta function */
#define MG_CF_ITER_MAX 400
#define MG_CF_EPS 1e-13
#define MG_CF_TINY 1e-300

mgStopRuleDef mgStopRule_default(void) {
  return (mgStopRuleDef){
      .p0 = MG_STOPRULE_BAD, .p1 = 0.985, .alpha = 0.05, .beta = 0.05, .n_max = MG_STOPRULE_N_DEFAULT};
}

int mgStopRule_validate(const mgStopRuleDef *def, mgError *err) {
  if (!(def->p0 > 0.0 && def->p0 < def->p1 && def->p1 < 1.0))
    return mgError_set(err, MG_EXIT_USAGE, "stop rule: need 0 < p0 < p1 < 1 (p0 %g, p1 %g)",
                       def->p0, def->p1);
  if (!(def->alpha > 0.0 && def->alpha < 0.5 && def->beta > 0.0 && def->beta < 0.5))
    return mgError_set(err, MG_EXIT_USAGE, "stop rule: alpha and beta must be in (0, 0.5)");
  if (def->n_max < 1 || def->n_max > MG_STOPRULE_N_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "stop rule: n_max must be 1..%d", MG_STOPRULE_N_MAX);
  return 0;
}

double mgStopRule_llr(const mgStopRuleDef *def, int n, int failures) {
  double per_success = log(def->p1 / def->p0);
  double per_failure = log((1.0 - def->p1) / (1.0 - def->p0));
  return (double)(n - failures) * per_success + (double)failures * per_failure;
}

void mgStopRule_bounds(const mgStopRuleDef *def, double *reject_llr, double *accept_llr) {
  *reject_llr = log(def->beta / (1.0 - def->alpha));
  *accept_llr = log((1.0 - def->beta) / def->alpha);
}

/* the decision after n samples with f failures: the one function that both
 * the running test and the exact operating characteristic use */
static mgStopDecision decide(const mgStopRuleDef *def, int n, int f) {
  double lo, hi;
  mgStopRule_bounds(def, &lo, &hi);
  double llr = mgStopRule_llr(def, n, f);
  if (llr >= hi) return MG_STOP_ACCEPT;
  if (llr <= lo) return MG_STOP_REJECT;
  return n >= def->n_max ? MG_STOP_TRUNCATED : MG_STOP_UNDECIDED;
}

mgStopDecision mgStopRule_decision(const mgStopRuleDef *def, int n, int failures) {
  return decide(def, n, failures);
}

void mgStopRule_begin(const mgStopRuleDef *def, int64_t *next_sample, mgStopTest *t) {
  t->first = *next_sample;
  t->n = 0;
  t->failures = 0;
  t->decision = MG_STOP_UNDECIDED;
  *next_sample += def->n_max;
}

int mgStopRule_want(const mgStopRuleDef *def, const mgStopTest *t, int batch_max) {
  if (t->decision != MG_STOP_UNDECIDED) return 0;
  int rest = def->n_max - t->n;
  if (batch_max < 1) batch_max = 1;
  if (rest > batch_max) rest = batch_max;
  /* successes until the upper bound: the estimate, then the exact count */
  double lo, hi;
  mgStopRule_bounds(def, &lo, &hi);
  double gap = (hi - mgStopRule_llr(def, t->n, t->failures)) / log(def->p1 / def->p0);
  int k = gap < 1.0 ? 1 : gap > (double)rest ? rest : (int)gap;
  while (k > 1 && decide(def, t->n + k - 1, t->failures) == MG_STOP_ACCEPT) k--;
  while (k < rest && decide(def, t->n + k, t->failures) != MG_STOP_ACCEPT) k++;
  return k;
}

mgStopDecision mgStopRule_add(const mgStopRuleDef *def, mgStopTest *t, const unsigned char *ok,
                              int n) {
  for (int i = 0; i < n && t->decision == MG_STOP_UNDECIDED; i++) {
    t->n++;
    t->failures += ok[i] == 0;
    t->decision = decide(def, t->n, t->failures);
  }
  return t->decision;
}

int mgStopRule_operating(const mgStopRuleDef *def, double p, double *accept, double *mean_n) {
  /* mass[f]: the chance of being undecided after n samples with f failures */
  double *mass = calloc((size_t)def->n_max + 2, sizeof *mass);
  double *next = calloc((size_t)def->n_max + 2, sizeof *next);
  if (!mass || !next) {
    free(mass);
    free(next);
    return -1;
  }
  double acc = 0.0, samples = 0.0;
  int fhi = 0; /* mass[f] == 0 for f > fhi */
  mass[0] = 1.0;
  for (int n = 0; n < def->n_max; n++) {
    for (int f = 0; f <= fhi + 1; f++) next[f] = 0.0;
    for (int f = 0; f <= fhi; f++) {
      if (mass[f] == 0.0) continue;
      next[f] += mass[f] * p;
      next[f + 1] += mass[f] * (1.0 - p);
    }
    int top = 0;
    for (int f = 0; f <= fhi + 1; f++) {
      mass[f] = 0.0;
      if (next[f] == 0.0) continue;
      mgStopDecision d = decide(def, n + 1, f);
      if (d == MG_STOP_UNDECIDED) {
        mass[f] = next[f];
        top = f;
        continue;
      }
      samples += next[f] * (double)(n + 1);
      if (d == MG_STOP_ACCEPT) acc += next[f];
    }
    fhi = top;
  }
  free(mass);
  free(next);
  *accept = acc;
  *mean_n = samples;
  return 0;
}

int mgStopRule_rates(const mgStopRuleDef *def, double *alpha, double *beta) {
  double at_bad, at_good, mean_n;
  if (mgStopRule_operating(def, MG_STOPRULE_BAD, &at_bad, &mean_n) != 0 ||
      mgStopRule_operating(def, MG_STOPRULE_GOOD, &at_good, &mean_n) != 0)
    return -1;
  *alpha = at_bad;
  *beta = 1.0 - at_good;
  return 0;
}

/* ln Gamma(x) for x > 0: shifted up to 10, then Stirling's series (error
 * below 1e-12 there). libm's lgamma writes the global signgam */
static double logGamma(double x) {
  double shift = 0.0;
  while (x < 10.0) shift += log(x), x += 1.0;
  double z2 = 1.0 / (x * x);
  double series = (1.0 / 12.0 - z2 * (1.0 / 360.0 - z2 * (1.0 / 1260.0 - z2 / 1680.0))) / x;
  return (x - 0.5) * log(x) - x + 0.5 * log(2.0 * MG_PI) + series - shift;
}

static double logBeta(double a, double b) { return logGamma(a) + logGamma(b) - logGamma(a + b); }

/* the continued fraction of I_x(a, b) (DLMF 8.17.22) by Lentz's method;
 * converges fast for x < (a + 1) / (a + b + 2) */
static double betaFraction(double x, double a, double b) {
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (fabs(d) < MG_CF_TINY) d = MG_CF_TINY;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= MG_CF_ITER_MAX; m++) {
    double even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    double odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
    double coef[2] = {even, odd};
    double delta = 1.0;
    for (int k = 0; k < 2; k++) {
      d = 1.0 + coef[k] * d;
      if (fabs(d) < MG_CF_TINY) d = MG_CF_TINY;
      c = 1.0 + coef[k] / c;
      if (fabs(c) < MG_CF_TINY) c = MG_CF_TINY;
      d = 1.0 / d;
      delta = c * d;
      h *= delta;
    }
    if (fabs(delta - 1.0) < MG_CF_EPS) break;
  }
  return h;
}

double mgStopRule_betaCdf(double x, double a, double b) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  double front = exp(a * log(x) + b * log1p(-x) - logBeta(a, b));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * betaFraction(x, a, b) / a;
  return 1.0 - front * betaFraction(1.0 - x, b, a) / b;
}

double mgStopRule_beats(int s_a, int n_a, int s_b, int n_b, double margin) {
  double aa = 1.0 + s_a, ba = 1.0 + (n_a - s_a);
  double ab = 1.0 + s_b, bb = 1.0 + (n_b - s_b);
  /* P = integral over y of density_b(y) (1 - I_{y + margin}(aa, ba)) */
  double mean = ab / (ab + bb);
  double sd = sqrt(ab * bb / ((ab + bb) * (ab + bb) * (ab + bb + 1.0)));
  double lo = mean - MG_BEATS_SD * sd, hi = mean + MG_BEATS_SD * sd;
  if (lo < 0.0) lo = 0.0;
  if (hi > 1.0 - margin) hi = 1.0 - margin;
  if (hi <= lo) return 0.0;
  double lb = logBeta(ab, bb), step = (hi - lo) / MG_BEATS_INTERVALS, sum = 0.0;
  for (int i = 0; i <= MG_BEATS_INTERVALS; i++) {
    double y = lo + step * i;
    double dens = 0.0;
    if (y > 0.0 && y < 1.0)
      dens = exp((ab - 1.0) * log(y) + (bb - 1.0) * log1p(-y) - lb);
    else if ((y <= 0.0 && ab == 1.0) || (y >= 1.0 && bb == 1.0))
      dens = exp(-lb);
    double w = (i == 0 || i == MG_BEATS_INTERVALS) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * dens * (1.0 - mgStopRule_betaCdf(y + margin, aa, ba));
  }
  /* the left tail below the window, where 1 - I falls least */
  double pr = sum * step / 3.0 +
              mgStopRule_betaCdf(lo, ab, bb) * (1.0 - mgStopRule_betaCdf(lo + margin, aa, ba));
  return pr < 0.0 ? 0.0 : pr > 1.0 ? 1.0 : pr;
}

mgStopRaceDef mgStopRace_default(void) {
  return (mgStopRaceDef){.margin = 0.01, .delta = 0.05, .n_min = 32, .n_max = 160, .batch = 16};
}

int mgStopRace_validate(const mgStopRaceDef *def, mgError *err) {
  if (!(def->margin >= 0.0 && def->margin < 1.0))
    return mgError_set(err, MG_EXIT_USAGE, "race: margin must be in [0, 1)");
  if (!(def->delta > 0.0 && def->delta < 1.0))
    return mgError_set(err, MG_EXIT_USAGE, "race: delta must be in (0, 1)");
  if (def->n_max < 1 || def->n_max > MG_STOPRULE_N_MAX || def->n_min < 0 ||
      def->n_min > def->n_max || def->batch < 1)
    return mgError_set(err, MG_EXIT_USAGE, "race: need 0 <= n_min <= n_max <= %d and batch >= 1",
                       MG_STOPRULE_N_MAX);
  return 0;
}

void mgStopRace_begin(const mgStopRaceDef *def, int64_t *next_sample, mgStopArm *arms, int n_arms) {
  for (int i = 0; i < n_arms; i++) {
    arms[i] = (mgStopArm){.first = *next_sample, .n = 0, .successes = 0};
    *next_sample += def->n_max;
  }
}

/* an arm's samples and successes, its prior's with them */
static int armN(const mgStopArm *a) { return a->n + a->prior_n; }
static int armS(const mgStopArm *a) { return a->successes + a->prior_successes; }

int mgStopRace_leader(const mgStopArm *arms, int n_arms) {
  int best = 0;
  for (int i = 1; i < n_arms; i++) {
    /* posterior means (s + 1) / (n + 2) compared exactly */
    long lhs = (long)(armS(&arms[i]) + 1) * (armN(&arms[best]) + 2);
    long rhs = (long)(armS(&arms[best]) + 1) * (armN(&arms[i]) + 2);
    if (lhs > rhs) best = i;
  }
  return best;
}

int mgStopRace_next(const mgStopRaceDef *def, const mgStopArm *arms, int n_arms, int *arm,
                    int *count) {
  /* the first round: the arm with the fewest samples below n_min */
  int few = -1;
  for (int i = 0; i < n_arms; i++)
    if (armN(&arms[i]) < def->n_min && arms[i].n < def->n_max &&
        (few < 0 || armN(&arms[i]) < armN(&arms[few])))
      few = i;
  if (few >= 0) {
    int rest = def->n_min - armN(&arms[few]);
    *arm = few;
    *count = rest < def->batch ? rest : def->batch;
    return 1;
  }
  int lead = mgStopRace_leader(arms, n_arms);
  double q[MG_STOPRACE_ARMS_MAX];
  for (int i = 0; i < n_arms; i++)
    q[i] = i == lead ? 0.0
                     : mgStopRule_beats(armS(&arms[i]), armN(&arms[i]), armS(&arms[lead]),
                                        armN(&arms[lead]), def->margin);
  /* challengers from the likeliest to beat the leader down, while above delta */
  for (;;) {
    int c = -1;
    for (int i = 0; i < n_arms; i++)
      if (i != lead && q[i] > def->delta && (c < 0 || q[i] > q[c])) c = i;
    if (c < 0) return 0;
    int open_c = arms[c].n < def->n_max, open_l = arms[lead].n < def->n_max;
    if (open_c || open_l) {
      /* the one with fewer samples; the challenger among equals */
      int pick = !open_l || (open_c && armN(&arms[c]) <= armN(&arms[lead])) ? c : lead;
      int rest = def->n_max - arms[pick].n;
      *arm = pick;
      *count = rest < def->batch ? rest : def->batch;
      return 1;
    }
    q[c] = 0.0; /* both at n_max: this pair stays undecided */
  }
}

void mgStopRace_add(mgStopArm *arm, const unsigned char *ok, int n) {
  for (int i = 0; i < n; i++) arm->successes += ok[i] != 0;
  arm->n += n;
}

long mgStopRule_budget(const mgStopBudgetDef *def) {
  int n = def->start_n > 0 ? def->start_n : 0;
  int s = def->start_successes < 0 ? 0 : def->start_successes > n ? n : def->start_successes;
  double room = mgStopRule_betaCdf(def->p1, 1.0 + s, 1.0 + (n - s));
  double reach = n > 0 && def->floor > 0 ? 1.0 - mgStopRule_betaCdf(def->floor, 1.0 + s, 1.0 + (n - s)) : 1.0;
  double sims = (double)def->per_move * (double)def->moves * room * reach;
  if (sims < (double)def->min) return def->min;
  if (sims > (double)def->max) return def->max;
  return lround(sims);
}
