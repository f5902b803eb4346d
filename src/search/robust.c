/* Success rate of a plan under the robot's spread (see include/microga/robust.h). */
#include "microga/robust.h"

#include "microga/distfield.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* perturbed plans simulated per pool batch: bounds memory (8 KB a plan) */
#define MG_ROBUST_BATCH 256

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

int mgRobust_run(mgPool *pool, const mgSpread *spread, const mgPlan *plan, uint64_t stream,
                 long n, mgRobustStats *st, mgEvaluation *each, mgError *err) {
  memset(st, 0, sizeof *st);
  if (n < 1 || n > MG_ROBUST_SAMPLES_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "spread samples must be 1..%d", MG_ROBUST_SAMPLES_MAX);
  mgPlan *plans = malloc(sizeof *plans * MG_ROBUST_BATCH);
  mgEvaluation *ev = malloc(sizeof *ev * MG_ROBUST_BATCH);
  double *dist = malloc(sizeof *dist * (size_t)n);
  if (!plans || !ev || !dist) {
    free(plans);
    free(ev);
    free(dist);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for %ld spread samples", n);
  }
  int rc = 0;
  for (long k0 = 0; k0 < n && rc == 0; k0 += MG_ROBUST_BATCH) {
    int m = (int)(n - k0 < MG_ROBUST_BATCH ? n - k0 : MG_ROBUST_BATCH);
    for (int i = 0; i < m; i++) mgSpread_perturb(spread, plan, stream, k0 + i, &plans[i]);
    rc = mgPool_evaluate(pool, plans, m, ev, err);
    for (int i = 0; rc == 0 && i < m; i++) {
      st->successes += ev[i].reached;
      st->collisions += ev[i].collided;
      st->failed += ev[i].failure != MG_EVAL_OK;
      dist[k0 + i] = ev[i].distance_m;
      if (each) each[k0 + i] = ev[i];
    }
  }
  if (rc == 0) {
    st->n = n;
    st->rate = (double)st->successes / (double)n;
    mgSpread_wilson(st->successes, n, &st->wilson_lo, &st->wilson_hi);
    qsort(dist, (size_t)n, sizeof *dist, cmpDouble);
    st->distance_q50_m = quantile(dist, n, 0.5);
    st->distance_q90_m = quantile(dist, n, 0.9);
    st->distance_max_m = dist[n - 1];
  }
  free(plans);
  free(ev);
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

/* simulates samples [k0, k1) of every candidate in want[] and adds them to score[] */
static int addSamples(mgPool *pool, const mgRobustDef *def, const mgPlan *plans, const int *want,
                      int nwant, int k0, int k1, mgRobustScore *score, mgError *err) {
  int per = k1 - k0, total = nwant * per;
  if (total == 0) return 0;
  mgPlan *batch = calloc((size_t)total, sizeof *batch);
  mgEvaluation *ev = malloc(sizeof *ev * (size_t)total);
  if (!batch || !ev) {
    free(batch);
    free(ev);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for %d spread samples", total);
  }
  for (int w = 0; w < nwant; w++)
    for (int k = k0; k < k1; k++)
      mgSpread_perturb(&def->spread, &plans[want[w]], def->stream, k, &batch[w * per + k - k0]);
  int rc = mgPool_evaluate(pool, batch, total, ev, err);
  for (int w = 0; rc == 0 && w < nwant; w++) {
    mgRobustScore *s = &score[want[w]];
    double sum = s->cost_m * s->samples;
    for (int k = 0; k < per; k++) {
      const mgEvaluation *e = &ev[w * per + k];
      s->successes += e->reached;
      sum += sampleCost(def, e);
    }
    s->samples += per;
    s->cost_m = sum / s->samples;
  }
  free(batch);
  free(ev);
  return rc;
}

int mgRobust_confirm(mgPool *pool, const mgRobustDef *def, const mgSpread *spread,
                     const mgPlan *plan, int first, int n, mgRobustScore *score, mgError *err) {
  if (n < 1 || n > MG_ROBUST_K_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "confirmation samples must be 1..%d", MG_ROBUST_K_MAX);
  mgPlan *batch = malloc(sizeof *batch * (size_t)n);
  mgEvaluation *ev = malloc(sizeof *ev * (size_t)n);
  if (!batch || !ev) {
    free(batch);
    free(ev);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for %d confirmation samples", n);
  }
  for (int k = 0; k < n; k++) mgSpread_perturb(spread, plan, def->stream, first + k, &batch[k]);
  int rc = mgPool_evaluate(pool, batch, n, ev, err);
  for (int k = 0; rc == 0 && k < n; k++) score->successes += ev[k].reached;
  if (rc == 0) score->samples += n;
  free(batch);
  free(ev);
  return rc;
}

int mgRobust_score(mgPool *pool, const mgRobustDef *def, const mgPlan *plans,
                   const mgEvaluation *nominal, int n, mgRobustScore *score, double *fitness,
                   mgError *err) {
  int *want = calloc((size_t)(n > 0 ? n : 1), sizeof *want);
  if (!want) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  int nwant = 0, rc;
  for (int i = 0; i < n; i++) {
    memset(&score[i], 0, sizeof score[i]);
    if (nominal[i].reached) want[nwant++] = i;
  }
  rc = addSamples(pool, def, plans, want, nwant, 0, def->race, score, err);
  if (rc == 0) {
    int keep = 0;
    for (int w = 0; w < nwant; w++)
      if (score[want[w]].samples - score[want[w]].successes <= def->race_fail) want[keep++] = want[w];
    rc = addSamples(pool, def, plans, want, keep, def->race, def->samples, score, err);
  }
  for (int i = 0; rc == 0 && i < n; i++) fitness[i] = mgRobust_fitness(def, &nominal[i], &score[i]);
  free(want);
  return rc;
}
