/* Run checkpoints (see include/microga/checkpoint.h).
 *
 * Format, version 1: text, one entry a line, "key values..." with values
 * separated by single spaces; '#' lines are comments. Keys appear once,
 * except conv and cache, which repeat.
 *
 *   microga-checkpoint 1                  first line: magic and version
 *   world maze2.world                     as named; '\' and newline escaped as \\ and \n
 *   world_path worlds/maze2.world         the file loaded, as opened (same escaping)
 *   world_dir /home/me/microga            the working directory then (same escaping)
 *   world_fnv1a64 84c3f1e2a9b07d56        FNV-1a 64 of its bytes, 16 hex digits
 *   model_fnv1a64 0d6e...                 the same for the robot's model.sdf
 *   file 84c3f1e2a9b07d56 worlds/maze2.world  each file the world's load read, in its
 *   file ...                              order (mgWorld.files): FNV-1a 64, then the
 *                                         path as opened (world's escaping); none in
 *                                         a checkpoint of an older build
 *   seed 7
 *   algorithm paper                       paper | microga
 *   restart none                          none | diversity
 *   generations 300                       total budget
 *   cycle 10                              generations per cycle
 *   moves 6
 *   goal -                                "-" (the world's) or X Y (m)
 *   tolerance -                           "-" (the world's) or R (m)
 *   stop_at_goal 0
 *   robust 0                              --robust K
 *   optimiser saved                       saved: its state follows; start: none (the
 *                                         run stopped before its first checkpoint,
 *                                         and its seed makes that state again)
 *   ga.rng 9e37... x 4                    the optimiser's state (its class's save):
 *   ga.pop 0110...  x 5                   ga.* lines, plus imp.* lines for
 *   ga.fit 0.51 ... x 5                   --algorithm microga; one line per
 *   ...                                   field of the state struct
 *   pool.simulations 2582                 mgPoolStats
 *   pool.failed 0 0 0 0 0 0               by mgEvalFailure kind
 *   pool.failed_total 0
 *   pool.retried 0                        failed simulations run once more
 *   pool.simulated_steps 912345           physics steps simulated, and taken from
 *   pool.reused_steps 40213               the prefix cache (which is not saved)
 *   conv_rows 40                          then exactly that many rows:
 *   conv 1 0 0.51 0.87 15 0.154           generation cycle best mean evaluations elapsed_s
 *   cache_entries 512                     then exactly that many entries:
 *   cache <bits> failure fitness distance_m collided reached
 *         final_x y z roll pitch yaw sim_collided contact_t_s contact_x y z
 *         sim_seconds stopped_at_contact tipped
 *         robust_samples robust_successes robust_fitness
 *         test_samples test_failures (one line)
 *   checksum 5f0e...                      FNV-1a 64 of every byte above, 16 hex digits
 *   end                                   last line: a file without it is truncated
 *
 * Doubles are written with %.17g, so they read back to the same bits; a
 * chromosome is its '0'/'1' characters. A 300-generation run's checkpoint
 * is mostly its ~2,600 cache entries. */
#include "microga/checkpoint.h"

#include "microga/algorithms.h"
#include "microga/hash.h"
#include "microga/robust.h"
#include "microga/robust_policy.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MG_CK_MAGIC "microga-checkpoint"
#define MG_CK_WHAT "checkpoint"

_Static_assert(sizeof(mgEvalFailure) == sizeof(int), "mgEvalFailure is read as an int");

struct mgCheckpoint {
  char path[4096];
  mgStateDoc doc;
  mgCheckpointDef def;
  mgWorldFile *files; /* def.files */
};

/* ------------------------------------------------------------- the file */

