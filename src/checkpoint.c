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
 *   seed 7
 *   algorithm paper                       paper | microga
 *   restart none                          none | diversity
 *   generations 300                       total budget
 *   cycle 10                              generations per cycle
 *   moves 6
 *   goal -                                "-" (the world's) or X Y (m)
 *   tolerance -                           "-" (the world's) or R (m)
 *   stop_at_goal 0
 *   ga.rng 9e37... x 4                    the GA's state (mgGa_saveState):
 *   ga.pop 0110...  x 5                   ga.* lines, plus imp.* lines for
 *   ga.fit 0.51 ... x 5                   --algorithm microga; one line per
 *   ...                                   field of the state struct
 *   pool.simulations 2582                 mgPoolStats
 *   pool.failed 0 0 0 0 0 0               by mgEvalFailure kind
 *   pool.failed_total 0
 *   conv_rows 40                          then exactly that many rows:
 *   conv 1 0 0.51 0.87 15 0.154           generation cycle best mean evaluations elapsed_s
 *   cache_entries 512                     then exactly that many entries:
 *   cache <bits> failure fitness distance_m collided reached
 *         final_x y z roll pitch yaw sim_collided contact_t_s contact_x y z
 *         sim_seconds stopped_at_contact tipped          (one line)
 *   end                                   last line: a file without it is truncated
 *
 * Doubles are written with %.17g, so they read back to the same bits; a
 * chromosome is its '0'/'1' characters. A 300-generation run's checkpoint
 * is mostly its ~2,600 cache entries. */
#include "microga/checkpoint.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MG_CK_MAGIC "microga-checkpoint"
#define MG_CK_TOKEN_MAX (MG_CHROM_MAX + 64) /* the longest value: a chromosome */

_Static_assert(sizeof(mgEvalFailure) == sizeof(int), "mgEvalFailure is read as an int");

typedef struct DocLine {
  char *key;  /* NUL-terminated, inside the doc's text */
  char *val;  /* the rest of the line after one space ("" when none) */
  int lineno; /* 1-based */
  int used;   /* read by some entry; an unused line is an unknown entry */
} DocLine;

struct mgStateDoc {
  const char *path;
  char *text;
  DocLine *lines;
  int n;
  int last_line; /* line number of "end" */
};

struct mgCheckpoint {
  char path[4096];
  mgStateDoc doc;
  mgCheckpointDef def;
};

/* "path:line: message"; MG_EXIT_INPUT, since a checkpoint is an input file */
static int docError(mgError *err, const mgStateDoc *doc, int line, const char *fmt, const char *a,
                    const char *b) {
  char msg[512];
  snprintf(msg, sizeof msg, fmt, a ? a : "", b ? b : "");
  return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s", doc->path, line, msg);
}

/* ------------------------------------------------------------ values */

/* copies the next space-separated token of *p into tok; 0 at the end of
 * the values, -1 when a token is too long */
static int nextToken(const char **p, char *tok, size_t size) {
  const char *s = *p;
  while (*s == ' ') s++;
  size_t n = strcspn(s, " ");
  if (n == 0) {
    *p = s;
    return 0;
  }
  if (n >= size) return -1;
  memcpy(tok, s, n);
  tok[n] = '\0';
  *p = s + n;
  return (int)n;
}

static int parseLongTok(const char *tok, long min, long max, long *out) {
  char *end;
  errno = 0;
  long v = strtol(tok, &end, 10);
  if (!tok[0] || *end || errno == ERANGE || v < min || v > max) return -1;
  *out = v;
  return 0;
}

static int parseDoubleTok(const char *tok, int finite, double *out) {
  char *end;
  double v = strtod(tok, &end);
  if (!tok[0] || *end || (finite && !isfinite(v))) return -1;
  *out = v;
  return 0;
}

static int parseHex64(const char *tok, uint64_t *out) {
  if (strlen(tok) != 16 || strspn(tok, "0123456789abcdef") != 16) return -1;
  *out = strtoull(tok, NULL, 16);
  return 0;
}

static int parseChromTok(const char *tok, int nbits, mgChromosome *c) {
  if ((int)strlen(tok) != nbits || (int)strspn(tok, "01") != nbits) return -1;
  c->nbits = nbits;
  for (int i = 0; i < nbits; i++) c->bit[i] = (uint8_t)(tok[i] - '0');
  return 0;
}

static void writeValue(FILE *fp, const mgStateField *f, const void *at) {
  switch (f->type) {
    case MG_STATE_INT: fprintf(fp, " %d", *(const int *)at); break;
    case MG_STATE_LONG: fprintf(fp, " %ld", *(const long *)at); break;
    case MG_STATE_DOUBLE:
    case MG_STATE_DOUBLE_ANY: fprintf(fp, " %.17g", *(const double *)at); break;
    case MG_STATE_RNG: {
      uint64_t w[4];
      mgRng_save(at, w);
      for (int k = 0; k < 4; k++) fprintf(fp, " %016llx", (unsigned long long)w[k]);
      break;
    }
    case MG_STATE_CHROM: {
      const mgChromosome *c = at;
      fputc(' ', fp);
      for (int k = 0; k < c->nbits; k++) fputc(c->bit[k] ? '1' : '0', fp);
      break;
    }
  }
}

static size_t typeSize(mgStateType t) {
  switch (t) {
    case MG_STATE_INT: return sizeof(int);
    case MG_STATE_LONG: return sizeof(long);
    case MG_STATE_RNG: return sizeof(mgRng);
    case MG_STATE_CHROM: return sizeof(mgChromosome);
    default: return sizeof(double);
  }
}

/* reads one value of f from *p into at; -1 when missing or malformed.
 * Not inlined: gcc would otherwise check the chromosome case against
 * tables that hold no chromosome and warn (-Warray-bounds) */
__attribute__((noinline)) static int readValue(const char **p, const mgStateField *f, int nbits, void *at) {
  char tok[MG_CK_TOKEN_MAX];
  if (f->type == MG_STATE_RNG) {
    uint64_t w[4];
    for (int k = 0; k < 4; k++)
      if (nextToken(p, tok, sizeof tok) <= 0 || parseHex64(tok, &w[k]) != 0) return -1;
    return mgRng_restore(at, w);
  }
  if (nextToken(p, tok, sizeof tok) <= 0) return -1;
  long v;
  switch (f->type) {
    case MG_STATE_INT:
      if (parseLongTok(tok, f->min < INT_MIN ? INT_MIN : f->min, f->max > INT_MAX ? INT_MAX : f->max,
                       &v) != 0)
        return -1;
      *(int *)at = (int)v;
      return 0;
    case MG_STATE_LONG:
      if (parseLongTok(tok, f->min, f->max, &v) != 0) return -1;
      *(long *)at = v;
      return 0;
    case MG_STATE_DOUBLE: return parseDoubleTok(tok, 1, at);
    case MG_STATE_DOUBLE_ANY: return parseDoubleTok(tok, 0, at);
    case MG_STATE_CHROM: return parseChromTok(tok, nbits, at);
    default: return -1;
  }
}

/* reads every value of a field table from one line's values, which must
 * hold exactly those values */
static int readValues(const char *vals, const mgStateField *fields, int n, int nbits, void *obj,
                      const char **bad) {
  const char *p = vals;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < fields[i].count; k++)
      if (readValue(&p, &fields[i], nbits,
                    (char *)obj + fields[i].offset + (size_t)k * typeSize(fields[i].type)) != 0) {
        *bad = fields[i].name;
        return -1;
      }
  char tok[8];
  if (nextToken(&p, tok, sizeof tok) != 0) {
    *bad = "(end of line)";
    return -1;
  }
  return 0;
}

/* -------------------------------------------------------- field tables */

void mgState_write(FILE *fp, const char *prefix, const mgStateField *fields, int n,
                   const void *obj) {
  for (int i = 0; i < n; i++) {
    fprintf(fp, "%s%s", prefix, fields[i].name);
    for (int k = 0; k < fields[i].count; k++)
      writeValue(fp, &fields[i], (const char *)obj + fields[i].offset +
                                     (size_t)k * typeSize(fields[i].type));
    fputc('\n', fp);
  }
}

/* the one line with key, marked used; NULL (err set) when missing or repeated */
static DocLine *findUnique(mgStateDoc *doc, const char *key, mgError *err) {
  DocLine *found = NULL;
  for (int i = 0; i < doc->n; i++) {
    if (strcmp(doc->lines[i].key, key) != 0) continue;
    if (found) {
      docError(err, doc, doc->lines[i].lineno, "'%s' appears twice", key, NULL);
      return NULL;
    }
    found = &doc->lines[i];
  }
  if (!found) {
    docError(err, doc, doc->last_line, "missing entry '%s'", key, NULL);
    return NULL;
  }
  found->used = 1;
  return found;
}

int mgState_read(mgStateDoc *doc, const char *prefix, const mgStateField *fields, int n,
                 int nbits, void *obj, mgError *err) {
  for (int i = 0; i < n; i++) {
    char key[256];
    snprintf(key, sizeof key, "%s%s", prefix, fields[i].name);
    DocLine *l = findUnique(doc, key, err);
    const char *bad;
    if (!l) return -1;
    if (readValues(l->val, &fields[i], 1, nbits, obj, &bad) != 0)
      return docError(err, doc, l->lineno, "bad value for '%s' (expected %s)", key,
                      fields[i].type == MG_STATE_CHROM ? "chromosome bits of the run's length"
                      : fields[i].type == MG_STATE_RNG ? "4 non-zero 16-digit hex words"
                                                       : "numbers in range");
  }
  return 0;
}

int mgState_fail(const mgStateDoc *doc, const char *key, const char *msg, mgError *err) {
  int line = doc->last_line;
  for (int i = 0; i < doc->n; i++)
    if (strcmp(doc->lines[i].key, key) == 0) line = doc->lines[i].lineno;
  return docError(err, doc, line, "%s: %s", key, msg);
}

/* ------------------------------------------------------------- the file */

static const mgStateField kStats[] = {
    {"simulations", MG_STATE_LONG, offsetof(mgPoolStats, simulations), 1, 0, LONG_MAX},
    {"failed", MG_STATE_LONG, offsetof(mgPoolStats, failed), MG_EVAL_FAILURE_KINDS, 0, LONG_MAX},
    {"failed_total", MG_STATE_LONG, offsetof(mgPoolStats, failed_total), 1, 0, LONG_MAX},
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
};
#undef EV
#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

static void writeEscaped(FILE *fp, const char *key, const char *s) {
  fprintf(fp, "%s ", key);
  for (; *s; s++) {
    if (*s == '\\') fputs("\\\\", fp);
    else if (*s == '\n') fputs("\\n", fp);
    else fputc(*s, fp);
  }
  fputc('\n', fp);
}

static int unescape(const char *in, char *out, size_t size) {
  size_t n = 0;
  for (; *in; in++) {
    char c = *in;
    if (c == '\\') {
      in++;
      if (*in == '\\') c = '\\';
      else if (*in == 'n') c = '\n';
      else return -1;
    }
    if (n + 1 >= size) return -1;
    out[n++] = c;
  }
  out[n] = '\0';
  return 0;
}

static int writeCacheEntry(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  FILE *fp = user;
  mgStateField bits = {"bits", MG_STATE_CHROM, 0, 1, 0, 0};
  fputs("cache", fp);
  writeValue(fp, &bits, c);
  for (int i = 0; i < COUNT(kEval); i++)
    for (int k = 0; k < kEval[i].count; k++)
      writeValue(fp, &kEval[i], (const char *)ev + kEval[i].offset + (size_t)k * typeSize(kEval[i].type));
  fputc('\n', fp);
  return 0;
}

int mgCheckpoint_hashFile(const char *path, uint64_t *hash, mgError *err) {
  char *buf;
  size_t len;
  if (mgFile_read(path, (size_t)MG_CHECKPOINT_MAX_BYTES, &buf, &len, err) != 0) return -1;
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < len; i++) {
    h ^= (unsigned char)buf[i];
    h *= 0x100000001b3ull;
  }
  free(buf);
  *hash = h;
  return 0;
}

