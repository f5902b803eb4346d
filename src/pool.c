/* Forked evaluation pool (see include/microga/pool.h).
 *
 * Parent                                   child (one per simulation)
 *   pipe(p); fork() ────────────────────>    close(p[0])
 *   close(p[1])                              mgSim_run (no per-step records)
 *   poll(p[0]) until EOF or deadline         write <scratch>/sim-<n>.log
 *   waitpid(pid)  (SIGKILL at deadline)      _exit(0 | 1 sim error | 3 NaN pose)
 *   mgStatelog_readResult, unlink the log
 *
 * The pipe is only an exit notification: when the child ends in any way its
 * write end closes and poll() wakes the parent, so the parent sleeps in
 * poll() with a timeout set by the nearest deadline and needs no signal
 * handler. Simulations are numbered 1, 2, ... in launch order, which is
 * input order, over the pool's whole life.
 *
 * Test-only fault injection: mgPoolDef.faults (the CLI passes the
 * environment variable MICROGA_TEST_FAULT) is a comma-separated list of
 * KIND:N, making the child of simulation N misbehave:
 *   crash     die of SIGSEGV            abort     die of SIGABRT (abort())
 *   kill      die of SIGKILL            hang      sleep forever (time limit)
 *   exit      _exit(1) with no log      garbage   write a log that is not a log
 *   truncate  write the log, cut it in half
 *   nan       report a NaN final pose
 * and limit:S sets the time limit of the faulted simulations to S seconds
 * (so a hang test is quick; healthy children keep the normal limit). When faults is NULL none of this costs anything.
 *
 * Interrupts: SIGINT, SIGTERM and SIGHUP are blocked while a batch runs;
 * the loop checks for them at least every 50 ms, kills and reaps every
 * child, removes their logs and returns "interrupted by signal N", so the
 * caller can remove the scratch directory and exit. A signal that arrives
 * between batches acts as usual (the scratch directory is then empty),
 * unless the caller keeps the signals blocked for its whole run, as the
 * optimiser does: then the next batch notices it. */
#include "microga/pool.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define MG_POOL_FAULTS_MAX 64
#define MG_CHILD_EXIT_SIM 1 /* mgSim_run or the log write failed */
#define MG_CHILD_EXIT_NAN 3 /* the simulation produced a non-finite pose */
/* time limit: a fixed allowance plus generous per-command and per-motion
 * terms (a real simulation of a 6-move plan takes well under a second) */
#define MG_LIMIT_BASE_S 10.0
#define MG_LIMIT_PER_COMMAND_S 0.5
#define MG_LIMIT_PER_CM_S 0.02
#define MG_LIMIT_PER_DEG_S 0.005
#define MG_POLL_MAX_MS 50 /* latency of noticing SIGINT / SIGTERM during a batch */

typedef enum Fault { F_NONE, F_CRASH, F_ABORT, F_KILL, F_HANG, F_EXIT, F_GARBAGE, F_TRUNCATE, F_NAN } Fault;

typedef struct FaultAt {
  Fault kind;
  long sim; /* 1-based simulation number */
} FaultAt;

typedef struct Child {
  pid_t pid;
  int fd;          /* read end of the exit-notification pipe */
  int index;       /* input index */
  long sim;        /* simulation number */
  double deadline; /* monotonic seconds */
  char log[4200];
} Child;

struct mgPool {
  const mgWorld *world;
  const mgFitnessDef *fit;
  mgPoolDef def;
  char scratch[4096];
  mgPoolStats stats;
  int nfaults;
  FaultAt faults[MG_POOL_FAULTS_MAX];
  double fault_limit_s; /* > 0: limit:S from the fault spec (faulted children only) */
};

static double nowSeconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

