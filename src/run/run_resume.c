/* The run's entry point: the world loaded (or a checkpoint's, for
 * --resume), the run directory made and locked, the stop signals held for
 * the whole run (see include/microga/run.h). */
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "microga/algorithms.h"
#include "microga/calibration.h"
#include "microga/stop.h"
#include "microga/world.h"
#include "run/run_int.h"

/* the definition a checkpoint records, from the options and the loaded world */
static int checkpointDef(const mgRunOptions *o, const mgWorld *world, uint64_t seed,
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
  d->generations = mgRun_generations(o);
  d->cycle = o->cycle;
  d->moves = o->moves;
  d->has_goal = o->has_goal;
  d->goal[0] = o->goal[0];
  d->goal[1] = o->goal[1];
  d->has_tolerance = o->has_tolerance;
  d->tolerance_m = o->tolerance_m;
  d->stop_at_goal = o->stop_at_goal;
  d->robust = o->robust;
  d->nfiles = world->nfiles;
  d->files = world->files;
  return 0;
}

/* appends the printf-formatted part to out (of size, used len so far) */
static size_t addPart(char *out, size_t size, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static size_t addPart(char *out, size_t size, size_t len, const char *fmt, ...) {
  if (len >= size) return len;
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(out + len, size - len, fmt, ap);
  va_end(ap);
  return n < 0 ? len : len + (size_t)n;
}

void mgRun_defaultDir(const mgRunOptions *o, char *out, size_t size) {
  char name[256];
  mgRun_worldName(o->world, name, sizeof name);
  size_t len = addPart(out, size, 0, "runs/%s-%llu", name, (unsigned long long)o->seed);
  /* d: o without --generations, whose budget is the default one for o's
   * algorithm, --robust and --cycle (those are parts of their own) */
  mgRunOptions d;
  mgRun_defaultOptions(&d);
  d.algorithm = o->algorithm;
  d.robust = o->robust;
  d.cycle = o->cycle;
  if (o->algorithm != mgAlgorithms_find(MG_ALGORITHM_DEFAULT))
    len = addPart(out, size, len, "-%s", o->algorithm->name);
  if (o->moves != d.moves) len = addPart(out, size, len, "-moves%ld", o->moves);
  if (o->generations > 0 && o->generations != mgRun_generations(&d))
    len = addPart(out, size, len, "-gen%ld", o->generations);
  if (o->cycle != MG_RUN_CYCLE_DEFAULT) len = addPart(out, size, len, "-cycle%ld", o->cycle);
  if (o->robust != mgRun_defaultRobust(o->algorithm))
    len = addPart(out, size, len, "-robust%ld", o->robust);
  if (o->restart == MG_GA_RESTART_DIVERSITY) len = addPart(out, size, len, "-restart-diversity");
  if (o->stop_at_goal) len = addPart(out, size, len, "-stop-at-goal");
  if (o->has_goal) len = addPart(out, size, len, "-goal%g,%g", o->goal[0], o->goal[1]);
  if (o->has_tolerance) len = addPart(out, size, len, "-tol%g", o->tolerance_m);
  /* another robot or spread: the model's and the file's names */
  char part[256];
  if (o->robot) {
    const char *slash = strrchr(o->robot, '/');
    len = addPart(out, size, len, "-%s", slash && slash[1] ? slash + 1 : o->robot);
  }
  if (o->calibration) {
    mgRun_worldName(o->calibration, part, sizeof part);
    addPart(out, size, len, "-cal-%s", part);
  }
}

/* the first file the world's load reads now that is not the one the
 * checkpoint recorded at its place (other bytes, another file, or one more
 * or fewer), or -1 when all are the same; a checkpoint of an older build
 * records none */
static int changedFile(const mgCheckpointDef *d, const mgWorld *world) {
  if (d->nfiles == 0) return -1;
  for (int k = 0; k < world->nfiles || k < d->nfiles; k++)
    if (k >= world->nfiles || k >= d->nfiles || world->files[k].hash != d->files[k].hash) return k;
  return -1;
}

/* the run's options from its checkpoint (a resumed run's definition) */
static void optionsFrom(const mgCheckpointDef *d, mgRunOptions *o) {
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
}

/* --resume DIR: the options from DIR/checkpoint; its world must be the
 * same bytes (world file and robot model) as when the run started */
static int resumeRun(mgRunOptions *o, RunCheckpoint *ck, mgWorld **world, mgError *err) {
  if (mgRundir_path(o->resume, MG_CHECKPOINT_NAME, ck->path, sizeof ck->path, err) != 0 ||
      mgCheckpoint_read(ck->path, &ck->resume, err) != 0)
    return -1;
  const mgCheckpointDef *d = mgCheckpoint_def(ck->resume);
  /* the limits the command line would have enforced */
  const char *over = d->generations > MG_RUN_GENERATIONS_MAX ? "generations"
                     : d->cycle > MG_RUN_GENERATIONS_MAX     ? "cycle"
                     : d->moves > mgRun_maxMoves()           ? "moves"
                     : d->has_tolerance && d->tolerance_m > MG_RUN_TOLERANCE_MAX_M ? "tolerance"
                                                                                   : NULL;
  if (over) return mgCheckpoint_failAt(ck->resume, over, "beyond what the command line accepts", err);
  ck->def = *d;
  o->world = ck->def.world;
  optionsFrom(d, o);
  /* the world as the run opened it: from the same directory the same
   * path (so best.log's header is the same), from elsewhere through the
   * directory the run started in */
  char path[8200], cwd[4096];
  if (d->world_path[0] == '/' || !d->world_dir[0] ||
      (getcwd(cwd, sizeof cwd) && strcmp(cwd, d->world_dir) == 0))
    snprintf(path, sizeof path, "%s", d->world_path);
  else
    snprintf(path, sizeof path, "%s/%s", d->world_dir, d->world_path);
  if (mgWorld_open(path, NULL, world, err) != 0) return -1;
  uint64_t wh, mh;
  if (mgCheckpoint_hashFile((*world)->path, &wh, err) != 0 ||
      mgCheckpoint_hashFile((*world)->robot.path, &mh, err) != 0)
    return -1;
  if (wh != d->world_hash || mh != d->model_hash)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s: the %s changed since the checkpoint was written (%s); refusing to resume",
                       ck->path, wh != d->world_hash ? "world file" : "robot model",
                       wh != d->world_hash ? (*world)->path : (*world)->robot.path);
  /* an included model edited: named here, before its changed results
   * would be blamed on the cache or the seed */
  int k = changedFile(d, *world);
  if (k >= 0)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s: %s %s the checkpoint was written; refusing to resume", ck->path,
                       k < (*world)->nfiles ? (*world)->files[k].path : d->files[k].path,
                       k >= (*world)->nfiles ? "is no longer read, as it was when"
                       : k >= d->nfiles      ? "is read now, and was not when"
                                             : "changed since");
  return 0;
}

