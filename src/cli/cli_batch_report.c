/* `microga batch`'s outputs (docs/batch.md): batch.csv, batch.md,
 * convergence.png, and the regression checks --expect / --expect-reach.
 *
 * batch.csv: a header, then one row per run in canonical order
 * (algorithm, world, seed as given). The summary's values are copied as
 * summary.json spells them (%.17g), so a distance reads back exactly;
 * evaluations_to_goal and time_to_goal_s come from the first
 * convergence.csv row whose best distance is within the tolerance (empty
 * when none is); host is the machine that ran the run (batch.host);
 * spread_success_rate is empty for a run that was not validated under the
 * spread (summary null).
 * wall_seconds, time_to_goal_s and host are the only columns that change
 * between two batches of the same arguments. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cJSON.h>

#include "cli.h"
#include "cli_batch.h"

#define MG_BATCH_SUMMARY_MAX_BYTES (1 << 20)
#define MG_BATCH_Z95 1.959963984540054 /* two-sided 95% normal quantile */
#define MG_BATCH_MM_PER_M 1000.0
#define MG_BATCH_TIME_MODE_S 0.1  /* times are binned to 0.1 s for the mode */
#define MG_BATCH_ERROR_MODE_MM 1.0 /* goal errors to 1 mm */

static int isControl(unsigned char c) { return c < 0x20 || c == 0x7f; }

/* batch.csv's columns; the first KEYS identify a run */
static const char *const kColumns[] = {
    "algorithm", "world", "seed", "restart", "stop_at_goal", "jobs", "generations", "evaluations",
    "simulations", "best_distance_m", "goal_x", "goal_y", "goal_tolerance_m", "reached_goal",
    "collided", "best_chromosome", "plan_duration_s", "failed_evaluations", "evaluations_to_goal",
    "time_to_goal_s", "wall_seconds", "host", "version", "robust", "spread_success_rate"};
enum {
  C_ALGORITHM, C_WORLD, C_SEED, C_RESTART, C_STOP_AT_GOAL, C_JOBS, C_GENERATIONS, C_EVALUATIONS,
  C_SIMULATIONS, C_BEST_DISTANCE, C_GOAL_X, C_GOAL_Y, C_TOLERANCE, C_REACHED, C_COLLIDED,
  C_CHROMOSOME, C_PLAN_DURATION, C_FAILED, C_EVALS_TO_GOAL, C_TIME_TO_GOAL, C_WALL, C_HOST,
  C_VERSION, C_ROBUST, C_SPREAD, C_COUNT
};
#define MG_BATCH_VALUE_MAX 4200

typedef struct Row {
  char *v[C_COUNT]; /* as written to batch.csv; malloc'd, never NULL once read */
} Row;

static void freeRow(Row *row) {
  for (int c = 0; c < C_COUNT; c++) free(row->v[c]);
  memset(row, 0, sizeof *row);
}

int mgBatch_readSummary(const char *dir, struct cJSON **out, mgError *err) {
  char path[4400], *doc = NULL;
  size_t len;
  *out = NULL;
  snprintf(path, sizeof path, "%s/summary.json", dir);
  if (mgFile_read(path, MG_BATCH_SUMMARY_MAX_BYTES, &doc, &len, err) != 0) return -1;
  *out = cJSON_ParseWithLength(doc, len);
  free(doc);
  if (!*out || !cJSON_IsObject(*out)) {
    cJSON_Delete(*out);
    *out = NULL;
    return mgError_set(err, MG_EXIT_INPUT, "%s: not valid JSON", path);
  }
  return 0;
}

int mgBatch_summaryFinished(const char *dir) {
  cJSON *doc;
  mgError err = {0};
  if (mgBatch_readSummary(dir, &doc, &err) != 0) return 0;
  int finished = cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(doc, "interrupted"));
  cJSON_Delete(doc);
  return finished;
}

/* a summary value as batch.csv holds it: a string unquoted, a number as
 * summary.json spells it (%.17g reads back to the same double and prints
 * the same text; integers below 2^53 are exact), true / false, null as
 * empty; -1 for a missing key or another type */
