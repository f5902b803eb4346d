/* Shared pieces of the libFuzzer harnesses in this directory.
 *
 * Each fuzz_<target>.c defines LLVMFuzzerTestOneInput for one reader. The
 * same file links either with libFuzzer (clang, MICROGA_FUZZ=ON, see
 * scripts/fuzz) or with fuzz_replay.c, a plain main() that feeds files to
 * it, so every regression and corpus input also runs in the normal build.
 *
 * Harness rules: no leaks, no writes outside memory (in-memory files come
 * from memfd_create), deterministic for a given input. A broken contract
 * (a reader that succeeds with nonsense, or fails without "src:line:")
 * aborts, which both libFuzzer and the replay driver report as a crash. */
#ifndef MICROGA_TESTS_FUZZ_H
#define MICROGA_TESTS_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "microga/common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* abort with the broken expression: libFuzzer keeps the input as a crash */
#define FUZZ_CHECK(cond)                                                        \
  do {                                                                          \
    if (!(cond)) {                                                              \
      fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      abort();                                                                  \
    }                                                                           \
  } while (0)

/* as FUZZ_CHECK, showing the reader's message when it fails */
#define FUZZ_CHECK_ERR(cond, err)                                               \
  do {                                                                          \
    if (!(cond)) fprintf(stderr, "reader said: [%s]\n", (err)->msg);            \
    FUZZ_CHECK(cond);                                                           \
  } while (0)

/* the input as a NUL-terminated malloc'd string (the text readers take C
 * strings; an embedded NUL simply ends the text early) */
static inline char *fuzz_text(const uint8_t *data, size_t size) {
  char *s = malloc(size + 1);
  FUZZ_CHECK(s != NULL);
  if (size) memcpy(s, data, size);
  s[size] = '\0';
  return s;
}

/* a failed read must say where: "src:line: message" with line >= 1, or
 * "src: message" for whole-file problems, and an input exit status */
static inline void fuzz_checkError(const mgError *err, const char *src) {
  size_t n = strlen(src);
  FUZZ_CHECK_ERR(err->status == MG_EXIT_INPUT || err->status == MG_EXIT_RUNTIME, err);
  FUZZ_CHECK_ERR(strncmp(err->msg, src, n) == 0 && err->msg[n] == ':', err);
  FUZZ_CHECK_ERR(strlen(err->msg) > n + 2, err);
  FUZZ_CHECK_ERR(strchr(err->msg, '\n') == NULL, err);
}

#endif