static const mgStateField kStats[] = {
    {"simulations", MG_STATE_LONG, offsetof(mgPoolStats, simulations), 1, 0, LONG_MAX},
    {"failed", MG_STATE_LONG, offsetof(mgPoolStats, failed), MG_EVAL_FAILURE_KINDS, 0, LONG_MAX},
    {"failed_total", MG_STATE_LONG, offsetof(mgPoolStats, failed_total), 1, 0, LONG_MAX},
    {"retried", MG_STATE_LONG, offsetof(mgPoolStats, retried), 1, 0, LONG_MAX},
    {"simulated_steps", MG_STATE_LONG, offsetof(mgPoolStats, simulated_steps), 1, 0, LONG_MAX},
    {"reused_steps", MG_STATE_LONG, offsetof(mgPoolStats, reused_steps), 1, 0, LONG_MAX},
};

static const mgStateField kConvRow[] = {
    {"generation", MG_STATE_INT, offsetof(mgConvergenceRow, generation), 1, 1, INT_MAX},
    {"cycle", MG_STATE_INT, offsetof(mgConvergenceRow, cycle), 1, 0, INT_MAX},
    {"best", MG_STATE_DOUBLE, offsetof(mgConvergenceRow, best_distance_m), 1, 0, 0},
    {"mean", MG_STATE_DOUBLE, offsetof(mgConvergenceRow, mean_distance_m), 1, 0, 0},
    {"evaluations", MG_STATE_LONG, offsetof(mgConvergenceRow, evaluations), 1, 0, LONG_MAX},
    {"elapsed", MG_STATE_DOUBLE, offsetof(mgConvergenceRow, elapsed_s), 1, 0, 0},
};

/* a cache entry after its bits: the whole mgEvaluation */
#define EV(f) offsetof(mgEvaluation, f)
static const mgStateField kEval[] = {
    {"failure", MG_STATE_INT, EV(failure), 1, 0, MG_EVAL_FAILURE_KINDS - 1},
    {"fitness", MG_STATE_DOUBLE_ANY, EV(fitness), 1, 0, 0},
    {"distance_m", MG_STATE_DOUBLE_ANY, EV(distance_m), 1, 0, 0},
    {"collided", MG_STATE_INT, EV(collided), 1, 0, 1},
    {"reached", MG_STATE_INT, EV(reached), 1, 0, 1},
    {"final_pos", MG_STATE_DOUBLE_ANY, EV(sim.final_pos), 3, 0, 0},
    {"final_rpy", MG_STATE_DOUBLE_ANY, EV(sim.final_rpy), 3, 0, 0},
    {"sim_collided", MG_STATE_INT, EV(sim.collided), 1, 0, 1},
    {"contact_t_s", MG_STATE_DOUBLE_ANY, EV(sim.contact_t_s), 1, 0, 0},
    {"contact_pos", MG_STATE_DOUBLE_ANY, EV(sim.contact_pos), 3, 0, 0},
    {"sim_seconds", MG_STATE_DOUBLE_ANY, EV(sim.sim_seconds), 1, 0, 0},
    {"stopped_at_contact", MG_STATE_INT, EV(sim.stopped_at_contact), 1, 0, 1},
    {"tipped", MG_STATE_INT, EV(sim.tipped), 1, 0, 1},
    {"robust_samples", MG_STATE_INT, EV(robust_samples), 1, 0, MG_POLICY_SAMPLES_MAX},
    {"robust_successes", MG_STATE_INT, EV(robust_successes), 1, 0, MG_POLICY_SAMPLES_MAX},
    {"robust_fitness", MG_STATE_DOUBLE_ANY, EV(robust_fitness), 1, 0, 0},
    {"test_samples", MG_STATE_INT, EV(test_samples), 1, 0, MG_STOPRULE_N_DEFAULT},
    {"test_failures", MG_STATE_INT, EV(test_failures), 1, 0, MG_STOPRULE_N_DEFAULT},
};
#undef EV
/* a cache entry's key: the chromosome itself */
static const mgStateField kBits[] = {{"bits", MG_STATE_CHROM, 0, 1, 0, 0}};
#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int writeCacheEntry(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  FILE *fp = user;
  fputs("cache", fp);
  mgState_writeValues(fp, kBits, 1, c);
  mgState_writeValues(fp, kEval, COUNT(kEval), ev);
  fputc('\n', fp);
  return 0;
}

