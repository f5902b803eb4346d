/* Shared error reporting, exit codes and atomic file output.
 *
 * Every fallible function returns 0 on success and -1 on failure, filling an
 * mgError with one line of text ("file:line: message" for anything a user
 * wrote) and the exit status main() should use. Nothing below main() exits. */
#ifndef MICROGA_COMMON_H
#define MICROGA_COMMON_H

#include <stddef.h>
#include <stdio.h>

/* angles: microga's files and messages use degrees, ODE and the maths radians */
#define MG_PI 3.14159265358979323846
#define MG_DEG_PER_RAD (180.0 / MG_PI)
#define MG_RAD_PER_DEG (MG_PI / 180.0)

/* SDF's default collide_bitmask: a geometry collides with every other */
#define MG_COLLIDE_BITMASK_ALL 0xffffu

/* exit statuses of the command line (README: Exit statuses; docs/microga.1) */
enum {
  MG_EXIT_OK = 0,
  MG_EXIT_RUNTIME = 1, /* runtime failure: I/O, simulation, out of memory */
  MG_EXIT_USAGE = 2,   /* bad command line */
  MG_EXIT_INPUT = 3,   /* bad input file */
  MG_EXIT_REGRESSION = 4 /* `batch --expect` / `--expect-reach`: results changed */
};

typedef struct mgError {
  int status;     /* one of MG_EXIT_*; 0 while no error is set */
  char msg[1024]; /* one line, no trailing newline */
} mgError;

/* fills err (when not NULL) and returns -1, so callers can `return mgError_set(...)` */
int mgError_set(mgError *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* atomic output: write to a new "<path>.tmp.XXXXXX" (mkstemp: an unpredictable
 * name, created exclusively, so no planted symlink is followed), then fsync
 * and rename over path, so readers see the old file or the whole new one,
 * never half of it. A symlink at path itself is replaced, not followed. */
typedef struct mgAtomicFile {
  FILE *fp;         /* write here between open and commit */
  char path[4096];  /* final name */
  char tmp[4200];   /* temporary name in the same directory */
} mgAtomicFile;

int mgAtomicFile_open(mgAtomicFile *af, const char *path, mgError *err);
/* flushes, checks for write errors, renames; closes in every case */
int mgAtomicFile_commit(mgAtomicFile *af, mgError *err);
/* closes and removes the temporary file; safe after a failed open */
void mgAtomicFile_abort(mgAtomicFile *af);
/* whole-buffer convenience wrapper around the three calls above */
int mgFile_writeAtomic(const char *path, const void *data, size_t len, mgError *err);

/* reads a whole file into a NUL-terminated malloc'd buffer of at most
 * max_bytes; errors (missing, directory, too large) use MG_EXIT_INPUT */
int mgFile_read(const char *path, size_t max_bytes, char **out, size_t *len, mgError *err);

/* seconds on the monotonic clock (CLOCK_MONOTONIC): for intervals only,
 * never a time of day */
double mgClock_seconds(void);

/* writes s as a JSON string literal, or null for NULL: quotes, backslash
 * and control characters escaped, and every byte that is not part of a
 * valid UTF-8 sequence written as U+FFFD, so the output is always valid
 * UTF-8 JSON whatever s holds (a file name, an echoed input line) */
void mgJson_string(FILE *fp, const char *s);
/* the UTF-8 byte order mark some editors and spreadsheets start a text file
 * with; the readers of plans, chromosomes and batch.csv skip it */
#define MG_UTF8_BOM "\xef\xbb\xbf"

#endif
