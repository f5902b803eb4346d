/* One optimiser run: set-up, loop, finish (see include/microga/run.h);
 * its --resume and checkpoint definition are in run_resume.c. */
#include "microga/run.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "microga/algorithms.h"
#include "microga/cache.h"
#include "microga/checkpoint.h"
#include "microga/distfield.h"
#include "microga/export.h"
#include "microga/render.h"
#include "microga/robust_policy.h"
#include "microga/rundir.h"
#include "microga/stop.h"
#include "run/run_int.h"

#define MG_RUN_BATCH_MAX 16 /* the GA asks for at most 15 at once */
#define MG_RUN_MOVES_MAX (MG_PLAN_MAX / 2)

void mgRun_defaultOptions(mgRunOptions *o) {
  memset(o, 0, sizeof *o);
  o->algorithm = mgAlgorithms_find(MG_ALGORITHM_DEFAULT);
  o->cycle = MG_RUN_CYCLE_DEFAULT;
  o->spread_samples = -1;
  o->robust = -1;
}

long mgRun_maxMoves(void) {
  mgCodec codec = mgCodec_default();
  long by_bits = MG_CHROM_MAX / (codec.turn_bits + codec.advance_bits);
  return by_bits < MG_RUN_MOVES_MAX ? by_bits : MG_RUN_MOVES_MAX;
}

long mgRun_defaultRobust(const mgOptimiserClass *algorithm) {
  return algorithm->geodesic ? MG_RUN_ROBUST_DEFAULT : 0;
}

long mgRun_generations(const mgRunOptions *o) {
  mgGaDef def = mgGa_defaultDef();
  def.generations = (int)o->generations;
  if (o->robust > 0 && o->generations == 0) def.generations = MG_RUN_ROBUST_GENERATIONS;
  def.generations_per_cycle = (int)o->cycle;
  return mgOptimiser_budget(o->algorithm, &def);
}

void mgRun_worldName(const char *world, char *out, size_t size) {
  const char *base = strrchr(world, '/');
  base = base ? base + 1 : world;
  size_t len = strcspn(base, ".");
  if (len == 0) len = strlen(base);
  if (len >= size) len = size - 1;
  memcpy(out, base, len);
  out[len] = '\0';
}

/* ------------------------------------------------------------ evaluator */

