/* Helpers shared by the subcommands: option parsing, checked number
 * parsing, error printing and world loading (see cli.h). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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

int mgCli_seedValue(const char *text, uint64_t *seed) {
  /* strtoull accepts "-1" and " 1" and wraps or skips; a seed is digits only */
  char *end;
  errno = 0;
  if (text[0] < '0' || text[0] > '9') return -1;
  unsigned long long v = strtoull(text, &end, 10);
  if (*end != '\0' || errno == ERANGE) return -1;
  *seed = (uint64_t)v;
  return 0;
}

int mgCli_parseSeed(const char *flag, const char *text, uint64_t *seed) {
  if (mgCli_seedValue(text, seed) == 0) return 0;
  fprintf(stderr, "microga: %s expects a whole number from 0 to %llu, not '%s'\n", flag,
          (unsigned long long)UINT64_MAX, text);
  return -1;
}

int mgCli_runArgOptions(mgCliRunArgs *a, mgCliOption *opts) {
  const mgCliOption list[] = {
      {"generations", 0, &a->generations, NULL}, {"cycle", 0, &a->cycle, NULL},
      {"moves", 0, &a->moves, NULL},             {"goal", 0, &a->goal, NULL},
      {"tolerance", 0, &a->tolerance, NULL},     {"stop-at-goal", 0, NULL, &a->stop_at_goal},
      {"restart", 0, &a->restart, NULL},         {"robust", 0, &a->robust, NULL},
      {"robot", 0, &a->robot, NULL},             {"calibration", 0, &a->calibration, NULL}};
  memcpy(opts, list, sizeof list);
  return MG_CLI_NOPTS(list);
}

int mgCli_runArgs(const mgCliRunArgs *a, mgRunOptions *o) {
  if ((a->generations &&
       mgCli_parseLong("--generations", a->generations, 1, MG_RUN_GENERATIONS_MAX,
                       &o->generations) != 0) ||
      (a->cycle && mgCli_parseLong("--cycle", a->cycle, 1, MG_RUN_GENERATIONS_MAX, &o->cycle) != 0) ||
      (a->moves && mgCli_parseLong("--moves", a->moves, 1, mgRun_maxMoves(), &o->moves) != 0) ||
      (a->goal && mgCli_parseXY("--goal", a->goal, o->goal) != 0) ||
      (a->robust && mgCli_parseLong("--robust", a->robust, 0, MG_ROBUST_K_MAX, &o->robust) != 0))
    return -1;
  o->has_goal = a->goal != NULL;
  o->stop_at_goal = a->stop_at_goal;
  o->robot = a->robot;
  o->calibration = a->calibration;
  if (a->tolerance) {
    if (mgCli_parseDouble("--tolerance", a->tolerance, 0.0, MG_RUN_TOLERANCE_MAX_M,
                          &o->tolerance_m) != 0)
      return -1;
    if (!(o->tolerance_m > 0.0)) {
      fprintf(stderr, "microga: --tolerance must be greater than 0 metres\n");
      return -1;
    }
    o->has_tolerance = 1;
  }
  if (!a->restart) return 0;
  if (strcmp(a->restart, "diversity") == 0) o->restart = MG_GA_RESTART_DIVERSITY;
  else if (strcmp(a->restart, "none") == 0) o->restart = MG_GA_RESTART_NONE;
  else {
    fprintf(stderr, "microga: --restart expects diversity or none, not '%s'\n", a->restart);
    return -1;
  }
  return 0;
}

/* getopt_long's val for opts[k] without a short name; above any char */
#define LONG_ONLY_VAL 256

/* the option as typed, up to any "=value": "--world", or "-o" (c is the
 * short option's character) */
static void optionText(const char *arg, int c, char *out, size_t size) {
  if (strncmp(arg, "--", 2) != 0 && c > 0 && c < LONG_ONLY_VAL) {
    snprintf(out, size, "-%c", c);
    return;
  }
  size_t len = strcspn(arg, "=");
  if (len >= size) len = size - 1;
  memcpy(out, arg, len);
  out[len] = '\0';
}

/* opts[k] for getopt_long's value c, or -1 */
static int optionIndex(const mgCliOption *opts, int n, int c) {
  if (c <= 0) return -1;
  if (c >= LONG_ONLY_VAL) return c - LONG_ONLY_VAL < n ? c - LONG_ONLY_VAL : -1;
  for (int k = 0; k < n; k++)
    if (opts[k].short_name == c) return k;
  return -1;
}

