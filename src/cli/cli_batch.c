/* `microga batch`: many optimiser runs, resumable, with statistics
 * (docs/batch.md).
 *
 *   parse options -> load each world once (hashes) -> run list in
 *   canonical order -> keep / resume / start each -> scheduler
 *   (cli_batch_sched.c; or the MPI dispatcher, cli_batch_mpi.c) ->
 *   batch.csv, batch.md, convergence.png (cli_batch_report.c) -> --expect
 *
 * Each run is a forked child that calls the run module (run.h) with the
 * batch's run options plus its world, seed, algorithm, --out, --quiet and
 * --jobs 1 (or `--resume DIR` where a checkpoint is there), so a batch run
 * is exactly the run a user would start by hand.
 * --jobs N runs N of them at once; one evaluation worker each keeps every
 * summary identical whatever N is.
 *
 * Kept runs: <dir>/batch.run holds the run's definition (version, world,
 * world and model hashes, seed, algorithm, canonical run options). A run
 * whose batch.run matches and whose summary.json is finished is kept; one
 * whose batch.run matches and that has a checkpoint is resumed; anything
 * else starts afresh (old outputs removed first).
 *
 * Signals: the stop signals (and SIGCHLD) are blocked for the whole batch;
 * the scheduler waits for them and forwards them to the runs
 * (cli_batch_sched.c). */
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_batch.h"
#include "microga/algorithms.h"
#include "microga/checkpoint.h"
#include "microga/hash.h"
#include "microga/run.h"
#include "microga/stop.h"
#include "microga/world.h"

/* ------------------------------------------------------------ options */

/* the seeds seen so far, for a duplicate check in O(1) each: open
 * addressing over a power-of-two table at most half full */
typedef struct SeedSet {
  uint64_t *slot;
  unsigned char *used;
  size_t mask;
} SeedSet;

static int seedSetInit(SeedSet *set, size_t n) {
  size_t size = 16;
  while (size < 2 * n) size *= 2;
  set->slot = malloc(sizeof *set->slot * size);
  set->used = calloc(size, 1);
  set->mask = size - 1;
  return set->slot && set->used ? 0 : -1;
}

/* 1 when s was in the set already (else adds it) */
static int seedSetAdd(SeedSet *set, uint64_t s) {
  size_t i = (size_t)(mgFnv1a64(MG_FNV1A64_OFFSET, &s, sizeof s) & set->mask);
  for (; set->used[i]; i = (i + 1) & set->mask)
    if (set->slot[i] == s) return 1;
  set->used[i] = 1;
  set->slot[i] = s;
  return 0;
}

/* "A-B[,C...]": each item a seed or an inclusive range; items parsed
 * once, so the list costs O(seeds) */
static int parseSeeds(const char *text, mgBatchOptions *o) {
  char *copy = strdup(text);
  if (!copy) return -1;
  int rc = 0, cap = 0;
  SeedSet set = {0};
  for (char *save = NULL, *item = strtok_r(copy, ",", &save); item && rc == 0;
       item = strtok_r(NULL, ",", &save)) {
    uint64_t a, b;
    char *dash = strchr(item, '-');
    if (dash) *dash = '\0';
    if (mgCli_seedValue(item, &a) != 0 || (dash && mgCli_seedValue(dash + 1, &b) != 0)) {
      fprintf(stderr, "microga: batch: --seeds expects A-B[,C...] of whole numbers, not '%s'\n", text);
      rc = -1;
      break;
    }
    if (!dash) b = a;
    if (b < a || b - a >= MG_BATCH_RUNS_MAX || o->nseeds + (b - a) >= MG_BATCH_RUNS_MAX) {
      fprintf(stderr, "microga: batch: --seeds range '%s' is empty or too long\n", text);
      rc = -1;
      break;
    }
    int need = o->nseeds + (int)(b - a) + 1;
    if (need > cap) {
      cap = need > 2 * cap ? need : 2 * cap;
      uint64_t *grown = realloc(o->seeds, sizeof *grown * (size_t)cap);
      SeedSet bigger = {0};
      if (!grown || seedSetInit(&bigger, (size_t)cap) != 0) {
        if (grown) o->seeds = grown;
        free(bigger.slot);
        free(bigger.used);
        rc = -1;
        break;
      }
      o->seeds = grown;
      for (int k = 0; k < o->nseeds; k++) seedSetAdd(&bigger, o->seeds[k]);
      free(set.slot);
      free(set.used);
      set = bigger;
    }
    for (uint64_t s = a;; s++) {
      if (seedSetAdd(&set, s)) {
        fprintf(stderr, "microga: batch: seed %llu given twice in --seeds\n", (unsigned long long)s);
        rc = -1;
        break;
      }
      o->seeds[o->nseeds++] = s;
      if (s == b) break;
    }
  }
  free(copy);
  free(set.slot);
  free(set.used);
  if (rc == 0 && o->nseeds == 0) {
    fprintf(stderr, "microga: batch: --seeds lists no seed\n");
    rc = -1;
  }
  return rc;
}

