/* Stop signals: the one set, blocking and polling (stop.h). */
#include "microga/stop.h"

#include <time.h>

static const int stops[] = {SIGHUP, SIGINT, SIGTERM}; /* lowest-numbered first */

void mgStop_signals(sigset_t *set) {
  sigemptyset(set);
  for (size_t i = 0; i < sizeof stops / sizeof stops[0]; i++) sigaddset(set, stops[i]);
}

void mgStop_block(sigset_t *old) {
  sigset_t set;
  mgStop_signals(&set);
  sigprocmask(SIG_BLOCK, &set, old);
}

void mgStop_unblock(void) {
  sigset_t set;
  mgStop_signals(&set);
  sigprocmask(SIG_UNBLOCK, &set, NULL);
}

void mgStop_restore(const sigset_t *old) { sigprocmask(SIG_SETMASK, old, NULL); }

int mgStop_pending(void) {
  sigset_t pending;
  if (sigpending(&pending) != 0) return 0;
  for (size_t i = 0; i < sizeof stops / sizeof stops[0]; i++)
    if (sigismember(&pending, stops[i]) == 1) return stops[i];
  return 0;
}

int mgStop_take(void) {
  int sig = mgStop_pending();
  if (sig == 0) return 0;
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, sig);
  struct timespec zero = {0, 0};
  sigtimedwait(&one, NULL, &zero);
  return sig;
}

void mgStop_takeAll(void) {
  while (mgStop_take() != 0) {
  }
}

const char *mgStop_name(int sig) {
  switch (sig) {
  case SIGINT: return "SIGINT";
  case SIGTERM: return "SIGTERM";
  case SIGHUP: return "SIGHUP";
  case SIGPIPE: return "SIGPIPE";
  default: return "a signal";
  }
}

int mgStop_fail(mgError *err, int sig) {
  return mgError_set(err, 128 + sig, "interrupted by %s", mgStop_name(sig));
}

int mgStop_check(mgError *err) {
  int sig = mgStop_pending();
  return sig == 0 ? 0 : mgStop_fail(err, sig);
}
