/* Success rate of a plan under the robot's spread (see include/microga/robust.h). */
#include "microga/robust.h"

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