static int parseWorlds(char *text, mgBatchOptions *o) {
  for (char *save = NULL, *item = strtok_r(text, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
    mgBatchWorld *grown = realloc(o->worlds, sizeof *grown * (size_t)(o->nworlds + 1));
    if (!grown) return -1;
    o->worlds = grown;
    mgBatchWorld *w = &o->worlds[o->nworlds++];
    memset(w, 0, sizeof *w);
    w->arg = item;
    mgRun_worldName(item, w->name, sizeof w->name);
    for (int k = 0; k < o->nworlds - 1; k++)
      if (strcmp(o->worlds[k].name, w->name) == 0) {
        fputs("microga: batch: two worlds in --worlds are both named '", stderr);
        mgBatch_lineText(stderr, w->name);
        fputs("' (their run directories would collide)\n", stderr);
        return -1;
      }
  }
  if (o->nworlds == 0) {
    fprintf(stderr, "microga: batch: --worlds lists no world\n");
    return -1;
  }
  return 0;
}

static int parseAlgorithms(char *text, mgBatchOptions *o) {
  for (char *save = NULL, *item = strtok_r(text, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
    const char *name = strcmp(item, "microga") == 0 ? "microga" : strcmp(item, "paper") == 0 ? "paper" : NULL;
    if (!name) {
      fprintf(stderr, "microga: batch: --algorithms expects microga and/or paper, not '%s'\n", item);
      return -1;
    }
    for (int k = 0; k < o->nalgorithms; k++)
      if (strcmp(o->algorithms[k], name) == 0) {
        fprintf(stderr, "microga: batch: algorithm %s given twice in --algorithms\n", name);
        return -1;
      }
    o->algorithms[o->nalgorithms++] = name;
  }
  if (o->nalgorithms == 0) {
    fprintf(stderr, "microga: batch: --algorithms lists no algorithm\n");
    return -1;
  }
  return 0;
}

static int addPass(mgBatchOptions *o, const char *word) {
  if (o->npass >= MG_BATCH_PASS_MAX || strlen(word) >= sizeof o->pass_buf[0]) return -1;
  snprintf(o->pass_buf[o->npass++], sizeof o->pass_buf[0], "%s", word);
  return 0;
}

static void batchUsage(FILE *fp) {
  fputs("usage: microga batch --worlds W1,W2,... --seeds A-B[,C...] [--algorithms microga,paper]\n"
        "         [--generations N] [--cycle N] [--moves N] [--goal X,Y] [--tolerance R]\n"
        "         [--stop-at-goal] [--restart diversity|none] [--robust K] --out DIR [--jobs N]\n"
        "         [--quiet]\n"
        "         [--expect EXPECTED.csv] [--expect-reach N/M]\n"
        "Runs every world x seed x algorithm as `microga --world W --seed S --algorithm A\n"
        "[run options] --jobs 1 --quiet` into DIR/<algorithm>/<world>-<seed>/, keeps the\n"
        "finished runs of the same settings and worlds, resumes interrupted ones, and\n"
        "writes DIR/batch.csv (a row per run) and DIR/batch.md (per world and algorithm).\n"
        "  --worlds        world files, found as microga --world finds them (required)\n"
        "  --seeds         seeds and inclusive ranges, e.g. 0-9 or 1,5,10-12 (required)\n"
        "  --algorithms    microga, paper or both (default: microga)\n"
        "  --out DIR       the batch directory (required)\n"
        "  --generations ... --robust   run options, as for microga --world, for every\n"
        "                  run (--robust K above 0 only with --algorithms microga)\n"
        "  --jobs N        runs at once (default: the online CPUs; each run uses one worker)\n"
        "  --quiet         no progress lines on stderr\n"
        "  --expect FILE   compare each run's best chromosome, distance and evaluations\n"
        "                  with FILE, a previous batch.csv; the runs that differ on stdout\n"
        "  --expect-reach N/M  require that at least the fraction N/M of the runs reach\n"
        "                  the goal\n"
        "Exit status: 0 done, 1 runtime failure, 2 usage error, 3 bad input file,\n"
        "4 a regression (--expect found a changed result, or --expect-reach too few),\n"
        "128+N stopped by signal N (rerun the same command to finish).\n", fp);
}

/* the run options given (a) into o's pass-through words, canonical, so
 * "--moves=03" and "--moves 3" define the same run (batch.run) */
static int passRunOptions(mgBatchOptions *o, const mgCliRunArgs *a) {
  const mgRunOptions *r = &o->run;
  char word[64];
  int rc = 0;
  if (a->generations) {
    snprintf(word, sizeof word, "%ld", r->generations);
    rc |= addPass(o, "--generations") | addPass(o, word);
  }
  if (a->cycle) {
    snprintf(word, sizeof word, "%ld", r->cycle);
    rc |= addPass(o, "--cycle") | addPass(o, word);
  }
  if (a->moves) {
    snprintf(word, sizeof word, "%ld", r->moves);
    rc |= addPass(o, "--moves") | addPass(o, word);
  }
  if (a->goal) {
    snprintf(word, sizeof word, "%.17g,%.17g", r->goal[0], r->goal[1]);
    rc |= addPass(o, "--goal") | addPass(o, word);
  }
  if (a->tolerance) {
    snprintf(word, sizeof word, "%.17g", r->tolerance_m);
    rc |= addPass(o, "--tolerance") | addPass(o, word);
  }
  if (a->stop_at_goal) rc |= addPass(o, "--stop-at-goal");
  if (a->restart) rc |= addPass(o, "--restart") | addPass(o, a->restart);
  if (a->robot) rc |= addPass(o, "--robot") | addPass(o, a->robot);
  if (a->calibration) rc |= addPass(o, "--calibration") | addPass(o, a->calibration);
  if (a->robust) {
    snprintf(word, sizeof word, "%ld", r->robust);
    rc |= addPass(o, "--robust") | addPass(o, word);
  }
  if (rc) {
    fprintf(stderr, "microga: batch: run options too long\n");
    return -1;
  }
  return 0;
}

/* --expect-reach N/M */
static int parseReach(const char *v, mgBatchOptions *o) {
  char *end;
  errno = 0;
  o->reach_n = strtol(v, &end, 10);
  if (end == v || *end != '/' || (o->reach_m = strtol(end + 1, &end, 10)) < 1 || *end ||
      o->reach_n < 0 || o->reach_n > o->reach_m || errno == ERANGE) {
    fprintf(stderr, "microga: batch: --expect-reach expects N/M with 0 <= N <= M, M >= 1, not '%s'\n",
            v);
    return -1;
  }
  o->has_reach = 1;
  return 0;
}

/* the batch's own flags as typed; NULL: not given */
typedef struct BatchArgs {
  mgCliRunArgs run;
  const char *worlds, *seeds, *algorithms, *out, *jobs, *expect, *reach;
  int quiet;
} BatchArgs;

/* argv[0] is "batch"; words point into argv (parseWorlds keeps pointers).
 * Every value is checked here, with the ranges of every run, before any
 * directory is made. -1 to go on, else the exit status */
static int parseOptions(int argc, char **argv, mgBatchOptions *o) {
  BatchArgs a;
  memset(&a, 0, sizeof a);
  mgCliOption opts[MG_CLI_OPTIONS_MAX];
  const mgCliOption own[] = {
      {"worlds", 0, &a.worlds, NULL},         {"seeds", 0, &a.seeds, NULL},
      {"algorithms", 0, &a.algorithms, NULL}, {"out", 0, &a.out, NULL},
      {"jobs", 0, &a.jobs, NULL},             {"expect", 0, &a.expect, NULL},
      {"expect-reach", 0, &a.reach, NULL},    {"quiet", 0, NULL, &a.quiet}};
  memcpy(opts, own, sizeof own);
  int n = MG_CLI_NOPTS(own);
  n += mgCli_runArgOptions(&a.run, opts + n);
  int rc = mgCli_parseArgs("batch", argc, argv, opts, n, batchUsage);
  if (rc >= 0) return rc;
  memset(o, 0, sizeof *o);
  mgRun_defaultOptions(&o->run);
  long jobs = sysconf(_SC_NPROCESSORS_ONLN);
  o->jobs = jobs < 1 ? 1 : (int)jobs;
  o->quiet = a.quiet;
  o->out = a.out;
  o->expect = a.expect;
  if (mgCli_runArgs(&a.run, &o->run) != 0) return MG_EXIT_USAGE;
  o->generations = a.run.generations ? o->run.generations : 0;
  o->cycle = a.run.cycle ? o->run.cycle : 0;
  if ((a.jobs && mgCli_parseLong("--jobs", a.jobs, 1, 4096, &jobs) != 0) ||
      (a.reach && parseReach(a.reach, o) != 0))
    return MG_EXIT_USAGE;
  if (a.jobs) o->jobs = (int)jobs;
  if (!a.worlds || !a.seeds || !a.out) {
    fprintf(stderr, "microga: batch: --worlds, --seeds and --out are required (try --help)\n");
    return MG_EXIT_USAGE;
  }
  if (parseWorlds((char *)a.worlds, o) != 0 || parseSeeds(a.seeds, o) != 0) return MG_EXIT_USAGE;
  if (a.algorithms) {
    if (parseAlgorithms((char *)a.algorithms, o) != 0) return MG_EXIT_USAGE;
  } else {
    o->algorithms[o->nalgorithms++] = "microga";
  }
  /* refused here, before any run, rather than by the first paper run */
  for (int k = 0; o->run.robust > 0 && k < o->nalgorithms; k++)
    if (strcmp(o->algorithms[k], "paper") == 0) {
      fprintf(stderr, "microga: batch: --robust needs --algorithms microga (a paper run is the "
                      "paper's nominal search)\n");
      return MG_EXIT_USAGE;
    }
  if ((long)o->nworlds * o->nseeds * o->nalgorithms > MG_BATCH_RUNS_MAX) {
    fprintf(stderr, "microga: batch: more than %d runs\n", MG_BATCH_RUNS_MAX);
    return MG_EXIT_USAGE;
  }
  return passRunOptions(o, &a.run) != 0 ? MG_EXIT_USAGE : -1;
}

/* ------------------------------------------------------------ run list */

static int buildRuns(mgBatch *b, mgError *err) {
  const mgBatchOptions *o = &b->opt;
  b->nruns = o->nalgorithms * o->nworlds * o->nseeds;
  b->runs = calloc((size_t)b->nruns, sizeof *b->runs);
  if (!b->runs) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  int i = 0;
  for (int a = 0; a < o->nalgorithms; a++)
    for (int w = 0; w < o->nworlds; w++)
      for (int s = 0; s < o->nseeds; s++, i++) {
        mgBatchRun *r = &b->runs[i];
        r->algorithm = a;
        r->world = w;
        r->seed = o->seeds[s];
        /* the generation budget the run will use (a robust run's included) */
        mgRunOptions ro = mgBatch_runOptions(b, r);
        r->cost = (double)mgRun_generations(&ro);
        if (snprintf(r->dir, sizeof r->dir, "%s/%s/%s-%llu", o->out, o->algorithms[a],
                     o->worlds[w].name, (unsigned long long)r->seed) >= (int)sizeof r->dir)
          return mgError_set(err, MG_EXIT_USAGE, "--out '%s' is too long", o->out);
      }
  return 0;
}

/* each world loaded once: it must load, and the hashes of every file its
 * load read (the world, each include's model.config and SDF file) define
 * its runs, so an edited included model redoes them */
static int hashWorlds(mgBatch *b) {
  for (int w = 0; w < b->opt.nworlds; w++) {
    mgBatchWorld *bw = &b->opt.worlds[w];
    mgWorld *world = NULL;
    int status = mgCli_loadWorldRobot(bw->arg, b->opt.run.robot, &world);
    if (status != 0) return status;
    size_t len;
    FILE *fp = open_memstream(&bw->files, &len);
    for (int f = 0; fp && f < world->nfiles; f++) {
      fprintf(fp, "file %016llx ", (unsigned long long)world->files[f].hash);
      mgBatch_lineText(fp, world->files[f].path);
      fputc('\n', fp);
    }
    mgWorld_free(world);
    if (!fp || fclose(fp) != 0) {
      fprintf(stderr, "microga: batch: out of memory\n");
      return MG_EXIT_RUNTIME;
    }
  }
  return 0;
}

/* a run to do with its estimate, for sorting longest first; equal
 * estimates stay in canonical order */
typedef struct Todo {
  double cost;
  int run;
} Todo;

static int byCost(const void *pa, const void *pb) {
  const Todo *a = pa, *b = pb;
  if (a->cost != b->cost) return a->cost > b->cost ? -1 : 1;
  return a->run - b->run;
}

/* --expect's file, read now: an unreadable one fails before any run, not
 * after the whole batch */
static int readExpected(mgBatch *b) {
  mgError err = {0};
  size_t len;
  if (b->opt.expect &&
      mgFile_read(b->opt.expect, MG_BATCH_CSV_MAX_BYTES, &b->expected, &len, &err) != 0)
    return mgCli_fail(&err);
  return 0;
}

#ifndef MICROGA_MPI
/* the name of the variable that says this process is one of several a
 * parallel launcher started (mpirun of Open MPI or MPICH, srun), or NULL:
 * a size above 1 or a rank above 0 (a job script's own step has rank 0
 * and size 1) */
static const char *parallelLaunch(void) {
  static const struct { const char *name; int rank; } vars[] = {
      {"OMPI_COMM_WORLD_SIZE", 0}, {"OMPI_COMM_WORLD_RANK", 1}, {"PMI_SIZE", 0},
      {"PMI_RANK", 1}, {"PMIX_RANK", 1}, {"SLURM_PROCID", 1}, {"SLURM_STEP_NUM_TASKS", 0}};
  for (size_t k = 0; k < sizeof vars / sizeof vars[0]; k++) {
    const char *v = getenv(vars[k].name);
    if (v && atol(v) > (vars[k].rank ? 0 : 1)) return vars[k].name;
  }
  return NULL;
}
#endif

static int runBatch(mgBatch *b) {
  int status = readExpected(b);
  if (status != 0) return status;
  int *todo = malloc(sizeof *todo * (size_t)b->nruns);
  if (!todo) {
    fprintf(stderr, "microga: batch: out of memory\n");
    return MG_EXIT_RUNTIME;
  }
  Todo *order = malloc(sizeof *order * (size_t)b->nruns);
  if (!order) {
    free(todo);
    fprintf(stderr, "microga: batch: out of memory\n");
    return MG_EXIT_RUNTIME;
  }
  int ntodo = 0;
  for (int i = 0; i < b->nruns; i++)
    if (mgBatch_decide(b, i) != MG_BATCH_KEEP) order[ntodo++] = (Todo){b->runs[i].cost, i};
  qsort(order, (size_t)ntodo, sizeof *order, byCost);
  for (int k = 0; k < ntodo; k++) todo[k] = order[k].run;
  free(order);
#ifdef MICROGA_MPI
  if (mgBatch_mpiLaunched()) {
    status = mgBatch_runMpi(b, todo, ntodo);
    free(todo);
    return status;
  }
#else
  /* R copies of a serial batch would redo and overwrite each other's runs */
  const char *launcher = parallelLaunch();
  if (launcher) {
    fprintf(stderr, "microga: batch: started as one of several ranks (%s), but this microga was "
                    "built without MPI (configure with -DMICROGA_MPI=ON)\n", launcher);
    free(todo);
    return MG_EXIT_USAGE;
  }
#endif
  if ((status = mgBatch_lockOut(b)) != 0) {
    free(todo);
    return status;
  }
  status = mgBatch_runSerial(b, todo, ntodo);
  free(todo);
  mgRundir_unlock(b->opt.out); /* taken by lockOut above: a finished batch leaves no .lock */
  return status;
}


int mgCli_batch(int argc, char **argv) {
  mgBatch b;
  memset(&b, 0, sizeof b);
  b.start_s = mgClock_seconds();
  int status = parseOptions(argc, argv, &b.opt);
  mgError err = {0};
  if (status < 0 && (status = hashWorlds(&b)) == 0) status = -1;
  if (status < 0 && buildRuns(&b, &err) != 0) status = mgCli_fail(&err);
  if (status < 0) {
    sigset_t stop, old;
    mgStop_signals(&stop);
    sigaddset(&stop, SIGCHLD);
    sigaddset(&stop, SIGTSTP); /* the scheduler stops the runs' groups first */
    sigprocmask(SIG_BLOCK, &stop, &old);
    status = runBatch(&b);
    mgStop_restore(&old);
  }
  free(b.runs);
  free(b.expected);
  for (int w = 0; w < b.opt.nworlds; w++) free(b.opt.worlds[w].files);
  free(b.opt.worlds);
  free(b.opt.seeds);
  return status;
}
