/* `microga batch`: internals shared by cli_batch.c (options, the run list,
 * the entry point), cli_batch_sched.c (keep/resume decisions, the local
 * scheduler, the serial batch), cli_batch_report.c (batch.csv, batch.md,
 * --expect, convergence.png) and cli_batch_mpi.c (the MPI dispatcher, only
 * in a -DMICROGA_MPI=ON build). Calls run one way: cli_batch.c uses the
 * other three, cli_batch_mpi.c the scheduler and the report, the scheduler
 * the report.
 *
 * A batch is a list of runs (algorithm x world x seed) in canonical order:
 * algorithms as given, then worlds as given, then seeds as given. Every
 * rank builds the same list from the same arguments, so a run is named on
 * the wire by its index in it. */
#ifndef MICROGA_CLI_BATCH_H
#define MICROGA_CLI_BATCH_H

#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "microga/common.h"
#include "microga/run.h"

#define MG_BATCH_RUNS_MAX 1000000 /* runs in one batch */
#define MG_BATCH_PASS_MAX 16      /* run option words passed to every run */
#define MG_BATCH_CSV_MAX_BYTES (256L << 20) /* batch.csv, and an --expect file */
#define MG_BATCH_SETTINGS_NAME "batch.run" /* in each run directory: what a kept run must match */
#define MG_BATCH_ERR_NAME "batch.err"      /* in each run directory: the run's stderr */
#define MG_BATCH_HOST_NAME "batch.host"    /* in each run directory: the host that ran it */

typedef struct mgBatchWorld {
  const char *arg;       /* as given in --worlds (what each run gets as --world) */
  char name[256];        /* file name without directory and extension */
  char *files;           /* "file HASH PATH\n" for every file its load read (world.h's
                          * mgWorldFile: the world, includes, model.config); malloc'd */
} mgBatchWorld;

typedef struct mgBatchRun {
  int algorithm;         /* index into mgBatchOptions.algorithms */
  int world;             /* index into mgBatchOptions.worlds */
  uint64_t seed;
  char dir[4200];        /* OUT/<algorithm>/<world name>-<seed> */
  double cost;           /* relative length estimate: longest runs start first */
} mgBatchRun;

typedef struct mgBatchOptions {
  mgBatchWorld *worlds;
  int nworlds;
  uint64_t *seeds;
  int nseeds;
  const char *algorithms[2]; /* "microga" and/or "paper" */
  int nalgorithms;
  const char *out;
  int jobs;                  /* runs at once on this rank */
  const char *expect;        /* --expect FILE, or NULL */
  int has_reach;
  long reach_n, reach_m;     /* --expect-reach N/M */
  int quiet;
  long generations;          /* 0 = each algorithm's default budget */
  long cycle;
  mgRunOptions run;           /* the run options every run gets (robust -1: its algorithm's) */
  /* the run options given, canonical, as words: batch.run's definition */
  char pass_buf[MG_BATCH_PASS_MAX][64];
  int npass;
} mgBatchOptions;

typedef struct mgBatch {
  mgBatchOptions opt;
  mgBatchRun *runs;          /* canonical order */
  int nruns;
  char *expected;            /* --expect's text, read before any run (it may be
                              * OUT/batch.csv, which the batch replaces); malloc'd */
  double start_s;            /* monotonic clock at the start */
} mgBatch;

typedef enum mgBatchAction { MG_BATCH_KEEP, MG_BATCH_RESUME, MG_BATCH_FRESH } mgBatchAction;

/* ------------------------------------------------------ cli_batch.c */

int mgCli_batch(int argc, char **argv); /* microga batch ... (the entry point) */

/* ------------------------------------------------ cli_batch_sched.c */

/* what to do with run i: keep it, resume it from its checkpoint, or start it afresh */
mgBatchAction mgBatch_decide(const mgBatch *b, int i);
/* prepares run i's directory for its action and starts the child run;
 * the child calls the run module (run.h) and exits with its status; its
 * stderr goes to <dir>/batch.err. Returns the child's pid, -1 on error */