static int jsonText(const cJSON *item, char *out, size_t size) {
  if (cJSON_IsString(item)) snprintf(out, size, "%s", item->valuestring);
  else if (cJSON_IsNumber(item)) snprintf(out, size, "%.17g", item->valuedouble);
  else if (cJSON_IsBool(item)) snprintf(out, size, "%s", cJSON_IsTrue(item) ? "true" : "false");
  else if (cJSON_IsNull(item)) out[0] = '\0';
  else return -1;
  return 0;
}

/* a text cell that a spreadsheet would run as a formula (=, +, -, @, or a
 * tab or CR first) gets a leading ', the usual defusing; the cell is then
 * the row's value, so --expect compares what batch.csv holds */
static void csvDefuse(char *v, size_t size) {
  size_t len = strlen(v);
  if (!len || !strchr("=+-@\t\r", v[0])) return;
  if (len + 2 > size) len = size - 2;
  memmove(v + 1, v, len);
  v[0] = '\'';
  v[len + 1] = '\0';
}

/* run i's row, from its directory's files */
static int readRowText(const mgBatch *b, int i, char (*v)[MG_BATCH_VALUE_MAX], mgError *err) {
  const mgBatchRun *r = &b->runs[i];
  char path[4400];
  cJSON *doc;
  if (mgBatch_readSummary(r->dir, &doc, err) != 0) return -1;
  static const struct { int col; const char *key; } keys[] = {
      {C_ALGORITHM, "algorithm"}, {C_WORLD, "world"}, {C_RESTART, "restart"},
      {C_STOP_AT_GOAL, "stop_at_goal"}, {C_JOBS, "jobs"}, {C_GENERATIONS, "generations"},
      {C_EVALUATIONS, "evaluations"}, {C_SIMULATIONS, "simulations"},
      {C_BEST_DISTANCE, "best_distance_m"}, {C_TOLERANCE, "goal_tolerance_m"},
      {C_REACHED, "reached_goal"}, {C_COLLIDED, "collided"}, {C_CHROMOSOME, "best_chromosome"},
      {C_PLAN_DURATION, "plan_duration_s"}, {C_FAILED, "failed_evaluations"},
      {C_WALL, "wall_seconds"}, {C_VERSION, "version"}, {C_ROBUST, "robust"},
      {C_SPREAD, "spread_success_rate"}};
  int bad = 0;
  for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
    bad |= jsonText(cJSON_GetObjectItemCaseSensitive(doc, keys[k].key), v[keys[k].col],
                    MG_BATCH_VALUE_MAX);
  /* a seed is a 64-bit integer, which a JSON reader's double cannot hold:
   * the summary's must be the run's own, which the row then spells */
  const cJSON *seed = cJSON_GetObjectItemCaseSensitive(doc, "seed");
  bad |= !cJSON_IsNumber(seed) || seed->valuedouble != (double)r->seed;
  snprintf(v[C_SEED], MG_BATCH_VALUE_MAX, "%llu", (unsigned long long)r->seed);
  const cJSON *goal = cJSON_GetObjectItemCaseSensitive(doc, "goal");
  bad |= !cJSON_IsArray(goal) || cJSON_GetArraySize(goal) != 2 ||
         jsonText(cJSON_GetArrayItem(goal, 0), v[C_GOAL_X], MG_BATCH_VALUE_MAX) != 0 ||
         jsonText(cJSON_GetArrayItem(goal, 1), v[C_GOAL_Y], MG_BATCH_VALUE_MAX) != 0 ||
         !cJSON_IsNumber(cJSON_GetArrayItem(goal, 0)) || !cJSON_IsNumber(cJSON_GetArrayItem(goal, 1));
  cJSON_Delete(doc);
  snprintf(path, sizeof path, "%s/summary.json", r->dir);
  if (bad) return mgError_set(err, MG_EXIT_INPUT, "%s: not a finished run's summary", path);

  double tolerance = strtod(v[C_TOLERANCE], NULL);
  snprintf(path, sizeof path, "%s/convergence.csv", r->dir);
  FILE *fp = fopen(path, "r");
  if (!fp) return mgError_set(err, MG_EXIT_INPUT, "%s: %s", path, strerror(errno));
  char line[512];
  while (fgets(line, sizeof line, fp)) {
    int gen, cycle;
    double best, mean, elapsed;
    long evals;
    if (sscanf(line, "%d,%d,%lf,%lf,%ld,%lf", &gen, &cycle, &best, &mean, &evals, &elapsed) == 6 &&
        best <= tolerance) {
      snprintf(v[C_EVALS_TO_GOAL], MG_BATCH_VALUE_MAX, "%ld", evals);
      snprintf(v[C_TIME_TO_GOAL], MG_BATCH_VALUE_MAX, "%.6f", elapsed);
      break;
    }
  }
  fclose(fp);
  snprintf(path, sizeof path, "%s/%s", r->dir, MG_BATCH_HOST_NAME);
  fp = fopen(path, "r");
  if (fp) {
    if (fgets(v[C_HOST], MG_BATCH_VALUE_MAX, fp)) v[C_HOST][strcspn(v[C_HOST], "\n")] = '\0';
    fclose(fp);
  }
  static const int text[] = {C_ALGORITHM, C_WORLD, C_HOST, C_VERSION};
  for (size_t k = 0; k < sizeof text / sizeof text[0]; k++)
    csvDefuse(v[text[k]], MG_BATCH_VALUE_MAX);
  return 0;
}

