/* `microga replay`: runs one plan (from a chromosome or a plan file) through
 * the simulation in replay mode -- the whole plan, on past any contact, so
 * the physics shows what the robot would do -- and reports where it ends.
 *
 *   microga replay --world FILE (--chromosome FILE|BITS [--moves N] | --plan FILE)
 *                  [--log FILE] [--png FILE [--size WxH]] [--json]
 *                  [--spread N [--spread-seed S] [--calibration FILE] [--jobs N]]
 *
 * stdout: a human summary, or with --json exactly one JSON object
 *   {"final_x":..,"final_y":..,"final_yaw_deg":..,"distance_m":..,
 *    "collided":true|false,"sim_seconds":..}
 * (numbers %.17g; distance_m is the ground-plane distance from the final
 * position to the goal centre -- in replay mode, not the optimiser's
 * collision-rule fitness, which the human summary also shows).
 * --log FILE writes the state log with a record every step, atomically.
 *
 * --spread N also executes the plan N times under the robot's spread (the
 * calibration's `spread` lines, include/microga/spread.h): samples 0..N-1
 * of the validate stream of --spread-seed (default 0), each simulated in
 * full by the evaluation pool in optimiser mode, as the optimiser validates
 * its best plan, so the figures match. It prints the success rate with its
 * 95 % Wilson interval, the collisions and the distance quantiles; --json
 * adds the spread_* keys to the object. With --png the picture shows every
 * sample's trajectory (replayed in process, on past any contact, like the
 * nominal one) faint under the nominal path, with each sample's first
 * contact and its end point (white: reached untouched, black: not), for
 * at most MG_REPLAY_PNG_SAMPLES_MAX samples.
 * A --log or --png naming one of the inputs (the same file, also through a
 * link) is a usage error, found before anything is written.
 * A --chromosome value made only of 0, 1, commas and spaces is the bits;
 * anything else is a file to read (a readable file always is). It decodes
 * with the paper's gene widths into --moves N moves, by default as many as
 * its bits hold (a `--moves 12` run's 288 bits are 12 moves).
 * Exit status: 0 done, 1 runtime failure, 2 usage, 3 bad world / plan /
 * chromosome / calibration (with file:line), 128 + N when signal N
 * interrupted the spread's executions or the picture's replays (their
 * scratch files removed). */
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "microga/calibration.h"
#include "microga/clearance.h"
#include "microga/fitness.h"
#include "microga/plan.h"
#include "microga/render.h"
#include "microga/robust.h"
#include "microga/sim.h"
#include "microga/stop.h"

/* replay logs every step: a trajectory to look at, not a fitness */
#define MG_REPLAY_RECORD_PERIOD 1
/* report clearance at the final pose up to this far (m) */
#define MG_REPLAY_CLEARANCE_MAX_M 1.0
/* the spread picture's samples: a record every this many steps is a smooth
 * line at a tenth of the cost of memory */
#define MG_REPLAY_SAMPLE_RECORD_PERIOD 10
/* --png draws at most this many samples: each trajectory is held until the
 * picture is drawn (about 0.28 MB a sample), and 500 faint lines already
 * cover every way the plan fans out */
#define MG_REPLAY_PNG_SAMPLES_MAX 500

typedef struct mgReplayArgs {
  const char *world, *chromosome, *plan, *log, *png;
  const char *robot; /* --robot URI, or NULL */
  const char *spread_text, *seed_text, *calibration, *jobs_text, *moves_text, *size_text;
  mgRenderDef render; /* --png's picture: the default top view, --size WxH */
  int json;
  int short_turns; /* --short-turns: decode as a --robust run does */
  long moves;    /* --moves N, 0 = from the chromosome's length */
  long spread;   /* --spread N, 0 = none */
  long seed;     /* --spread-seed */
  int jobs;      /* 0 = online CPUs */
} mgReplayArgs;