int mgCheckpoint_hashFile(const char *path, uint64_t *hash, mgError *err) {
  char *buf;
  size_t len;
  if (mgFile_read(path, (size_t)MG_CHECKPOINT_MAX_BYTES, &buf, &len, err) != 0) return -1;
  *hash = mgFnv1a64(MG_FNV1A64_OFFSET, buf, len);
  free(buf);
  return 0;
}

/* the whole checkpoint before its checksum line */
static void writeBody(FILE *fp, const mgCheckpointDef *def, const mgOptimiser *opt,
                      const mgCache *cache, const mgPoolStats *stats, const mgConvergence *conv) {
  fprintf(fp, "%s %d\n# definition\n", MG_CK_MAGIC, MG_CHECKPOINT_VERSION);
  mgState_writeString(fp, "world", def->world);
  mgState_writeString(fp, "world_path", def->world_path);
  mgState_writeString(fp, "world_dir", def->world_dir);
  fprintf(fp, "world_fnv1a64 %016llx\nmodel_fnv1a64 %016llx\n",
          (unsigned long long)def->world_hash, (unsigned long long)def->model_hash);
  char key[32];
  for (int k = 0; k < def->nfiles; k++) {
    snprintf(key, sizeof key, "file %016llx", (unsigned long long)def->files[k].hash);
    mgState_writeString(fp, key, def->files[k].path);
  }
  fprintf(fp, "seed %llu\n", (unsigned long long)def->seed);
  fprintf(fp, "algorithm %s\nrestart %s\n", def->algorithm->name,
          def->restart == MG_GA_RESTART_DIVERSITY ? "diversity" : "none");
  fprintf(fp, "generations %ld\ncycle %ld\nmoves %ld\n", def->generations, def->cycle, def->moves);
  if (def->has_goal) fprintf(fp, "goal %.17g %.17g\n", def->goal[0], def->goal[1]);
  else fputs("goal -\n", fp);
  if (def->has_tolerance) fprintf(fp, "tolerance %.17g\n", def->tolerance_m);
  else fputs("tolerance -\n", fp);
  fprintf(fp, "stop_at_goal %d\nrobust %ld\n# optimiser state\noptimiser %s\n",
          def->stop_at_goal ? 1 : 0, def->robust, opt ? "saved" : "start");
  if (opt) mgOptimiser_save(opt, fp);
  fputs("# pool counters\n", fp);
  mgState_write(fp, "pool.", kStats, COUNT(kStats), stats);
  fprintf(fp, "# convergence\nconv_rows %d\n", conv->n);
  for (int i = 0; i < conv->n; i++) {
    fputs("conv", fp);
    mgState_writeValues(fp, kConvRow, COUNT(kConvRow), &conv->rows[i]);
    fputc('\n', fp);
  }
  fprintf(fp, "# fitness cache\ncache_entries %ld\n", cache ? mgCache_count(cache) : 0L);
  if (cache) mgCache_forEach(cache, writeCacheEntry, fp);
}

int mgCheckpoint_write(const char *path, const mgCheckpointDef *def, const mgOptimiser *opt,
                       const mgCache *cache, const mgPoolStats *stats,
                       const mgConvergence *conv, mgError *err) {
  /* the body goes to memory first: its checksum is written after it */
  char *body = NULL;
  size_t len = 0;
  FILE *mem = open_memstream(&body, &len);
  if (!mem) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
  writeBody(mem, def, opt, cache, stats, conv);
  if (fclose(mem) != 0 || !body) {
    free(body);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
  }
  mgAtomicFile af;
  if (mgAtomicFile_open(&af, path, err) != 0) {
    free(body);
    return -1;
  }
  fwrite(body, 1, len, af.fp);
  mgState_writeChecksum(af.fp, body, len);
  free(body);
  return mgAtomicFile_commit(&af, err);
}