int mgCheckpoint_write(const char *path, const mgCheckpointDef *def, const mgGa *ga,
                       const mgCache *cache, const mgPoolStats *stats,
                       const mgConvergence *conv, mgError *err) {
  mgAtomicFile af;
  if (mgAtomicFile_open(&af, path, err) != 0) return -1;
  FILE *fp = af.fp;
  fprintf(fp, "%s %d\n# definition\n", MG_CK_MAGIC, MG_CHECKPOINT_VERSION);
  writeEscaped(fp, "world", def->world);
  writeEscaped(fp, "world_path", def->world_path);
  writeEscaped(fp, "world_dir", def->world_dir);
  fprintf(fp, "world_fnv1a64 %016llx\nmodel_fnv1a64 %016llx\nseed %llu\n",
          (unsigned long long)def->world_hash, (unsigned long long)def->model_hash,
          (unsigned long long)def->seed);
  fprintf(fp, "algorithm %s\nrestart %s\n", def->algorithm == MG_GA_MICROGA ? "microga" : "paper",
          def->restart == MG_GA_RESTART_DIVERSITY ? "diversity" : "none");
  fprintf(fp, "generations %ld\ncycle %ld\nmoves %ld\n", def->generations, def->cycle, def->moves);
  if (def->has_goal) fprintf(fp, "goal %.17g %.17g\n", def->goal[0], def->goal[1]);
  else fputs("goal -\n", fp);
  if (def->has_tolerance) fprintf(fp, "tolerance %.17g\n", def->tolerance_m);
  else fputs("tolerance -\n", fp);
  fprintf(fp, "stop_at_goal %d\n# GA state\n", def->stop_at_goal ? 1 : 0);
  mgGa_saveState(ga, fp);
  fputs("# pool counters\n", fp);
  mgState_write(fp, "pool.", kStats, COUNT(kStats), stats);
  fprintf(fp, "# convergence\nconv_rows %d\n", conv->n);
  for (int i = 0; i < conv->n; i++) {
    fputs("conv", fp);
    for (int k = 0; k < COUNT(kConvRow); k++)
      writeValue(fp, &kConvRow[k], (const char *)&conv->rows[i] + kConvRow[k].offset);
    fputc('\n', fp);
  }
  fprintf(fp, "# fitness cache\ncache_entries %ld\n", mgCache_count(cache));
  mgCache_forEach(cache, writeCacheEntry, fp);
  fputs("end\n", fp);
  return mgAtomicFile_commit(&af, err);
}

