/* Prefix cache: the simulation snapshot after a plan's first k commands,
 * keyed by those k commands (type and the exact bits of the value), so a
 * plan that shares its leading moves with one simulated before resumes
 * from the longest stored prefix (mgSim_runPrefix) instead of from t = 0.
 *
 * The keys form a tree: an entry is keyed by (its parent entry's id, its
 * last command), the root (id 0) being the empty prefix. A chained hash
 * table finds an entry's child in one probe per command.
 *
 *   root ── turn 10 ── advance 50 ── turn -90 ...   snapshot at each node
 *                  └── advance 20 ── ...
 *
 * Memory is bounded by max_bytes (entries, their snapshots and the bucket
 * array, counted with a per-allocation overhead). Eviction is least
 * recently used, with one rule that keeps the tree whole: whenever an entry
 * is used or stored, its ancestors are then marked used too, so an entry is
 * never older than its descendants and the oldest entry is always a leaf
 * (an evicted prefix takes no reachable descendant with it).
 *
 * Only the parent process changes the cache; forked workers receive the
 * snapshot they start from with their request. */
#ifndef MICROGA_PREFIX_H
#define MICROGA_PREFIX_H

#include <stddef.h>

#include "microga/common.h"
#include "microga/plan.h"

#define MG_PREFIX_DEFAULT_BYTES (24u << 20) /* 24 MiB */

typedef struct mgPrefixCache mgPrefixCache;

typedef struct mgPrefixStats {
  long entries;     /* snapshots held */
  size_t bytes;     /* memory counted against max_bytes */
  long stored;      /* snapshots ever stored */
  long evicted;     /* snapshots evicted to stay within max_bytes */
  long lookups, hits; /* lookups, and those that found a prefix of at least one command */
} mgPrefixStats;

/* an empty cache of at most max_bytes (> 0) */
int mgPrefix_create(size_t max_bytes, mgPrefixCache **out, mgError *err);
void mgPrefix_free(mgPrefixCache *cache);

/* the longest stored prefix of plan's first max_ncmds commands: its length
 * (0 = none) and its snapshot (valid until the next store) */
int mgPrefix_lookup(mgPrefixCache *cache, const mgPlan *plan, int max_ncmds, const void **snap,
                    size_t *size);

/* stores the snapshot after plan's first ncmds commands (1..plan->n). It is
 * kept only when the prefix of ncmds - 1 commands is stored (or ncmds is 1)
 * and it fits; returns 1 stored, 0 not (already there, no parent, too large) */
int mgPrefix_store(mgPrefixCache *cache, const mgPlan *plan, int ncmds, const void *snap,
                   size_t size);

const mgPrefixStats *mgPrefix_stats(const mgPrefixCache *cache);

#endif
