/* mgClock_seconds: monotonic, and a 30 ms sleep shows as at least 30 ms
 * and, even on a loaded machine, well under a minute. */
#include <time.h>

#include "ensure.h"
#include "microga/common.h"

int main(void) {
  double a = mgClock_seconds();
  ENSURE(a > 0.0);
  for (int i = 0; i < 1000; i++) {
    double b = mgClock_seconds();
    ENSURE(b >= a);
    a = b;
  }
  struct timespec nap = {0, 30000000L};
  while (nanosleep(&nap, &nap) != 0) {
  }
  double elapsed = mgClock_seconds() - a;
  ENSURE(elapsed >= 0.030 && elapsed < 60.0);
  printf("clock: ok\n");
  return 0;
}