/* --robust: the misses' perturbed executions, into their evaluations */
static int robustScores(RunEval *re, int misses, mgError *err) {
  mgRobustScore sc[MG_RUN_BATCH_MAX];
  double f[MG_RUN_BATCH_MAX];
  if (mgRobust_score(&re->sampler, &re->robust, re->plans, re->evs, misses, sc, f, err) != 0)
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

/* the simulations so far, retries aside (they depend on the load) */
static long runSimulations(const Run *run) {
  const mgPoolStats *ps = mgPool_stats(run->re.pool);
  return ps->simulations - ps->retried;
}

/* the time left: the search's (its simulation budget, or its generations,
 * whichever is nearer) and the validation's, at the rate so far */
static double timeLeft(const Run *run, const mgRunProgress *p) {
  long sims = p->simulations;
  if (sims <= 0 || p->elapsed_s <= 0) return -1.0;
  double per_sim = p->elapsed_s / (double)sims;
  long validate = run->opt->spread_samples >= 0 ? run->opt->spread_samples
                  : run->opt->robust > 0        ? MG_RUN_SPREAD_SAMPLES
                                                : 0;
  double left = 0.0;
  if (p->phase == MG_RUN_PHASE_SEARCH || p->phase == MG_RUN_PHASE_CONFIRM) {
    int done = p->report ? p->report->generation + 1 : 0;
    double by_gen = done > 0 ? p->elapsed_s / done * (p->total - done) : -1.0;
    double by_sims = p->budget > sims ? per_sim * (double)(p->budget - sims) : 0.0;
    left = p->budget > 0 && (by_gen < 0 || by_sims < by_gen) ? by_sims : by_gen;
    if (left < 0) return -1.0;
  }
  if (p->phase == MG_RUN_PHASE_RETEST) left = per_sim * (double)(p->of - p->done);
  if (p->phase == MG_RUN_PHASE_VALIDATE) validate = p->of - p->done;
  return left + per_sim * (double)validate;
}

/* the progress hook, for phase (report: the last generation's, or NULL) */
static void showProgress(Run *run, mgRunPhase phase, const mgGaReport *r, int done, int of) {
  if (run->opt->quiet || !run->hooks || !run->hooks->progress) return;
  mgRunProgress p = {phase, r ? r : (run->has_report ? &run->last : NULL),
                     mgGa_totalGenerations(&run->def), 0.0, mgClock_seconds() - run->prog_start_s,
                     0, 0, done, of, -1.0};
  if (phase != MG_RUN_PHASE_ROUTE) {
    mgChromosome best;
    mgOptimiser_best(run->ga, &best, NULL);
    const mgEvaluation *ev = mgCache_find(run->re.cache, &best);
    p.best_m = ev ? ev->fitness : p.report ? p.report->best : 0.0;
    p.simulations = runSimulations(run);
    if (run->opt->robust > 0) p.budget = mgPolicy_budget(&run->policy);
    p.left_s = timeLeft(run, &p);
  }
  run->hooks->progress(run->hooks->user, &p);
}

/* after a generation: its convergence row (the fitness selection ranks
 * by, docs/optimiser.md) and the progress line */
static void progress(Run *run, const mgGaReport *r) {
  double elapsed = mgClock_seconds() - run->prog_start_s;
  mgConvergenceRow row = {r->generation + 1, r->cycle, r->best, r->mean, r->evaluations, elapsed};
  if (!run->prog_failed && mgConvergence_add(&run->conv, &row, &run->prog_err) != 0)
    run->prog_failed = 1;
  run->last = *r;
  run->has_report = 1;
  showProgress(run, MG_RUN_PHASE_SEARCH, r, 0, 0);
}

/* the policy's phases, into the progress line */
static void policyPhase(void *user, int phase, int done, int total) {
  showProgress(user,
               phase == MG_POLICY_PHASE_CONFIRM ? MG_RUN_PHASE_CONFIRM
               : phase == MG_POLICY_PHASE_LEGS  ? MG_RUN_PHASE_ROUTE
                                                : MG_RUN_PHASE_RETEST,
               NULL, done, total);
}

/* ---------------------------------------------------------------- set-up */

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

/* the race's kinematic prior (mgPolicy.kin): samples after those the
 * start's legs were ranked and polished on */
static int kinRace(void *user, const mgChromosome *c) {
  const Run *run = user;
  return mgPolicy_kinSuccesses(&run->kin, run->re.clear, run->world, run->goal, &run->def.codec, c,
                               MG_POLICY_KIN_SAMPLES, MG_POLICY_KIN_SAMPLES);
}

/* --robust: the scored samples' definition, under the run's spread (the
 * one spread every sample of the run uses) */
static void setupRobust(Run *run) {
  RunEval *re = &run->re;
  long k = run->opt->robust;
  re->robust.samples = (int)k;
  re->robust.race = k < MG_RUN_ROBUST_RACE ? (int)k : MG_RUN_ROBUST_RACE;
  re->robust.race_fail = MG_RUN_ROBUST_RACE_FAIL;
  re->robust.stream = mgSpread_stream(run->seed, MG_SPREAD_STREAM_OPTIMISE);
  re->robust.tolerance_m = run->def.goal_tolerance_m;
  re->robust.field = re->field;
  re->robust.penalty_m = run->fit.penalty_m;
  /* each turn's spread grows with its size: 275 deg is -85 deg the long way */
  run->def.codec.short_turns = 1;
}

/* the GA definition, evaluator, cache, pool, policy and optimiser of a run;
 * for --resume with the checkpoint's state put back */
static int runSetup(Run *run, mgError *err) {
  const mgRunOptions *opt = run->opt;
  const mgWorld *world = run->world;
  mgGaDef *def = &run->def;
  *def = mgGa_defaultDef();
  def->generations_per_cycle = (int)opt->cycle;
  def->generations = (int)mgRun_generations(opt);
  def->codec.moves = opt->moves > 0 ? (int)opt->moves : MG_POLICY_MOVES_PAPER;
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
  re->robust.spread = run->robot_spread;
  re->plans = malloc(sizeof *re->plans * MG_RUN_BATCH_MAX);
  re->evs = malloc(sizeof *re->evs * MG_RUN_BATCH_MAX);
  re->slot = malloc(sizeof *re->slot * MG_RUN_BATCH_MAX);
  if (!re->plans || !re->evs || !re->slot) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  if (setupField(run, err) != 0) return -1;
  if (opt->robust > 0) setupRobust(run);
  if (mgPool_create(world, &run->fit, &run->pdef, &re->pool, err) != 0) return -1;
  re->bind = (mgRobustPoolSampler){re->pool, &re->robust.spread, re->robust.stream};
  re->sampler = mgRobust_poolSampler(&re->bind);
  if (re->field) {
    run->prog_start_s = run->start_s;
    showProgress(run, MG_RUN_PHASE_ROUTE, NULL, 0, 0);
    /* a robust run's legs are ranked on the kinematic spread, against the
     * fitness field's clearance (the race's prior uses it too) */
    if (opt->robust > 0 && mgClearmap_build(re->field, &re->clear, err) != 0) return -1;
    run->kin = (mgPolicyKin){&re->robust.spread, mgSpread_stream(0, MG_SPREAD_STREAM_LEGS),
                             def->goal_tolerance_m, re->clear, def->codec.moves, policyPhase, run};
    const mgPolicyKin *legs_kin = opt->robust > 0 ? &run->kin : NULL;
    /* no --moves: the improved search's own number (the paper keeps 6) */
    if (opt->moves == 0) {
      if (mgPolicy_moves(world, run->goal, &def->codec, (int)mgRun_maxMoves(),
                         opt->robust > 0 ? &re->sampler : NULL, (int)opt->robust, legs_kin,
                         &run->moves, err) != 0)
        return -1;
      def->codec.moves = run->moves.moves;
      run->moves_auto = 1;
    }
    /* a robust run starts from the legs the moves' choice took */
    int own = run->moves.found && opt->robust > 0;
    int found = own ? run->moves.moves
                    : mgPolicy_start(world, run->goal, re->field, &def->codec,
                                     def->goal_tolerance_m, opt->robust > 0, legs_kin, &run->route,
                                     err);
    if (own) run->route = run->moves.legs;
    if (found < 0) return -1;
    if (found) def->route = &run->route;
    run->route_moves = found;
  }
  if (mgGa_validate(def, err) != 0 ||
      mgCache_create(mgCodec_bits(&def->codec), &re->cache, err) != 0 ||
      mgOptimiser_create(opt->algorithm, def, evaluate, re, &run->ga, err) != 0)
    return -1;
  run->policy = mgPolicy_make(&re->robust, &def->codec, re->cache, re->sampler);
  run->policy.start = def->route;
  run->policy.start_n = run->moves.samples;
  run->policy.start_successes = run->moves.successes;
  run->policy.phase = policyPhase;
  run->policy.phase_user = run;
  if (re->clear) {
    run->policy.kin = kinRace;
    run->policy.kin_user = run;
  }
  run->prog_start_s = run->start_s;
  /* the stop rule's exact error rates, for the summary */
  if (opt->robust > 0 &&
      mgStopRule_rates(&run->policy.rule, &run->stop_alpha, &run->stop_beta) != 0)
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for the stop rule's error rates");
  if (!run->ck->resume) {
    /* an earlier run's checkpoint in this directory must not outlive the
     * files this run replaces (a --resume would continue the other run) */
    unlink(run->ck->path);
    return 0;
  }
  /* the state, cache, counters and rows at the checkpoint; elapsed time
   * goes on from the checkpoint's last row */
  mgPoolStats stats;
  mgConvergence *conv = &run->conv;
  mgCheckpointCheck check = {&run->fit, evaluate, re};
  if (mgCheckpoint_restore(run->ck->resume, run->ga, re->cache, &stats, conv, &check, err) != 0)
    return -1;
  mgPool_restoreStats(re->pool, &stats);
  if (conv->n > 0) {
    run->before_s = conv->rows[conv->n - 1].elapsed_s;
    run->prog_start_s = mgClock_seconds() - run->before_s;
  }
  return mgRundir_writeConvergence(run->dir, conv, err);
}

/* ------------------------------------------------------------------ loop */

/* the stop signals unblocked: a second one, while the interrupted run
 * writes its files, ends the process at once (rename keeps every file whole) */
static void allowSecondSignal(void) { mgStop_unblock(); }

static void runBest(const Run *run, mgChromosome *best) {
  mgChromosome opt;
  mgOptimiser_best(run->ga, &opt, NULL);
  mgPolicy_answer(&run->policy, &opt, best);
}

/* the best plan's success rate under the run's spread, on the validate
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
  uint64_t stream = mgSpread_stream(run->seed, MG_SPREAD_STREAM_VALIDATE);
  showProgress(run, MG_RUN_PHASE_VALIDATE, NULL, 0, (int)n);
  if (mgRobust_run(run->re.pool, &run->re.robust.spread, plan, stream, n, &run->spread, NULL, err) == 0) return 0;
  run->stopped = mgPool_stopSignal(run->re.pool);
  return run->stopped ? 0 : -1;
}

/* the optimiser's budget, or the robust policy's stop rule and budget (the
 * simulations counted without retries, which depend on the machine's load) */
static int runDone(const Run *run) {
  if (mgOptimiser_done(run->ga)) return 1;
  if (run->opt->robust == 0) return 0;
  mgChromosome best;
  mgOptimiser_best(run->ga, &best, NULL);
  return mgPolicy_done(&run->policy, &best, runSimulations(run));
}

static int writeCheckpoint(Run *run, mgError *err) {
  run->ck_written = 1;
  return mgCheckpoint_write(run->ck->path, &run->ck->def, run->ga, run->re.cache,
                            mgPool_stats(run->re.pool), &run->conv, err);
}

/* a stop before this new run's first checkpoint: the run's start goes
 * there, so --resume starts it again (as it would have run) instead of
 * finding no checkpoint */
static int checkpointOnStop(Run *run, mgError *err) {
  if (run->ck_written || run->ck->resume) return 0;
  run->ck_written = 1;
  return mgCheckpoint_writeStart(run->ck->path, &run->ck->def, err);
}

/* generations until done or a stop signal, with checkpoints after every
 * cycle end and at least every MG_RUN_CHECKPOINT_EVERY generations; then
 * the policy's re-test and the validation; the pool is freed at the end
 * (its counters kept) */
static int runLoop(Run *run, mgError *err) {
  int since_checkpoint = 0;
  run->stopped = 0;
  while (!runDone(run)) {
    mgGaReport r;
    mgChromosome best;
    int failed = mgOptimiser_step(run->ga, &r, err) != 0;
    if (!failed) {
      progress(run, &r);
      mgOptimiser_best(run->ga, &best, NULL);
      failed = mgPolicy_confirm(&run->policy, &best, err) != 0;
    }
    if (failed) {
      if ((run->stopped = mgPool_stopSignal(run->re.pool)) == 0 || checkpointOnStop(run, err) != 0)
        return -1;
      allowSecondSignal();
      break;
    }
    if (run->prog_failed) {
      *err = run->prog_err;
      return -1;
    }
    if ((r.cycle_ended || ++since_checkpoint >= MG_RUN_CHECKPOINT_EVERY || runDone(run)) &&
        writeCheckpoint(run, err) != 0)
      return -1;
    if (r.cycle_ended || since_checkpoint >= MG_RUN_CHECKPOINT_EVERY) since_checkpoint = 0;
  }
  if (!run->stopped) {
    mgChromosome best;
    mgOptimiser_best(run->ga, &best, NULL);
    run->confirmed = mgPolicy_stopRule(&run->policy, &best);
  }
  if (!run->stopped && !run->confirmed && run->policy.confirm &&
      mgPolicy_retest(&run->policy, err) != 0 &&
      (run->stopped = mgPool_stopSignal(run->re.pool)) == 0)
    return -1;
  if (!run->stopped && validateBest(run, err) != 0) return -1;
  if (!run->opt->quiet && run->hooks && run->hooks->progress)
    run->hooks->progress(run->hooks->user, NULL);
  /* no more simulations in workers: the scratch directory goes now, so a
   * second signal while the outputs are written leaves nothing in TMPDIR */
  run->pstats = *mgPool_stats(run->re.pool);
  run->jobs = mgPool_jobs(run->re.pool);
  mgPool_free(run->re.pool);
  run->re.pool = NULL;
  return 0;
}

/* ---------------------------------------------------------------- finish */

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
  /* a resumed run's total: the time before its checkpoint and this part */
  s.wall_seconds = mgClock_seconds() - run->start_s + run->before_s;
  s.failed_total = run->pstats.failed_total;
  s.failed_by_kind = run->pstats.failed;
  s.version = MICROGA_VERSION;
  s.interrupted = run->stopped != 0;
  s.retried = run->pstats.retried;
  s.robust = run->opt->robust;
  s.codec = &run->def.codec;
  s.moves = run->moves_auto ? &run->moves : NULL;
  s.spread = run->spread.n > 0 ? &run->spread : NULL;
  if (run->opt->robust > 0) {
    static const char *const kTest[] = {"untested", "accepted", "rejected", "truncated"};
    const mgPolicy *p = &run->policy;
    s.stop_rule = run->stopped ? "interrupted" : run->confirmed ? "accepted" : "raced";
    s.stop_test = kTest[mgPolicy_decision(p, best)];
    s.stop_samples = ev->test_samples;
    s.stop_failures = ev->test_failures;
    s.stop_p0 = p->rule.p0;
    s.stop_p1 = p->rule.p1;
    s.stop_alpha = run->stop_alpha;
    s.stop_beta = run->stop_beta;
    s.stop_budget = mgPolicy_budget(p);
  }
  return s;
}

