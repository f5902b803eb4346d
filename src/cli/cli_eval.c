/* `microga eval --world W [--jobs N] [--format chromosome|plan] [--moves N]
 * [--short-turns]`: scores candidates read from stdin through the forked
 * pool, for driving processes (baselines, scripts).
 *
 * Input: one candidate a line: a chromosome ('0'/'1', commas and spaces
 * ignored; exactly --moves N moves of 24 bits, default 6: 144 bits, its
 * turns decoded the short way round with --short-turns) or, with --format
 * plan, a plan with its commands separated by ';' ("turn 30; advance 20").
 * A header line as a run's best.chromosome begins with ("# microga
 * chromosome: moves 6, turns short") gives the codec of the lines after it.
 * Output: one JSON object a line, in input order, for every input line but
 * a header:
 *   {"fitness":..,"distance_m":..,"collided":true|false,"final_x":..,
 *    "final_y":..,"final_yaw_deg":..,"sim_seconds":..,"reached":true|false}
 * plus "failure":"crash|exit|timeout|log|nan" when the simulation failed
 * (then fitness and distance_m are the worst value, the pose fields 0), or
 *   {"error":"stdin:LINE: message"}
 * for a line that does not parse (blank lines included); evaluation goes on.
 * Lines are read as they arrive and evaluated in batches of what is
 * already available (at most 64), and stdout is flushed after each batch,
 * so a process that writes one line and waits for its answer works.
 * Every output line is valid UTF-8 JSON: bytes of an echoed input that are
 * not UTF-8 become U+FFFD, a line holding a NUL byte is an error.
 * Exit status 0 at end of input.
 *
 * Signals: SIGINT, SIGTERM, SIGHUP and SIGPIPE stay blocked from the
 * pool's creation to its end and are read from a signalfd, polled beside
 * stdin while eval waits for input and beside stdout while it writes
 * (output is written only when stdout takes it, so a full pipe cannot hold
 * a signal off); the pool notices them during a batch. Any of them ends
 * eval through the normal clean-up, which removes the pool's scratch
 * directory, with exit status 128 + signal and no message; a reader that
 * went away (EPIPE, as with `| head -1`) counts as SIGPIPE. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include "cli.h"
#include "microga/fitness.h"
#include "microga/pool.h"
#include "microga/rundir.h"
#include "microga/stop.h"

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
  int header;        /* a chromosome file's header line: no output */
  char error[1100];  /* when !ok */
} EvalLine;

/* how chromosome lines decode: the flags, then each header line's codec */
typedef struct EvalCodec {
  mgCodec codec;
  int moves_flag;    /* --moves N, else 0 */
  int short_flag;    /* --short-turns */
} EvalCodec;

/* the signals that end eval (see the top of this file): the stop signals
 * and SIGPIPE */
static void stopSignals(sigset_t *set) {
  mgStop_signals(set);
  sigaddset(set, SIGPIPE);
}

/* the stop signal waiting on sigfd (consumed), or 0 */
static int takeSignal(int sigfd) {
  struct signalfd_siginfo si;
  ssize_t got;
  do got = read(sigfd, &si, sizeof si);
  while (got < 0 && errno == EINTR);
  return got == (ssize_t)sizeof si ? (int)si.ssi_signo : 0;
}

/* waits until fd is ready for events or a stop signal arrives: 0 when fd
 * is ready, the signal when one came, -1 when poll fails */
static int waitFor(int fd, short events, int sigfd) {
  for (;;) {
    struct pollfd fds[2] = {{.fd = fd, .events = events}, {.fd = sigfd, .events = POLLIN}};
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (fds[1].revents & POLLIN) {
      int sig = takeSignal(sigfd);
      if (sig) return sig;
    }
    if (fds[0].revents) return 0;
  }
}

/* reads more input into the buffer, waiting for it or for a stop signal:
 * 0, the stop signal that came (*stopped), or -1 on a read error */
