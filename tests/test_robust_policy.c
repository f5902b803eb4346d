/* The robust policy (robust_policy.h) and the scored race (robust.h)
 * driven by a fake sampler: no simulation, each candidate's samples fail
 * where the test says, and the fake records which samples were asked for.
 * Asserts the decisions: who is confirmed on which fresh samples, when the
 * stop rule stops, which finalists the re-test tries and what the run
 * answers. */
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/robust_policy.h"

#define NPLANS 6
#define K 16

/* candidate i fails sample k when fails(i, k) */
static int fails(int i, long k) {
  switch (i) {
    case 0: return 0;                      /* never */
    case 1: return k == 20;                /* one fresh failure: still confirmed */
    case 2: return k == 20 || k == 30;     /* two fresh failures: not confirmed */
    case 3: return k >= K;                 /* flattered by its K: fails every fresh one */
    case 4: return k < 4 ? k < 2 : 0;      /* two of the race's four: the race ends */
    default: return k % 50 == 0 && k >= K; /* 1 in 50 fresh */
  }
}

typedef struct Call {
  int plan;
  long first, end;
} Call;

typedef struct Fake {
  mgCodec codec;
  mgPlan plans[NPLANS]; /* candidate i's plan, to know it again */
  int ncalls;
  Call calls[64];
  int fail_at_call;     /* this call fails (-1: none) */
} Fake;

static int planIndex(const Fake *f, const mgPlan *p) {
  for (int i = 0; i < NPLANS; i++)
    if (f->plans[i].cmd[0].value == p->cmd[0].value) return i;
  return -1;
}

static int fakeSample(void *ctx, const mgPlan *const *plans, int n, long first, long end,
                      mgRobustVisit visit, void *user, mgError *err) {
  Fake *f = ctx;
  for (int j = 0; j < n; j++) {
    int i = planIndex(f, plans[j]);
    ENSURE(i >= 0);
    if (f->ncalls == f->fail_at_call) return mgError_set(err, MG_EXIT_RUNTIME, "interrupted");
    ENSURE(f->ncalls < 64);
    f->calls[f->ncalls++] = (Call){i, first, end};
    for (long k = first; k < end; k++) {
      mgEvaluation ev;
      memset(&ev, 0, sizeof ev);
      ev.reached = !fails(i, k);
      ev.distance_m = ev.reached ? 0.05 : 0.5;
      ev.fitness = ev.distance_m;
      visit(user, j, k, &ev);
    }
  }
  return 0;
}

/* candidate i's chromosome: its first turn gene holds i + 1 */
static mgChromosome chromosome(const mgCodec *codec, int i) {
  mgChromosome c;
  memset(&c, 0, sizeof c);
  c.nbits = mgCodec_bits(codec);
  for (int b = 0; b < 8; b++) c.bit[b] = (uint8_t)(((i + 1) >> b) & 1);
  return c;
}

static void setup(Fake *f, mgRobustDef *def, mgCache **cache) {
  memset(f, 0, sizeof *f);
  f->codec = mgCodec_default();
  f->fail_at_call = -1;
  for (int i = 0; i < NPLANS; i++) {
    mgChromosome c = chromosome(&f->codec, i);
    mgCodec_decode(&f->codec, &c, &f->plans[i]);
  }
  memset(def, 0, sizeof *def);
  def->spread = mgSpread_default();
  def->samples = K;
  def->race = 4;
  def->race_fail = 1;
  def->tolerance_m = 0.2;
  mgError err = {0};
  ENSURE(mgCache_create(mgCodec_bits(&f->codec), cache, &err) == 0);
}

/* candidate i in the cache with `samples` scored samples, `successes` passed */
static void put(mgCache *cache, const mgCodec *codec, int i, int samples, int successes,
                double robust_fitness) {
  mgEvaluation ev;
  memset(&ev, 0, sizeof ev);
  ev.reached = 1;
  ev.robust_samples = samples;
  ev.robust_successes = successes;
  ev.robust_fitness = robust_fitness;
  mgChromosome c = chromosome(codec, i);
  mgError err = {0};
  ENSURE(mgCache_insert(cache, &c, &ev, &err) == 0);
}

static const mgEvaluation *get(mgCache *cache, const mgCodec *codec, int i) {
  mgChromosome c = chromosome(codec, i);
  return mgCache_find(cache, &c);
}

