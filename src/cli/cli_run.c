/* `microga --world FILE ...`: the optimiser run (docs/optimiser.md).
 *
 *   parse flags -> load world -> pool + cache + GA -> run, with progress
 *   on stderr -> best.log re-simulation -> run directory files -> extra
 *   outputs (--export, --png) -> summary on stdout
 *
 * The GA's evaluator asks the fitness cache first; the misses of a batch
 * (duplicates inside the batch counted once) go to the forked pool in one
 * call, so all jobs are busy and results never depend on --jobs.
 *
 * Checkpoints and interrupts: after every cycle end (a restart for
 * --algorithm microga), and at least every MG_RUN_CHECKPOINT_EVERY
 * generations, the whole run state goes to <dir>/checkpoint (checkpoint.h);
 * `--resume DIR` rebuilds the run from it and continues exactly as the
 * uninterrupted run. SIGINT, SIGTERM and SIGHUP stay blocked for the whole
 * run; the pool notices them, kills and reaps its workers, and the run then
 * writes the best so far ("interrupted": true) and exits 128 + signal. The
 * signals are unblocked while that is written, so a second one ends the
 * process at once; every file is renamed into place whole, so it can only
 * leave a "<name>.tmp.<pid>" beside the outputs. A finished run removes
 * its checkpoint. */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "microga/algorithms.h"
#include "microga/cache.h"
#include "microga/checkpoint.h"
#include "microga/distfield.h"
#include "microga/export.h"
#include "microga/fitness.h"
#include "microga/optimiser.h"
#include "microga/pool.h"
#include "microga/render.h"
#include "microga/robust.h"
#include "microga/route.h"
#include "microga/rundir.h"

#define MG_RUN_GENERATIONS_MAX 10000000L
#define MG_RUN_MOVES_MAX (MG_PLAN_MAX / 2)
#define MG_RUN_TOLERANCE_MAX_M 1000.0
#define MG_RUN_BATCH_MAX 16 /* the GA asks for at most 15 at once */
#define MG_RUN_CHECKPOINT_EVERY 10 /* generations between checkpoints at most */
#define MG_RUN_SPREAD_SAMPLES 200  /* validation of a robust run's best plan */
/* --robust K: the first samples of the race, and the failures among them
 * that end it (measured on maze2 tuning seeds: docs/optimiser.md) */
#define MG_RUN_ROBUST_DEFAULT 16 /* --robust K of --algorithm microga */
#define MG_RUN_ROBUST_RACE 4
#define MG_RUN_ROBUST_RACE_FAIL 1
/* a robust run's budget: twice the nominal generations, so that a seed that
 * reaches the goal late still has a robust phase, and a simulation budget
 * (retries aside) that bounds its time whichever comes first */
#define MG_RUN_ROBUST_GENERATIONS 900
#define MG_RUN_ROBUST_SIMULATIONS 12000L
/* the stop rule: a best plan that passed all K scored samples is tried on
 * this many fresh ones, and the run stops when at most _FAIL of them fail */
#define MG_RUN_ROBUST_CONFIRM 48
#define MG_RUN_ROBUST_CONFIRM_FAIL 1
/* a robust run the stop rule did not end re-tests its best tried plans
 * and its start on this many more fresh samples each, and answers with
 * the one that passed the largest share of all its samples */
#define MG_RUN_ROBUST_FINALISTS 3
#define MG_RUN_ROBUST_FINAL 200

typedef struct RunOptions {
  const char *world;
  int has_seed;
  uint64_t seed;
  int jobs;               /* 0 = online CPUs */
  const char *out;        /* NULL = runs/<world>-<seed> */
  long generations;       /* 0 = the algorithm's default (runGenerations) */
  long cycle;
  long moves;
  int has_goal;
  double goal[2];
  int has_tolerance;
  double tolerance_m;
  int stop_at_goal;
  const mgOptimiserClass *algorithm;
  mgGaRestart restart;
  const char *export_format; /* NULL = none */
  int png;
  int quiet;
  const char *resume;     /* --resume RUN_DIR, or NULL */
  int defining;           /* an option that --resume takes from the checkpoint was given */
  long robust;            /* --robust K: perturbed executions per candidate; 0 = nominal
                           * (default MG_RUN_ROBUST_DEFAULT with microga, 0 with paper) */
  long spread_samples;    /* --spread-samples N: validation of the best; -1 = the default */
  const char *robot;      /* --robot URI: in place of the world's robot, or NULL */
  const char *calibration;/* --calibration FILE: its spread and speeds, or NULL */
  mgSpread spread;        /* the robot's spread: the calibration's, else mgSpread_default() */
} RunOptions;

typedef struct RunEval {
  const mgCodec *codec;
  mgCache *cache;
  mgPool *pool;
  mgPlan *plans;          /* MG_RUN_BATCH_MAX */
  mgEvaluation *evs;      /* MG_RUN_BATCH_MAX */
  int *slot;              /* per request: index into plans/evs of its miss, or -1 (cache hit) */
  mgDistfield *field;     /* --algorithm microga: selection by geodesic distance; else NULL */
  double penalty_m;       /* collision penalty for the geodesic fitness (m) */
  mgRobustDef robust;     /* robust.samples 0: the nominal search */
} RunEval;

typedef struct RunProgress {
  int quiet, tty, total;
  const mgOptimiser *ga;  /* with cache: the best's plain distance for the progress line */
  const mgCache *cache;
  double start_s;
  mgConvergence conv;
  mgError err;
  int failed;
} RunProgress;

static double monotonicSeconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int parseSeed(const char *text, uint64_t *seed) {
  /* strtoull accepts "-1" and wraps it; a seed is digits only */
  char *end;
  errno = 0;
  unsigned long long v = strtoull(text, &end, 10);
  if (text[0] < '0' || text[0] > '9' || *end != '\0' || errno == ERANGE) {
    fprintf(stderr, "microga: --seed expects a whole number from 0 to %llu, not '%s'\n",
            (unsigned long long)UINT64_MAX, text);
    return -1;
  }
  *seed = (uint64_t)v;
  return 0;
}

static int drawSeed(uint64_t *seed, mgError *err) {
  FILE *fp = fopen("/dev/urandom", "rb");
  if (!fp || fread(seed, sizeof *seed, 1, fp) != 1) {
    if (fp) fclose(fp);
    return mgError_set(err, MG_EXIT_RUNTIME, "cannot read /dev/urandom for a seed (give --seed)");
  }
  fclose(fp);
  return 0;
}

/* the run's flags; the values double as getopt_long's return values */
typedef enum RunFlag {
  F_WORLD = 1, F_SEED, F_JOBS, F_OUT, F_GENERATIONS, F_CYCLE, F_MOVES, F_GOAL, F_TOLERANCE,
  F_STOP_AT_GOAL, F_ALGORITHM, F_RESTART, F_EXPORT, F_PNG, F_QUIET, F_RESUME,
  F_ROBUST, F_SPREAD_SAMPLES, F_ROBOT, F_CALIBRATION, F_COUNT
} RunFlag;