static void usage(FILE *fp) {
  fputs("usage: microga replay --world FILE [--robot model://NAME]\n"
        "                      (--chromosome FILE|BITS [--moves N] [--short-turns] | --plan FILE)\n"
        "                      [--log FILE] [--png FILE [--size WxH]] [--json]\n"
        "                      [--spread N [--spread-seed S] [--calibration FILE] [--jobs N]]\n"
        "Simulates the whole plan (on past any contact) and prints the final pose,\n"
        "the distance to the goal and the first contact; --json prints one JSON object.\n"
        "A chromosome file's header line says how to decode it (moves, turns); for\n"
        "raw bits --moves N decodes them into N moves (default: as many as the bits\n"
        "hold, 24 a move) and --short-turns each turn the short way round, as a\n"
        "--robust run does (a flag contradicting a header is an error, exit 2).\n"
        "--log FILE writes the state log (a record every step); --png FILE a top-view\n"
        "picture of the trajectory, --size WxH pixels (each 16..8192, default 1024x768).\n"
        "--robot model://NAME puts that robot at the world's start in place of its own.\n"
        "--spread N executes the plan N times under the robot's spread (the\n"
        "calibration's spread lines; --calibration FILE, default the shipped one)\n"
        "and prints the success rate with its 95% interval, collisions and\n"
        "distance quantiles; --spread-seed S (default 0) picks the samples,\n"
        "--jobs N the workers (default online CPUs). With --png the picture shows\n"
        "every sample's trajectory.\n"
        "Exit status: 0 done, 1 runtime failure, 2 usage error, 3 bad input file.\n",
        fp);
}

/* -1 to go on, or the exit status (after --help or a usage error) */
static int parseArgs(int argc, char **argv, mgReplayArgs *a) {
  memset(a, 0, sizeof *a);
  const mgCliOption opts[] = {
      {"world", 0, &a->world, NULL}, {"chromosome", 0, &a->chromosome, NULL},
      {"plan", 0, &a->plan, NULL},   {"log", 0, &a->log, NULL},
      {"png", 0, &a->png, NULL},     {"json", 0, NULL, &a->json},
      {"spread", 0, &a->spread_text, NULL}, {"spread-seed", 0, &a->seed_text, NULL},
      {"calibration", 0, &a->calibration, NULL}, {"jobs", 0, &a->jobs_text, NULL},
      {"moves", 0, &a->moves_text, NULL},   {"short-turns", 0, NULL, &a->short_turns},
      {"size", 0, &a->size_text, NULL},
      {"robot", 0, &a->robot, NULL},
  };
  int rc = mgCli_parseArgs("replay", argc, argv, opts, MG_CLI_NOPTS(opts), usage);
  if (rc >= 0) return rc;
  if (!a->spread_text && (a->seed_text || a->calibration || a->jobs_text)) {
    fprintf(stderr, "microga: replay: --%s needs --spread N\n",
            a->seed_text ? "spread-seed" : a->calibration ? "calibration" : "jobs");
    return MG_EXIT_USAGE;
  }
  a->render = mgRender_defaultDef();
  if (a->size_text && !a->png) {
    fprintf(stderr, "microga: replay: --size needs --png FILE\n");
    return MG_EXIT_USAGE;
  }
  if (a->size_text &&
      mgRender_parseSize(a->size_text, &a->render.width_px, &a->render.height_px) != 0) {
    fprintf(stderr, "microga: --size expects WxH with each %d..%d pixels, not '%s'\n",
            MG_RENDER_SIZE_MIN, MG_RENDER_SIZE_MAX, a->size_text);
    return MG_EXIT_USAGE;
  }
  long v;
  if ((a->moves_text || a->short_turns) && !a->chromosome) {
    fprintf(stderr, "microga: replay: --%s needs --chromosome\n",
            a->moves_text ? "moves" : "short-turns");
    return MG_EXIT_USAGE;
  }
  if (a->moves_text) {
    mgCodec codec = mgCodec_default();
    if (mgCli_parseLong("--moves", a->moves_text, 1, mgCodec_maxMoves(&codec), &a->moves) != 0)
      return MG_EXIT_USAGE;
  }
  if (a->spread_text) {
    if (mgCli_parseLong("--spread", a->spread_text, 1, MG_ROBUST_SAMPLES_MAX, &a->spread) != 0)
      return MG_EXIT_USAGE;
  }
  if (a->spread > MG_REPLAY_PNG_SAMPLES_MAX && a->png) {
    fprintf(stderr, "microga: replay: --png draws at most %d samples, not --spread %ld (the "
                    "figures alone take any N up to %d)\n",
            MG_REPLAY_PNG_SAMPLES_MAX, a->spread, MG_ROBUST_SAMPLES_MAX);
    return MG_EXIT_USAGE;
  }
  if (a->seed_text && mgCli_parseLong("--spread-seed", a->seed_text, 0, LONG_MAX, &a->seed) != 0)
    return MG_EXIT_USAGE;
  if (a->jobs_text) {
    if (mgCli_parseLong("--jobs", a->jobs_text, 1, MG_POOL_JOBS_MAX, &v) != 0)
      return MG_EXIT_USAGE;
    a->jobs = (int)v;
  }
  if (!a->world) {
    fprintf(stderr, "microga: replay: --world FILE is required\n");
    usage(stderr);
    return MG_EXIT_USAGE;
  }
  if (!a->chromosome == !a->plan) {
    fprintf(stderr, "microga: replay: give exactly one of --chromosome and --plan\n");
    usage(stderr);
    return MG_EXIT_USAGE;
  }
  return -1;
}

