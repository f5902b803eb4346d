/* Success rate of a plan under the robot's spread (see include/microga/robust.h). */
#include "microga/robust.h"

#include "microga/distfield.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmpDouble(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the q-quantile of sorted v[0..n-1], nearest rank */
static double quantile(const double *v, long n, double q) {
  long i = (long)(q * (double)n + 0.999999) - 1;
  if (i < 0) i = 0;
  if (i >= n) i = n - 1;
  return v[i];
}

int mgRobust_sample(mgPool *pool, const mgSpread *spread, uint64_t stream,
                    const mgPlan *const *plans, int n, long first, long end, mgRobustVisit visit,
                    void *user, mgError *err) {
  long per = end - first, total = per * n;
  if (total <= 0) return 0;
  int size = total < MG_ROBUST_BATCH ? (int)total : MG_ROBUST_BATCH;
  mgPlan *batch = malloc(sizeof *batch * (size_t)size);
  mgEvaluation *ev = malloc(sizeof *ev * (size_t)size);
  if (!batch || !ev) {
    free(batch);
    free(ev);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for %ld spread samples", total);
  }
  int rc = 0;
  /* t numbers the executions plan after plan: plan t / per, sample first + t % per */
  for (long t0 = 0; t0 < total && rc == 0; t0 += MG_ROBUST_BATCH) {
    int m = (int)(total - t0 < MG_ROBUST_BATCH ? total - t0 : MG_ROBUST_BATCH);
    for (int i = 0; i < m; i++)
      mgSpread_perturb(spread, plans[(t0 + i) / per], stream, first + (t0 + i) % per, &batch[i]);
    rc = mgPool_evaluate(pool, batch, m, ev, err);
    for (int i = 0; rc == 0 && i < m; i++)
      visit(user, (int)((t0 + i) / per), first + (t0 + i) % per, &ev[i]);
  }
  free(batch);
  free(ev);
  return rc;
}

static int poolSample(void *ctx, const mgPlan *const *plans, int n, long first, long end,
                      mgRobustVisit visit, void *user, mgError *err) {
  const mgRobustPoolSampler *ps = ctx;
  return mgRobust_sample(ps->pool, ps->spread, ps->stream, plans, n, first, end, visit, user, err);
}

mgSampler mgRobust_poolSampler(mgRobustPoolSampler *ps) {
  mgSampler s = {poolSample, ps};
  return s;
}

/* mgRobust_run's tally */
typedef struct RunTally {
  mgRobustStats *st;
  double *dist;
  mgEvaluation *each;
} RunTally;

static void tallyRun(void *user, int plan, long k, const mgEvaluation *ev) {
  (void)plan;
  RunTally *t = user;
  t->st->successes += ev->reached;
  t->st->collisions += ev->collided;
  t->st->failed += ev->failure != MG_EVAL_OK;
  t->dist[k] = ev->distance_m;
  if (t->each) t->each[k] = *ev;
}

int mgRobust_run(mgPool *pool, const mgSpread *spread, const mgPlan *plan, uint64_t stream,
                 long n, mgRobustStats *st, mgEvaluation *each, mgError *err) {
  memset(st, 0, sizeof *st);
  if (n < 1 || n > MG_ROBUST_SAMPLES_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "spread samples must be 1..%d", MG_ROBUST_SAMPLES_MAX);
  double *dist = malloc(sizeof *dist * (size_t)n);
  if (!dist) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for %ld spread samples", n);
  RunTally t = {st, dist, each};
  int rc = mgRobust_sample(pool, spread, stream, &plan, 1, 0, n, tallyRun, &t, err);
  if (rc == 0) {
    st->n = n;
    st->rate = (double)st->successes / (double)n;
    mgSpread_wilson(st->successes, n, &st->wilson_lo, &st->wilson_hi);
    qsort(dist, (size_t)n, sizeof *dist, cmpDouble);
    st->distance_q50_m = quantile(dist, n, 0.5);
    st->distance_q90_m = quantile(dist, n, 0.9);
    st->distance_max_m = dist[n - 1];
  }
  free(dist);
  return rc;
}

static double guide(const mgRobustDef *def, const mgEvaluation *ev) {
  return def->field ? mgDistfield_fitness(def->field, ev, def->penalty_m) : ev->fitness;
}

