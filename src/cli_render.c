/* placeholder until the subcommand lands; replaced by its implementation */
#include <stdio.h>

#include "cli.h"

int mgCli_render(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "microga: 'render' is not implemented yet\n");
  return MG_EXIT_RUNTIME;
}