int mgCheckpoint_writeStart(const char *path, const mgCheckpointDef *def, mgError *err) {
  mgPoolStats none;
  memset(&none, 0, sizeof none);
  mgConvergence empty = {0, 0, NULL};
  return mgCheckpoint_write(path, def, NULL, NULL, &none, &empty, err);
}

/* the file lines, in their order, into ck->files (def.files) */
static int parseFiles(mgCheckpoint *ck, mgError *err) {
  mgStateDoc *doc = &ck->doc;
  int n = 0;
  for (int i = 0; i < doc->n; i++) n += strcmp(doc->lines[i].key, "file") == 0;
  if (n == 0) return 0;
  if (!(ck->files = calloc((size_t)n, sizeof *ck->files)))
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
  char tok[MG_STATE_TOKEN_MAX];
  for (int i = 0; i < doc->n; i++) {
    mgStateLine *l = &doc->lines[i];
    if (strcmp(l->key, "file") != 0) continue;
    l->used = 1;
    mgWorldFile *f = &ck->files[ck->def.nfiles];
    const char *p = l->val;
    size_t len = strlen(p) + 1;
    if (!(f->path = malloc(len)))
      return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
    ck->def.nfiles++;
    if (mgState_nextToken(&p, tok, sizeof tok) <= 0 || mgState_parseHex64(tok, &f->hash) != 0 ||
        *p++ != ' ' || !*p || mgState_readString(p, f->path, len) != 0 || !f->path[0])
      return mgStateDoc_error(doc, l->lineno, err, "bad file '%s' (hash and path)", l->val);
  }
  ck->def.files = ck->files;
  return 0;
}

static int parseDef(mgStateDoc *doc, mgCheckpointDef *d, mgError *err) {
  mgStateLine *l;
  char tok[MG_STATE_TOKEN_MAX];
  const char *p;
  long v;
#define ENTRY(key) \
  if (!(l = mgStateDoc_unique(doc, key, err))) return -1; \
  p = l->val
#define BAD(what) return mgStateDoc_error(doc, l->lineno, err, "bad %s '%s'", what, l->val)
  ENTRY("world");
  if (mgState_readString(p, d->world, sizeof d->world) != 0 || !d->world[0]) BAD("world");
  ENTRY("world_path");
  if (mgState_readString(p, d->world_path, sizeof d->world_path) != 0 || !d->world_path[0])
    BAD("world path");
  ENTRY("world_dir");
  if (mgState_readString(p, d->world_dir, sizeof d->world_dir) != 0) BAD("world directory");
  ENTRY("world_fnv1a64");
  if (mgState_parseHex64(p, &d->world_hash) != 0) BAD("world hash");
  ENTRY("model_fnv1a64");
  if (mgState_parseHex64(p, &d->model_hash) != 0) BAD("model hash");
  ENTRY("seed");
  {
    char *end;
    errno = 0;
    d->seed = strtoull(p, &end, 10);
    if (p[0] < '0' || p[0] > '9' || *end || errno == ERANGE) BAD("seed");
  }
  ENTRY("algorithm");
  if (!(d->algorithm = mgAlgorithms_find(p))) BAD("algorithm");
  ENTRY("restart");
  if (strcmp(p, "none") == 0) d->restart = MG_GA_RESTART_NONE;
  else if (strcmp(p, "diversity") == 0) d->restart = MG_GA_RESTART_DIVERSITY;
  else BAD("restart");
  ENTRY("generations");
  if (mgState_parseLong(p, 1, INT_MAX, &d->generations) != 0) BAD("generations");
  ENTRY("cycle");
  if (mgState_parseLong(p, 1, INT_MAX, &d->cycle) != 0) BAD("cycle");
  ENTRY("moves");
  if (mgState_parseLong(p, 0, MG_PLAN_MAX / 2, &d->moves) != 0) BAD("moves");
  ENTRY("goal");
  d->has_goal = strcmp(p, "-") != 0;
  if (d->has_goal) {
    for (int k = 0; k < 2; k++)
      if (mgState_nextToken(&p, tok, sizeof tok) <= 0 ||
          mgState_parseDouble(tok, 1, &d->goal[k]) != 0)
        BAD("goal");
    if (mgState_nextToken(&p, tok, sizeof tok) != 0) BAD("goal");
  }
  ENTRY("tolerance");
  d->has_tolerance = strcmp(p, "-") != 0;
  if (d->has_tolerance &&
      (mgState_parseDouble(p, 1, &d->tolerance_m) != 0 || !(d->tolerance_m > 0)))
    BAD("tolerance");
  ENTRY("stop_at_goal");
  if (mgState_parseLong(p, 0, 1, &v) != 0) BAD("stop_at_goal");
  d->stop_at_goal = (int)v;
  ENTRY("robust");
  if (mgState_parseLong(p, 0, MG_ROBUST_K_MAX, &d->robust) != 0) BAD("robust");
#undef ENTRY
#undef BAD
  return 0;
}

