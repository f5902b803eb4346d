/* The robust search's policy: start, confirmation, stop rule, re-test and
 * answer (see include/microga/robust_policy.h). */
#include "microga/robust_policy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "microga/clearmap.h"
#include "microga/route.h"

/* ---------------------------------------------------------------- start */

/* the distance fields the legs' margins need, built once each: margin m's
 * wide field is margin m + 4 cm's own where the two inflations are the
 * same double (reused only then, so every field is the one built before),
 * so a stage that tries every margin builds fewer than two a margin */
#define MARGINS(cm) ((cm) - MG_POLICY_LEGS_FINE_MM / 10 + 1 + MG_POLICY_LEGS_FINE_MM / 5)
#define LEGS_MARGINS MARGINS(MG_POLICY_MOVES_MARGIN_MAX_CM)
#define LEGS_FIELDS_MAX (2 * LEGS_MARGINS)

typedef struct LegFields {
  int n;
  double inflate_m[LEGS_FIELDS_MAX];
  mgDistfield *field[LEGS_FIELDS_MAX];
  mgClearmap *field_clear[LEGS_FIELDS_MAX]; /* field i's own clearance, once a cut needs it */
  const mgClearmap *clear; /* the clearance of the fitness's inflation, which the legs are widened on */
  mgClearmap *own;          /* clear when built here, not the caller's (mgPolicyKin.clear) */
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
  lf->field_clear[lf->n] = NULL;
  lf->field[lf->n++] = f;
  return f;
}

/* the clearance map of f, one of lf's fields, built once */
static const mgClearmap *fieldClear(LegFields *lf, const mgDistfield *f, mgError *err) {
  for (int i = 0; i < lf->n; i++)
    if (lf->field[i] == f) {
      if (!lf->field_clear[i] && mgClearmap_build(f, &lf->field_clear[i], err) != 0) return NULL;
      return lf->field_clear[i];
    }
  return NULL;
}

int mgPolicy_kinSuccesses(const mgPolicyKin *kin, const mgClearmap *clear, const mgWorld *world,
                          const double goal[2], const mgCodec *codec, const mgChromosome *c,
                          long first, int n) {
  mgPlan plan;
  mgCodec_decode(codec, c, &plan);
  const double *s = world->start_xyzrpy, start[3] = {s[0], s[1], s[5]};
  return mgClearmap_spread(clear, start, &plan, kin->spread, kin->stream, first, n, goal,
                           kin->tolerance_m);
}

/* legs of codec scored on n samples of the kinematic spread (mgRouteLegsDef.score) */
typedef struct KinScore {
  const mgClearmap *clear;
  const mgWorld *world;
  const double *goal;
  const mgCodec *codec;
  const mgPolicyKin *kin;
  int n;
  int scores, step, steps; /* scored so far; the progress's step and its most */
} KinScore;

/* the legs' progress: step of steps */
static void legsPhase(const mgPolicyKin *kin, int step, int steps) {
  if (kin && kin->phase) kin->phase(kin->phase_user, MG_POLICY_PHASE_LEGS, step, steps);
}

static double kinScore(void *user, const mgChromosome *c) {
  KinScore *k = user;
  if (++k->scores % 50 == 0) legsPhase(k->kin, k->step, k->steps);
  return mgPolicy_kinSuccesses(k->kin, k->clear, k->world, k->goal, k->codec, c, 0, k->n);
}

/* the kinematic samples legs of `moves` moves are ranked on: a sample's cost
 * grows with the way's length, so a long maze's legs get fewer */
static int kinSamples(int moves) {
  int n = MG_POLICY_KIN_SAMPLES * MG_POLICY_MOVES_PAPER / (moves > 0 ? moves : 1);
  return n < MG_POLICY_KIN_SAMPLES_MIN    ? MG_POLICY_KIN_SAMPLES_MIN
         : n > MG_POLICY_KIN_SAMPLES ? MG_POLICY_KIN_SAMPLES
                                     : n;
}

/* the caps the legs at a margin are widened to, in turn (m) */
static const double kWidenCaps[] = {0.0, 0.05, 0.075, 0.10, 0.125, 0.15, 0.20, 0.30, 0.40};
#define WIDEN_CAPS ((int)(sizeof kWidenCaps / sizeof kWidenCaps[0]))