static const struct option kRunFlags[] = {
    {"world", required_argument, NULL, F_WORLD},
    {"seed", required_argument, NULL, F_SEED},
    {"jobs", required_argument, NULL, F_JOBS},
    {"out", required_argument, NULL, F_OUT},
    {"generations", required_argument, NULL, F_GENERATIONS},
    {"cycle", required_argument, NULL, F_CYCLE},
    {"moves", required_argument, NULL, F_MOVES},
    {"goal", required_argument, NULL, F_GOAL},
    {"tolerance", required_argument, NULL, F_TOLERANCE},
    {"stop-at-goal", no_argument, NULL, F_STOP_AT_GOAL},
    {"algorithm", required_argument, NULL, F_ALGORITHM},
    {"restart", required_argument, NULL, F_RESTART},
    {"export", required_argument, NULL, F_EXPORT},
    {"png", no_argument, NULL, F_PNG},
    {"quiet", no_argument, NULL, F_QUIET},
    {"resume", required_argument, NULL, F_RESUME},
    {"robust", required_argument, NULL, F_ROBUST},
    {"spread-samples", required_argument, NULL, F_SPREAD_SAMPLES},
    {"robot", required_argument, NULL, F_ROBOT},
    {"calibration", required_argument, NULL, F_CALIBRATION},
    {NULL, 0, NULL, 0},
};

/* the most moves a chromosome of the default gene widths holds (85 of
 * 24 bits in MG_CHROM_MAX), and never more than a plan's commands allow */
static long maxMoves(void) {
  mgCodec codec = mgCodec_default();
  long by_bits = MG_CHROM_MAX / (codec.turn_bits + codec.advance_bits);
  return by_bits < MG_RUN_MOVES_MAX ? by_bits : MG_RUN_MOVES_MAX;
}

/* the options a --resume takes; every other one defines the run and comes
 * from the checkpoint */
static int resumable(int flag) {
  return flag == F_JOBS || flag == F_EXPORT || flag == F_PNG || flag == F_QUIET ||
         flag == F_RESUME || flag == F_SPREAD_SAMPLES;
}

static int parseChoice(const char *flag, const char *v, RunOptions *o) {
  if (strcmp(flag, "--algorithm") == 0) {
    if ((o->algorithm = mgAlgorithms_find(v))) return 0;
    char names[256];
    mgAlgorithms_names(names, sizeof names);
    fprintf(stderr, "microga: --algorithm expects %s, not '%s'\n", names, v);
    return -1;
  }
  if (strcmp(v, "diversity") == 0) o->restart = MG_GA_RESTART_DIVERSITY;
  else if (strcmp(v, "none") == 0) o->restart = MG_GA_RESTART_NONE;
  else {
    fprintf(stderr, "microga: --restart expects diversity or none, not '%s'\n", v);
    return -1;
  }
  return 0;
}

/* a file or directory name: never empty */
static int parseName(const char *flag, const char *v, const char *what, const char **out) {
  if (!v[0]) {
    fprintf(stderr, "microga: %s needs a %s, not an empty string\n", flag, what);
    return -1;
  }
  *out = v;
  return 0;
}

/* one flag's value into o; -1 after printing why it is bad */
static int applyFlag(int flag, const char *v, RunOptions *o) {
  char name[32];
  snprintf(name, sizeof name, "--%s", kRunFlags[flag - F_WORLD].name);
  long n;
  mgError err = {0};
  mgExportFormat fmt;
  switch ((RunFlag)flag) {
    case F_WORLD: return parseName(name, v, "world file", &o->world);
    case F_OUT: return parseName(name, v, "directory name", &o->out);
    case F_RESUME: return parseName(name, v, "run directory", &o->resume);
    case F_ROBOT: return parseName(name, v, "model URI", &o->robot);
    case F_CALIBRATION: return parseName(name, v, "calibration file", &o->calibration);
    case F_ROBUST: return mgCli_parseLong(name, v, 0, MG_ROBUST_K_MAX, &o->robust);
    case F_SPREAD_SAMPLES:
      return mgCli_parseLong(name, v, 0, MG_ROBUST_SAMPLES_MAX, &o->spread_samples);
    case F_SEED: o->has_seed = 1; return parseSeed(v, &o->seed);
    case F_JOBS:
      if (mgCli_parseLong(name, v, 1, MG_POOL_JOBS_MAX, &n) != 0) return -1;
      o->jobs = (int)n;
      return 0;
    case F_GENERATIONS: return mgCli_parseLong(name, v, 1, MG_RUN_GENERATIONS_MAX, &o->generations);
    case F_CYCLE: return mgCli_parseLong(name, v, 1, MG_RUN_GENERATIONS_MAX, &o->cycle);
    case F_MOVES: return mgCli_parseLong(name, v, 1, maxMoves(), &o->moves);
    case F_GOAL: o->has_goal = 1; return mgCli_parseXY(name, v, o->goal);
    case F_TOLERANCE:
      if (mgCli_parseDouble(name, v, 0.0, MG_RUN_TOLERANCE_MAX_M, &o->tolerance_m) != 0) return -1;
      if (!(o->tolerance_m > 0.0)) {
        fprintf(stderr, "microga: --tolerance must be greater than 0 metres\n");
        return -1;
      }
      o->has_tolerance = 1;
      return 0;
    case F_ALGORITHM:
    case F_RESTART: return parseChoice(name, v, o);
    case F_EXPORT:
      if (mgExport_parseFormat(v, &fmt, &err) != 0) {
        mgCli_fail(&err);
        return -1;
      }
      o->export_format = v;
      return 0;
    case F_STOP_AT_GOAL: o->stop_at_goal = 1; return 0;
    case F_PNG: o->png = 1; return 0;
    case F_QUIET: o->quiet = 1; return 0;
    case F_COUNT: break;
  }
  return -1;
}

/* the flag text of the option getopt_long just returned: the whole
 * argument, which must name it in full (getopt_long also takes any
 * unambiguous abbreviation, which would make scripts depend on which
 * other flags exist) */
static int checkFullName(int argc, char **argv, int flag) {
  const char *name = kRunFlags[flag - F_WORLD].name;
  int at = optind - 1;
  if (optarg && at > 0 && optarg == argv[at]) at--; /* "--flag value" */
  const char *text = at < argc ? argv[at] : "";
  size_t len = strlen(name);
  if (strncmp(text, "--", 2) == 0 && strncmp(text + 2, name, len) == 0 &&
      (text[2 + len] == '\0' || text[2 + len] == '='))
    return 0;
  fprintf(stderr, "microga: unknown option '%s' (try --help; did you mean --%s?)\n", text, name);
  return -1;
}

/* getopt_long's complaint about argv[optind - 1], as one line */
static void reportBadFlag(int argc, char **argv, int rc) {
  const char *text = optind - 1 < argc ? argv[optind - 1] : "";
  if (rc == ':') fprintf(stderr, "microga: %s needs a value\n", text);
  else if (optopt >= F_WORLD && optopt < F_COUNT && strchr(text, '='))
    fprintf(stderr, "microga: --%s takes no value\n", kRunFlags[optopt - F_WORLD].name);
  else fprintf(stderr, "microga: unknown option '%s' (try --help)\n", text);
}

/* what the options leave to check once all are read */
static int checkOptions(RunOptions *o, int defining) {
  /* the improved search optimises for the robot's spread unless --robust 0;
   * the paper's stays its nominal search (a resumed run's comes from its
   * checkpoint) */
  if (o->robust < 0) o->robust = o->algorithm->geodesic ? MG_RUN_ROBUST_DEFAULT : 0;
  if (o->resume) {
    /* the run's definition comes from its checkpoint */
    if (!defining) return 0;
    fprintf(stderr, "microga: --resume takes only --jobs, --quiet, --png, --export and "
                    "--spread-samples; the other options come from the checkpoint\n");
    return -1;
  }
  if (!o->world) {
    fprintf(stderr, "microga: --world FILE is required (try --help)\n");
    return -1;
  }
  if (o->robust > 0 && !o->algorithm->geodesic) {
    fprintf(stderr, "microga: --robust needs --algorithm microga; --algorithm %s stays the "
                    "paper's nominal search\n", o->algorithm->name);
    return -1;
  }
  return 0;
}

