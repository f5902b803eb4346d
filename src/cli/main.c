/* microga: plans a Parrot Tuk-Tuk trajectory through a maze with a
 * micro genetic algorithm over ODE simulations. Dispatches subcommands. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_batch.h"

/* a closed stdin, stdout or stderr (`>&-`) would be reused by the first
 * file opened (a lock, a summary) and get the output meant for it: each
 * is opened on /dev/null instead; 0 when all three are open */
static int openStandardFds(void) {
  for (int fd = 0; fd <= 2; fd++) {
    if (fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    int null = open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (null != fd) return -1; /* the lowest free fd is fd itself */
  }
  return 0;
}

int main(int argc, char **argv) {
  int status;
  if (openStandardFds() != 0) exit(MG_EXIT_RUNTIME);
  /* a write past `ulimit -f` fails with EFBIG, which every writer reports,
   * instead of killing the process before it cleans up (workers inherit it) */
  signal(SIGXFSZ, SIG_IGN);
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
  /* what went to stdout (--help, --version, a last line) must have got
   * there: /dev/full or a closed pipe is a failure, not a silent exit 0 */
  errno = 0;
  if ((fflush(stdout) != 0 || ferror(stdout)) && status == MG_EXIT_OK) {
    fprintf(stderr, "microga: cannot write to standard output: %s\n",
            errno ? strerror(errno) : "write error");
    status = MG_EXIT_RUNTIME;
  }
  exit(status);
}
