/* `microga --world FILE ...`: the optimiser run's options and output; the
 * run itself is the run module (include/microga/run.h, docs/optimiser.md).
 *
 *   parse flags (the option layer of cli_common.c) -> seed -> mgRun_main,
 *   with progress on stderr -> the summary on stdout */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "microga/algorithms.h"
#include "microga/export.h"
#include "microga/run.h"
#include "microga/rundir.h"
#include "microga/stoprule.h"

/* the run's flags as typed; NULL: not given */
typedef struct RunArgs {
  mgCliRunArgs run; /* the ones batch shares */
  const char *world, *seed, *jobs, *out, *algorithm, *export_format, *resume, *spread_samples;
  int png, quiet;
} RunArgs;

/* the options a --resume takes; every other one defines the run and comes
 * from the checkpoint */
static int defining(const RunArgs *a) {
  const mgCliRunArgs *r = &a->run;
  return a->world || a->seed || a->out || a->algorithm || r->generations || r->cycle ||
         r->moves || r->goal || r->tolerance || r->stop_at_goal || r->restart || r->robust;
}

/* the values of the flags only the run has */
static int runOnly(const RunArgs *a, mgRunOptions *o) {
  long n;
  o->world = a->world;
  o->out = a->out;
  o->resume = a->resume;
  o->png = a->png;
  o->quiet = a->quiet;
  if (a->seed) {
    if (mgCli_parseSeed("--seed", a->seed, &o->seed) != 0) return -1;
    o->has_seed = 1;
  }
  if (a->jobs) {
    if (mgCli_parseLong("--jobs", a->jobs, 1, MG_POOL_JOBS_MAX, &n) != 0) return -1;
    o->jobs = (int)n;
  }
  if (a->spread_samples &&
      mgCli_parseLong("--spread-samples", a->spread_samples, 0, MG_ROBUST_SAMPLES_MAX,
                      &o->spread_samples) != 0)
    return -1;
  if (a->algorithm && !(o->algorithm = mgAlgorithms_find(a->algorithm))) {
    char names[256];
    mgAlgorithms_names(names, sizeof names);
    fprintf(stderr, "microga: --algorithm expects %s, not '%s'\n", names, a->algorithm);
    return -1;
  }
  mgError err = {0};
  mgExportFormat fmt;
  if (a->export_format && mgExport_parseFormat(a->export_format, &fmt, &err) != 0) {
    mgCli_fail(&err);
    return -1;
  }
  o->export_format = a->export_format;
  return 0;
}

