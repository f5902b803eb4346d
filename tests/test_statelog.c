/* State log: a written log reads back bit for bit, and every kind of
 * truncated or garbled log is rejected with "file:line:" and status 3. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "microga/statelog.h"

static char dir[256];

static void pathIn(char *buf, size_t n, const char *name) { snprintf(buf, n, "%s/%s", dir, name); }

static void writeText(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  ENSURE(fp != NULL);
  fputs(text, fp);
  ENSURE(fclose(fp) == 0);
}

static char *readText(const char *path) {
  FILE *fp = fopen(path, "rb");
  ENSURE(fp != NULL);
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, fp);
  buf[n] = '\0';
  fclose(fp);
  return buf;
}

static mgSimResult sampleResult(void) {
  mgSimResult r = {.final_pos = {1.0 / 3.0, -2.0 / 7.0, 0.0000123456789012345},
                   .final_rpy = {1e-17, -0.1, 3.141592653589793},
                   .collided = 1,
                   .contact_t_s = 2.25,
                   .contact_pos = {0.4912345678901234, 0.1, -1e-300},
                   .sim_seconds = 7.123456789012345,
                   .stopped_at_contact = 0,
                   .tipped = 1};
  return r;
}

/* exact equality of every field (memcmp would compare padding) */
static int sameResult(const mgSimResult *a, const mgSimResult *b) {
  for (int i = 0; i < 3; i++)
    if (a->final_pos[i] != b->final_pos[i] || a->final_rpy[i] != b->final_rpy[i] ||
        a->contact_pos[i] != b->contact_pos[i])
      return 0;
  return a->collided == b->collided && a->contact_t_s == b->contact_t_s &&
         a->sim_seconds == b->sim_seconds && a->stopped_at_contact == b->stopped_at_contact &&
         a->tipped == b->tipped;
}

/* writes a small log: 3 records (one in contact), one contact event, the final record */
static void writeSample(const char *path) {
  FILE *fp = fopen(path, "w");
  ENSURE(fp != NULL);
  mgStatelogWriter w = {0};
  mgLogHeader h = {.version = MG_STATELOG_VERSION, .step_s = 0.002, .record_period = 10};
  snprintf(h.world, sizeof h.world, "worlds/maze2.world");
  snprintf(h.plan, sizeof h.plan, "turn 10; advance\n20");
  mgError err = {0};
  ENSURE(mgStatelog_begin(&w, fp, &h, &err) == 0);
  ENSURE(w.begun == 1);
  for (int i = 0; i < 3; i++) {
    mgLogRecord r = {.t_s = 0.02 * i,
                     .pos = {0.1 * i + 1.0 / 3.0, -0.7 / (i + 1), 0.0},
                     .rpy = {0, 0.001 * i, 2.0 / 3.0 * i},
                     .contact = i == 2};
    ENSURE(mgStatelog_record(&w, &r, &err) == 0);
  }
  double cp[3] = {0.4912345678901234, 0.1, -1e-300};
  ENSURE(mgStatelog_contact(&w, 0.5, cp, &err) == 0);
  mgSimResult res = sampleResult();
  ENSURE(mgStatelog_end(&w, &res, &err) == 0);
  ENSURE(w.records == 3);
  ENSURE(fclose(fp) == 0);
}

static void testRoundTrip(void) {
  char path[512];
  pathIn(path, sizeof path, "good.log");
  writeSample(path);
  mgLog log;
  mgError err = {0};
  ENSURE(mgStatelog_read(path, &log, &err) == 0);
  ENSURE(log.header.version == 1);
  ENSURE(strcmp(log.header.world, "worlds/maze2.world") == 0);
  ENSURE(strcmp(log.header.plan, "turn 10; advance 20") == 0); /* the newline became a space */
  ENSURE(log.header.step_s == 0.002);
  ENSURE(log.header.record_period == 10);
  ENSURE(log.nrecords == 3);
  for (int i = 0; i < 3; i++) {
    ENSURE(log.records[i].t_s == 0.02 * i);
    ENSURE(log.records[i].pos[0] == 0.1 * i + 1.0 / 3.0);
    ENSURE(log.records[i].pos[1] == -0.7 / (i + 1));
    ENSURE(log.records[i].rpy[2] == 2.0 / 3.0 * i);
    ENSURE(log.records[i].contact == (i == 2));
  }
  ENSURE(log.ncontacts == 1);
  ENSURE(log.contacts[0][0] == 0.5 && log.contacts[0][1] == 0.4912345678901234);
  ENSURE(log.contacts[0][3] == -1e-300);
  mgSimResult want = sampleResult();
  ENSURE(sameResult(&log.result, &want));
  mgLog_free(&log);
  ENSURE(log.records == NULL && log.nrecords == 0);

  mgSimResult only;
  ENSURE(mgStatelog_readResult(path, &only, &err) == 0);
  ENSURE(sameResult(&only, &want));
}

