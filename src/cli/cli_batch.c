/* `microga batch`: many optimiser runs, resumable, with statistics
 * (docs/batch.md).
 *
 *   parse options -> load each world once (hashes) -> run list in
 *   canonical order -> keep / resume / start each -> scheduler (or MPI
 *   dispatcher) -> batch.csv, batch.md, convergence.png -> --expect
 *
 * Each run is a child process of this same binary with the usual run flags
 * plus --out, --quiet and --jobs 1 (or `--resume DIR` where a checkpoint is
 * there), so a batch run is exactly the run a user would start by hand.
 * --jobs N runs N of them at once; one evaluation worker each keeps every
 * summary identical whatever N is.
 *
 * Kept runs: <dir>/batch.run holds the run's definition (version, world,
 * world and model hashes, seed, algorithm, canonical run options). A run
 * whose batch.run matches and whose summary.json is finished is kept; one
 * whose batch.run matches and that has a checkpoint is resumed; anything
 * else starts afresh (old outputs removed first).
 *
 * Signals: SIGINT, SIGTERM and SIGHUP are blocked and waited for; each is
 * forwarded once to every running child (each in its own process group, so
 * a terminal's ^C reaches them only through the batch), which checkpoints
 * and exits; the batch then exits 128 + signal without writing its files.
 * A child gets SIGTERM when the batch process dies (PR_SET_PDEATHSIG). */
#define _GNU_SOURCE /* prctl's PR_SET_PDEATHSIG */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_batch.h"
#include "microga/checkpoint.h"
#include "microga/world.h"

#define MG_BATCH_POLL_NS 20000000L        /* 20 ms between looks at the children */
#define MG_BATCH_ERR_TAIL_BYTES 2000      /* of a failed run's stderr, printed */
#define MG_BATCH_PAPER_CYCLES 30          /* the paper's budget: 30 cycles of --cycle */
#define MG_BATCH_MICROGA_GENERATIONS 450  /* the default algorithm's budget (README) */

double mgBatch_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ------------------------------------------------------------ options */

static int parseSeed(const char *text, uint64_t *out) {
  char *end;
  errno = 0;
  if (text[0] < '0' || text[0] > '9') return -1;
  unsigned long long v = strtoull(text, &end, 10);
  if (*end || errno == ERANGE) return -1;
  *out = (uint64_t)v;
  return 0;
}