/* 0, or a usage error when the output file out (flag) is one of the inputs:
 * writing it would replace what this replay reads */
static int checkNotInput(const char *flag, const char *out, const mgReplayArgs *a,
                         const mgWorld *world) {
  const char *const inputs[][2] = {{"--world", world->path},
                                   {"--chromosome", a->chromosome},
                                   {"--plan", a->plan},
                                   {"--calibration", a->calibration},
                                   {"--log", a->log}};
  return mgCli_checkNotInput("replay", flag, out, inputs, sizeof inputs / sizeof inputs[0]);
}

static int isBitText(const char *s) {
  for (; *s; s++)
    if (*s != '0' && *s != '1' && *s != ',' && *s != ' ' && *s != '\t') return 0;
  return 1;
}

/* the plan to replay, from --plan or --chromosome (decoded with the paper's
 * gene widths as a file's header says, else into --moves moves, or as many
 * as the bits hold, turns the short way round with --short-turns) */
static int loadPlan(const mgReplayArgs *a, mgPlan *plan, mgError *err) {
  if (a->plan) return mgPlan_read(a->plan, plan, err);
  mgChromosome c;
  mgChromosomeHeader h = {0};
  struct stat st;
  const char *src = a->chromosome;
  int from_file = (stat(src, &st) == 0 && S_ISREG(st.st_mode) && access(src, R_OK) == 0) ||
                  !isBitText(src);
  if (from_file) {
    if (mgChromosome_readHeader(src, &c, &h, err) != 0) return -1;
  } else {
    src = "--chromosome";
    if (mgChromosome_parse(a->chromosome, src, &c, err) != 0) return -1;
  }
  mgCodec codec = mgCodec_default();
  if (mgCodec_forChromosome(&codec, &h, (int)a->moves, a->short_turns, &c, src, err) != 0)
    return -1;
  mgCodec_decode(&codec, &c, plan);
  return 0;
}

/* --png: renders the world and the replayed trajectory. log_path is always a
 * complete state log of this replay (the --log file, or a temporary one
 * removed afterwards). */
static int writePng(const mgWorld *world, const char *log_path, const mgRenderDef *def,
                    const char *png_path) {
  mgError err = {0};
  if (mgRender_pngFromLog(world, log_path, def, png_path, &err) != 0) return mgCli_fail(&err);
  return MG_EXIT_OK;
}

/* the spread's executions: stats from the pool, each sample's evaluation */
typedef struct mgReplaySpread {
  mgCalibration cal;
  uint64_t stream;
  mgRobustStats st;
  mgEvaluation *each; /* st.n entries, malloc'd */
  int stop_signal;    /* the signal that interrupted the executions, or 0 */
} mgReplaySpread;

/* N perturbed executions through the evaluation pool (optimiser mode, as
 * the optimiser validates its best plan) */
