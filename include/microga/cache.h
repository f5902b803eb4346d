/* Fitness cache: chromosome bits -> evaluation record.
 *
 * The simulation is deterministic, so identical chromosomes have identical
 * evaluations; the optimiser asks the cache before it forks a simulation.
 * Open addressing with linear probing, keyed by a 64-bit FNV-1a hash of the
 * packed bits plus a full comparison of the bits, so a hash collision can
 * never return another chromosome's result. Grows at 50% load. */
#ifndef MICROGA_CACHE_H
#define MICROGA_CACHE_H

#include <stdint.h>

#include "microga/common.h"
#include "microga/fitness.h"
#include "microga/plan.h"

typedef struct mgCache mgCache;

/* a cache for chromosomes of nbits bits (1..MG_CHROM_MAX) */
int mgCache_create(int nbits, mgCache **out, mgError *err);
void mgCache_free(mgCache *cache);
/* the stored evaluation of c, or NULL; the pointer is valid until the next insert */
const mgEvaluation *mgCache_find(const mgCache *cache, const mgChromosome *c);
/* stores (or overwrites) c's evaluation; -1 only when out of memory */
int mgCache_insert(mgCache *cache, const mgChromosome *c, const mgEvaluation *ev, mgError *err);
/* the chromosome length the cache was made for */
int mgCache_nbits(const mgCache *cache);
/* entries stored */
long mgCache_count(const mgCache *cache);
/* calls visit for every entry (slot order; stops at and returns the first
 * non-zero return of visit), for checkpoints */
int mgCache_forEach(const mgCache *cache,
                    int (*visit)(void *user, const mgChromosome *c, const mgEvaluation *ev),
                    void *user);
/* FNV-1a (64-bit) over the chromosome's bits packed 8 to a byte, LSB first */
uint64_t mgCache_hash(const mgChromosome *c);

#endif