mgPoolDef mgPool_defaultDef(void) {
  mgPoolDef d;
  memset(&d, 0, sizeof d);
  d.jobs = 0;
  d.sim = mgSim_defaultDef();
  d.sim.stop_at_contact = 1;
  d.time_limit_s = 0.0;
  d.scratch_parent = NULL;
  d.faults = NULL;
  return d;
}

double mgPool_timeLimit(const mgPlan *plan) {
  return MG_LIMIT_BASE_S + MG_LIMIT_PER_COMMAND_S * plan->n +
         MG_LIMIT_PER_CM_S * mgPlan_advanceCm(plan) + MG_LIMIT_PER_DEG_S * mgPlan_turnDeg(plan);
}

static int parseFaults(mgPool *pool, const char *spec, mgError *err) {
  static const struct { const char *name; Fault kind; } names[] = {
      {"crash", F_CRASH}, {"abort", F_ABORT},     {"kill", F_KILL},
      {"hang", F_HANG},   {"exit", F_EXIT},       {"garbage", F_GARBAGE},
      {"truncate", F_TRUNCATE}, {"nan", F_NAN}};
  const char *p = spec;
  while (*p) {
    const char *colon = strchr(p, ':');
    const char *end = strchr(p, ',');
    if (!end) end = p + strlen(p);
    if (!colon || colon > end)
      return mgError_set(err, MG_EXIT_USAGE, "MICROGA_TEST_FAULT: expected KIND:N in '%s'", spec);
    size_t nl = (size_t)(colon - p);
    char *num_end;
    if (nl == 5 && strncmp(p, "limit", 5) == 0) {
      double s = strtod(colon + 1, &num_end);
      if (num_end != end || !(s > 0))
        return mgError_set(err, MG_EXIT_USAGE, "MICROGA_TEST_FAULT: bad limit in '%s'", spec);
      pool->fault_limit_s = s;
    } else {
      Fault kind = F_NONE;
      for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strlen(names[i].name) == nl && strncmp(p, names[i].name, nl) == 0) kind = names[i].kind;
      long n = strtol(colon + 1, &num_end, 10);
      if (kind == F_NONE || num_end != end || n < 1)
        return mgError_set(err, MG_EXIT_USAGE, "MICROGA_TEST_FAULT: bad entry in '%s'", spec);
      if (pool->nfaults >= MG_POOL_FAULTS_MAX)
        return mgError_set(err, MG_EXIT_USAGE, "MICROGA_TEST_FAULT: more than %d faults",
                           MG_POOL_FAULTS_MAX);
      pool->faults[pool->nfaults++] = (FaultAt){kind, n};
    }
    p = *end ? end + 1 : end;
  }
  return 0;
}

static Fault faultFor(const mgPool *pool, long sim) {
  for (int i = 0; i < pool->nfaults; i++)
    if (pool->faults[i].sim == sim) return pool->faults[i].kind;
  return F_NONE;
}

static void removeScratch(const char *dir) {
  DIR *d = opendir(dir);
  if (d) {
    struct dirent *e;
    char path[8192];
    while ((e = readdir(d)) != NULL) {
      if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
      unlink(path);
    }
    closedir(d);
  }
  rmdir(dir);
}

int mgPool_create(const mgWorld *world, const mgFitnessDef *fit, const mgPoolDef *def,
                  mgPool **out, mgError *err) {
  *out = NULL;
  mgPool *pool = calloc(1, sizeof *pool);
  if (!pool) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (pool)");
  pool->world = world;
  pool->fit = fit;
  pool->def = *def;
  if (pool->def.jobs <= 0) {
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    pool->def.jobs = cpus < 1 ? 1 : (cpus > MG_POOL_JOBS_MAX ? MG_POOL_JOBS_MAX : (int)cpus);
  }
  if (pool->def.jobs > MG_POOL_JOBS_MAX) pool->def.jobs = MG_POOL_JOBS_MAX;
  if (def->faults && def->faults[0] && parseFaults(pool, def->faults, err) != 0) {
    free(pool);
    return -1;
  }
  pool->def.faults = NULL; /* parsed; the caller's string need not outlive us */
  const char *parent = def->scratch_parent;
  if (!parent || !parent[0]) parent = getenv("TMPDIR");
  if (!parent || !parent[0]) parent = "/tmp";
  if (snprintf(pool->scratch, sizeof pool->scratch, "%s/microga-XXXXXX", parent) >=
      (int)sizeof pool->scratch) {
    free(pool);
    return mgError_set(err, MG_EXIT_RUNTIME, "scratch directory path too long");
  }
  if (!mkdtemp(pool->scratch)) {
    int e = errno;
    free(pool);
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot make a scratch directory: %s", parent,
                       strerror(e));
  }
  *out = pool;
  return 0;
}

