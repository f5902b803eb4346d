/* Seeded pseudo-random numbers for the optimiser: xoshiro256** (Blackman and
 * Vigna) with its 256-bit state filled by splitmix64 from one 64-bit seed.
 *
 * The state is a plain struct passed explicitly, so two generators never
 * share anything and a checkpoint is a copy of the struct. Nothing here
 * reads the clock or calls rand(). */
#ifndef MICROGA_RNG_H
#define MICROGA_RNG_H

#include <stdint.h>

typedef struct mgRng {
  uint64_t s[4]; /* xoshiro256** state; never all zero */
} mgRng;

/* fills the state from seed through splitmix64 (any seed, 0 included) */
void mgRng_seed(mgRng *rng, uint64_t seed);
/* the next 64 random bits */
uint64_t mgRng_next(mgRng *rng);
/* uniform integer in [0, n) without modulo bias; n >= 1 (n == 0 returns 0) */
uint64_t mgRng_below(mgRng *rng, uint64_t n);
/* uniform double in [0, 1) with 53 random bits */
double mgRng_double(mgRng *rng);
/* one step of splitmix64 on *x (also used to derive seeds) */
uint64_t mgRng_splitmix64(uint64_t *x);

/* checkpoint support: the 4 state words out and back in; a restored all-zero
 * state (never produced by mgRng_seed) is rejected with -1 */
void mgRng_save(const mgRng *rng, uint64_t out[4]);
int mgRng_restore(mgRng *rng, const uint64_t in[4]);

#endif