/* "A-B[,C...]": each item a seed or an inclusive range */
static int parseSeeds(const char *text, mgBatchOptions *o) {
  char *copy = strdup(text);
  if (!copy) return -1;
  int rc = 0;
  for (char *save = NULL, *item = strtok_r(copy, ",", &save); item && rc == 0;
       item = strtok_r(NULL, ",", &save)) {
    uint64_t a, b;
    char *dash = strchr(item, '-');
    if (dash) *dash = '\0';
    if (parseSeed(item, &a) != 0 || (dash && parseSeed(dash + 1, &b) != 0)) {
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
    uint64_t *grown = realloc(o->seeds, sizeof *grown * (size_t)(o->nseeds + (int)(b - a) + 1));
    if (!grown) { rc = -1; break; }
    o->seeds = grown;
    for (uint64_t s = a;; s++) {
      for (int k = 0; k < o->nseeds; k++)
        if (o->seeds[k] == s) {
          fprintf(stderr, "microga: batch: seed %llu given twice in --seeds\n", (unsigned long long)s);
          rc = -1;
        }
      o->seeds[o->nseeds++] = s;
      if (s == b || rc) break;
    }
  }
  free(copy);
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
    const char *base = strrchr(item, '/');
    base = base ? base + 1 : item;
    size_t len = strcspn(base, ".");
    if (len == 0) len = strlen(base);
    if (len >= sizeof w->name) len = sizeof w->name - 1;
    memcpy(w->name, base, len);
    for (int k = 0; k < o->nworlds - 1; k++)
      if (strcmp(o->worlds[k].name, w->name) == 0) {
        fprintf(stderr, "microga: batch: two worlds in --worlds are both named '%s' (their run "
                        "directories would collide)\n", w->name);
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

enum {
  OPT_WORLDS = 256, OPT_SEEDS, OPT_ALGORITHMS, OPT_OUT, OPT_JOBS, OPT_EXPECT, OPT_EXPECT_REACH,
  OPT_QUIET, OPT_GENERATIONS, OPT_CYCLE, OPT_MOVES, OPT_GOAL, OPT_TOLERANCE, OPT_STOP_AT_GOAL,
  OPT_RESTART, OPT_ROBUST, OPT_ROBOT, OPT_END
};

/* the run options a batch passes on to every run */
typedef struct RunPass {
  long moves, robust;
  double goal[2], tolerance;
  int has_goal, has_tolerance, stop_at_goal;
  const char *restart;
} RunPass;

static void batchUsage(FILE *fp) {
  fputs("usage: microga batch --worlds W1,W2,... --seeds A-B[,C...] [--algorithms microga,paper]\n"
        "         [--generations N] [--cycle N] [--moves N] [--goal X,Y] [--tolerance R]\n"
        "         [--stop-at-goal] [--restart diversity|none] [--robust K] --out DIR [--jobs N]\n"
        "         [--quiet] [--robot model://NAME]\n"
        "         [--expect EXPECTED.csv] [--expect-reach N/M]\n", fp);
}

/* the run options into o's pass-through words, canonical, so "--moves=03"
 * and "--moves 3" define the same run */
static int passRunOptions(mgBatchOptions *o, const RunPass *rp) {
  char word[64];
  int rc = 0;
  if (o->generations) {
    snprintf(word, sizeof word, "%ld", o->generations);
    rc |= addPass(o, "--generations") | addPass(o, word);
  }
  if (o->cycle) {
    snprintf(word, sizeof word, "%ld", o->cycle);
    rc |= addPass(o, "--cycle") | addPass(o, word);
  }
  if (rp->moves) {
    snprintf(word, sizeof word, "%ld", rp->moves);
    rc |= addPass(o, "--moves") | addPass(o, word);
  }
  if (rp->has_goal) {
    snprintf(word, sizeof word, "%.17g,%.17g", rp->goal[0], rp->goal[1]);
    rc |= addPass(o, "--goal") | addPass(o, word);
  }
  if (rp->has_tolerance) {
    snprintf(word, sizeof word, "%.17g", rp->tolerance);
    rc |= addPass(o, "--tolerance") | addPass(o, word);
  }
  if (rp->stop_at_goal) rc |= addPass(o, "--stop-at-goal");
  if (o->robot) rc |= addPass(o, "--robot") | addPass(o, o->robot);
  if (rp->restart) rc |= addPass(o, "--restart") | addPass(o, rp->restart);
  if (rp->robust >= 0) {
    snprintf(word, sizeof word, "%ld", rp->robust);
    rc |= addPass(o, "--robust") | addPass(o, word);
  }
  if (rc) {
    fprintf(stderr, "microga: batch: run options too long\n");
    return -1;
  }
  return 0;
}

/* one batch flag's value; -1 after printing why it is bad */
static int applyFlag(int c, const char *flag, char *v, mgBatchOptions *o, RunPass *rp,
                     char **algorithms) {
  long n;
  switch (c) {
  case OPT_WORLDS:
    if (parseWorlds(v, o) != 0) return -1;
    return 0;
  case OPT_SEEDS:
    if (parseSeeds(v, o) != 0) return -1;
    return 0;
  case OPT_ALGORITHMS: *algorithms = v; return 0;
  case OPT_OUT: o->out = v; return 0;
  case OPT_JOBS:
    if (mgCli_parseLong(flag, v, 1, 4096, &n) != 0) return -1;
    o->jobs = (int)n;
    return 0;
  case OPT_EXPECT: o->expect = v; return 0;
  case OPT_EXPECT_REACH: {
    char *end;
    o->reach_n = strtol(v, &end, 10);
    if (end == v || *end != '/' || (o->reach_m = strtol(end + 1, &end, 10)) < 1 || *end ||
        o->reach_n < 0 || o->reach_n > o->reach_m) {
      fprintf(stderr, "microga: batch: --expect-reach expects N/M with 0 <= N <= M, M >= 1, not '%s'\n",
              v);
      return -1;
    }
    o->has_reach = 1;
    return 0;
  }
  case OPT_QUIET: o->quiet = 1; return 0;
  case OPT_GENERATIONS:
    if (mgCli_parseLong(flag, v, 1, 10000000L, &o->generations) != 0) return -1;
    return 0;
  case OPT_CYCLE:
    if (mgCli_parseLong(flag, v, 1, 10000000L, &o->cycle) != 0) return -1;
    return 0;
  case OPT_MOVES:
    if (mgCli_parseLong(flag, v, 1, 10000, &rp->moves) != 0) return -1;
    return 0;
  case OPT_GOAL:
    if (mgCli_parseXY(flag, v, rp->goal) != 0) return -1;
    rp->has_goal = 1;
    return 0;
  case OPT_TOLERANCE:
    if (mgCli_parseDouble(flag, v, 0.0, 1000.0, &rp->tolerance) != 0) return -1;
    rp->has_tolerance = 1;
    return 0;
  case OPT_ROBUST:
    if (mgCli_parseLong(flag, v, 0, 256, &rp->robust) != 0) return -1;
    return 0;
  case OPT_STOP_AT_GOAL: rp->stop_at_goal = 1; return 0;
  case OPT_ROBOT: o->robot = v; return 0;
  case OPT_RESTART:
    if (strcmp(v, "diversity") != 0 && strcmp(v, "none") != 0) {
      fprintf(stderr, "microga: batch: --restart expects diversity or none, not '%s'\n", v);
      return -1;
    }
    rp->restart = v;
    return 0;
  }
  return 0;
}

/* argv[0] is "batch"; words point into argv (parseWorlds keeps pointers) */
static int parseOptions(int argc, char **argv, mgBatchOptions *o) {
  static const struct option longs[] = {
      {"worlds", required_argument, NULL, OPT_WORLDS},
      {"seeds", required_argument, NULL, OPT_SEEDS},
      {"algorithms", required_argument, NULL, OPT_ALGORITHMS},
      {"out", required_argument, NULL, OPT_OUT},
      {"jobs", required_argument, NULL, OPT_JOBS},
      {"expect", required_argument, NULL, OPT_EXPECT},
      {"expect-reach", required_argument, NULL, OPT_EXPECT_REACH},
      {"quiet", no_argument, NULL, OPT_QUIET},
      {"generations", required_argument, NULL, OPT_GENERATIONS},
      {"cycle", required_argument, NULL, OPT_CYCLE},
      {"moves", required_argument, NULL, OPT_MOVES},
      {"goal", required_argument, NULL, OPT_GOAL},
      {"tolerance", required_argument, NULL, OPT_TOLERANCE},
      {"stop-at-goal", no_argument, NULL, OPT_STOP_AT_GOAL},
      {"restart", required_argument, NULL, OPT_RESTART},
      {"robust", required_argument, NULL, OPT_ROBUST},
      {"robot", required_argument, NULL, OPT_ROBOT},
      {"help", no_argument, NULL, 'h'},
      {NULL, 0, NULL, 0}};
  int seen[OPT_END] = {0};
  char *algorithms = NULL;
  RunPass rp = {.robust = -1}; /* --robust not given: each run's own default */
  memset(o, 0, sizeof *o);
  o->jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);
  if (o->jobs < 1) o->jobs = 1;
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "+:h", longs, NULL)) != -1) {
    if (c == 'h') {
      batchUsage(stdout);
      return 1;
    }
    if (c == '?' || c == ':') {
      const char *a = argv[optind - 1];
      fprintf(stderr, c == ':' ? "microga: batch: %s needs a value\n"
                               : "microga: batch: unknown option '%s' (try --help)\n", a);
      return -1;
    }
    const char *name = NULL;
    for (int k = 0; longs[k].name; k++)
      if (longs[k].val == c) name = longs[k].name;
    if (seen[c]++) {
      fprintf(stderr, "microga: batch: --%s given twice\n", name);
      return -1;
    }
    if (longs[c - OPT_WORLDS].has_arg == required_argument && !optarg[0]) {
      fprintf(stderr, "microga: batch: --%s needs a non-empty value\n", name);
      return -1;
    }
    char flag[64];
    snprintf(flag, sizeof flag, "--%s", name);
    if (applyFlag(c, flag, optarg, o, &rp, &algorithms) != 0) return -1;
  }
  if (optind < argc) {
    fprintf(stderr, "microga: batch: unexpected argument '%s' (try --help)\n", argv[optind]);
    return -1;
  }
  if (!o->nworlds || !o->nseeds || !o->out) {
    fprintf(stderr, "microga: batch: --worlds, --seeds and --out are required (try --help)\n");
    return -1;
  }
  if (algorithms) {
    if (parseAlgorithms(algorithms, o) != 0) return -1;
  } else {
    o->algorithms[o->nalgorithms++] = "microga";
  }
  /* refused here, before any run, rather than by the first paper run */
  for (int k = 0; rp.robust > 0 && k < o->nalgorithms; k++)
    if (strcmp(o->algorithms[k], "paper") == 0) {
      fprintf(stderr, "microga: batch: --robust needs --algorithms microga (a paper run is the "
                      "paper's nominal search)\n");
      return -1;
    }
  if ((long)o->nworlds * o->nseeds * o->nalgorithms > MG_BATCH_RUNS_MAX) {
    fprintf(stderr, "microga: batch: more than %d runs\n", MG_BATCH_RUNS_MAX);
    return -1;
  }
  return passRunOptions(o, &rp);
}