void mgPool_free(mgPool *pool) {
  if (!pool) return;
  removeScratch(pool->scratch);
  free(pool);
}

const mgPoolStats *mgPool_stats(const mgPool *pool) { return &pool->stats; }
int mgPool_jobs(const mgPool *pool) { return pool->def.jobs; }
const char *mgPool_scratchDir(const mgPool *pool) { return pool->scratch; }

/* the signals that end an interactive run; held pending during a batch */
static void stopSignals(sigset_t *set) {
  sigemptyset(set);
  sigaddset(set, SIGINT);
  sigaddset(set, SIGTERM);
  sigaddset(set, SIGHUP);
}

/* 1 when a stop signal is pending (blocked); it is then taken and named in err */
static int interrupted(mgError *err) {
  sigset_t pending, stop;
  stopSignals(&stop);
  if (sigpending(&pending) != 0) return 0;
  for (int sig = 1; sig < 65; sig++)
    if (sigismember(&stop, sig) == 1 && sigismember(&pending, sig) == 1) {
      sigset_t one;
      sigemptyset(&one);
      sigaddset(&one, sig);
      struct timespec zero = {0, 0};
      sigtimedwait(&one, NULL, &zero);
      mgError_set(err, MG_EXIT_RUNTIME, "interrupted by signal %d", sig);
      return 1;
    }
  return 0;
}

/* ------------------------------------------------------------ the child */

static void planText(const mgPlan *plan, char *buf, size_t size) {
  size_t at = 0;
  buf[0] = '\0';
  for (int i = 0; i < plan->n && at + 64 < size; i++)
    at += (size_t)snprintf(buf + at, size - at, "%s%s %.17g", i ? "; " : "",
                           plan->cmd[i].type == MG_CMD_TURN ? "turn" : "advance",
                           plan->cmd[i].value);
}

static void dieOf(int sig) {
  signal(sig, SIG_DFL); /* past any sanitizer handler: a plain signal death */
  raise(sig);
  _exit(MG_CHILD_EXIT_SIM);
}

