/* Prefix cache (see include/microga/prefix.h).
 *
 *   buckets[hash(parent, type, value bits) & mask] ─> Entry ─hnext─> Entry ...
 *   lru: newest ─> ... ─> oldest (evicted first)
 *
 *   Entry { id, parent, type, value bits, hnext, newer, older, size, snap[] }
 *
 * The bucket array doubles when the entries outnumber the buckets. */
#include "microga/prefix.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MG_PREFIX_MIN_BUCKETS 1024
#define MG_PREFIX_ALLOC_OVERHEAD 16 /* bytes malloc adds to a block, counted against the bound */

typedef struct Entry {
  uint64_t id, parent;
  uint64_t value_bits;
  int type;
  struct Entry *hnext;
  struct Entry *newer, *older;
  size_t size;
  unsigned char snap[];
} Entry;

struct mgPrefixCache {
  size_t max_bytes;
  Entry **buckets;
  size_t nbuckets; /* a power of two */
  Entry *newest, *oldest;
  uint64_t next_id;
  mgPrefixStats stats;
  size_t entry_bytes; /* the part of stats.bytes that eviction could free */
};

static uint64_t valueBits(double v) {
  uint64_t u;
  memcpy(&u, &v, sizeof u);
  return u;
}

static uint64_t keyHash(uint64_t parent, int type, uint64_t bits) {
  uint64_t h = parent * 0x9e3779b97f4a7c15ull ^ bits;
  h ^= (uint64_t)type << 63 | (uint64_t)type;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  return h ^ (h >> 33);
}

static size_t entryBytes(const Entry *e) {
  return sizeof *e + e->size + MG_PREFIX_ALLOC_OVERHEAD;
}

int mgPrefix_create(size_t max_bytes, mgPrefixCache **out, mgError *err) {
  *out = NULL;
  mgPrefixCache *c = calloc(1, sizeof *c);
  if (!c || max_bytes == 0) {
    free(c);
    return mgError_set(err, MG_EXIT_RUNTIME, max_bytes ? "out of memory (prefix cache)"
                                                       : "prefix cache of 0 bytes");
  }
  c->nbuckets = MG_PREFIX_MIN_BUCKETS;
  c->buckets = calloc(c->nbuckets, sizeof *c->buckets);
  if (!c->buckets) {
    free(c);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (prefix cache)");
  }
  c->max_bytes = max_bytes;
  c->next_id = 1;
  c->stats.bytes = sizeof *c + c->nbuckets * sizeof *c->buckets;
  *out = c;
  return 0;
}

void mgPrefix_free(mgPrefixCache *c) {
  if (!c) return;
  for (Entry *e = c->newest, *next; e; e = next) {
    next = e->older;
    free(e);
  }
  free(c->buckets);
  free(c);
}

const mgPrefixStats *mgPrefix_stats(const mgPrefixCache *c) { return &c->stats; }

static Entry *find(const mgPrefixCache *c, uint64_t parent, const mgCommand *cmd) {
  uint64_t bits = valueBits(cmd->value);
  Entry *e = c->buckets[keyHash(parent, (int)cmd->type, bits) & (c->nbuckets - 1)];
  for (; e; e = e->hnext)
    if (e->parent == parent && e->type == (int)cmd->type && e->value_bits == bits) return e;
  return NULL;
}

static void lruUnlink(mgPrefixCache *c, Entry *e) {
  if (e->newer) e->newer->older = e->older;
  else c->newest = e->older;
  if (e->older) e->older->newer = e->newer;
  else c->oldest = e->newer;
  e->newer = e->older = NULL;
}

static void lruPushNewest(mgPrefixCache *c, Entry *e) {
  e->newer = NULL;
  e->older = c->newest;
  if (c->newest) c->newest->newer = e;
  c->newest = e;
  if (!c->oldest) c->oldest = e;
}

/* marks path[n-1], ..., path[0] used, in that order: ancestors end newer */
static void touchPath(mgPrefixCache *c, Entry **path, int n) {
  for (int i = n - 1; i >= 0; i--) {
    lruUnlink(c, path[i]);
    lruPushNewest(c, path[i]);
  }
}