static int readRow(const mgBatch *b, int i, Row *row, mgError *err) {
  char (*v)[MG_BATCH_VALUE_MAX] = calloc(C_COUNT, sizeof *v);
  memset(row, 0, sizeof *row);
  if (!v) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  int rc = readRowText(b, i, v, err);
  for (int c = 0; c < C_COUNT && rc == 0; c++)
    if (!(row->v[c] = strdup(v[c]))) rc = mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  free(v);
  if (rc != 0) freeRow(row);
  return rc;
}

int mgBatch_readBest(const mgBatch *b, int i, double *distance_m, int *reached) {
  Row *row = malloc(sizeof *row);
  mgError err = {0};
  if (!row || readRow(b, i, row, &err) != 0) {
    free(row);
    return -1;
  }
  *distance_m = strtod(row->v[C_BEST_DISTANCE], NULL);
  *reached = strcmp(row->v[C_REACHED], "true") == 0;
  freeRow(row);
  free(row);
  return 0;
}

/* ------------------------------------------------------------- CSV */

static void csvField(FILE *fp, const char *s) {
  if (!strpbrk(s, ",\"\n\r")) {
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  for (; *s; s++) {
    if (*s == '"') fputc('"', fp);
    fputc(*s, fp);
  }
  fputc('"', fp);
}

/* batch.csv's bytes into a malloc'd buffer */
static int formatCsv(Row *rows, int n, char **out, size_t *len, mgError *err) {
  FILE *fp = open_memstream(out, len);
  if (!fp) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  for (int c = 0; c < C_COUNT; c++) fprintf(fp, "%s%s", c ? "," : "", kColumns[c]);
  fputc('\n', fp);
  for (int i = 0; i < n; i++) {
    for (int c = 0; c < C_COUNT; c++) {
      if (c) fputc(',', fp);
      csvField(fp, rows[i].v[c]);
    }
    fputc('\n', fp);
  }
  if (fclose(fp) != 0) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  return 0;
}

/* splits one CSV record at *p (quotes as csvField writes them) into
 * fields; returns the number of fields, advances *p past the record */
static int csvSplit(char **p, char **fields, int max) {
  int n = 0;
  char *s = *p, *w;
  if (!*s) return -1;
  for (;;) {
    char *start = w = s;
    if (*s == '"') {
      for (s++;; s++) {
        if (!*s) break;
        if (*s == '"' && s[1] == '"') { *w++ = '"'; s++; continue; }
        if (*s == '"') { s++; break; }
        *w++ = *s;
      }
    }
    while (*s && *s != ',' && *s != '\n' && *s != '\r') *w++ = *s++;
    char end = *s;
    if (n < max) fields[n++] = start;
    *w = '\0';
    if (end == ',') { s++; continue; }
    if (end == '\r') end = *++s;
    if (end == '\n') s++;
    break;
  }
  *p = s;
  return n;
}

/* ------------------------------------------------------ statistics */

static int cmpDouble(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

typedef struct Stats {
  int n;
  double min, max, median, mode, sd, sum;
} Stats;

/* sorts v; mode = the most frequent value binned to `bin` (the smallest on a tie) */
static Stats stats(double *v, int n, double bin) {
  Stats s = {n, NAN, NAN, NAN, NAN, NAN, 0.0};
  if (n == 0) return s;
  qsort(v, (size_t)n, sizeof *v, cmpDouble);
  s.min = v[0];
  s.max = v[n - 1];
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  double mean = 0.0;
  for (int i = 0; i < n; i++) s.sum += v[i];
  mean = s.sum / n;
  double ss = 0.0;
  for (int i = 0; i < n; i++) ss += (v[i] - mean) * (v[i] - mean);
  s.sd = n > 1 ? sqrt(ss / (n - 1)) : 0.0;
  int best = 0;
  for (int i = 0, j; i < n; i = j) {
    double key = round(v[i] / bin);
    for (j = i; j < n && round(v[j] / bin) == key; j++) {}
    if (j - i > best) {
      best = j - i;
      s.mode = key * bin;
    }
  }
  return s;
}

/* s as the text of a Markdown table cell: a control byte becomes \xNN
 * (a line break would end the row) and the punctuation that would split
 * the cell (|) or start markup or HTML is backslash-escaped */
static void mdCell(FILE *fp, const char *s) {
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (isControl(c))
      fprintf(fp, "\\x%02x", c);
    else if (strchr("\\|`*_[]<>&#!", c))
      fprintf(fp, "\\%c", c);
    else
      fputc(c, fp);
  }
}

/* 95% Wilson score interval of k successes in n */
static void wilson(int k, int n, double *lo, double *hi) {
  double z = MG_BATCH_Z95, p = (double)k / n, z2n = z * z / n;
  double centre = (p + z2n / 2) / (1 + z2n);
  double half = z * sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  *lo = fmax(0.0, centre - half);
  *hi = fmin(1.0, centre + half);
}

static int writeMarkdown(const mgBatch *b, const char *path, Row *rows, mgError *err) {
  const mgBatchOptions *o = &b->opt;
  mgAtomicFile af;
  if (mgAtomicFile_open(&af, path, err) != 0) return -1;
  FILE *fp = af.fp;
  double *dist = malloc(sizeof *dist * (size_t)o->nseeds * 5);
  if (!dist) {
    mgAtomicFile_abort(&af);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  }
  double *wall = dist + o->nseeds, *evals = wall + o->nseeds, *err_mm = evals + o->nseeds;
  double *spread = err_mm + o->nseeds;
  fprintf(fp, "# microga batch\n\n%d runs: %d world(s) x %d seed(s) x %d algorithm(s). "
              "Reached: best distance within the goal tolerance; the interval is the 95%% "
              "Wilson score interval. Distances in metres; evaluations to the goal from the "
              "first convergence row within the tolerance, median over the runs that reached it.\n\n",
          b->nruns, o->nworlds, o->nseeds, o->nalgorithms);
  fputs("| world | algorithm | runs | reached | 95% interval | distance median | min | max | SD "
        "| median evaluations to goal | wall s median | wall s total | spread success median |\n"
        "|---|---|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|\n", fp);
  FILE *t5 = tmpfile();
  if (!t5) {
    free(dist);
    mgAtomicFile_abort(&af);
    return mgError_set(err, MG_EXIT_RUNTIME, "tmpfile: %s", strerror(errno));
  }
  for (int w = 0; w < o->nworlds; w++)
    for (int a = 0; a < o->nalgorithms; a++) {
      int n = 0, reached = 0, ne = 0, ns = 0;
      for (int i = 0; i < b->nruns; i++) {
        if (b->runs[i].world != w || b->runs[i].algorithm != a) continue;
        dist[n] = strtod(rows[i].v[C_BEST_DISTANCE], NULL);
        err_mm[n] = dist[n] * MG_BATCH_MM_PER_M;
        wall[n] = strtod(rows[i].v[C_WALL], NULL);
        if (strcmp(rows[i].v[C_REACHED], "true") == 0) reached++;
        if (rows[i].v[C_EVALS_TO_GOAL][0]) evals[ne++] = strtod(rows[i].v[C_EVALS_TO_GOAL], NULL);
        if (rows[i].v[C_SPREAD][0]) spread[ns++] = strtod(rows[i].v[C_SPREAD], NULL);
        n++;
      }
      double lo, hi;
      wilson(reached, n, &lo, &hi);
      Stats sd = stats(dist, n, MG_BATCH_ERROR_MODE_MM / MG_BATCH_MM_PER_M);
      Stats sw = stats(wall, n, MG_BATCH_TIME_MODE_S);
      Stats se = stats(err_mm, n, MG_BATCH_ERROR_MODE_MM);
      Stats sv = stats(evals, ne, 1.0);
      char med_evals[32] = "-";
      if (ne) snprintf(med_evals, sizeof med_evals, "%.0f", sv.median);
      char med_spread[32] = "-";
      if (ns) snprintf(med_spread, sizeof med_spread, "%.3f", stats(spread, ns, 0.001).median);
      fputs("| ", fp);
      mdCell(fp, o->worlds[w].name);
      fprintf(fp, " | %s | %d | %d/%d | %.2f-%.2f | %.4f | %.4f | %.4f | %.4f | %s | %.1f | %.1f | %s |\n",
              o->algorithms[a], n, reached, n, lo, hi, sd.median, sd.min, sd.max, sd.sd, med_evals,
              sw.median, sw.sum, med_spread);
      fputs("| ", t5);
      mdCell(t5, o->worlds[w].name);
      fprintf(t5, " | %s | %.1f | %.1f | %.1f | %.1f | %.2f | %.0f | %.0f | %.0f | %.0f | %.1f |\n",
              o->algorithms[a], sw.max, sw.min, sw.mode, sw.median, sw.sd, se.max, se.min, se.mode,
              se.median, se.sd);
    }
  fputs("\n## Time and goal error (the paper's Table 5)\n\nTime: a run's wall time (s), mode "
        "binned to 0.1 s; goal error: its best distance to the goal (mm), mode binned to 1 mm.\n\n"
        "| world | algorithm | time max | min | mode | median | SD | goal error max | min | mode "
        "| median | SD |\n|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n", fp);
  rewind(t5);
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, t5)) > 0) fwrite(buf, 1, got, fp);
  fclose(t5);
  free(dist);
  return mgAtomicFile_commit(&af, err);
}