/* the caps legs cut at margin mm are tried at into caps (WIDEN_CAPS at
 * most): as cut and each above mm up to cap_max_m, ranked on kin; kin NULL
 * (nothing to rank them on): cap_max_m alone. Returns their number */
static int capsAt(int mm, double cap_max_m, const mgPolicyKin *kin, double *caps) {
  if (!kin) {
    caps[0] = cap_max_m;
    return 1;
  }
  int n = 0;
  for (int i = 0; i < WIDEN_CAPS && kWidenCaps[i] <= cap_max_m + 1e-9; i++)
    if (i == 0 || kWidenCaps[i] > mm / 1000.0) caps[n++] = kWidenCaps[i]; /* else kept already */
  return n;
}

/* the legs at margin mm (the fields built with fields_codec's reach, once;
 * the cut mgRouteLegsDef.legs_first) in legs_codec's moves, widened to each
 * of caps (n_caps of them; 0: as cut), the one kin passes most often kept
 * (kin NULL: caps[0]) and, with
 * polish, polished on kin, into out, with that cap into *cap_m and kin's
 * successes into *kin_successes (either may be NULL); step of steps: the
 * progress. Returns the moves (0: none within legs_codec's), -1 when a
 * field fails */
static int legsAt(LegFields *lf, const mgWorld *world, const double goal[2],
                  const mgCodec *fields_codec, int mm, int legs_first, const mgCodec *legs_codec,
                  const double *caps, int n_caps, const mgPolicyKin *kin, int polish, int step,
                  int steps, mgChromosome *out, double *cap_m, int *kin_successes, mgError *err) {
  if (!lf->clear) {
    const mgDistfield *base = legField(lf, world, goal, fields_codec, 0.0, err);
    if (!base || mgClearmap_build(base, &lf->own, err) != 0) return -1;
    lf->clear = lf->own;
  }
  const mgDistfield *narrow = legField(lf, world, goal, fields_codec, mm / 1000.0, err);
  const mgDistfield *wide =
      narrow ? legField(lf, world, goal, fields_codec, mm / 1000.0 + MG_POLICY_LEGS_CUT_M, err)
             : NULL;
  const mgClearmap *narrow_clear = wide ? fieldClear(lf, narrow, err) : NULL;
  if (!narrow_clear) return -1;
  const double *s = world->start_xyzrpy;
  KinScore ks = {lf->clear, world, goal, legs_codec, kin, kinSamples(legs_codec->moves), 0, step,
                 steps};
  mgRouteLegsDef def = {lf->clear, caps, kin ? n_caps : 1, kin ? kinScore : NULL, &ks,
                        kin && polish ? MG_POLICY_POLISH_SCORES : 0, legs_first, narrow_clear};
  mgRouteLegsPick pick = {0, 0.0};
  int moves = mgRoute_legs(wide, narrow, &def, s[0], s[1], s[5], MG_POLICY_LEGS_STOP_M, legs_codec,
                           out, &pick);
  if (cap_m) *cap_m = caps[pick.cap];
  if (kin_successes) *kin_successes = (int)pick.score;
  return moves;
}

/* the least clearance (m) legs of codec (its moves) keep, on lf's map */
static double legsClearance(const LegFields *lf, const mgWorld *world, const mgCodec *codec,
                            const mgChromosome *legs) {
  mgPlan plan;
  mgCodec_decode(codec, legs, &plan);
  const double *s = world->start_xyzrpy;
  return mgClearmap_plan(lf->clear, s[0], s[1], s[5], &plan);
}

static void freeFields(LegFields *lf) {
  for (int i = 0; i < lf->n; i++) {
    mgDistfield_free(lf->field[i]);
    mgClearmap_free(lf->field_clear[i]);
  }
  mgClearmap_free(lf->own);
  lf->n = 0;
  lf->clear = lf->own = NULL;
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
                   const mgCodec *codec, double tolerance_m, int robust, const mgPolicyKin *kin,
                   mgChromosome *route, mgError *err) {
  if (!robust) return nominalRoute(world, goal, field, codec, tolerance_m, route, err);
  LegFields lf = {0};
  if (kin && kin->clear && kin->clear_moves == codec->moves) lf.clear = kin->clear;
  int found = 0;
  for (int mm = MG_POLICY_LEGS_MARGIN_CM * 10; mm >= 0 && !found;
       mm -= mm > MG_POLICY_LEGS_FINE_MM ? 10 : 5) {
    double caps[WIDEN_CAPS];
    int n_caps = capsAt(mm, MG_POLICY_LEGS_MARGIN_CM / 100.0, kin, caps);
    found = legsAt(&lf, world, goal, codec, mm, 0, codec, caps, n_caps, kin, 1, 0, 1, route, NULL,
                   NULL, err);
  }
  freeFields(&lf);
  if (found != 0) return found;
  return nominalRoute(world, goal, field, codec, tolerance_m, route, err);
}

