/* Run directory outputs (see include/microga/rundir.h for the layout).
 *
 * summary.json, one object, keys in this order:
 *   {"world": "maze2.world", "seed": 101, "algorithm": "paper",
 *    "restart": "none", "stop_at_goal": false, "jobs": 2,
 *    "interrupted": false, "generations": 300, "evaluations": 3092, "simulations": 2875,
 *    "best_distance_m": 0.123, "goal": [2, 0], "goal_tolerance_m": 0.2,
 *    "reached_goal": true, "collided": false, "best_chromosome": "0110...",
 *    "best_plan": [{"turn_deg": -12.5, "advance_cm": 40.2}, ...],
 *    "plan_duration_s": 9.87, "wall_seconds": 61.2,
 *    "failed_evaluations": 0,
 *    "failed_by_kind": {"crash": 0, "exit": 0, "timeout": 0, "log": 0, "nan": 0,
 *                       "retried": 0},
 *    "robust": 0, "moves": 6, "spread_samples": 200, "spread_success_rate": 0.97,
 *    "spread_wilson": [0.936, 0.986], "spread_collisions": 2,
 *    "stop_rule": {"end": "accepted", "test": "accepted", "fresh_samples": 95,
 *                  "fresh_failures": 0, "p0": 0.95, "p1": 0.98,
 *                  "alpha": 0.0495, "beta": 0.0421, "budget_simulations": 6000},
 *    "version": "0.1.0"}
 * The seed is a JSON integer up to 2^64 - 1 (exact in Python; JavaScript
 * readers need a big-integer parse). evaluations counts fitness requests
 * (cache hits included), simulations the children actually forked, and
 * failed_evaluations the simulations that failed (a cached failure counts
 * once). interrupted is true when a stop signal (SIGINT, SIGTERM, SIGHUP)
 * ended the run: generations then counts the generations completed and the
 * best is the best found so far. plan_duration_s is the simulated time of the best plan in
 * optimiser mode: up to its first contact when it collided. failed_by_kind
 * counts the failures that repeated on their one retry, and "retried" the
 * failed simulations that were run again. robust is --robust K, moves the
 * plan's turn/advance pairs (--moves); the spread_
 * keys validate the best plan under the robot's spread (include/microga/
 * spread.h) and are null when no validation ran. stop_rule (null for a
 * nominal run) is the robust run's sequential stop rule (robust_policy.h):
 * how the run ended, the answer's test on its fresh samples, and the test's
 * exact chance of accepting a plan at p0 (alpha) and of not accepting one
 * at p1 (beta). */
#include "microga/rundir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int mgConvergence_add(mgConvergence *conv, const mgConvergenceRow *row, mgError *err) {
  if (conv->n == conv->cap) {
    int cap = conv->cap ? conv->cap * 2 : 512;
    mgConvergenceRow *rows = realloc(conv->rows, sizeof *rows * (size_t)cap);
    if (!rows) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (convergence)");
    conv->rows = rows;
    conv->cap = cap;
  }
  conv->rows[conv->n++] = *row;
  return 0;
}

void mgConvergence_free(mgConvergence *conv) {
  free(conv->rows);
  conv->rows = NULL;
  conv->n = conv->cap = 0;
}

void mgRundir_movesReason(const mgRunSummary *s, char *buf, size_t size) {
  int moves = s->codec->moves;
  const mgPolicyMoves *m = s->moves;
  if (!m)
    snprintf(buf, size, "%s %d", strcmp(s->algorithm, "paper") == 0 ? "the paper's" : "--moves",
             moves);
  else if (!m->found)
    snprintf(buf, size, "no legs reach the goal in the most moves a plan may have; the paper's %d",
             moves);
  else if (m->samples > 0)
    snprintf(buf, size,
             "%d moves keep %.1f cm of clearance from the walls; of %d ways tried under the "
             "spread, these legs did best: %d of %d simulated and %d of %d kinematic "
             "executions reached the goal",
             moves, 100.0 * m->clearance_m, m->candidates, m->successes, m->samples,
             m->kin_successes, m->kin_samples);
  else
    snprintf(buf, size, "%d moves keep %.1f cm of clearance from the walls%s", moves,
             100.0 * m->clearance_m,
             moves > MG_POLICY_MOVES_PAPER ? "; the paper's 6 keep less than 5 cm" : "");
}

