/* microga export: writes a plan (or the plan a chromosome decodes to) as a
 * plan file, JSON, or a program for the real robot (see microga/export.h).
 *
 *   microga export (--chromosome FILE|BITS | --plan FILE) --format FORMAT
 *                  [--calibration FILE] [--advance-percent P | --advance-speed CM_S]
 *                  [--turn-percent P] [--moves N] [--world NAME] [--seed N] [-o FILE]
 *
 * --world and --seed only label the output (nothing is loaded or run). A
 * --chromosome value that names a readable file is read from it, anything
 * else is taken as the bits themselves. Output goes to stdout, or with -o
 * atomically to FILE. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "microga/calibration.h"
#include "microga/export.h"
#include "microga/plan.h"

static void exportUsage(FILE *fp) {
  fputs("usage: microga export (--chromosome FILE|BITS | --plan FILE) --format FORMAT\n"
        "         [--calibration FILE] [--advance-percent P | --advance-speed CM_S]\n"
        "         [--turn-percent P] [--moves N] [--short-turns] [--world NAME] [--seed N]\n"
        "         [-o FILE] (-o FILE is also --output FILE; -o - is stdout)\n"
        "A chromosome file's header line says how to decode it; for raw bits --moves N\n"
        "gives the moves and --short-turns decodes the turns the short way round, as a\n"
        "--robust run does (a flag contradicting a header is an error, exit 2).\n"
        "formats: text (.plan), json (.json), arsdk (ARSDK3 C, .c), node-sumo (JavaScript, .js),\n"
        "         ros2 (a Python rclpy node on geometry_msgs/Twist, .py),\n"
        "         gazebo (with --world: a copy of the world, the plan as the robot's actor)\n",
        fp);
}

typedef struct {
  const char *chromosome, *plan, *format, *calibration, *out, *world, *seed;
  long moves; /* 0: as many as the chromosome's bits hold */
  int short_turns; /* --short-turns: decode as a --robust run does */
  long advance_percent, turn_percent; /* 0 = the calibration's own */
  double advance_speed_cm_s;          /* 0 = not requested */
} ExportArgs;

/* parses the flags; returns -1 to go on, or the exit status (after --help
 * or a usage error) */
static int parseArgs(int argc, char **argv, ExportArgs *a) {
  const char *moves = NULL, *advance_percent = NULL, *turn_percent = NULL, *advance_speed = NULL;
  memset(a, 0, sizeof *a);
  const mgCliOption opts[] = {
      {"chromosome", 0, &a->chromosome, NULL},
      {"plan", 0, &a->plan, NULL},
      {"format", 0, &a->format, NULL},
      {"calibration", 0, &a->calibration, NULL},
      {"output", 'o', &a->out, NULL},
      {"world", 0, &a->world, NULL},
      {"seed", 0, &a->seed, NULL},
      {"moves", 0, &moves, NULL},
      {"advance-percent", 0, &advance_percent, NULL},
      {"turn-percent", 0, &turn_percent, NULL},
      {"advance-speed", 0, &advance_speed, NULL},
      {"short-turns", 0, NULL, &a->short_turns},
  };
  int rc = mgCli_parseArgs("export", argc, argv, opts, MG_CLI_NOPTS(opts), exportUsage);
  if (rc >= 0) return rc;
  mgCodec codec = mgCodec_default();
  if ((moves && mgCli_parseLong("--moves", moves, 1, mgCodec_maxMoves(&codec), &a->moves) != 0) ||
      (advance_percent &&
       mgCli_parseLong("--advance-percent", advance_percent, 1, 100, &a->advance_percent) != 0) ||
      (turn_percent &&
       mgCli_parseLong("--turn-percent", turn_percent, 1, 100, &a->turn_percent) != 0) ||
      (advance_speed &&
       mgCli_parseDouble("--advance-speed", advance_speed, 1e-6, 1e6, &a->advance_speed_cm_s) != 0))
    return MG_EXIT_USAGE;
  if ((a->chromosome != NULL) == (a->plan != NULL)) {
    fprintf(stderr, "microga: export needs exactly one of --chromosome or --plan\n");
    return MG_EXIT_USAGE;
  }
  if ((moves || a->short_turns) && !a->chromosome) {
    fprintf(stderr, "microga: export: --%s needs --chromosome\n", moves ? "moves" : "short-turns");
    return MG_EXIT_USAGE;
  }
  if (!a->format) {
    fprintf(stderr, "microga: export needs --format (text, json, arsdk, node-sumo or ros2)\n");
    return MG_EXIT_USAGE;
  }
  if (a->advance_percent && a->advance_speed_cm_s > 0) {
    fprintf(stderr, "microga: give --advance-percent or --advance-speed, not both\n");
    return MG_EXIT_USAGE;
  }
  return -1;
}

