/* The robust policy (robust_policy.h) and the scored race (robust.h)
 * driven by a fake sampler: no simulation, each candidate's samples fail
 * where the test says, and the fake records which samples were asked for.
 * Asserts the decisions: which plan's sequential test accepts, rejects or
 * runs out on which fresh samples (each its own range), when the stop rule
 * stops, which finalists the race tries and what the run answers. */
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/robust_policy.h"

#define NPLANS 6
#define K 16

/* candidate i fails sample k when fails(i, k); j is k's place in a
 * confirmation's range of MG_STOPRULE_N_DEFAULT (ranges start at K) */
static int fails(int i, long k) {
  long j = k >= K ? (k - K) % MG_STOPRULE_N_DEFAULT : -1;
  switch (i) {
    case 0: return 0;                    /* never: accepted after 82 */
    case 1: /* one fresh failure: accepted after 116; 1 in 10 past 4 tests' ranges (a race's) */
      return j == 4 || (k >= K + 4L * MG_STOPRULE_N_DEFAULT && k % 10 == 0);
    case 2: return j % 34 == 33;         /* 1 in 34: undecided until 800 */
    case 3: return k >= K;               /* flattered by its K: rejected after 3 */
    case 4: return k < 4 ? k < 2 : 0;    /* two of the race's four: the race ends */
    default: return j >= 0 && j % 50 == 0; /* 1 in 50 fresh */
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
  Call calls[512];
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
    ENSURE(f->ncalls < 512);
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

/* setup, and the policy that samples through f */
static mgPolicy fakePolicy(Fake *f, mgRobustDef *def, mgCache **cache) {
  setup(f, def, cache);
  return mgPolicy_make(def, &f->codec, *cache, (mgSampler){fakeSample, f});
}

/* candidate i in the cache with `samples` samples, `successes` passed, n
 * of them (f failed) its test's */
static void entry(mgCache *cache, const mgCodec *codec, int i, int samples, int successes, int n,
                  int f, double robust_fitness) {
  mgEvaluation ev;
  memset(&ev, 0, sizeof ev);
  ev.reached = 1;
  ev.robust_samples = samples;
  ev.robust_successes = successes;
  ev.test_samples = n;
  ev.test_failures = f;
  ev.robust_fitness = robust_fitness;
  mgChromosome c = chromosome(codec, i);
  mgError err = {0};
  ENSURE(mgCache_insert(cache, &c, &ev, &err) == 0);
}

/* candidate i with `samples` scored samples, `successes` passed, untested */
static void put(mgCache *cache, const mgCodec *codec, int i, int samples, int successes,
                double robust_fitness) {
  entry(cache, codec, i, samples, successes, 0, 0, robust_fitness);
}

/* candidate i after its K scored samples (all passed) and a test of n
 * fresh samples with `failures` failed */
static void tested(mgCache *cache, const mgCodec *codec, int i, int n, int failures,
                   double robust_fitness) {
  entry(cache, codec, i, K + n, K + n - failures, n, failures, robust_fitness);
}

static const mgEvaluation *get(mgCache *cache, const mgCodec *codec, int i) {
  mgChromosome c = chromosome(codec, i);
  return mgCache_find(cache, &c);
}

/* the default test and race, and no stop rule without K */
static void testMake(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  setup(&f, &def, &cache);
  mgSampler s = {fakeSample, &f};
  mgPolicy p = mgPolicy_make(&def, &f.codec, cache, s);
  ENSURE(p.confirm == 1 && p.rule.p0 == 0.95 && p.rule.p1 == 0.985 &&
         p.rule.n_max == MG_STOPRULE_N_DEFAULT && p.race.n_max == 160);
  def.samples = 0;
  p = mgPolicy_make(&def, &f.codec, cache, s);
  ENSURE(p.confirm == 0);
  put(cache, &f.codec, 0, 0, 0, 0.1);
  mgChromosome c0 = chromosome(&f.codec, 0);
  mgError err = {0};
  ENSURE(mgPolicy_confirm(&p, &c0, &err) == 0 && f.ncalls == 0);
  ENSURE(!mgPolicy_stopRule(&p, &c0));
  mgCache_free(cache);
}

/* plan i's test: its calls cover [first, first + n) in order, and its
 * entry holds `scored` + n samples, n of them its test's with `failures`
 * failed */
static void checkTest(const Fake *f, int from, mgCache *cache, int i, int scored, long first,
                      int n, int failures) {
  long at = first;
  for (int c = from; c < f->ncalls; c++) {
    ENSURE(f->calls[c].plan == i && f->calls[c].first == at);
    ENSURE(f->calls[c].end - f->calls[c].first <= MG_POLICY_CONFIRM_BATCH);
    at = f->calls[c].end;
  }
  ENSURE(at >= first + n && at < first + n + MG_POLICY_CONFIRM_BATCH);
  const mgEvaluation *ev = get(cache, &f->codec, i);
  ENSURE(ev->test_samples == n && ev->test_failures == failures);
  ENSURE(ev->robust_samples == scored + n);
}

/* each best that passed its K gets its own range K + c x 800; the stop
 * rule holds once any tried plan was accepted, and the answer is it */
static void testConfirmAndStop(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  mgPolicy p = fakePolicy(&f, &def, &cache);
  mgError err = {0};
  for (int i = 0; i < 4; i++) put(cache, &f.codec, i, K, K, 0.01 * (i + 1));
  put(cache, &f.codec, 5, K, K - 2, 0.02); /* missed two of its K: never up for confirmation */
  const int order[4] = {3, 2, 1, 0}, n[4] = {3, 800, 116, 82}, failed[4] = {3, 23, 1, 0};
  const mgStopDecision want[4] = {MG_STOP_REJECT, MG_STOP_TRUNCATED, MG_STOP_ACCEPT,
                                  MG_STOP_ACCEPT};
  mgChromosome c2 = chromosome(&f.codec, 2), c1 = chromosome(&f.codec, 1), answer;
  /* no start: the uniform prior's 98.5 % of 6 moves x 200 */
  ENSURE(mgPolicy_budget(&p) == 1182);
  ENSURE(!mgPolicy_done(&p, &c2, 1181) && mgPolicy_done(&p, &c2, 1182));
  for (int t = 0; t < 4; t++) {
    int i = order[t];
    mgChromosome c = chromosome(&f.codec, i);
    ENSURE(mgPolicy_decision(&p, &c) == MG_STOP_UNDECIDED); /* not tried yet */
    int before = f.ncalls;
    ENSURE(mgPolicy_confirm(&p, &c, &err) == 0);
    checkTest(&f, before, cache, i, K, K + (long)t * MG_STOPRULE_N_DEFAULT, n[t], failed[t]);
    ENSURE(mgPolicy_decision(&p, &c) == want[t]);
    ENSURE(get(cache, &f.codec, i)->robust_fitness == 0.01 * (i + 1)); /* the K's fitness stays */
    ENSURE(mgPolicy_stopRule(&p, &c2) == (t >= 2)); /* any accepted plan stops the run */
    /* tried once: a second look samples nothing */
    before = f.ncalls;
    ENSURE(mgPolicy_confirm(&p, &c, &err) == 0 && f.ncalls == before);
    if (t == 2) { /* the accepted plan answers for the unaccepted best */
      mgPolicy_answer(&p, &c2, &answer);
      ENSURE(memcmp(answer.bit, c1.bit, (size_t)answer.nbits) == 0);
    }
  }
  /* two accepted: the larger share, 0's 98 of 98 */
  mgPolicy_answer(&p, &c2, &answer);
  ENSURE(memcmp(answer.bit, chromosome(&f.codec, 0).bit, (size_t)answer.nbits) == 0);
  mgChromosome c5 = chromosome(&f.codec, 5);
  int before = f.ncalls;
  ENSURE(mgPolicy_confirm(&p, &c5, &err) == 0 && f.ncalls == before);
  ENSURE(mgPolicy_decision(&p, &c5) == MG_STOP_UNDECIDED);
  /* the budget follows the start's samples: 3, rejected (16 of 19),
   * leaves nearly all of it (1,200 x P(rate > 50 % | 16 of 19), 0.9987);
   * 0, accepted on 98 of 98, 1,200 x 0.985^99 */
  mgChromosome start = chromosome(&f.codec, 3);
  p.start = &start;
  ENSURE(mgPolicy_budget(&p) == 1198);
  start = chromosome(&f.codec, 0);
  ENSURE(mgPolicy_budget(&p) == 269);
  mgCache_free(cache);
}

/* the start is tested first, whatever its samples (here 2 of the race's
 * first 4), and a best only after a start its test did not accept */
static void testConfirmStart(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  mgPolicy p = fakePolicy(&f, &def, &cache);
  mgError err = {0};
  put(cache, &f.codec, 1, K, K, 0.01);
  put(cache, &f.codec, 0, 4, 2, 0.02);
  mgChromosome best = chromosome(&f.codec, 1), start = chromosome(&f.codec, 0);
  p.start = &start;
  ENSURE(mgPolicy_confirm(&p, &best, &err) == 0);
  checkTest(&f, 0, cache, 0, 4, K, 82, 0); /* the first range */
  ENSURE(mgPolicy_decision(&p, &start) == MG_STOP_ACCEPT && mgPolicy_stopRule(&p, &best));
  ENSURE(get(cache, &f.codec, 1)->test_samples == 0); /* the best, untested, */
  mgChromosome answer;
  mgPolicy_answer(&p, &best, &answer);                /* is not the answer */
  ENSURE(memcmp(answer.bit, start.bit, (size_t)answer.nbits) == 0);
  /* the budget: 6 moves x 200 x P(rate < 98.5 % | 84 of 86), clamped */
  mgStopBudgetDef b = {MG_POLICY_PER_MOVE, MG_POLICY_SIMULATIONS_MIN, MG_POLICY_SIMULATIONS,
                       f.codec.moves, 4 + 82, 2 + 82, 0.985, MG_POLICY_HOPELESS};
  ENSURE(mgPolicy_budget(&p) == mgStopRule_budget(&b));
  /* the moves' choice's samples count too: with 10 of 400, 94 of 486 leave the least */
  p.start_n = 400, p.start_successes = 10;
  ENSURE(mgPolicy_budget(&p) == MG_POLICY_SIMULATIONS_MIN);
  mgCache_free(cache);

  /* a start rejected: then a best with one failure of its K is tested, on
   * the next range, and accepted; a best with two is not */
  setup(&f, &def, &cache);
  p = mgPolicy_make(&def, &f.codec, cache, (mgSampler){fakeSample, &f});
  put(cache, &f.codec, 3, K, K, 0.02);
  put(cache, &f.codec, 1, K, K - 1, 0.03);
  put(cache, &f.codec, 5, K, K - 2, 0.01);
  start = chromosome(&f.codec, 3);
  p.start = &start;
  mgChromosome two = chromosome(&f.codec, 5);
  ENSURE(mgPolicy_confirm(&p, &two, &err) == 0);
  checkTest(&f, 0, cache, 3, K, K, 3, 3);
  ENSURE(mgPolicy_decision(&p, &start) == MG_STOP_REJECT && !mgPolicy_stopRule(&p, &two));
  ENSURE(get(cache, &f.codec, 5)->test_samples == 0);
  int before = f.ncalls;
  best = chromosome(&f.codec, 1);
  ENSURE(mgPolicy_confirm(&p, &best, &err) == 0); /* the start is not tested twice */
  checkTest(&f, before, cache, 1, K, K + MG_STOPRULE_N_DEFAULT, 116, 1);
  ENSURE(mgPolicy_decision(&p, &best) == MG_STOP_ACCEPT && mgPolicy_stopRule(&p, &best));
  mgCache_free(cache);
}

/* no stop: the three best tried plans and the start race on their own
 * ranges after every confirmation's, each with its test's samples as a
 * prior; the answer is the race's leader */
static void testRetestAndAnswer(void) {
  Fake f;
  mgRobustDef def;
  mgCache *cache;
  mgPolicy p = fakePolicy(&f, &def, &cache);
  mgError err = {0};
  /* as tests that did not accept left them */
  tested(cache, &f.codec, 3, 3, 3, 0.001);     /* rejected */
  tested(cache, &f.codec, 2, 800, 23, 0.002);  /* ran out */
  tested(cache, &f.codec, 1, 60, 3, 0.003);    /* 73/76 */
  tested(cache, &f.codec, 5, 100, 6, 0.004);   /* 110/116 */
  put(cache, &f.codec, 0, K, K, 0.005);             /* the start, never confirmed */
  put(cache, &f.codec, 4, K, K, 0.0001);            /* not tried: never an answer */
  mgChromosome best = chromosome(&f.codec, 4), start = chromosome(&f.codec, 0), answer;
  ENSURE(!mgPolicy_stopRule(&p, &best));
  p.start = &start;
  ENSURE(mgPolicy_retest(&p, &err) == 0);
  /* arms 2, 1, 5 by share, then the start, on ranges after 4 tested plans */
  const int arm_plan[4] = {2, 1, 5, 0};
  const long race0 = K + 4L * MG_STOPRULE_N_DEFAULT;
  long at[4] = {0, 0, 0, 0};
  for (int c = 0; c < f.ncalls; c++) {
    int a = 0;
    while (a < 4 && arm_plan[a] != f.calls[c].plan) a++;
    ENSURE(a < 4);
    ENSURE(f.calls[c].first == race0 + (long)p.race.n_max * a + at[a]); /* its own range */
    at[a] += f.calls[c].end - f.calls[c].first;
    ENSURE(at[a] <= p.race.n_max);
  }
  /* every arm its n_min, its test's samples counting: only the start draws them all */
  const long prior[4] = {800, 60, 100, 0};
  for (int a = 0; a < 4; a++) ENSURE(at[a] + prior[a] >= 32);
  ENSURE(at[3] >= 32);
  ENSURE(p.answered);
  mgPolicy_answer(&p, &best, &answer);
  ENSURE(memcmp(answer.bit, start.bit, (size_t)answer.nbits) == 0); /* the one that never fails */
  /* a sampler that fails (a stop signal): no answer chosen */
  f.ncalls = 0;
  f.fail_at_call = 2;
  ENSURE(mgPolicy_retest(&p, &err) == -1 && !p.answered);
  mgPolicy_answer(&p, &best, &answer);
  ENSURE(memcmp(answer.bit, best.bit, (size_t)answer.nbits) == 0); /* 16 of 16 on record */
  /* a best that missed the goal answers for itself */
  mgEvaluation miss;
  memset(&miss, 0, sizeof miss);
  ENSURE(mgCache_insert(cache, &best, &miss, &err) == 0);
  mgPolicy_answer(&p, &best, &answer);
  ENSURE(memcmp(answer.bit, best.bit, (size_t)answer.nbits) == 0);
  mgCache_free(cache);
}

/* the kinematic prior (mgPolicy.kin): the start, which never fails, wins
 * the race against a plan failing 1 in 50, unless the kinematic spread
 * puts the start at 70 % and the other at 100 %: 200 samples' worth of
 * prior that the race's 160 fresh ones do not overturn */
typedef struct KinFake {
  const Fake *f;
  int calls;
} KinFake;

static int fakeKin(void *user, const mgChromosome *c) {
  KinFake *k = user;
  mgPlan plan;
  mgCodec_decode(&k->f->codec, c, &plan);
  k->calls++;
  return planIndex(k->f, &plan) == 0 ? 700 : MG_POLICY_KIN_SAMPLES;
}

static void testRetestKin(void) {
  for (int with_kin = 0; with_kin < 2; with_kin++) {
    Fake f;
    mgRobustDef def;
    mgCache *cache;
    mgPolicy p = fakePolicy(&f, &def, &cache);
    mgError err = {0};
    tested(cache, &f.codec, 5, 100, 2, 0.004);
    put(cache, &f.codec, 0, K, K, 0.005);
    mgChromosome start = chromosome(&f.codec, 0), other = chromosome(&f.codec, 5), answer;
    p.start = &start;
    KinFake kf = {&f, 0};
    if (with_kin) p.kin = fakeKin, p.kin_user = &kf;
    ENSURE(mgPolicy_retest(&p, &err) == 0 && p.answered);
    mgPolicy_answer(&p, &start, &answer);
    const mgChromosome *want = with_kin ? &other : &start;
    ENSURE(memcmp(answer.bit, want->bit, (size_t)answer.nbits) == 0);
    ENSURE(kf.calls == (with_kin ? 2 : 0)); /* once a finalist */
    mgCache_free(cache);
  }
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
  ENSURE(mgPolicy_start(w, w->goal, field, &codec, w->goal_tolerance_m, 1, NULL, &legs, &err) > 0);
  ENSURE(mgPolicy_start(w, w->goal, field, &codec, w->goal_tolerance_m, 0, NULL, &route, &err) > 0);
  ENSURE(legs.nbits == mgCodec_bits(&codec) && route.nbits == legs.nbits);
  ENSURE(memcmp(legs.bit, route.bit, (size_t)legs.nbits) != 0);
  mgDistfield_free(field);
  mgWorld_free(w);
}

int main(void) {
  testMake();
  testConfirmAndStop();
  testConfirmStart();
  testRetestAndAnswer();
  testRetestKin();
  testScoreRace();
  testStart();
  printf("robust policy: ok\n");
  return 0;
}
