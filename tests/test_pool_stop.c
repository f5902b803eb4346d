/* pool: a stop signal that comes while a batch runs ends that batch, even
 * when it comes during the batch's last wait for a reply (the loop that
 * checks at the top of each round then ends without another look, and the
 * signal, still pending, would kill the caller when its mask came back,
 * leaving the scratch directory). The caller keeps SIGINT blocked, as the
 * optimiser does; a timer raises it 1 to 40 ms into a one-plan batch. A
 * batch that returns 0 with SIGINT pending must have ended before the
 * timer fired; one that returns -1 names SIGINT and leaves no log. */
#include <dirent.h>
#include <signal.h>
#include <string.h>
#include <time.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/pool.h"

static int entries(const char *dir) {
  DIR *d = opendir(dir);
  ENSURE(d != NULL);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

static double nowS(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(void) {
  mgWorld *world = loadBundledWorld("maze2.world");
  mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m, 3.0,
                                   world->robot.bounding_radius_m);
  sigset_t intr;
  sigemptyset(&intr);
  sigaddset(&intr, SIGINT);
  sigprocmask(SIG_BLOCK, &intr, NULL);
  struct sigevent sev;
  memset(&sev, 0, sizeof sev);
  sev.sigev_notify = SIGEV_SIGNAL;
  sev.sigev_signo = SIGINT;
  timer_t timer;
  ENSURE(timer_create(CLOCK_MONOTONIC, &sev, &timer) == 0);
  static const char *const texts[] = {"advance 5", "advance 15", "turn 90; advance 30"};
  static const int delays_ms[] = {1, 2, 5, 10, 20, 40};
  int stopped = 0;
  for (size_t p = 0; p < sizeof texts / sizeof texts[0]; p++)
    for (size_t d = 0; d < sizeof delays_ms / sizeof delays_ms[0]; d++) {
      mgPlan plan;
      mgError err = {0};
      ENSURE(mgPlan_parse(texts[p], "plan", &plan, &err) == 0);
      mgPoolDef def = mgPool_defaultDef();
      def.jobs = 1;
      mgPool *pool;
      ENSURE(mgPool_create(world, &fit, &def, &pool, &err) == 0);
      mgEvaluation ev;
      struct itimerspec at = {{0, 0}, {0, delays_ms[d] * 1000000L}};
      double t0 = nowS();
      ENSURE(timer_settime(timer, 0, &at, NULL) == 0);
      int rc = mgPool_evaluate(pool, &plan, 1, &ev, &err);
      double took_ms = (nowS() - t0) * 1000.0;
      sigset_t pending;
      ENSURE(sigpending(&pending) == 0);
      int is_pending = sigismember(&pending, SIGINT) == 1;
      if (rc != 0) {
        ENSURE(mgPool_stopSignal(pool) == SIGINT);
        ENSURE(entries(mgPool_scratchDir(pool)) == 0);
        stopped++;
      } else if (is_pending) {
        /* the batch ended first; 1 ms of slack for the timer's own latency */
        if (took_ms > delays_ms[d] + 1.0) {
          fprintf(stderr, "%s, SIGINT at %d ms: the batch took %.1f ms and missed it\n", texts[p],
                  delays_ms[d], took_ms);
          ENSURE(!"a stop signal during the batch was missed");
        }
      }
      mgPool_free(pool);
      /* take a signal that came after the batch, for the next round */
      struct itimerspec off = {{0, 0}, {0, 0}};
      timer_settime(timer, 0, &off, NULL);
      struct timespec zero = {0, 0};
      while (sigtimedwait(&intr, NULL, &zero) == SIGINT) {
      }
    }
  printf("%d of 18 batches stopped by SIGINT, none missed it\n", stopped);
  ENSURE(stopped > 0);
  timer_delete(timer);
  mgWorld_free(world);
  return 0;
}
