/* Helpers shared by the subcommands: checked number parsing, flag values,
 * error printing and world loading (see cli.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int mgCli_parseLong(const char *flag, const char *text, long min, long max, long *out) {
  char *end;
  errno = 0;
  long v = strtol(text, &end, 10);
  if (text[0] == '\0' || *end != '\0' || errno == ERANGE) {
    fprintf(stderr, "microga: %s expects a whole number, not '%s'\n", flag, text);
    return -1;
  }
  if (v < min || v > max) {
    fprintf(stderr, "microga: %s must be between %ld and %ld, not %ld\n", flag, min, max, v);
    return -1;
  }
  *out = v;
  return 0;
}

int mgCli_parseDouble(const char *flag, const char *text, double min, double max, double *out) {
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (text[0] == '\0' || *end != '\0' || errno == ERANGE || !isfinite(v)) {
    fprintf(stderr, "microga: %s expects a finite number, not '%s'\n", flag, text);
    return -1;
  }
  if (v < min || v > max) {
    fprintf(stderr, "microga: %s must be between %g and %g, not %g\n", flag, min, max, v);
    return -1;
  }
  *out = v;
  return 0;
}

int mgCli_parseXY(const char *flag, const char *text, double xy[2]) {
  /* coordinates beyond 1 km are not a maze */
  const double limit_m = 1000.0;
  const char *comma = strchr(text, ',');
  char a[64], b[64];
  if (!comma || strchr(comma + 1, ',') || (size_t)(comma - text) >= sizeof a ||
      strlen(comma + 1) >= sizeof b) {
    fprintf(stderr, "microga: %s expects X,Y in metres, not '%s'\n", flag, text);
    return -1;
  }
  memcpy(a, text, (size_t)(comma - text));
  a[comma - text] = '\0';
  strcpy(b, comma + 1);
  if (mgCli_parseDouble(flag, a, -limit_m, limit_m, &xy[0]) != 0 ||
      mgCli_parseDouble(flag, b, -limit_m, limit_m, &xy[1]) != 0)
    return -1;
  return 0;
}

int mgCli_value(int argc, char **argv, int *i, const char **value) {
  if (*i + 1 >= argc) {
    fprintf(stderr, "microga: %s needs a value\n", argv[*i]);
    return -1;
  }
  *value = argv[++*i];
  return 0;
}

int mgCli_fail(const mgError *err) {
  fprintf(stderr, "microga: %s\n", err->msg[0] ? err->msg : "unknown error");
  return err->status ? err->status : MG_EXIT_RUNTIME;
}

int mgCli_loadWorld(const char *name, mgWorld **world) {
  mgError err = {0};
  char path[4096];
  *world = NULL;
  if (mgWorld_resolve(name, path, sizeof path, &err) != 0 || mgWorld_load(path, world, &err) != 0)
    return mgCli_fail(&err);
  return 0;
}

void mgCli_usage(FILE *fp) {
  fputs(
      "usage:\n"
      "  microga --world FILE [--seed N] [--jobs N] [--out DIR] [--generations N]\n"
      "          [--cycle N] [--moves N] [--goal X,Y] [--tolerance R] [--stop-at-goal]\n"
      "          [--algorithm microga|paper] [--restart diversity] [--export FORMAT]\n"
      "          [--png] [--quiet]\n"
      "          (default: microga, the improved micro-GA, 450 generations = at most\n"
      "          4,500 evaluations; paper: the paper's, 30 cycles x 10 generations)\n"
      "  microga --resume RUN_DIR [--jobs N] [--quiet] [--png] [--export FORMAT]\n"
      "  microga world --world FILE\n"
      "  microga replay --world FILE (--chromosome FILE|BITS | --plan FILE)\n"
      "          [--log FILE] [--png FILE] [--json]\n"
      "  microga eval --world FILE [--jobs N] [--format chromosome|plan]\n"
      "  microga export (--chromosome FILE|BITS | --plan FILE) --format FORMAT\n"
      "          [--calibration FILE] [--advance-percent P | --advance-speed CM_S]\n"
      "          [--turn-percent P] [--moves N] [--world NAME] [--seed N] [-o FILE]\n"
      "          FORMAT: text, json, arsdk, node-sumo\n"
      "  microga render --world FILE [--log FILE] -o FILE.png [--view top|perspective]\n"
      "          [--size WxH] [--goal X,Y] [--tolerance R]\n"
      "  microga --help | --version\n"
      "\n"
      "Exit status: 0 done, 1 runtime failure, 2 usage error, 3 bad input file.\n",
      fp);
}
