/* Out of memory in the readers: for every N, the Nth allocation of the
 * world loader (maze2, its included models, libxml2's own allocations
 * too), the plan reader, the chromosome reader and the checkpoint reader
 * fails (tests/fail_alloc.h). Each either gives an error with status
 * MG_EXIT_RUNTIME and a message, or (an allocation it can do without)
 * the same result as with memory (the world's obstacles, robot, start and
 * goal; the plan and chromosome bit for bit; a checkpoint that loads);
 * never a crash, and under ASan no leak.
 * The loop ends at the first N past the reader's last allocation. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "fail_alloc.h"
#include "microga/checkpoint.h"
#include "microga/plan.h"
#include "microga/world.h"

typedef int (*Reader)(const char *path, void **out, mgError *err);
/* 1 when two results of a reader are the same */
typedef int (*Same)(const void *a, const void *b);

static int readWorld(const char *path, void **out, mgError *err) {
  return mgWorld_load(path, (mgWorld **)out, err);
}
static void freeWorld(void *p) { mgWorld_free(p); }
static int sameWorld(const void *pa, const void *pb) {
  const mgWorld *a = pa, *b = pb;
  return a->nobstacles == b->nobstacles && a->robot.nlinks == b->robot.nlinks &&
         memcmp(a->goal, b->goal, sizeof a->goal) == 0 &&
         memcmp(a->start_xyzrpy, b->start_xyzrpy, sizeof a->start_xyzrpy) == 0 &&
         a->robot.bounding_radius_m == b->robot.bounding_radius_m &&
         memcmp(a->obstacles, b->obstacles, sizeof *a->obstacles * (size_t)a->nobstacles) == 0;
}
static int samePlan(const void *pa, const void *pb) {
  const mgPlan *a = pa, *b = pb;
  int same = a->n == b->n;
  for (int i = 0; same && i < a->n; i++)
    same = a->cmd[i].type == b->cmd[i].type && a->cmd[i].value == b->cmd[i].value;
  return same;
}
static int sameChromosome(const void *pa, const void *pb) {
  const mgChromosome *a = pa, *b = pb;
  return a->nbits == b->nbits && memcmp(a->bit, b->bit, (size_t)a->nbits) == 0;
}

static int readPlan(const char *path, void **out, mgError *err) {
  mgPlan *plan = malloc(sizeof *plan);
  if (!plan) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (test)");
  if (mgPlan_read(path, plan, err) != 0) {
    free(plan);
    return -1;
  }
  *out = plan;
  return 0;
}

static int readChromosome(const char *path, void **out, mgError *err) {
  mgChromosome *c = malloc(sizeof *c);
  if (!c) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (test)");
  if (mgChromosome_read(path, c, err) != 0) {
    free(c);
    return -1;
  }
  *out = c;
  return 0;
}

static int readCheckpoint(const char *path, void **out, mgError *err) {
  return mgCheckpoint_read(path, (mgCheckpoint **)out, err);
}
static void freeCheckpoint(void *p) { mgCheckpoint_free(p); }
static int sameCheckpoint(const void *a, const void *b) { return a != NULL && b != NULL; }

/* N = 1, 2, ... until the reader makes fewer than N allocations */
static long failEach(const char *what, const char *path, Reader read, Same same,
                     void (*release)(void *)) {
  mgError err = {0};
  void *ok = NULL;
  ENSURE(read(path, &ok, &err) == 0);
  long n = 1, errors = 0;
  for (;; n++) {
    void *got = NULL;
    memset(&err, 0, sizeof err);
    failAlloc_arm(n);
    int rc = read(path, &got, &err);
    long seen = failAlloc_disarm();
    if (rc != 0) {
      if (err.status != MG_EXIT_RUNTIME || !strstr(err.msg, "memory")) {
        fprintf(stderr, "%s: allocation %ld failed: status %d, '%s'\n", what, n, err.status,
                err.msg);
        ENSURE(!"an allocation failure is MG_EXIT_RUNTIME 'out of memory'");
      }
      errors++;
    } else {
      if (!same(ok, got)) fprintf(stderr, "%s: allocation %ld failed: a different result\n", what, n);
      ENSURE(same(ok, got));
      release(got);
    }
    if (seen < n) break;
  }
  release(ok);
  printf("%s: %ld allocations, %ld of them failed into an error\n", what, n - 1, errors);
  ENSURE(errors > 0);
  return n - 1;
}

int main(int argc, char **argv) {
  failAlloc_setup();
  const char *src = getenv("MICROGA_SOURCE_DIR");
  ENSURE(src != NULL);
  const char *tmp = getenv("TMPDIR");
  char world[4096], dir[4096], plan[4200], chrom[4200];
  snprintf(world, sizeof world, "%s/worlds/maze2.world", src);
  snprintf(dir, sizeof dir, "%s/microga-oom-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  ENSURE(mkdtemp(dir) != NULL);
  snprintf(plan, sizeof plan, "%s/p.plan", dir);
  snprintf(chrom, sizeof chrom, "%s/c.chromosome", dir);
  FILE *fp = fopen(plan, "w");
  ENSURE(fp && fputs("turn 10\nadvance 20 # cm\nturn -5\nadvance 3\n", fp) >= 0 && fclose(fp) == 0);
  fp = fopen(chrom, "w");
  ENSURE(fp != NULL);
  for (int i = 0; i < 144; i++) fputc('0' + (i % 3 == 0), fp);
  ENSURE(fputc('\n', fp) != EOF && fclose(fp) == 0);
  failEach("world", world, readWorld, sameWorld, freeWorld);
  failEach("plan", plan, readPlan, samePlan, free);
  failEach("chromosome", chrom, readChromosome, sameChromosome, free);
  /* a checkpoint a run wrote (tests/oom.cmake passes its path) */
  if (argc > 1) failEach("checkpoint", argv[1], readCheckpoint, sameCheckpoint, freeCheckpoint);
  unlink(plan);
  unlink(chrom);
  rmdir(dir);
  return 0;
}
