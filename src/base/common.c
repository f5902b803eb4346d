/* Error reporting, atomic file output, whole-file input and JSON strings
 * (see include/microga/common.h). */
#include "microga/common.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

double mgClock_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int mgError_set(mgError *err, int status, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = status;
  }
  return -1;
}

int mgAtomicFile_open(mgAtomicFile *af, const char *path, mgError *err) {
  memset(af, 0, sizeof *af);
  if (strlen(path) >= sizeof af->path)
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: path too long", path);
  snprintf(af->path, sizeof af->path, "%s", path);
  /* renaming over a device, FIFO or socket would replace the node (as root,
   * -o /dev/null would delete /dev/null): only regular files are written.
   * A symlink to a regular file is replaced by the new file, not followed */
  struct stat st;
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot write: %s", path,
                       S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file");
  /* a name nobody can predict, created with O_EXCL: a symlink planted
   * under any name in the directory is never followed. mkstemp makes the
   * file 0600; the output gets the mode fopen would have given it */
  snprintf(af->tmp, sizeof af->tmp, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(af->tmp);
  if (fd < 0) {
    int e = errno;
    af->tmp[0] = '\0';
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot write: %s", path, strerror(e));
  }
  mode_t mask = umask(0);
  umask(mask);
  af->fp = fchmod(fd, 0666 & ~mask) == 0 ? fdopen(fd, "w") : NULL;
  if (!af->fp) {
    int e = errno;
    close(fd);
    unlink(af->tmp);
    af->tmp[0] = '\0';
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot write: %s", path, strerror(e));
  }
  return 0;
}

/* a failed buffered write's errno is gone with the stream's error flag,
 * which a checkpoint's size decides; one byte more at the (discarded)
 * temporary file's end meets the same full disk or size limit again */
static int lostWriteErrno(int fd) {
  errno = 0;
  if (lseek(fd, 0, SEEK_END) >= 0 && write(fd, "", 1) < 0 && errno) return errno;
  return EIO;
}

int mgAtomicFile_commit(mgAtomicFile *af, mgError *err) {
  if (!af->fp) return mgError_set(err, MG_EXIT_RUNTIME, "%s: not open", af->path);
  /* the first failure wins: an earlier write's error is sticky (ferror), a
   * full disk may show only at fflush, a network or quota error only at
   * fsync or close; each keeps its own errno for the message */
  int e = 0;
  errno = 0;
  if (fflush(af->fp) != 0) e = errno ? errno : EIO;
  else if (ferror(af->fp)) e = lostWriteErrno(fileno(af->fp));
  else if (fsync(fileno(af->fp)) != 0) e = errno;
  if (fclose(af->fp) != 0 && !e) e = errno ? errno : EIO;
  af->fp = NULL;
  if (!e && rename(af->tmp, af->path) != 0) e = errno;
  int failed = e != 0;
  if (failed) {
    unlink(af->tmp);
    af->tmp[0] = '\0';
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: write failed: %s", af->path, strerror(e));
  }
  af->tmp[0] = '\0';
  return 0;
}

void mgAtomicFile_abort(mgAtomicFile *af) {
  if (af->fp) fclose(af->fp);
  af->fp = NULL;
  if (af->tmp[0]) unlink(af->tmp);
  af->tmp[0] = '\0';
}

int mgFile_writeAtomic(const char *path, const void *data, size_t len, mgError *err) {
  mgAtomicFile af;
  if (mgAtomicFile_open(&af, path, err) != 0) return -1;
  if (len && fwrite(data, 1, len, af.fp) != len) {
    int e = errno;
    mgAtomicFile_abort(&af);
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: write failed: %s", path, strerror(e));
  }
  return mgAtomicFile_commit(&af, err);
}

/* opens path for reading only when it is a regular file: a FIFO would
 * block until someone writes to it and a device may never end (/dev/zero),
 * so both are refused before they are read. The file is stat'ed before it
 * is opened (no device is ever opened) and again after, without blocking,
 * in case the name was swapped for a FIFO in between. */
static int refuseIrregular(const char *path, const struct stat *st, mgError *err) {
  if (S_ISDIR(st->st_mode)) return mgError_set(err, MG_EXIT_INPUT, "%s: is a directory", path);
  if (!S_ISREG(st->st_mode))
    return mgError_set(err, MG_EXIT_INPUT, "%s: not a regular file (a FIFO, device or socket)",
                       path);
  return 0;
}

static FILE *openRegular(const char *path, struct stat *st, mgError *err) {
  if (stat(path, st) != 0) {
    mgError_set(err, MG_EXIT_INPUT, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  if (refuseIrregular(path, st, err) != 0) return NULL;
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    mgError_set(err, MG_EXIT_INPUT, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  FILE *fp = NULL;
  if (fstat(fd, st) != 0)
    mgError_set(err, MG_EXIT_INPUT, "%s: cannot open: %s", path, strerror(errno));
  else if (refuseIrregular(path, st, err) == 0 && !(fp = fdopen(fd, "rb")))
    mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot open: %s", path, strerror(errno));
  if (!fp) close(fd);
  return fp;
}

int mgFile_read(const char *path, size_t max_bytes, char **out, size_t *len, mgError *err) {
  *out = NULL;
  if (len) *len = 0;
  struct stat st;
  FILE *fp = openRegular(path, &st, err);
  if (!fp) return -1;
  if ((unsigned long long)st.st_size > max_bytes) {
    fclose(fp);
    return mgError_set(err, MG_EXIT_INPUT, "%s: file too large (%lld bytes, limit %zu)", path,
                       (long long)st.st_size, max_bytes);
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap + 1);
  if (!buf) {
    fclose(fp);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  }
  for (;;) {
    if (n == cap) {
      int c = cap >= max_bytes ? fgetc(fp) : 0;
      if (c == EOF) break; /* exactly max_bytes long */
      if (cap >= max_bytes) {
        free(buf);
        fclose(fp);
        return mgError_set(err, MG_EXIT_INPUT, "%s: file too large (limit %zu bytes)", path,
                           max_bytes);
      }
      cap = cap * 2 > max_bytes ? max_bytes : cap * 2;
      char *nb = realloc(buf, cap + 1);
      if (!nb) {
        free(buf);
        fclose(fp);
        return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
      }
      buf = nb;
    }
    size_t got = fread(buf + n, 1, cap - n, fp);
    n += got;
    if (got == 0) break;
  }
  int bad = ferror(fp);
  fclose(fp);
  if (bad) {
    free(buf);
    return mgError_set(err, MG_EXIT_INPUT, "%s: read error", path);
  }
  buf[n] = '\0';
  *out = buf;
  if (len) *len = n;
  return 0;
}

/* length of the valid UTF-8 sequence at s, or 0 when it is not one */
static int utf8Length(const unsigned char *s) {
  int len = s[0] < 0x80 ? 1 : (s[0] & 0xe0) == 0xc0 ? 2 : (s[0] & 0xf0) == 0xe0 ? 3
                          : (s[0] & 0xf8) == 0xf0 ? 4 : 0;
  if (len == 0 || (len == 2 && s[0] < 0xc2) || (len == 4 && s[0] > 0xf4)) return 0;
  for (int i = 1; i < len; i++)
    if ((s[i] & 0xc0) != 0x80) return 0;
  /* overlong 3- and 4-byte forms and UTF-16 surrogates are not UTF-8 */
  if (len == 3 && ((s[0] == 0xe0 && s[1] < 0xa0) || (s[0] == 0xed && s[1] >= 0xa0))) return 0;
  if (len == 4 && ((s[0] == 0xf0 && s[1] < 0x90) || (s[0] == 0xf4 && s[1] >= 0x90))) return 0;
  return len;
}

void mgJson_string(FILE *fp, const char *s) {
  if (!s) {
    fputs("null", fp);
    return;
  }
  fputc('"', fp);
  const unsigned char *p = (const unsigned char *)s;
  while (*p) {
    if (*p == '"' || *p == '\\') {
      fprintf(fp, "\\%c", *p++);
    } else if (*p < 0x20) {
      fprintf(fp, "\\u%04x", *p++);
    } else {
      int len = utf8Length(p);
      if (len == 0) {
        fputs("\\ufffd", fp);
        p++;
      } else if (len == 3 && p[0] == 0xe2 && p[1] == 0x80 && (p[2] == 0xa8 || p[2] == 0xa9)) {
        /* U+2028, U+2029: valid JSON, but line breaks to JavaScript */
        fprintf(fp, "\\u%04x", 0x2028 + (p[2] - 0xa8));
        p += 3;
      } else {
        fwrite(p, 1, (size_t)len, fp);
        p += len;
      }
    }
  }
  fputc('"', fp);
}
