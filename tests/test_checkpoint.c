/* Checkpoint module: a GA (both algorithms) saved between generations and
 * restored into a new GA continues exactly as the original; every cache
 * entry, the pool counters and the convergence rows come back bit for bit;
 * garbled files (every truncation, wrong version, bad numbers, unknown or
 * repeated entries, flipped bytes) are refused with MG_EXIT_INPUT and
 * "file:line:", never a crash. Synthetic fitness, no ODE. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "microga/robust_policy.h"
#include "search/ga_improved.h"
#include "search/ga_paper.h"
#include "microga/checkpoint.h"
#include "microga/hash.h"

typedef struct Fake {
  mgCache *cache;
} Fake;

/* fitness: the fraction of bits that differ from 0101...; every request is
 * cached with a made-up evaluation so the cache has entries to save */
static int fakeEvaluate(void *user, const mgChromosome *c, int n, double *fit, mgError *err) {
  Fake *f = user;
  for (int i = 0; i < n; i++) {
    int d = 0;
    for (int b = 0; b < c[i].nbits; b++) d += c[i].bit[b] != (b & 1);
    fit[i] = (double)d / c[i].nbits + 1e-3 / 3.0;
    mgEvaluation ev;
    memset(&ev, 0, sizeof ev);
    ev.fitness = fit[i];
    ev.distance_m = fit[i] * 0.7;
    ev.collided = d % 2;
    ev.failure = d % 7 == 0 ? MG_EVAL_TIMEOUT : MG_EVAL_OK;
    ev.sim.final_pos[0] = 1.0 / 3.0;
    ev.sim.final_rpy[2] = -0.1 * d;
    ev.sim.contact_pos[1] = 2e-300;
    ev.sim.sim_seconds = 9.87654321;
    ev.sim.tipped = d % 3 == 0;
    /* a robust entry holds K and a confirmation's fresh samples: up to
     * 256 + 800, past the K of a scored race alone */
    ev.robust_samples = MG_POLICY_SAMPLES_MAX - d % 3;
    ev.robust_successes = ev.robust_samples - d % 5;
    if (mgCache_insert(f->cache, &c[i], &ev, err) != 0) return -1;
  }
  return 0;
}

static char g_dir[4096];

static void path(const char *name, char *buf) { snprintf(buf, 4200, "%s/%s", g_dir, name); }

static mgCheckpointDef sampleDef(const mgOptimiserClass *alg) {
  mgCheckpointDef d;
  memset(&d, 0, sizeof d);
  snprintf(d.world, sizeof d.world, "odd name\\with\nnewline.world");
  snprintf(d.world_path, sizeof d.world_path, "worlds/obstacle1.world");
  snprintf(d.world_dir, sizeof d.world_dir, "/somewhere");
  d.world_hash = 0x0123456789abcdefull;
  d.model_hash = 0xfedcba9876543210ull;
  d.seed = UINT64_MAX;
  d.algorithm = alg;
  d.restart = MG_GA_RESTART_DIVERSITY;
  d.generations = 40;
  d.cycle = 4;
  d.moves = 6;
  d.has_goal = 1;
  d.goal[0] = 0.1;
  d.goal[1] = -2.0 / 3.0;
  d.has_tolerance = 0;
  d.stop_at_goal = 1;
  return d;
}

static mgGaDef gaDef(void) {
  mgGaDef def = mgGa_defaultDef();
  def.generations = 40;
  def.generations_per_cycle = 4;
  def.seed = 99;
  return def;
}

static int sameEval(const mgEvaluation *a, const mgEvaluation *b) {
  return a->failure == b->failure && a->fitness == b->fitness && a->distance_m == b->distance_m &&
         a->collided == b->collided && a->reached == b->reached &&
         memcmp(a->sim.final_pos, b->sim.final_pos, sizeof a->sim.final_pos) == 0 &&
         memcmp(a->sim.final_rpy, b->sim.final_rpy, sizeof a->sim.final_rpy) == 0 &&
         a->sim.collided == b->sim.collided && a->sim.contact_t_s == b->sim.contact_t_s &&
         memcmp(a->sim.contact_pos, b->sim.contact_pos, sizeof a->sim.contact_pos) == 0 &&
         a->sim.sim_seconds == b->sim.sim_seconds &&
         a->sim.stopped_at_contact == b->sim.stopped_at_contact && a->sim.tipped == b->sim.tipped &&
         a->robust_samples == b->robust_samples && a->robust_successes == b->robust_successes &&
         a->robust_fitness == b->robust_fitness;
}

typedef struct Compare {
  const mgCache *other;
  long n;
} Compare;

static int compareEntry(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  Compare *cmp = user;
  const mgEvaluation *o = mgCache_find(cmp->other, c);
  ENSURE(o != NULL && sameEval(ev, o));
  cmp->n++;
  return 0;
}