/* the main run's command line (argv[0] is the program); every flag at
 * most once, "--flag value" or "--flag=value"; -1 after printing one line */
static int parseOptions(int argc, char **argv, RunOptions *o) {
  memset(o, 0, sizeof *o);
  o->algorithm = mgAlgorithms_find(MG_ALGORITHM_DEFAULT);
  o->cycle = 10;
  o->moves = mgCodec_default().moves;
  o->spread_samples = -1;
  o->robust = -1; /* not given */
  o->spread = mgSpread_default();
  int seen[F_COUNT] = {0}, defining = 0, rc;
  optind = 1;
  opterr = 0; /* one message of ours instead of getopt's */
  while ((rc = getopt_long(argc, argv, "+:", kRunFlags, NULL)) != -1) {
    if (rc < F_WORLD || rc >= F_COUNT) {
      reportBadFlag(argc, argv, rc);
      return -1;
    }
    if (checkFullName(argc, argv, rc) != 0) return -1;
    if (seen[rc]++) {
      fprintf(stderr, "microga: --%s given twice\n", kRunFlags[rc - F_WORLD].name);
      return -1;
    }
    if (!resumable(rc)) defining = 1;
    if (applyFlag(rc, optarg, o) != 0) return -1;
  }
  if (optind < argc) {
    fprintf(stderr, "microga: unexpected argument '%s' (try --help)\n", argv[optind]);
    return -1;
  }
  return checkOptions(o, defining);
}

/* --robust: the misses' perturbed executions, into their evaluations */
static int robustScores(RunEval *re, int misses, mgError *err) {
  mgRobustScore sc[MG_RUN_BATCH_MAX];
  double f[MG_RUN_BATCH_MAX];
  if (mgRobust_score(re->pool, &re->robust, re->plans, re->evs, misses, sc, f, err) != 0)
    return -1;
  for (int m = 0; m < misses; m++) {
    re->evs[m].robust_samples = sc[m].samples;
    re->evs[m].robust_successes = sc[m].successes;
    re->evs[m].robust_fitness = f[m];
  }
  return 0;
}

/* the GA's evaluator: cache first, then the pool for the misses */
static int evaluate(void *user, const mgChromosome *chroms, int n, double *fitness, mgError *err) {
  RunEval *re = user;
  if (n > MG_RUN_BATCH_MAX) return mgError_set(err, MG_EXIT_RUNTIME, "batch of %d too large", n);
  int misses = 0;
  const mgChromosome *miss_chrom[MG_RUN_BATCH_MAX];
  for (int i = 0; i < n; i++) {
    re->slot[i] = -1;
    if (mgCache_find(re->cache, &chroms[i])) continue;
    for (int m = 0; m < misses && re->slot[i] < 0; m++)
      if (memcmp(miss_chrom[m]->bit, chroms[i].bit, (size_t)chroms[i].nbits) == 0)
        re->slot[i] = m;
    if (re->slot[i] >= 0) continue;
    miss_chrom[misses] = &chroms[i];
    mgCodec_decode(re->codec, &chroms[i], &re->plans[misses]);
    re->slot[i] = misses++;
  }
  if (misses && mgPool_evaluate(re->pool, re->plans, misses, re->evs, err) != 0) return -1;
  if (misses && re->robust.samples > 0 && robustScores(re, misses, err) != 0) return -1;
  for (int m = 0; m < misses; m++)
    if (mgCache_insert(re->cache, miss_chrom[m], &re->evs[m], err) != 0) return -1;
  for (int i = 0; i < n; i++) {
    const mgEvaluation *ev = mgCache_find(re->cache, &chroms[i]);
    if (!ev) return mgError_set(err, MG_EXIT_RUNTIME, "fitness cache lost an entry");
    /* the improved algorithm selects by the way round the walls; what the
     summary reports stays the plain fitness of the cached evaluation */
    fitness[i] = re->robust.samples > 0 ? ev->robust_fitness
                 : re->field               ? mgDistfield_fitness(re->field, ev, re->penalty_m)
                                           : ev->fitness;
  }
  return 0;
}

/* the progress line's distance: the best's plain fitness (the straight
 * line, or at first contact + the penalty), what the summary reports;
 * never the distance field's guide or the robust fitness */
static double plainBest(const RunProgress *p, const mgGaReport *r) {
  if (!p->ga || !p->cache) return r->best;
  mgChromosome best;
  mgOptimiser_best(p->ga, &best, NULL);
  const mgEvaluation *ev = mgCache_find(p->cache, &best);
  return ev ? ev->fitness : r->best;
}

static void progress(void *user, const mgGaReport *r) {
  RunProgress *p = user;
  double elapsed = monotonicSeconds() - p->start_s;
  mgConvergenceRow row = {r->generation + 1, r->cycle, r->best, r->mean, r->evaluations, elapsed};
  if (!p->failed && mgConvergence_add(&p->conv, &row, &p->err) != 0) p->failed = 1;
  if (p->quiet) return;
  int done = r->generation + 1;
  double rate = elapsed > 0 ? (double)r->evaluations / elapsed : 0.0;
  double eta = done > 0 ? elapsed / done * (p->total - done) : 0.0;
  double best_m = plainBest(p, r);
  if (p->tty) {
    fprintf(stderr, "\rgeneration %d/%d  best %.4f m  %.0f eval/s  %.0f s left   ", done,
            p->total, best_m, rate, eta);
    fflush(stderr);
  } else if (r->cycle_ended || done == p->total) {
    fprintf(stderr, "cycle %d: generation %d/%d, best %.6f m, %ld evaluations, %.1f s\n",
            r->cycle + 1, done, p->total, best_m, r->evaluations, elapsed);
  }
}

/* what the extra outputs need */
typedef struct RunOutputs {
  const RunOptions *opt;
  const char *dir;
  const mgWorld *world;
  const mgPlan *plan;
  const mgEvaluation *best;
  const char *bits;
  uint64_t seed;
  const mgRobustStats *spread; /* the best plan's validation, or NULL */
} RunOutputs;

/* EXTRA OUTPUTS, after the run directory's own files: --export FORMAT writes
 * best.<ext> through export.h, --png renders best.log over the world into
 * best.png. Further outputs of a finished run belong here. */