static int runSpread(const mgReplayArgs *a, const mgWorld *world, const mgPlan *plan,
                     mgReplaySpread *sp, mgError *err) {
  mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m,
                                   MG_FITNESS_COLLISION_PENALTY_RADII, world->robot.bounding_radius_m);
  mgPoolDef pdef = mgPool_defaultDef();
  pdef.jobs = a->jobs;
  sp->stream = mgSpread_stream((uint64_t)a->seed, MG_SPREAD_STREAM_VALIDATE);
  sp->each = malloc(sizeof *sp->each * (size_t)a->spread);
  if (!sp->each) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for %ld samples", a->spread);
  mgPool *pool;
  if (mgPool_create(world, &fit, &pdef, &pool, err) != 0) return -1;
  int rc = mgRobust_run(pool, &sp->cal.spread, plan, sp->stream, a->spread, &sp->st, sp->each, err);
  sp->stop_signal = mgPool_stopSignal(pool);
  mgPool_free(pool);
  return rc;
}

/* --spread with --png: replays every sample in process (on past any contact,
 * a record every MG_REPLAY_SAMPLE_RECORD_PERIOD steps) through the scratch
 * log at tmp_path, and renders them under the nominal log at log_path.
 * The stop signals are held while it draws and polled between samples: a
 * stop ends it with 128 + signal (the signal taken), so the caller still
 * removes the scratch log */
static int writeSpreadPng(const mgWorld *world, const mgPlan *plan, const mgReplaySpread *sp,
                          const char *log_path, const char *tmp_path, const mgRenderDef *rdef,
                          const char *png_path) {
  sigset_t old;
  mgStop_block(&old);
  mgError err = {0};
  long n = sp->st.n;
  mgLog nominal;
  memset(&nominal, 0, sizeof nominal);
  mgLog *logs = calloc((size_t)n, sizeof *logs);
  int *reached = calloc((size_t)n, sizeof *reached);
  int rc = -1;
  long done = 0;
  if (!logs || !reached) {
    mgError_set(&err, MG_EXIT_RUNTIME, "out of memory for %ld trajectories", n);
    goto out;
  }
  if (mgStatelog_read(log_path, &nominal, &err) != 0) goto out;
  mgSimDef def = mgSim_defaultDef();
  def.stop_at_contact = 0;
  def.record_period = MG_REPLAY_SAMPLE_RECORD_PERIOD;
  for (; done < n; done++) {
    if (mgStop_check(&err) != 0) goto out;
    mgPlan p;
    mgSimResult res;
    mgSpread_perturb(&sp->cal.spread, plan, sp->stream, done, &p);
    FILE *fp = fopen(tmp_path, "w");
    if (!fp) {
      mgError_set(&err, MG_EXIT_RUNTIME, "cannot write the temporary log %s", tmp_path);
      goto out;
    }
    mgStatelogWriter w = {0};
    w.fp = fp;
    int sim_rc = mgSim_run(world, &p, &def, &w, &res, &err);
    if (fclose(fp) != 0 && sim_rc == 0)
      sim_rc = mgError_set(&err, MG_EXIT_RUNTIME, "cannot write the temporary log %s", tmp_path);
    if (sim_rc != 0 || mgStatelog_read(tmp_path, &logs[done], &err) != 0) goto out;
    reached[done] = sp->each[done].reached;
  }
  if (mgStop_check(&err) == 0)
    rc = mgRender_spreadPng(world, &nominal, logs, reached, (int)n, rdef, png_path, &err);
out:
  for (long k = 0; k < done; k++) mgLog_free(&logs[k]);
  free(logs);
  free(reached);
  mgLog_free(&nominal);
  int status = rc == 0 ? MG_EXIT_OK : mgCli_fail(&err);
  /* a stop signal is taken, so restoring the mask does not kill us before
   * the caller's clean-up; one that came after the picture is taken too */
  int sig = mgStop_take();
  if (sig > 0 && status == MG_EXIT_OK) {
    unlink(png_path);
    mgStop_fail(&err, sig);
    status = mgCli_fail(&err);
  }
  mgStop_takeAll();
  mgStop_restore(&old);
  return status;
}

