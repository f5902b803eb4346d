/* mgRundir_lock / mgRundir_unlock: a locked run directory refuses a second
 * process (naming the holder), unlocking removes <dir>/.lock so a finished
 * run leaves none, and the directory can be locked again afterwards, by
 * another process and by this one. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ensure.h"
#include "microga/rundir.h"

/* in a child: 0 when mgRundir_lock(dir) succeeds, 1 when it is refused
 * with "in use by process <holder>", 2 otherwise */
static int lockInChild(const char *dir, pid_t holder) {
  pid_t pid = fork();
  ENSURE(pid >= 0);
  if (pid == 0) {
    mgError err = {0};
    if (mgRundir_lock(dir, &err) == 0) _exit(0);
    char want[64];
    snprintf(want, sizeof want, "in use by process %ld", (long)holder);
    _exit(strstr(err.msg, want) ? 1 : 2);
  }
  int status;
  ENSURE(waitpid(pid, &status, 0) == pid && WIFEXITED(status));
  return WEXITSTATUS(status);
}

int main(void) {
  char dir[] = "rundir-lock-XXXXXX";
  ENSURE(mkdtemp(dir) != NULL);
  char lock[256];
  snprintf(lock, sizeof lock, "%s/%s", dir, MG_RUNDIR_LOCK_NAME);
  mgError err = {0};

  ENSURE(mgRundir_lock(dir, &err) == 0);
  ENSURE(access(lock, F_OK) == 0);
  ENSURE(lockInChild(dir, getpid()) == 1);

  /* unlocked: no lock file, and another process may take the directory */
  mgRundir_unlock(dir);
  ENSURE(access(lock, F_OK) != 0);
  ENSURE(lockInChild(dir, getpid()) == 0);
  ENSURE(access(lock, F_OK) == 0); /* the child exited holding it: the file stays */

  /* this process locks it again, and unlocks once more */
  ENSURE(mgRundir_lock(dir, &err) == 0);
  ENSURE(lockInChild(dir, getpid()) == 1);
  mgRundir_unlock(dir);
  ENSURE(access(lock, F_OK) != 0);
  mgRundir_unlock(dir); /* nothing to remove: harmless */

  ENSURE(rmdir(dir) == 0); /* nothing else was left behind */
  printf("rundir lock: all checks passed\n");
  return 0;
}