static int writeExtraOutputs(const RunOutputs *o, mgError *err) {
  if (o->opt->export_format) {
    mgExportFormat fmt;
    if (mgExport_parseFormat(o->opt->export_format, &fmt, err) != 0) return -1;
    mgExportInfo info = mgExport_defaultInfo();
    info.world = o->opt->world;
    info.has_seed = 1;
    info.seed = o->seed;
    info.chromosome = o->bits;
    info.has_prediction = 1;
    info.final_x_m = o->best->sim.final_pos[0];
    info.final_y_m = o->best->sim.final_pos[1];
    info.final_yaw_deg = o->best->sim.final_rpy[2] * 180.0 / MG_PI;
    info.distance_m = o->best->distance_m;
    info.collided = o->best->collided;
    if (o->spread) {
      info.has_spread = 1;
      info.spread_samples = o->spread->n;
      info.spread_success_rate = o->spread->rate;
    }
    char name[64], path[4200];
    snprintf(name, sizeof name, "best.%s", mgExport_extension(fmt));
    if (mgRundir_path(o->dir, name, path, sizeof path, err) != 0 ||
        mgExport_writeFile(fmt, o->plan, &info, NULL, path, err) != 0)
      return -1;
  }
  if (o->opt->png) {
    /* best.png: the world and best.log from the default top view */
    char log_path[4200], png_path[4200];
    mgLog log;
    memset(&log, 0, sizeof log);
    if (mgRundir_path(o->dir, "best.log", log_path, sizeof log_path, err) != 0 ||
        mgRundir_path(o->dir, "best.png", png_path, sizeof png_path, err) != 0 ||
        mgStatelog_read(log_path, &log, err) != 0)
      return -1;
    mgRenderDef rdef = mgRender_defaultDef();
    int rc = mgRender_png(o->world, &log, &rdef, png_path, err);
    mgLog_free(&log);
    if (rc != 0) return -1;
  }
  return 0;
}

/* the summary on stdout; an error when stdout cannot take it (a full
 * disk, /dev/full), as for every other output */
static int printSummary(const char *dir, const mgEvaluation *best, const mgPlan *plan,
                        long evaluations, const mgPoolStats *ps, const mgRobustStats *spread,
                        int confirmed, double wall_s, mgError *err) {
  printf("best distance: %.6f m (%s%s)\n", best->fitness,
         best->reached ? "goal reached" : "goal not reached",
         best->collided ? ", collided: contact distance + penalty" : "");
  printf("plan:");
  for (int i = 0; i < plan->n; i++)
    printf("%s %s %.2f %s", i ? ";" : "", plan->cmd[i].type == MG_CMD_TURN ? "turn" : "advance",
           plan->cmd[i].value, plan->cmd[i].type == MG_CMD_TURN ? "deg" : "cm");
  printf("\nevaluations: %ld, simulations: %ld, failed: %ld\n", evaluations, ps->simulations,
         ps->failed_total);
  long steps = ps->simulated_steps + ps->reused_steps;
  printf("physics steps: %ld simulated, %ld reused from the prefix cache (%.1f%%)\n",
         ps->simulated_steps, ps->reused_steps, steps ? 100.0 * ps->reused_steps / steps : 0.0);
  if (best->robust_samples > 0)
    printf("optimised under the spread: %d of %d perturbed executions reach the goal%s\n",
           best->robust_successes, best->robust_samples,
           confirmed ? " (the fresh ones confirmed it: the run stopped there)" : "");
  if (spread)
    printf("under the robot's spread: %ld of %ld executions reach the goal untouched, %.1f%% "
           "(95%% interval %.1f-%.1f%%), %ld collide\n",
           spread->successes, spread->n, 100 * spread->rate, 100 * spread->wilson_lo,
           100 * spread->wilson_hi, spread->collisions);
  printf("wall time: %.2f s\nrun directory: %s\n", wall_s, dir);
  if (fflush(stdout) != 0 || ferror(stdout))
    return mgError_set(err, MG_EXIT_RUNTIME, "cannot write the summary to standard output: %s",
                       strerror(errno ? errno : EIO));
  return 0;
}

/* the run's checkpoint: its definition, its path, and the checkpoint a
 * --resume continues from (NULL for a new run) */
typedef struct RunCheckpoint {
  mgCheckpointDef def;
  char path[4200];
  mgCheckpoint *resume;
} RunCheckpoint;

/* the stop signals unblocked: a second one, while the interrupted run
 * writes its files, ends the process at once (rename keeps every file whole) */
static void allowSecondSignal(void) {
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGHUP);
  sigprocmask(SIG_UNBLOCK, &stop, NULL);
}

/* the run's generation budget: --generations, else the algorithm's default
 * (microga 450, at most 4,500 evaluations; paper 30 cycles of --cycle) */
static long runGenerations(const RunOptions *o) {
  mgGaDef def = mgGa_defaultDef();
  def.generations = (int)o->generations;
  if (o->robust > 0 && o->generations == 0) def.generations = MG_RUN_ROBUST_GENERATIONS;
  def.generations_per_cycle = (int)o->cycle;
  return mgOptimiser_budget(o->algorithm, &def);
}

#define MG_RUN_LEGS_STOP_M 0.02 /* --robust's route ends this near the goal's centre (m) */
#define MG_RUN_LEGS_CUT_M 0.04  /* its trace keeps this much wider of the walls than its legs (m) */
/* its clearance beyond the robot's radius, at most: more lengthens the way,
 * and each metre of it spreads the end (docs/optimiser.md, decision log) */
#define MG_RUN_LEGS_MARGIN_CM 15

/* one optimiser run: what runOptimiser's phases share */
typedef struct Run {
  const RunOptions *opt;
  const mgWorld *world;
  const char *dir;
  uint64_t seed;
  double start_s;
  RunCheckpoint *ck;
  mgGaDef def;
  double goal[2];         /* m */
  mgFitnessDef fit;       /* the pool keeps a pointer to it */
  mgPoolDef pdef;
  RunEval re;
  RunProgress prog;
  mgOptimiser *ga;
  mgPoolStats pstats;     /* the pool's counters once it is gone */
  int jobs;
  int stopped;            /* the stop signal that interrupted the run, else 0 */
  mgRobustStats spread;   /* the best plan under the robot's spread (spread.n 0: not run) */
  mgChromosome route;     /* the first population's way to the goal (def.route) */
  int confirm;            /* --robust: fresh samples that confirm a best plan (0: no stop rule) */
  int confirmed;          /* the run stopped on a confirmed best plan */
  int answered;           /* answer holds the final re-test's choice */
  mgChromosome answer;
} Run;

/* the distance field, built once here before any evaluation forks: the
 * improved algorithm's guide for selection (never a reported distance),
 * and for every run the check that the start is not closed in, a warning
 * because the inflation by the bounding radius is conservative. The grid
 * keeps to what the plan can reach (moves x the longest advance), so a far
 * obstacle neither widens nor coarsens it. A pending stop signal ends the
 * build with 128 + signal. */
static int setupField(Run *run, mgError *err) {
  const mgWorld *world = run->world;
  mgDistfieldDef fdef = mgDistfield_planDef(world, &run->def.codec);
  mgDistfield *field;
  if (mgDistfield_build(world, run->goal, &fdef, &field, err) != 0) return -1;
  char msg[sizeof err->msg];
  if (mgDistfield_checkStart(field, world, msg, sizeof msg))
    fprintf(stderr, "microga: warning: %s\n", msg);
  if (!run->opt->algorithm->geodesic) {
    mgDistfield_free(field);
    return 0;
  }
  run->re.field = field;
  run->re.penalty_m = run->fit.penalty_m;
  return 0;
}

/* the nominal improved search starts from the shortest way round the walls
 * (route.h; --robust from legsSetup's); the trace keeps out of a field
 * inflated MG_ROUTE_MARGIN_M more than the fitness's where it can */
static int routeSetup(Run *run, mgError *err) {
  const mgWorld *world = run->world;
  mgDistfieldDef fdef = mgDistfield_planDef(world, &run->def.codec);
  fdef.inflate_m += MG_ROUTE_MARGIN_M;
  mgDistfield *field;
  if (mgDistfield_build(world, run->goal, &fdef, &field, err) != 0) return -1;
  /* the trace ends halfway into the goal's tolerance */
  int moves = mgRoute_chromosome(field, run->re.field, world->start_xyzrpy[0],
                                 world->start_xyzrpy[1], world->start_xyzrpy[5],
                                 0.5 * run->def.goal_tolerance_m, &run->def.codec, &run->route);
  mgDistfield_free(field);
  if (moves > 0) run->def.route = &run->route;
  return 0;
}