/* runs 9 generations, checkpoints, restores into a new GA, and checks that
 * both continue identically to the end */
static void roundTrip(const mgOptimiserClass *alg, const char *file) {
  mgError err = {0};
  mgGaDef def = gaDef();
  Fake fa = {0}, fb = {0};
  mgOptimiser *a, *b;
  ENSURE(mgCache_create(144, &fa.cache, &err) == 0 && mgCache_create(144, &fb.cache, &err) == 0);
  ENSURE(mgOptimiser_create(alg, &def, fakeEvaluate, &fa, &a, &err) == 0);
  mgConvergence conv = {0}, conv2 = {0};
  for (int g = 0; g < 9; g++) {
    mgGaReport r;
    ENSURE(mgOptimiser_step(a, &r, &err) == 0);
    mgConvergenceRow row = {r.generation + 1, r.cycle, r.best, r.mean, r.evaluations, 0.125 * g};
    ENSURE(mgConvergence_add(&conv, &row, &err) == 0);
  }
  mgPoolStats stats = {0}, stats2;
  stats.simulations = 770; /* at least one per cache entry */
  stats.failed[MG_EVAL_TIMEOUT] = 3;
  stats.failed[MG_EVAL_NAN] = 1;
  stats.failed_total = 4;
  stats.retried = 6; /* every counter comes back, so a resumed run's budget is the same */
  stats.simulated_steps = 912345;
  stats.reused_steps = 40213;
  mgCheckpointDef d = sampleDef(alg);
  ENSURE(mgCheckpoint_write(file, &d, a, fa.cache, &stats, &conv, &err) == 0);

  mgCheckpoint *ck;
  ENSURE(mgCheckpoint_read(file, &ck, &err) == 0);
  const mgCheckpointDef *r = mgCheckpoint_def(ck);
  ENSURE(strcmp(r->world, d.world) == 0 && strcmp(r->world_path, d.world_path) == 0);
  ENSURE(strcmp(r->world_dir, d.world_dir) == 0);
  ENSURE(r->world_hash == d.world_hash && r->model_hash == d.model_hash && r->seed == d.seed);
  ENSURE(r->algorithm == alg && r->restart == d.restart && r->generations == 40 && r->cycle == 4);
  ENSURE(r->moves == 6 && r->has_goal && r->goal[0] == d.goal[0] && r->goal[1] == d.goal[1]);
  ENSURE(!r->has_tolerance && r->stop_at_goal == 1);
  ENSURE(mgOptimiser_create(alg, &def, fakeEvaluate, &fb, &b, &err) == 0);
  mgCheckpointCheck check = {NULL, fakeEvaluate, &fb}; /* the fake's poses do not score */
  ENSURE(mgCheckpoint_restore(ck, b, fb.cache, &stats2, &conv2, &check, &err) == 0);
  mgCheckpoint_free(ck);
  ENSURE(memcmp(&stats, &stats2, sizeof stats) == 0);
  ENSURE(conv2.n == 9 && memcmp(conv.rows, conv2.rows, sizeof conv.rows[0] * 9) == 0);
  Compare cmp = {fb.cache, 0};
  ENSURE(mgCache_count(fb.cache) == mgCache_count(fa.cache));
  mgCache_forEach(fa.cache, compareEntry, &cmp);
  ENSURE(cmp.n == mgCache_count(fa.cache) && cmp.n > 50);
  ENSURE(mgOptimiser_counters(b).generation == 9 && mgOptimiser_counters(b).evaluations == mgOptimiser_counters(a).evaluations);

  /* both continue to the end the same way */
  while (!mgOptimiser_done(a)) {
    mgGaReport ra, rb;
    ENSURE(!mgOptimiser_done(b));
    ENSURE(mgOptimiser_step(a, &ra, &err) == 0 && mgOptimiser_step(b, &rb, &err) == 0);
    ENSURE(memcmp(&ra, &rb, sizeof ra) == 0);
  }
  ENSURE(mgOptimiser_done(b));
  mgChromosome ba, bb, pa[5], pb[5];
  double fa_, fb_;
  mgOptimiser_best(a, &ba, &fa_);
  mgOptimiser_best(b, &bb, &fb_);
  ENSURE(fa_ == fb_ && memcmp(ba.bit, bb.bit, 144) == 0);
  mgOptimiser_population(a, pa, NULL, NULL);
  mgOptimiser_population(b, pb, NULL, NULL);
  for (int i = 0; i < 5; i++) ENSURE(memcmp(pa[i].bit, pb[i].bit, 144) == 0);
  mgOptimiser_free(a);
  mgOptimiser_free(b);
  mgCache_free(fa.cache);
  mgCache_free(fb.cache);
  mgConvergence_free(&conv);
  mgConvergence_free(&conv2);
}