/* ------------------------------------------------------ gnuplot */

static int havePath(const char *prog) {
  const char *path = getenv("PATH");
  if (!path) return 0;
  char *copy = strdup(path), *save = NULL;
  int found = 0;
  for (char *dir = copy ? strtok_r(copy, ":", &save) : NULL; dir && !found;
       dir = strtok_r(NULL, ":", &save)) {
    char full[4400];
    snprintf(full, sizeof full, "%s/%s", dir, prog);
    found = access(full, X_OK) == 0;
  }
  free(copy);
  return found;
}

/* a gnuplot double-quoted string that stands for s byte for byte: every
 * byte but letters, digits and " ./_-,:+=" is an octal escape. Not a
 * single-quoted one: those have no escape for a line break (and gnuplot
 * reading a script goes on after an error, so a newline in a name would
 * start a command of its own: '!cmd' runs a shell), and gnuplot 5.4 ends
 * one at the second of two doubled quotes. An escaped backquote is not a
 * command substitution, which a raw one is even inside double quotes */
static void gpString(FILE *fp, const char *s) {
  fputc('"', fp);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
        strchr(" ./_-,:+=", c))
      fputc(c, fp);
    else
      fprintf(fp, "\\%03o", c);
  }
  fputc('"', fp);
}

/* the data rows of a convergence.csv (its lines after the header), 0 when
 * it cannot be read */
