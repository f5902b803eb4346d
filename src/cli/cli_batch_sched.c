/* `microga batch`'s runs on this process (cli_batch.h): whether a run is
 * kept, resumed or started afresh, starting one as a child process, and
 * the scheduler that keeps --jobs of them going, which the serial batch
 * (mgBatch_runSerial) and every MPI rank (cli_batch_mpi.c) drive with
 * their own source of runs; and the end of a batch, which both share.
 *
 * Signals: SIGINT, SIGTERM and SIGHUP (stop.h) are blocked and waited for;
 * each is forwarded once to every running child (each in its own process
 * group, so a terminal's ^C reaches them only through the batch), which
 * checkpoints and exits; the batch then exits 128 + signal without writing
 * its files. A child gets SIGTERM when the batch process dies
 * (PR_SET_PDEATHSIG). */
#define _GNU_SOURCE /* prctl's PR_SET_PDEATHSIG */
#include <errno.h>
#include <fcntl.h>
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

#include "build_id.h"
#include "cli.h"
#include "cli_batch.h"
#include "microga/algorithms.h"
#include "microga/checkpoint.h"
#include "microga/stop.h"

#define MG_BATCH_POLL_NS 20000000L   /* 20 ms between looks at the children */
#define MG_BATCH_ERR_TAIL_BYTES 2000 /* of a failed run's stderr, printed */

/* s on one line of batch.run: bytes outside printable ASCII, and the
 * backslash, as \xNN */
void mgBatch_lineText(FILE *fp, const char *s) {
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c < 0x20 || c > 0x7e || c == '\\') fprintf(fp, "\\x%02x", c);
    else fputc(c, fp);
  }
}

/* 1 when the run options passed to every run include word */
static int passes(const mgBatchOptions *o, const char *word) {
  for (int k = 0; k < o->npass; k++)
    if (strcmp(o->pass_buf[k], word) == 0) return 1;
  return 0;
}

/* run i's batch.run text (malloc'd, NULL when out of memory): the build,
 * the world's files and their hashes, the seed, the algorithm, the
 * defaults the run will resolve, and the options passed */
static char *settingsText(const mgBatch *b, int i) {
  const mgBatchRun *r = &b->runs[i];
  const mgBatchWorld *w = &b->opt.worlds[r->world];
  const char *alg = b->opt.algorithms[r->algorithm];
  char *text = NULL;
  size_t len;
  FILE *fp = open_memstream(&text, &len);
  if (!fp) return NULL;
  fprintf(fp, "# microga batch: the run's definition; a finished run is kept while it matches\n"
              "version %s\nbuild %s\nworld ", MICROGA_VERSION, MICROGA_BUILD_ID);
  mgBatch_lineText(fp, w->arg);
  fprintf(fp, "\n%sseed %llu\nalgorithm %s\n", w->files, (unsigned long long)r->seed, alg);
  if (!passes(&b->opt, "--robust"))
    fprintf(fp, "robust %ld (default)\n", mgRun_defaultRobust(mgAlgorithms_find(alg)));
  fputs("options", fp);
  for (int k = 0; k < b->opt.npass; k++) fprintf(fp, " %s", b->opt.pass_buf[k]);
  fputc('\n', fp);
  if (fclose(fp) != 0) {
    free(text);
    return NULL;
  }
  return text;
}

static int fileExists(const char *dir, const char *name) {
  char path[4400];
  struct stat st;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return stat(path, &st) == 0;
}

mgBatchAction mgBatch_decide(const mgBatch *b, int i) {
  const mgBatchRun *r = &b->runs[i];
  char path[4400], *have = NULL, *want = settingsText(b, i);
  size_t len;
  snprintf(path, sizeof path, "%s/%s", r->dir, MG_BATCH_SETTINGS_NAME);
  mgError err = {0};
  if (!want || mgFile_read(path, strlen(want) + 1, &have, &len, &err) != 0) {
    free(want);
    return MG_BATCH_FRESH;
  }
  int same = strcmp(have, want) == 0;
  free(have);
  free(want);
  if (!same) return MG_BATCH_FRESH;
  if (fileExists(r->dir, MG_CHECKPOINT_NAME)) return MG_BATCH_RESUME;
  /* a summary without a checkpoint, not interrupted: the run finished */
  return mgBatch_summaryFinished(r->dir) ? MG_BATCH_KEEP : MG_BATCH_FRESH;
}

