/* Polling for pending stop signals (cancel.h). */
#include "microga/cancel.h"

#include <signal.h>

int mgCancel_pending(void) {
  sigset_t pending;
  if (sigpending(&pending) != 0) return 0;
  static const int stops[] = {SIGHUP, SIGINT, SIGTERM};
  for (size_t i = 0; i < sizeof stops / sizeof stops[0]; i++)
    if (sigismember(&pending, stops[i]) == 1) return stops[i];
  return 0;
}

int mgCancel_check(mgError *err) {
  int sig = mgCancel_pending();
  if (sig == 0) return 0;
  const char *name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  return mgError_set(err, 128 + sig, "interrupted by %s", name);
}
