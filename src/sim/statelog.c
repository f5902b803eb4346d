/* State log writer and reader.
 *
 * One text file per simulation, lines ending in '\n', fields separated by
 * single spaces, every number printed with %.17g so it reads back to the
 * same double. Units: seconds, metres, radians.
 *
 *   # microga statelog 1                 <- always the first line; 1 = version
 *   # world worlds/maze2.world           <- the world file (rest of the line)
 *   # plan turn 10; advance 20; ...      <- the plan, commands joined by "; "
 *   # step_s 0.002                       <- physics step
 *   # record_period 10                   <- steps between records
 *   # fields t x y z roll pitch yaw      <- any other '#' header line is a comment
 *   0 0 0 0 0 0 0                        <- record: t x y z roll pitch yaw
 *   0.02 0.0011 ... 0.0003               <- (robot model frame origin in the world)
 *   1.204 0.45 0.001 ... 0.0002 contact  <- a record taken while touching an obstacle
 *   contact 1.198 0.4412 0.0012 0.000131 <- contact event: t x y z (first and later)
 *   final 3.5 x y z roll pitch yaw collided contact_t cx cy cz stopped tipped
 *
 * The final record is always the last line and carries the whole
 * mgSimResult: sim_seconds, the final pose (6), collided (0|1), the time and
 * position of the first contact (4; zeros when collided is 0),
 * stopped_at_contact (0|1) and tipped (0|1) -- 14 fields after "final".
 *
 * Header lines come before any record. Records and contact events may
 * interleave; their times never decrease. The reader rejects, with
 * "file:line: message" and MG_EXIT_INPUT: a missing or wrong version line,
 * a header line after data, a record with other than 7 numbers (plus the
 * optional word "contact"), a token that is not a finite number or exceeds
 * 1e6 in magnitude (a subnormal is a number), time going
 * backwards, a missing final record, a last line without its newline, and
 * anything at all after the final record. Lines may end in "\r\n". */
#include "microga/statelog.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* a log at every 1 ms step for a minute of motion is ~10 MB; far more is not a log */
#define MG_STATELOG_FILE_MAX ((size_t)512 << 20)
#define MG_STATELOG_MAGIC "# microga statelog "
#define MG_FINAL_FIELDS 14
#define MG_LINE_TOKENS_MAX 24
/* no time (s), position (m) or angle (rad) of a simulation comes near this;
 * a larger value is a damaged or foreign log, not one to draw or score */
#define MG_STATELOG_VALUE_LIMIT 1.0e6

/* ---------------------------------------------------------------- writer */

/* header text must stay on its line: newlines and other control characters become spaces */
static void writeSanitised(FILE *fp, const char *s) {
  for (; *s; s++) fputc((unsigned char)*s < 0x20 ? ' ' : *s, fp);
}

static int writeFailed(mgStatelogWriter *w, mgError *err) {
  if (ferror(w->fp)) return mgError_set(err, MG_EXIT_RUNTIME, "state log: write failed");
  return 0;
}

int mgStatelog_begin(mgStatelogWriter *w, FILE *fp, const mgLogHeader *h, mgError *err) {
  if (!fp) return mgError_set(err, MG_EXIT_RUNTIME, "state log: no output stream");
  w->fp = fp;
  w->records = 0;
  w->begun = 1;
  fprintf(fp, MG_STATELOG_MAGIC "%d\n", MG_STATELOG_VERSION);
  fputs("# world ", fp);
  writeSanitised(fp, h->world);
  fputs("\n# plan ", fp);
  writeSanitised(fp, h->plan);
  /* a period below 1 means every step; the reader accepts nothing less */
  fprintf(fp, "\n# step_s %.17g\n# record_period %d\n", h->step_s,
          h->record_period > 1 ? h->record_period : 1);
  fputs("# fields t x y z roll pitch yaw\n", fp);
  return writeFailed(w, err);
}