/* the confirmation size, and no stop rule without K */
static void testMake(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  setup(&f, &def, &cache);
  mgSampler s = {fakeSample, &f};
  ENSURE(mgPolicy_make(&def, &f.codec, cache, s).confirm == MG_POLICY_CONFIRM);
  def.samples = MG_ROBUST_K_MAX - 10;
  ENSURE(mgPolicy_make(&def, &f.codec, cache, s).confirm == 10);
  def.samples = 0;
  mgPolicy p = mgPolicy_make(&def, &f.codec, cache, s);
  ENSURE(p.confirm == 0);
  put(cache, &f.codec, 0, 0, 0, 0.1);
  mgChromosome c0 = chromosome(&f.codec, 0);
  mgError err = {0};
  ENSURE(mgPolicy_confirm(&p, &c0, &err) == 0 && f.ncalls == 0);
  ENSURE(!mgPolicy_stopRule(&p, &c0));
  mgCache_free(cache);
}

/* a best that passed its K is tried once on samples K..K+47; the stop rule
 * holds for at most one failure among them */
static void testConfirmAndStop(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  setup(&f, &def, &cache);
  mgPolicy p = mgPolicy_make(&def, &f.codec, cache, (mgSampler){fakeSample, &f});
  mgError err = {0};
  for (int i = 0; i < 4; i++) put(cache, &f.codec, i, K, K, 0.01 * (i + 1));
  put(cache, &f.codec, 5, K, K - 1, 0.02); /* missed one of its K: never up for confirmation */
  int want_stop[4] = {1, 1, 0, 0};
  for (int i = 0; i < 4; i++) {
    mgChromosome c = chromosome(&f.codec, i);
    ENSURE(!mgPolicy_stopRule(&p, &c)); /* not tried yet */
    int before = f.ncalls;
    ENSURE(mgPolicy_confirm(&p, &c, &err) == 0);
    ENSURE(f.ncalls == before + 1);
    const Call *call = &f.calls[before];
    ENSURE(call->plan == i && call->first == K && call->end == K + MG_POLICY_CONFIRM);
    const mgEvaluation *ev = get(cache, &f.codec, i);
    ENSURE(ev->robust_samples == K + MG_POLICY_CONFIRM);
    ENSURE(ev->robust_fitness == 0.01 * (i + 1)); /* the K samples' fitness stays */
    ENSURE(mgPolicy_stopRule(&p, &c) == want_stop[i]);
    /* tried once: a second look samples nothing */
    ENSURE(mgPolicy_confirm(&p, &c, &err) == 0 && f.ncalls == before + 1);
  }
  ENSURE(get(cache, &f.codec, 1)->robust_successes == K + MG_POLICY_CONFIRM - 1);
  ENSURE(get(cache, &f.codec, 3)->robust_successes == K);
  mgChromosome c5 = chromosome(&f.codec, 5);
  int before = f.ncalls;
  ENSURE(mgPolicy_confirm(&p, &c5, &err) == 0 && f.ncalls == before);
  ENSURE(!mgPolicy_stopRule(&p, &c5));
  /* the budget: the stop rule or the simulations */
  mgChromosome c2 = chromosome(&f.codec, 2), c0 = chromosome(&f.codec, 0);
  ENSURE(!mgPolicy_done(&p, &c2, MG_POLICY_SIMULATIONS - 1));
  ENSURE(mgPolicy_done(&p, &c2, MG_POLICY_SIMULATIONS));
  ENSURE(mgPolicy_done(&p, &c0, 0));
  mgCache_free(cache);
}

/* no stop: the three best tried plans and the start on 200 fresh samples
 * after the confirmation's; the answer has the largest share of all */