/* what the options leave to check once all are read */
static int checkOptions(mgRunOptions *o, int defines) {
  /* the improved search optimises for the robot's spread unless --robust 0;
   * the paper's stays its nominal search (a resumed run's comes from its
   * checkpoint) */
  if (o->robust < 0) o->robust = mgRun_defaultRobust(o->algorithm);
  if (o->resume) {
    if (!defines) return 0;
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

/* the main run's command line (argv[0] is the program); -1 when the run
 * goes on, else the exit status (usage printed, or one line of error) */
static int parseOptions(int argc, char **argv, mgRunOptions *o) {
  RunArgs a;
  memset(&a, 0, sizeof a);
  mgCliOption opts[MG_CLI_OPTIONS_MAX];
  int n = mgCli_runArgOptions(&a.run, opts);
  const mgCliOption own[] = {
      {"world", 0, &a.world, NULL},         {"seed", 0, &a.seed, NULL},
      {"jobs", 0, &a.jobs, NULL},           {"out", 0, &a.out, NULL},
      {"algorithm", 0, &a.algorithm, NULL}, {"export", 0, &a.export_format, NULL},
      {"png", 0, NULL, &a.png},             {"quiet", 0, NULL, &a.quiet},
      {"resume", 0, &a.resume, NULL},       {"spread-samples", 0, &a.spread_samples, NULL}};
  memcpy(opts + n, own, sizeof own);
  n += MG_CLI_NOPTS(own);
  int rc = mgCli_parseArgs(NULL, argc, argv, opts, n, mgCli_usage);
  if (rc >= 0) return rc;
  mgRun_defaultOptions(o);
  if (mgCli_runArgs(&a.run, o) != 0 || runOnly(&a, o) != 0 || checkOptions(o, defining(&a)) != 0)
    return MG_EXIT_USAGE;
  return -1;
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

/* ---------------------------------------------------------------- output */

/* off a terminal, a progress line at least this often (s), and at each
 * phase and cycle end */
#define PROGRESS_EVERY_S 4.0
/* below this share of the validation's executions the summary says the way
 * is too long for an open-loop plan */
#define MG_CLI_LOW_SUCCESS 0.8

typedef struct Output {
  int tty;
  int lines;       /* progress lines or updates shown */
  int phase;       /* of the last one */
  double shown_s;  /* its elapsed time */
  char held[320];  /* off a terminal: the latest line not shown yet */
} Output;

static const char *const kPhase[] = {"route", "search", "confirming a plan", "re-testing finalists",
                                     "validating"};

/* one progress line into buf: the phase, how far, the time left */
static void progressLine(const mgRunProgress *p, char *buf, size_t size) {
  const mgGaReport *r = p->report;
  int n = snprintf(buf, size, "%s: ", kPhase[p->phase]);
  size_t at = n > 0 && (size_t)n < size ? (size_t)n : 0;
#define ADD(...)                                                    \
  do {                                                              \
    int k_ = snprintf(buf + at, size - at, __VA_ARGS__);            \
    if (k_ > 0) at = (size_t)k_ < size - at ? at + (size_t)k_ : size - 1; \
  } while (0)
  switch (p->phase) {
  case MG_RUN_PHASE_ROUTE:
    ADD("the start's way to the goal");
    if (p->of > 0) ADD(", step %d of %d", p->done + 1, p->of);
    break;
  case MG_RUN_PHASE_SEARCH:
    ADD("generation %d/%d", r ? r->generation + 1 : 0, p->total);
    break;
  case MG_RUN_PHASE_CONFIRM: ADD("%d of at most %d fresh samples", p->done, p->of); break;
  case MG_RUN_PHASE_RETEST: ADD("%d of at most %d fresh samples", p->done, p->of); break;
  case MG_RUN_PHASE_VALIDATE: ADD("%d samples of the validate stream", p->of); break;
  }
  if (p->phase != MG_RUN_PHASE_ROUTE) {
    if (p->budget > 0) ADD(", %ld of %ld simulations", p->simulations, p->budget);
    else ADD(", %ld simulations", p->simulations);
    /* the score selection ranks by, as convergence.csv's best_distance_m,
     * and the best plan's distance, as summary.json's */
    if (r) ADD(", score %.4f m, best plan %.4f m", r->best, p->best_m);
  }
  ADD(", %.1f s", p->elapsed_s);
  if (p->left_s >= 0) ADD(", about %.0f s left", p->left_s);
#undef ADD
}

static void progress(void *user, const mgRunProgress *p) {
  Output *out = user;
  if (!p) { /* the simulations ended: so does the progress line */
    if (out->tty && out->lines) fputc('\n', stderr);
    if (!out->tty && out->held[0]) fprintf(stderr, "%s\n", out->held);
    out->held[0] = '\0';
    return;
  }
  char line[sizeof out->held];
  progressLine(p, line, sizeof line);
  const mgGaReport *r = p->report;
  int cycle_end = p->phase == MG_RUN_PHASE_SEARCH && r && r->cycle_ended;
  if (!out->tty && out->lines && (int)p->phase == out->phase && !cycle_end &&
      p->elapsed_s - out->shown_s < PROGRESS_EVERY_S) {
    memcpy(out->held, line, sizeof line); /* shown at the end if nothing follows */
    return;
  }
  out->held[0] = '\0';
  if (out->tty)
    fprintf(stderr, "\r%-100s", line);
  else
    fprintf(stderr, "%s\n", line);
  fflush(stderr);
  out->lines++;
  out->phase = (int)p->phase;
  out->shown_s = p->elapsed_s;
}

/* the summary on stdout; an error when stdout cannot take it (a full
 * disk, /dev/full), as for every other output */
static int printSummary(void *user, const mgRunReport *r, mgError *err) {
  (void)user;
  const mgEvaluation *best = r->best;
  const mgPlan *plan = r->plan;
  const mgPoolStats *ps = r->stats;
  const mgRunSummary *sum = r->summary;
  printf("best distance: %.6f m (%s%s)\n", best->fitness,
         best->reached ? "goal reached" : "goal not reached",
         best->collided ? ", collided: contact distance + penalty" : "");
  printf("plan:");
  for (int i = 0; i < plan->n; i++)
    printf("%s %s %.2f %s", i ? ";" : "", plan->cmd[i].type == MG_CMD_TURN ? "turn" : "advance",
           plan->cmd[i].value, plan->cmd[i].type == MG_CMD_TURN ? "deg" : "cm");
  if (sum) {
    char why[256];
    mgRundir_movesReason(sum, why, sizeof why);
    printf("\nmoves: %d (%s)", sum->codec->moves, why);
  }
  printf("\nevaluations: %ld, simulations: %ld, failed: %ld\n", r->evaluations, ps->simulations,
         ps->failed_total);
  long steps = ps->simulated_steps + ps->reused_steps;
  printf("physics steps: %ld simulated, %ld reused from the prefix cache (%.1f%%)\n",
         ps->simulated_steps, ps->reused_steps, steps ? 100.0 * ps->reused_steps / steps : 0.0);
  if (best->robust_samples > 0 && sum && sum->stop_rule) {
    int scored = best->robust_samples - best->test_samples;
    printf("optimised under the spread: %d of %d scored samples reach the goal",
           scored - (best->robust_samples - best->robust_successes - best->test_failures), scored);
    if (scored < sum->robust) /* the race ended its scoring early */
      printf(" (too many failed among the first %d of --robust %ld)", scored, sum->robust);
    if (sum->stop_samples > 0)
      printf("; the stop rule's test on fresh samples: %s after %d (%d failed)", sum->stop_test,
             sum->stop_samples, sum->stop_failures);
    printf("\nstop rule: %s (a plan at %.0f%% is accepted with a chance of %.2f%%, one at %.0f%% "
           "rejected with %.2f%%)\n",
           strcmp(sum->stop_rule, "accepted") == 0 ? "the run stopped on the accepted plan"
           : strcmp(sum->stop_rule, "raced") == 0  ? "none accepted; the finalists raced"
                                                   : "interrupted",
           100 * MG_STOPRULE_BAD, 100 * sum->stop_alpha, 100 * MG_STOPRULE_GOOD,
           100 * sum->stop_beta);
  }
  const mgRobustStats *spread = r->spread;
  if (spread)
    printf("under the robot's spread: %ld of %ld executions reach the goal untouched, %.1f%% "
           "(95%% interval %.1f-%.1f%%), %ld collide\n",
           spread->successes, spread->n, 100 * spread->rate, 100 * spread->wilson_lo,
           100 * spread->wilson_hi, spread->collisions);
  /* an open-loop plan's spread grows with every move: say so where it ruins it */
  if (spread && spread->rate < MG_CLI_LOW_SUCCESS)
    printf("expect the robot to reach the goal in about %.0f%% of executions: an open-loop plan of "
           "%d moves drifts too far under the spread; the way is too long for an open-loop plan "
           "to be reliable\n",
           100 * spread->rate, sum ? sum->codec->moves : 0);
  printf("wall time: %.2f s\nrun directory: %s\n", r->wall_s, r->dir);
  if (fflush(stdout) != 0 || ferror(stdout))
    return mgError_set(err, MG_EXIT_RUNTIME, "cannot write the summary to standard output: %s",
                       strerror(errno ? errno : EIO));
  return 0;
}

int mgCli_run(int argc, char **argv) {
  double start_s = mgClock_seconds();
  mgRunOptions opt;
  int rc = parseOptions(argc, argv, &opt);
  if (rc >= 0) return rc;
  mgError err = {0};
  if (!opt.has_seed && !opt.resume) {
    if (drawSeed(&opt.seed, &err) != 0) return mgCli_fail(&err);
    opt.has_seed = 1;
    if (!opt.quiet) fprintf(stderr, "microga: seed %llu\n", (unsigned long long)opt.seed);
  }
  Output out = {isatty(STDERR_FILENO), 0, 0, 0.0, ""};
  mgRunHooks hooks = {progress, printSummary, &out};
  int status = mgRun_main(&opt, start_s, &hooks, &err);
  if (status != 0 && err.msg[0]) fprintf(stderr, "microga: %s\n", err.msg);
  return status;
}