/* runs in the forked child; never returns */
static void childMain(const mgPool *pool, const mgPlan *plan, const char *log_path, Fault fault) {
  switch (fault) {
    case F_CRASH: dieOf(SIGSEGV); break;
    case F_ABORT: dieOf(SIGABRT); break;
    case F_KILL: raise(SIGKILL); break;
    case F_HANG: for (;;) pause();
    case F_EXIT: _exit(MG_CHILD_EXIT_SIM);
    case F_GARBAGE: {
      FILE *fp = fopen(log_path, "w");
      if (fp) {
        fputs("this is not a state log\n", fp);
        fclose(fp);
      }
      _exit(0);
    }
    default: break;
  }
  mgError err = {0};
  mgSimResult res;
  memset(&res, 0, sizeof res);
  if (mgSim_run(pool->world, plan, &pool->def.sim, NULL, &res, &err) != 0) {
    fprintf(stderr, "microga: simulation failed: %s\n", err.msg);
    _exit(MG_CHILD_EXIT_SIM);
  }
  if (fault == F_NAN) res.final_pos[0] = NAN;
  if (!mgFitness_resultFinite(&res)) _exit(MG_CHILD_EXIT_NAN);
  FILE *fp = fopen(log_path, "w");
  if (!fp) _exit(MG_CHILD_EXIT_SIM);
  static mgLogHeader h; /* large (12 kB); static is safe in a single-threaded child */
  memset(&h, 0, sizeof h);
  h.version = MG_STATELOG_VERSION;
  snprintf(h.world, sizeof h.world, "%s", pool->world->path);
  planText(plan, h.plan, sizeof h.plan);
  h.step_s = pool->def.sim.step_s > 0 ? pool->def.sim.step_s : pool->world->physics.step_s;
  h.record_period = pool->def.sim.record_period;
  mgStatelogWriter w;
  memset(&w, 0, sizeof w);
  if (mgStatelog_begin(&w, fp, &h, &err) != 0 || mgStatelog_end(&w, &res, &err) != 0 ||
      fclose(fp) != 0)
    _exit(MG_CHILD_EXIT_SIM);
  if (fault == F_TRUNCATE) {
    struct stat st;
    if (stat(log_path, &st) == 0 && truncate(log_path, st.st_size / 2) != 0)
      _exit(MG_CHILD_EXIT_SIM);
  }
  _exit(0);
}

/* ----------------------------------------------------------- the parent */

/* classifies a reaped child and fills its evaluation */
static void finish(mgPool *pool, Child *c, int status, int timed_out, mgEvaluation *out) {
  mgEvalFailure kind = MG_EVAL_OK;
  mgSimResult res;
  if (timed_out) {
    kind = MG_EVAL_TIMEOUT;
  } else if (WIFSIGNALED(status)) {
    kind = MG_EVAL_CRASH;
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    kind = WIFEXITED(status) && WEXITSTATUS(status) == MG_CHILD_EXIT_NAN ? MG_EVAL_NAN
                                                                         : MG_EVAL_EXIT;
  } else {
    mgError err = {0};
    if (mgStatelog_readResult(c->log, &res, &err) != 0)
      kind = MG_EVAL_LOG;
    else if (!mgFitness_resultFinite(&res))
      kind = MG_EVAL_NAN;
  }
  unlink(c->log);
  if (kind == MG_EVAL_OK) {
    mgFitness_score(pool->fit, &res, out);
  } else {
    mgFitness_failed(kind, out);
    pool->stats.failed[kind]++;
    pool->stats.failed_total++;
  }
}

static int launch(mgPool *pool, const mgPlan *plan, int index, Child *c, mgError *err) {
  int p[2];
  if (pipe(p) != 0) return mgError_set(err, MG_EXIT_RUNTIME, "pipe: %s", strerror(errno));
  long sim = pool->stats.simulations + 1;
  snprintf(c->log, sizeof c->log, "%s/sim-%ld.log", pool->scratch, sim);
  Fault fault = pool->nfaults ? faultFor(pool, sim) : F_NONE;
  fflush(NULL); /* nothing buffered may be written twice */
  pid_t pid = fork();
  if (pid < 0) {
    int e = errno;
    close(p[0]);
    close(p[1]);
    return mgError_set(err, MG_EXIT_RUNTIME, "fork: %s", strerror(e));
  }
  if (pid == 0) {
    sigset_t stop;
    stopSignals(&stop); /* a child dies of ^C like any program */
    sigprocmask(SIG_UNBLOCK, &stop, NULL);
    close(p[0]);
    childMain(pool, plan, c->log, fault);
  }
  close(p[1]);
  pool->stats.simulations = sim;
  /* a fault's own limit applies to faulted children only, so a slow
   * (sanitizer, loaded machine) healthy child is never mistaken for a hang */
  double limit = fault != F_NONE && pool->fault_limit_s > 0 ? pool->fault_limit_s
                 : pool->def.time_limit_s > 0             ? pool->def.time_limit_s
                                                          : mgPool_timeLimit(plan);
  c->pid = pid;
  c->fd = p[0];
  c->index = index;
  c->sim = sim;
  c->deadline = nowSeconds() + limit;
  return 0;
}

