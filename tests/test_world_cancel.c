/* A pending stop signal ends mgWorld_load: with SIGTERM (SIGINT, SIGHUP)
 * blocked and raised, loading a world with includes fails with status 143
 * (130, 129) and "interrupted by SIGTERM", *out stays NULL; a world of 200
 * inline collisions and no include is stopped too (the collision loop
 * polls); with nothing pending both load. Deterministic: the signal is
 * pending before the load starts. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ensure.h"
#include "microga/world.h"

/* 200 boxes in one link, far from the start, and no <include> at all: the
 * robot is an inline copy of nothing, so the load fails after the loop
 * (no robot) unless a signal stopped it first */
static char *inlineWorld(void) {
  size_t cap = 1 << 16, at = 0;
  char *s = malloc(cap);
  ENSURE(s != NULL);
  at += (size_t)snprintf(s + at, cap - at,
                         "<sdf version='1.6'><world name='w'><model name='m'><static>true</static>"
                         "<link name='l'>");
  for (int k = 0; k < 200; k++)
    at += (size_t)snprintf(s + at, cap - at,
                           "<collision name='c%d'><pose>%d 5 0 0 0 0</pose><geometry><box>"
                           "<size>0.1 0.1 0.1</size></box></geometry></collision>", k, k);
  snprintf(s + at, cap - at, "</link></model></world></sdf>");
  return s;
}

static void takePending(int sig) {
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, sig);
  struct timespec none = {0, 0};
  ENSURE(sigtimedwait(&one, NULL, &none) == sig);
}

int main(void) {
  const char *src = getenv("MICROGA_SOURCE_DIR");
  ENSURE(src != NULL);
  char path[4096];
  snprintf(path, sizeof path, "%s/worlds/maze2.world", src);
  char *xml = inlineWorld();
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGHUP);
  sigprocmask(SIG_BLOCK, &stop, NULL);

  mgWorld *w = NULL;
  mgError err = {0};
  ENSURE(mgWorld_load(path, &w, &err) == 0 && w != NULL);
  mgWorld_free(w);
  ENSURE(mgWorld_loadString(xml, strlen(xml), "inline.world", &w, &err) != 0);
  ENSURE(strstr(err.msg, "no robot") != NULL);

  static const struct { int sig, status; const char *msg; } cases[] = {
      {SIGTERM, 143, "interrupted by SIGTERM"},
      {SIGINT, 130, "interrupted by SIGINT"},
      {SIGHUP, 129, "interrupted by SIGHUP"}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    raise(cases[i].sig);
    memset(&err, 0, sizeof err);
    w = (mgWorld *)&err; /* must come back NULL */
    ENSURE(mgWorld_load(path, &w, &err) != 0);
    ENSURE(w == NULL);
    ENSURE(err.status == cases[i].status);
    ENSURE(strcmp(err.msg, cases[i].msg) == 0);
    memset(&err, 0, sizeof err);
    ENSURE(mgWorld_loadString(xml, strlen(xml), "inline.world", &w, &err) != 0);
    ENSURE(err.status == cases[i].status);
    ENSURE(strcmp(err.msg, cases[i].msg) == 0);
    takePending(cases[i].sig);
  }
  free(xml);
  puts("world load stops on a pending signal: ok");
  return 0;
}
