/* The robust search's policy: start, confirmation, stop rule, re-test and
 * answer (see include/microga/robust_policy.h). */
#include "microga/robust_policy.h"

#include <string.h>

#include "microga/route.h"

/* ---------------------------------------------------------------- start */

/* the distance fields the legs' margins need, built once each: margin m's
 * wide field is margin m + 4 cm's own where the two inflations are the
 * same double (reused only then, so every field is the one built before),
 * so a stage that tries every margin builds fewer than two a margin */
#define LEGS_MARGINS (MG_POLICY_LEGS_MARGIN_CM - MG_POLICY_LEGS_FINE_MM / 10 + 1 + MG_POLICY_LEGS_FINE_MM / 5)
#define LEGS_FIELDS_MAX (2 * LEGS_MARGINS)

typedef struct LegFields {
  int n;
  double inflate_m[LEGS_FIELDS_MAX];
  mgDistfield *field[LEGS_FIELDS_MAX];
} LegFields;

static const mgDistfield *legField(LegFields *lf, const mgWorld *world, const double goal[2],
                                   const mgCodec *codec, double extra_m, mgError *err) {
  mgDistfieldDef fdef = mgDistfield_planDef(world, codec);
  fdef.inflate_m += extra_m;
  for (int i = 0; i < lf->n; i++)
    if (lf->inflate_m[i] == fdef.inflate_m) return lf->field[i];
  mgDistfield *f;
  if (lf->n == LEGS_FIELDS_MAX || mgDistfield_build(world, goal, &fdef, &f, err) != 0) return NULL;
  lf->inflate_m[lf->n] = fdef.inflate_m;
  lf->field[lf->n++] = f;
  return f;
}

/* the nominal route: the trace keeps out of a field inflated
 * MG_ROUTE_MARGIN_M more than the fitness's, and ends halfway into the
 * goal's tolerance */
static int nominalRoute(const mgWorld *world, const double goal[2], const mgDistfield *field,
                        const mgCodec *codec, double tolerance_m, mgChromosome *route,
                        mgError *err) {
  mgDistfieldDef fdef = mgDistfield_planDef(world, codec);
  fdef.inflate_m += MG_ROUTE_MARGIN_M;
  mgDistfield *margin;
  if (mgDistfield_build(world, goal, &fdef, &margin, err) != 0) return -1;
  const double *s = world->start_xyzrpy;
  int moves = mgRoute_chromosome(margin, field, s[0], s[1], s[5], 0.5 * tolerance_m, codec, route);
  mgDistfield_free(margin);
  return moves;
}

int mgPolicy_start(const mgWorld *world, const double goal[2], const mgDistfield *field,
                   const mgCodec *codec, double tolerance_m, int robust, mgChromosome *route,
                   mgError *err) {
  if (!robust) return nominalRoute(world, goal, field, codec, tolerance_m, route, err);
  LegFields lf = {0};
  int found = 0;
  const double *s = world->start_xyzrpy;
  for (int mm = MG_POLICY_LEGS_MARGIN_CM * 10; mm >= 0 && !found;
       mm -= mm > MG_POLICY_LEGS_FINE_MM ? 10 : 5) {
    const mgDistfield *narrow = legField(&lf, world, goal, codec, mm / 1000.0, err);
    const mgDistfield *wide =
        narrow ? legField(&lf, world, goal, codec, mm / 1000.0 + MG_POLICY_LEGS_CUT_M, err) : NULL;
    if (!wide) {
      found = -1;
      break;
    }
    found = mgRoute_legs(wide, narrow, s[0], s[1], s[5], MG_POLICY_LEGS_STOP_M, codec, route);
  }
  for (int i = 0; i < lf.n; i++) mgDistfield_free(lf.field[i]);
  if (found != 0) return found;
  return nominalRoute(world, goal, field, codec, tolerance_m, route, err);
}

/* --------------------------------------------------------------- policy */

mgPolicy mgPolicy_make(const mgRobustDef *def, const mgCodec *codec, mgCache *cache,
                       mgSampler sampler) {
  mgPolicy p;
  memset(&p, 0, sizeof p);
  p.def = def;
  p.codec = codec;
  p.cache = cache;
  p.sampler = sampler;
  if (def->samples > 0) {
    p.confirm = MG_ROBUST_K_MAX - def->samples;
    if (p.confirm > MG_POLICY_CONFIRM) p.confirm = MG_POLICY_CONFIRM;
  }
  return p;
}

/* best's cache entry when it passed all K scored samples (and so is or was
 * up for confirmation), else NULL */
static const mgEvaluation *perfectBest(const mgPolicy *p, const mgChromosome *best) {
  if (p->def->samples == 0 || p->confirm == 0) return NULL;
  const mgEvaluation *ev = mgCache_find(p->cache, best);
  if (!ev || !ev->reached || ev->robust_samples < p->def->samples ||
      ev->robust_successes < p->def->samples)
    return NULL;
  return ev;
}