static double sampleCost(const mgRobustDef *def, const mgEvaluation *ev) {
  if (ev->reached) return fmax(0.0, ev->distance_m - 0.5 * def->tolerance_m);
  return fmax(guide(def, ev), def->tolerance_m);
}

double mgRobust_fitness(const mgRobustDef *def, const mgEvaluation *nominal,
                        const mgRobustScore *score) {
  if (!nominal->reached || score->samples == 0) return fmax(guide(def, nominal), def->tolerance_m);
  double c = score->cost_m;
  return def->tolerance_m * c / (c + MG_ROBUST_SCALE_M);
}

/* addSamples' tally: sums of sample costs per candidate */
typedef struct ScoreTally {
  const mgRobustDef *def;
  const int *want;
  mgRobustScore *score;
  double *sum; /* per want[] entry: the cost sum so far */
} ScoreTally;

static void tallyScore(void *user, int w, long k, const mgEvaluation *ev) {
  (void)k;
  ScoreTally *t = user;
  t->score[t->want[w]].successes += ev->reached;
  t->sum[w] += sampleCost(t->def, ev);
}

/* simulates samples [k0, k1) of every candidate in want[] and adds them to score[] */
static int addSamples(const mgSampler *sampler, const mgRobustDef *def, const mgPlan *plans,
                      const int *want, int nwant, int k0, int k1, mgRobustScore *score,
                      mgError *err) {
  int per = k1 - k0;
  if (nwant * per == 0) return 0;
  const mgPlan **list = calloc((size_t)nwant, sizeof *list);
  double *sum = malloc(sizeof *sum * (size_t)nwant);
  if (!list || !sum) {
    free(list);
    free(sum);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for %d spread samples", nwant * per);
  }
  for (int w = 0; w < nwant; w++) {
    list[w] = &plans[want[w]];
    sum[w] = score[want[w]].cost_m * score[want[w]].samples;
  }
  ScoreTally t = {def, want, score, sum};
  int rc = sampler->sample(sampler->ctx, list, nwant, k0, k1, tallyScore, &t, err);
  for (int w = 0; rc == 0 && w < nwant; w++) {
    mgRobustScore *s = &score[want[w]];
    s->samples += per;
    s->cost_m = sum[w] / s->samples;
  }
  free(list);
  free(sum);
  return rc;
}

/* mgRobust_outcomes' tally: sample first + i into ok[i] */
typedef struct Outcomes {
  long first;
  unsigned char *ok;
} Outcomes;

static void tallyOutcome(void *user, int plan, long k, const mgEvaluation *ev) {
  (void)plan;
  Outcomes *o = user;
  o->ok[k - o->first] = ev->reached != 0;
}

int mgRobust_outcomes(const mgSampler *sampler, const mgPlan *plan, long first, int n,
                      unsigned char *ok, mgError *err) {
  if (n < 1 || n > MG_ROBUST_K_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "confirmation samples must be 1..%d", MG_ROBUST_K_MAX);
  Outcomes o = {first, ok};
  return sampler->sample(sampler->ctx, &plan, 1, first, first + n, tallyOutcome, &o, err);
}

int mgRobust_score(const mgSampler *sampler, const mgRobustDef *def, const mgPlan *plans,
                   const mgEvaluation *nominal, int n, mgRobustScore *score, double *fitness,
                   mgError *err) {
  int *want = calloc((size_t)(n > 0 ? n : 1), sizeof *want);
  if (!want) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  int nwant = 0, rc;
  for (int i = 0; i < n; i++) {
    memset(&score[i], 0, sizeof score[i]);
    if (nominal[i].reached) want[nwant++] = i;
  }
  rc = addSamples(sampler, def, plans, want, nwant, 0, def->race, score, err);
  if (rc == 0) {
    int keep = 0;
    for (int w = 0; w < nwant; w++)
      if (score[want[w]].samples - score[want[w]].successes <= def->race_fail) want[keep++] = want[w];
    rc = addSamples(sampler, def, plans, want, keep, def->race, def->samples, score, err);
  }
  for (int i = 0; rc == 0 && i < n; i++) fitness[i] = mgRobust_fitness(def, &nominal[i], &score[i]);
  free(want);
  return rc;
}
