/* `microga eval --world W [--jobs N] [--format chromosome|plan]`: scores
 * candidates read from stdin through the forked pool, for driving processes
 * (baselines, scripts).
 *
 * Input: one candidate a line: a chromosome ('0'/'1', commas and spaces
 * ignored; exactly the default codec's 144 bits) or, with --format plan, a
 * plan with its commands separated by ';' ("turn 30; advance 20").
 * Output: one JSON object a line, in input order, for every input line:
 *   {"fitness":..,"distance_m":..,"collided":true|false,"final_x":..,
 *    "final_y":..,"final_yaw_deg":..,"sim_seconds":..,"reached":true|false}
 * plus "failure":"crash|exit|timeout|log|nan" when the simulation failed
 * (then fitness and distance_m are the worst value, the pose fields 0), or
 *   {"error":"stdin:LINE: message"}
 * for a line that does not parse (blank lines included); evaluation goes on.
 * Lines are read as they arrive and evaluated in batches of what is
 * already available (at most 64), and stdout is flushed after each batch,
 * so a process that writes one line and waits for its answer works.
 * Exit status 0 at end of input. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "microga/fitness.h"
#include "microga/pool.h"
#include "microga/rundir.h"

#define MG_EVAL_BATCH 64
#define MG_EVAL_LINE_MAX (1 << 20) /* bytes; a longer line is reported and skipped */

typedef struct LineReader {
  char *buf;
  size_t len, cap;
  int eof;
  int skipping; /* inside an over-long line: drop bytes up to its newline */
} LineReader;

typedef struct EvalLine {
  long number;       /* 1-based input line */
  int ok;            /* parsed: has a plan slot */
  char error[1100];  /* when !ok */
} EvalLine;

/* reads more input into the buffer (blocking); 0, or -1 on a read error */
static int fill(LineReader *r) {
  if (r->cap - r->len < 65536) {
    size_t cap = r->cap ? r->cap * 2 : 131072;
    char *nb = realloc(r->buf, cap);
    if (!nb) return -1;
    r->buf = nb;
    r->cap = cap;
  }
  ssize_t got;
  do got = read(STDIN_FILENO, r->buf + r->len, r->cap - r->len - 1);
  while (got < 0 && errno == EINTR);
  if (got < 0) return -1;
  if (got == 0) r->eof = 1;
  r->len += (size_t)got;
  return 0;
}

/* the next complete line already buffered (NUL-terminated, newline and a
 * CR before it removed), or NULL; *too_long is set for a dropped line */
static char *takeLine(LineReader *r, size_t *consumed, int *too_long) {
  *too_long = 0;
  char *nl = r->len ? memchr(r->buf, '\n', r->len) : NULL;
  if (!nl && r->eof && r->len > 0) {
    nl = r->buf + r->len; /* last line without a newline */
    r->buf[r->len] = '\0';
  }
  if (!nl) return NULL;
  *nl = '\0';
  *consumed = (size_t)(nl - r->buf) + (nl < r->buf + r->len ? 1 : 0);
  if (nl > r->buf && nl[-1] == '\r') nl[-1] = '\0';
  if (r->skipping) {
    r->skipping = 0;
    *too_long = 1;
  }
  return r->buf;
}

static void drop(LineReader *r, size_t n) {
  memmove(r->buf, r->buf + n, r->len - n);
  r->len -= n;
}

static void printResult(const mgEvaluation *ev) {
  printf("{\"fitness\":%.17g,\"distance_m\":%.17g,\"collided\":%s,\"final_x\":%.17g,"
         "\"final_y\":%.17g,\"final_yaw_deg\":%.17g,\"sim_seconds\":%.17g,\"reached\":%s",
         ev->fitness, ev->distance_m, ev->collided ? "true" : "false", ev->sim.final_pos[0],
         ev->sim.final_pos[1], ev->sim.final_rpy[2] * MG_DEG_PER_RAD, ev->sim.sim_seconds,
         ev->reached ? "true" : "false");
  if (ev->failure != MG_EVAL_OK) printf(",\"failure\":\"%s\"", mgEvalFailure_name(ev->failure));
  fputs("}\n", stdout);
}

static void printError(const char *msg) {
  fputs("{\"error\":", stdout);
  mgJson_string(stdout, msg);
  fputs("}\n", stdout);
}

static void usage(FILE *fp) {
  fputs("usage: microga eval --world FILE [--jobs N] [--format chromosome|plan]\n"
        "Reads one candidate a line from stdin (a 144-bit chromosome, or with\n"
        "--format plan commands separated by ';') and writes one JSON object a line.\n"
        "Exit status: 0 at end of input, 1 runtime failure, 2 usage error, 3 bad world file.\n",
        fp);
}

