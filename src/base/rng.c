/* xoshiro256** seeded by splitmix64 (see include/microga/rng.h).
 *
 *   seed --splitmix64 x4--> s[0] s[1] s[2] s[3]
 *   next: result = rotl(s[1] * 5, 7) * 9, then the xorshift/rotate update
 *
 * Written from the published algorithm definitions; the unit test checks the
 * reference outputs for a known state. */
#include "microga/rng.h"

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t mgRng_splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

void mgRng_seed(mgRng *rng, uint64_t seed) {
  uint64_t x = seed;
  for (int i = 0; i < 4; i++) rng->s[i] = mgRng_splitmix64(&x);
  /* splitmix64 is a bijection of a counter, so four zero words cannot occur;
   * keep a guard anyway because an all-zero state would stick forever */
  if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0) rng->s[0] = 1;
}

uint64_t mgRng_next(mgRng *rng) {
  uint64_t *s = rng->s;
  const uint64_t result = rotl(s[1] * 5, 7) * 9;
  const uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

uint64_t mgRng_below(mgRng *rng, uint64_t n) {
  if (n <= 1) return 0;
  /* rejection: accept only draws below the largest multiple of n, so every
   * residue is equally likely */
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do x = mgRng_next(rng);
  while (x >= limit);
  return x % n;
}

double mgRng_double(mgRng *rng) {
  /* the top 53 bits scaled by 2^-53 */
  return (double)(mgRng_next(rng) >> 11) * 0x1.0p-53;
}

void mgRng_save(const mgRng *rng, uint64_t out[4]) {
  for (int i = 0; i < 4; i++) out[i] = rng->s[i];
}

int mgRng_restore(mgRng *rng, const uint64_t in[4]) {
  if ((in[0] | in[1] | in[2] | in[3]) == 0) return -1;
  for (int i = 0; i < 4; i++) rng->s[i] = in[i];
  return 0;
}
