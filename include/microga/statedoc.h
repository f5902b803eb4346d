/* State documents: the versioned key/value text format that run state is
 * saved in (the checkpoint file, each optimiser's own fields), and its
 * reader. It sits below every module that saves state and knows nothing
 * of what the keys mean.
 *
 *   <magic> <version>          first line
 *   # comment                  ignored, as are empty lines
 *   key value value ...        one entry a line, values separated by spaces
 *   checksum 84c3f1e2a9b07d56  optional: FNV-1a 64 of every byte before this line
 *   end                        last line: a document without it is truncated
 *
 * A struct is saved through a field table (mgStateField), one row per
 * struct field; mgState_write writes one line per row and mgState_read
 * reads each back, so a new field needs one table row and nothing else.
 * Doubles are written with %.17g (they read back to the same bits), an RNG
 * as its 4 state words in hex, a chromosome as its '0'/'1' characters.
 *
 * Every flaw is MG_EXIT_INPUT "path:line: message", never a crash. */
#ifndef MICROGA_STATEDOC_H
#define MICROGA_STATEDOC_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "microga/common.h"
#include "microga/plan.h"
#include "microga/rng.h"

#define MG_STATE_TOKEN_MAX (MG_CHROM_MAX + 64) /* the longest value: a chromosome */
#define MG_STATE_CHECKSUM_KEY "checksum"

typedef enum mgStateType {
  MG_STATE_INT,        /* int, decimal, within [min, max] */
  MG_STATE_LONG,       /* long, decimal, within [min, max] */
  MG_STATE_DOUBLE,     /* double, %.17g (exact round trip), finite */
  MG_STATE_DOUBLE_ANY, /* the same, inf and nan allowed */
  MG_STATE_RNG,        /* mgRng, its 4 state words in hex, not all zero */
  MG_STATE_CHROM       /* mgChromosome, '0'/'1' characters, exactly the run's bit count */
} mgStateType;

typedef struct mgStateField {
  const char *name; /* key in the file, after the caller's prefix */
  mgStateType type;
  size_t offset;    /* offsetof the field in its struct */
  int count;        /* array length; 1 for a scalar */
  long min, max;    /* MG_STATE_INT / MG_STATE_LONG: allowed values */
} mgStateField;

/* one entry: key and values point into the document's text */
typedef struct mgStateLine {
  char *key;  /* NUL-terminated */
  char *val;  /* the rest of the line after one space ("" when none) */
  int lineno; /* 1-based */
  int used;   /* read by some entry; an unused line is an unknown entry */
} mgStateLine;

typedef struct mgStateDoc {
  const char *path;   /* for messages; not owned */
  char *text;         /* owned; split into lines in place */
  mgStateLine *lines; /* entries, without the magic and "end" lines */
  int n;
  int last_line;      /* line number of "end" */
  uint64_t checksum_of; /* FNV-1a 64 of the bytes before the last "checksum" line */
} mgStateDoc;

/* takes text (len bytes, malloc'ed, NUL-terminated at len) into doc and
 * splits it into entries; checks that it is text (no NUL byte), that the
 * first line is "<magic> <version>" and that the last is "end"; what
 * names the kind of document in messages ("checkpoint"). doc must be
 * mgStateDoc_free'd whatever the result */
int mgStateDoc_parse(mgStateDoc *doc, const char *path, char *text, size_t len,
                     const char *magic, const char *what, int version, mgError *err);
void mgStateDoc_free(mgStateDoc *doc);
/* requires the last entry to be "checksum <16 hex digits>" matching the
 * bytes before it: "path:line: checksum mismatch" otherwise. Call it
 * before using any entry: a hand-edited document is refused whole */
int mgStateDoc_checkChecksum(mgStateDoc *doc, mgError *err);
/* writes body (len bytes, the whole document before it), then its
 * "checksum" and "end" lines */
void mgState_writeChecksum(FILE *fp, const void *body, size_t len);
/* "path:line: message" (MG_EXIT_INPUT); returns -1 */
int mgStateDoc_error(const mgStateDoc *doc, int line, mgError *err, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* the one entry with key, marked used; NULL (err set) when missing or repeated */
mgStateLine *mgStateDoc_unique(mgStateDoc *doc, const char *key, mgError *err);
/* the line of key's entry (its last one), else the "end" line */
int mgStateDoc_lineOf(const mgStateDoc *doc, const char *key);
/* an error at the first entry no reader used ("unknown entry"), else 0 */
int mgStateDoc_checkUsed(const mgStateDoc *doc, mgError *err);

/* writes one line "<prefix><name> v1 v2 ..." per field of obj */
void mgState_write(FILE *fp, const char *prefix, const mgStateField *fields, int n,
                   const void *obj);
/* writes " v1 v2 ..." for every field of the table (one line's values) */
void mgState_writeValues(FILE *fp, const mgStateField *fields, int n, const void *obj);
/* reads every field of the table from doc into obj; each key must appear
 * exactly once, chromosomes must have nbits bits */
int mgState_read(mgStateDoc *doc, const char *prefix, const mgStateField *fields, int n,
                 int nbits, void *obj, mgError *err);
/* reads every field of the table from one line's values, which must hold
 * exactly those values; -1 with *bad = the field that failed */
int mgState_readValues(const char *vals, const mgStateField *fields, int n, int nbits, void *obj,
                       const char **bad);
/* an optimiser state's load: mgState_read into a copy of the size-byte obj,
 * which takes the values only when every one parsed and the int at
 * generation_off (generations done) is within the int at total_off (the
 * budget); obj is unchanged on error */
int mgState_readState(mgStateDoc *doc, const char *prefix, const mgStateField *fields, int n,
                      int nbits, void *obj, size_t size, size_t generation_off, size_t total_off,
                      mgError *err);
/* a value that parsed but does not fit the run: "path:line: <key>: msg"
 * (MG_EXIT_INPUT) at the line of key; returns -1 */
int mgState_fail(const mgStateDoc *doc, const char *key, const char *msg, mgError *err);

/* single values, for entries that are not a field table */
/* the next space-separated token of *p into tok: its length, 0 at the
 * end of the values, -1 when longer than size - 1 */
int mgState_nextToken(const char **p, char *tok, size_t size);
int mgState_parseLong(const char *tok, long min, long max, long *out);
int mgState_parseDouble(const char *tok, int finite, double *out);
int mgState_parseHex64(const char *tok, uint64_t *out); /* exactly 16 lowercase hex digits */
/* "key text\n" with '\' and newline escaped as \\ and \n */
void mgState_writeString(FILE *fp, const char *key, const char *s);
/* the inverse of the escaping; -1 on a bad escape or when out is too small */
int mgState_readString(const char *in, char *out, size_t size);

#endif