static int fill(LineReader *r, int sigfd, int *stopped) {
  if (r->cap - r->len < 65536) {
    size_t cap = r->cap ? r->cap * 2 : 131072;
    char *nb = realloc(r->buf, cap);
    if (!nb) return -1;
    r->buf = nb;
    r->cap = cap;
  }
  int ready = waitFor(STDIN_FILENO, POLLIN, sigfd);
  if (ready != 0) {
    *stopped = ready > 0 ? ready : 0;
    return -1;
  }
  ssize_t got;
  do got = read(STDIN_FILENO, r->buf + r->len, r->cap - r->len - 1);
  while (got < 0 && errno == EINTR);
  if (got < 0) return -1;
  if (got == 0) r->eof = 1;
  r->len += (size_t)got;
  return 0;
}

/* writes buf[0..n) to stdout as it takes it: 0, the stop signal that came
 * (*stopped; SIGPIPE for a reader that went away), or -1 on an error.
 * Pieces of at most PIPE_BUF bytes after POLLOUT never block on a pipe */
static int writeOut(const char *buf, size_t n, int sigfd, int *stopped) {
  while (n > 0) {
    int ready = waitFor(STDOUT_FILENO, POLLOUT, sigfd);
    if (ready != 0) {
      *stopped = ready > 0 ? ready : 0;
      return -1;
    }
    ssize_t put = write(STDOUT_FILENO, buf, n < PIPE_BUF ? n : PIPE_BUF);
    if (put < 0 && errno == EINTR) continue;
    if (put < 0 && errno == EPIPE) *stopped = SIGPIPE;
    if (put <= 0) return -1;
    buf += put;
    n -= (size_t)put;
  }
  return 0;
}

/* a JSON number; null for a value JSON cannot hold */
static void printNumber(FILE *out, const char *key, double v) {
  if (isfinite(v))
    fprintf(out, "\"%s\":%.17g", key, v);
  else
    fprintf(out, "\"%s\":null", key);
}

/* the next complete line already buffered (NUL-terminated, newline and a
 * CR before it removed), or NULL; *too_long is set for a dropped line and
 * *has_nul for a line holding a NUL byte (it would end the text early) */