/* one margin's legs, the moves they take, and their samples under the spread */
typedef struct MovesCandidate {
  int moves;
  int legs_first;               /* the cut (mgRouteLegsDef) */
  double margin_m, clearance_m; /* the cut's margin; the widened legs' clearance */
  double cap_m;                 /* the widening's cap (m) */
  int kin;                      /* successes of kinSamples(moves) under the kinematic spread */
  int rank;                     /* successes of MG_POLICY_KIN_RANK samples after the polish's */
  int top;                      /* among the kinematic spread's best: polished and simulated */
  mgChromosome legs; /* encoded with `moves` moves */
  int samples, successes;
} MovesCandidate;

/* candidate c's outcomes on samples [first, first + n) of the sampler's
 * stream, step of steps of the legs' progress */
static int sampleCandidate(const mgSampler *sampler, const mgCodec *codec, MovesCandidate *c,
                           long first, int n, const mgPolicyKin *kin, int step, int steps,
                           mgError *err) {
  mgCodec cc = *codec;
  cc.moves = c->moves;
  mgPlan plan;
  mgCodec_decode(&cc, &c->legs, &plan);
  unsigned char ok[MG_POLICY_CONFIRM_BATCH];
  for (int done = 0; done < n;) {
    legsPhase(kin, step, steps);
    int k = n - done < MG_POLICY_CONFIRM_BATCH ? n - done : MG_POLICY_CONFIRM_BATCH;
    if (mgRobust_outcomes(sampler, &plan, first + done, k, ok, err) != 0) return -1;
    for (int i = 0; i < k; i++) c->successes += ok[i] != 0;
    c->samples += k, done += k;
  }
  return 0;
}

/* candidate c's rate under the kinematic spread, on the ranking's samples */
static double kinRate(const MovesCandidate *c) { return (double)c->rank / MG_POLICY_KIN_RANK; }

/* c's successes on the ranking's samples: past the polish's and the race
 * prior's, and more of them than a long maze's polish can afford, so the
 * best of many candidates is not the luckiest on a few samples */
static int rankSamples(const LegFields *lf, const mgWorld *world, const double goal[2],
                       const mgCodec *codec, const mgPolicyKin *kin, const MovesCandidate *c) {
  mgCodec exact = *codec;
  exact.moves = c->moves;
  return mgPolicy_kinSuccesses(kin, lf->clear, world, goal, &exact, &c->legs,
                               MG_POLICY_KIN_RANK_FIRST, MG_POLICY_KIN_RANK);
}

/* the candidates whose kinematic rate is above k's (or as high, listed before it) */
static int kinRank(const MovesCandidate *cand, int n, int k) {
  const double rk = kinRate(&cand[k]);
  int above = 0;
  for (int j = 0; j < n; j++) {
    const double rj = kinRate(&cand[j]);
    above += rj > rk || (rj == rk && j < k);
  }
  return above;
}

/* c ranks before d (both simulated on as many samples): the higher mean
 * of the simulated and the kinematic rate, then fewer moves */
static int betterCandidate(const MovesCandidate *c, const MovesCandidate *d) {
  double score = (double)(c->successes - d->successes) / c->samples + kinRate(c) - kinRate(d);
  return score != 0 ? score > 0 : c->moves < d->moves;
}

