/* `microga --world FILE ...`: the optimiser run (README: Optimising).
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
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "microga/cache.h"
#include "microga/checkpoint.h"
#include "microga/distfield.h"
#include "microga/export.h"
#include "microga/fitness.h"
#include "microga/ga.h"
#include "microga/pool.h"
#include "microga/render.h"
#include "microga/rundir.h"

#define MG_RUN_GENERATIONS_MAX 10000000L
#define MG_RUN_MOVES_MAX (MG_PLAN_MAX / 2)
#define MG_RUN_TOLERANCE_MAX_M 1000.0
#define MG_RUN_BATCH_MAX 16 /* the GA asks for at most 15 at once */
#define MG_RUN_CHECKPOINT_EVERY 10 /* generations between checkpoints at most */
#define MG_RUN_MICROGA_GENERATIONS 450 /* the default algorithm's budget: 4,500 evaluations */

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
  mgGaAlgorithm algorithm;
  mgGaRestart restart;
  const char *export_format; /* NULL = none */
  int png;
  int quiet;
  const char *resume;     /* --resume RUN_DIR, or NULL */
  int defining;           /* an option that --resume takes from the checkpoint was given */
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
} RunEval;

typedef struct RunProgress {
  int quiet, tty, total;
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

static int parseOptions(int argc, char **argv, RunOptions *o) {
  memset(o, 0, sizeof *o);
  o->algorithm = MG_GA_MICROGA; /* measured better than paper on every shipped world (README) */
  o->cycle = 10;
  o->moves = mgCodec_default().moves;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = NULL;
    long n;
    if (strcmp(a, "--stop-at-goal") == 0) {
      o->stop_at_goal = 1;
      o->defining = 1;
    } else if (strcmp(a, "--png") == 0) {
      o->png = 1;
    } else if (strcmp(a, "--quiet") == 0) {
      o->quiet = 1;
    } else if (strcmp(a, "--world") == 0 || strcmp(a, "--seed") == 0 ||
               strcmp(a, "--jobs") == 0 || strcmp(a, "--out") == 0 ||
               strcmp(a, "--generations") == 0 || strcmp(a, "--cycle") == 0 ||
               strcmp(a, "--moves") == 0 || strcmp(a, "--goal") == 0 ||
               strcmp(a, "--tolerance") == 0 || strcmp(a, "--algorithm") == 0 ||
               strcmp(a, "--restart") == 0 || strcmp(a, "--export") == 0 ||
               strcmp(a, "--resume") == 0) {
      if (mgCli_value(argc, argv, &i, &v) != 0) return -1;
      if (strcmp(a, "--jobs") != 0 && strcmp(a, "--export") != 0 && strcmp(a, "--resume") != 0)
        o->defining = 1;
      if (strcmp(a, "--resume") == 0) {
        if (!v[0]) {
          fprintf(stderr, "microga: --resume needs a run directory\n");
          return -1;
        }
        o->resume = v;
      } else if (strcmp(a, "--world") == 0) {
        o->world = v;
      } else if (strcmp(a, "--seed") == 0) {
        if (parseSeed(v, &o->seed) != 0) return -1;
        o->has_seed = 1;
      } else if (strcmp(a, "--jobs") == 0) {
        if (mgCli_parseLong(a, v, 1, MG_POOL_JOBS_MAX, &n) != 0) return -1;
        o->jobs = (int)n;
      } else if (strcmp(a, "--out") == 0) {
        if (!v[0]) {
          fprintf(stderr, "microga: --out needs a directory name\n");
          return -1;
        }
        o->out = v;
      } else if (strcmp(a, "--generations") == 0) {
        if (mgCli_parseLong(a, v, 1, MG_RUN_GENERATIONS_MAX, &o->generations) != 0) return -1;
      } else if (strcmp(a, "--cycle") == 0) {
        if (mgCli_parseLong(a, v, 1, MG_RUN_GENERATIONS_MAX, &o->cycle) != 0) return -1;
      } else if (strcmp(a, "--moves") == 0) {
        if (mgCli_parseLong(a, v, 1, MG_RUN_MOVES_MAX, &o->moves) != 0) return -1;
      } else if (strcmp(a, "--goal") == 0) {
        if (mgCli_parseXY(a, v, o->goal) != 0) return -1;
        o->has_goal = 1;
      } else if (strcmp(a, "--tolerance") == 0) {
        if (mgCli_parseDouble(a, v, 0.0, MG_RUN_TOLERANCE_MAX_M, &o->tolerance_m) != 0) return -1;
        if (!(o->tolerance_m > 0.0)) {
          fprintf(stderr, "microga: --tolerance must be greater than 0 metres\n");
          return -1;
        }
        o->has_tolerance = 1;
      } else if (strcmp(a, "--algorithm") == 0) {
        if (strcmp(v, "paper") == 0) {
          o->algorithm = MG_GA_PAPER;
        } else if (strcmp(v, "microga") == 0) {
          o->algorithm = MG_GA_MICROGA;
        } else {
          fprintf(stderr, "microga: --algorithm expects paper or microga, not '%s'\n", v);
          return -1;
        }
      } else if (strcmp(a, "--restart") == 0) {
        if (strcmp(v, "diversity") == 0) {
          o->restart = MG_GA_RESTART_DIVERSITY;
        } else if (strcmp(v, "none") == 0) {
          o->restart = MG_GA_RESTART_NONE;
        } else {
          fprintf(stderr, "microga: --restart expects diversity or none, not '%s'\n", v);
          return -1;
        }
      } else {
        mgError err = {0};
        mgExportFormat fmt;
        if (mgExport_parseFormat(v, &fmt, &err) != 0) {
          mgCli_fail(&err);
          return -1;
        }
        o->export_format = v;
      }
    } else {
      fprintf(stderr, "microga: unknown option '%s' (try --help)\n", a);
      return -1;
    }
  }
  if (o->resume) {
    /* the run's definition comes from its checkpoint */
    if (o->defining) {
      fprintf(stderr, "microga: --resume takes only --jobs, --quiet, --png and --export; the "
                      "other options come from the checkpoint\n");
      return -1;
    }
    return 0;
  }
  if (!o->world) {
    fprintf(stderr, "microga: --world FILE is required (try --help)\n");
    return -1;
  }
  mgCodec codec = mgCodec_default();
  codec.moves = (int)o->moves;
  mgError err = {0};
  if (mgCodec_validate(&codec, &err) != 0) {
    fprintf(stderr, "microga: --moves %ld: %s\n", o->moves, err.msg);
    return -1;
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
  for (int m = 0; m < misses; m++)
    if (mgCache_insert(re->cache, miss_chrom[m], &re->evs[m], err) != 0) return -1;
  for (int i = 0; i < n; i++) {
    const mgEvaluation *ev = mgCache_find(re->cache, &chroms[i]);
    if (!ev) return mgError_set(err, MG_EXIT_RUNTIME, "fitness cache lost an entry");
    /* the improved algorithm selects by the way round the walls; what the
     summary reports stays the plain fitness of the cached evaluation */
    fitness[i] = re->field ? mgDistfield_fitness(re->field, ev, re->penalty_m) : ev->fitness;
  }
  return 0;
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
  if (p->tty) {
    fprintf(stderr, "\rgeneration %d/%d  best %.4f m  %.0f eval/s  %.0f s left   ", done,
            p->total, r->best, rate, eta);
    fflush(stderr);
  } else if (r->cycle_ended || done == p->total) {
    fprintf(stderr, "cycle %d: generation %d/%d, best %.6f m, %ld evaluations, %.1f s\n",
            r->cycle + 1, done, p->total, r->best, r->evaluations, elapsed);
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

static void printSummary(const char *dir, const mgEvaluation *best,
                         const mgPlan *plan, long evaluations, const mgPoolStats *ps,
                         double wall_s) {
  printf("best distance: %.6f m (%s%s)\n", best->fitness,
         best->reached ? "goal reached" : "goal not reached",
         best->collided ? ", collided: contact distance + penalty" : "");
  printf("plan:");
  for (int i = 0; i < plan->n; i++)
    printf("%s %s %.2f %s", i ? ";" : "", plan->cmd[i].type == MG_CMD_TURN ? "turn" : "advance",
           plan->cmd[i].value, plan->cmd[i].type == MG_CMD_TURN ? "deg" : "cm");
  printf("\nevaluations: %ld, simulations: %ld, failed: %ld\n", evaluations, ps->simulations,
         ps->failed_total);
  printf("wall time: %.2f s\nrun directory: %s\n", wall_s, dir);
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
  if (o->generations) return o->generations;
  return o->algorithm == MG_GA_MICROGA ? MG_RUN_MICROGA_GENERATIONS
                                       : mgGa_defaultDef().cycles * o->cycle;
}

/* *stopped = the stop signal that interrupted the run (its best so far is
 * then written), else 0 */
static int runOptimiser(const RunOptions *opt, const mgWorld *world, const char *dir,
                        uint64_t seed, double start_s, RunCheckpoint *ck, int *stopped,
                        mgError *err) {
  mgGaDef def = mgGa_defaultDef();
  def.algorithm = opt->algorithm;
  def.generations_per_cycle = (int)opt->cycle;
  def.generations = (int)runGenerations(opt);
  def.codec.moves = (int)opt->moves;
  def.restart = opt->restart;
  def.stop_at_goal = opt->stop_at_goal;
  def.goal_tolerance_m = opt->has_tolerance ? opt->tolerance_m : world->goal_tolerance_m;
  def.seed = seed;
  double goal[2] = {world->goal[0], world->goal[1]};
  if (opt->has_goal) goal[0] = opt->goal[0], goal[1] = opt->goal[1];
  mgFitnessDef fit = mgFitness_def(goal, def.goal_tolerance_m, def.collision_penalty_radii,
                                   world->robot.bounding_radius_m);

  mgPoolDef pdef = mgPool_defaultDef();
  pdef.jobs = opt->jobs;
  pdef.faults = getenv("MICROGA_TEST_FAULT");
  RunEval re = {0};
  RunProgress prog = {0};
  mgGa *ga = NULL;
  int rc = -1;
  re.codec = &def.codec;
  re.plans = malloc(sizeof *re.plans * MG_RUN_BATCH_MAX);
  re.evs = malloc(sizeof *re.evs * MG_RUN_BATCH_MAX);
  re.slot = malloc(sizeof *re.slot * MG_RUN_BATCH_MAX);
  if (!re.plans || !re.evs || !re.slot) {
    mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
    goto done;
  }
  if (def.algorithm == MG_GA_MICROGA) {
    /* built once here, before any evaluation forks */
    mgDistfieldDef fdef = mgDistfield_defaultDef();
    fdef.inflate_m = world->robot.bounding_radius_m;
    re.penalty_m = fit.penalty_m;
    if (mgDistfield_build(world, goal, &fdef, &re.field, err) != 0) goto done;
  }
  if (mgGa_validate(&def, err) != 0 || mgCache_create(mgCodec_bits(&def.codec), &re.cache, err) != 0 ||
      mgPool_create(world, &fit, &pdef, &re.pool, err) != 0 ||
      mgGa_create(&def, evaluate, &re, &ga, err) != 0)
    goto done;

  prog.quiet = opt->quiet;
  prog.tty = isatty(STDERR_FILENO);
  prog.total = mgGa_totalGenerations(&def);
  prog.start_s = start_s;
  if (ck->resume) {
    /* the state, cache, counters and rows at the checkpoint; elapsed time
     * goes on from the checkpoint's last row */
    mgPoolStats stats;
    if (mgCheckpoint_restore(ck->resume, ga, re.cache, &stats, &prog.conv, err) != 0) goto done;
    mgPool_restoreStats(re.pool, &stats);
    if (prog.conv.n > 0) prog.start_s = monotonicSeconds() - prog.conv.rows[prog.conv.n - 1].elapsed_s;
    if (mgRundir_writeConvergence(dir, &prog.conv, err) != 0) goto done;
  }
  /* an earlier run's checkpoint in this directory must not outlive the
   * files this run replaces (a --resume would continue the other run) */
  if (!ck->resume) unlink(ck->path);
  int since_checkpoint = 0;
  *stopped = 0;
  while (!mgGa_done(ga)) {
    mgGaReport r;
    if (mgGa_step(ga, &r, err) != 0) {
      if ((*stopped = mgPool_stopSignal(re.pool)) == 0) goto done;
      allowSecondSignal();
      break;
    }
    progress(&prog, &r);
    if (prog.failed) {
      *err = prog.err;
      goto done;
    }
    if ((r.cycle_ended || ++since_checkpoint >= MG_RUN_CHECKPOINT_EVERY || mgGa_done(ga)) &&
        mgCheckpoint_write(ck->path, &ck->def, ga, re.cache, mgPool_stats(re.pool), &prog.conv,
                           err) != 0)
      goto done;
    if (r.cycle_ended || since_checkpoint >= MG_RUN_CHECKPOINT_EVERY) since_checkpoint = 0;
  }
  if (prog.tty && !prog.quiet) fputc('\n', stderr);
  /* no more simulations in workers: the scratch directory goes now, so a
   * second signal while the outputs are written leaves nothing in TMPDIR */
  const mgPoolStats pstats = *mgPool_stats(re.pool);
  const int jobs = mgPool_jobs(re.pool);
  mgPool_free(re.pool);
  re.pool = NULL;

  mgChromosome best;
  double best_fit;
  mgGa_best(ga, &best, &best_fit);
  const mgEvaluation *found = mgCache_find(re.cache, &best);
  if (!found && *stopped) {
    mgError_set(err, MG_EXIT_RUNTIME, "interrupted by signal %d before any plan was evaluated",
                *stopped);
    goto done;
  }
  if (!found) {
    mgError_set(err, MG_EXIT_RUNTIME, "the best chromosome is missing from the cache");
    goto done;
  }
  if (*stopped && !opt->quiet)
    fprintf(stderr, "microga: interrupted by signal %d after %d generations; writing the best so far\n",
            *stopped, mgGa_generation(ga));
  mgEvaluation ev = *found;
  mgPlan *plan = &re.plans[0];
  mgCodec_decode(&def.codec, &best, plan);

  /* best.log: the fitness's own semantics (stop at contact), every step */
  mgSimDef logdef = pdef.sim;
  logdef.record_period = 1;
  mgSimResult again;
  if (mgRundir_writeBestLog(dir, world, plan, &logdef, &again, err) != 0) goto done;
  if (ev.failure == MG_EVAL_OK &&
      memcmp(again.final_pos, ev.sim.final_pos, sizeof again.final_pos) != 0 && !opt->quiet)
    fprintf(stderr, "microga: warning: best.log's final pose differs from the evaluation's\n");

  const mgPoolStats *ps = &pstats;
  double wall_s = monotonicSeconds() - start_s;
  mgRunSummary s = {0};
  s.world = opt->world;
  s.seed = seed;
  s.algorithm = def.algorithm == MG_GA_MICROGA ? "microga" : "paper";
  s.restart = def.restart == MG_GA_RESTART_DIVERSITY ? "diversity" : "none";
  s.stop_at_goal = def.stop_at_goal;
  s.jobs = jobs;
  s.generations = mgGa_generation(ga);
  s.evaluations = mgGa_evaluations(ga);
  s.simulations = ps->simulations;
  s.goal[0] = goal[0];
  s.goal[1] = goal[1];
  s.goal_tolerance_m = def.goal_tolerance_m;
  s.best_chromosome = &best;
  s.best_plan = plan;
  s.best = &ev;
  s.wall_seconds = wall_s;
  s.failed_total = ps->failed_total;
  s.failed_by_kind = ps->failed;
  s.version = MICROGA_VERSION;
  s.interrupted = *stopped != 0;
  if (mgRundir_writeConvergence(dir, &prog.conv, err) != 0 || mgRundir_writeBest(dir, &s, err) != 0 ||
      mgRundir_writeSummary(dir, &s, err) != 0)
    goto done;
  char bits[MG_CHROM_MAX + 1];
  mgChromosome_format(&best, bits);
  RunOutputs outs = {opt, dir, world, plan, &ev, bits, seed};
  if (writeExtraOutputs(&outs, err) != 0) goto done;
  if (!opt->quiet) printSummary(dir, &ev, plan, s.evaluations, ps, wall_s);
  /* a finished run needs no checkpoint; an interrupted one resumes from it */
  if (!*stopped) unlink(ck->path);
  rc = 0;
done:
  mgGa_free(ga);
  mgPool_free(re.pool);
  mgCache_free(re.cache);
  mgDistfield_free(re.field);
  mgConvergence_free(&prog.conv);
  free(re.plans);
  free(re.evs);
  free(re.slot);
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
  if (opt.resume) {
    if ((status = resumeRun(&opt, &ck, &world)) != 0) {
      mgCheckpoint_free(ck.resume);
      mgWorld_free(world);
      sigprocmask(SIG_SETMASK, &old, NULL);
      return status;
    }
    seed = opt.seed;
  } else {
    status = mgCli_loadWorld(opt.world, &world);
    if (status != 0) {
      sigprocmask(SIG_SETMASK, &old, NULL);
      return status;
    }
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
  sigprocmask(SIG_SETMASK, &old, NULL);
  mgCheckpoint_free(ck.resume);
  mgWorld_free(world);
  return status;
}