static char *takeLine(LineReader *r, size_t *consumed, int *too_long, int *has_nul) {
  *too_long = 0;
  char *nl = r->len ? memchr(r->buf, '\n', r->len) : NULL;
  if (!nl && r->eof && r->len > 0) {
    nl = r->buf + r->len; /* last line without a newline */
    r->buf[r->len] = '\0';
  }
  if (!nl) return NULL;
  *has_nul = memchr(r->buf, '\0', (size_t)(nl - r->buf)) != NULL;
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

static void printResult(FILE *out, const mgEvaluation *ev) {
  fputc('{', out);
  printNumber(out, "fitness", ev->fitness);
  fputc(',', out);
  printNumber(out, "distance_m", ev->distance_m);
  fprintf(out, ",\"collided\":%s,", ev->collided ? "true" : "false");
  printNumber(out, "final_x", ev->sim.final_pos[0]);
  fputc(',', out);
  printNumber(out, "final_y", ev->sim.final_pos[1]);
  fputc(',', out);
  printNumber(out, "final_yaw_deg", ev->sim.final_rpy[2] * MG_DEG_PER_RAD);
  fputc(',', out);
  printNumber(out, "sim_seconds", ev->sim.sim_seconds);
  fprintf(out, ",\"reached\":%s", ev->reached ? "true" : "false");
  if (ev->failure != MG_EVAL_OK) fprintf(out, ",\"failure\":\"%s\"", mgEvalFailure_name(ev->failure));
  fputs("}\n", out);
}

static void printError(FILE *out, const char *msg) {
  fputs("{\"error\":", out);
  mgJson_string(out, msg);
  fputs("}\n", out);
}

static void usage(FILE *fp) {
  fputs("usage: microga eval --world FILE [--robot model://NAME] [--jobs N]\n"
        "                    [--format chromosome|plan] [--moves N] [--short-turns]\n"
        "Reads one candidate a line from stdin (a chromosome of --moves N moves, 24\n"
        "bits a move, default 6: 144 bits, its turns the short way round with\n"
        "--short-turns; or with --format plan commands separated by ';') and writes\n"
        "one JSON object a line. A chromosome file's header line gives the codec of\n"
        "the lines after it (no output line), so eval < run/best.chromosome works.\n"
        "--robot model://NAME puts that robot at the world's start in place of its own.\n"
        "Exit status: 0 at end of input, 1 runtime failure, 2 usage error, 3 bad world file.\n",
        fp);
}

/* -1 to go on, or the exit status (after --help or a usage error) */
static int parseArgs(int argc, char **argv, const char **world, const char **robot, int *jobs,
                     int *plan_format, EvalCodec *ec) {
  mgCodec *codec = &ec->codec;
  const char *jobs_text = NULL, *format = NULL, *moves = NULL;
  int short_turns = 0;
  *world = NULL;
  *robot = NULL;
  *jobs = 0;
  *plan_format = 0;
  const mgCliOption opts[] = {{"world", 0, world, NULL},
                              {"jobs", 0, &jobs_text, NULL},
                              {"format", 0, &format, NULL},
                              {"robot", 0, robot, NULL},
                              {"moves", 0, &moves, NULL},
                              {"short-turns", 0, NULL, &short_turns}};
  int rc = mgCli_parseArgs("eval", argc, argv, opts, MG_CLI_NOPTS(opts), usage);
  if (rc >= 0) return rc;
  long n;
  if (jobs_text) {
    if (mgCli_parseLong("--jobs", jobs_text, 1, MG_POOL_JOBS_MAX, &n) != 0) return MG_EXIT_USAGE;
    *jobs = (int)n;
  }
  if (moves) {
    if (mgCli_parseLong("--moves", moves, 1, mgCodec_maxMoves(codec), &n) != 0)
      return MG_EXIT_USAGE;
    codec->moves = ec->moves_flag = (int)n;
  }
  codec->short_turns = ec->short_flag = short_turns;
  if (format && strcmp(format, "plan") == 0) {
    *plan_format = 1;
    if (moves || short_turns) {
      fprintf(stderr, "microga: eval: --%s decodes chromosomes, not --format plan\n",
              moves ? "moves" : "short-turns");
      return MG_EXIT_USAGE;
    }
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

/* the outputs of one batch (lines[0..n), evs in order of the parsed ones)
 * written to stdout: 0, or what writeOut says */
static int writeBatch(const EvalLine *lines, int n, const mgEvaluation *evs, int sigfd,
                      int *stopped) {
  char *buf = NULL;
  size_t len = 0;
  FILE *out = open_memstream(&buf, &len);
  if (!out) return -1;
  for (int i = 0, k = 0; i < n; i++)
    if (lines[i].ok)
      printResult(out, &evs[k++]);
    else if (!lines[i].header)
      printError(out, lines[i].error);
  int rc = fclose(out) == 0 ? writeOut(buf, len, sigfd, stopped) : -1;
  free(buf);
  return rc;
}

/* a line that is a chromosome file's header (as a run's best.chromosome
 * begins): 1, and the codec of the lines after it, or an error line when
 * it is malformed or a flag contradicts it; 0 for any other line */
static int takeHeader(const char *text, EvalCodec *ec, EvalLine *line) {
  if (text[strspn(text, " \t")] != '#') return 0;
  static mgChromosome c; /* 2 kB; eval is single-threaded */
  mgChromosomeHeader h;
  mgError err = {0};
  mgCodec codec = ec->codec;
  if (mgChromosome_parseHeader(text, "stdin", &c, &h, &err) != 0 && !h.known &&
      strstr(err.msg, "header") == NULL)
    return 0; /* a plain comment: not a candidate, its error as before */
  line->ok = 0;
  if (h.known && mgCodec_applyHeader(&codec, &h, ec->moves_flag, ec->short_flag, "stdin", &err) == 0) {
    ec->codec = codec;
    line->header = 1;
    return 1;
  }
  /* the messages name stdin or its line 1: renumbered to the input line */
  const char *msg = strncmp(err.msg, "stdin:1: ", 9) == 0 ? err.msg + 9 : err.msg;
  snprintf(line->error, sizeof line->error, "stdin:%ld: %s", line->number, msg);
  return 1;
}

/* one input line into line (and plan when it parses); 1 when it is a plan to simulate */
static int takeInput(const char *text, int too_long, int has_nul, EvalCodec *ec,
                     int plan_format, EvalLine *line, mgPlan *plan) {
  const mgCodec *codec = &ec->codec;
  line->header = 0;
  if (too_long) {
    line->ok = 0;
    snprintf(line->error, sizeof line->error, "stdin:%ld: line longer than %d bytes",
             line->number, MG_EVAL_LINE_MAX);
    return 0;
  }
  if (has_nul) {
    line->ok = 0;
    snprintf(line->error, sizeof line->error, "stdin:%ld: a NUL byte in the line", line->number);
    return 0;
  }
  if (!plan_format && takeHeader(text, ec, line)) return 0;
  parseLine(text, codec, plan_format, line, plan);
  return line->ok != 0;
}

int mgCli_eval(int argc, char **argv) {
  const char *world_name, *robot;
  int jobs, plan_format;
  EvalCodec codec = {mgCodec_default(), 0, 0};
  int rc = parseArgs(argc, argv, &world_name, &robot, &jobs, &plan_format, &codec);
  if (rc >= 0) return rc;
  mgWorld *world = NULL;
  int status = mgCli_loadWorldRobot(world_name, robot, &world);
  if (status != 0) return status;

  mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m,
                                   MG_FITNESS_COLLISION_PENALTY_RADII, world->robot.bounding_radius_m);
  mgPoolDef pdef = mgPool_defaultDef();
  pdef.jobs = jobs;
  pdef.faults = getenv("MICROGA_TEST_FAULT");
  pdef.all_failed_min = 0; /* each plan's failure is its own line of the output */
  mgError err = {0};
  mgPool *pool = NULL;
  mgPlan *plans = malloc(sizeof *plans * MG_EVAL_BATCH);
  mgEvaluation *evs = malloc(sizeof *evs * MG_EVAL_BATCH);
  EvalLine *lines = malloc(sizeof *lines * MG_EVAL_BATCH);
  LineReader reader = {0};
  long number = 0;
  int stopped = 0;
  /* from here on a stop signal must not end the process before the pool's
   * scratch directory is removed: blocked, and read from sigfd */
  sigset_t stop, old;
  stopSignals(&stop);
  sigprocmask(SIG_BLOCK, &stop, &old);
  int sigfd = signalfd(-1, &stop, SFD_NONBLOCK | SFD_CLOEXEC);
  if (!plans || !evs || !lines) {
    status = mgCli_fail(&(mgError){MG_EXIT_RUNTIME, "out of memory"});
    goto done;
  }
  if (sigfd < 0) {
    status = mgCli_fail(&(mgError){MG_EXIT_RUNTIME, "signalfd failed"});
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
      int too_long, has_nul;
      char *text = takeLine(&reader, &used, &too_long, &has_nul);
      if (!text) {
        if (n > 0 || reader.eof) break;
        if (reader.len + 1 >= MG_EVAL_LINE_MAX) {
          reader.len = 0; /* drop the over-long line's start, remember to skip its rest */
          reader.skipping = 1;
        }
        if (fill(&reader, sigfd, &stopped) != 0) {
          if (!stopped) status = mgCli_fail(&(mgError){MG_EXIT_RUNTIME, "stdin: read error"});
          goto done;
        }
        continue;
      }
      EvalLine *line = &lines[n++];
      line->number = ++number;
      nplans += takeInput(text, too_long, has_nul, &codec, plan_format, line, &plans[nplans]);
      drop(&reader, used);
    }
    if (n == 0) break; /* end of input */
    if (nplans && mgPool_evaluate(pool, plans, nplans, evs, &err) != 0) {
      if (!(stopped = mgPool_stopSignal(pool))) status = mgCli_fail(&err);
      goto done;
    }
    if (writeBatch(lines, n, evs, sigfd, &stopped) != 0) {
      if (!stopped) status = mgCli_fail(&(mgError){MG_EXIT_RUNTIME, "stdout: write failed"});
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
  /* what is still pending is consumed, so restoring the mask cannot end
   * the process by a signal after the status is decided */
  if (sigfd >= 0) {
    while (takeSignal(sigfd) != 0) {
    }
    close(sigfd);
  }
  mgStop_restore(&old);
  return stopped ? 128 + stopped : status;
}