static void printJson(const mgSimResult *r, double distance_m, const mgReplaySpread *sp) {
  printf("{\"final_x\":%.17g,\"final_y\":%.17g,\"final_yaw_deg\":%.17g,\"distance_m\":%.17g,"
         "\"collided\":%s,\"sim_seconds\":%.17g",
         r->final_pos[0], r->final_pos[1], r->final_rpy[2] * MG_DEG_PER_RAD, distance_m,
         r->collided ? "true" : "false", r->sim_seconds);
  if (sp) {
    const mgRobustStats *st = &sp->st;
    printf(",\"spread_samples\":%ld,\"spread_successes\":%ld,\"spread_success_rate\":%.17g,"
           "\"spread_wilson_lo\":%.17g,\"spread_wilson_hi\":%.17g,\"spread_collisions\":%ld,"
           "\"spread_failed\":%ld,\"spread_distance_q50_m\":%.17g,"
           "\"spread_distance_q90_m\":%.17g,\"spread_distance_max_m\":%.17g",
           st->n, st->successes, st->rate, st->wilson_lo, st->wilson_hi, st->collisions,
           st->failed, st->distance_q50_m, st->distance_q90_m, st->distance_max_m);
  }
  printf("}\n");
}

static void printSpread(const mgReplayArgs *a, const mgReplaySpread *sp) {
  const mgRobustStats *st = &sp->st;
  const mgSpread *s = &sp->cal.spread;
  printf("spread %s: turn +-(%g deg + %g %%), advance +-(%g cm + %g %%)\n", sp->cal.source,
         s->turn_abs_deg, s->turn_rel * 100, s->advance_abs_cm, s->advance_rel * 100);
  printf("spread %ld executions (seed %ld): success %.1f %% (%ld of %ld), 95 %% interval "
         "%.1f-%.1f %%\n",
         st->n, a->seed, st->rate * 100, st->successes, st->n, st->wilson_lo * 100,
         st->wilson_hi * 100);
  printf("spread collisions %ld", st->collisions);
  if (st->failed) printf(", failed simulations %ld", st->failed);
  printf("; distance to goal median %.4f m, 90 %% %.4f m, max %.4f m\n", st->distance_q50_m,
         st->distance_q90_m, st->distance_max_m);
}

static void printSummary(const mgWorld *w, const mgPlan *plan, const mgSimResult *r,
                         double distance_m, const char *log_path) {
  printf("world %s (%s)\n", w->name, w->path);
  printf("plan %d commands: %.1f cm of advance, %.1f deg of turning\n", plan->n,
         mgPlan_advanceCm(plan), mgPlan_turnDeg(plan));
  printf("final pose x %.4f m, y %.4f m, z %.4f m, yaw %.2f deg (roll %.2f, pitch %.2f deg)%s\n",
         r->final_pos[0], r->final_pos[1], r->final_pos[2], r->final_rpy[2] * MG_DEG_PER_RAD,
         r->final_rpy[0] * MG_DEG_PER_RAD, r->final_rpy[1] * MG_DEG_PER_RAD,
         r->tipped ? " TIPPED OVER" : "");
  printf("distance to goal (%.3f, %.3f) %.4f m: %s (tolerance %.3f m)\n", w->goal[0], w->goal[1],
         distance_m, distance_m <= w->goal_tolerance_m ? "reached" : "not reached",
         w->goal_tolerance_m);
  if (r->collided) {
    double penalty = MG_FITNESS_COLLISION_PENALTY_RADII * w->robot.bounding_radius_m;
    double dc = hypot(r->contact_pos[0] - w->goal[0], r->contact_pos[1] - w->goal[1]);
    printf("contact first at t %.3f s, robot at x %.4f m, y %.4f m; optimiser fitness %.4f m "
           "(%.4f m + %.4f m penalty)\n",
           r->contact_t_s, r->contact_pos[0], r->contact_pos[1], dc + penalty, dc, penalty);
  } else {
    printf("contact none; optimiser fitness %.4f m\n", distance_m);
  }
  mgClearanceResult c;
  mgError err = {0};
  double rpy_xyz[6] = {r->final_pos[0], r->final_pos[1], r->final_pos[2],
                       r->final_rpy[0], r->final_rpy[1], r->final_rpy[2]};
  mgPose final = mgPose_fromXyzRpy(rpy_xyz);
  if (w->nobstacles > 0 && mgClearance_robot(w, &final, MG_REPLAY_CLEARANCE_MAX_M, &c, &err) == 0) {
    if (c.obstacle >= 0)
      printf("clearance at the end %.1f mm to %s\n", c.distance_m * 1000, w->obstacles[c.obstacle].model);
    else
      printf("clearance at the end more than %.1f m\n", MG_REPLAY_CLEARANCE_MAX_M);
  }
  printf("simulated %.3f s\n", r->sim_seconds);
  if (log_path) printf("log %s\n", log_path);
}

