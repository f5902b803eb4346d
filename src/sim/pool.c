/* Forked evaluation pool (see include/microga/pool.h).
 *
 * The pool forks up to `jobs` workers when a batch first needs them, feeds
 * them one plan at a time over a socket pair, and keeps them, idle, for the
 * next batch:
 *
 * Parent                                   worker (one per job, for the run)
 *   socketpair(s); fork() ─────────────>     loop: read Request + commands
 *   send Request {sim, fault, n} + cmds        mgSim_run (no per-step records)
 *   poll(s) until a reply byte, EOF            write <scratch>/sim-<n>.log
 *     or the simulation's deadline             send 1 reply byte
 *   mgStatelog_readResult, unlink the log    EOF on s: _exit(0)
 *   next plan to the same worker, ... next batch to the same workers
 *   mgPool_free: kill, waitpid               (a fault or crash: it dies)
 *
 * A worker that lives for the whole run instead of a child per simulation
 * or per batch keeps its faulted-in heap and ODE's resolved symbols, and
 * the parent pays no fork, exit or copy-on-write faults of its own pages
 * (the prefix cache's above all) per batch; what forking per batch cost
 * is measured in docs/benchmarks.md. The simulation itself is the same
 * call in a fresh ODE world, so results are bit-identical either way. A worker that dies, hangs past a simulation's
 * deadline (then it is killed with SIGKILL) or leaves a broken log costs
 * that simulation only: it is reaped and a new worker takes the next plan.
 * When the batch is done, its failed plans run once more, in input order;
 * only a failure that repeats is the result. A worker that cannot write
 * its log (the scratch directory full, a file size limit) is not a failed
 * plan: every other would fail the same way, so the batch stops with an
 * error that says why; so is a batch of mgPoolDef.all_failed_min plans or
 * more that all fail the same way, retries included. Simulations are numbered 1,
 * 2, ... in launch order over the pool's whole life: a batch's plans in
 * input order, then its retries in input order.
 *
 * Prefix reuse (mgPoolDef.prefix_cache_bytes > 0): the parent owns the
 * prefix cache. A request carries the snapshot of the plan's longest cached
 * prefix, and the reply byte is followed by the snapshots of the boundaries
 * the worker simulated, which the parent stores (src/sim/prefix_wire.h). The
 * parent looks up at dispatch rather than the worker in its forked copy,
 * because the parent's cache already holds the earlier results of the same
 * batch. Which prefixes are cached, and so the step counters, depend on
 * the order in which results arrive; the results do not.
 *
 * Test-only fault injection: mgPoolDef.faults (the CLI passes the
 * environment variable MICROGA_TEST_FAULT) is a comma-separated list of
 * KIND:N, making the worker running simulation N misbehave:
 *   crash     die of SIGSEGV            abort     die of SIGABRT (abort())
 *   kill      die of SIGKILL            hang      sleep forever (time limit)
 *   exit      _exit(1) with no log      garbage   write a log that is not a log
 *   truncate  write the log, cut it in half
 *   nan       report a NaN final pose
 * and limit:S sets the time limit of the faulted simulations to S seconds
 * (so a hang test is quick; healthy simulations keep the normal limit). When faults is NULL none of this costs anything.
 *
 * Interrupts: SIGINT, SIGTERM and SIGHUP are blocked while a batch runs,
 * in the workers too (a terminal's ^C reaches the whole process group);
 * the loop checks for them at least every 50 ms and once more after the
 * last reply, kills and reaps every
 * worker, removes their logs and fails as mgStop_fail does ("interrupted
 * by SIGINT", status 128 + signal), so the caller can remove the scratch
 * directory and exit. A signal that arrives
 * between batches acts as usual (the scratch directory is then empty, and
 * the idle workers die with the parent, below),
 * unless the caller keeps the signals blocked for its whole run, as the
 * optimiser does: then the next batch notices it (mgPool_stopSignal says
 * which). Workers are also bound to the parent's life (PR_SET_PDEATHSIG):
 * a parent killed outright (SIGKILL) takes its workers with it; only its
 * scratch directory can then remain. */
#include "microga/pool.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "microga/prefix.h"
#include "microga/stop.h"
#include "prefix_wire.h"

#define MG_POOL_FAULTS_MAX 64
#define MG_CHILD_EXIT_SIM 1 /* a worker's exit status for a broken request or socket */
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