/* ------------------------------------------------------------ run list */

/* the generation budget a run of algorithm alg will use (cli_run.c's defaults) */
static double budget(const mgBatchOptions *o, const char *alg) {
  if (o->generations) return (double)o->generations;
  if (strcmp(alg, "microga") == 0) return MG_BATCH_MICROGA_GENERATIONS;
  return MG_BATCH_PAPER_CYCLES * (double)(o->cycle ? o->cycle : 10);
}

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
        r->cost = budget(o, o->algorithms[a]);
        if (snprintf(r->dir, sizeof r->dir, "%s/%s/%s-%llu", o->out, o->algorithms[a],
                     o->worlds[w].name, (unsigned long long)r->seed) >= (int)sizeof r->dir)
          return mgError_set(err, MG_EXIT_USAGE, "--out '%s' is too long", o->out);
      }
  return 0;
}

/* each world loaded once: it must load, and its hashes define its runs */
static int hashWorlds(mgBatch *b) {
  for (int w = 0; w < b->opt.nworlds; w++) {
    mgBatchWorld *bw = &b->opt.worlds[w];
    mgWorld *world = NULL;
    int status = mgCli_loadWorldRobot(bw->arg, b->opt.robot, &world);
    if (status != 0) return status;
    mgError err = {0};
    if (mgCheckpoint_hashFile(world->path, &bw->world_hash, &err) != 0 ||
        mgCheckpoint_hashFile(world->robot.path, &bw->model_hash, &err) != 0) {
      mgWorld_free(world);
      return mgCli_fail(&err);
    }
    mgWorld_free(world);
  }
  return 0;
}

