/* ODE simulation of the robot running a plan in a world.
 *
 * One call = build an ODE world from the immutable mgWorld, run the plan
 * through closed-loop turn / advance primitives, destroy everything. The
 * same (world, plan, def) gives a bit-identical result in any process and
 * in any order: ODE's RNG is reseeded at the start of every run. */
#ifndef MICROGA_SIM_H
#define MICROGA_SIM_H

#include "microga/common.h"
#include "microga/plan.h"
#include "microga/statelog.h"
#include "microga/world.h"

typedef struct mgSimDef {
  double step_s;        /* physics step (s); 0 = the world's */
  int stop_at_contact;  /* optimiser mode: end at first robot-obstacle contact */
  int record_period;    /* log a record every N steps (>= 1) when a writer is given */
} mgSimDef;

/* defaults: world's step, run the whole plan, record every 10th step */
mgSimDef mgSim_defaultDef(void);

/* the state log header of a run of plan in world with def (NULL: defaults):
 * format version, world path, plan text, the step and record period used */
void mgSim_logHeader(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
                     mgLogHeader *h);

/* runs plan in world; writes the log to log when not NULL (the final record
 * included); fills res. Fails only for resources or an invalid model. */
int mgSim_run(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
              mgStatelogWriter *log, mgSimResult *res, mgError *err);

/* Prefix reuse (no log): a run may start from a snapshot that an earlier
 * run of the same world and mgSimDef took after its first k commands, when
 * those equal this plan's first k, and reports a snapshot at every later
 * command boundary (k + 1 .. plan->n; a run that stops at first contact in
 * command j reports the stopped state as j + 1, which every plan sharing
 * those j + 1 commands ends in).
 * The result is bit-identical to mgSim_run's. Snapshots are opaque bytes,
 * valid in this build for the same world and def only. */
typedef void (*mgSimSnapshotFn)(void *user, int ncmds, const void *snap, size_t size);
typedef struct mgSimPrefix {
  const void *resume;    /* snapshot to start from, or NULL */
  size_t resume_size;    /* bytes */
  mgSimSnapshotFn save;  /* receives each boundary's snapshot; NULL = none */
  void *user;
  int resumed_ncmds;     /* out: commands taken from the snapshot (0: it did not apply) */
  long simulated_steps;  /* out: physics steps this call ran */
  long reused_steps;     /* out: physics steps the snapshot stood for */
} mgSimPrefix;
int mgSim_runPrefix(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
                    mgSimPrefix *px, mgSimResult *res, mgError *err);

#endif