int mgCheckpoint_read(const char *path, mgCheckpoint **out, mgError *err) {
  *out = NULL;
  mgCheckpoint *ck = calloc(1, sizeof *ck);
  if (!ck) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
  snprintf(ck->path, sizeof ck->path, "%s", path);
  /* access, not fopen: opening a FIFO would block (mgFile_read refuses it) */
  if (access(path, R_OK) != 0) {
    int e = errno;
    free(ck);
    return mgError_set(err, MG_EXIT_INPUT, "%s: no checkpoint: %s", path, strerror(e));
  }
  char *text;
  size_t len;
  if (mgFile_read(path, (size_t)MG_CHECKPOINT_MAX_BYTES, &text, &len, err) != 0) {
    free(ck);
    return -1;
  }
  if (mgStateDoc_parse(&ck->doc, ck->path, text, len, MG_CK_MAGIC, MG_CK_WHAT,
                       MG_CHECKPOINT_VERSION, err) != 0 ||
      mgStateDoc_checkChecksum(&ck->doc, err) != 0 || parseDef(&ck->doc, &ck->def, err) != 0 ||
      parseFiles(ck, err) != 0) {
    mgCheckpoint_free(ck);
    return -1;
  }
  *out = ck;
  return 0;
}

const mgCheckpointDef *mgCheckpoint_def(const mgCheckpoint *ck) { return &ck->def; }

/* the conv rows: exactly conv_rows of them, numbered 1, 2, ... */
static int restoreConvergence(mgStateDoc *doc, int generations, mgConvergence *conv,
                              mgError *err) {
  const char *bad;
  long rows;
  mgStateLine *l = mgStateDoc_unique(doc, "conv_rows", err);
  if (!l) return -1;
  if (mgState_parseLong(l->val, 0, INT_MAX, &rows) != 0 || rows != generations)
    return mgStateDoc_error(doc, l->lineno, err,
                            "conv_rows '%s' does not match the optimiser's generations", l->val);
  for (int i = 0; i < doc->n; i++) {
    mgStateLine *d = &doc->lines[i];
    if (strcmp(d->key, "conv") != 0) continue;
    d->used = 1;
    mgConvergenceRow row;
    if (mgState_readValues(d->val, kConvRow, COUNT(kConvRow), 0, &row, &bad) != 0)
      return mgStateDoc_error(doc, d->lineno, err, "bad convergence row (%s)", bad);
    if (row.generation != conv->n + 1)
      return mgStateDoc_error(doc, d->lineno, err, "convergence rows out of order");
    /* the best so far never gets worse; every generation asks for plans */
    const mgConvergenceRow *prev = conv->n ? &conv->rows[conv->n - 1] : NULL;
    if (prev && (row.best_distance_m > prev->best_distance_m ||
                 row.evaluations <= prev->evaluations))
      return mgStateDoc_error(doc, d->lineno, err,
                              "convergence row inconsistent with the one before it");
    if (mgConvergence_add(conv, &row, err) != 0) return -1;
  }
  if (conv->n != rows)
    return mgStateDoc_error(doc, l->lineno, err, "conv_rows says %s rows, the file holds others",
                            l->val);
  return 0;
}