/* splits the text into lines and checks the first (magic, version) and
 * the last ("end") */
static int parseDoc(mgStateDoc *doc, mgError *err) {
  if (memchr(doc->text, '\0', strlen(doc->text) + 1) != doc->text + strlen(doc->text))
    return docError(err, doc, 1, "not a text file", NULL, NULL);
  int cap = 64;
  doc->lines = malloc(sizeof *doc->lines * (size_t)cap);
  if (!doc->lines) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
  int lineno = 0, have_magic = 0;
  for (char *p = doc->text; *p;) {
    char *nl = strchr(p, '\n');
    if (nl) *nl = '\0';
    char *line = p;
    p = nl ? nl + 1 : p + strlen(p);
    lineno++;
    if (!have_magic) {
      size_t m = strlen(MG_CK_MAGIC);
      long version;
      if (strncmp(line, MG_CK_MAGIC " ", m + 1) != 0)
        return docError(err, doc, lineno, "not a microga checkpoint", NULL, NULL);
      if (parseLongTok(line + m + 1, 0, LONG_MAX, &version) != 0)
        return docError(err, doc, lineno, "bad checkpoint version '%s'", line + m + 1, NULL);
      if (version != MG_CHECKPOINT_VERSION) {
        char want[32];
        snprintf(want, sizeof want, "%d", MG_CHECKPOINT_VERSION);
        return docError(err, doc, lineno,
                        "checkpoint format version %s; this microga reads version %s only",
                        line + m + 1, want);
      }
      have_magic = 1;
      continue;
    }
    if (line[0] == '\0' || line[0] == '#') continue;
    if (doc->n == cap) {
      cap *= 2;
      DocLine *nl2 = realloc(doc->lines, sizeof *nl2 * (size_t)cap);
      if (!nl2) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
      doc->lines = nl2;
    }
    DocLine *d = &doc->lines[doc->n++];
    char *sp = strchr(line, ' ');
    d->key = line;
    d->val = sp ? sp + 1 : line + strlen(line);
    if (sp) *sp = '\0';
    d->lineno = lineno;
    d->used = 0;
  }
  if (!have_magic) return docError(err, doc, 1, "empty file, not a checkpoint", NULL, NULL);
  if (doc->n == 0 || strcmp(doc->lines[doc->n - 1].key, "end") != 0 ||
      doc->lines[doc->n - 1].val[0])
    return docError(err, doc, lineno, "truncated checkpoint (no 'end' line)", NULL, NULL);
  doc->last_line = doc->lines[doc->n - 1].lineno;
  doc->lines[--doc->n].used = 1; /* "end" is not an entry */
  return 0;
}

