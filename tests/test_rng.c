/* rng: reference outputs of splitmix64 and xoshiro256**, bounded draws,
 * doubles in [0, 1), save / restore. */
#include <stdint.h>
#include <string.h>

#include "ensure.h"
#include "microga/rng.h"

int main(void) {
  /* splitmix64 from 1234567: the published first five outputs */
  const uint64_t sm[5] = {6457827717110365317ull, 3203168211198807973ull,
                          9817491932198370423ull, 4593380528125082431ull,
                          16408922859458223821ull};
  uint64_t x = 1234567;
  for (int i = 0; i < 5; i++) ENSURE(mgRng_splitmix64(&x) == sm[i]);

  /* xoshiro256** from the state {1, 2, 3, 4}: the published reference outputs */
  const uint64_t ref[10] = {11520ull, 0ull, 1509978240ull, 1215971899390074240ull,
                            1216172134540287360ull, 607988272756665600ull,
                            16172922978634559625ull, 8476171486693032832ull,
                            10595114339597558777ull, 2904607092377533576ull};
  mgRng r;
  const uint64_t s1234[4] = {1, 2, 3, 4};
  ENSURE(mgRng_restore(&r, s1234) == 0);
  for (int i = 0; i < 10; i++) ENSURE(mgRng_next(&r) == ref[i]);

  /* seeding goes through splitmix64: state words are its first four outputs */
  mgRng_seed(&r, 1234567);
  for (int i = 0; i < 4; i++) ENSURE(r.s[i] == sm[i]);

  /* an all-zero state is refused */
  const uint64_t zero[4] = {0, 0, 0, 0};
  ENSURE(mgRng_restore(&r, zero) == -1);

  /* save / restore reproduces the stream */
  mgRng_seed(&r, 42);
  for (int i = 0; i < 7; i++) mgRng_next(&r);
  uint64_t saved[4];
  mgRng_save(&r, saved);
  uint64_t a[5], b[5];
  for (int i = 0; i < 5; i++) a[i] = mgRng_next(&r);
  mgRng other;
  ENSURE(mgRng_restore(&other, saved) == 0);
  for (int i = 0; i < 5; i++) b[i] = mgRng_next(&other);
  ENSURE(memcmp(a, b, sizeof a) == 0);

  /* bounded integers: in range, every value hit, roughly uniform over 6 */
  mgRng_seed(&r, 7);
  long hist[6] = {0};
  const int draws = 60000;
  for (int i = 0; i < draws; i++) {
    uint64_t v = mgRng_below(&r, 6);
    ENSURE(v < 6);
    hist[v]++;
  }
  for (int k = 0; k < 6; k++) ENSURE(hist[k] > draws / 6 - 600 && hist[k] < draws / 6 + 600);
  ENSURE(mgRng_below(&r, 1) == 0);
  ENSURE(mgRng_below(&r, 0) == 0);
  /* a bound just above 2^63 rejects about half the raw draws and stays in range */
  const uint64_t big = (UINT64_C(1) << 63) + 12345;
  for (int i = 0; i < 1000; i++) ENSURE(mgRng_below(&r, big) < big);

  /* doubles in [0, 1) with mean near 1/2 */
  double sum = 0;
  for (int i = 0; i < draws; i++) {
    double d = mgRng_double(&r);
    ENSURE(d >= 0.0 && d < 1.0);
    sum += d;
  }
  ENSURE_NEAR(sum / draws, 0.5, 0.01);

  /* different seeds give different streams; equal seeds equal streams */
  mgRng p, q;
  mgRng_seed(&p, 101);
  mgRng_seed(&q, 102);
  ENSURE(mgRng_next(&p) != mgRng_next(&q));
  mgRng_seed(&p, 101);
  mgRng_seed(&q, 101);
  for (int i = 0; i < 100; i++) ENSURE(mgRng_next(&p) == mgRng_next(&q));
  return 0;
}