/* the entries of plan's prefixes, deepest last; how many were found */
static int walk(const mgPrefixCache *c, const mgPlan *plan, int max_ncmds, Entry **path) {
  uint64_t parent = 0;
  int k = 0;
  while (k < max_ncmds) {
    Entry *e = find(c, parent, &plan->cmd[k]);
    if (!e) break;
    path[k++] = e;
    parent = e->id;
  }
  return k;
}

int mgPrefix_lookup(mgPrefixCache *c, const mgPlan *plan, int max_ncmds, const void **snap,
                    size_t *size) {
  Entry *path[MG_PLAN_MAX];
  if (max_ncmds > plan->n) max_ncmds = plan->n;
  int k = walk(c, plan, max_ncmds, path);
  c->stats.lookups++;
  *snap = NULL;
  *size = 0;
  if (k == 0) return 0;
  c->stats.hits++;
  *snap = path[k - 1]->snap;
  *size = path[k - 1]->size;
  touchPath(c, path, k);
  return k;
}

static void unhash(mgPrefixCache *c, Entry *e) {
  Entry **p = &c->buckets[keyHash(e->parent, e->type, e->value_bits) & (c->nbuckets - 1)];
  while (*p != e) p = &(*p)->hnext;
  *p = e->hnext;
}

static void rehash(mgPrefixCache *c) {
  size_t n = c->nbuckets * 2;
  size_t grow = (n - c->nbuckets) * sizeof *c->buckets;
  if (c->stats.bytes + grow > c->max_bytes) return; /* longer chains instead */
  Entry **b = calloc(n, sizeof *b);
  if (!b) return;
  for (Entry *e = c->newest; e; e = e->older) {
    size_t i = keyHash(e->parent, e->type, e->value_bits) & (n - 1);
    e->hnext = b[i];
    b[i] = e;
  }
  free(c->buckets);
  c->buckets = b;
  c->nbuckets = n;
  c->stats.bytes += grow;
}

int mgPrefix_store(mgPrefixCache *c, const mgPlan *plan, int ncmds, const void *snap,
                   size_t size) {
  Entry *path[MG_PLAN_MAX];
  if (ncmds < 1 || ncmds > plan->n) return 0;
  int k = walk(c, plan, ncmds, path);
  if (k == ncmds || k < ncmds - 1) return 0; /* stored already, or its parent is not */
  Entry *e = malloc(sizeof *e + size);
  if (!e) return 0;
  e->id = c->next_id++;
  e->parent = k ? path[k - 1]->id : 0;
  e->type = (int)plan->cmd[ncmds - 1].type;
  e->value_bits = valueBits(plan->cmd[ncmds - 1].value);
  e->size = size;
  memcpy(e->snap, snap, size);
  size_t need = entryBytes(e);
  /* what stays when every other entry is evicted: the table and the path.
   * A snapshot that does not fit even then is refused before anything is
   * evicted for it */
  size_t kept = c->stats.bytes - c->entry_bytes;
  for (int i = 0; i < k; i++) kept += entryBytes(path[i]);
  if (kept + need > c->max_bytes) {
    free(e);
    return 0;
  }
  /* the path becomes the newest, so the entries evicted for room are other leaves */
  touchPath(c, path, k);
  while (c->oldest && c->stats.bytes + need > c->max_bytes) {
    Entry *old = c->oldest;
    int on_path = 0;
    for (int i = 0; i < k; i++) on_path |= path[i] == old;
    if (on_path) break; /* only the path is left */
    lruUnlink(c, old);
    unhash(c, old);
    c->stats.bytes -= entryBytes(old);
    c->entry_bytes -= entryBytes(old);
    c->stats.entries--;
    c->stats.evicted++;
    free(old);
  }
  if (c->stats.bytes + need > c->max_bytes) {
    free(e);
    return 0;
  }
  size_t i = keyHash(e->parent, e->type, e->value_bits) & (c->nbuckets - 1);
  e->hnext = c->buckets[i];
  c->buckets[i] = e;
  lruPushNewest(c, e);
  touchPath(c, path, k); /* the new leaf's ancestors stay newer than it */
  c->stats.bytes += need;
  c->entry_bytes += need;
  c->stats.entries++;
  c->stats.stored++;
  if ((size_t)c->stats.entries > c->nbuckets) rehash(c);
  return 1;
}
