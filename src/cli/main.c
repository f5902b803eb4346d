/* microga: plans a Parrot Tuk-Tuk trajectory through a maze with a
 * micro genetic algorithm over ODE simulations. Dispatches subcommands. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_batch.h"

int main(int argc, char **argv) {
  int status;
  int help = argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0);
  int version = argc >= 2 && strcmp(argv[1], "--version") == 0;
  if ((help || version) && argc > 2) {
    fprintf(stderr, "microga: %s takes no other arguments, not '%s' (try --help)\n", argv[1],
            argv[2]);
    status = MG_EXIT_USAGE;
  } else if (help) {
    mgCli_usage(stdout);
    status = MG_EXIT_OK;
  } else if (version) {
    printf("microga %s\n", MICROGA_VERSION);
    status = MG_EXIT_OK;
  } else if (argc >= 2 && strcmp(argv[1], "world") == 0) {
    status = mgCli_world(argc - 1, argv + 1);
  } else if (argc >= 2 && strcmp(argv[1], "replay") == 0) {
    status = mgCli_replay(argc - 1, argv + 1);
  } else if (argc >= 2 && strcmp(argv[1], "eval") == 0) {
    status = mgCli_eval(argc - 1, argv + 1);
  } else if (argc >= 2 && strcmp(argv[1], "export") == 0) {
    status = mgCli_export(argc - 1, argv + 1);
  } else if (argc >= 2 && strcmp(argv[1], "batch") == 0) {
    status = mgCli_batch(argc - 1, argv + 1);
  } else if (argc >= 2 && strcmp(argv[1], "render") == 0) {
    status = mgCli_render(argc - 1, argv + 1);
  } else if (argc >= 2 && argv[1][0] != '-') {
    fprintf(stderr, "microga: unknown command '%s' (try --help)\n", argv[1]);
    status = MG_EXIT_USAGE;
  } else {
    status = mgCli_run(argc, argv);
  }
  exit(status);
}
