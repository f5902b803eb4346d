/* The stop signals (stop.h): the set is SIGINT, SIGTERM and SIGHUP and no
 * other; blocked and raised, a stop stays pending through mgStop_pending
 * and mgStop_check (status 128 + signal, "interrupted by SIGHUP"), the
 * lowest-numbered first, until mgStop_take or mgStop_takeAll consumes it;
 * mgStop_restore and mgStop_unblock give back the mask. Deterministic:
 * every signal is raised while blocked. */
#include <signal.h>
#include <string.h>

#include "ensure.h"
#include "microga/stop.h"

static int blocked(int sig) {
  sigset_t now;
  sigprocmask(SIG_SETMASK, NULL, &now);
  return sigismember(&now, sig) == 1;
}

int main(void) {
  sigset_t set;
  mgStop_signals(&set);
  ENSURE(sigismember(&set, SIGINT) == 1 && sigismember(&set, SIGTERM) == 1 &&
         sigismember(&set, SIGHUP) == 1);
  ENSURE(sigismember(&set, SIGPIPE) == 0 && sigismember(&set, SIGCHLD) == 0 &&
         sigismember(&set, SIGKILL) == 0);

  sigset_t old;
  ENSURE(!blocked(SIGTERM));
  mgStop_block(&old);
  ENSURE(blocked(SIGINT) && blocked(SIGTERM) && blocked(SIGHUP) && !blocked(SIGPIPE));
  mgError err = {0};
  ENSURE(mgStop_pending() == 0 && mgStop_check(&err) == 0 && err.status == 0);
  ENSURE(mgStop_take() == 0);

  /* two pending: the lowest-numbered (SIGHUP = 1) is reported first */
  raise(SIGTERM);
  raise(SIGHUP);
  ENSURE(mgStop_pending() == SIGHUP);
  ENSURE(mgStop_check(&err) == -1 && err.status == 128 + SIGHUP);
  ENSURE(strcmp(err.msg, "interrupted by SIGHUP") == 0);
  ENSURE(mgStop_pending() == SIGHUP); /* a check leaves it pending */
  ENSURE(mgStop_take() == SIGHUP);
  ENSURE(mgStop_pending() == SIGTERM);
  raise(SIGINT);
  mgStop_takeAll();
  ENSURE(mgStop_pending() == 0);

  mgError f = {0};
  ENSURE(mgStop_fail(&f, SIGINT) == -1 && f.status == 130);
  ENSURE(strcmp(f.msg, "interrupted by SIGINT") == 0);
  ENSURE(strcmp(mgStop_name(SIGTERM), "SIGTERM") == 0);
  ENSURE(strcmp(mgStop_name(SIGPIPE), "SIGPIPE") == 0);

  /* restore: the mask as it was; unblock: the stop signals open */
  mgStop_restore(&old);
  ENSURE(!blocked(SIGTERM) && !blocked(SIGINT));
  mgStop_block(NULL);
  ENSURE(blocked(SIGHUP));
  mgStop_unblock();
  ENSURE(!blocked(SIGHUP) && !blocked(SIGINT) && !blocked(SIGTERM));
  printf("test_stop: ok\n");
  return 0;
}