static void removeIn(const char *dir, const char *name) {
  char path[4400];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  unlink(path);
}

mgRunOptions mgBatch_runOptions(const mgBatch *b, const mgBatchRun *r) {
  mgRunOptions ro = b->opt.run;
  ro.world = b->opt.worlds[r->world].arg;
  ro.has_seed = 1;
  ro.seed = r->seed;
  ro.algorithm = mgAlgorithms_find(b->opt.algorithms[r->algorithm]);
  if (ro.robust < 0) ro.robust = mgRun_defaultRobust(ro.algorithm);
  ro.out = r->dir;
  ro.jobs = 1;
  ro.quiet = 1;
  return ro;
}

/* "microga: MESSAGE" on stderr, the terminal when a run's batch.err could
 * not be made: a message names the run's directory, and with it the world,
 * so its bytes go out escaped (mgBatch_lineText) */
static void printMessage(const mgError *err) {
  fputs("microga: ", stderr);
  mgBatch_lineText(stderr, err->msg[0] ? err->msg : "unknown error");
  fputc('\n', stderr);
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
    char path[4400], *text = settingsText(b, i);
    if (!text) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
    snprintf(path, sizeof path, "%s/%s", r->dir, MG_BATCH_SETTINGS_NAME);
    int rc = mgFile_writeAtomic(path, text, strlen(text), err);
    free(text);
    if (rc != 0) return -1;
  }
  mgRunOptions ro;
  if (action == MG_BATCH_RESUME) {
    mgRun_defaultOptions(&ro);
    ro.resume = r->dir;
    ro.jobs = 1;
    ro.quiet = 1;
  } else {
    ro = mgBatch_runOptions(b, r);
  }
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
    /* the run, as `microga --world ... --jobs 1 --quiet` or `--resume DIR` would run it */
    mgError rerr = {0};
    int status = mgRun_main(&ro, mgClock_seconds(), NULL, &rerr);
    if (status != 0 && rerr.msg[0]) printMessage(&rerr);
    fflush(NULL);
    _exit(status);
  }
  setpgid(pid, pid); /* also here, so a kill of the group cannot race the child's own call */
  return pid;
}

int mgBatch_childStatus(int wstatus) {
  if (WIFEXITED(wstatus)) return WEXITSTATUS(wstatus);
  if (WIFSIGNALED(wstatus)) return 128 + WTERMSIG(wstatus);
  return MG_EXIT_RUNTIME;
}

/* n bytes of a run's stderr for the terminal: its lines as they are, other
 * control bytes and everything outside ASCII as \xNN, so no escape sequence
 * from a world's name or file reaches the terminal */
static void terminalBytes(FILE *fp, const char *s, size_t n) {
  for (size_t k = 0; k < n; k++) {
    unsigned char c = (unsigned char)s[k];
    if (c == '\n' || c == '\t' || (c >= 0x20 && c < 0x7f)) fputc(c, fp);
    else fprintf(fp, "\\x%02x", c);
  }
}

void mgBatch_reportFailure(const mgBatch *b, int i, int status, const char *who) {
  const mgBatchRun *r = &b->runs[i];
  fprintf(stderr, "microga: batch: %s%srun %s/", who ? who : "", who ? ": " : "",
          b->opt.algorithms[r->algorithm]);
  mgBatch_lineText(stderr, b->opt.worlds[r->world].name);
  fprintf(stderr, "-%llu failed (exit %d); its stderr, ", (unsigned long long)r->seed, status);
  mgBatch_lineText(stderr, r->dir);
  fprintf(stderr, "/%s:\n", MG_BATCH_ERR_NAME);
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
  while ((got = fread(buf, 1, sizeof buf, fp)) > 0) terminalBytes(stderr, buf, got);
  fclose(fp);
}