/* one forked worker of a batch (the parent's view) */
typedef struct Worker {
  pid_t pid;       /* 0: not running */
  int fd;          /* the parent's end of the worker's socket */
  int busy;        /* a simulation is under way */
  int index;       /* its input index */
  long sim;        /* its simulation number */
  double deadline; /* monotonic seconds */
  char log[4200];  /* its log path */
} Worker;

struct mgPool {
  const mgWorld *world;
  const mgFitnessDef *fit;
  mgPoolDef def;
  char scratch[4096];
  mgPoolStats stats;
  int nfaults;
  FaultAt faults[MG_POOL_FAULTS_MAX];
  double fault_limit_s; /* > 0: limit:S from the fault spec (faulted simulations only) */
  int stop_signal;      /* the stop signal a batch ended on; 0 = none */
  int write_failed;     /* a worker could not write its log: the batch stops */
  mgPrefixCache *prefix; /* NULL: reuse off */
  Worker *workers;       /* def.jobs slots, kept across batches; pid 0 = none */
};

mgPoolDef mgPool_defaultDef(void) {
  mgPoolDef d;
  memset(&d, 0, sizeof d);
  d.jobs = 0;
  d.sim = mgSim_defaultDef();
  d.sim.stop_at_contact = 1;
  d.time_limit_s = 0.0;
  d.scratch_parent = NULL;
  d.faults = NULL;
  const char *reuse = getenv("MICROGA_PREFIX_REUSE");
  d.prefix_cache_bytes = reuse && strcmp(reuse, "0") == 0 ? 0 : MG_PREFIX_DEFAULT_BYTES;
  d.all_failed_min = MG_POOL_ALL_FAILED_MIN;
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
  pool->workers = calloc((size_t)pool->def.jobs, sizeof *pool->workers);
  if (!pool->workers) {
    mgPool_free(pool);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (pool)");
  }
  if (def->prefix_cache_bytes > 0 && mgPrefix_create(def->prefix_cache_bytes, &pool->prefix, err) != 0) {
    mgPool_free(pool);
    return -1;
  }
  *out = pool;
  return 0;
}

static void reap(Worker *w, int kill_it, int *status);

void mgPool_free(mgPool *pool) {
  if (!pool) return;
  /* every worker is idle between batches. It is killed, not just sent
   * EOF: a process forked since (another pool's worker) holds a copy of
   * the parent's end of its socket, so EOF might never come */
  for (int i = 0; pool->workers && i < pool->def.jobs; i++) {
    int status;
    if (pool->workers[i].pid > 0) reap(&pool->workers[i], 1, &status);
  }
  free(pool->workers);
  removeScratch(pool->scratch);
  mgPrefix_free(pool->prefix);
  free(pool);
}

const mgPoolStats *mgPool_stats(const mgPool *pool) { return &pool->stats; }
int mgPool_jobs(const mgPool *pool) { return pool->def.jobs; }
const char *mgPool_scratchDir(const mgPool *pool) { return pool->scratch; }
const mgPrefixCache *mgPool_prefixCache(const mgPool *pool) { return pool->prefix; }
int mgPool_stopSignal(const mgPool *pool) { return pool->stop_signal; }
void mgPool_restoreStats(mgPool *pool, const mgPoolStats *stats) {
  long forked = pool->stats.workers_forked; /* this process's, not the checkpoint's */
  pool->stats = *stats;
  pool->stats.workers_forked = forked;
}

/* the stop signal pending (blocked), or 0; it is then taken and named in err */
static int interrupted(mgError *err) {
  int sig = mgStop_take();
  if (sig != 0) mgStop_fail(err, sig);
  return sig;
}

/* ------------------------------------------------------------ the worker */

/* what the parent sends a worker for one simulation; cmd[0..n-1] follow */
typedef struct Request {
  long sim;  /* simulation number (names the log) */
  int fault; /* Fault for this simulation (test-only) */
  int n;     /* commands that follow */
  int resume_size; /* bytes of the snapshot that follows the commands (0: none) */
} Request;

/* a worker's one-byte reply: the log is written (or why not) */
#define MG_REPLY_OK 'o'
#define MG_REPLY_SIM 's' /* mgSim_run or the log write failed */
#define MG_REPLY_NAN 'n' /* the simulation produced a non-finite pose */
#define MG_REPLY_WRITE 'w' /* the log could not be written (scratch full or gone) */

