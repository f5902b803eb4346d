/* Run checkpoints: what `microga --resume RUN_DIR` needs to continue an
 * optimiser run so that it ends exactly as the uninterrupted run would.
 *
 * A checkpoint is one versioned text file (the format is drawn at the top
 * of src/checkpoint.c) holding the run's definition (every option that
 * affects the result, the world path and hashes of the world and robot
 * model files), the GA's whole state, every fitness cache entry, the pool's
 * counters and the convergence rows so far. It is written atomically.
 *
 * Reading is two steps, because the GA, cache and pool must be created from
 * the definition before their state can be put back:
 *
 *   mgCheckpoint *ck;  mgCheckpoint_read(path, &ck, &err);
 *   const mgCheckpointDef *d = mgCheckpoint_def(ck);   (build world, GA, cache, pool)
 *   mgCheckpoint_restore(ck, ga, cache, &stats, &conv, &err);  mgCheckpoint_free(ck);
 *
 * Every malformed checkpoint is an error (MG_EXIT_INPUT, "file:line:
 * message"), never a crash. The field tables below (mgStateField) are how
 * ga.c and ga_improved.c write and read their state structs: one table row
 * per struct field. */
#ifndef MICROGA_CHECKPOINT_H
#define MICROGA_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "microga/cache.h"
#include "microga/common.h"
#include "microga/ga.h"
#include "microga/pool.h"
#include "microga/rundir.h"

#define MG_CHECKPOINT_VERSION 1
#define MG_CHECKPOINT_NAME "checkpoint"              /* in the run directory */
#define MG_CHECKPOINT_MAX_BYTES (1024L * 1024 * 1024) /* a file larger than 1 GiB is refused */

/* ---------------------------------------------------- field tables */

typedef enum mgStateType {
  MG_STATE_INT,    /* int, decimal, within [min, max] */
  MG_STATE_LONG,   /* long, decimal, within [min, max] */
  MG_STATE_DOUBLE, /* double, %.17g (exact round trip), finite */
  MG_STATE_DOUBLE_ANY, /* the same, inf and nan allowed */
  MG_STATE_RNG,    /* mgRng, its 4 state words in hex, not all zero */
  MG_STATE_CHROM   /* mgChromosome, '0'/'1' characters, exactly the run's bit count */
} mgStateType;

typedef struct mgStateField {
  const char *name; /* key in the file, after the caller's prefix */
  mgStateType type;
  size_t offset;    /* offsetof the field in its struct */
  int count;        /* array length; 1 for a scalar */
  long min, max;    /* MG_STATE_INT / MG_STATE_LONG: allowed values */
} mgStateField;

/* a parsed checkpoint file: "key values..." lines with their line numbers */
typedef struct mgStateDoc mgStateDoc;

/* writes one line "<prefix><name> v1 v2 ..." per field of obj */
void mgState_write(FILE *fp, const char *prefix, const mgStateField *fields, int n,
                   const void *obj);
/* reads every field of the table from doc into obj; each key must appear
 * exactly once, chromosomes must have nbits bits */
int mgState_read(mgStateDoc *doc, const char *prefix, const mgStateField *fields, int n,
                 int nbits, void *obj, mgError *err);

/* a value that parsed but does not fit the run: "file:line: <key>: msg"
 * (MG_EXIT_INPUT) at the line of key; returns -1 */
int mgState_fail(const mgStateDoc *doc, const char *key, const char *msg, mgError *err);

/* ------------------------------------------------------ checkpoints */

/* the run's definition: everything that fixes its result */
typedef struct mgCheckpointDef {
  char world[4096];      /* the world as named on the command line (the summary's "world") */
  char world_path[4096]; /* the file that was loaded, as it was opened */
  char world_dir[4096];  /* the working directory then (a relative world_path is in it) */
  uint64_t world_hash;   /* FNV-1a 64 of the world file's bytes */
  uint64_t model_hash;   /* FNV-1a 64 of the robot model file's bytes */
  uint64_t seed;
  mgGaAlgorithm algorithm;
  mgGaRestart restart;
  long generations;      /* total budget (resolved, never 0) */
  long cycle;            /* generations per cycle */
  long moves;
  int has_goal;          /* --goal given: goal[] overrides the world's */
  double goal[2];        /* m */
  int has_tolerance;     /* --tolerance given */
  double tolerance_m;
  int stop_at_goal;
} mgCheckpointDef;

/* FNV-1a 64 of a file's bytes (at most MG_CHECKPOINT_MAX_BYTES) */
int mgCheckpoint_hashFile(const char *path, uint64_t *hash, mgError *err);

/* writes the checkpoint to path atomically: def, ga's state, every cache
 * entry, the pool counters and the convergence rows */
int mgCheckpoint_write(const char *path, const mgCheckpointDef *def, const mgGa *ga,
                       const mgCache *cache, const mgPoolStats *stats,
                       const mgConvergence *conv, mgError *err);

typedef struct mgCheckpoint mgCheckpoint;

/* parses path: the version line, the end line and the definition; a
 * missing file is MG_EXIT_INPUT "no checkpoint", any other flaw is
 * MG_EXIT_INPUT "path:line: message" */
int mgCheckpoint_read(const char *path, mgCheckpoint **out, mgError *err);
const mgCheckpointDef *mgCheckpoint_def(const mgCheckpoint *ck);
/* puts the saved state into ga (created from the same definition), an
 * empty cache, *stats and an empty *conv; then checks that every line of
 * the file was used */
int mgCheckpoint_restore(mgCheckpoint *ck, mgGa *ga, mgCache *cache, mgPoolStats *stats,
                         mgConvergence *conv, mgError *err);
void mgCheckpoint_free(mgCheckpoint *ck);

#endif