static void testRetestAndAnswer(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  setup(&f, &def, &cache);
  mgPolicy p = mgPolicy_make(&def, &f.codec, cache, (mgSampler){fakeSample, &f});
  mgError err = {0};
  const int T = K + MG_POLICY_CONFIRM;
  /* as confirmations left them: 3 and 2 tried plans of the best share */
  put(cache, &f.codec, 3, T, T, 0.001);     /* 64/64 on record, fails every later one */
  put(cache, &f.codec, 2, T, T - 2, 0.002); /* 62/64 */
  put(cache, &f.codec, 1, T, T - 1, 0.003); /* 63/64 */
  put(cache, &f.codec, 5, T, T - 3, 0.004); /* 61/64: the fourth, not a finalist */
  put(cache, &f.codec, 0, K, K, 0.005);     /* the start, never confirmed */
  put(cache, &f.codec, 4, K, K, 0.0001);    /* not tried: never an answer */
  mgChromosome best = chromosome(&f.codec, 4), start = chromosome(&f.codec, 0), answer;
  /* before the re-test: the best share on record, 3 */
  mgPolicy_answer(&p, &best, &answer);
  ENSURE(memcmp(answer.bit, chromosome(&f.codec, 3).bit, (size_t)answer.nbits) == 0);
  p.start = &start;
  ENSURE(mgPolicy_retest(&p, &err) == 0);
  ENSURE(f.ncalls == 4);
  int order[4] = {3, 1, 2, 0}; /* finalists by share, then the start */
  for (int c = 0; c < 4; c++)
    ENSURE(f.calls[c].plan == order[c] && f.calls[c].first == T && f.calls[c].end == T + MG_POLICY_FINAL);
  /* 3: 64/264; 1: 263/264; 2: 262/264; start 0: 216/216 */
  ENSURE(p.answered);
  mgPolicy_answer(&p, &best, &answer);
  ENSURE(memcmp(answer.bit, start.bit, (size_t)answer.nbits) == 0);
  /* a sampler that fails (a stop signal): no answer chosen */
  f.ncalls = 0;
  f.fail_at_call = 2;
  ENSURE(mgPolicy_retest(&p, &err) == -1 && !p.answered);
  mgPolicy_answer(&p, &best, &answer);
  ENSURE(memcmp(answer.bit, chromosome(&f.codec, 3).bit, (size_t)answer.nbits) == 0);
  /* a best that missed the goal answers for itself */
  mgEvaluation miss;
  memset(&miss, 0, sizeof miss);
  ENSURE(mgCache_insert(cache, &best, &miss, &err) == 0);
  mgPolicy_answer(&p, &best, &answer);
  ENSURE(memcmp(answer.bit, best.bit, (size_t)answer.nbits) == 0);
  mgCache_free(cache);
}

/* the scored race: 4 samples, all K only for a candidate with at most one
 * failure among them; a nominal miss is not sampled */
static void testScoreRace(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  setup(&f, &def, &cache);
  mgSampler s = {fakeSample, &f};
  mgPlan plans[3] = {f.plans[0], f.plans[4], f.plans[5]};
  mgEvaluation nominal[3];
  memset(nominal, 0, sizeof nominal);
  nominal[0].reached = nominal[1].reached = 1;
  nominal[2].fitness = nominal[2].distance_m = 0.7;
  mgRobustScore score[3];
  double fitness[3];
  mgError err = {0};
  ENSURE(mgRobust_score(&s, &def, plans, nominal, 3, score, fitness, &err) == 0);
  ENSURE(score[0].samples == K && score[0].successes == K);
  ENSURE(score[1].samples == 4 && score[1].successes == 2);
  ENSURE(score[2].samples == 0);
  ENSURE(f.ncalls == 3);
  ENSURE(f.calls[0].plan == 0 && f.calls[0].first == 0 && f.calls[0].end == 4);
  ENSURE(f.calls[1].plan == 4 && f.calls[1].first == 0 && f.calls[1].end == 4);
  ENSURE(f.calls[2].plan == 0 && f.calls[2].first == 4 && f.calls[2].end == K);
  ENSURE(fitness[0] < def.tolerance_m && fitness[1] < def.tolerance_m);
  ENSURE(fitness[0] < fitness[1]);
  ENSURE(fitness[2] == 0.7); /* the nominal miss keeps its guide */
  mgCache_free(cache);
}

/* maze2's start: the robust legs and the nominal route both reach the
 * goal and are different ways (the legs keep wider of the walls) */
static void testStart(void) {
  const char *src = getenv("MICROGA_SOURCE_DIR");
  char path[4096];
  snprintf(path, sizeof path, "%s/worlds/maze2.world", src ? src : "..");
  mgWorld *w;
  mgError err = {0};
  ENSURE(mgWorld_load(path, &w, &err) == 0);
  mgCodec codec = mgCodec_default();
  codec.short_turns = 1;
  mgDistfieldDef fdef = mgDistfield_planDef(w, &codec);
  mgDistfield *field;
  ENSURE(mgDistfield_build(w, w->goal, &fdef, &field, &err) == 0);
  mgChromosome legs, route;
  ENSURE(mgPolicy_start(w, w->goal, field, &codec, w->goal_tolerance_m, 1, &legs, &err) > 0);
  ENSURE(mgPolicy_start(w, w->goal, field, &codec, w->goal_tolerance_m, 0, &route, &err) > 0);
  ENSURE(legs.nbits == mgCodec_bits(&codec) && route.nbits == legs.nbits);
  ENSURE(memcmp(legs.bit, route.bit, (size_t)legs.nbits) != 0);
  mgDistfield_free(field);
  mgWorld_free(w);
}

int main(void) {
  testMake();
  testConfirmAndStop();
  testRetestAndAnswer();
  testScoreRace();
  testStart();
  printf("robust policy: ok\n");
  return 0;
}