/* the cache lines: exactly cache_entries of them, each chromosome once */
static int restoreCache(mgStateDoc *doc, mgCache *cache, const mgFitnessDef *fit,
                        mgError *err) {
  const char *bad;
  long entries, seen = 0;
  mgStateLine *l = mgStateDoc_unique(doc, "cache_entries", err);
  if (!l) return -1;
  if (mgState_parseLong(l->val, 0, LONG_MAX, &entries) != 0)
    return mgStateDoc_error(doc, l->lineno, err, "bad cache_entries '%s'", l->val);
  const int nbits = mgCache_nbits(cache);
  char tok[MG_STATE_TOKEN_MAX];
  for (int i = 0; i < doc->n; i++) {
    mgStateLine *d = &doc->lines[i];
    if (strcmp(d->key, "cache") != 0) continue;
    d->used = 1;
    mgChromosome c;
    mgEvaluation ev;
    memset(&ev, 0, sizeof ev);
    const char *p = d->val;
    if (mgState_nextToken(&p, tok, sizeof tok) <= 0 ||
        mgState_readValues(tok, kBits, 1, nbits, &c, &bad) != 0)
      return mgStateDoc_error(doc, d->lineno, err, "bad cache entry (bits)");
    if (mgState_readValues(p, kEval, COUNT(kEval), nbits, &ev, &bad) != 0)
      return mgStateDoc_error(doc, d->lineno, err, "bad cache entry (%s)", bad);
    if (mgCache_find(cache, &c))
      return mgStateDoc_error(doc, d->lineno, err, "cache entry repeated");
    if (fit && ev.failure == MG_EVAL_OK) {
      /* a simulated pose scores the same under the run's goal, tolerance
       * and penalty as when it was cached */
      mgEvaluation again;
      mgFitness_score(fit, &ev.sim, &again);
      if (again.failure != MG_EVAL_OK || again.fitness != ev.fitness ||
          again.distance_m != ev.distance_m || again.collided != ev.collided ||
          again.reached != ev.reached)
        return mgStateDoc_error(doc, d->lineno, err,
                                "cache entry does not score as its pose does under this run's "
                                "goal and tolerance");
    }
    if (mgCache_insert(cache, &c, &ev, err) != 0) return -1;
    seen++;
  }
  if (seen != entries)
    return mgStateDoc_error(doc, l->lineno, err, "cache_entries says %s, the file holds others",
                            l->val);
  return 0;
}

int mgCheckpoint_failAt(const mgCheckpoint *ck, const char *key, const char *msg, mgError *err) {
  return mgState_fail(&ck->doc, key, msg, err);
}

/* "<prefix>name" of the optimiser's state lines */
static const char *stateKey(const mgOptimiser *opt, const char *name, char *buf, size_t size) {
  snprintf(buf, size, "%s%s", mgOptimiser_class(opt)->prefix, name);
  return buf;
}

/* the restored state against the cache and the counters: a member's and
 * the best's fitness are what the evaluator says for their chromosomes
 * (all cache hits), no member beats the best, the last convergence row is
 * the state's, the plans the seed starts from were evaluated */