/* run i's batch.run text */
static void settingsText(const mgBatch *b, int i, char *buf, size_t size) {
  const mgBatchRun *r = &b->runs[i];
  const mgBatchWorld *w = &b->opt.worlds[r->world];
  int n = snprintf(buf, size,
                   "# microga batch: the run's definition; a finished run is kept while it matches\n"
                   "version %s\nworld %s\nworld_hash %016llx\nmodel_hash %016llx\nseed %llu\n"
                   "algorithm %s\noptions",
                   MICROGA_VERSION, w->arg, (unsigned long long)w->world_hash,
                   (unsigned long long)w->model_hash, (unsigned long long)r->seed,
                   b->opt.algorithms[r->algorithm]);
  for (int k = 0; k < b->opt.npass && n > 0 && (size_t)n < size; k++)
    n += snprintf(buf + n, size - (size_t)n, " %s", b->opt.pass_buf[k]);
  if (n > 0 && (size_t)n < size) snprintf(buf + n, size - (size_t)n, "\n");
}

static int fileExists(const char *dir, const char *name) {
  char path[4400];
  struct stat st;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return stat(path, &st) == 0;
}

mgBatchAction mgBatch_decide(const mgBatch *b, int i) {
  const mgBatchRun *r = &b->runs[i];
  char want[8192], path[4400], *have = NULL;
  size_t len;
  settingsText(b, i, want, sizeof want);
  snprintf(path, sizeof path, "%s/%s", r->dir, MG_BATCH_SETTINGS_NAME);
  mgError err = {0};
  if (mgFile_read(path, sizeof want, &have, &len, &err) != 0) return MG_BATCH_FRESH;
  int same = strcmp(have, want) == 0;
  free(have);
  if (!same) return MG_BATCH_FRESH;
  if (fileExists(r->dir, MG_CHECKPOINT_NAME)) return MG_BATCH_RESUME;
  /* a summary without a checkpoint, not interrupted: the run finished */
  snprintf(path, sizeof path, "%s/summary.json", r->dir);
  char *summary = NULL;
  if (mgFile_read(path, 1 << 20, &summary, &len, &err) != 0) return MG_BATCH_FRESH;
  int finished = strstr(summary, "\"interrupted\": false") != NULL;
  free(summary);
  return finished ? MG_BATCH_KEEP : MG_BATCH_FRESH;
}