/* --robust starts from a way well clear of the walls: the legs (route.h)
 * in the field inflated the most, of MG_RUN_LEGS_MARGIN_CM down to 5 cm
 * beyond the fitness's, that still reach the goal's centre within the
 * plan's moves; none (a hard stage's way may need every move at full
 * length): the nominal search's route */
static int legsSetup(Run *run, mgError *err) {
  const mgWorld *world = run->world;
  for (int margin_cm = MG_RUN_LEGS_MARGIN_CM; margin_cm >= 5; margin_cm--) {
    mgDistfield *field[2] = {NULL, NULL};
    for (int k = 0; k < 2; k++) {
      mgDistfieldDef fdef = mgDistfield_planDef(world, &run->def.codec);
      fdef.inflate_m += margin_cm / 100.0 + k * MG_RUN_LEGS_CUT_M;
      if (mgDistfield_build(world, run->goal, &fdef, &field[k], err) != 0) {
        mgDistfield_free(field[0]);
        return -1;
      }
    }
    int moves = mgRoute_legs(field[1], field[0], world->start_xyzrpy[0], world->start_xyzrpy[1],
                             world->start_xyzrpy[5], MG_RUN_LEGS_STOP_M, &run->def.codec,
                             &run->route);
    mgDistfield_free(field[0]);
    mgDistfield_free(field[1]);
    if (moves > 0) {
      run->def.route = &run->route;
      return 0;
    }
  }
  return routeSetup(run, err);
}

/* the GA definition, evaluator, cache, pool and optimiser of a run; for
 * --resume with the checkpoint's state put back */
static int runSetup(Run *run, mgError *err) {
  const RunOptions *opt = run->opt;
  const mgWorld *world = run->world;
  mgGaDef *def = &run->def;
  *def = mgGa_defaultDef();
  def->generations_per_cycle = (int)opt->cycle;
  def->generations = (int)runGenerations(opt);
  def->codec.moves = (int)opt->moves;
  def->restart = opt->restart;
  def->stop_at_goal = opt->stop_at_goal;
  def->goal_tolerance_m = opt->has_tolerance ? opt->tolerance_m : world->goal_tolerance_m;
  def->seed = run->seed;
  run->goal[0] = opt->has_goal ? opt->goal[0] : world->goal[0];
  run->goal[1] = opt->has_goal ? opt->goal[1] : world->goal[1];
  run->fit = mgFitness_def(run->goal, def->goal_tolerance_m, def->collision_penalty_radii,
                           world->robot.bounding_radius_m);
  run->pdef = mgPool_defaultDef();
  run->pdef.jobs = opt->jobs;
  run->pdef.faults = getenv("MICROGA_TEST_FAULT");
  RunEval *re = &run->re;
  re->codec = &def->codec;
  re->plans = malloc(sizeof *re->plans * MG_RUN_BATCH_MAX);
  re->evs = malloc(sizeof *re->evs * MG_RUN_BATCH_MAX);
  re->slot = malloc(sizeof *re->slot * MG_RUN_BATCH_MAX);
  if (!re->plans || !re->evs || !re->slot) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  if (setupField(run, err) != 0) return -1;
  if (opt->robust > 0) {
    re->robust.spread = opt->spread;
    re->robust.samples = (int)opt->robust;
    re->robust.race = opt->robust < MG_RUN_ROBUST_RACE ? (int)opt->robust : MG_RUN_ROBUST_RACE;
    re->robust.race_fail = MG_RUN_ROBUST_RACE_FAIL;
    re->robust.stream = mgSpread_stream(run->seed, MG_SPREAD_STREAM_OPTIMISE);
    re->robust.tolerance_m = def->goal_tolerance_m;
    re->robust.field = re->field;
    re->robust.penalty_m = run->fit.penalty_m;
    /* each turn's spread grows with its size: 275 deg is -85 deg the long way */
    def->codec.short_turns = 1;
    /* checkpointed sample counts stay within MG_ROBUST_K_MAX */
    run->confirm = MG_ROBUST_K_MAX - re->robust.samples;
    if (run->confirm > MG_RUN_ROBUST_CONFIRM) run->confirm = MG_RUN_ROBUST_CONFIRM;
  }
  if (re->field && opt->robust == 0 && routeSetup(run, err) != 0) return -1;
  if (re->field && opt->robust > 0 && legsSetup(run, err) != 0) return -1;
  if (mgGa_validate(def, err) != 0 || mgCache_create(mgCodec_bits(&def->codec), &re->cache, err) != 0 ||
      mgPool_create(world, &run->fit, &run->pdef, &re->pool, err) != 0 ||
      mgOptimiser_create(opt->algorithm, def, evaluate, re, &run->ga, err) != 0)
    return -1;
  run->prog.ga = run->ga;
  run->prog.cache = re->cache;
  run->prog.quiet = opt->quiet;
  run->prog.tty = isatty(STDERR_FILENO);
  run->prog.total = mgGa_totalGenerations(def);
  run->prog.start_s = run->start_s;
  if (!run->ck->resume) {
    /* an earlier run's checkpoint in this directory must not outlive the
     * files this run replaces (a --resume would continue the other run) */
    unlink(run->ck->path);
    return 0;
  }
  /* the state, cache, counters and rows at the checkpoint; elapsed time
   * goes on from the checkpoint's last row */
  mgPoolStats stats;
  mgConvergence *conv = &run->prog.conv;
  mgCheckpointCheck check = {&run->fit, evaluate, re};
  if (mgCheckpoint_restore(run->ck->resume, run->ga, re->cache, &stats, conv, &check, err) != 0)
    return -1;
  mgPool_restoreStats(re->pool, &stats);
  if (conv->n > 0) run->prog.start_s = monotonicSeconds() - conv->rows[conv->n - 1].elapsed_s;
  return mgRundir_writeConvergence(run->dir, conv, err);
}

/* the run's answer among the optimiser's best and the --robust plans tried
 * on fresh samples (confirmBest): the largest share of its samples
 * passed, then the most samples, the lowest fitness, the lowest bits. The
 * K samples a plan was selected on flatter it, K + the fresh ones less so:
 * a later best that passed its K may be worse than an earlier one tried */
typedef struct BestChoice {
  int samples;
  mgChromosome best;
  const mgEvaluation *ev;
} BestChoice;

static int betterChoice(const mgEvaluation *a, const mgChromosome *ca, const mgEvaluation *b,
                        const mgChromosome *cb) {
  long share = (long)a->robust_successes * b->robust_samples -
               (long)b->robust_successes * a->robust_samples;
  if (share != 0) return share > 0;
  if (a->robust_samples != b->robust_samples) return a->robust_samples > b->robust_samples;
  if (a->robust_fitness != b->robust_fitness) return a->robust_fitness < b->robust_fitness;
  return memcmp(ca->bit, cb->bit, (size_t)ca->nbits) < 0;
}

static int visitChoice(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  BestChoice *bc = user;
  if (ev->reached && ev->robust_samples > bc->samples && betterChoice(ev, c, bc->ev, &bc->best))
    bc->best = *c, bc->ev = ev;
  return 0;
}

