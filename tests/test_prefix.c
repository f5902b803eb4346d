/* Prefix reuse: a plan resumed from a cached snapshot of its leading
 * commands ends bit for bit where the same plan simulated from t = 0 ends.
 *
 *   test_prefix sim N     N random maze2 chromosomes and 5 mutants of each
 *                         (mutant j of chromosome i changes gene
 *                         (5 i + j) mod 12, so every position is changed):
 *                         result, fitness and the whole final state (every
 *                         body, controller, RNG) equal with reuse on and off
 *   test_prefix small N   the same with a cache so small that it evicts
 *   test_prefix pool N    through the forked pool (2 jobs): evaluations and
 *                         the step counters with reuse on and off
 *   test_prefix cache     the cache alone: longest prefix, exact keys,
 *                         eviction keeps every stored prefix reachable */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/fitness.h"
#include "microga/plan.h"
#include "microga/pool.h"
#include "microga/prefix.h"
#include "microga/rng.h"
#include "microga/sim.h"
#include "world_fixture.h"

#define MUTANTS 5
#define SNAP_MAX 8192

/* the last snapshot a run reported, and everything it reported to a cache */
typedef struct Saver {
  mgPrefixCache *cache;
  const mgPlan *plan;
  int last_ncmds;
  size_t last_size;
  unsigned char last[SNAP_MAX];
} Saver;

static void save(void *user, int ncmds, const void *snap, size_t size) {
  Saver *s = user;
  ENSURE(size <= SNAP_MAX);
  s->last_ncmds = ncmds;
  s->last_size = size;
  memcpy(s->last, snap, size);
  if (s->cache) mgPrefix_store(s->cache, s->plan, ncmds, snap, size);
}

static void randomChromosome(mgRng *rng, int nbits, mgChromosome *c) {
  c->nbits = nbits;
  for (int i = 0; i < nbits; i++) c->bit[i] = (uint8_t)(mgRng_next(rng) >> 63);
}

/* gene g (turn genes even, advance genes odd) gets another random value */
static void mutateGene(mgRng *rng, const mgCodec *codec, int g, mgChromosome *c) {
  int per_move = codec->turn_bits + codec->advance_bits;
  int first = (g / 2) * per_move + (g % 2 ? codec->turn_bits : 0);
  int nbits = g % 2 ? codec->advance_bits : codec->turn_bits;
  for (;;) {
    int changed = 0;
    for (int i = 0; i < nbits; i++) {
      uint8_t b = (uint8_t)(mgRng_next(rng) >> 63);
      changed |= b != c->bit[first + i];
      c->bit[first + i] = b;
    }
    if (changed) return;
  }
}

static void sameResult(const mgSimResult *a, const mgSimResult *b) {
  ENSURE(memcmp(a->final_pos, b->final_pos, sizeof a->final_pos) == 0);
  ENSURE(memcmp(a->final_rpy, b->final_rpy, sizeof a->final_rpy) == 0);
  ENSURE(a->collided == b->collided);
  ENSURE(memcmp(&a->contact_t_s, &b->contact_t_s, sizeof a->contact_t_s) == 0);
  ENSURE(memcmp(a->contact_pos, b->contact_pos, sizeof a->contact_pos) == 0);
  ENSURE(memcmp(&a->sim_seconds, &b->sim_seconds, sizeof a->sim_seconds) == 0);
  ENSURE(a->stopped_at_contact == b->stopped_at_contact);
  ENSURE(a->tipped == b->tipped);
}

static void sameEvaluation(const mgEvaluation *a, const mgEvaluation *b) {
  ENSURE(a->failure == b->failure);
  sameResult(&a->sim, &b->sim);
  ENSURE(memcmp(&a->fitness, &b->fitness, sizeof a->fitness) == 0);
  ENSURE(memcmp(&a->distance_m, &b->distance_m, sizeof a->distance_m) == 0);
  ENSURE(a->collided == b->collided && a->reached == b->reached);
}

