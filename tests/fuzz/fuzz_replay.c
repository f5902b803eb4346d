/* Replay driver: a plain main() for the libFuzzer harnesses, so that every
 * kept input runs through the same LLVMFuzzerTestOneInput in the normal
 * (gcc, optionally sanitized) build, without clang or libFuzzer.
 *
 *   fuzz_replay_<target> [FILE|DIR]...
 *
 * Each argument is an input file or a directory of them (not recursive,
 * dot files skipped). Without arguments it replays the directories named
 * at build time (FUZZ_REPLAY_DIRS, colon-separated: the target's seed
 * corpus and its crash regressions). A harness that crashes or aborts
 * takes the driver down with it, which fails the test; finding no input
 * at all fails it too, so a moved corpus cannot pass silently. */
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz.h"

/* the harness's optional one-time set-up, as libFuzzer calls it */
__attribute__((weak)) int LLVMFuzzerInitialize(int *argc, char ***argv);

/* the input files must stay small: a corpus entry is a few kB */
#define FUZZ_INPUT_MAX (1u << 20) /* bytes */

static int runFile(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    fprintf(stderr, "%s: cannot open: %s\n", path, strerror(errno));
    return -1;
  }
  uint8_t *buf = malloc(FUZZ_INPUT_MAX);
  if (!buf) {
    fclose(fp);
    return -1;
  }
  size_t n = fread(buf, 1, FUZZ_INPUT_MAX, fp);
  int too_big = n == FUZZ_INPUT_MAX && fgetc(fp) != EOF;
  fclose(fp);
  if (too_big) {
    fprintf(stderr, "%s: larger than %u bytes\n", path, FUZZ_INPUT_MAX);
    free(buf);
    return -1;
  }
  /* an exact-size copy, so ASan catches a read past the input's end */
  uint8_t *exact = malloc(n ? n : 1);
  if (!exact) {
    free(buf);
    return -1;
  }
  memcpy(exact, buf, n);
  free(buf);
  LLVMFuzzerTestOneInput(exact, n);
  free(exact);
  return 0;
}

static int cmpNames(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* runs every file in dir in name order; returns how many, or -1 */
static int runDir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) {
    fprintf(stderr, "%s: cannot open: %s\n", dir, strerror(errno));
    return -1;
  }
  char **names = NULL;
  size_t n = 0, cap = 0;
  for (struct dirent *e; (e = readdir(d));) {
    if (e->d_name[0] == '.') continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 64;
      char **grown = realloc(names, cap * sizeof *grown);
      if (!grown) break;
      names = grown;
    }
    names[n] = strdup(e->d_name);
    if (names[n]) n++;
  }
  closedir(d);
  if (n) qsort(names, n, sizeof *names, cmpNames);
  int count = 0;
  for (size_t i = 0; i < n; i++) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    struct stat st;
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
      if (runFile(path) != 0) count = -1;
      else if (count >= 0) count++;
    }
    free(names[i]);
  }
  free(names);
  return count;
}

static int runArg(const char *arg) {
  struct stat st;
  if (stat(arg, &st) != 0) {
    fprintf(stderr, "%s: %s\n", arg, strerror(errno));
    return -1;
  }
  if (S_ISDIR(st.st_mode)) {
    int n = runDir(arg);
    if (n >= 0) printf("%s: %d inputs\n", arg, n);
    return n;
  }
  return runFile(arg) == 0 ? 1 : -1;
}

int main(int argc, char **argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  int total = 0, failed = 0;
  if (argc > 1) {
    for (int i = 1; i < argc; i++) {
      int n = runArg(argv[i]);
      if (n < 0) failed = 1;
      else total += n;
    }
  } else {
#ifdef FUZZ_REPLAY_DIRS
    char dirs[8192];
    snprintf(dirs, sizeof dirs, "%s", FUZZ_REPLAY_DIRS);
    for (char *save = NULL, *d = strtok_r(dirs, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
      struct stat st;
      if (stat(d, &st) != 0) continue; /* a target may have no regressions yet */
      int n = runArg(d);
      if (n < 0) failed = 1;
      else total += n;
    }
#endif
  }
  printf("replayed %d inputs\n", total);
  if (failed) return 1;
  if (total == 0) {
    fprintf(stderr, "no inputs to replay\n");
    return 1;
  }
  return 0;
}