int mgPolicy_confirm(mgPolicy *p, const mgChromosome *best, mgError *err) {
  const mgEvaluation *found = perfectBest(p, best);
  if (!found || found->robust_samples > p->def->samples) return 0;
  mgEvaluation ev = *found;
  mgRobustScore sc = {ev.robust_samples, ev.robust_successes, 0.0};
  mgPlan plan;
  mgCodec_decode(p->codec, best, &plan);
  /* numbered after the scored ones: samples K.. of the optimise stream */
  if (mgRobust_confirm(&p->sampler, &plan, p->def->samples, p->confirm, &sc, err) != 0) return -1;
  ev.robust_samples = sc.samples;
  ev.robust_successes = sc.successes;
  return mgCache_insert(p->cache, best, &ev, err);
}

int mgPolicy_stopRule(const mgPolicy *p, const mgChromosome *best) {
  const mgEvaluation *ev = perfectBest(p, best);
  return ev && ev->robust_samples > p->def->samples &&
         ev->robust_samples - ev->robust_successes <= MG_POLICY_CONFIRM_FAIL;
}

int mgPolicy_done(const mgPolicy *p, const mgChromosome *best, long simulations) {
  return mgPolicy_stopRule(p, best) || simulations >= MG_POLICY_SIMULATIONS;
}

/* the answer's order: the largest share of its samples passed, then the
 * most samples, the lowest fitness, the lowest bits */
static int betterChoice(const mgEvaluation *a, const mgChromosome *ca, const mgEvaluation *b,
                        const mgChromosome *cb) {
  long share = (long)a->robust_successes * b->robust_samples -
               (long)b->robust_successes * a->robust_samples;
  if (share != 0) return share > 0;
  if (a->robust_samples != b->robust_samples) return a->robust_samples > b->robust_samples;
  if (a->robust_fitness != b->robust_fitness) return a->robust_fitness < b->robust_fitness;
  return memcmp(ca->bit, cb->bit, (size_t)ca->nbits) < 0;
}

/* the tried plans (more than K samples) that rank first by betterChoice:
 * the first `want` of them, best first */
typedef struct Ranked {
  int samples, want, n;
  mgChromosome c[MG_POLICY_FINALISTS + 1];
  const mgEvaluation *ev[MG_POLICY_FINALISTS + 1];
} Ranked;

static int visitRanked(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  Ranked *r = user;
  const int last = r->want - 1;
  if (!ev->reached || ev->robust_samples <= r->samples) return 0;
  if (r->n > last && !betterChoice(ev, c, r->ev[last], &r->c[last])) return 0;
  int at = r->n > last ? last : r->n++;
  for (; at > 0 && betterChoice(ev, c, r->ev[at - 1], &r->c[at - 1]); at--)
    r->c[at] = r->c[at - 1], r->ev[at] = r->ev[at - 1];
  r->c[at] = *c, r->ev[at] = ev;
  return 0;
}

/* the 64 samples of a tried plan cannot tell 95 % from 98 %: a best found
 * late that passed them is often worse than the start (docs/optimiser.md) */
int mgPolicy_retest(mgPolicy *p, mgError *err) {
  Ranked f = {.samples = p->def->samples, .want = MG_POLICY_FINALISTS};
  mgCache_forEach(p->cache, visitRanked, &f);
  const mgEvaluation *start = p->start ? mgCache_find(p->cache, p->start) : NULL;
  int has_start = 0;
  for (int i = 0; start && i < f.n; i++)
    has_start |= memcmp(f.c[i].bit, p->start->bit, (size_t)f.c[i].nbits) == 0;
  if (start && start->reached && !has_start) f.c[f.n] = *p->start, f.ev[f.n++] = start;
  mgRobustScore best = {0, 0, 0.0};
  p->answered = 0;
  for (int i = 0; i < f.n; i++) {
    mgRobustScore sc = {f.ev[i]->robust_samples, f.ev[i]->robust_successes, 0.0};
    mgPlan plan;
    mgCodec_decode(p->codec, &f.c[i], &plan);
    if (mgRobust_confirm(&p->sampler, &plan, p->def->samples + p->confirm, MG_POLICY_FINAL, &sc,
                         err) != 0) {
      p->answered = 0;
      return -1;
    }
    if (!p->answered || (long)sc.successes * best.samples > (long)best.successes * sc.samples) {
      best = sc;
      p->answer = f.c[i];
      p->answered = 1;
    }
  }
  return 0;
}

void mgPolicy_answer(const mgPolicy *p, const mgChromosome *best, mgChromosome *answer) {
  *answer = *best;
  if (p->answered) {
    *answer = p->answer;
    return;
  }
  const mgEvaluation *ev = mgCache_find(p->cache, best);
  if (p->def->samples == 0 || !ev || !ev->reached) return;
  Ranked r = {.samples = p->def->samples, .want = 1, .n = 1};
  r.c[0] = *best;
  r.ev[0] = ev;
  mgCache_forEach(p->cache, visitRanked, &r);
  *answer = r.c[0];
}