int mgPolicy_moves(const mgWorld *world, const double goal[2], const mgCodec *codec,
                   int max_moves, const mgSampler *sampler, int robust_k, const mgPolicyKin *kin,
                   mgPolicyMoves *out, mgError *err) {
  const int sim_n = MG_POLICY_MOVES_SAMPLES_K * robust_k;
  LegFields lf = {0};
  const double *s = world->start_xyzrpy;
  memset(out, 0, sizeof *out);
  out->moves = MG_POLICY_MOVES_PAPER;
  /* the paper's number first, as the start takes its legs, down to
   * MG_POLICY_MOVES_MARGIN_MM: most worlds stop here */
  mgCodec paper = *codec;
  paper.moves = MG_POLICY_MOVES_PAPER;
  if (kin && kin->clear && kin->clear_moves == paper.moves) lf.clear = kin->clear;
  const double crow_m = hypot(goal[0] - s[0], goal[1] - s[1]);
  const double move_m = codec->advance_max_cm / 100.0;
  for (int mm = MG_POLICY_LEGS_MARGIN_CM * 10;
       mm >= MG_POLICY_MOVES_MARGIN_MM && !out->found && crow_m <= paper.moves * move_m;
       mm -= mm > MG_POLICY_LEGS_FINE_MM ? 10 : 5) {
    double caps[WIDEN_CAPS];
    int n_caps = capsAt(mm, MG_POLICY_LEGS_MARGIN_CM / 100.0, kin, caps);
    int n = legsAt(&lf, world, goal, &paper, mm, 0, &paper, caps, n_caps, kin, 1, 0, 1, &out->legs,
                   NULL, &out->kin_successes, err);
    if (n < 0) {
      freeFields(&lf);
      return -1;
    }
    if (n > 0) {
      out->found = 1, out->margin_m = mm / 1000.0, out->candidates = 1;
      out->kin_samples = kin ? kinSamples(paper.moves) : 0;
      out->clearance_m = legsClearance(&lf, world, &paper, &out->legs);
    }
  }
  freeFields(&lf);
  if (out->found) return 0;
  /* the fields of the candidates reach as far as their moves do; a goal
   * farther than that in a straight line has no legs to find */
  mgCodec most = *codec;
  most.moves = max_moves;
  if (crow_m > max_moves * move_m) return 0;
  /* with kin, two cuts a margin: the fewest moves and the fewest legs */
  const int cuts = kin ? 2 : 1;
  MovesCandidate *cand = malloc(sizeof *cand * LEGS_MARGINS * (size_t)cuts);
  if (!cand) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for the moves' candidates");
  int status = 0, n_cand = 0;
  /* from the widest margin down, each margin's legs (the same legs once),
   * until the paper's number fits */
  const int steps = LEGS_MARGINS + 2 * MG_POLICY_MOVES_SIMULATED;
  int step = 0;
  for (int mm = MG_POLICY_MOVES_MARGIN_MAX_CM * 10, paper_fits = 0; mm >= 0 && !paper_fits;
       mm -= mm > MG_POLICY_LEGS_FINE_MM ? 10 : 5) {
    legsPhase(kin, step++, steps);
    mgChromosome cut0; /* the fewest moves' legs as cut */
    memset(&cut0, 0, sizeof cut0);
    for (int cut = 0; cut < cuts && status == 0; cut++) {
      mgChromosome c;
      const double as_cut = 0.0;
      int n = legsAt(&lf, world, goal, &most, mm, cut, &most, &as_cut, 1, NULL, 0, 0, 0, &c, NULL,
                     NULL, err);
      if (n < 0) {
        status = -1;
        break;
      }
      if (n == 0) continue;
      if (cut == 0) cut0 = c;
      else if (memcmp(&c, &cut0, sizeof c) == 0) continue; /* cut as the fewest moves: not widened twice */
      if (n < MG_POLICY_MOVES_PAPER) n = MG_POLICY_MOVES_PAPER;
      paper_fits |= cut == 0 && n == MG_POLICY_MOVES_PAPER;
      MovesCandidate *m = &cand[n_cand];
      memset(m, 0, sizeof *m);
      m->moves = n, m->legs_first = cut, m->margin_m = mm / 1000.0;
      mgCodec exact = *codec;
      exact.moves = n;
      double caps[WIDEN_CAPS];
      int n_caps = capsAt(mm, MG_POLICY_MOVES_CAP_MAX_CM / 100.0, kin, caps);
      if (legsAt(&lf, world, goal, &most, mm, cut, &exact, caps, n_caps, kin, 0, step - 1, steps,
                 &m->legs, &m->cap_m, &m->kin, err) < 0) {
        status = -1;
        break;
      }
      m->clearance_m = legsClearance(&lf, world, &exact, &m->legs);
      int seen = 0; /* the same legs as a wider margin's or the other cut's */
      for (int k = 0; k < n_cand; k++)
        seen |= cand[k].moves == n && memcmp(cand[k].legs.bit, m->legs.bit, (size_t)m->legs.nbits) == 0;
      if (seen) continue;
      if (kin) m->rank = rankSamples(&lf, world, goal, codec, kin, m);
      n_cand++;
    }
    if (status != 0) break;
  }
  /* the kinematic spread's best few (all chosen before any is polished),
   * polished on it and ranked again */
  for (int k = 0; k < n_cand && status == 0 && kin; k++)
    cand[k].top = kinRank(cand, n_cand, k) < MG_POLICY_MOVES_SIMULATED;
  for (int k = 0; k < n_cand && status == 0 && kin; k++) {
    if (!cand[k].top) continue;
    mgCodec exact = *codec;
    exact.moves = cand[k].moves;
    step = step > LEGS_MARGINS ? step : LEGS_MARGINS;
    legsPhase(kin, step, steps);
    status = legsAt(&lf, world, goal, &most, (int)lround(cand[k].margin_m * 1000.0),
                    cand[k].legs_first, &exact, &cand[k].cap_m, 1, kin, 1, step++, steps,
                    &cand[k].legs, NULL, &cand[k].kin, err) < 0
                 ? -1
                 : 0;
    cand[k].clearance_m = legsClearance(&lf, world, &exact, &cand[k].legs);
    cand[k].rank = rankSamples(&lf, world, goal, codec, kin, &cand[k]);
  }
  freeFields(&lf);
  if (status == 0 && n_cand > 0) {
    out->found = 1;
    out->candidates = n_cand;
    /* without a sampler the first at or below MG_POLICY_MOVES_MARGIN_MM (or
     * the narrowest); else the kinematic spread's best few simulated, all
     * on the same samples, and the one whose simulated and kinematic rates
     * average highest wins */
    int pick = n_cand - 1;
    if (!sampler || robust_k <= 0 || !kin || n_cand == 1) {
      for (int k = n_cand - 1; k >= 0; k--)
        if (cand[k].margin_m <= MG_POLICY_MOVES_MARGIN_MM / 1000.0 + 1e-9) pick = k;
    } else {
      for (int k = 0; k < n_cand && status == 0; k++)
        if (cand[k].top)
          status = sampleCandidate(sampler, codec, &cand[k], MG_POLICY_MOVES_FIRST_SAMPLE, sim_n, kin,
                                   step++, steps, err);
      /* (a sampler that failed leaves some unsampled: the run ends anyway) */
      pick = -1;
      for (int k = 0; k < n_cand; k++)
        if (cand[k].samples > 0 && (pick < 0 || betterCandidate(&cand[k], &cand[pick]))) pick = k;
      if (pick < 0) pick = n_cand - 1;
    }
    out->moves = cand[pick].moves;
    out->margin_m = cand[pick].margin_m;
    out->clearance_m = cand[pick].clearance_m;
    out->samples = cand[pick].samples;
    out->kin_successes = kin ? cand[pick].rank : cand[pick].kin;
    out->kin_samples = kin ? MG_POLICY_KIN_RANK : kinSamples(cand[pick].moves);
    out->successes = cand[pick].successes;
    out->legs = cand[pick].legs;
  }
  free(cand);
  return status;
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
  p.confirm = def->samples > 0;
  p.rule = mgStopRule_default();
  p.race = mgStopRace_default();
  return p;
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

/* an entry's test accepted it */
static int acceptedEntry(const mgStopRuleDef *rule, const mgEvaluation *ev) {
  return ev->reached && ev->test_samples > 0 &&
         mgStopRule_decision(rule, ev->test_samples, ev->test_failures) == MG_STOP_ACCEPT;
}

/* the tested plans that rank first by betterChoice: the first `want` of
 * them, best first */
typedef struct Ranked {
  int want, n;
  const mgStopRuleDef *accepted; /* not NULL: only the plans its test accepted */
  mgChromosome c[MG_POLICY_FINALISTS + 1];
  const mgEvaluation *ev[MG_POLICY_FINALISTS + 1];
} Ranked;

static int visitRanked(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  Ranked *r = user;
  const int last = r->want - 1;
  if (!ev->reached || ev->test_samples == 0) return 0;
  if (r->accepted && !acceptedEntry(r->accepted, ev)) return 0;
  if (r->n > last && !betterChoice(ev, c, r->ev[last], &r->c[last])) return 0;
  int at = r->n > last ? last : r->n++;
  for (; at > 0 && betterChoice(ev, c, r->ev[at - 1], &r->c[at - 1]); at--)
    r->c[at] = r->c[at - 1], r->ev[at] = r->ev[at - 1];
  r->c[at] = *c, r->ev[at] = ev;
  return 0;
}

/* c's cache entry when it is up for its test: not tested yet and, unless
 * it is the start (built, not selected on its samples: any of them, even
 * the 4-sample race's), scored on all K with at most MG_POLICY_TEST_SLACK
 * failures; else NULL */
static const mgEvaluation *untested(const mgPolicy *p, const mgChromosome *c, int start) {
  if (!p->confirm) return NULL;
  const mgEvaluation *ev = mgCache_find(p->cache, c);
  if (!ev || !ev->reached || ev->test_samples > 0) return NULL;
  if (!start && (ev->robust_samples < p->def->samples ||
                 ev->robust_samples - ev->robust_successes > MG_POLICY_TEST_SLACK))
    return NULL;
  return ev;
}

static int countTested(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  (void)c;
  *(int *)user += ev->test_samples > 0;
  return 0;
}

/* the first sample after every test's range: K + (plans tested) x n_max,
 * a function of the cache alone */
static int64_t nextRange(const mgPolicy *p) {
  int n = 0;
  mgCache_forEach(p->cache, countTested, &n);
  return (int64_t)p->def->samples + (int64_t)n * p->rule.n_max;
}

/* the test of plan c on its own range, into its cache entry */
static int confirmPlan(mgPolicy *p, const mgChromosome *c, const mgEvaluation *found,
                       mgError *err) {
  mgEvaluation ev = *found;
  int64_t next = nextRange(p);
  mgStopTest t;
  mgStopRule_begin(&p->rule, &next, &t);
  mgPlan plan;
  mgCodec_decode(p->codec, c, &plan);
  int want;
  unsigned char ok[MG_POLICY_CONFIRM_BATCH];
  while ((want = mgStopRule_want(&p->rule, &t, MG_POLICY_CONFIRM_BATCH)) > 0) {
    if (p->phase) p->phase(p->phase_user, MG_POLICY_PHASE_CONFIRM, t.n, p->rule.n_max);
    if (mgRobust_outcomes(&p->sampler, &plan, (long)(t.first + t.n), want, ok, err) != 0)
      return -1;
    mgStopRule_add(&p->rule, &t, ok, want);
  }
  ev.robust_samples += t.n;
  ev.robust_successes += t.n - t.failures;
  ev.test_samples = t.n;
  ev.test_failures = t.failures;
  return mgCache_insert(p->cache, c, &ev, err);
}

int mgPolicy_confirm(mgPolicy *p, const mgChromosome *best, mgError *err) {
  /* the start first, whatever its K: it was built, not selected on its
   * samples, and a best that beat it on them is seldom better
   * (docs/optimiser.md); its test sets the budget */
  const mgEvaluation *found = p->start ? untested(p, p->start, 1) : NULL;
  if (found && confirmPlan(p, p->start, found, err) != 0) return -1;
  if (p->start && mgPolicy_decision(p, p->start) == MG_STOP_ACCEPT) return 0;
  found = untested(p, best, 0);
  if (found && confirmPlan(p, best, found, err) != 0) return -1;
  return 0;
}

mgStopDecision mgPolicy_decision(const mgPolicy *p, const mgChromosome *best) {
  const mgEvaluation *ev = p->confirm ? mgCache_find(p->cache, best) : NULL;
  if (!ev || ev->test_samples == 0) return MG_STOP_UNDECIDED;
  return mgStopRule_decision(&p->rule, ev->test_samples, ev->test_failures);
}

/* the accepted plan that ranks first by betterChoice into *c, if any */
static int firstAccepted(const mgPolicy *p, mgChromosome *c) {
  Ranked r = {.want = 1, .accepted = &p->rule};
  if (p->confirm) mgCache_forEach(p->cache, visitRanked, &r);
  if (r.n && c) *c = r.c[0];
  return r.n;
}

int mgPolicy_stopRule(const mgPolicy *p, const mgChromosome *best) {
  /* a plan accepted earlier is as good an answer as the best's would be */
  return mgPolicy_decision(p, best) == MG_STOP_ACCEPT || firstAccepted(p, NULL);
}

long mgPolicy_budget(const mgPolicy *p) {
  mgStopBudgetDef b = {MG_POLICY_PER_MOVE, MG_POLICY_SIMULATIONS_MIN, MG_POLICY_SIMULATIONS,
                       p->codec->moves, 0, 0, p->rule.p1, MG_POLICY_HOPELESS};
  /* every sample of the start counts: it was built, not selected on them
   * (the moves' choice selected it on its own, but only among legs) */
  const mgEvaluation *ev = p->start ? mgCache_find(p->cache, p->start) : NULL;
  if (ev && ev->reached)
    b.start_n = ev->robust_samples + p->start_n, b.start_successes = ev->robust_successes + p->start_successes;
  return mgStopRule_budget(&b);
}

int mgPolicy_done(const mgPolicy *p, const mgChromosome *best, long simulations) {
  return mgPolicy_stopRule(p, best) || simulations >= mgPolicy_budget(p);
}

/* the samples of a tried plan cannot tell 95 % from 98 % when its test
 * ran out: a best found late is often worse than the start
 * (docs/optimiser.md), so the finalists race on fresh samples */
int mgPolicy_retest(mgPolicy *p, mgError *err) {
  Ranked f = {.want = MG_POLICY_FINALISTS};
  mgCache_forEach(p->cache, visitRanked, &f);
  const mgEvaluation *start = p->start ? mgCache_find(p->cache, p->start) : NULL;
  int has_start = 0;
  for (int i = 0; start && i < f.n; i++)
    has_start |= memcmp(f.c[i].bit, p->start->bit, (size_t)f.c[i].nbits) == 0;
  if (start && start->reached && !has_start) f.c[f.n] = *p->start, f.ev[f.n++] = start;
  p->answered = 0;
  if (f.n == 0) return 0;
  mgStopArm arms[MG_POLICY_FINALISTS + 1];
  mgPlan plans[MG_POLICY_FINALISTS + 1];
  int64_t next = nextRange(p);
  mgStopRace_begin(&p->race, &next, arms, f.n);
  for (int i = 0; i < f.n; i++) {
    mgCodec_decode(p->codec, &f.c[i], &plans[i]);
    /* a test's samples were fresh too: a plan tested long is raced on them */
    arms[i].prior_n = f.ev[i]->test_samples;
    arms[i].prior_successes = f.ev[i]->test_samples - f.ev[i]->test_failures;
    if (p->kin) {
      long k = p->kin(p->kin_user, &f.c[i]);
      arms[i].prior_n += MG_POLICY_KIN_PRIOR;
      arms[i].prior_successes += (int)((k * MG_POLICY_KIN_PRIOR + MG_POLICY_KIN_SAMPLES / 2) /
                                       MG_POLICY_KIN_SAMPLES);
    }
  }
  int arm, count, drawn = 0;
  unsigned char ok[MG_ROBUST_K_MAX];
  while (mgStopRace_next(&p->race, arms, f.n, &arm, &count)) {
    if (count > MG_ROBUST_K_MAX) count = MG_ROBUST_K_MAX;
    if (p->phase) p->phase(p->phase_user, MG_POLICY_PHASE_RETEST, drawn, f.n * p->race.n_max);
    if (mgRobust_outcomes(&p->sampler, &plans[arm], (long)(arms[arm].first + arms[arm].n), count,
                          ok, err) != 0)
      return -1;
    mgStopRace_add(&arms[arm], ok, count);
    drawn += count;
  }
  p->answer = f.c[mgStopRace_leader(arms, f.n)];
  p->answered = 1;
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
  /* the stop rule's plan: best when accepted, else the first accepted */
  if (mgPolicy_decision(p, best) == MG_STOP_ACCEPT || firstAccepted(p, answer)) return;
  Ranked r = {.want = 1, .n = 1};
  r.c[0] = *best;
  r.ev[0] = ev;
  mgCache_forEach(p->cache, visitRanked, &r);
  *answer = r.c[0];
}