static void reap(Child *c, int *status) {
  while (waitpid(c->pid, status, 0) < 0 && errno == EINTR) {
  }
  close(c->fd);
  c->pid = 0;
}

static int evaluateBlocked(mgPool *pool, const mgPlan *plans, int n, mgEvaluation *out,
                           mgError *err);

int mgPool_evaluate(mgPool *pool, const mgPlan *plans, int n, mgEvaluation *out, mgError *err) {
  /* SIGINT / SIGTERM / SIGHUP stay pending while children run, so the
   * batch can kill and reap them and remove their logs; the signal is then
   * consumed and reported as an error and the caller cleans up the rest */
  sigset_t stop, old;
  stopSignals(&stop);
  sigprocmask(SIG_BLOCK, &stop, &old);
  int rc = evaluateBlocked(pool, plans, n, out, err);
  sigprocmask(SIG_SETMASK, &old, NULL);
  return rc;
}

static int evaluateBlocked(mgPool *pool, const mgPlan *plans, int n, mgEvaluation *out,
                           mgError *err) {
  Child running[MG_POOL_JOBS_MAX];
  struct pollfd fds[MG_POOL_JOBS_MAX];
  int nrun = 0, next = 0, rc = 0;
  while (next < n || nrun > 0) {
    if (rc == 0 && interrupted(err)) rc = -1;
    while (rc == 0 && next < n && nrun < pool->def.jobs) {
      if (launch(pool, &plans[next], next, &running[nrun], err) != 0) {
        rc = -1;
        break;
      }
      next++;
      nrun++;
    }
    if (rc != 0) {
      /* the pool cannot go on: stop every child, leave nothing behind */
      for (int i = 0; i < nrun; i++) {
        int status;
        kill(running[i].pid, SIGKILL);
        reap(&running[i], &status);
        unlink(running[i].log);
      }
      return -1;
    }
    double now = nowSeconds(), soonest = running[0].deadline;
    for (int i = 0; i < nrun; i++) {
      fds[i].fd = running[i].fd;
      fds[i].events = POLLIN;
      fds[i].revents = 0;
      if (running[i].deadline < soonest) soonest = running[i].deadline;
    }
    double wait_ms = (soonest - now) * 1000.0;
    /* wake at least every MG_POLL_MAX_MS to notice a pending stop signal */
    int timeout_ms = wait_ms <= 0               ? 0
                     : wait_ms > MG_POLL_MAX_MS ? MG_POLL_MAX_MS
                                                : (int)ceil(wait_ms);
    int ready = poll(fds, (nfds_t)nrun, timeout_ms);
    if (ready < 0 && errno != EINTR) {
      rc = mgError_set(err, MG_EXIT_RUNTIME, "poll: %s", strerror(errno));
      next = n; /* launch nothing more; fall into the clean-up above */
      continue;
    }
    now = nowSeconds();
    for (int i = nrun - 1; i >= 0; i--) {
      Child *c = &running[i];
      int status = 0, timed_out = 0;
      if (ready > 0 && (fds[i].revents & (POLLIN | POLLHUP | POLLERR))) {
        char byte;
        if (read(c->fd, &byte, 1) > 0) continue; /* the child never writes; ignore */
        reap(c, &status);
      } else if (now >= c->deadline) {
        kill(c->pid, SIGKILL);
        reap(c, &status);
        timed_out = 1;
      } else {
        continue;
      }
      finish(pool, c, status, timed_out, &out[c->index]);
      /* keep the running set dense; the order inside it does not matter */
      running[i] = running[nrun - 1];
      fds[i] = fds[nrun - 1];
      nrun--;
    }
  }
  return rc;
}