static void dieOf(int sig) {
  signal(sig, SIG_DFL); /* past any sanitizer handler: a plain signal death */
  raise(sig);
  _exit(MG_CHILD_EXIT_SIM);
}

static void logPath(const mgPool *pool, long sim, char *buf, size_t size) {
  snprintf(buf, size, "%s/sim-%ld.log", pool->scratch, sim);
}

/* one simulation in the worker: writes its log, returns the reply byte
 * (or does not return, for the faults that kill the worker) */
static char workerSimulate(const mgPool *pool, const mgPlan *plan, const char *log_path,
                           Fault fault, mgSimPrefix *px) {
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
      return MG_REPLY_OK;
    }
    default: break;
  }
  mgError err = {0};
  mgSimResult res;
  memset(&res, 0, sizeof res);
  if (mgSim_runPrefix(pool->world, plan, &pool->def.sim, px, &res, &err) != 0) {
    fprintf(stderr, "microga: simulation failed: %s\n", err.msg);
    return MG_REPLY_SIM;
  }
  if (fault == F_NAN) res.final_pos[0] = NAN;
  if (!mgFitness_resultFinite(&res)) return MG_REPLY_NAN;
  FILE *fp = fopen(log_path, "w");
  if (!fp) return MG_REPLY_WRITE;
  static mgLogHeader h; /* large (12 kB); static is safe in a single-threaded worker */
  mgSim_logHeader(pool->world, plan, &pool->def.sim, &h);
  mgStatelogWriter w;
  memset(&w, 0, sizeof w);
  int bad = mgStatelog_begin(&w, fp, &h, &err) != 0 || mgStatelog_end(&w, &res, &err) != 0;
  if (fclose(fp) != 0 || bad) return MG_REPLY_WRITE;
  if (fault == F_TRUNCATE) {
    struct stat st;
    if (stat(log_path, &st) == 0 && truncate(log_path, st.st_size / 2) != 0) return MG_REPLY_SIM;
  }
  return MG_REPLY_OK;
}

/* runs in the forked worker: simulates requests until the parent closes
 * the socket; never returns */
static void workerMain(const mgPool *pool, int fd) {
  static mgPlan plan; /* 8 kB */
  static unsigned char resume[MG_SNAPSHOT_WIRE_MAX];
  mgPrefixRecorder rec;
  memset(&rec, 0, sizeof rec);
  for (;;) {
    Request rq;
    if (mgWire_readAll(fd, &rq, sizeof rq) != 0) _exit(0); /* the batch is over */
    if (rq.n < 0 || rq.n > MG_PLAN_MAX ||
        mgWire_readAll(fd, plan.cmd, sizeof plan.cmd[0] * (size_t)rq.n) != 0 || rq.resume_size < 0 ||
        rq.resume_size > (int)sizeof resume || mgWire_readAll(fd, resume, (size_t)rq.resume_size) != 0)
      _exit(MG_CHILD_EXIT_SIM);
    plan.n = rq.n;
    char log_path[4200];
    logPath(pool, rq.sim, log_path, sizeof log_path);
    /* the last boundary is the whole plan: only a duplicate could use it */
    rec.nsnaps = 0;
    rec.len = 0;
    rec.max_ncmds = plan.n - 1;
    mgSimPrefix px = {rq.resume_size ? resume : NULL, (size_t)rq.resume_size,
                      pool->prefix ? mgPrefixRecorder_save : NULL, &rec, 0, 0, 0};
    char reply = workerSimulate(pool, &plan, log_path, (Fault)rq.fault, &px);
    if (mgPrefixWire_sendReply(fd, reply, &px, &rec) != 0) _exit(MG_CHILD_EXIT_SIM);
  }
}

/* ----------------------------------------------------------- the parent */

/* scores the log of a finished simulation (kind MG_EVAL_OK) or records the
 * failure (counted by the caller, after its retry), and removes the log */
static void finish(mgPool *pool, const char *log, mgEvalFailure kind, mgEvaluation *out) {
  mgSimResult res;
  if (kind == MG_EVAL_OK) {
    mgError err = {0};
    if (mgStatelog_readResult(log, &res, &err) != 0)
      kind = MG_EVAL_LOG;
    else if (!mgFitness_resultFinite(&res))
      kind = MG_EVAL_NAN;
  }
  unlink(log);
  if (kind == MG_EVAL_OK)
    mgFitness_score(pool->fit, &res, out);
  else
    mgFitness_failed(kind, out);
}