static int parseDef(mgStateDoc *doc, mgCheckpointDef *d, mgError *err) {
  DocLine *l;
  char tok[MG_CK_TOKEN_MAX];
  const char *p;
  long v;
#define ENTRY(key) \
  if (!(l = findUnique(doc, key, err))) return -1; \
  p = l->val
#define BAD(what) return docError(err, doc, l->lineno, "bad %s '%s'", what, l->val)
  ENTRY("world");
  if (unescape(p, d->world, sizeof d->world) != 0 || !d->world[0]) BAD("world");
  ENTRY("world_path");
  if (unescape(p, d->world_path, sizeof d->world_path) != 0 || !d->world_path[0]) BAD("world path");
  ENTRY("world_dir");
  if (unescape(p, d->world_dir, sizeof d->world_dir) != 0) BAD("world directory");
  ENTRY("world_fnv1a64");
  if (parseHex64(p, &d->world_hash) != 0) BAD("world hash");
  ENTRY("model_fnv1a64");
  if (parseHex64(p, &d->model_hash) != 0) BAD("model hash");
  ENTRY("seed");
  {
    char *end;
    errno = 0;
    d->seed = strtoull(p, &end, 10);
    if (p[0] < '0' || p[0] > '9' || *end || errno == ERANGE) BAD("seed");
  }
  ENTRY("algorithm");
  if (strcmp(p, "paper") == 0) d->algorithm = MG_GA_PAPER;
  else if (strcmp(p, "microga") == 0) d->algorithm = MG_GA_MICROGA;
  else BAD("algorithm");
  ENTRY("restart");
  if (strcmp(p, "none") == 0) d->restart = MG_GA_RESTART_NONE;
  else if (strcmp(p, "diversity") == 0) d->restart = MG_GA_RESTART_DIVERSITY;
  else BAD("restart");
  ENTRY("generations");
  if (parseLongTok(p, 1, INT_MAX, &d->generations) != 0) BAD("generations");
  ENTRY("cycle");
  if (parseLongTok(p, 1, INT_MAX, &d->cycle) != 0) BAD("cycle");
  ENTRY("moves");
  if (parseLongTok(p, 1, MG_PLAN_MAX / 2, &d->moves) != 0) BAD("moves");
  ENTRY("goal");
  d->has_goal = strcmp(p, "-") != 0;
  if (d->has_goal) {
    for (int k = 0; k < 2; k++)
      if (nextToken(&p, tok, sizeof tok) <= 0 || parseDoubleTok(tok, 1, &d->goal[k]) != 0)
        BAD("goal");
    if (nextToken(&p, tok, sizeof tok) != 0) BAD("goal");
  }
  ENTRY("tolerance");
  d->has_tolerance = strcmp(p, "-") != 0;
  if (d->has_tolerance && (parseDoubleTok(p, 1, &d->tolerance_m) != 0 || !(d->tolerance_m > 0)))
    BAD("tolerance");
  ENTRY("stop_at_goal");
  if (parseLongTok(p, 0, 1, &v) != 0) BAD("stop_at_goal");
  d->stop_at_goal = (int)v;
#undef ENTRY
#undef BAD
  return 0;
}