static void removeIn(const char *dir, const char *name) {
  char path[4400];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  unlink(path);
}

pid_t mgBatch_spawn(const mgBatch *b, int i, mgError *err) {
  const mgBatchRun *r = &b->runs[i];
  mgBatchAction action = mgBatch_decide(b, i);
  if (mgRundir_create(r->dir, err) != 0) return -1;
  if (action == MG_BATCH_FRESH) {
    /* nothing of an earlier definition may be read back as this run's */
    static const char *const old[] = {"summary.json", "convergence.csv", "best.chromosome",
                                      "best.plan", "best.log", MG_CHECKPOINT_NAME,
                                      MG_BATCH_HOST_NAME};
    for (size_t k = 0; k < sizeof old / sizeof old[0]; k++) removeIn(r->dir, old[k]);
    char text[8192], path[4400];
    settingsText(b, i, text, sizeof text);
    snprintf(path, sizeof path, "%s/%s", r->dir, MG_BATCH_SETTINGS_NAME);
    if (mgFile_writeAtomic(path, text, strlen(text), err) != 0) return -1;
  }
  const char *argv[64];
  int n = 0;
  char seed[32];
  argv[n++] = "microga";
  if (action == MG_BATCH_RESUME) {
    argv[n++] = "--resume";
    argv[n++] = r->dir;
  } else {
    snprintf(seed, sizeof seed, "%llu", (unsigned long long)r->seed);
    argv[n++] = "--world";
    argv[n++] = b->opt.worlds[r->world].arg;
    argv[n++] = "--seed";
    argv[n++] = seed;
    argv[n++] = "--algorithm";
    argv[n++] = b->opt.algorithms[r->algorithm];
    for (int k = 0; k < b->opt.npass; k++) argv[n++] = b->opt.pass_buf[k];
    argv[n++] = "--out";
    argv[n++] = r->dir;
  }
  argv[n++] = "--jobs";
  argv[n++] = "1";
  argv[n++] = "--quiet";
  argv[n] = NULL;
  char errpath[4400];
  snprintf(errpath, sizeof errpath, "%s/%s", r->dir, MG_BATCH_ERR_NAME);
  pid_t parent = getpid();
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) return mgError_set(err, MG_EXIT_RUNTIME, "fork: %s", strerror(errno));
  if (pid == 0) {
    /* own process group: a terminal's ^C reaches the run only once, via
     * the batch; and the run stops (checkpointing) if the batch dies */
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);
    int out = open("/dev/null", O_WRONLY);
    int errfd = open(errpath, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || errfd < 0 || dup2(out, STDOUT_FILENO) < 0 || dup2(errfd, STDERR_FILENO) < 0)
      _exit(MG_EXIT_RUNTIME);
    close(out);
    close(errfd);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    execv(b->self, (char *const *)argv);
    fprintf(stderr, "microga: batch: cannot run %s: %s\n", b->self, strerror(errno));
    _exit(MG_EXIT_RUNTIME);
  }
  setpgid(pid, pid); /* also here, so a kill of the group cannot race the child's own call */
  return pid;
}

int mgBatch_childStatus(int wstatus) {
  if (WIFEXITED(wstatus)) return WEXITSTATUS(wstatus);
  if (WIFSIGNALED(wstatus)) return 128 + WTERMSIG(wstatus);
  return MG_EXIT_RUNTIME;
}

