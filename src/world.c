/* placeholder until the world loader lands */
#include "microga/world.h"

int mgWorld_resolve(const char *name, char *path, size_t path_size, mgError *err) {
  (void)name; (void)path; (void)path_size;
  return mgError_set(err, MG_EXIT_RUNTIME, "world loading is not implemented yet");
}
int mgWorld_load(const char *path, mgWorld **out, mgError *err) {
  (void)path; *out = NULL;
  return mgError_set(err, MG_EXIT_RUNTIME, "world loading is not implemented yet");
}