int mgStatelog_record(mgStatelogWriter *w, const mgLogRecord *r, mgError *err) {
  fprintf(w->fp, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g%s\n", r->t_s, r->pos[0], r->pos[1],
          r->pos[2], r->rpy[0], r->rpy[1], r->rpy[2], r->contact ? " contact" : "");
  w->records++;
  return writeFailed(w, err);
}

int mgStatelog_contact(mgStatelogWriter *w, double t_s, const double pos[3], mgError *err) {
  fprintf(w->fp, "contact %.17g %.17g %.17g %.17g\n", t_s, pos[0], pos[1], pos[2]);
  return writeFailed(w, err);
}

int mgStatelog_end(mgStatelogWriter *w, const mgSimResult *res, mgError *err) {
  fprintf(w->fp,
          "final %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %.17g %.17g %.17g %.17g %d %d\n",
          res->sim_seconds, res->final_pos[0], res->final_pos[1], res->final_pos[2],
          res->final_rpy[0], res->final_rpy[1], res->final_rpy[2], res->collided ? 1 : 0,
          res->contact_t_s, res->contact_pos[0], res->contact_pos[1], res->contact_pos[2],
          res->stopped_at_contact ? 1 : 0, res->tipped ? 1 : 0);
  if (fflush(w->fp) != 0) return mgError_set(err, MG_EXIT_RUNTIME, "state log: write failed");
  return writeFailed(w, err);
}

/* ---------------------------------------------------------------- reader */

typedef struct mgLogParser {
  const char *path;
  int line;
  mgError *err;
} mgLogParser;

static int parseFail(const mgLogParser *p, const char *what) {
  return mgError_set(p->err, MG_EXIT_INPUT, "%s:%d: %s", p->path, p->line, what);
}

/* a whole token as a finite double within MG_STATELOG_VALUE_LIMIT; an
 * underflow (ERANGE with a subnormal or zero result, as %.17g writes for
 * a subnormal) is a number, an overflow is not */
static int parseNumber(const mgLogParser *p, const char *tok, double *out) {
  char *end;
  char msg[160];
  errno = 0;
  double v = strtod(tok, &end);
  if (end == tok || *end != '\0' || !isfinite(v) || (errno == ERANGE && fabs(v) > 1.0)) {
    snprintf(msg, sizeof msg, "'%.60s' is not a finite number", tok);
    return parseFail(p, msg);
  }
  if (fabs(v) > MG_STATELOG_VALUE_LIMIT) {
    snprintf(msg, sizeof msg, "'%.60s' is out of range (limit %g)", tok, MG_STATELOG_VALUE_LIMIT);
    return parseFail(p, msg);
  }
  *out = v;
  return 0;
}

static int parseFlag(const mgLogParser *p, const char *tok, int *out) {
  if (strcmp(tok, "0") == 0 || strcmp(tok, "1") == 0) {
    *out = tok[0] == '1';
    return 0;
  }
  char msg[160];
  snprintf(msg, sizeof msg, "'%.60s' is not a flag (0 or 1)", tok);
  return parseFail(p, msg);
}

/* splits line (modified in place) at spaces and tabs; returns the token count,
 * or MG_LINE_TOKENS_MAX + 1 when there are too many */
static int tokenize(char *line, char **tok) {
  int n = 0;
  char *save = NULL;
  for (char *t = strtok_r(line, " \t\r", &save); t; t = strtok_r(NULL, " \t\r", &save)) {
    if (n == MG_LINE_TOKENS_MAX) return MG_LINE_TOKENS_MAX + 1;
    tok[n++] = t;
  }
  return n;
}