void mgBatch_reportFailure(const mgBatch *b, int i, int status, const char *who) {
  const mgBatchRun *r = &b->runs[i];
  fprintf(stderr, "microga: batch: %s%srun %s/%s-%llu failed (exit %d); its stderr, %s/%s:\n",
          who ? who : "", who ? ": " : "", b->opt.algorithms[r->algorithm],
          b->opt.worlds[r->world].name, (unsigned long long)r->seed, status, r->dir,
          MG_BATCH_ERR_NAME);
  char path[4400];
  snprintf(path, sizeof path, "%s/%s", r->dir, MG_BATCH_ERR_NAME);
  FILE *fp = fopen(path, "r");
  if (!fp) return;
  fseek(fp, 0, SEEK_END);
  long size = ftell(fp);
  if (size > MG_BATCH_ERR_TAIL_BYTES) fseek(fp, size - MG_BATCH_ERR_TAIL_BYTES, SEEK_SET);
  else fseek(fp, 0, SEEK_SET);
  char buf[512];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, fp)) > 0) fwrite(buf, 1, got, stderr);
  fclose(fp);
}

void mgBatch_progress(const mgBatch *b, int run, int finished, int total, double wall_s) {
  if (b->opt.quiet) return;
  const mgBatchRun *r = &b->runs[run];
  double elapsed = mgBatch_now() - b->start_s;
  double eta = finished > 0 ? elapsed / finished * (total - finished) : 0.0;
  double dist = NAN;
  int reached = 0;
  mgBatch_readBest(b, run, &dist, &reached);
  fprintf(stderr, "batch: %d/%d %s %s seed %llu: %.4f m%s, %.1f s; ETA %.0f s\n", finished, total,
          b->opt.algorithms[r->algorithm], b->opt.worlds[r->world].name,
          (unsigned long long)r->seed, dist, reached ? ", goal reached" : "", wall_s, eta);
}

void mgBatch_writeHost(const mgBatch *b, int run) {
  char host[256] = "", path[4400];
  gethostname(host, sizeof host - 1);
  size_t len = strlen(host);
  host[len] = '\n';
  snprintf(path, sizeof path, "%s/%s", b->runs[run].dir, MG_BATCH_HOST_NAME);
  /* only a column of batch.csv: a failure here must not fail the run */
  mgFile_writeAtomic(path, host, len + 1, NULL);
}

/* ---------------------------------------------------------- scheduler */

typedef struct Slot {
  pid_t pid; /* 0 = free */
  int run;
  double start_s;
} Slot;

int mgBatch_schedule(const mgBatch *b, const mgBatchSource *src, int *signal_out) {
  int jobs = b->opt.jobs, running = 0, exhausted = 0, failure = 0, stop = 0;
  Slot *slots = calloc((size_t)jobs, sizeof *slots);
  if (!slots) {
    fprintf(stderr, "microga: batch: out of memory\n");
    return MG_EXIT_RUNTIME;
  }
  sigset_t wait_for;
  sigemptyset(&wait_for);
  sigaddset(&wait_for, SIGINT);
  sigaddset(&wait_for, SIGTERM);
  sigaddset(&wait_for, SIGHUP);
  sigaddset(&wait_for, SIGCHLD);
  for (;;) {
    int no_more = stop || failure || exhausted || (src->stopping && src->stopping(src->ctx));
    for (int s = 0; s < jobs && !no_more; s++) {
      if (slots[s].pid) continue;
      int run;
      if (!src->next(src->ctx, &run)) {
        exhausted = no_more = 1;
        break;
      }
      mgError err = {0};
      pid_t pid = mgBatch_spawn(b, run, &err);
      if (pid < 0) {
        mgCli_fail(&err);
        failure = err.status ? err.status : MG_EXIT_RUNTIME;
        src->done(src->ctx, run, failure, 0, 0.0);
        no_more = 1;
        break;
      }
      slots[s] = (Slot){pid, run, mgBatch_now()};
      running++;
    }
    if (running == 0 && no_more) break;
    struct timespec tick = {0, MG_BATCH_POLL_NS};
    int sig = sigtimedwait(&wait_for, NULL, &tick);
    if ((sig == SIGINT || sig == SIGTERM || sig == SIGHUP) && !stop) {
      stop = sig;
      for (int s = 0; s < jobs; s++)
        if (slots[s].pid) kill(slots[s].pid, sig);
    }
    for (int s = 0; s < jobs; s++) {
      int ws;
      if (!slots[s].pid || waitpid(slots[s].pid, &ws, WNOHANG) != slots[s].pid) continue;
      int status = mgBatch_childStatus(ws);
      double wall_s = mgBatch_now() - slots[s].start_s;
      slots[s].pid = 0;
      running--;
      /* an interrupted run is not a failure: a rerun resumes it */
      int interrupted = stop && status == 128 + stop;
      if (status != 0 && !interrupted && !failure) failure = status;
      src->done(src->ctx, slots[s].run, status, interrupted, wall_s);
    }
    if (src->poll) src->poll(src->ctx);
  }
  free(slots);
  *signal_out = stop;
  return failure;
}