/* the options of run i: the batch's run options, its world, seed and
 * algorithm, each default resolved as the run resolves it */
mgRunOptions mgBatch_runOptions(const mgBatch *b, const mgBatchRun *r);
pid_t mgBatch_spawn(const mgBatch *b, int i, mgError *err);
/* s on one line of batch.run: bytes outside printable ASCII, and the
 * backslash, as \xNN */
void mgBatch_lineText(FILE *fp, const char *s);
/* the child's wait status as a batch status: 0, 128 + signal for a run
 * that was interrupted or killed, else its exit status */
int mgBatch_childStatus(int wstatus);
/* prints run i's failure and the end of its batch.err */
void mgBatch_reportFailure(const mgBatch *b, int i, int status, const char *who);

/* a source of runs for the scheduler: next() gives the next run index to
 * start (1), or says there is none left (0); done() is told about each
 * finished run; poll() is called between events (may be NULL) */
typedef struct mgBatchSource {
  void *ctx;
  int (*next)(void *ctx, int *run);
  /* interrupted: the run stopped because the batch forwarded a stop signal */
  void (*done)(void *ctx, int run, int status, int interrupted, double wall_s);
  void (*poll)(void *ctx);
  int (*stopping)(void *ctx); /* no new runs once true (may be NULL) */
} mgBatchSource;

/* runs up to b->opt.jobs children at once, from src, until src has no more
 * and every child has finished. Stop signals are forwarded to the children
 * and end the loop once they have exited; *signal_out is that signal or 0.
 * Returns 0, or the first failing run's status (no new runs after it) */
int mgBatch_schedule(const mgBatch *b, const mgBatchSource *src, int *signal_out);

/* <dir>/batch.host: this machine's name, for batch.csv's host column */
void mgBatch_writeHost(const mgBatch *b, int run);
/* the progress line of a finished run (stderr) */
void mgBatch_progress(const mgBatch *b, int run, int finished, int total, double wall_s);
/* the end of a batch that its scheduler(s) left with stop (a signal, or
 * 0) and failure (the first failed run's status, or 0): a line saying why
 * the batch files are not written, else mgBatch_report. Returns the
 * batch's exit status (128 + signal, the failure, or the report's) */
int mgBatch_finish(const mgBatch *b, int stop, int failure);
/* OUT made and locked (OUT/.lock) for the batch's life: 0, or the exit
 * status after the message (another batch or run holds it) */
int mgBatch_lockOut(const mgBatch *b);
/* the runs todo[0..ntodo) on this process (--jobs at once), then mgBatch_finish */
int mgBatch_runSerial(const mgBatch *b, const int *todo, int ntodo);

/* ----------------------------------------------- cli_batch_report.c */

/* reads every run's summary.json and convergence.csv, writes OUT/batch.csv,
 * OUT/batch.md and (with gnuplot) OUT/convergence.png, then checks
 * --expect / --expect-reach. Returns the batch's exit status */
int mgBatch_report(const mgBatch *b);
/* dir/summary.json parsed (cJSON; the caller frees it with cJSON_Delete):
 * MG_EXIT_INPUT when it is missing or not a JSON object */
struct cJSON;
int mgBatch_readSummary(const char *dir, struct cJSON **out, mgError *err);
/* 1 when dir/summary.json is a finished run's ("interrupted": false), else 0 */
int mgBatch_summaryFinished(const char *dir);
/* the best distance and reached flag in run i's summary.json (for progress) */
int mgBatch_readBest(const mgBatch *b, int i, double *distance_m, int *reached);

/* -------------------------------------------------- cli_batch_mpi.c */

/* 1 when this process was started by an MPI launcher (mpirun, srun) */
int mgBatch_mpiLaunched(void);
/* runs the batch over the MPI ranks (rank 0 dispatches and reports) */
int mgBatch_runMpi(mgBatch *b, const int *todo, int ntodo);

#endif