static long convergenceRows(const char *csv) {
  FILE *fp = fopen(csv, "r");
  if (!fp) return 0;
  long lines = 0;
  for (int c; (c = getc(fp)) != EOF;)
    if (c == '\n') lines++;
  fclose(fp);
  return lines > 0 ? lines - 1 : 0;
}

/* OUT/convergence.png: one panel per world, the best fitness (convergence.csv's
 * best_distance_m: a robust run's robust score, else the distance) against
 * evaluations, one line per run and a marker where it stopped (so a run
 * that stopped in its first generation shows), a colour per algorithm */
static int writeConvergencePng(const mgBatch *b, mgError *err) {
  const mgBatchOptions *o = &b->opt;
  if (!havePath("gnuplot")) {
    if (!o->quiet) fprintf(stderr, "batch: gnuplot not found; no convergence.png\n");
    return 0;
  }
  char png[4400], tmp[4500];
  snprintf(png, sizeof png, "%s/convergence.png", o->out);
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", png, (long)getpid());
  int cols = o->nworlds > 1 ? 2 : 1, rows = (o->nworlds + cols - 1) / cols;
  fflush(NULL);
  FILE *gp = popen("gnuplot", "w");
  if (!gp) return mgError_set(err, MG_EXIT_RUNTIME, "cannot start gnuplot: %s", strerror(errno));
  /* noenhanced: a name's ^ _ @ { } are its own characters, not markup */
  fprintf(gp, "set terminal pngcairo size %d,%d noenhanced\nset output ", 640 * cols,
          440 * rows);
  gpString(gp, tmp);
  fprintf(gp, "\nset datafile separator ','\nset logscale y\nset xlabel 'evaluations'\n"
              "set ylabel 'best fitness (m): robust score or distance'\n"
              "set xrange [0:*]\nset key top right\n"
              "set multiplot layout %d,%d\n", rows, cols);
  for (int w = 0; w < o->nworlds; w++) {
    fputs("set title ", gp);
    gpString(gp, o->worlds[w].name);
    fputs("\nplot ", gp);
    int first = 1;
    for (int a = 0; a < o->nalgorithms; a++) {
      int titled = 0;
      for (int i = 0; i < b->nruns; i++) {
        const mgBatchRun *r = &b->runs[i];
        if (r->world != w || r->algorithm != a) continue;
        char csv[4400];
        snprintf(csv, sizeof csv, "%s/convergence.csv", r->dir);
        fputs(first ? "" : ", ", gp);
        gpString(gp, csv);
        /* a perfect 0 (every robust sample well inside the goal) drawn at
         * 1 um: the y axis is logarithmic */
        fprintf(gp, " skip 1 using 5:($3 > 1e-6 ? $3 : 1e-6) with lines lc %d ", a + 1);
        if (titled) {
          fputs("notitle", gp);
        } else {
          fputs("title ", gp);
          gpString(gp, o->algorithms[a]);
        }
        long last = convergenceRows(csv) - 1;
        if (last >= 0) {
          fputs(", ", gp);
          gpString(gp, csv);
          fprintf(gp, " skip 1 every ::%ld::%ld using 5:($3 > 1e-6 ? $3 : 1e-6) with points "
                      "pt 7 ps 1.2 lc %d notitle", last, last, a + 1);
        }
        titled = 1;
        first = 0;
      }
    }
    fputs("\n", gp);
  }
  fputs("unset multiplot\nset output\n", gp);
  int rc = pclose(gp);
  if (rc != 0 || rename(tmp, png) != 0) {
    unlink(tmp);
    return mgError_set(err, MG_EXIT_RUNTIME, "gnuplot failed to draw %s", png);
  }
  return 0;
}