static int parseHeader(const mgLogParser *p, const char *line, mgLogHeader *h) {
  const char *v;
  if (strncmp(line, "# world ", 8) == 0) {
    snprintf(h->world, sizeof h->world, "%s", line + 8);
  } else if (strncmp(line, "# plan ", 7) == 0) {
    snprintf(h->plan, sizeof h->plan, "%s", line + 7);
  } else if (strncmp(line, "# step_s ", 9) == 0) {
    v = line + 9;
    if (parseNumber(p, v, &h->step_s) != 0) return -1;
    if (!(h->step_s > 0)) return parseFail(p, "step_s must be positive");
  } else if (strncmp(line, "# record_period ", 16) == 0) {
    double d = 0;
    v = line + 16;
    if (parseNumber(p, v, &d) != 0) return -1;
    if (d < 1 || d > 1e9 || d != floor(d)) return parseFail(p, "record_period must be a whole number >= 1");
    h->record_period = (int)d;
  }
  /* any other '#' line is a comment */
  return 0;
}

static int growRecords(mgLog *log, int *cap, const mgLogParser *p) {
  if (log->nrecords < *cap) return 0;
  int ncap = *cap ? *cap * 2 : 256;
  mgLogRecord *nr = realloc(log->records, (size_t)ncap * sizeof *nr);
  if (!nr) return mgError_set(p->err, MG_EXIT_RUNTIME, "out of memory");
  log->records = nr;
  *cap = ncap;
  return 0;
}

static int growContacts(mgLog *log, int *cap, const mgLogParser *p) {
  if (log->ncontacts < *cap) return 0;
  int ncap = *cap ? *cap * 2 : 16;
  double(*nc)[4] = realloc(log->contacts, (size_t)ncap * sizeof *nc);
  if (!nc) return mgError_set(p->err, MG_EXIT_RUNTIME, "out of memory");
  log->contacts = nc;
  *cap = ncap;
  return 0;
}

static int parseFinal(const mgLogParser *p, char **tok, int n, mgSimResult *r) {
  if (n != MG_FINAL_FIELDS + 1) {
    char msg[96];
    snprintf(msg, sizeof msg, "final record has %d fields, expected %d", n - 1, MG_FINAL_FIELDS);
    return parseFail(p, msg);
  }
  double *num[] = {&r->sim_seconds,    &r->final_pos[0],   &r->final_pos[1], &r->final_pos[2],
                   &r->final_rpy[0],   &r->final_rpy[1],   &r->final_rpy[2], NULL,
                   &r->contact_t_s,    &r->contact_pos[0], &r->contact_pos[1],
                   &r->contact_pos[2]};
  for (int i = 0; i < 12; i++) {
    if (i == 7) {
      if (parseFlag(p, tok[1 + i], &r->collided) != 0) return -1;
    } else if (parseNumber(p, tok[1 + i], num[i]) != 0) {
      return -1;
    }
  }
  if (parseFlag(p, tok[13], &r->stopped_at_contact) != 0) return -1;
  if (parseFlag(p, tok[14], &r->tipped) != 0) return -1;
  if (r->sim_seconds < 0) return parseFail(p, "final record: negative sim_seconds");
  return 0;
}