int mgCli_replay(int argc, char **argv) {
  mgReplayArgs a;
  int status = parseArgs(argc, argv, &a);
  if (status >= 0) return status;
  mgError err = {0};
  mgPlan plan;
  if (loadPlan(&a, &plan, &err) != 0) return mgCli_fail(&err);
  mgReplaySpread sp;
  memset(&sp, 0, sizeof sp);
  if (a.spread) {
    int crc = a.calibration ? mgCalibration_load(a.calibration, &sp.cal, &err)
                            : mgCalibration_default(&sp.cal, &err);
    if (crc != 0) return mgCli_fail(&err);
  }
  mgWorld *world;
  status = mgCli_loadWorldRobot(a.world, a.robot, &world);
  if (status != 0) return status;
  if (checkNotInput("--log", a.log, &a, world) != 0 ||
      checkNotInput("--png", a.png, &a, world) != 0) {
    mgWorld_free(world);
    return MG_EXIT_USAGE;
  }

  /* --png without --log still needs the trajectory: a temporary log (also
   * the scratch file of the spread picture's samples) */
  char tmp_log[4096] = "";
  if (a.png && (!a.log || a.spread)) {
    const char *dir = getenv("TMPDIR");
    snprintf(tmp_log, sizeof tmp_log, "%s/microga-replay-XXXXXX", dir && *dir ? dir : "/tmp");
    int fd = mkstemp(tmp_log);
    if (fd < 0) {
      mgWorld_free(world);
      fprintf(stderr, "microga: replay: cannot create a temporary log in %s\n", dir && *dir ? dir : "/tmp");
      return MG_EXIT_RUNTIME;
    }
    close(fd);
    if (!a.log) a.log = tmp_log;
  }

  mgSimDef def = mgSim_defaultDef();
  def.stop_at_contact = 0;
  def.record_period = MG_REPLAY_RECORD_PERIOD;
  mgSimResult res;
  mgAtomicFile af;
  mgStatelogWriter w = {0};
  int rc;
  if (a.log) {
    if (mgAtomicFile_open(&af, a.log, &err) != 0) {
      mgWorld_free(world);
      return mgCli_fail(&err);
    }
    w.fp = af.fp;
    rc = mgSim_run(world, &plan, &def, &w, &res, &err);
    if (rc != 0)
      mgAtomicFile_abort(&af);
    else
      rc = mgAtomicFile_commit(&af, &err);
  } else {
    rc = mgSim_run(world, &plan, &def, NULL, &res, &err);
  }
  if (rc == 0 && a.spread) rc = runSpread(&a, world, &plan, &sp, &err);
  if (rc != 0) {
    if (tmp_log[0]) unlink(tmp_log);
    free(sp.each);
    mgWorld_free(world);
    status = mgCli_fail(&err);
    /* as a shell reports a death by that signal */
    return sp.stop_signal ? 128 + sp.stop_signal : status;
  }

  /* the picture first, so a failed --png leaves stdout empty like every failure */
  status = !a.png     ? MG_EXIT_OK
           : a.spread ? writeSpreadPng(world, &plan, &sp, a.log, tmp_log, &a.render, a.png)
                      : writePng(world, a.log, &a.render, a.png);
  if (tmp_log[0]) unlink(tmp_log);
  double distance_m = hypot(res.final_pos[0] - world->goal[0], res.final_pos[1] - world->goal[1]);
  if (status == MG_EXIT_OK) {
    if (a.json) {
      printJson(&res, distance_m, a.spread ? &sp : NULL);
    } else {
      printSummary(world, &plan, &res, distance_m, a.log == tmp_log ? NULL : a.log);
      if (a.spread) printSpread(&a, &sp);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
      fprintf(stderr, "microga: replay: cannot write the output\n");
      status = MG_EXIT_RUNTIME;
    }
  }
  free(sp.each);
  mgWorld_free(world);
  return status;
}
