/* Loads a bundled world, $MICROGA_SOURCE_DIR/worlds/NAME, for a C test; a
 * world that does not load ends the test with its message. */
#ifndef MICROGA_TESTS_WORLD_FIXTURE_H
#define MICROGA_TESTS_WORLD_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>

#include "ensure.h"
#include "microga/world.h"

static inline mgWorld *loadBundledWorld(const char *name) {
  const char *src = getenv("MICROGA_SOURCE_DIR");
  ENSURE(src != NULL);
  char path[4096];
  snprintf(path, sizeof path, "%s/worlds/%s", src, name);
  mgWorld *w = NULL;
  mgError err = {0};
  if (mgWorld_load(path, &w, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  return w;
}

#endif