/* --------------------------------------------------- regression */

/* doc: the expected file's text, read before this batch's batch.csv
 * replaced it (it may be that file); consumed */
static int checkExpected(const mgBatch *b, Row *rows, char *doc) {
  mgError err = {0};
  char *p = doc, *head[64];
  if (strncmp(p, MG_UTF8_BOM, 3) == 0) p += 3; /* a spreadsheet's export may start with one */
  int nh = csvSplit(&p, head, 64);
  int col[C_COUNT];
  for (int c = 0; c < C_COUNT; c++) {
    col[c] = -1;
    for (int h = 0; h < nh; h++)
      if (strcmp(head[h], kColumns[c]) == 0) col[c] = h;
  }
  static const int need[] = {C_ALGORITHM, C_WORLD, C_SEED, C_CHROMOSOME, C_BEST_DISTANCE,
                             C_EVALUATIONS, C_REACHED};
  for (size_t k = 0; k < sizeof need / sizeof need[0]; k++)
    if (col[need[k]] < 0) {
      mgError_set(&err, MG_EXIT_INPUT, "%s:1: no column '%s' (not a batch.csv)", b->opt.expect,
                  kColumns[need[k]]);
      free(doc);
      return mgCli_fail(&err);
    }
  /* expected rows, as field pointers into doc */
  int cap = 16, n = 0;
  char **ex = malloc(sizeof *ex * (size_t)cap * 64);
  for (;;) {
    if (!ex) break;
    if (n == cap) {
      char **grown = realloc(ex, sizeof *ex * (size_t)(cap *= 2) * 64);
      if (!grown) { free(ex); ex = NULL; break; }
      ex = grown;
    }
    int nf = csvSplit(&p, ex + (size_t)n * 64, 64);
    if (nf < 0) break;
    if (nf == 1 && !ex[(size_t)n * 64][0]) continue; /* blank line */
    if (nf != nh) {
      mgError_set(&err, MG_EXIT_INPUT, "%s:%d: %d fields, the header has %d", b->opt.expect, n + 2,
                  nf, nh);
      free(ex);
      free(doc);
      return mgCli_fail(&err);
    }
    n++;
  }
  if (!ex) {
    free(doc);
    fprintf(stderr, "microga: batch: out of memory\n");
    return MG_EXIT_RUNTIME;
  }
  int differ = 0;
  for (int i = 0; i < b->nruns; i++) {
    const Row *r = &rows[i];
    char **e = NULL;
    for (int k = 0; k < n && !e; k++) {
      char **f = ex + (size_t)k * 64;
      if (strcmp(f[col[C_ALGORITHM]], r->v[C_ALGORITHM]) == 0 &&
          strcmp(f[col[C_WORLD]], r->v[C_WORLD]) == 0 && strcmp(f[col[C_SEED]], r->v[C_SEED]) == 0)
        e = f;
    }
    const char *what = NULL;
    if (!e) what = "not in the expected file";
    else if (strcmp(e[col[C_CHROMOSOME]], r->v[C_CHROMOSOME]) != 0) what = "best_chromosome";
    else if (strtod(e[col[C_BEST_DISTANCE]], NULL) != strtod(r->v[C_BEST_DISTANCE], NULL))
      what = "best_distance_m";
    else if (strcmp(e[col[C_EVALUATIONS]], r->v[C_EVALUATIONS]) != 0) what = "evaluations";
    if (!what) continue;
    if (!differ++)
      printf("| algorithm | world | seed | old distance (m) | new distance (m) | old reached "
             "| new reached | differs in |\n|---|---|--:|--:|--:|---|---|---|\n");
    const char *cells[] = {r->v[C_ALGORITHM], r->v[C_WORLD], r->v[C_SEED],
                           e ? e[col[C_BEST_DISTANCE]] : "-", r->v[C_BEST_DISTANCE],
                           e ? e[col[C_REACHED]] : "-", r->v[C_REACHED]};
    for (size_t k = 0; k < sizeof cells / sizeof cells[0]; k++) {
      fputs("| ", stdout);
      mdCell(stdout, cells[k]);
      fputs(" ", stdout);
    }
    printf("| %s |\n", what);
  }
  free(ex);
  free(doc);
  if (differ) {
    fprintf(stderr, "microga: batch: regression: %d of %d runs differ from %s\n", differ, b->nruns,
            b->opt.expect);
    return MG_EXIT_REGRESSION;
  }
  if (!b->opt.quiet)
    fprintf(stderr, "batch: all %d runs match %s\n", b->nruns, b->opt.expect);
  return MG_EXIT_OK;
}