/* getopt_long accepts unique abbreviations (--wor for --world); refused, so
 * that adding an option later never changes what a script's flag means */
static int abbreviated(const char *typed, const char *name) {
  return strncmp(typed, "--", 2) == 0 && strcmp(typed + 2, name) != 0;
}

/* getopt_long's tables for opts: long options and the short option string */
static void optionTables(const mgCliOption *opts, int n, struct option *longopts,
                         char *shortopts) {
  size_t ns = 0;
  shortopts[ns++] = '+'; /* stop at the first non-option, never reorder argv */
  shortopts[ns++] = ':'; /* report a missing value as ':' */
  shortopts[ns++] = 'h';
  for (int k = 0; k < n; k++) {
    int c = opts[k].short_name ? opts[k].short_name : LONG_ONLY_VAL + k;
    longopts[k] = (struct option){opts[k].name, opts[k].value ? required_argument : no_argument,
                                  NULL, c};
    if (opts[k].short_name) {
      shortopts[ns++] = (char)opts[k].short_name;
      if (opts[k].value) shortopts[ns++] = ':';
    }
  }
  shortopts[ns] = '\0';
  longopts[n] = (struct option){"help", no_argument, NULL, 'h'};
  longopts[n + 1] = (struct option){NULL, 0, NULL, 0};
}

static int parseOptions(const char *command, int argc, char **argv, const mgCliOption *opts,
                        int n) {
  struct option longopts[MG_CLI_OPTIONS_MAX + 2];
  char shortopts[2 * MG_CLI_OPTIONS_MAX + 4];
  int seen[MG_CLI_OPTIONS_MAX] = {0}, help = 0; /* 1 after --help, returned when all parsed */
  if (n > MG_CLI_OPTIONS_MAX) {
    fprintf(stderr, "microga: %s: too many options (%d)\n", command ? command : "run", n);
    return -1;
  }
  optionTables(opts, n, longopts, shortopts);
  opterr = 0; /* the messages below instead of getopt's */
  optind = 0; /* glibc: start afresh, as each call parses a new argv */
  for (;;) {
    int at = optind > 0 ? optind : 1; /* the element getopt_long reads next */
    int c = getopt_long(argc, argv, shortopts, longopts, NULL);
    if (c == -1) break;
    const char *arg = at < argc ? argv[at] : "";
    int k = optionIndex(opts, n, c == '?' || c == ':' ? optopt : c);
    char typed[64];
    optionText(arg, c == '?' || c == ':' ? optopt : c, typed, sizeof typed);
    if (c == ':') {
      fprintf(stderr, "microga: %s needs a value\n", typed);
      return -1;
    }
    if (c == '?' && k >= 0 && !opts[k].value && strncmp(arg, "--", 2) == 0) {
      fprintf(stderr, "microga: %s takes no value\n", typed); /* --json=1 */
      return -1;
    }
    if (c == '?' || abbreviated(typed, c == 'h' ? "help" : opts[k].name)) {
      char hint[96] = "";
      if (c != '?') snprintf(hint, sizeof hint, "; did you mean --%s?", c == 'h' ? "help" : opts[k].name);
      const char *shown = c == '?' && strncmp(arg, "--", 2) != 0 ? typed : arg;
      if (command)
        fprintf(stderr, "microga: %s: unknown option '%s' (try microga %s --help%s)\n", command,
                shown, command, hint);
      else
        fprintf(stderr, "microga: unknown option '%s' (try --help%s)\n", shown, hint);
      return -1;
    }
    if (c == 'h') {
      help = 1;
      continue;
    }
    if (seen[k]++) {
      fprintf(stderr, "microga: %s given twice\n", typed);
      return -1;
    }
    if (!opts[k].value) {
      *opts[k].set = 1;
    } else if (optarg[0] == '\0') {
      fprintf(stderr, "microga: %s needs a value, not an empty string\n", typed);
      return -1;
    } else {
      *opts[k].value = optarg;
    }
  }
  if (optind < argc) {
    if (command)
      fprintf(stderr, "microga: %s: unexpected argument '%s' (try microga %s --help)\n", command,
              argv[optind], command);
    else
      fprintf(stderr, "microga: unexpected argument '%s' (try --help)\n", argv[optind]);
    return -1;
  }
  return help;
}

int mgCli_parseArgs(const char *command, int argc, char **argv, const mgCliOption *opts, int n,
                    void (*usage)(FILE *fp)) {
  int rc = parseOptions(command, argc, argv, opts, n);
  if (rc <= 0) return rc == 0 ? -1 : MG_EXIT_USAGE; /* the error is one line, as the run's */
  usage(stdout);
  return MG_EXIT_OK;
}

