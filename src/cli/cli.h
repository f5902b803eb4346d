/* The command line: one entry point per subcommand, each in its own
 * cli_<command>.c. Each takes the arguments after the subcommand name
 * (argv[0] is the subcommand, or "microga" for the optimiser run) and
 * returns the process exit status; only main() calls exit(). */
#ifndef MICROGA_CLI_H
#define MICROGA_CLI_H

#include <stdint.h>

#include "microga/common.h"
#include "microga/run.h"
#include "microga/world.h"

int mgCli_run(int argc, char **argv);    /* microga --world FILE ... (cli_run.c) */
int mgCli_world(int argc, char **argv);  /* microga world --world FILE (cli_world.c) */
int mgCli_replay(int argc, char **argv); /* microga replay ... (cli_replay.c) */
int mgCli_eval(int argc, char **argv);   /* microga eval ... (cli_eval.c) */
int mgCli_export(int argc, char **argv); /* microga export ... (cli_export.c) */
int mgCli_render(int argc, char **argv); /* microga render ... (cli_render.c) */

/* shared helpers (cli_common.c); each prints "microga: <message>" to stderr
 * on failure and returns -1, so callers return MG_EXIT_USAGE */
int mgCli_parseLong(const char *flag, const char *text, long min, long max, long *out);
int mgCli_parseDouble(const char *flag, const char *text, double min, double max, double *out);
/* "X,Y" */
int mgCli_parseXY(const char *flag, const char *text, double xy[2]);
/* one option of a subcommand, for mgCli_parseArgs */
typedef struct mgCliOption {
  const char *name;   /* long name, without "--" */
  int short_name;     /* e.g. 'o' for -o, or 0 */
  const char **value; /* receives the option's value; NULL for a switch */
  int *set;           /* a switch (value NULL): set to 1 when given */
} mgCliOption;
#define MG_CLI_OPTIONS_MAX 32
#define MG_CLI_NOPTS(opts) ((int)(sizeof(opts) / sizeof((opts)[0])))

/* a seed: digits only, 0..UINT64_MAX; -1 (nothing printed) otherwise */
int mgCli_seedValue(const char *text, uint64_t *seed);
/* the same, printing why for flag */
int mgCli_parseSeed(const char *flag, const char *text, uint64_t *seed);

/* THE OPTIONS THAT DEFINE A RUN, shared by the optimiser run and batch, so
 * both take the same flags with the same ranges and refuse a bad value
 * before anything is made */
typedef struct mgCliRunArgs {
  const char *generations, *cycle, *moves, *goal, *tolerance, *restart, *robust; /* NULL: not given */
  const char *robot, *calibration;
  int stop_at_goal;
} mgCliRunArgs;
#define MG_CLI_RUN_ARGS 10 /* the options mgCli_runArgOptions writes */
/* the mgCliOption entries of a's flags into opts; returns how many */
int mgCli_runArgOptions(mgCliRunArgs *a, mgCliOption *opts);
/* the values given in a into o (mgRun_defaultOptions first); -1 after
 * printing why one is bad */
int mgCli_runArgs(const mgCliRunArgs *a, mgRunOptions *o);

/* Parses argv[1..] with getopt_long against opts[0..n) and --help/-h. Every
 * value is given as "--name VALUE" or "--name=VALUE" and may not be empty;
 * an option given twice, an abbreviated name and a stray argument are usage
 * errors (an abbreviation names the option it would have been); command
 * NULL is the optimiser run (messages without a subcommand). Returns -1
 * when the command goes on; otherwise the exit status
 * after printing usage on stdout (--help, MG_EXIT_OK) or a one-line error
 * on stderr (MG_EXIT_USAGE). */
int mgCli_parseArgs(const char *command, int argc, char **argv, const mgCliOption *opts, int n,
                    void (*usage)(FILE *fp));
/* the value after a flag, or an error when argv[i+1] is missing */
int mgCli_value(int argc, char **argv, int *i, const char **value);
/* 1 when both names exist and are the same file (device and inode), so an
 * output would overwrite that input */
int mgCli_sameFile(const char *a, const char *b);
/* 0, or -1 after "microga: COMMAND: FLAG OUT is the INPUT input; refusing
 * to overwrite it" on stderr when out (given as flag) is the same file as
 * one of inputs[0..n) ({flag, name}; a NULL name is not given) */
int mgCli_checkNotInput(const char *command, const char *flag, const char *out,
                        const char *const inputs[][2], size_t n);
/* prints err as "microga: <msg>" and returns its status (MG_EXIT_RUNTIME if unset) */
int mgCli_fail(const mgError *err);
/* resolves and loads --world; prints the error and returns its status, 0 on success */
int mgCli_loadWorld(const char *name, mgWorld **world);
/* mgCli_loadWorld, then --robot URI (NULL: the world's own robot) in place
 * of the world's robot, at the world's start pose (mgWorld_open) */
int mgCli_loadWorldRobot(const char *name, const char *robot, mgWorld **world);
/* export --format gazebo: the world with the plan as the robot's actor
 * trajectory, to out ("-" or NULL: stdout) (cli_export_gazebo.c) */
struct mgPlan;
int mgCli_exportGazebo(const char *world_name, const struct mgPlan *plan, const char *out);
/* usage text for --help */
void mgCli_usage(FILE *fp);

#endif
