/* `microga world --world FILE`: loads a world file the way every other
 * subcommand does and prints what microga understood of it (obstacles in
 * world coordinates, start, goal, physics, robot), one line per item, so a
 * world can be checked before an optimisation is spent on it. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static void usage(FILE *fp) {
  fputs("usage: microga world --world FILE\n"
        "Loads FILE (as written, then in MICROGA_WORLD_PATH, then the bundled worlds/)\n"
        "and prints its obstacles, start, goal, physics and robot.\n"
        "Exit status: 0 loaded, 2 usage error, 3 bad world file.\n",
        fp);
}

int mgCli_world(int argc, char **argv) {
  const char *name = NULL;
  const mgCliOption opts[] = {{"world", 0, &name, NULL}};
  int rc = mgCli_parseArgs("world", argc, argv, opts, MG_CLI_NOPTS(opts), usage);
  if (rc >= 0) return rc;
  if (!name) {
    fprintf(stderr, "microga: world: --world FILE is required\n");
    usage(stderr);
    return MG_EXIT_USAGE;
  }
  mgWorld *world;
  int status = mgCli_loadWorld(name, &world);
  if (status != 0) return status;
  mgError err = {0};
  if (mgWorld_check(world, &err) != 0) {
    mgWorld_free(world);
    return mgCli_fail(&err);
  }
  mgWorld_print(world, stdout);
  mgWorld_free(world);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "microga: world: cannot write the output\n");
    return MG_EXIT_RUNTIME;
  }
  return MG_EXIT_OK;
}