/* parses text (NUL-terminated, len bytes); stores records and contacts when keep */
static int parseLog(char *text, size_t len, const char *path, int keep, mgLog *log, mgError *err) {
  mgLogParser p = {path, 0, err};
  int rcap = 0, ccap = 0, have_final = 0, in_data = 0;
  double last_t = -INFINITY;
  if (strlen(text) != len) {
    /* report the line of the first NUL byte */
    p.line = 1;
    for (const char *c = text; *c; c++) p.line += *c == '\n';
    return parseFail(&p, "NUL byte in state log");
  }
  if (len == 0) {
    p.line = 1;
    return parseFail(&p, "empty state log");
  }
  char *line = text;
  while (*line) {
    p.line++;
    char *nl = strchr(line, '\n');
    if (!nl) return parseFail(&p, "last line is not terminated (truncated log)");
    *nl = '\0';
    if (nl > line && nl[-1] == '\r') nl[-1] = '\0'; /* a log that went through CRLF tools */
    if (have_final) return parseFail(&p, "text after the final record");
    if (p.line == 1) {
      size_t m = strlen(MG_STATELOG_MAGIC);
      double v = 0;
      if (strncmp(line, MG_STATELOG_MAGIC, m) != 0)
        return parseFail(&p, "not a microga state log (no '" MG_STATELOG_MAGIC "N' line)");
      if (parseNumber(&p, line + m, &v) != 0) return -1;
      if (v != MG_STATELOG_VERSION) return parseFail(&p, "unsupported state log version");
      log->header.version = (int)v;
    } else if (line[0] == '#') {
      if (in_data) return parseFail(&p, "header line after the first record");
      if (parseHeader(&p, line, &log->header) != 0) return -1;
    } else {
      char *tok[MG_LINE_TOKENS_MAX];
      int n = tokenize(line, tok);
      in_data = 1;
      if (n == 0) return parseFail(&p, "blank line in state log");
      if (strcmp(tok[0], "final") == 0) {
        if (parseFinal(&p, tok, n, &log->result) != 0) return -1;
        if (log->result.sim_seconds < last_t) return parseFail(&p, "final time before the last record");
        have_final = 1;
      } else if (strcmp(tok[0], "contact") == 0) {
        double c[4];
        if (n != 5) return parseFail(&p, "contact event needs 4 numbers: t x y z");
        for (int i = 0; i < 4; i++)
          if (parseNumber(&p, tok[1 + i], &c[i]) != 0) return -1;
        if (c[0] < last_t) return parseFail(&p, "time goes backwards");
        last_t = c[0];
        if (keep) {
          if (growContacts(log, &ccap, &p) != 0) return -1;
          memcpy(log->contacts[log->ncontacts++], c, sizeof c);
        }
      } else {
        mgLogRecord r = {0};
        double v[7];
        if (n == 8 && strcmp(tok[7], "contact") == 0) {
          r.contact = 1;
          n = 7;
        }
        if (n != 7) {
          char msg[96];
          snprintf(msg, sizeof msg, "record has %d fields, expected 7 (t x y z roll pitch yaw)",
                   n > MG_LINE_TOKENS_MAX ? MG_LINE_TOKENS_MAX : n);
          return parseFail(&p, msg);
        }
        for (int i = 0; i < 7; i++)
          if (parseNumber(&p, tok[i], &v[i]) != 0) return -1;
        if (v[0] < last_t) return parseFail(&p, "time goes backwards");
        last_t = v[0];
        if (keep) {
          r.t_s = v[0];
          memcpy(r.pos, v + 1, sizeof r.pos);
          memcpy(r.rpy, v + 4, sizeof r.rpy);
          if (growRecords(log, &rcap, &p) != 0) return -1;
          log->records[log->nrecords++] = r;
        }
      }
    }
    line = nl + 1;
  }
  if (!have_final) {
    p.line++;
    return parseFail(&p, "no final record (truncated log)");
  }
  return 0;
}

int mgStatelog_read(const char *path, mgLog *log, mgError *err) {
  char *text;
  size_t len;
  memset(log, 0, sizeof *log);
  if (mgFile_read(path, MG_STATELOG_FILE_MAX, &text, &len, err) != 0) return -1;
  int rc = parseLog(text, len, path, 1, log, err);
  free(text);
  if (rc != 0) mgLog_free(log);
  return rc;
}

int mgStatelog_readResult(const char *path, mgSimResult *res, mgError *err) {
  char *text;
  size_t len;
  mgLog log;
  memset(&log, 0, sizeof log);
  if (mgFile_read(path, MG_STATELOG_FILE_MAX, &text, &len, err) != 0) return -1;
  int rc = parseLog(text, len, path, 0, &log, err);
  free(text);
  if (rc == 0) *res = log.result;
  return rc;
}

void mgLog_free(mgLog *log) {
  free(log->records);
  free(log->contacts);
  log->records = NULL;
  log->contacts = NULL;
  log->nrecords = 0;
  log->ncontacts = 0;
}