int mgCheckpoint_read(const char *path, mgCheckpoint **out, mgError *err) {
  *out = NULL;
  mgCheckpoint *ck = calloc(1, sizeof *ck);
  if (!ck) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (checkpoint)");
  snprintf(ck->path, sizeof ck->path, "%s", path);
  ck->doc.path = ck->path;
  /* access, not fopen: opening a FIFO would block (mgFile_read refuses it) */
  if (access(path, R_OK) != 0) {
    int e = errno;
    free(ck);
    return mgError_set(err, MG_EXIT_INPUT, "%s: no checkpoint: %s", path, strerror(e));
  }
  if (mgFile_read(path, (size_t)MG_CHECKPOINT_MAX_BYTES, &ck->doc.text, NULL, err) != 0 ||
      parseDoc(&ck->doc, err) != 0 || parseDef(&ck->doc, &ck->def, err) != 0) {
    mgCheckpoint_free(ck);
    return -1;
  }
  *out = ck;
  return 0;
}

const mgCheckpointDef *mgCheckpoint_def(const mgCheckpoint *ck) { return &ck->def; }

int mgCheckpoint_restore(mgCheckpoint *ck, mgGa *ga, mgCache *cache, mgPoolStats *stats,
                         mgConvergence *conv, mgError *err) {
  mgStateDoc *doc = &ck->doc;
  const char *bad;
  if (mgGa_loadState(ga, doc, err) != 0) return -1;
  memset(stats, 0, sizeof *stats);
  if (mgState_read(doc, "pool.", kStats, COUNT(kStats), 0, stats, err) != 0) return -1;

  DocLine *l = findUnique(doc, "conv_rows", err);
  long rows, entries, seen = 0;
  if (!l) return -1;
  if (parseLongTok(l->val, 0, INT_MAX, &rows) != 0 || rows != mgGa_generation(ga))
    return docError(err, doc, l->lineno, "conv_rows '%s' does not match the GA's generations",
                    l->val, NULL);
  for (int i = 0; i < doc->n; i++) {
    DocLine *d = &doc->lines[i];
    if (strcmp(d->key, "conv") != 0) continue;
    d->used = 1;
    mgConvergenceRow row;
    if (readValues(d->val, kConvRow, COUNT(kConvRow), 0, &row, &bad) != 0)
      return docError(err, doc, d->lineno, "bad convergence row (%s)", bad, NULL);
    if (row.generation != conv->n + 1)
      return docError(err, doc, d->lineno, "convergence rows out of order", NULL, NULL);
    if (mgConvergence_add(conv, &row, err) != 0) return -1;
  }
  if (conv->n != rows)
    return docError(err, doc, l->lineno, "conv_rows says %s rows, the file holds others", l->val,
                    NULL);

  if (!(l = findUnique(doc, "cache_entries", err))) return -1;
  if (parseLongTok(l->val, 0, LONG_MAX, &entries) != 0)
    return docError(err, doc, l->lineno, "bad cache_entries '%s'", l->val, NULL);
  mgStateField bits = {"bits", MG_STATE_CHROM, 0, 1, 0, 0};
  const int nbits = mgCache_nbits(cache);
  for (int i = 0; i < doc->n; i++) {
    DocLine *d = &doc->lines[i];
    if (strcmp(d->key, "cache") != 0) continue;
    d->used = 1;
    mgChromosome c;
    mgEvaluation ev;
    memset(&ev, 0, sizeof ev);
    const char *p = d->val;
    if (readValue(&p, &bits, nbits, &c) != 0)
      return docError(err, doc, d->lineno, "bad cache entry (bits)", NULL, NULL);
    if (readValues(p, kEval, COUNT(kEval), nbits, &ev, &bad) != 0)
      return docError(err, doc, d->lineno, "bad cache entry (%s)", bad, NULL);
    if (mgCache_find(cache, &c))
      return docError(err, doc, d->lineno, "cache entry repeated", NULL, NULL);
    if (mgCache_insert(cache, &c, &ev, err) != 0) return -1;
    seen++;
  }
  if (seen != entries)
    return docError(err, doc, l->lineno, "cache_entries says %s, the file holds others", l->val,
                    NULL);
  for (int i = 0; i < doc->n; i++)
    if (!doc->lines[i].used)
      return docError(err, doc, doc->lines[i].lineno, "unknown entry '%s'", doc->lines[i].key,
                      NULL);
  return 0;
}

void mgCheckpoint_free(mgCheckpoint *ck) {
  if (!ck) return;
  free(ck->doc.text);
  free(ck->doc.lines);
  free(ck);
}
