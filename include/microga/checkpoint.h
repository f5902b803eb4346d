/* Run checkpoints: what `microga --resume RUN_DIR` needs to continue an
 * optimiser run so that it ends exactly as the uninterrupted run would.
 *
 * A checkpoint is one versioned text file (the format is drawn at the top
 * of src/run/checkpoint.c) holding the run's definition (every option that
 * affects the result, the world path and hashes of the world and robot
 * model files), the GA's whole state, every fitness cache entry, the pool's
 * counters and the convergence rows so far. It is written atomically.
 *
 * Reading is two steps, because the optimiser, cache and pool must be created from
 * the definition before their state can be put back:
 *
 *   mgCheckpoint *ck;  mgCheckpoint_read(path, &ck, &err);
 *   const mgCheckpointDef *d = mgCheckpoint_def(ck);   (build world, GA, cache, pool)
 *   mgCheckpoint_restore(ck, opt, cache, &stats, &conv, &err);  mgCheckpoint_free(ck);
 *
 * Every malformed checkpoint is an error (MG_EXIT_INPUT, "file:line:
 * message"), never a crash. The file is a state document (statedoc.h);
 * the optimiser's own lines are written and read by its class
 * (optimiser.h), so this module knows no algorithm's fields. */
#ifndef MICROGA_CHECKPOINT_H
#define MICROGA_CHECKPOINT_H

#include <stdint.h>

#include "microga/cache.h"
#include "microga/common.h"
#include "microga/ga.h"
#include "microga/optimiser.h"
#include "microga/pool.h"
#include "microga/rundir.h"
#include "microga/world.h"

#define MG_CHECKPOINT_VERSION 1
#define MG_CHECKPOINT_NAME "checkpoint"              /* in the run directory */
#define MG_CHECKPOINT_MAX_BYTES (1024L * 1024 * 1024) /* a file larger than 1 GiB is refused */

/* ------------------------------------------------------ checkpoints */

/* the run's definition: everything that fixes its result */
typedef struct mgCheckpointDef {
  char world[4096];      /* the world as named on the command line (the summary's "world") */
  char world_path[4096]; /* the file that was loaded, as it was opened */
  char world_dir[4096];  /* the working directory then (a relative world_path is in it) */
  uint64_t world_hash;   /* FNV-1a 64 of the world file's bytes */
  uint64_t model_hash;   /* FNV-1a 64 of the robot model file's bytes */
  uint64_t seed;
  const mgOptimiserClass *algorithm; /* from the table of algorithms.h */
  mgGaRestart restart;
  long generations;      /* total budget (resolved, never 0) */
  long cycle;            /* generations per cycle */
  long moves;
  int has_goal;          /* --goal given: goal[] overrides the world's */
  double goal[2];        /* m */
  int has_tolerance;     /* --tolerance given */
  double tolerance_m;
  int stop_at_goal;
  long robust;           /* --robust K */
  int nfiles;            /* every file the world's load read (mgWorld.files), in its order: */
  const mgWorldFile *files; /* the world's when written; the checkpoint's own when read */
} mgCheckpointDef;

/* FNV-1a 64 of a file's bytes (at most MG_CHECKPOINT_MAX_BYTES) */
int mgCheckpoint_hashFile(const char *path, uint64_t *hash, mgError *err);

/* writes the checkpoint to path atomically: def, the optimiser's state,
 * every cache entry, the pool counters and the convergence rows */
int mgCheckpoint_write(const char *path, const mgCheckpointDef *def, const mgOptimiser *opt,
                       const mgCache *cache, const mgPoolStats *stats,
                       const mgConvergence *conv, mgError *err);
/* the checkpoint of a run at its start, before any generation (no state,
 * counters or cache): written when a run is stopped before its first
 * checkpoint, so --resume starts it as it would have run */
int mgCheckpoint_writeStart(const char *path, const mgCheckpointDef *def, mgError *err);

typedef struct mgCheckpoint mgCheckpoint;

/* parses path: the version line, the end line, the checksum (before
 * anything else is used) and the definition; a missing file is
 * MG_EXIT_INPUT "no checkpoint", any other flaw is MG_EXIT_INPUT
 * "path:line: message" ("path:line: checksum mismatch" for an edited file) */
int mgCheckpoint_read(const char *path, mgCheckpoint **out, mgError *err);
const mgCheckpointDef *mgCheckpoint_def(const mgCheckpoint *ck);
/* what a restored checkpoint must agree with, beyond its own structure */
typedef struct mgCheckpointCheck {
  const mgFitnessDef *fit;  /* the resumed run's: every cached pose scores as cached */
  mgGaEvaluateFn evaluate;  /* the optimiser's evaluator (called on cached plans only) */
  void *user;
} mgCheckpointCheck;

/* puts the saved state into opt (created from the same definition, not yet
 * stepped), an empty cache, *stats and an empty *conv; checks that every
 * line of the file was used, and with check (may be NULL) that the state
 * is one a correct run reaches: cached poses score as cached under
 * check->fit, the members' and the best's fitness are the evaluator's for
 * their plans, the counters agree with the cache and the convergence rows,
 * and the plans the seed draws first were evaluated. Every flaw is
 * MG_EXIT_INPUT "path:line: message" */
int mgCheckpoint_restore(mgCheckpoint *ck, mgOptimiser *opt, mgCache *cache,
                         mgPoolStats *stats, mgConvergence *conv,
                         const mgCheckpointCheck *check, mgError *err);
/* "path:line: key: msg" (MG_EXIT_INPUT) at the line of key; returns -1 */
int mgCheckpoint_failAt(const mgCheckpoint *ck, const char *key, const char *msg, mgError *err);
void mgCheckpoint_free(mgCheckpoint *ck);

#endif