/* reads and restores text as a checkpoint: 0, or -1 with err (status 3) */
static int tryText(const char *text, size_t len, const mgOptimiserClass *alg, mgError *err) {
  char file[4200];
  path("garbled", file);
  FILE *fp = fopen(file, "wb");
  ENSURE(fp && fwrite(text, 1, len, fp) == len && fclose(fp) == 0);
  memset(err, 0, sizeof *err);
  mgCheckpoint *ck;
  if (mgCheckpoint_read(file, &ck, err) != 0) return -1;
  mgGaDef def = gaDef();
  Fake f = {0};
  mgOptimiser *ga;
  mgPoolStats stats;
  mgConvergence conv = {0};
  ENSURE(mgCache_create(144, &f.cache, err) == 0);
  ENSURE(mgOptimiser_create(alg, &def, fakeEvaluate, &f, &ga, err) == 0);
  mgCheckpointCheck check = {NULL, fakeEvaluate, &f};
  int rc = mgCheckpoint_restore(ck, ga, f.cache, &stats, &conv, &check, err);
  mgCheckpoint_free(ck);
  mgOptimiser_free(ga);
  mgCache_free(f.cache);
  mgConvergence_free(&conv);
  return rc;
}

/* text's checksum line rewritten to match its bytes, as a careful hand
 * edit would: then the file's invariants alone must refuse the edit */
static void resign(char *text) {
  char *at = NULL;
  for (char *p = strstr(text, "\nchecksum "); p; p = strstr(p + 1, "\nchecksum ")) at = p;
  if (!at) return;
  uint64_t h = mgFnv1a64(MG_FNV1A64_OFFSET, text, (size_t)(at + 1 - text));
  char hex[17];
  snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
  memcpy(at + 1 + strlen("checksum "), hex, 16);
}

/* text with the first line that starts with key replaced by repl */
static char *withLine(const char *text, const char *key, const char *repl) {
  const char *at = strstr(text, key);
  ENSURE(at && (at == text || at[-1] == '\n'));
  const char *end = strchr(at, '\n');
  size_t n = strlen(text) + strlen(repl) + 2;
  char *out = malloc(n);
  ENSURE(out);
  snprintf(out, n, "%.*s%s%s", (int)(at - text), text, repl, end);
  return out;
}

/* text, re-signed (resign), is refused with msg */
static void expectRejected(const char *text, const mgOptimiserClass *alg, const char *msg) {
  mgError err;
  char *signed_text = strdup(text);
  ENSURE(signed_text);
  resign(signed_text);
  ENSURE(tryText(signed_text, strlen(signed_text), alg, &err) != 0);
  free(signed_text);
  if (err.status != MG_EXIT_INPUT || !strstr(err.msg, msg) || !strstr(err.msg, "garbled:")) {
    fprintf(stderr, "want '%s', got (%d) %s\n", msg, err.status, err.msg);
    ENSURE(0);
  }
}

