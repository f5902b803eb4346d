/* State documents (see include/microga/statedoc.h): the reader splits the
 * text into entries in place; field tables convert between struct fields
 * and values. */
#include "microga/statedoc.h"

#include "microga/hash.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define MG_STATE_KEY_MAX 256

int mgStateDoc_error(const mgStateDoc *doc, int line, mgError *err, const char *fmt, ...) {
  char msg[768];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s", doc->path, line, msg);
}

/* ------------------------------------------------------------ values */

int mgState_nextToken(const char **p, char *tok, size_t size) {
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

int mgState_parseLong(const char *tok, long min, long max, long *out) {
  char *end;
  errno = 0;
  long v = strtol(tok, &end, 10);
  if (!tok[0] || *end || errno == ERANGE || v < min || v > max) return -1;
  *out = v;
  return 0;
}

int mgState_parseDouble(const char *tok, int finite, double *out) {
  char *end;
  double v = strtod(tok, &end);
  if (!tok[0] || *end || (finite && !isfinite(v))) return -1;
  *out = v;
  return 0;
}

int mgState_parseHex64(const char *tok, uint64_t *out) {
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

void mgState_writeString(FILE *fp, const char *key, const char *s) {
  fprintf(fp, "%s ", key);
  for (; *s; s++) {
    if (*s == '\\') fputs("\\\\", fp);
    else if (*s == '\n') fputs("\\n", fp);
    else fputc(*s, fp);
  }
  fputc('\n', fp);
}

int mgState_readString(const char *in, char *out, size_t size) {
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
__attribute__((noinline)) static int readValue(const char **p, const mgStateField *f, int nbits,
                                               void *at) {
  char tok[MG_STATE_TOKEN_MAX];
  if (f->type == MG_STATE_RNG) {
    uint64_t w[4];
    for (int k = 0; k < 4; k++)
      if (mgState_nextToken(p, tok, sizeof tok) <= 0 || mgState_parseHex64(tok, &w[k]) != 0)
        return -1;
    return mgRng_restore(at, w);
  }
  if (mgState_nextToken(p, tok, sizeof tok) <= 0) return -1;
  long v;
  switch (f->type) {
    case MG_STATE_INT:
      if (mgState_parseLong(tok, f->min < INT_MIN ? INT_MIN : f->min,
                            f->max > INT_MAX ? INT_MAX : f->max, &v) != 0)
        return -1;
      *(int *)at = (int)v;
      return 0;
    case MG_STATE_LONG:
      if (mgState_parseLong(tok, f->min, f->max, &v) != 0) return -1;
      *(long *)at = v;
      return 0;
    case MG_STATE_DOUBLE: return mgState_parseDouble(tok, 1, at);
    case MG_STATE_DOUBLE_ANY: return mgState_parseDouble(tok, 0, at);
    case MG_STATE_CHROM: return parseChromTok(tok, nbits, at);
    default: return -1;
  }
}

int mgState_readValues(const char *vals, const mgStateField *fields, int n, int nbits, void *obj,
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
  if (mgState_nextToken(&p, tok, sizeof tok) != 0) {
    *bad = "(end of line)";
    return -1;
  }
  return 0;
}

void mgState_writeValues(FILE *fp, const mgStateField *fields, int n, const void *obj) {
  for (int i = 0; i < n; i++)
    for (int k = 0; k < fields[i].count; k++)
      writeValue(fp, &fields[i],
                 (const char *)obj + fields[i].offset + (size_t)k * typeSize(fields[i].type));
}

/* -------------------------------------------------------- field tables */

void mgState_write(FILE *fp, const char *prefix, const mgStateField *fields, int n,
                   const void *obj) {
  for (int i = 0; i < n; i++) {
    fprintf(fp, "%s%s", prefix, fields[i].name);
    mgState_writeValues(fp, &fields[i], 1, obj);
    fputc('\n', fp);
  }
}

mgStateLine *mgStateDoc_unique(mgStateDoc *doc, const char *key, mgError *err) {
  mgStateLine *found = NULL;
  for (int i = 0; i < doc->n; i++) {
    if (strcmp(doc->lines[i].key, key) != 0) continue;
    if (found) {
      mgStateDoc_error(doc, doc->lines[i].lineno, err, "'%s' appears twice", key);
      return NULL;
    }
    found = &doc->lines[i];
  }
  if (!found) {
    mgStateDoc_error(doc, doc->last_line, err, "missing entry '%s'", key);
    return NULL;
  }
  found->used = 1;
  return found;
}

int mgState_read(mgStateDoc *doc, const char *prefix, const mgStateField *fields, int n,
                 int nbits, void *obj, mgError *err) {
  for (int i = 0; i < n; i++) {
    char key[MG_STATE_KEY_MAX];
    snprintf(key, sizeof key, "%s%s", prefix, fields[i].name);
    mgStateLine *l = mgStateDoc_unique(doc, key, err);
    const char *bad;
    if (!l) return -1;
    if (mgState_readValues(l->val, &fields[i], 1, nbits, obj, &bad) != 0)
      return mgStateDoc_error(doc, l->lineno, err, "bad value for '%s' (expected %s)", key,
                              fields[i].type == MG_STATE_CHROM
                                  ? "chromosome bits of the run's length"
                              : fields[i].type == MG_STATE_RNG ? "4 non-zero 16-digit hex words"
                                                               : "numbers in range");
  }
  return 0;
}

int mgStateDoc_lineOf(const mgStateDoc *doc, const char *key) {
  int line = doc->last_line;
  for (int i = 0; i < doc->n; i++)
    if (strcmp(doc->lines[i].key, key) == 0) line = doc->lines[i].lineno;
  return line;
}

int mgState_readState(mgStateDoc *doc, const char *prefix, const mgStateField *fields, int n,
                      int nbits, void *obj, size_t size, size_t generation_off, size_t total_off,
                      mgError *err) {
  unsigned char *tmp = malloc(size);
  if (!tmp) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  memcpy(tmp, obj, size);
  int rc = mgState_read(doc, prefix, fields, n, nbits, tmp, err);
  int generation, total;
  memcpy(&generation, tmp + generation_off, sizeof generation);
  memcpy(&total, tmp + total_off, sizeof total);
  if (rc == 0 && generation > total) {
    char key[MG_STATE_TOKEN_MAX];
    snprintf(key, sizeof key, "%sgeneration", prefix);
    rc = mgState_fail(doc, key, "beyond the run's generation budget", err);
  }
  if (rc == 0) memcpy(obj, tmp, size);
  free(tmp);
  return rc;
}

int mgState_fail(const mgStateDoc *doc, const char *key, const char *msg, mgError *err) {
  return mgStateDoc_error(doc, mgStateDoc_lineOf(doc, key), err, "%s: %s", key, msg);
}

int mgStateDoc_checkUsed(const mgStateDoc *doc, mgError *err) {
  for (int i = 0; i < doc->n; i++)
    if (!doc->lines[i].used)
      return mgStateDoc_error(doc, doc->lines[i].lineno, err, "unknown entry '%s'",
                              doc->lines[i].key);
  return 0;
}

/* ------------------------------------------------------------ reading */

/* "<magic> <version>" on the first line */
static int checkMagic(const mgStateDoc *doc, const char *line, const char *magic,
                      const char *what, int version, mgError *err) {
  size_t m = strlen(magic);
  long v;
  if (strncmp(line, magic, m) != 0 || line[m] != ' ')
    return mgStateDoc_error(doc, 1, err, "not a microga %s", what);
  if (mgState_parseLong(line + m + 1, 0, LONG_MAX, &v) != 0)
    return mgStateDoc_error(doc, 1, err, "bad %s version '%s'", what, line + m + 1);
  if (v != version)
    return mgStateDoc_error(doc, 1, err, "%s format version %s; this microga reads version %d only",
                            what, line + m + 1, version);
  return 0;
}

static mgStateLine *addLine(mgStateDoc *doc, int *cap, mgError *err) {
  if (doc->n == *cap) {
    int ncap = *cap ? 2 * *cap : 64;
    mgStateLine *l = realloc(doc->lines, sizeof *l * (size_t)ncap);
    if (!l) {
      mgError_set(err, MG_EXIT_RUNTIME, "out of memory (%s)", doc->path);
      return NULL;
    }
    doc->lines = l;
    *cap = ncap;
  }
  return &doc->lines[doc->n++];
}

int mgStateDoc_parse(mgStateDoc *doc, const char *path, char *text, size_t len,
                     const char *magic, const char *what, int version, mgError *err) {
  memset(doc, 0, sizeof *doc);
  doc->path = path;
  doc->text = text;
  /* the whole length read, not strlen: a NUL byte would hide the rest */
  if (memchr(text, '\0', len) != NULL)
    return mgStateDoc_error(doc, 1, err, "not a text file (NUL byte at offset %zu)",
                            (size_t)((const char *)memchr(text, '\0', len) - text));
  int cap = 0, lineno = 0;
  uint64_t h = MG_FNV1A64_OFFSET; /* over the bytes before the current line */
  for (char *p = text; *p;) {
    char *nl = strchr(p, '\n');
    if (strncmp(p, MG_STATE_CHECKSUM_KEY " ", strlen(MG_STATE_CHECKSUM_KEY) + 1) == 0)
      doc->checksum_of = h;
    h = mgFnv1a64(h, p, nl ? (size_t)(nl - p) + 1 : strlen(p));
    if (nl) *nl = '\0';
    char *line = p;
    p = nl ? nl + 1 : p + strlen(p);
    if (++lineno == 1) {
      if (checkMagic(doc, line, magic, what, version, err) != 0) return -1;
      continue;
    }
    if (line[0] == '\0' || line[0] == '#') continue;
    mgStateLine *d = addLine(doc, &cap, err);
    if (!d) return -1;
    char *sp = strchr(line, ' ');
    d->key = line;
    d->val = sp ? sp + 1 : line + strlen(line);
    if (sp) *sp = '\0';
    d->lineno = lineno;
    d->used = 0;
  }
  if (lineno == 0) return mgStateDoc_error(doc, 1, err, "empty file, not a %s", what);
  if (doc->n == 0 || strcmp(doc->lines[doc->n - 1].key, "end") != 0 ||
      doc->lines[doc->n - 1].val[0])
    return mgStateDoc_error(doc, lineno, err, "truncated %s (no 'end' line)", what);
  doc->last_line = doc->lines[doc->n - 1].lineno;
  doc->n--; /* "end" is not an entry */
  return 0;
}

int mgStateDoc_checkChecksum(mgStateDoc *doc, mgError *err) {
  mgStateLine *l = doc->n > 0 ? &doc->lines[doc->n - 1] : NULL;
  uint64_t want;
  if (!l || strcmp(l->key, MG_STATE_CHECKSUM_KEY) != 0)
    return mgStateDoc_error(doc, doc->last_line, err, "no checksum line before 'end'");
  l->used = 1;
  if (mgState_parseHex64(l->val, &want) != 0 || want != doc->checksum_of)
    return mgStateDoc_error(doc, l->lineno, err, "checksum mismatch");
  return 0;
}

void mgState_writeChecksum(FILE *fp, const void *body, size_t len) {
  fprintf(fp, "%s %016llx\nend\n", MG_STATE_CHECKSUM_KEY,
          (unsigned long long)mgFnv1a64(MG_FNV1A64_OFFSET, body, len));
}

void mgStateDoc_free(mgStateDoc *doc) {
  free(doc->text);
  free(doc->lines);
  doc->text = NULL;
  doc->lines = NULL;
  doc->n = 0;
}