int mgCli_value(int argc, char **argv, int *i, const char **value) {
  if (*i + 1 >= argc) {
    fprintf(stderr, "microga: %s needs a value\n", argv[*i]);
    return -1;
  }
  *value = argv[++*i];
  return 0;
}

int mgCli_sameFile(const char *a, const char *b) {
  struct stat sa, sb;
  return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

int mgCli_checkNotInput(const char *command, const char *flag, const char *out,
                        const char *const inputs[][2], size_t n) {
  if (!out) return 0;
  for (size_t i = 0; i < n; i++)
    if (inputs[i][1] && inputs[i][1] != out && mgCli_sameFile(out, inputs[i][1])) {
      fprintf(stderr, "microga: %s: %s %s is the %s input; refusing to overwrite it\n", command,
              flag, out, inputs[i][0]);
      return -1;
    }
  return 0;
}

int mgCli_fail(const mgError *err) {
  fprintf(stderr, "microga: %s\n", err->msg[0] ? err->msg : "unknown error");
  return err->status ? err->status : MG_EXIT_RUNTIME;
}

int mgCli_loadWorldRobot(const char *name, const char *robot, mgWorld **world) {
  mgError err = {0};
  if (mgWorld_open(name, robot, world, &err) != 0) return mgCli_fail(&err);
  mgWorld_printWarnings(*world, stderr);
  return 0;
}

int mgCli_loadWorld(const char *name, mgWorld **world) {
  return mgCli_loadWorldRobot(name, NULL, world);
}

void mgCli_usage(FILE *fp) {
  fputs(
      "usage:\n"
      "  microga --world FILE [--seed N] [--jobs N] [--out DIR] [--generations N]\n"
      "          [--cycle N] [--moves N] [--goal X,Y] [--tolerance R] [--stop-at-goal]\n"
      "          [--algorithm microga|paper] [--restart diversity] [--export FORMAT]\n"
      "          [--robust K] [--spread-samples N] [--png] [--quiet]\n"
      "          [--robot model://NAME] [--calibration FILE]\n"
      "          (default: microga, the improved micro-GA, robust to the robot's spread\n"
      "          (--robust 16): until a sequential test accepts a plan on fresh samples,\n"
      "          at most 900 generations or 200 simulations a move, 12,000 simulations;\n"
      "          --robust 0: 450 generations, at most 4,500 evaluations;\n"
      "          paper: the paper's, 30 cycles x 10 generations)\n"
      "          --quiet: no progress on stderr and no summary on stdout\n"
      "  microga --resume RUN_DIR [--jobs N] [--quiet] [--png] [--export FORMAT]\n"
      "          [--spread-samples N]\n"
      "  microga world --world FILE [--robot model://NAME] [--json]\n"
      "  microga replay --world FILE (--chromosome FILE|BITS [--moves N] [--short-turns]\n"
      "          | --plan FILE) [--log FILE] [--png FILE [--size WxH]] [--json]\n"
      "          [--spread N [--spread-seed S] [--calibration FILE] [--jobs N]]\n"
      "          [--robot model://NAME]\n"
      "  microga eval --world FILE [--robot model://NAME] [--jobs N]\n"
      "          [--format chromosome|plan] [--moves N] [--short-turns]\n"
      "  microga export (--chromosome FILE|BITS | --plan FILE) --format FORMAT\n"
      "          [--calibration FILE] [--advance-percent P | --advance-speed CM_S]\n"
      "          [--turn-percent P] [--moves N] [--short-turns] [--world NAME]\n"
      "          [--seed N] [-o FILE]\n"
      "          FORMAT: text, json, arsdk, node-sumo, ros2, gazebo (with --world)\n"
      "  microga render --world FILE [--log FILE] -o FILE.png [--view top|perspective]\n"
      "          [--size WxH] [--goal X,Y] [--tolerance R]\n"
      "  microga batch --worlds W1,W2,... --seeds A-B[,C...] [--algorithms microga,paper]\n"
      "          --out DIR [--jobs N] [--quiet] [--expect FILE.csv] [--expect-reach N/M]\n"
      "          [run options]\n"
      "  microga SUBCOMMAND --help    that subcommand's options\n"
      "  microga --help | --version\n"
      "\n"
      "Exit status: 0 done, 1 runtime failure, 2 usage error, 3 bad input file,\n"
      "4 a changed result (batch --expect or --expect-reach).\n",
      fp);
}