/* -1 to go on, or the exit status (after --help or a usage error) */
static int parseArgs(int argc, char **argv, const char **world, int *jobs, int *plan_format) {
  const char *jobs_text = NULL, *format = NULL;
  *world = NULL;
  *jobs = 0;
  *plan_format = 0;
  const mgCliOption opts[] = {
      {"world", 0, world, NULL}, {"jobs", 0, &jobs_text, NULL}, {"format", 0, &format, NULL}};
  int rc = mgCli_parseArgs("eval", argc, argv, opts, MG_CLI_NOPTS(opts), usage);
  if (rc >= 0) return rc;
  long n;
  if (jobs_text) {
    if (mgCli_parseLong("--jobs", jobs_text, 1, MG_POOL_JOBS_MAX, &n) != 0) return MG_EXIT_USAGE;
    *jobs = (int)n;
  }
  if (format && strcmp(format, "plan") == 0) {
    *plan_format = 1;
  } else if (format && strcmp(format, "chromosome") != 0) {
    fprintf(stderr, "microga: --format expects chromosome or plan, not '%s'\n", format);
    return MG_EXIT_USAGE;
  }
  if (!*world) {
    fprintf(stderr, "microga: eval: --world FILE is required\n");
    return MG_EXIT_USAGE;
  }
  return -1;
}

/* parses one input line into plan, or fills line->error */
static void parseLine(const char *text, const mgCodec *codec, int plan_format, EvalLine *line,
                      mgPlan *plan) {
  /* the parsers number lines within their text, which is one line here:
   * parse as "stdin" and renumber "stdin:1:" to the input line */
  const char *src = "stdin";
  mgError err = {0};
  line->ok = 0;
  if (plan_format) {
    if (mgPlan_parse(text, src, plan, &err) == 0) line->ok = 1;
  } else {
    static mgChromosome c; /* 2 kB; eval is single-threaded */
    if (mgChromosome_parse(text, src, &c, &err) == 0) {
      if (c.nbits != mgCodec_bits(codec)) {
        mgError_set(&err, MG_EXIT_INPUT, "%s:1: %d bits, expected %d", src, c.nbits,
                    mgCodec_bits(codec));
      } else {
        mgCodec_decode(codec, &c, plan);
        line->ok = 1;
      }
    }
  }
  if (line->ok) return;
  const char *msg = err.msg;
  if (strncmp(msg, "stdin:1:", 8) == 0) msg += 8;
  else if (strncmp(msg, "stdin:", 6) == 0) msg += 6;
  while (*msg == ' ') msg++;
  snprintf(line->error, sizeof line->error, "stdin:%ld: %s", line->number, msg);
}

int mgCli_eval(int argc, char **argv) {
  const char *world_name;
  int jobs, plan_format;
  int rc = parseArgs(argc, argv, &world_name, &jobs, &plan_format);
  if (rc >= 0) return rc;
  mgWorld *world = NULL;
  int status = mgCli_loadWorld(world_name, &world);
  if (status != 0) return status;

  mgCodec codec = mgCodec_default();
  mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m, 3.0,
                                   world->robot.bounding_radius_m);
  mgPoolDef pdef = mgPool_defaultDef();
  pdef.jobs = jobs;
  pdef.faults = getenv("MICROGA_TEST_FAULT");
  mgError err = {0};
  mgPool *pool = NULL;
  mgPlan *plans = malloc(sizeof *plans * MG_EVAL_BATCH);
  mgEvaluation *evs = malloc(sizeof *evs * MG_EVAL_BATCH);
  EvalLine *lines = malloc(sizeof *lines * MG_EVAL_BATCH);
  LineReader reader = {0};
  long number = 0;
  if (!plans || !evs || !lines) {
    status = mgCli_fail(&(mgError){MG_EXIT_RUNTIME, "out of memory"});
    goto done;
  }
  if (mgPool_create(world, &fit, &pdef, &pool, &err) != 0) {
    status = mgCli_fail(&err);
    goto done;
  }
  for (;;) {
    /* gather what is already buffered, reading only when nothing is */
    int n = 0, nplans = 0;
    while (n < MG_EVAL_BATCH) {
      size_t used;
      int too_long;
      char *text = takeLine(&reader, &used, &too_long);
      if (!text) {
        if (n > 0 || reader.eof) break;
        if (reader.len + 1 >= MG_EVAL_LINE_MAX) {
          reader.len = 0; /* drop the over-long line's start, remember to skip its rest */
          reader.skipping = 1;
        }
        if (fill(&reader) != 0) {
          status = mgCli_fail(&(mgError){MG_EXIT_RUNTIME, "stdin: read error"});
          goto done;
        }
        continue;
      }
      EvalLine *line = &lines[n++];
      line->number = ++number;
      if (too_long) {
        line->ok = 0;
        snprintf(line->error, sizeof line->error, "stdin:%ld: line longer than %d bytes",
                 line->number, MG_EVAL_LINE_MAX);
      } else {
        parseLine(text, &codec, plan_format, line, &plans[nplans]);
        if (line->ok) nplans++;
      }
      drop(&reader, used);
    }
    if (n == 0) break; /* end of input */
    if (nplans && mgPool_evaluate(pool, plans, nplans, evs, &err) != 0) {
      status = mgCli_fail(&err);
      goto done;
    }
    for (int i = 0, k = 0; i < n; i++)
      if (lines[i].ok)
        printResult(&evs[k++]);
      else
        printError(lines[i].error);
    if (fflush(stdout) != 0) {
      status = mgCli_fail(&(mgError){MG_EXIT_RUNTIME, "stdout: write failed"});
      goto done;
    }
  }
done:
  mgPool_free(pool);
  mgWorld_free(world);
  free(plans);
  free(evs);
  free(lines);
  free(reader.buf);
  return status;
}