int mgBatch_report(const mgBatch *b) {
  Row *rows = calloc((size_t)b->nruns, sizeof *rows);
  mgError err = {0};
  int status = MG_EXIT_OK, reached = 0;
  char path[4400];
  if (!rows) {
    fprintf(stderr, "microga: batch: out of memory\n");
    return MG_EXIT_RUNTIME;
  }
  for (int i = 0; i < b->nruns && status == 0; i++) {
    if (readRow(b, i, &rows[i], &err) != 0) status = mgCli_fail(&err);
    else reached += strcmp(rows[i].v[C_REACHED], "true") == 0;
  }
  char *expected = NULL;
  if (status == 0 && b->expected && !(expected = strdup(b->expected))) {
    fprintf(stderr, "microga: batch: out of memory\n");
    status = MG_EXIT_RUNTIME;
  }
  /* every run kept and the same batch.csv: the summaries need no redrawing */
  char *csv = NULL, *old = NULL, png[4400];
  size_t csv_len = 0, old_len = 0;
  struct stat st;
  snprintf(path, sizeof path, "%s/batch.csv", b->opt.out);
  snprintf(png, sizeof png, "%s/convergence.png", b->opt.out);
  if (status == 0 && formatCsv(rows, b->nruns, &csv, &csv_len, &err) != 0) status = mgCli_fail(&err);
  mgError ignore = {0};
  int same = status == 0 && mgFile_read(path, MG_BATCH_CSV_MAX_BYTES, &old, &old_len, &ignore) == 0 &&
             old_len == csv_len && memcmp(old, csv, csv_len) == 0;
  free(old);
  if (status == 0 && !same && mgFile_writeAtomic(path, csv, csv_len, &err) != 0)
    status = mgCli_fail(&err);
  free(csv);
  snprintf(path, sizeof path, "%s/batch.md", b->opt.out);
  if (status == 0 && (!same || stat(path, &st) != 0) && writeMarkdown(b, path, rows, &err) != 0)
    status = mgCli_fail(&err);
  if (status == 0 && (!same || stat(png, &st) != 0) && writeConvergencePng(b, &err) != 0)
    status = mgCli_fail(&err);
  if (status == 0 && !b->opt.quiet)
    printf("batch: %d runs, %d reached the goal; %s/batch.csv, %s/batch.md\n", b->nruns, reached,
           b->opt.out, b->opt.out);
  if (status == 0 && expected) status = checkExpected(b, rows, expected);
  else free(expected);
  if (b->opt.has_reach && (status == 0 || status == MG_EXIT_REGRESSION) &&
      /* 128 bits: M and N may be up to LONG_MAX, and N x runs would overflow */
      (__int128)reached * b->opt.reach_m < (__int128)b->opt.reach_n * b->nruns) {
    fprintf(stderr, "microga: batch: regression: %d of %d runs reached the goal, fewer than "
                    "--expect-reach %ld/%ld\n", reached, b->nruns, b->opt.reach_n, b->opt.reach_m);
    status = MG_EXIT_REGRESSION;
  }
  for (int i = 0; i < b->nruns; i++) freeRow(&rows[i]);
  free(rows);
  return status;
}