/* the chromosomes of the test in evaluation order: each one, then its mutants */
static mgChromosome *population(int count, const mgCodec *codec) {
  mgChromosome *cs = malloc(sizeof *cs * (size_t)count * (MUTANTS + 1));
  ENSURE(cs != NULL);
  mgRng rng;
  mgRng_seed(&rng, 15);
  int nbits = mgCodec_bits(codec), genes = 2 * codec->moves;
  for (int i = 0; i < count; i++) {
    mgChromosome *base = &cs[i * (MUTANTS + 1)];
    randomChromosome(&rng, nbits, base);
    for (int j = 0; j < MUTANTS; j++) {
      base[1 + j] = *base;
      mutateGene(&rng, codec, (MUTANTS * i + j) % genes, &base[1 + j]);
    }
  }
  return cs;
}

static void testSim(int count, size_t cache_bytes) {
  mgWorld *w = loadBundledWorld("maze2.world");
  mgCodec codec = mgCodec_default();
  mgFitnessDef fit = mgFitness_def(w->goal, w->goal_tolerance_m, 3.0, w->robot.bounding_radius_m);
  mgSimDef def = mgSim_defaultDef();
  def.stop_at_contact = 1;
  mgPrefixCache *cache;
  mgError err = {0};
  ENSURE(mgPrefix_create(cache_bytes, &cache, &err) == 0);
  mgChromosome *cs = population(count, &codec);
  static Saver scratch, reuse;
  long resumed = 0, whole = 0, reused_steps = 0, steps_on = 0, steps_off = 0, late_mutants = 0;
  long late_resumed = 0;
  int genes = 2 * codec.moves;
  for (int k = 0; k < count * (MUTANTS + 1); k++) {
    mgPlan plan;
    mgCodec_decode(&codec, &cs[k], &plan);
    /* from scratch, reporting snapshots only to see the final state */
    mgSimPrefix off = {NULL, 0, save, &scratch, 0, 0, 0};
    scratch.cache = NULL;
    scratch.last_ncmds = -1;
    mgSimResult a, b;
    ENSURE(mgSim_runPrefix(w, &plan, &def, &off, &a, &err) == 0);
    ENSURE(off.resumed_ncmds == 0 && off.reused_steps == 0);
    /* and mgSim_run itself agrees (checked on every tenth plan: time) */
    if (k % 10 == 0) {
      mgSimResult plain;
      ENSURE(mgSim_run(w, &plan, &def, NULL, &plain, &err) == 0);
      sameResult(&a, &plain);
    }

    const void *snap;
    size_t size;
    int have = mgPrefix_lookup(cache, &plan, plan.n, &snap, &size);
    mgSimPrefix on = {snap, size, save, &reuse, 0, 0, 0};
    reuse.cache = cache;
    reuse.plan = &plan;
    reuse.last_ncmds = -1;
    ENSURE(mgSim_runPrefix(w, &plan, &def, &on, &b, &err) == 0);
    ENSURE(on.resumed_ncmds == have); /* every restore took */
    sameResult(&a, &b);
    mgEvaluation ea, eb;
    mgFitness_score(&fit, &a, &ea);
    mgFitness_score(&fit, &b, &eb);
    sameEvaluation(&ea, &eb);
    /* the whole final state, when the plan ran to its end */
    /* the same boundaries reported, but for those the resume skipped */
    ENSURE(reuse.last_ncmds == -1 ? scratch.last_ncmds <= have
                                  : scratch.last_ncmds == reuse.last_ncmds);
    /* the whole final state (the end of the plan or the stop at contact),
     * when the resumed run reported it */
    if (reuse.last_ncmds != -1) {
      ENSURE(scratch.last_size == reuse.last_size);
      ENSURE(memcmp(scratch.last, reuse.last, scratch.last_size) == 0);
      whole++;
    }
    ENSURE(a.stopped_at_contact || scratch.last_ncmds == plan.n);
    ENSURE(on.simulated_steps + on.reused_steps == off.simulated_steps);
    steps_off += off.simulated_steps;
    steps_on += on.simulated_steps;
    reused_steps += on.reused_steps;
    resumed += have > 0;
    /* a mutant of a late gene shares the leading genes of its chromosome,
     * whose snapshots are stored (up to where that one stopped at contact) */
    int i = k / (MUTANTS + 1), j = k % (MUTANTS + 1) - 1;
    if (j >= 0 && cache_bytes >= MG_PREFIX_DEFAULT_BYTES && (MUTANTS * i + j) % genes >= 6) {
      late_mutants++;
      late_resumed += have > 0;
    }
  }
  const mgPrefixStats *st = mgPrefix_stats(cache);
  printf("%d plans: %ld resumed, %ld final states compared, steps %ld from "
         "scratch, %ld with reuse (%ld reused); cache %ld entries, %zu bytes, %ld evicted\n",
         count * (MUTANTS + 1), resumed, whole, steps_off, steps_on, reused_steps, st->entries,
         st->bytes, st->evicted);
  ENSURE(resumed > count); /* most mutants resume */
  ENSURE(whole > 0);
  ENSURE(steps_on + reused_steps == steps_off && steps_on < steps_off);
  ENSURE(st->bytes <= cache_bytes);
  if (cache_bytes < MG_PREFIX_DEFAULT_BYTES) ENSURE(st->evicted > 0);
  if (late_mutants) ENSURE(late_resumed * 10 >= late_mutants * 9);
  mgPrefix_free(cache);
  free(cs);
  mgWorld_free(w);
}