/* EXTRA OUTPUTS, after the run directory's own files: --export FORMAT writes
 * best.<ext> through export.h, --png renders best.log over the world into
 * best.png. Further outputs of a finished run belong here. */
static int writeExtraOutputs(const Run *run, const mgPlan *plan, const mgEvaluation *best,
                             const char *bits, mgError *err) {
  const mgRunOptions *opt = run->opt;
  if (opt->export_format) {
    mgExportFormat fmt;
    if (mgExport_parseFormat(opt->export_format, &fmt, err) != 0) return -1;
    mgExportInfo info = mgExport_defaultInfo();
    info.world = opt->world;
    info.has_seed = 1;
    info.seed = run->seed;
    info.chromosome = bits;
    info.has_prediction = 1;
    info.final_x_m = best->sim.final_pos[0];
    info.final_y_m = best->sim.final_pos[1];
    info.final_yaw_deg = best->sim.final_rpy[2] * 180.0 / MG_PI;
    info.distance_m = best->distance_m;
    info.collided = best->collided;
    if (run->spread.n > 0) {
      info.has_spread = 1;
      info.spread_samples = run->spread.n;
      info.spread_success_rate = run->spread.rate;
    }
    char name[64], path[4200];
    snprintf(name, sizeof name, "best.%s", mgExport_extension(fmt));
    if (mgRundir_path(run->dir, name, path, sizeof path, err) != 0 ||
        mgExport_writeFile(fmt, plan, &info, NULL, path, err) != 0)
      return -1;
  }
  if (opt->png) {
    /* best.png: the world and best.log from the default top view */
    char log_path[4200], png_path[4200];
    mgLog log;
    memset(&log, 0, sizeof log);
    if (mgRundir_path(run->dir, "best.log", log_path, sizeof log_path, err) != 0 ||
        mgRundir_path(run->dir, "best.png", png_path, sizeof png_path, err) != 0 ||
        mgStatelog_read(log_path, &log, err) != 0)
      return -1;
    mgRenderDef rdef = mgRender_defaultDef();
    int rc = mgRender_png(run->world, &log, &rdef, png_path, err);
    mgLog_free(&log);
    if (rc != 0) return -1;
  }
  return 0;
}

