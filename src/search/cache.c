/* Open-addressing hash map from chromosome bits to mgEvaluation
 * (see include/microga/cache.h).
 *
 *   slots[cap]  (cap a power of two)     keys[cap * words]
 *   +------+------+------+--             +------------------+--
 *   | used | hash | eval |  ...          | packed bits (u64) |  ...
 *   +------+------+------+--             +------------------+--
 *
 * A slot's key is its packed bits (64 bits a word, bit i of the chromosome
 * = bit i%64 of word i/64). Lookup probes linearly from hash & (cap - 1)
 * until an empty slot; a match needs equal hash and equal words. */
#include "microga/cache.h"

#include "microga/hash.h"

#include <stdlib.h>
#include <string.h>

#define MG_CACHE_INITIAL 1024 /* slots; a 300-generation run makes ~3100 entries */

typedef struct mgCacheSlot {
  int used;
  uint64_t hash;
  mgEvaluation ev;
} mgCacheSlot;

struct mgCache {
  int nbits;
  int words;        /* uint64 words per key */
  long cap;         /* slots, power of two */
  long count;
  mgCacheSlot *slots;
  uint64_t *keys;   /* cap * words */
};

static void pack(const mgChromosome *c, int words, uint64_t *out) {
  memset(out, 0, sizeof *out * (size_t)words);
  for (int i = 0; i < c->nbits; i++)
    if (c->bit[i]) out[i / 64] |= (uint64_t)1 << (i % 64);
}

uint64_t mgCache_hash(const mgChromosome *c) {
  unsigned char bytes[(MG_CHROM_MAX + 7) / 8];
  size_t n = (size_t)(c->nbits + 7) / 8;
  memset(bytes, 0, n);
  for (int i = 0; i < c->nbits; i++) bytes[i / 8] |= (unsigned char)((c->bit[i] & 1u) << (i % 8));
  return mgFnv1a64(MG_FNV1A64_OFFSET, bytes, n);
}

static int allocate(mgCache *cache, long cap, mgError *err) {
  mgCacheSlot *slots = calloc((size_t)cap, sizeof *slots);
  uint64_t *keys = calloc((size_t)cap * (size_t)cache->words, sizeof *keys);
  if (!slots || !keys) {
    free(slots);
    free(keys);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (fitness cache)");
  }
  cache->slots = slots;
  cache->keys = keys;
  cache->cap = cap;
  cache->count = 0;
  return 0;
}

int mgCache_create(int nbits, mgCache **out, mgError *err) {
  *out = NULL;
  if (nbits < 1 || nbits > MG_CHROM_MAX)
    return mgError_set(err, MG_EXIT_RUNTIME, "cache: bad chromosome size %d", nbits);
  mgCache *cache = calloc(1, sizeof *cache);
  if (!cache) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (fitness cache)");
  cache->nbits = nbits;
  cache->words = (nbits + 63) / 64;
  if (allocate(cache, MG_CACHE_INITIAL, err) != 0) {
    free(cache);
    return -1;
  }
  *out = cache;
  return 0;
}

void mgCache_free(mgCache *cache) {
  if (!cache) return;
  free(cache->slots);
  free(cache->keys);
  free(cache);
}

long mgCache_count(const mgCache *cache) { return cache->count; }
int mgCache_nbits(const mgCache *cache) { return cache->nbits; }

/* the slot holding key, or the empty slot where it would go */
static long probe(const mgCache *cache, uint64_t hash, const uint64_t *key) {
  long mask = cache->cap - 1;
  for (long i = (long)(hash & (uint64_t)mask);; i = (i + 1) & mask) {
    const mgCacheSlot *s = &cache->slots[i];
    if (!s->used) return i;
    if (s->hash == hash &&
        memcmp(&cache->keys[i * cache->words], key, sizeof *key * (size_t)cache->words) == 0)
      return i;
  }
}

const mgEvaluation *mgCache_find(const mgCache *cache, const mgChromosome *c) {
  if (c->nbits != cache->nbits) return NULL;
  uint64_t key[(MG_CHROM_MAX + 63) / 64];
  pack(c, cache->words, key);
  long i = probe(cache, mgCache_hash(c), key);
  return cache->slots[i].used ? &cache->slots[i].ev : NULL;
}

static int grow(mgCache *cache, mgError *err) {
  mgCache old = *cache;
  if (allocate(cache, old.cap * 2, err) != 0) {
    *cache = old;
    return -1;
  }
  for (long i = 0; i < old.cap; i++) {
    if (!old.slots[i].used) continue;
    const uint64_t *key = &old.keys[i * old.words];
    long j = probe(cache, old.slots[i].hash, key);
    cache->slots[j] = old.slots[i];
    memcpy(&cache->keys[j * cache->words], key, sizeof *key * (size_t)cache->words);
    cache->count++;
  }
  free(old.slots);
  free(old.keys);
  return 0;
}

int mgCache_forEach(const mgCache *cache,
                    int (*visit)(void *user, const mgChromosome *c, const mgEvaluation *ev),
                    void *user) {
  mgChromosome c;
  c.nbits = cache->nbits;
  for (long i = 0; i < cache->cap; i++) {
    if (!cache->slots[i].used) continue;
    const uint64_t *key = &cache->keys[i * cache->words];
    for (int b = 0; b < cache->nbits; b++) c.bit[b] = (uint8_t)((key[b / 64] >> (b % 64)) & 1u);
    int rc = visit(user, &c, &cache->slots[i].ev);
    if (rc != 0) return rc;
  }
  return 0;
}

int mgCache_insert(mgCache *cache, const mgChromosome *c, const mgEvaluation *ev, mgError *err) {
  if (c->nbits != cache->nbits)
    return mgError_set(err, MG_EXIT_RUNTIME, "cache: chromosome of %d bits, expected %d",
                       c->nbits, cache->nbits);
  if (2 * (cache->count + 1) > cache->cap && grow(cache, err) != 0) return -1;
  uint64_t key[(MG_CHROM_MAX + 63) / 64];
  pack(c, cache->words, key);
  uint64_t hash = mgCache_hash(c);
  long i = probe(cache, hash, key);
  mgCacheSlot *s = &cache->slots[i];
  if (!s->used) {
    s->used = 1;
    s->hash = hash;
    memcpy(&cache->keys[i * cache->words], key, sizeof *key * (size_t)cache->words);
    cache->count++;
  }
  s->ev = *ev;
  return 0;
}