static void garbled(const mgOptimiserClass *alg, const char *file) {
  char *text;
  size_t len;
  mgError err;
  ENSURE(mgFile_read(file, (size_t)MG_CHECKPOINT_MAX_BYTES, &text, &len, &err) == 0);
  ENSURE(tryText(text, len, alg, &err) == 0); /* the intact file is accepted */
  /* every truncation is refused (the 'end' line is what proves a whole file) */
  for (size_t cut = 0; cut + 1 < len; cut += cut < 3000 ? 7 : 301) {
    ENSURE(tryText(text, cut, alg, &err) != 0);
    ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "garbled"));
  }
  expectRejected("", alg, "empty file");
  /* a NUL byte is refused wherever it is, also after the 'end' line, where
   * a reader that stops at the first NUL would see a whole checkpoint */
  {
    char *nul = malloc(len + 8);
    ENSURE(nul);
    memcpy(nul, text, len);
    memcpy(nul + len, "\0junk\n", 7);
    ENSURE(tryText(nul, len + 7, alg, &err) != 0 && err.status == MG_EXIT_INPUT);
    ENSURE(strstr(err.msg, "garbled:1: not a text file (NUL byte at offset") != NULL);
    free(nul);
  }
  const char *pre = alg == &mgGaPaper_class ? "ga." : "imp.";
  char key[64], *t;
  t = withLine(text, "microga-checkpoint", "microga-checkpoint 2");
  expectRejected(t, alg, ":1: checkpoint format version 2; this microga reads version 1");
  free(t);
  t = withLine(text, "microga-checkpoint", "microga-state 1");
  expectRejected(t, alg, ":1: not a microga checkpoint");
  free(t);
  /* an edit without a matching checksum is refused at the checksum line */
  t = withLine(text, "seed", "seed 5");
  ENSURE(tryText(t, strlen(t), alg, &err) != 0 && err.status == MG_EXIT_INPUT);
  ENSURE(strstr(err.msg, ": checksum mismatch") != NULL);
  free(t);
  t = withLine(text, "checksum", "end");
  expectRejected(t, alg, "no checksum line before 'end'");
  free(t);
  t = withLine(text, "world_fnv1a64", "world_fnv1a64 12345");
  expectRejected(t, alg, "bad world hash");
  free(t);
  t = withLine(text, "seed", "seed -1");
  expectRejected(t, alg, "bad seed");
  free(t);
  t = withLine(text, "algorithm", "algorithm best");
  expectRejected(t, alg, "bad algorithm");
  free(t);
  snprintf(key, sizeof key, "%sfit", pre);
  t = withLine(text, key, alg == &mgGaPaper_class ? "ga.fit 0.5 0.5 abc 0.5 0.5" : "imp.fit 0.5 0.5 abc 0.5 0.5");
  expectRejected(t, alg, "bad value for");
  free(t);
  t = withLine(text, key, alg == &mgGaPaper_class ? "ga.fit 0.5 0.5 nan 0.5 0.5" : "imp.fit 0.5 0.5 nan 0.5 0.5");
  expectRejected(t, alg, "bad value for");
  free(t);
  t = withLine(text, key, alg == &mgGaPaper_class ? "ga.fit 0.5 0.5 0.5 0.5" : "imp.fit 0.5 0.5 0.5 0.5");
  expectRejected(t, alg, "bad value for");
  free(t);
  snprintf(key, sizeof key, "%sknown", pre);
  t = withLine(text, key, alg == &mgGaPaper_class ? "ga.known 1 1 2 1 1" : "imp.known 1 1 2 1 1");
  expectRejected(t, alg, "bad value for");
  free(t);
  snprintf(key, sizeof key, "%srng", pre);
  t = withLine(text, key,
               alg == &mgGaPaper_class
                   ? "ga.rng 0000000000000000 0000000000000000 0000000000000000 0000000000000000"
                   : "imp.rng 0000000000000000 0000000000000000 0000000000000000 0000000000000000");
  expectRejected(t, alg, "4 non-zero 16-digit hex words");
  free(t);
  snprintf(key, sizeof key, "%sgeneration", pre);
  t = withLine(text, key, alg == &mgGaPaper_class ? "ga.generation 41" : "imp.generation 41");
  expectRejected(t, alg, "generation budget");
  free(t);
  t = withLine(text, "pool.simulations", "pool.simulations 1e3");
  expectRejected(t, alg, "bad value for 'pool.simulations'");
  free(t);
  t = withLine(text, "cache_entries", "cache_entries 3");
  expectRejected(t, alg, "cache_entries says 3");
  free(t);
  t = withLine(text, "cache ", "cache 0101");
  expectRejected(t, alg, "bad cache entry (bits)");
  free(t);
  t = withLine(text, "conv ", "conv 2 0 0.5 0.5 15 0.1");
  expectRejected(t, alg, "convergence rows out of order");
  free(t);
  t = withLine(text, "stop_at_goal", "stop_at_goal 1\nmystery 42");
  expectRejected(t, alg, "unknown entry 'mystery'");
  free(t);
  t = withLine(text, "stop_at_goal", "stop_at_goal 1\nseed 5");
  expectRejected(t, alg, "'seed' appears twice");
  free(t);
  /* flipped bytes anywhere: accepted or refused, never a crash */
  srand(7);
  for (int k = 0; k < 400; k++) {
    char *m = malloc(len + 1);
    ENSURE(m);
    memcpy(m, text, len + 1);
    size_t at = (size_t)rand() % len;
    m[at] = (char)(rand() % 256);
    if (tryText(m, len, alg, &err) != 0) ENSURE(err.status == MG_EXIT_INPUT || err.status == MG_EXIT_RUNTIME);
    free(m);
  }
  free(text);
}

int main(void) {
  const char *tmp = getenv("TMPDIR");
  snprintf(g_dir, sizeof g_dir, "%s/test_checkpoint-XXXXXX", tmp && tmp[0] ? tmp : ".");
  ENSURE(mkdtemp(g_dir) != NULL);
  char paper[4200], imp[4200], garbled_file[4200];
  path("paper", paper);
  path("imp", imp);
  path("garbled", garbled_file);
  roundTrip(&mgGaPaper_class, paper);
  roundTrip(&mgGaImproved_class, imp);
  garbled(&mgGaPaper_class, paper);
  garbled(&mgGaImproved_class, imp);
  mgError err;
  mgCheckpoint *ck;
  ENSURE(mgCheckpoint_read(g_dir, &ck, &err) != 0 && err.status == MG_EXIT_INPUT);
  unlink(paper);
  unlink(imp);
  unlink(garbled_file);
  ENSURE(rmdir(g_dir) == 0);
  printf("checkpoint: ok\n");
  return 0;
}