/* the best so far into the run directory (best.log re-simulated, every
 * file, the extra outputs), then the report */
static int runFinish(Run *run, mgError *err) {
  mgChromosome best;
  runBest(run, &best);
  const mgEvaluation *found = mgCache_find(run->re.cache, &best);
  if (!found && run->stopped)
    return mgError_set(err, MG_EXIT_RUNTIME,
                       "interrupted by %s before any plan was evaluated", mgStop_name(run->stopped));
  if (!found)
    return mgError_set(err, MG_EXIT_RUNTIME, "the best chromosome is missing from the cache");
  if (run->stopped && !run->opt->quiet)
    fprintf(stderr,
            "microga: interrupted by %s after %d generations; writing the best so far\n",
            mgStop_name(run->stopped), mgOptimiser_counters(run->ga).generation);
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

  /* a plan too short for the way: the likely reason it missed */
  if (!ev.reached && run->route_moves > run->def.codec.moves && !run->opt->quiet)
    fprintf(stderr, "microga: the way needs at least %d moves; the plan has %d (--moves)\n",
            run->route_moves, run->def.codec.moves);
  mgRunSummary s = runSummary(run, &best, plan, &ev);
  if (mgRundir_writeConvergence(run->dir, &run->conv, err) != 0 ||
      mgRundir_writeBest(run->dir, &s, err) != 0 || mgRundir_writeSummary(run->dir, &s, err) != 0)
    return -1;
  char bits[MG_CHROM_MAX + 1];
  mgChromosome_format(&best, bits);
  if (writeExtraOutputs(run, plan, &ev, bits, err) != 0) return -1;
  /* a finished run needs no checkpoint; an interrupted one resumes from it */
  if (!run->stopped) unlink(run->ck->path);
  if (run->opt->quiet || !run->hooks || !run->hooks->report) return 0;
  mgRunReport rep = {run->dir,     &ev,      plan,           s.evaluations, &run->pstats,
                     s.spread,     run->confirmed, &s, s.wall_seconds};
  return run->hooks->report(run->hooks->user, &rep, err);
}

int mgRun_optimise(Run *run, mgError *err) {
  int rc = -1;
  if (runSetup(run, err) == 0 && runLoop(run, err) == 0) rc = runFinish(run, err);
  mgOptimiser_free(run->ga);
  mgPool_free(run->re.pool);
  mgCache_free(run->re.cache);
  mgDistfield_free(run->re.field);
  mgClearmap_free(run->re.clear);
  mgConvergence_free(&run->conv);
  free(run->re.plans);
  free(run->re.evs);
  free(run->re.slot);
  return rc;
}
