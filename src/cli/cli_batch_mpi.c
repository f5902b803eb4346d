/* `mpirun -n R microga batch ...` (docs/batch.md: MPI): the runs spread
 * over R ranks. Built only with -DMICROGA_MPI=ON.
 *
 * Every rank parses the same arguments into the same run list; rank 0
 * holds the queue of runs still to do, longest first, and hands out one
 * run index per request, so a fast rank simply asks more often:
 *
 *   rank r > 0                          rank 0
 *   REQ ------------------------------>  pops the queue
 *       <------------------------------ JOB  run index, or -1: no more
 *   (runs it as a child, like serial)
 *   DONE {run, status, interrupted, wall s} ->   progress line; a failure stops the queue
 *   ... one REQ per free --jobs slot ...
 *   BYE ------------------------------>  after its last child has exited
 *
 * Rank 0 also runs --jobs children of its own from the same queue, and
 * between its own events serves the messages (MPI_Iprobe), so a request
 * waits at most one scheduler tick. When every rank has said BYE, rank 0
 * alone reads the run directories (a file system all ranks share) and
 * writes batch.csv / batch.md, so they are byte for byte the serial
 * batch's apart from timing and host columns. A rank that dies ends the
 * job (MPI's default error handler; mpirun names the rank); its children
 * get SIGTERM and checkpoint, so rerunning the command finishes the rest. */
#include <mpi.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_batch.h"
#include "microga/rundir.h"
#include "microga/stop.h"

#define TAG_REQ 1
#define TAG_JOB 2
#define TAG_DONE 3
#define TAG_BYE 4
#define MG_BATCH_MPI_IDLE_NS 5000000L /* 5 ms between probes once rank 0's own runs are done */

int mgBatch_mpiLaunched(void) {
  static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"};
  for (size_t k = 0; k < sizeof vars / sizeof vars[0]; k++)
    if (getenv(vars[k])) return 1;
  return 0;
}

/* ------------------------------------------------------------ rank 0 */

typedef struct Root {
  const mgBatch *b;
  const int *todo;
  int ntodo, next, finished, byes, failure, stop;
} Root;

static int rootNext(void *ctx, int *run) {
  Root *r = ctx;
  if (r->failure || r->stop || r->next >= r->ntodo) return 0;
  *run = r->todo[r->next++];
  return 1;
}

static void rootDone(Root *r, int run, int status, int interrupted, double wall_s, int rank) {
  r->finished++;
  if (status == 0) {
    mgBatch_progress(r->b, run, r->finished, r->ntodo, wall_s);
  } else if (!interrupted) {
    char who[32];
    snprintf(who, sizeof who, "rank %d", rank);
    mgBatch_reportFailure(r->b, run, status, who);
    if (!r->failure) r->failure = status;
  }
}

static void rootLocalDone(void *ctx, int run, int status, int interrupted, double wall_s) {
  if (status == 0) mgBatch_writeHost(((Root *)ctx)->b, run);
  rootDone(ctx, run, status, interrupted, wall_s, 0);
}

/* serves every message waiting */
static void rootPoll(void *ctx) {
  Root *r = ctx;
  for (;;) {
    int flag;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return;
    if (st.MPI_TAG == TAG_REQ) {
      int dummy, run = -1;
      MPI_Recv(&dummy, 1, MPI_INT, st.MPI_SOURCE, TAG_REQ, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (!rootNext(r, &run)) run = -1;
      MPI_Send(&run, 1, MPI_INT, st.MPI_SOURCE, TAG_JOB, MPI_COMM_WORLD);
    } else if (st.MPI_TAG == TAG_DONE) {
      double msg[4]; /* run, status, interrupted, wall s */
      MPI_Recv(msg, 4, MPI_DOUBLE, st.MPI_SOURCE, TAG_DONE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      rootDone(r, (int)msg[0], (int)msg[1], (int)msg[2], msg[3], st.MPI_SOURCE);
    } else {
      int dummy;
      MPI_Recv(&dummy, 1, MPI_INT, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == TAG_BYE) r->byes++;
    }
  }
}

static int rootStopping(void *ctx) {
  const Root *r = ctx;
  return r->failure || r->stop;
}

static int runRoot(mgBatch *b, const int *todo, int ntodo, int size) {
  Root r = {b, todo, ntodo, 0, 0, 0, 0, 0};
  if (!b->opt.quiet)
    fprintf(stderr, "batch: %d ranks; %d of %d runs to do (%d kept)\n", size, ntodo, b->nruns,
            b->nruns - ntodo);
  mgBatchSource src = {&r, rootNext, rootLocalDone, rootPoll, rootStopping};
  int stop = 0;
  int failure = mgBatch_schedule(b, &src, &stop);
  if (stop) r.stop = stop;
  if (failure && !r.failure) r.failure = failure;
  /* the other ranks' last runs */
  sigset_t sigs;
  mgStop_signals(&sigs);
  while (r.byes < size - 1) {
    rootPoll(&r);
    struct timespec tick = {0, MG_BATCH_MPI_IDLE_NS};
    int sig = sigtimedwait(&sigs, NULL, &tick);
    if (sig > 0 && !r.stop) r.stop = sig;
  }
  return mgBatch_finish(b, r.stop, r.failure);
}

/* ------------------------------------------------------ other ranks */

typedef struct Worker {
  const mgBatch *b;
  int done; /* rank 0 said no more */
} Worker;

static int workerNext(void *ctx, int *run) {
  Worker *w = ctx;
  if (w->done) return 0;
  int dummy = 0;
  MPI_Send(&dummy, 1, MPI_INT, 0, TAG_REQ, MPI_COMM_WORLD);
  MPI_Recv(run, 1, MPI_INT, 0, TAG_JOB, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (*run < 0 || *run >= w->b->nruns) {
    w->done = 1;
    return 0;
  }
  return 1;
}

static void workerDone(void *ctx, int run, int status, int interrupted, double wall_s) {
  Worker *w = ctx;
  if (status == 0) mgBatch_writeHost(w->b, run);
  double msg[4] = {run, status, interrupted, wall_s};
  MPI_Send(msg, 4, MPI_DOUBLE, 0, TAG_DONE, MPI_COMM_WORLD);
}

static int runWorker(mgBatch *b) {
  Worker w = {b, 0};
  mgBatchSource src = {&w, workerNext, workerDone, NULL, NULL};
  int stop = 0;
  int failure = mgBatch_schedule(b, &src, &stop);
  int dummy = 0;
  MPI_Send(&dummy, 1, MPI_INT, 0, TAG_BYE, MPI_COMM_WORLD);
  return stop ? 128 + stop : failure;
}

int mgBatch_runMpi(mgBatch *b, const int *todo, int ntodo) {
  int rank = 0, size = 1;
  if (MPI_Init(NULL, NULL) != MPI_SUCCESS) {
    fprintf(stderr, "microga: batch: MPI_Init failed\n");
    return MG_EXIT_RUNTIME;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  /* rank 0 holds OUT/.lock as the serial batch does, so a second batch
   * into OUT stops before it touches a run; the other ranks learn whether
   * it could and stop with its status when not */
  int locked = rank == 0 ? mgBatch_lockOut(b) : 0;
  MPI_Bcast(&locked, 1, MPI_INT, 0, MPI_COMM_WORLD);
  int status = locked != 0 ? locked : rank == 0 ? runRoot(b, todo, ntodo, size) : runWorker(b);
  if (rank == 0 && locked == 0) mgRundir_unlock(b->opt.out); /* as the serial batch leaves none */
  MPI_Finalize();
  return status;
}