int mgRundir_create(const char *dir, mgError *err) {
  char buf[4096];
  if (!dir[0]) return mgError_set(err, MG_EXIT_USAGE, "empty output directory");
  if (strlen(dir) >= sizeof buf) return mgError_set(err, MG_EXIT_RUNTIME, "%s: path too long", dir);
  strcpy(buf, dir);
  for (char *p = buf + 1;; p++) {
    if (*p == '/' || *p == '\0') {
      char saved = *p;
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot create directory: %s", buf,
                           strerror(errno));
      *p = saved;
      if (saved == '\0') break;
    }
  }
  struct stat st;
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: not a directory", dir);
  return 0;
}

/* a lock file removed by mgRundir_unlock while another process had it open
 * can be locked by that process although a new one holds the new file;
 * the lock holds only when the locked file is still the one at the path.
 * A few tries are enough: each retry follows a finished run's removal. */
#define MG_RUNDIR_LOCK_TRIES 8

int mgRundir_lock(const char *dir, mgError *err) {
  char path[4200];
  if (mgRundir_path(dir, MG_RUNDIR_LOCK_NAME, path, sizeof path, err) != 0) return -1;
  for (int attempt = 0; attempt < MG_RUNDIR_LOCK_TRIES; attempt++) {
    int fd = open(path, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0)
      return mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot lock: %s", path, strerror(errno));
    /* a POSIX record lock, not flock: forked workers do not inherit it, so
     * it ends exactly with this process, and F_GETLK names the holder */
    struct flock lk = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
    if (fcntl(fd, F_SETLK, &lk) == 0) {
      struct stat held, now;
      if (fstat(fd, &held) == 0 && stat(path, &now) == 0 && held.st_dev == now.st_dev &&
          held.st_ino == now.st_ino)
        return 0; /* held until mgRundir_unlock or the process exits */
      close(fd);  /* removed under us: lock the file that is there now */
      continue;
    }
    int e = errno;
    struct flock who = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
    int known =
        (e == EACCES || e == EAGAIN) && fcntl(fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK;
    close(fd);
    if (known)
      return mgError_set(err, MG_EXIT_RUNTIME, "%s is in use by process %ld", dir,
                         (long)who.l_pid);
    if (e == EACCES || e == EAGAIN)
      return mgError_set(err, MG_EXIT_RUNTIME, "%s is in use by another process", dir);
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot lock: %s", path, strerror(e));
  }
  return mgError_set(err, MG_EXIT_RUNTIME, "%s is in use by another process", dir);
}

void mgRundir_unlock(const char *dir) {
  char path[4200];
  mgError err = {0};
  if (mgRundir_path(dir, MG_RUNDIR_LOCK_NAME, path, sizeof path, &err) != 0) return;
  /* removed while still locked, so no other run can take the old file for
   * a lock (mgRundir_lock checks it locked the file at the path); closing
   * any descriptor of the file then drops this process's lock on it */
  int fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  unlink(path);
  if (fd >= 0) close(fd);
}

int mgRundir_path(const char *dir, const char *name, char *buf, size_t size, mgError *err) {
  if (snprintf(buf, size, "%s/%s", dir, name) >= (int)size)
    return mgError_set(err, MG_EXIT_RUNTIME, "%s/%s: path too long", dir, name);
  return 0;
}

static const char *jsonBool(int v) { return v ? "true" : "false"; }

int mgRundir_writeSummary(const char *dir, const mgRunSummary *s, mgError *err) {
  char path[4200];
  mgAtomicFile af;
  if (mgRundir_path(dir, "summary.json", path, sizeof path, err) != 0 ||
      mgAtomicFile_open(&af, path, err) != 0)
    return -1;
  FILE *fp = af.fp;
  char bits[MG_CHROM_MAX + 1];
  mgChromosome_format(s->best_chromosome, bits);
  fputs("{\n  \"world\": ", fp);
  mgJson_string(fp, s->world);
  fprintf(fp, ",\n  \"seed\": %llu,\n  \"algorithm\": ", (unsigned long long)s->seed);
  mgJson_string(fp, s->algorithm);
  fputs(",\n  \"restart\": ", fp);
  mgJson_string(fp, s->restart);
  fprintf(fp, ",\n  \"stop_at_goal\": %s,\n  \"jobs\": %d,\n", jsonBool(s->stop_at_goal), s->jobs);
  fprintf(fp, "  \"interrupted\": %s,\n", jsonBool(s->interrupted));
  fprintf(fp, "  \"generations\": %d,\n  \"evaluations\": %ld,\n  \"simulations\": %ld,\n",
          s->generations, s->evaluations, s->simulations);
  fprintf(fp, "  \"simulated_steps\": %ld,\n  \"reused_steps\": %ld,\n", s->simulated_steps,
          s->reused_steps);
  fprintf(fp, "  \"best_distance_m\": %.17g,\n  \"goal\": [%.17g, %.17g],\n", s->best->fitness,
          s->goal[0], s->goal[1]);
  fprintf(fp, "  \"goal_tolerance_m\": %.17g,\n  \"reached_goal\": %s,\n  \"collided\": %s,\n",
          s->goal_tolerance_m, jsonBool(s->best->reached), jsonBool(s->best->collided));
  fputs("  \"best_chromosome\": ", fp);
  mgJson_string(fp, bits);
  fputs(",\n  \"best_plan\": [", fp);
  /* decoded plans alternate turn, advance */
  for (int i = 0; i + 1 < s->best_plan->n; i += 2)
    fprintf(fp, "%s{\"turn_deg\": %.17g, \"advance_cm\": %.17g}", i ? ", " : "",
            s->best_plan->cmd[i].value, s->best_plan->cmd[i + 1].value);
  fprintf(fp, "],\n  \"plan_duration_s\": %.17g,\n  \"wall_seconds\": %.17g,\n",
          s->best->sim.sim_seconds, s->wall_seconds);
  fprintf(fp, "  \"failed_evaluations\": %ld,\n  \"failed_by_kind\": {", s->failed_total);
  for (int k = 1; k < MG_EVAL_FAILURE_KINDS; k++)
    fprintf(fp, "%s\"%s\": %ld", k > 1 ? ", " : "", mgEvalFailure_name((mgEvalFailure)k),
            s->failed_by_kind[k]);
  fprintf(fp, ", \"retried\": %ld},\n  \"robust\": %ld,\n  \"moves\": %d,\n", s->retried, s->robust,
          s->codec->moves);
  char why[256];
  mgRundir_movesReason(s, why, sizeof why);
  fprintf(fp, "  \"moves_chosen\": \"%s\",\n  \"moves_reason\": ", s->moves ? "auto" : "fixed");
  mgJson_string(fp, why);
  fputs(",\n", fp);
  if (s->spread)
    fprintf(fp,
            "  \"spread_samples\": %ld,\n  \"spread_success_rate\": %.17g,\n"
            "  \"spread_wilson\": [%.17g, %.17g],\n  \"spread_collisions\": %ld,\n",
            s->spread->n, s->spread->rate, s->spread->wilson_lo, s->spread->wilson_hi,
            s->spread->collisions);
  else
    fputs("  \"spread_samples\": 0,\n  \"spread_success_rate\": null,\n"
          "  \"spread_wilson\": null,\n  \"spread_collisions\": null,\n", fp);
  if (s->stop_rule)
    fprintf(fp,
            "  \"stop_rule\": {\"end\": \"%s\", \"test\": \"%s\", \"fresh_samples\": %d, "
            "\"fresh_failures\": %d, \"p0\": %.17g, \"p1\": %.17g, \"alpha\": %.17g, "
            "\"beta\": %.17g, \"budget_simulations\": %ld},\n",
            s->stop_rule, s->stop_test, s->stop_samples, s->stop_failures, s->stop_p0, s->stop_p1,
            s->stop_alpha, s->stop_beta, s->stop_budget);
  else
    fputs("  \"stop_rule\": null,\n", fp);
  fputs("  \"version\": ", fp);
  mgJson_string(fp, s->version);
  fputs("\n}\n", fp);
  return mgAtomicFile_commit(&af, err);
}

int mgRundir_writeConvergence(const char *dir, const mgConvergence *conv, mgError *err) {
  char path[4200];
  mgAtomicFile af;
  if (mgRundir_path(dir, "convergence.csv", path, sizeof path, err) != 0 ||
      mgAtomicFile_open(&af, path, err) != 0)
    return -1;
  fputs("generation,cycle,best_distance_m,mean_distance_m,evaluations,elapsed_s\n", af.fp);
  for (int i = 0; i < conv->n; i++) {
    const mgConvergenceRow *r = &conv->rows[i];
    fprintf(af.fp, "%d,%d,%.17g,%.17g,%ld,%.6f\n", r->generation, r->cycle, r->best_distance_m,
            r->mean_distance_m, r->evaluations, r->elapsed_s);
  }
  return mgAtomicFile_commit(&af, err);
}

int mgRundir_writeBest(const char *dir, const mgRunSummary *s, mgError *err) {
  char path[4200];
  mgAtomicFile af;
  if (mgRundir_path(dir, "best.chromosome", path, sizeof path, err) != 0 ||
      mgAtomicFile_open(&af, path, err) != 0)
    return -1;
  mgChromosome_writeCodec(s->best_chromosome, s->codec, af.fp);
  if (mgAtomicFile_commit(&af, err) != 0) return -1;

  if (mgRundir_path(dir, "best.plan", path, sizeof path, err) != 0 ||
      mgAtomicFile_open(&af, path, err) != 0)
    return -1;
  /* the header keeps newlines out of the comment lines */
  fputs("# microga best plan\n# world ", af.fp);
  for (const char *p = s->world; *p; p++) fputc(*p == '\n' ? ' ' : *p, af.fp);
  fprintf(af.fp, "\n# seed %llu\n# distance_m %.17g%s\n", (unsigned long long)s->seed,
          s->best->fitness,
          s->best->collided ? " (collided: contact distance + penalty)" : "");
  mgPlan_write(s->best_plan, af.fp);
  return mgAtomicFile_commit(&af, err);
}

int mgRundir_writeBestLog(const char *dir, const mgWorld *world, const mgPlan *plan,
                          const mgSimDef *def, mgSimResult *res, mgError *err) {
  char path[4200];
  mgAtomicFile af;
  if (mgRundir_path(dir, "best.log", path, sizeof path, err) != 0 ||
      mgAtomicFile_open(&af, path, err) != 0)
    return -1;
  mgStatelogWriter w;
  memset(&w, 0, sizeof w);
  w.fp = af.fp; /* mgSim_run writes the header itself */
  errno = 0;
  if (mgSim_run(world, plan, def, &w, res, err) != 0) {
    /* a full disk shows here first: name the file and the reason */
    int e = errno;
    if (ferror(af.fp))
      mgError_set(err, MG_EXIT_RUNTIME, "%s: write failed: %s", path, strerror(e ? e : EIO));
    mgAtomicFile_abort(&af);
    return -1;
  }
  return mgAtomicFile_commit(&af, err);
}