/* ------------------------------------------------------ serial batch */

typedef struct Serial {
  const mgBatch *b;
  const int *todo;
  int ntodo, next, finished;
} Serial;

static int serialNext(void *ctx, int *run) {
  Serial *s = ctx;
  if (s->next >= s->ntodo) return 0;
  *run = s->todo[s->next++];
  return 1;
}

static void serialDone(void *ctx, int run, int status, int interrupted, double wall_s) {
  Serial *s = ctx;
  s->finished++;
  if (status == 0) {
    mgBatch_writeHost(s->b, run);
    mgBatch_progress(s->b, run, s->finished, s->ntodo, wall_s);
  } else if (!interrupted) {
    mgBatch_reportFailure(s->b, run, status, NULL);
  }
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

static int runBatch(mgBatch *b) {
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
  int status;
#ifdef MICROGA_MPI
  if (mgBatch_mpiLaunched()) {
    status = mgBatch_runMpi(b, todo, ntodo);
    free(todo);
    return status;
  }
#else
  /* R copies of a serial batch would redo and overwrite each other's runs */
  const char *ranks = getenv("OMPI_COMM_WORLD_SIZE");
  if (ranks && atoi(ranks) > 1) {
    fprintf(stderr, "microga: batch: started on %s MPI ranks, but this microga was built without "
                    "MPI (configure with -DMICROGA_MPI=ON)\n", ranks);
    free(todo);
    return MG_EXIT_USAGE;
  }
#endif
  {
    if (!b->opt.quiet && ntodo < b->nruns)
      fprintf(stderr, "batch: %d of %d runs kept (finished, same settings and world)\n",
              b->nruns - ntodo, b->nruns);
    Serial s = {b, todo, ntodo, 0, 0};
    mgBatchSource src = {&s, serialNext, serialDone, NULL, NULL};
    int stop = 0;
    status = mgBatch_schedule(b, &src, &stop);
    if (stop) {
      fprintf(stderr, "microga: batch: interrupted by signal %d; rerun the same command to "
                      "finish the batch\n", stop);
      status = 128 + stop;
    } else if (status != 0) {
      fprintf(stderr, "microga: batch: stopped after a failed run; batch.csv not written\n");
    } else {
      status = mgBatch_report(b);
    }
  }
  free(todo);
  return status;
}

int mgCli_batch(int argc, char **argv) {
  mgBatch b;
  memset(&b, 0, sizeof b);
  b.start_s = mgBatch_now();
  int rc = parseOptions(argc, argv, &b.opt);
  int status = rc > 0 ? MG_EXIT_OK : rc < 0 ? MG_EXIT_USAGE : -1;
  mgError err = {0};
  ssize_t len = readlink("/proc/self/exe", b.self, sizeof b.self - 1);
  if (status < 0 && len <= 0) {
    mgError_set(&err, MG_EXIT_RUNTIME, "cannot find this binary (/proc/self/exe): %s", strerror(errno));
    status = mgCli_fail(&err);
  }
  if (status < 0 && (status = hashWorlds(&b)) == 0) status = -1;
  if (status < 0 && buildRuns(&b, &err) != 0) status = mgCli_fail(&err);
  if (status < 0) {
    sigset_t stop, old;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigaddset(&stop, SIGHUP);
    sigaddset(&stop, SIGCHLD);
    sigprocmask(SIG_BLOCK, &stop, &old);
    status = runBatch(&b);
    sigprocmask(SIG_SETMASK, &old, NULL);
  }
  free(b.runs);
  free(b.opt.worlds);
  free(b.opt.seeds);
  return status;
}