void mgBatch_progress(const mgBatch *b, int run, int finished, int total, double wall_s) {
  if (b->opt.quiet) return;
  const mgBatchRun *r = &b->runs[run];
  double elapsed = mgClock_seconds() - b->start_s;
  double eta = finished > 0 ? elapsed / finished * (total - finished) : 0.0;
  double dist = NAN;
  int reached = 0;
  mgBatch_readBest(b, run, &dist, &reached);
  fprintf(stderr, "batch: %d/%d %s ", finished, total, b->opt.algorithms[r->algorithm]);
  mgBatch_lineText(stderr, b->opt.worlds[r->world].name);
  fprintf(stderr, " seed %llu: %.4f m%s, %.1f s; ETA %.0f s\n", (unsigned long long)r->seed, dist,
          reached ? ", goal reached" : "", wall_s, eta);
}

/* OUT created and locked before anything in it is touched: a second batch
 * into the same OUT stops here, with the first's runs and batch.err intact */
int mgBatch_lockOut(const mgBatch *b) {
  mgError err = {0};
  if (mgRundir_create(b->opt.out, &err) != 0 || mgRundir_lock(b->opt.out, &err) != 0)
    return mgCli_fail(&err);
  return 0;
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

/* ^Z (SIGTSTP, held by the batch): the runs are in process groups of their
 * own, which the terminal's signal does not reach, so each run's group is
 * stopped, then the batch; when it is continued (fg, bg, SIGCONT) so are
 * the runs */
static void suspend(const Slot *slots, int jobs) {
  for (int s = 0; s < jobs; s++)
    if (slots[s].pid) kill(-slots[s].pid, SIGSTOP);
  raise(SIGSTOP);
  for (int s = 0; s < jobs; s++)
    if (slots[s].pid) kill(-slots[s].pid, SIGCONT);
}

int mgBatch_schedule(const mgBatch *b, const mgBatchSource *src, int *signal_out) {
  int jobs = b->opt.jobs, running = 0, exhausted = 0, failure = 0, stop = 0;
  Slot *slots = calloc((size_t)jobs, sizeof *slots);
  if (!slots) {
    fprintf(stderr, "microga: batch: out of memory\n");
    return MG_EXIT_RUNTIME;
  }
  sigset_t wait_for;
  mgStop_signals(&wait_for);
  sigaddset(&wait_for, SIGCHLD);
  sigaddset(&wait_for, SIGTSTP);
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
        printMessage(&err);
        failure = err.status ? err.status : MG_EXIT_RUNTIME;
        src->done(src->ctx, run, failure, 0, 0.0);
        no_more = 1;
        break;
      }
      slots[s] = (Slot){pid, run, mgClock_seconds()};
      running++;
    }
    if (running == 0 && no_more) break;
    struct timespec tick = {0, MG_BATCH_POLL_NS};
    int sig = sigtimedwait(&wait_for, NULL, &tick);
    if (sig == SIGTSTP) suspend(slots, jobs);
    if (sig > 0 && sig != SIGCHLD && sig != SIGTSTP && !stop) {
      stop = sig;
      for (int s = 0; s < jobs; s++)
        if (slots[s].pid) kill(slots[s].pid, sig);
    }
    for (int s = 0; s < jobs; s++) {
      int ws;
      if (!slots[s].pid || waitpid(slots[s].pid, &ws, WNOHANG) != slots[s].pid) continue;
      int status = mgBatch_childStatus(ws);
      double wall_s = mgClock_seconds() - slots[s].start_s;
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

int mgBatch_finish(const mgBatch *b, int stop, int failure) {
  if (stop) {
    fprintf(stderr, "microga: batch: interrupted by %s; rerun the same command to finish the "
                    "batch\n", mgStop_name(stop));
    return 128 + stop;
  }
  if (failure) {
    fprintf(stderr, "microga: batch: stopped after a failed run; batch.csv not written\n");
    return failure;
  }
  return mgBatch_report(b);
}

int mgBatch_runSerial(const mgBatch *b, const int *todo, int ntodo) {
  if (!b->opt.quiet && ntodo < b->nruns)
    fprintf(stderr, "batch: %d of %d runs kept (finished, same settings and world)\n",
            b->nruns - ntodo, b->nruns);
  Serial s = {b, todo, ntodo, 0, 0};
  mgBatchSource src = {&s, serialNext, serialDone, NULL, NULL};
  int stop = 0;
  int failure = mgBatch_schedule(b, &src, &stop);
  return mgBatch_finish(b, stop, failure);
}