/* restores the caller's signal mask; after a stop by signal (status
 * 128 + signal, from the load, the distance field or the pool) the pending
 * stop signals are taken first, so restoring the mask cannot kill the
 * process after its status and files are decided */
static void restoreSignals(int status, const sigset_t *old) {
  if (status > 128) mgStop_takeAll();
  mgStop_restore(old);
}

static int statusOf(const mgError *err) { return err->status ? err->status : MG_EXIT_RUNTIME; }

int mgRun_main(mgRunOptions *o, double start_s, const mgRunHooks *hooks, mgError *err) {
  /* ^C / SIGTERM stay pending during the run; the pool notices them, stops
   * its children and the run ends through the normal clean-up (128 + signal) */
  sigset_t old;
  mgStop_block(&old);
  mgWorld *world = NULL;
  RunCheckpoint ck;
  memset(&ck, 0, sizeof ck);
  /* loading polls for those signals (mgWorld_load): one that stops it ends
   * the run here with 128 + signal and its message, before the run
   * directory exists (a resumed run's directory is left as it was) */
  mgSpread spread = mgSpread_default();
  int failed = o->resume ? resumeRun(o, &ck, &world, err) != 0
                         : mgWorld_open(o->world, o->robot, &world, err) != 0 ||
                               (o->calibration &&
                                mgCalibration_apply(o->calibration, world, &spread, err) != 0) ||
                               mgWorld_check(world, err) != 0;
  if (!failed && !o->quiet) mgWorld_printWarnings(world, stderr);
  if (failed) {
    int status = statusOf(err);
    mgCheckpoint_free(ck.resume);
    mgWorld_free(world);
    restoreSignals(status, &old);
    return status;
  }
  char dir[4096];
  if (o->out)
    snprintf(dir, sizeof dir, "%s", o->out);
  else
    mgRun_defaultDir(o, dir, sizeof dir);
  Run run;
  memset(&run, 0, sizeof run);
  run.opt = o;
  run.hooks = hooks;
  run.world = world;
  run.robot_spread = spread;
  run.dir = dir;
  run.seed = o->seed;
  run.start_s = start_s;
  run.ck = &ck;
  int status = 0, locked = 0;
  if (mgRundir_create(dir, err) != 0 || (locked = mgRundir_lock(dir, err) == 0) == 0 ||
      (!ck.resume && (checkpointDef(o, world, o->seed, &ck.def, err) != 0 ||
                      mgRundir_path(dir, MG_CHECKPOINT_NAME, ck.path, sizeof ck.path, err) != 0)) ||
      mgRun_optimise(&run, err) != 0)
    status = statusOf(err);
  /* the lock file goes with the run that took it (never another's) */
  if (locked) mgRundir_unlock(dir);
  /* as a shell reports a death by that signal, also when nothing could be
   * written (the message says why) */
  if (run.stopped) status = 128 + run.stopped;
  restoreSignals(status, &old);
  mgCheckpoint_free(ck.resume);
  mgWorld_free(world);
  return status;
}