/* why a worker that died during a simulation gave no reply */
static mgEvalFailure deathKind(int status) {
  if (WIFSIGNALED(status)) return MG_EVAL_CRASH;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return MG_EVAL_EXIT;
  return MG_EVAL_LOG; /* exited cleanly without a result */
}

/* forks the worker of slot */
static int spawn(mgPool *pool, int slot, mgError *err) {
  Worker *workers = pool->workers;
  int sv[2];
  /* close-on-exec: a program the caller runs (popen) must not hold a
   * worker's socket for the pool's life */
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    return mgError_set(err, MG_EXIT_RUNTIME, "socketpair: %s", strerror(errno));
  fflush(NULL); /* nothing buffered may be written twice */
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) {
    int e = errno;
    close(sv[0]);
    close(sv[1]);
    return mgError_set(err, MG_EXIT_RUNTIME, "fork: %s", strerror(e));
  }
  if (pid == 0) {
    /* a worker dies with its parent, even of SIGKILL; the parent may have
     * died between fork and prctl, then the worker is already orphaned */
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(MG_CHILD_EXIT_SIM);
    /* a terminal's ^C reaches the whole process group: the worker keeps the
     * stop signals blocked (inherited from the batch) so that the parent,
     * not the signal, ends it, and the simulation is not mistaken for a crash */
    mgStop_block(NULL);
    close(sv[0]);
    /* the other workers' sockets: holding them would keep those workers
     * from seeing their socket close */
    for (int i = 0; i < pool->def.jobs; i++)
      if (i != slot && workers[i].pid > 0) close(workers[i].fd);
    workerMain(pool, sv[1]);
  }
  close(sv[1]);
  pool->stats.workers_forked++;
  workers[slot].pid = pid;
  workers[slot].fd = sv[0];
  workers[slot].busy = 0;
  return 0;
}

/* hands plan (input index) to an idle worker */
static int dispatch(mgPool *pool, Worker *w, const mgPlan *plan, int index) {
  long sim = pool->stats.simulations + 1;
  Fault fault = pool->nfaults ? faultFor(pool, sim) : F_NONE;
  Request rq;
  memset(&rq, 0, sizeof rq);
  rq.sim = sim;
  rq.fault = (int)fault;
  rq.n = plan->n;
  const void *resume = NULL;
  size_t resume_size = 0;
  if (pool->prefix && fault == F_NONE)
    mgPrefix_lookup(pool->prefix, plan, plan->n, &resume, &resume_size);
  rq.resume_size = (int)resume_size;
  /* copy field by field into zeroed memory: struct padding in the caller's
   * plan is indeterminate and must not go over the wire */
  mgCommand cmd[MG_PLAN_MAX];
  memset(cmd, 0, sizeof cmd[0] * (size_t)plan->n);
  for (int i = 0; i < plan->n; i++) {
    cmd[i].type = plan->cmd[i].type;
    cmd[i].value = plan->cmd[i].value;
  }
  if (mgWire_sendAll(w->fd, &rq, sizeof rq) != 0 ||
      mgWire_sendAll(w->fd, cmd, sizeof cmd[0] * (size_t)plan->n) != 0 ||
      (resume_size && mgWire_sendAll(w->fd, resume, resume_size) != 0))
    return -1;
  pool->stats.simulations = sim;
  /* a fault's own limit applies to faulted simulations only, so a slow
   * (sanitizer, loaded machine) healthy one is never mistaken for a hang */
  double limit = fault != F_NONE && pool->fault_limit_s > 0 ? pool->fault_limit_s
                 : pool->def.time_limit_s > 0             ? pool->def.time_limit_s
                                                          : mgPool_timeLimit(plan);
  w->busy = 1;
  w->index = index;
  w->sim = sim;
  w->deadline = mgClock_seconds() + limit;
  logPath(pool, sim, w->log, sizeof w->log);
  return 0;
}

static void reap(Worker *w, int kill_it, int *status) {
  if (kill_it) kill(w->pid, SIGKILL);
  close(w->fd);
  while (waitpid(w->pid, status, 0) < 0 && errno == EINTR) {
  }
  w->pid = 0;
  w->busy = 0;
}

/* one pass of a batch: the pool's first nworkers slots, the plans it runs */
typedef struct Pass {
  Worker *workers;
  int nworkers;
  const mgPlan *plans;
  const int *index; /* plans[index[0..n-1]] run in this pass */
  int n;
  mgEvaluation *out; /* by input index */
} Pass;