static int checkState(const mgCheckpoint *ck, const mgOptimiser *opt, const mgCache *cache,
                      const mgChromosome initial[MG_GA_POPULATION], const mgPoolStats *stats,
                      const mgConvergence *conv, const mgCheckpointCheck *check, mgError *err) {
  char key[64];
  mgOptimiserCounters n = mgOptimiser_counters(opt);
  long failed = 0;
  for (int k = 0; k < MG_EVAL_FAILURE_KINDS; k++) failed += stats->failed[k];
  if (failed != stats->failed_total || stats->simulations < mgCache_count(cache) ||
      stats->retried > stats->simulations)
    return mgCheckpoint_failAt(ck, "pool.simulations", "counters disagree with the cache", err);
  if (n.generation == 0) return 0;
  for (int i = 0; i < MG_GA_POPULATION; i++)
    if (!mgCache_find(cache, &initial[i]))
      return mgCheckpoint_failAt(ck, "seed", "the plans this seed starts from are not in the "
                                 "cache: not the seed this run was made with", err);
  mgChromosome c[MG_GA_POPULATION + 1];
  double fit[MG_GA_POPULATION + 1], want[MG_GA_POPULATION + 1];
  int known[MG_GA_POPULATION], m = 0;
  mgOptimiser_population(opt, c, fit, known);
  for (int i = 0; i < MG_GA_POPULATION; i++)
    if (known[i]) c[m] = c[i], fit[m++] = fit[i];
  mgOptimiser_best(opt, &c[m], &fit[m]);
  for (int i = 0; i <= m; i++)
    if (!mgCache_find(cache, &c[i]))
      return mgCheckpoint_failAt(ck, stateKey(opt, i < m ? "pop" : "best", key, sizeof key),
                                 "a plan that is not in the cache", err);
  if (check->evaluate(check->user, c, m + 1, want, err) != 0) return -1;
  for (int i = 0; i <= m; i++)
    if (fit[i] != want[i])
      return mgCheckpoint_failAt(ck, stateKey(opt, i < m ? "fit" : "best_fit", key, sizeof key),
                                 "not the fitness the cache gives its plan", err);
  for (int i = 0; i < m; i++)
    if (fit[i] < fit[m])
      return mgCheckpoint_failAt(ck, stateKey(opt, "best_fit", key, sizeof key),
                                 "a member is better than the best", err);
  const mgConvergenceRow *last = &conv->rows[conv->n - 1];
  if (last->evaluations != n.evaluations)
    return mgCheckpoint_failAt(ck, stateKey(opt, "evaluations", key, sizeof key),
                               "not the last convergence row's evaluations", err);
  if (last->best_distance_m != fit[m])
    return mgCheckpoint_failAt(ck, "conv", "the last row's best is not the state's best", err);
  return 0;
}

int mgCheckpoint_restore(mgCheckpoint *ck, mgOptimiser *opt, mgCache *cache,
                         mgPoolStats *stats, mgConvergence *conv,
                         const mgCheckpointCheck *check, mgError *err) {
  mgStateDoc *doc = &ck->doc;
  mgChromosome initial[MG_GA_POPULATION]; /* what the seed drew, before the state replaces it */
  mgOptimiser_population(opt, initial, NULL, NULL);
  /* "start": the run was stopped before its first checkpoint; the
   * optimiser as its seed makes it is that state */
  mgStateLine *l = mgStateDoc_unique(doc, "optimiser", err);
  if (!l) return -1;
  int start = strcmp(l->val, "start") == 0;
  if (!start && strcmp(l->val, "saved") != 0)
    return mgStateDoc_error(doc, l->lineno, err, "bad optimiser '%s' (saved or start)", l->val);
  if (!start && mgOptimiser_load(opt, doc, err) != 0) return -1;
  memset(stats, 0, sizeof *stats);
  if (mgState_read(doc, "pool.", kStats, COUNT(kStats), 0, stats, err) != 0 ||
      restoreConvergence(doc, mgOptimiser_counters(opt).generation, conv, err) != 0 ||
      restoreCache(doc, cache, check ? check->fit : NULL, err) != 0 ||
      mgStateDoc_checkUsed(doc, err) != 0)
    return -1;
  return check ? checkState(ck, opt, cache, initial, stats, conv, check, err) : 0;
}

void mgCheckpoint_free(mgCheckpoint *ck) {
  if (!ck) return;
  for (int k = 0; k < ck->def.nfiles; k++) free(ck->files[k].path);
  free(ck->files);
  mgStateDoc_free(&ck->doc);
  free(ck);
}