static void testPool(int count) {
  mgWorld *w = loadBundledWorld("maze2.world");
  mgCodec codec = mgCodec_default();
  mgFitnessDef fit = mgFitness_def(w->goal, w->goal_tolerance_m, 3.0, w->robot.bounding_radius_m);
  mgChromosome *cs = population(count, &codec);
  int n = count * (MUTANTS + 1);
  mgPlan *plans = malloc(sizeof *plans * (size_t)n);
  mgEvaluation *ev[2] = {malloc(sizeof(mgEvaluation) * (size_t)n), malloc(sizeof(mgEvaluation) * (size_t)n)};
  ENSURE(plans && ev[0] && ev[1]);
  for (int k = 0; k < n; k++) mgCodec_decode(&codec, &cs[k], &plans[k]);
  mgPoolStats stats[2];
  for (int on = 0; on < 2; on++) {
    mgPoolDef def = mgPool_defaultDef();
    def.jobs = 2;
    def.prefix_cache_bytes = on ? MG_PREFIX_DEFAULT_BYTES : 0;
    mgPool *pool;
    mgError err = {0};
    ENSURE(mgPool_create(w, &fit, &def, &pool, &err) == 0);
    ENSURE((mgPool_prefixCache(pool) != NULL) == on);
    /* batches of one chromosome and its mutants, as a generation would be */
    for (int k = 0; k < n; k += MUTANTS + 1)
      ENSURE(mgPool_evaluate(pool, &plans[k], MUTANTS + 1, &ev[on][k], &err) == 0);
    stats[on] = *mgPool_stats(pool);
    mgPool_free(pool);
  }
  for (int k = 0; k < n; k++) sameEvaluation(&ev[0][k], &ev[1][k]);
  printf("pool: %d plans, steps off %ld (reused %ld), on %ld (reused %ld)\n", n,
         stats[0].simulated_steps, stats[0].reused_steps, stats[1].simulated_steps,
         stats[1].reused_steps);
  ENSURE(stats[0].reused_steps == 0 && stats[0].simulated_steps > 0);
  ENSURE(stats[1].reused_steps > 0);
  ENSURE(stats[1].simulated_steps + stats[1].reused_steps == stats[0].simulated_steps);
  ENSURE(stats[0].failed_total == 0 && stats[1].failed_total == 0);
  free(plans);
  free(ev[0]);
  free(ev[1]);
  free(cs);
  mgWorld_free(w);
}

static void plan3(mgPlan *p, double a, double b, double c) {
  p->n = 3;
  p->cmd[0] = (mgCommand){MG_CMD_TURN, a};
  p->cmd[1] = (mgCommand){MG_CMD_ADVANCE, b};
  p->cmd[2] = (mgCommand){MG_CMD_TURN, c};
}