/* the plan from --plan, or decoded from --chromosome; chrom_text gets the bits */
static int loadPlan(const ExportArgs *a, mgPlan *plan, char *chrom_text, mgError *err) {
  if (a->plan) return mgPlan_read(a->plan, plan, err);
  mgCodec codec = mgCodec_default();
  static const char inline_src[] = "--chromosome";
  mgChromosome c;
  mgChromosomeHeader h = {0};
  int is_file = access(a->chromosome, R_OK) == 0;
  const char *src = is_file ? a->chromosome : inline_src;
  if (is_file && mgChromosome_readHeader(a->chromosome, &c, &h, err) != 0) return -1;
  if (!is_file && mgChromosome_parse(a->chromosome, inline_src, &c, err) != 0)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:1: '%.60s' is neither a readable file nor a string of 0/1 bits",
                       inline_src, a->chromosome);
  /* the file's header, else --moves N (or as many moves as the bits hold) */
  if (mgCodec_forChromosome(&codec, &h, (int)a->moves, a->short_turns, &c, src, err) != 0)
    return -1;
  mgCodec_decode(&codec, &c, plan);
  mgChromosome_format(&c, chrom_text);
  return 0;
}

/* the calibration: --calibration or the default, then any percent overrides */
static int loadCalibration(const ExportArgs *a, mgCalibration *cal, mgError *err) {
  if ((a->calibration ? mgCalibration_load(a->calibration, cal, err)
                      : mgCalibration_default(cal, err)) != 0)
    return -1;
  int advance = a->advance_percent ? (int)a->advance_percent : cal->advance_percent;
  int turn = a->turn_percent ? (int)a->turn_percent : cal->turn_percent;
  if (a->advance_speed_cm_s > 0) {
    double percent;
    if (mgCalibration_percentForSpeed(cal, a->advance_speed_cm_s, &percent, err) != 0)
      return -1;
    /* whole percents only: round up so the robot is at least that fast */
    advance = (int)ceil(percent - 1e-9);
    if (advance < 1) advance = 1;
  }
  return mgCalibration_usePercents(cal, advance, turn, err);
}

int mgCli_export(int argc, char **argv) {
  ExportArgs a;
  int rc = parseArgs(argc, argv, &a);
  if (rc >= 0) return rc;

  mgError err = {0};
  mgExportFormat fmt = MG_EXPORT_TEXT;
  /* gazebo is a world, not a program: it needs the world and a simulation */
  int gazebo = strcmp(a.format, "gazebo") == 0;
  if (!gazebo && mgExport_parseFormat(a.format, &fmt, &err) != 0) return mgCli_fail(&err);

  mgExportInfo info = mgExport_defaultInfo();
  info.world = a.world;
  if (a.seed) {
    char *end;
    errno = 0;
    unsigned long long s = strtoull(a.seed, &end, 10);
    if (a.seed[0] < '0' || a.seed[0] > '9' || *end != '\0' || errno == ERANGE) {
      fprintf(stderr, "microga: --seed expects a whole number >= 0, not '%s'\n", a.seed);
      return MG_EXIT_USAGE;
    }
    info.has_seed = 1;
    info.seed = (uint64_t)s;
  }

  const char *const inputs[][2] = {
      {"--chromosome", a.chromosome}, {"--plan", a.plan}, {"--calibration", a.calibration}};
  if (a.out && strcmp(a.out, "-") != 0 && mgCli_checkNotInput("export", "-o", a.out, inputs, 3) != 0)
    return MG_EXIT_USAGE;
  /* both are large; keep them off the stack */
  mgPlan *plan = malloc(sizeof *plan);
  char *chrom_text = malloc(MG_CHROM_MAX + 1);
  mgCalibration *cal = malloc(sizeof *cal);
  int status = MG_EXIT_OK;
  if (!plan || !chrom_text || !cal) {
    mgError_set(&err, MG_EXIT_RUNTIME, "out of memory");
    status = mgCli_fail(&err);
  } else if (gazebo) {
    status = loadPlan(&a, plan, chrom_text, &err) != 0 ? mgCli_fail(&err)
                                                      : mgCli_exportGazebo(a.world, plan, a.out);
  } else if (loadPlan(&a, plan, chrom_text, &err) != 0 ||
             (fmt != MG_EXPORT_TEXT && loadCalibration(&a, cal, &err) != 0)) {
    status = mgCli_fail(&err);
  } else {
    if (a.chromosome) info.chromosome = chrom_text;
    const mgCalibration *use = fmt == MG_EXPORT_TEXT ? NULL : cal;
    int wrc = a.out && strcmp(a.out, "-") != 0
                  ? mgExport_writeFile(fmt, plan, &info, use, a.out, &err)
                  : mgExport_write(fmt, plan, &info, use, stdout, &err);
    if (wrc != 0) status = mgCli_fail(&err);
  }
  free(plan);
  free(chrom_text);
  free(cal);
  return status;
}