/* the good log with its text edited: replace the first `from` by `to` */
static void expectRejected(const char *name, const char *from, const char *to, int line,
                           const char *words) {
  char good[512], bad[512];
  pathIn(good, sizeof good, "good.log");
  pathIn(bad, sizeof bad, name);
  char *text = readText(good);
  char edited[1 << 16];
  char *at = from ? strstr(text, from) : NULL;
  if (from && !at) fprintf(stderr, "%s: no '%s' in the sample\n", name, from);
  ENSURE(from == NULL || at != NULL);
  if (at) {
    snprintf(edited, sizeof edited, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
  } else {
    snprintf(edited, sizeof edited, "%s", to);
  }
  writeText(bad, edited);

  mgLog log;
  mgSimResult res;
  mgError err = {0}, err2 = {0};
  ENSURE(mgStatelog_read(bad, &log, &err) == -1);
  ENSURE(log.records == NULL && log.contacts == NULL);
  ENSURE(mgStatelog_readResult(bad, &res, &err2) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && err2.status == MG_EXIT_INPUT);
  ENSURE(strcmp(err.msg, err2.msg) == 0);
  char where[600];
  snprintf(where, sizeof where, "%s:%d: ", bad, line);
  if (strncmp(err.msg, where, strlen(where)) != 0 || !strstr(err.msg, words)) {
    fprintf(stderr, "%s: got '%s', wanted '%s...%s'\n", name, err.msg, where, words);
    exit(1);
  }
}

/* a subnormal written by the writer's own %.17g reads back exactly, and the
 * same log with CRLF line ends reads as the LF one */
static void testSubnormalAndCrlf(const char *good) {
  char path[512];
  pathIn(path, sizeof path, "subnormal.log");
  FILE *fp = fopen(path, "w");
  ENSURE(fp != NULL);
  mgStatelogWriter w = {0};
  mgLogHeader h = {.version = MG_STATELOG_VERSION, .step_s = 0.002, .record_period = 1};
  mgError err = {0};
  ENSURE(mgStatelog_begin(&w, fp, &h, &err) == 0);
  mgSimResult res = sampleResult();
  res.final_pos[2] = 4.9406564584124654e-324; /* the smallest subnormal */
  res.final_rpy[0] = -2.2250738585072009e-308;
  ENSURE(mgStatelog_end(&w, &res, &err) == 0);
  ENSURE(fclose(fp) == 0);
  mgSimResult back;
  ENSURE(mgStatelog_readResult(path, &back, &err) == 0);
  ENSURE(sameResult(&back, &res));

  const char *text = readText(good);
  static char crlf[1 << 17];
  size_t at = 0;
  for (const char *c = text; *c && at + 2 < sizeof crlf; c++) {
    if (*c == '\n') crlf[at++] = '\r';
    crlf[at++] = *c;
  }
  crlf[at] = '\0';
  pathIn(path, sizeof path, "crlf.log");
  writeText(path, crlf);
  mgLog a, b;
  ENSURE(mgStatelog_read(good, &a, &err) == 0);
  if (mgStatelog_read(path, &b, &err) != 0) {
    fprintf(stderr, "crlf: %s\n", err.msg);
    exit(1);
  }
  ENSURE(strcmp(a.header.world, b.header.world) == 0 && strcmp(a.header.plan, b.header.plan) == 0);
  ENSURE(a.header.step_s == b.header.step_s && a.nrecords == b.nrecords);
  ENSURE(a.records[2].pos[0] == b.records[2].pos[0] && sameResult(&a.result, &b.result));
  mgLog_free(&a);
  mgLog_free(&b);
}

int main(void) {
  const char *tmp = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/mg-statelog-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  ENSURE(mkdtemp(dir) != NULL);
  testRoundTrip();

  /* the sample's lines: 1-6 header, 7-9 records, 10 contact, 11 final */
  char good[512];
  pathIn(good, sizeof good, "good.log");
  const char *all = readText(good);
  const char *final = strstr(all, "final ");
  ENSURE(final != NULL);
  char final_line[512];
  snprintf(final_line, sizeof final_line, "%s", final);

  expectRejected("truncated.log", final_line, "", 11, "no final record");
  expectRejected("cut.log", final_line, "final 7.12 0.3", 11, "not terminated");
  expectRejected("fields.log", "final 7.", "final 1 7.", 11, "final record has 15 fields");
  expectRejected("badnum.log", "0.02 ", "0.0x2 ", 8, "not a finite number");
  expectRejected("nan.log", "0.02 ", "nan ", 8, "not a finite number");
  expectRejected("inf.log", "contact 0.5 ", "contact inf ", 10, "'inf' is not a finite number");
  expectRejected("nan0.log", "0 0.3333", "nan 0.3333", 7, "'nan' is not a finite number");
  expectRejected("recfields.log", "0.02 ", "0.02 1 ", 8, "record has 8 fields");
  expectRejected("short.log", "0.02 ", "", 8, "record has 6 fields");
  {
    /* text after the final record */
    char extra[1024];
    snprintf(extra, sizeof extra, "%s0 0 0 0 0 0 0\n", final_line);
    expectRejected("trailing.log", final_line, extra, 12, "text after the final record");
    snprintf(extra, sizeof extra, "%s\n", final_line);
    expectRejected("blank.log", final_line, extra, 12, "text after the final record");
  }
  expectRejected("flag.log", " 1 2.25 ", " 2 2.25 ", 11, "not a flag");
  expectRejected("back.log", "contact 0.5", "contact 0.01", 10, "time goes backwards");
  expectRejected("header.log", "contact 0.5", "# late header\ncontact 0.5", 10, "header line after");
  expectRejected("version.log", "statelog 1", "statelog 2", 1, "unsupported state log version");
  expectRejected("magic.log", "# microga statelog", "# something else", 1, "not a microga state log");
  expectRejected("empty.log", NULL, "", 1, "empty state log");
  /* 1e308 is finite but no simulation's value: refused, named, in few digits */
  testSubnormalAndCrlf(good);
  expectRejected("huge.log", "0.02 ", "1e308 ", 8, "'1e308' is out of range (limit 1e+06)");
  expectRejected("over.log", "0.02 ", "1e309 ", 8, "'1e309' is not a finite number");
  expectRejected("ctrl.log", "contact 0.5", "cont\001act 0.04", 10, "record has 5 fields");
  {
    /* a NUL byte inside the file */
    char nul[512];
    pathIn(nul, sizeof nul, "nul.log");
    FILE *fp = fopen(nul, "wb");
    ENSURE(fp != NULL);
    const char *t = all;
    fwrite(t, 1, 40, fp);
    fputc(0, fp);
    fputs(t + 40, fp);
    ENSURE(fclose(fp) == 0);
    mgSimResult r;
    mgError e = {0};
    ENSURE(mgStatelog_readResult(nul, &r, &e) == -1 && e.status == MG_EXIT_INPUT);
    ENSURE(strstr(e.msg, "NUL byte") != NULL);
  }
  expectRejected("step.log", "# step_s 0.002", "# step_s -1", 4, "step_s must be positive");

  /* a missing file is an input error too (no line to name) */
  char missing[512];
  pathIn(missing, sizeof missing, "missing.log");
  mgSimResult res;
  mgError err = {0};
  ENSURE(mgStatelog_readResult(missing, &res, &err) == -1 && err.status == MG_EXIT_INPUT);

  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  ENSURE(system(cmd) == 0);
  puts("statelog ok");
  return 0;
}