static int runPass(mgPool *pool, const Pass *ps, mgError *err);

/* kills and reaps every worker, removing the log of any busy one */
static void killWorkers(mgPool *pool) {
  for (int i = 0; i < pool->def.jobs; i++) {
    Worker *w = &pool->workers[i];
    if (w->pid <= 0) continue;
    int status;
    int was_busy = w->busy;
    reap(w, 1, &status);
    if (was_busy) unlink(w->log);
  }
}

int mgPool_evaluate(mgPool *pool, const mgPlan *plans, int n, mgEvaluation *out, mgError *err) {
  if (n <= 0) return 0;
  int *index = malloc(sizeof *index * (size_t)n);
  if (!index) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (pool)");
  for (int i = 0; i < n; i++) index[i] = i;
  /* SIGINT / SIGTERM / SIGHUP stay pending while workers run, so the
   * batch can kill and reap them and remove their logs; the signal is then
   * consumed and reported as an error and the caller cleans up the rest */
  sigset_t old;
  mgStop_block(&old);
  Pass ps = {pool->workers, pool->def.jobs < n ? pool->def.jobs : n, plans, index, n, out};
  int rc = runPass(pool, &ps, err);
  /* a failure may be the machine's (a timeout under load, a worker killed
   * from outside), not the plan's: each failed simulation runs once more,
   * after the batch, so simulation numbers stay in input order (a worker
   * that died of the failure is replaced); only a failure that repeats is
   * the result */
  int nretry = 0;
  for (int i = 0; rc == 0 && i < n; i++)
    if (out[i].failure != MG_EVAL_OK) index[nretry++] = i;
  if (rc == 0 && nretry > 0) {
    pool->stats.retried += nretry;
    ps.n = nretry;
    ps.nworkers = pool->def.jobs < nretry ? pool->def.jobs : nretry;
    rc = runPass(pool, &ps, err);
    for (int k = 0; rc == 0 && k < nretry; k++)
      if (out[index[k]].failure != MG_EVAL_OK) {
        pool->stats.failed[out[index[k]].failure]++;
        pool->stats.failed_total++;
      }
  }
  if (rc == 0 && pool->def.all_failed_min > 0 && n >= pool->def.all_failed_min) {
    int same = out[0].failure != MG_EVAL_OK;
    for (int i = 1; same && i < n; i++) same = out[i].failure == out[0].failure;
    if (same)
      rc = mgError_set(err, MG_EXIT_RUNTIME,
                       "all %d simulations of a batch failed (%s), each twice: no simulation can "
                       "run here", n, mgEvalFailure_name(out[0].failure));
    if (same) killWorkers(pool);
  }
  mgStop_restore(&old);
  free(index);
  return rc;
}

/* hands the idle worker of slot the plan of input index i, forking the
 * worker first when the slot is empty or its worker is gone */
static int feed(mgPool *pool, const Pass *ps, int slot, int i, mgError *err) {
  Worker *w = &ps->workers[slot];
  if (w->pid == 0 && spawn(pool, slot, err) != 0) return -1;
  if (dispatch(pool, w, &ps->plans[i], i) == 0) return 0;
  /* the idle worker is gone (killed from outside): replace it once */
  int status;
  reap(w, 1, &status);
  if (spawn(pool, slot, err) != 0) return -1;
  if (dispatch(pool, w, &ps->plans[i], i) != 0)
    return mgError_set(err, MG_EXIT_RUNTIME, "a new worker did not take its request");
  return 0;
}

/* takes the reply (or the death, or the overrun deadline) of each busy
 * worker polled in fds[0..nfds-1]; returns how many finished */