static void testCache(void) {
  mgPrefixCache *c;
  mgError err = {0};
  ENSURE(mgPrefix_create(1 << 20, &c, &err) == 0);
  mgPlan p, q;
  const void *snap;
  size_t size;
  plan3(&p, 10, 20, 30);
  ENSURE(mgPrefix_lookup(c, &p, 3, &snap, &size) == 0 && snap == NULL);
  ENSURE(mgPrefix_store(c, &p, 2, "b", 2) == 0); /* its parent is not stored */
  ENSURE(mgPrefix_store(c, &p, 1, "a", 2) == 1);
  ENSURE(mgPrefix_store(c, &p, 1, "a", 2) == 0); /* already there */
  ENSURE(mgPrefix_store(c, &p, 2, "b", 2) == 1);
  ENSURE(mgPrefix_lookup(c, &p, 3, &snap, &size) == 2 && size == 2 && strcmp(snap, "b") == 0);
  ENSURE(mgPrefix_lookup(c, &p, 1, &snap, &size) == 1 && strcmp(snap, "a") == 0);
  plan3(&q, 10, 21, 30); /* another second command */
  ENSURE(mgPrefix_lookup(c, &q, 3, &snap, &size) == 1);
  plan3(&q, -0.0, 20, 30); /* keys are the exact bits: 0 and -0 differ */
  plan3(&p, 0.0, 20, 30);
  ENSURE(mgPrefix_store(c, &p, 1, "z", 2) == 1);
  ENSURE(mgPrefix_lookup(c, &q, 3, &snap, &size) == 0);
  q.cmd[0].type = MG_CMD_ADVANCE; /* and the command type */
  q.cmd[0].value = 0.0;
  ENSURE(mgPrefix_lookup(c, &q, 3, &snap, &size) == 0);
  mgPrefix_free(c);

  /* a cache for a few entries: chains of 3 stored one after another, and a
   * hot chain looked up all the time. Eviction must take leaves only, so
   * every entry still held is reachable from the root, and the hot chain
   * stays */
  size_t small = 64 * 1024;
  ENSURE(mgPrefix_create(small, &c, &err) == 0);
  static char blob[1000];
  plan3(&q, 100, 100, 100);
  for (int k = 1; k <= 3; k++) ENSURE(mgPrefix_store(c, &q, k, blob, sizeof blob) == 1);
  for (int i = 0; i < 400; i++) {
    plan3(&p, i % 7, i, 1);
    for (int k = 1; k <= 3; k++) mgPrefix_store(c, &p, k, blob, sizeof blob);
    ENSURE(mgPrefix_lookup(c, &q, 3, &snap, &size) == 3);
    ENSURE(mgPrefix_stats(c)->bytes <= small);
  }
  const mgPrefixStats *st = mgPrefix_stats(c);
  long reachable = 3; /* the hot chain */
  for (int a = 0; a < 7; a++) {
    plan3(&p, a, -1, 1);
    reachable += mgPrefix_lookup(c, &p, 1, &snap, &size);
  }
  for (int i = 0; i < 400; i++) {
    plan3(&p, i % 7, i, 1);
    int k = mgPrefix_lookup(c, &p, 3, &snap, &size);
    reachable += k > 1 ? k - 1 : 0;
  }
  printf("cache: %ld entries, %zu bytes, %ld evicted, %ld reachable\n", st->entries, st->bytes,
         st->evicted, reachable);
  ENSURE(st->evicted > 0 && st->entries > 3);
  ENSURE(reachable == st->entries);
  /* the newest chain survived */
  plan3(&p, 399 % 7, 399, 1);
  ENSURE(mgPrefix_lookup(c, &p, 3, &snap, &size) == 3);
  /* a snapshot larger than the whole cache is refused, and nothing is
   * evicted for it */
  long entries = st->entries, evicted = st->evicted;
  static char huge[80 * 1024];
  plan3(&p, 1000, 1000, 1000);
  ENSURE(mgPrefix_store(c, &p, 1, huge, sizeof huge) == 0);
  ENSURE(st->entries == entries && st->evicted == evicted);
  plan3(&p, 399 % 7, 399, 1);
  ENSURE(mgPrefix_lookup(c, &p, 3, &snap, &size) == 3);
  mgPrefix_free(c);
}

int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "cache";
  int count = argc > 2 ? atoi(argv[2]) : 20;
  if (strcmp(mode, "sim") == 0)
    testSim(count, MG_PREFIX_DEFAULT_BYTES);
  else if (strcmp(mode, "small") == 0)
    testSim(count, 96 * 1024);
  else if (strcmp(mode, "pool") == 0)
    testPool(count);
  else
    testCache();
  return 0;
}