static void runBest(const Run *run, mgChromosome *best) {
  if (run->answered) {
    *best = run->answer;
    return;
  }
  mgOptimiser_best(run->ga, best, NULL);
  const mgEvaluation *ev = mgCache_find(run->re.cache, best);
  if (run->re.robust.samples == 0 || !ev || !ev->reached) return;
  BestChoice bc = {run->re.robust.samples, *best, ev};
  mgCache_forEach(run->re.cache, visitChoice, &bc);
  *best = bc.best;
}

/* the final re-test's candidates: the MG_RUN_ROBUST_FINALISTS tried plans
 * that rank first by betterChoice */
typedef struct Finalists {
  int samples, n;
  mgChromosome c[MG_RUN_ROBUST_FINALISTS + 1];
  const mgEvaluation *ev[MG_RUN_ROBUST_FINALISTS + 1];
} Finalists;

static int visitFinalist(void *user, const mgChromosome *c, const mgEvaluation *ev) {
  Finalists *f = user;
  const int last = MG_RUN_ROBUST_FINALISTS - 1;
  if (!ev->reached || ev->robust_samples <= f->samples) return 0;
  if (f->n > last && !betterChoice(ev, c, f->ev[last], &f->c[last])) return 0;
  int at = f->n > last ? last : f->n++;
  for (; at > 0 && betterChoice(ev, c, f->ev[at - 1], &f->c[at - 1]); at--)
    f->c[at] = f->c[at - 1], f->ev[at] = f->ev[at - 1];
  f->c[at] = *c, f->ev[at] = ev;
  return 0;
}

/* --robust, a run the stop rule did not end: its best tried plans and its
 * start (when that reached the goal) on MG_RUN_ROBUST_FINAL fresh samples
 * each, after the confirmation's (so none was selected on them); the
 * answer is the one that passed the largest share of all its samples. The
 * 64 samples of a tried plan cannot tell 95 % from 98 %: a best found late
 * that passed them is often worse than the start (docs/optimiser.md) */
static int finalRetest(Run *run, mgError *err) {
  RunEval *re = &run->re;
  Finalists f = {.samples = re->robust.samples};
  mgCache_forEach(re->cache, visitFinalist, &f);
  const mgEvaluation *start = run->def.route ? mgCache_find(re->cache, run->def.route) : NULL;
  int has_start = 0;
  for (int i = 0; start && i < f.n; i++)
    has_start |= memcmp(f.c[i].bit, run->def.route->bit, (size_t)f.c[i].nbits) == 0;
  if (start && start->reached && !has_start) f.c[f.n] = *run->def.route, f.ev[f.n++] = start;
  mgRobustScore best = {0, 0, 0.0};
  mgSpread spread = run->opt->spread;
  for (int i = 0; i < f.n; i++) {
    mgRobustScore sc = {f.ev[i]->robust_samples, f.ev[i]->robust_successes, 0.0};
    mgCodec_decode(re->codec, &f.c[i], &re->plans[0]);
    if (mgRobust_confirm(re->pool, &re->robust, &spread, &re->plans[0],
                         re->robust.samples + run->confirm, MG_RUN_ROBUST_FINAL, &sc, err) != 0) {
      run->stopped = mgPool_stopSignal(re->pool);
      run->answered = 0;
      return run->stopped ? 0 : -1;
    }
    if (!run->answered || (long)sc.successes * best.samples > (long)best.successes * sc.samples) {
      best = sc;
      run->answer = f.c[i];
      run->answered = 1;
    }
  }
  return 0;
}

/* the best plan's success rate under the robot's spread, on the validate
 * stream (never the samples it was optimised on): --spread-samples N,
 * by default MG_RUN_SPREAD_SAMPLES for a robust run and none otherwise */
static int validateBest(Run *run, mgError *err) {
  long n = run->opt->spread_samples >= 0 ? run->opt->spread_samples
           : run->opt->robust > 0        ? MG_RUN_SPREAD_SAMPLES
                                         : 0;
  if (n == 0) return 0;
  mgChromosome best;
  runBest(run, &best);
  mgPlan *plan = &run->re.plans[0];
  mgCodec_decode(&run->def.codec, &best, plan);
  mgSpread spread = run->opt->spread;
  uint64_t stream = mgSpread_stream(run->seed, MG_SPREAD_STREAM_VALIDATE);
  if (mgRobust_run(run->re.pool, &spread, plan, stream, n, &run->spread, NULL, err) == 0) return 0;
  run->stopped = mgPool_stopSignal(run->re.pool);
  return run->stopped ? 0 : -1;
}

/* generations until done or a stop signal, with checkpoints after every
 * cycle end and at least every MG_RUN_CHECKPOINT_EVERY generations; the
 * pool is freed at the end (its counters kept) */
/* --robust: the best plan's cache entry when it passed all K scored samples
 * (and so is or was up for confirmation), else NULL */
static const mgEvaluation *perfectBest(const Run *run, mgChromosome *best) {
  const RunEval *re = &run->re;
  if (re->robust.samples == 0 || run->confirm == 0) return NULL;
  mgOptimiser_best(run->ga, best, NULL);
  const mgEvaluation *ev = mgCache_find(re->cache, best);
  if (!ev || !ev->reached || ev->robust_samples < re->robust.samples ||
      ev->robust_successes < re->robust.samples)
    return NULL;
  return ev;
}

/* --robust: a best plan that passed all K scored samples is tried on
 * run->confirm fresh ones of the true spread. The count goes into its cache
 * entry (samples and successes; the fitness stays the K samples' one), so
 * the checkpoint keeps it and a resumed run neither repeats nor loses it */
static int confirmBest(Run *run, mgError *err) {
  mgChromosome best;
  const mgEvaluation *found = perfectBest(run, &best);
  if (!found || found->robust_samples > run->re.robust.samples) return 0;
  mgEvaluation ev = *found;
  mgRobustScore sc = {ev.robust_samples, ev.robust_successes, 0.0};
  mgSpread spread = run->opt->spread;
  mgCodec_decode(run->re.codec, &best, &run->re.plans[0]);
  /* numbered after the scored ones: samples K.. of the optimise stream */
  if (mgRobust_confirm(run->re.pool, &run->re.robust, &spread, &run->re.plans[0],
                       run->re.robust.samples, run->confirm, &sc, err) != 0)
    return -1;
  ev.robust_samples = sc.samples;
  ev.robust_successes = sc.successes;
  return mgCache_insert(run->re.cache, &best, &ev, err);
}

/* the optimiser's budget, a robust run's simulations (counted without
 * retries, which depend on the machine's load), or a confirmed best plan */
static int bestConfirmed(const Run *run) {
  mgChromosome best;
  const mgEvaluation *ev = perfectBest(run, &best);
  return ev && ev->robust_samples > run->re.robust.samples &&
         ev->robust_samples - ev->robust_successes <= MG_RUN_ROBUST_CONFIRM_FAIL;
}

static int runDone(const Run *run) {
  const mgPoolStats *ps = mgPool_stats(run->re.pool);
  if (mgOptimiser_done(run->ga)) return 1;
  if (run->opt->robust == 0) return 0;
  return bestConfirmed(run) || ps->simulations - ps->retried >= MG_RUN_ROBUST_SIMULATIONS;
}