static int collect(mgPool *pool, const Pass *ps, const struct pollfd *fds, const int *slot_of,
                   int nfds, int ready) {
  double now = mgClock_seconds();
  int done = 0;
  for (int k = 0; k < nfds; k++) {
    Worker *w = &ps->workers[slot_of[k]];
    int status = 0;
    if (ready > 0 && (fds[k].revents & (POLLIN | POLLHUP | POLLERR))) {
      char reply;
      ssize_t got;
      do got = read(w->fd, &reply, 1);
      while (got < 0 && errno == EINTR);
      done++;
      if (got == 1) {
        /* the worker stays for the next request */
        w->busy = 0;
        int synced = mgPrefixWire_receive(w->fd, pool->prefix, &ps->plans[w->index],
                                          reply == MG_REPLY_OK, &pool->stats.simulated_steps,
                                          &pool->stats.reused_steps) == 0;
        if (reply == MG_REPLY_WRITE) pool->write_failed = 1;
        finish(pool, w->log, reply == MG_REPLY_OK    ? MG_EVAL_OK
                             : reply == MG_REPLY_NAN ? MG_EVAL_NAN
                                                     : MG_EVAL_EXIT,
               &ps->out[w->index]);
        if (!synced) reap(w, 1, &status); /* a broken trailer: a new worker goes on */
        continue;
      }
      /* end of stream: the worker died during the simulation */
      int index = w->index;
      reap(w, 0, &status);
      finish(pool, w->log, deathKind(status), &ps->out[index]);
    } else if (now >= w->deadline) {
      int index = w->index;
      reap(w, 1, &status);
      done++;
      finish(pool, w->log, MG_EVAL_TIMEOUT, &ps->out[index]);
    }
  }
  return done;
}

/* the error of a batch whose worker could not write its log: every later
 * simulation would fail the same way, so the batch stops and says why
 * (the worker's errno is its own: a probe write in the scratch directory
 * finds it again) */
static int scratchError(mgPool *pool, mgError *err) {
  pool->write_failed = 0;
  char probe[4200];
  snprintf(probe, sizeof probe, "%s/probe", pool->scratch);
  const char *why = "a simulation's log could not be written";
  FILE *fp = fopen(probe, "w");
  int e = fp ? 0 : errno;
  if (fp) {
    static const char block[4096];
    if (fwrite(block, 1, sizeof block, fp) != sizeof block || fflush(fp) != 0) e = errno;
    if (fclose(fp) != 0 && e == 0) e = errno;
  }
  unlink(probe);
  if (e != 0) why = strerror(e);
  return mgError_set(err, MG_EXIT_RUNTIME,
                     "%s: cannot write the simulations' logs: %s (TMPDIR sets where they go)",
                     pool->scratch, why);
}

/* runs the plans of one pass on the pool's workers; they stay for the next
 * batch, unless the pass fails: then every worker is killed and reaped */
static int runPass(mgPool *pool, const Pass *ps, mgError *err) {
  struct pollfd fds[MG_POOL_JOBS_MAX];
  int slot_of[MG_POOL_JOBS_MAX];
  int next = 0, busy = 0, rc = 0;
  while (rc == 0 && (next < ps->n || busy > 0)) {
    if ((pool->stop_signal = interrupted(err)) != 0) {
      rc = -1;
      break;
    }
    for (int i = 0; i < ps->nworkers && next < ps->n; i++) {
      if (ps->workers[i].busy) continue;
      if (feed(pool, ps, i, ps->index[next], err) != 0) {
        rc = -1;
        break;
      }
      next++;
      busy++;
    }
    if (rc != 0) break;
    int nfds = 0;
    double now = mgClock_seconds(), soonest = now + MG_POLL_MAX_MS / 1000.0;
    for (int i = 0; i < ps->nworkers; i++) {
      if (!ps->workers[i].busy) continue;
      fds[nfds].fd = ps->workers[i].fd;
      fds[nfds].events = POLLIN;
      fds[nfds].revents = 0;
      slot_of[nfds++] = i;
      if (ps->workers[i].deadline < soonest) soonest = ps->workers[i].deadline;
    }
    double wait_ms = (soonest - now) * 1000.0;
    /* wake at least every MG_POLL_MAX_MS to notice a pending stop signal */
    int timeout_ms = wait_ms <= 0 ? 0 : (int)ceil(wait_ms);
    int ready = poll(fds, (nfds_t)nfds, timeout_ms);
    if (ready < 0 && errno != EINTR) {
      rc = mgError_set(err, MG_EXIT_RUNTIME, "poll: %s", strerror(errno));
      break;
    }
    busy -= collect(pool, ps, fds, slot_of, nfds, ready);
    if (pool->write_failed) rc = scratchError(pool, err);
  }
  /* a signal that came after the last round's check (the last reply
   * ended the loop) would otherwise fire when the caller's mask returns,
   * before anything is cleaned up */
  if (rc == 0 && (pool->stop_signal = interrupted(err)) != 0) rc = -1;
  /* on an error (an interrupt, or the pool cannot go on) every worker is
   * killed and nothing is left behind; a later batch forks new ones */
  if (rc != 0) killWorkers(pool);
  return rc;
}