static int runLoop(Run *run, mgError *err) {
  int since_checkpoint = 0;
  run->stopped = 0;
  while (!runDone(run)) {
    mgGaReport r;
    if (mgOptimiser_step(run->ga, &r, err) != 0) {
      if ((run->stopped = mgPool_stopSignal(run->re.pool)) == 0) return -1;
      allowSecondSignal();
      break;
    }
    progress(&run->prog, &r);
    if (confirmBest(run, err) != 0) {
      if ((run->stopped = mgPool_stopSignal(run->re.pool)) == 0) return -1;
      allowSecondSignal();
      break;
    }
    if (run->prog.failed) {
      *err = run->prog.err;
      return -1;
    }
    if ((r.cycle_ended || ++since_checkpoint >= MG_RUN_CHECKPOINT_EVERY || runDone(run)) &&
        mgCheckpoint_write(run->ck->path, &run->ck->def, run->ga, run->re.cache,
                           mgPool_stats(run->re.pool), &run->prog.conv, err) != 0)
      return -1;
    if (r.cycle_ended || since_checkpoint >= MG_RUN_CHECKPOINT_EVERY) since_checkpoint = 0;
  }
  if (run->prog.tty && !run->prog.quiet) fputc('\n', stderr);
  run->confirmed = !run->stopped && bestConfirmed(run);
  if (!run->stopped && !run->confirmed && run->confirm > 0 && finalRetest(run, err) != 0)
    return -1;
  if (!run->stopped && validateBest(run, err) != 0) return -1;
  /* no more simulations in workers: the scratch directory goes now, so a
   * second signal while the outputs are written leaves nothing in TMPDIR */
  run->pstats = *mgPool_stats(run->re.pool);
  run->jobs = mgPool_jobs(run->re.pool);
  mgPool_free(run->re.pool);
  run->re.pool = NULL;
  return 0;
}

/* the summary of the run whose best is ev (best.chromosome and best.plan) */
static mgRunSummary runSummary(const Run *run, const mgChromosome *best, const mgPlan *plan,
                               const mgEvaluation *ev) {
  mgOptimiserCounters n = mgOptimiser_counters(run->ga);
  mgRunSummary s = {0};
  s.world = run->opt->world;
  s.seed = run->seed;
  s.algorithm = run->opt->algorithm->name;
  s.restart = run->def.restart == MG_GA_RESTART_DIVERSITY ? "diversity" : "none";
  s.stop_at_goal = run->def.stop_at_goal;
  s.jobs = run->jobs;
  s.generations = n.generation;
  s.evaluations = n.evaluations;
  s.simulations = run->pstats.simulations;
  s.simulated_steps = run->pstats.simulated_steps;
  s.reused_steps = run->pstats.reused_steps;
  s.goal[0] = run->goal[0];
  s.goal[1] = run->goal[1];
  s.goal_tolerance_m = run->def.goal_tolerance_m;
  s.best_chromosome = best;
  s.best_plan = plan;
  s.best = ev;
  s.wall_seconds = monotonicSeconds() - run->start_s;
  s.failed_total = run->pstats.failed_total;
  s.failed_by_kind = run->pstats.failed;
  s.version = MICROGA_VERSION;
  s.interrupted = run->stopped != 0;
  s.retried = run->pstats.retried;
  s.robust = run->opt->robust;
  s.spread = run->spread.n > 0 ? &run->spread : NULL;
  return s;
}

/* the best so far into the run directory (best.log re-simulated, every
 * file, the extra outputs), then the summary on stdout */
static int runFinish(Run *run, mgError *err) {
  mgChromosome best;
  runBest(run, &best);
  const mgEvaluation *found = mgCache_find(run->re.cache, &best);
  if (!found && run->stopped)
    return mgError_set(err, MG_EXIT_RUNTIME,
                       "interrupted by signal %d before any plan was evaluated", run->stopped);
  if (!found)
    return mgError_set(err, MG_EXIT_RUNTIME, "the best chromosome is missing from the cache");
  if (run->stopped && !run->opt->quiet)
    fprintf(stderr,
            "microga: interrupted by signal %d after %d generations; writing the best so far\n",
            run->stopped, mgOptimiser_counters(run->ga).generation);
  mgEvaluation ev = *found;
  mgPlan *plan = &run->re.plans[0];
  mgCodec_decode(&run->def.codec, &best, plan);

  /* best.log: the fitness's own semantics (stop at contact), every step */
  mgSimDef logdef = run->pdef.sim;
  logdef.record_period = 1;
  mgSimResult again;
  if (mgRundir_writeBestLog(run->dir, run->world, plan, &logdef, &again, err) != 0) return -1;
  if (ev.failure == MG_EVAL_OK &&
      memcmp(again.final_pos, ev.sim.final_pos, sizeof again.final_pos) != 0 && !run->opt->quiet)
    fprintf(stderr, "microga: warning: best.log's final pose differs from the evaluation's\n");

  mgRunSummary s = runSummary(run, &best, plan, &ev);
  if (mgRundir_writeConvergence(run->dir, &run->prog.conv, err) != 0 ||
      mgRundir_writeBest(run->dir, &s, err) != 0 || mgRundir_writeSummary(run->dir, &s, err) != 0)
    return -1;
  char bits[MG_CHROM_MAX + 1];
  mgChromosome_format(&best, bits);
  RunOutputs outs = {run->opt, run->dir,  run->world, plan,
                     &ev,      bits,      run->seed,  run->spread.n > 0 ? &run->spread : NULL};
  if (writeExtraOutputs(&outs, err) != 0) return -1;
  /* a finished run needs no checkpoint; an interrupted one resumes from it */
  if (!run->stopped) unlink(run->ck->path);
  if (!run->opt->quiet)
    return printSummary(run->dir, &ev, plan, s.evaluations, &run->pstats, s.spread,
                        run->confirmed,
                        s.wall_seconds, err);
  return 0;
}

/* the whole optimiser run into dir; *stopped = the stop signal that
 * interrupted it (its best so far is then written), else 0 */
static int runOptimiser(const RunOptions *opt, const mgWorld *world, const char *dir,
                        uint64_t seed, double start_s, RunCheckpoint *ck, int *stopped,
                        mgError *err) {
  Run run;
  memset(&run, 0, sizeof run);
  run.opt = opt;
  run.world = world;
  run.dir = dir;
  run.seed = seed;
  run.start_s = start_s;
  run.ck = ck;
  int rc = -1;
  if (runSetup(&run, err) == 0 && runLoop(&run, err) == 0) rc = runFinish(&run, err);
  *stopped = run.stopped;
  mgOptimiser_free(run.ga);
  mgPool_free(run.re.pool);
  mgCache_free(run.re.cache);
  mgDistfield_free(run.re.field);
  mgConvergence_free(&run.prog.conv);
  free(run.re.plans);
  free(run.re.evs);
  free(run.re.slot);
  return rc;
}

/* the definition a checkpoint records, from the options and the loaded world */
static int checkpointDef(const RunOptions *o, const mgWorld *world, uint64_t seed,
                         mgCheckpointDef *d, mgError *err) {
  memset(d, 0, sizeof *d);
  snprintf(d->world, sizeof d->world, "%s", o->world);
  snprintf(d->world_path, sizeof d->world_path, "%s", world->path);
  if (!getcwd(d->world_dir, sizeof d->world_dir)) d->world_dir[0] = '\0';
  if (mgCheckpoint_hashFile(world->path, &d->world_hash, err) != 0 ||
      mgCheckpoint_hashFile(world->robot.path, &d->model_hash, err) != 0)
    return -1;
  /* the checkpoint does not record --calibration: its hash in the model's
   * makes a resume (which loads neither) refuse instead of going on under
   * the default spread and speeds */
  uint64_t cal_hash;
  if (o->calibration) {
    if (mgCheckpoint_hashFile(o->calibration, &cal_hash, err) != 0) return -1;
    d->model_hash ^= cal_hash;
  }
  d->seed = seed;
  d->algorithm = o->algorithm;
  d->restart = o->restart;
  d->generations = runGenerations(o);
  d->cycle = o->cycle;
  d->moves = o->moves;
  d->has_goal = o->has_goal;
  d->goal[0] = o->goal[0];
  d->goal[1] = o->goal[1];
  d->has_tolerance = o->has_tolerance;
  d->tolerance_m = o->tolerance_m;
  d->stop_at_goal = o->stop_at_goal;
  d->robust = o->robust;
  return 0;
}

/* --resume DIR: the options from DIR/checkpoint; its world must be the
 * same bytes (world file and robot model) as when the run started.
 * Returns the exit status (0 to go on); errors are printed */
static int resumeRun(RunOptions *o, RunCheckpoint *ck, mgWorld **world) {
  mgError e = {0}, *err = &e;
  if (mgRundir_path(o->resume, MG_CHECKPOINT_NAME, ck->path, sizeof ck->path, err) != 0 ||
      mgCheckpoint_read(ck->path, &ck->resume, err) != 0)
    return mgCli_fail(err);
  const mgCheckpointDef *d = mgCheckpoint_def(ck->resume);
  /* the limits the command line would have enforced */
  const char *over = d->generations > MG_RUN_GENERATIONS_MAX ? "generations"
                     : d->cycle > MG_RUN_GENERATIONS_MAX     ? "cycle"
                     : d->moves > maxMoves()                 ? "moves"
                     : d->has_tolerance && d->tolerance_m > MG_RUN_TOLERANCE_MAX_M ? "tolerance"
                                                                                   : NULL;
  if (over) {
    mgCheckpoint_failAt(ck->resume, over, "beyond what the command line accepts", err);
    return mgCli_fail(err);
  }
  ck->def = *d;
  o->world = ck->def.world;
  o->has_seed = 1;
  o->seed = d->seed;
  o->out = o->resume;
  o->generations = d->generations;
  o->cycle = d->cycle;
  o->moves = d->moves;
  o->has_goal = d->has_goal;
  o->goal[0] = d->goal[0];
  o->goal[1] = d->goal[1];
  o->has_tolerance = d->has_tolerance;
  o->tolerance_m = d->tolerance_m;
  o->stop_at_goal = d->stop_at_goal;
  o->robust = d->robust;
  o->algorithm = d->algorithm;
  o->restart = d->restart;
  /* the world as the run opened it: from the same directory the same
   * path (so best.log's header is the same), from elsewhere through the
   * directory the run started in */
  char path[8200], cwd[4096];
  if (d->world_path[0] == '/' || !d->world_dir[0] ||
      (getcwd(cwd, sizeof cwd) && strcmp(cwd, d->world_dir) == 0))
    snprintf(path, sizeof path, "%s", d->world_path);
  else
    snprintf(path, sizeof path, "%s/%s", d->world_dir, d->world_path);
  int status = mgCli_loadWorld(path, world);
  if (status != 0) return status;
  uint64_t wh, mh;
  if (mgCheckpoint_hashFile((*world)->path, &wh, err) != 0 ||
      mgCheckpoint_hashFile((*world)->robot.path, &mh, err) != 0)
    return mgCli_fail(err);
  if (wh != d->world_hash || mh != d->model_hash) {
    mgError_set(err, MG_EXIT_INPUT,
                "%s: the %s changed since the checkpoint was written (%s); refusing to resume",
                ck->path, wh != d->world_hash ? "world file" : "robot model",
                wh != d->world_hash ? (*world)->path : (*world)->robot.path);
    return mgCli_fail(err);
  }
  return 0;
}

/* restores the caller's signal mask; after a stop by signal (status
 * 128 + signal, from the load, the distance field or the pool) the pending
 * stop signals are taken first, so restoring the mask cannot kill the
 * process after its status and files are decided */
static void restoreSignals(int status, const sigset_t *stop, const sigset_t *old) {
  struct timespec none = {0, 0};
  if (status > 128)
    while (sigtimedwait(stop, NULL, &none) > 0) {
    }
  sigprocmask(SIG_SETMASK, old, NULL);
}

int mgCli_run(int argc, char **argv) {
  double start_s = monotonicSeconds();
  RunOptions opt;
  if (parseOptions(argc, argv, &opt) != 0) return MG_EXIT_USAGE;
  mgError err = {0};
  uint64_t seed = opt.seed;
  if (!opt.has_seed && !opt.resume) {
    if (drawSeed(&seed, &err) != 0) return mgCli_fail(&err);
    if (!opt.quiet) fprintf(stderr, "microga: seed %llu\n", (unsigned long long)seed);
  }
  /* ^C / SIGTERM stay pending during the run; the pool notices them, stops
   * its children and the run ends through the normal clean-up (status 1) */
  sigset_t stop, old;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGHUP);
  sigprocmask(SIG_BLOCK, &stop, &old);
  mgWorld *world = NULL;
  RunCheckpoint ck;
  memset(&ck, 0, sizeof ck);
  int status = 0;
  /* loading polls for those signals (mgWorld_load): one that stops it ends
   * the run here with 128 + signal and its message, before the run
   * directory exists (a resumed run's directory is left as it was) */
  if (opt.resume) {
    if ((status = resumeRun(&opt, &ck, &world)) != 0) {
      mgCheckpoint_free(ck.resume);
      mgWorld_free(world);
      world = NULL;
    } else {
      seed = opt.seed;
    }
  } else {
    status = mgCli_loadWorldRobot(opt.world, opt.robot, &world);
    mgError cerr = {0};
    if (status == 0 && opt.calibration &&
        (status = mgCli_applyCalibration(world, opt.calibration, &opt.spread)) != 0)
      mgWorld_free(world);
    if (status == 0 && mgWorld_check(world, &cerr) != 0) {
      mgWorld_free(world);
      status = mgCli_fail(&cerr);
    }
  }
  if (status != 0) {
    restoreSignals(status, &stop, &old);
    return status;
  }

  char dir[4096];
  if (opt.out) {
    snprintf(dir, sizeof dir, "%s", opt.out);
  } else {
    /* runs/<world file name without directory and extension>-<seed> */
    const char *base = strrchr(opt.world, '/');
    base = base ? base + 1 : opt.world;
    size_t len = strcspn(base, ".");
    if (len == 0) len = strlen(base);
    snprintf(dir, sizeof dir, "runs/%.*s-%llu", (int)len, base, (unsigned long long)seed);
  }
  int stopped = 0;
  if (mgRundir_create(dir, &err) != 0 || mgRundir_lock(dir, &err) != 0 ||
      (!ck.resume && (checkpointDef(&opt, world, seed, &ck.def, &err) != 0 ||
                      mgRundir_path(dir, MG_CHECKPOINT_NAME, ck.path, sizeof ck.path, &err) != 0)) ||
      runOptimiser(&opt, world, dir, seed, start_s, &ck, &stopped, &err) != 0)
    status = mgCli_fail(&err);
  /* as a shell reports a death by that signal, also when nothing could be
   * written (the message above says why) */
  if (stopped) status = 128 + stopped;
  restoreSignals(status, &stop, &old);
  mgCheckpoint_free(ck.resume);
  mgWorld_free(world);
  return status;
}

