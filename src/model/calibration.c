/* Robot calibration tables: the text format, interpolation and timing
 * (see include/microga/calibration.h).
 *
 * Format: one entry a line, '#' starts a comment, blank lines are ignored.
 *
 *   # percent  rate
 *   speed   0    0        forward-speed table row: <percent> <cm_per_s>
 *   speed   100  361
 *   turn    0    0        spin-in-place table row: <percent> <deg_per_s>
 *   turn    100  400
 *   advance_percent 50    speed percent the scripts drive at (whole, 1..100)
 *   turn_percent    50    speed percent the scripts turn at (whole, 1..100)
 *   settle_s        0.5   wait after each command (s, 0..60)
 *   spread turn     2 0.012   a turn strays +-(2 deg + 1.2 % of |turn|)
 *   spread advance  2 0.05    an advance strays +-(2 cm + 5 % of the advance)
 *   accel advance   150       ramp to speed and back at 150 cm/s^2
 *   accel turn      1718.87   ramp to the spin rate and back at 1718.87 deg/s^2
 *
 * Each table needs at least one row, rows in strictly increasing percent
 * (0..100) and a rate that never decreases (>= 0): a monotone table, so
 * that inverting it (speed -> percent) has one answer. Between rows the
 * rate is interpolated linearly; outside the first and last row it is
 * undefined, so a table from 20 to 80 % cannot drive at 100 %. The three
 * settings must each appear exactly once, and each chosen percent must
 * lie in its table at a rate above zero. The spread lines are optional
 * (each at most once; mgSpread_default() for a missing one): an absolute
 * term >= 0 and a relative one in [0, 1), see include/microga/spread.h.
 * The accel lines are optional too (each at most once, above 0); without
 * one the robot is taken to reach its rate at once. */
#include "microga/calibration.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "microga/world.h"

/* a calibration file is a few lines; anything larger is something else */
#define MG_CAL_FILE_MAX (64u * 1024u)
#define MG_CAL_SETTLE_MAX_S 60.0 /* a longer settle is a typo, not a margin */
/* a moving rate (cm/s or deg/s) below this is a typo: 50 cm would take over
 * an hour, and a rate near 0 makes a command's time overflow to inf */
#define MG_CAL_RATE_MIN 0.01

/* the datasheet figures (see worlds/calibration/tuktuk-default.cal) */
#define MG_CAL_TOP_SPEED_CM_S 361.0 /* 13 km/h at 100 % */
#define MG_CAL_TOP_TURN_DEG_S 400.0 /* 360 deg in under a second at 100 % */
#define MG_CAL_DEFAULT_PERCENT 50
#define MG_CAL_DEFAULT_SETTLE_S 0.6 /* covers the 0.58 s ramp down after a 50 cm advance */
/* worlds/models/tuktuk/model.sdf: maxAcceleration 1.5 m/s^2, maxYawAcceleration
 * 30 rad/s^2 (tests/export_sim_time.sh holds the two files together) */
#define MG_CAL_ADVANCE_ACCEL_CM_S2 150.0
#define MG_CAL_TURN_ACCEL_DEG_S2 (30.0 * 180.0 / MG_PI)

/* interpolates a monotone table at percent; -1 when outside it */
static int interpolate(const mgCalPoint *t, int n, double percent, double *rate) {
  if (n < 1 || !(percent >= t[0].percent) || !(percent <= t[n - 1].percent)) return -1;
  for (int i = 0; i < n; i++) {
    if (percent == t[i].percent) {
      *rate = t[i].rate;
      return 0;
    }
    if (i + 1 < n && percent < t[i + 1].percent) {
      double f = (percent - t[i].percent) / (t[i + 1].percent - t[i].percent);
      *rate = t[i].rate + f * (t[i + 1].rate - t[i].rate);
      return 0;
    }
  }
  return -1;
}

static int tableRate(const mgCalibration *cal, const mgCalPoint *t, int n, const char *what,
                     double percent, double *rate, mgError *err) {
  if (interpolate(t, n, percent, rate) != 0)
    return mgError_set(err, MG_EXIT_USAGE,
                       "%s: the %s table covers %g%% to %g%%, not %g%%", cal->source, what,
                       n ? t[0].percent : 0.0, n ? t[n - 1].percent : 0.0, percent);
  return 0;
}

int mgCalibration_speedCmS(const mgCalibration *cal, double percent, double *cm_s, mgError *err) {
  return tableRate(cal, cal->speed, cal->nspeed, "speed", percent, cm_s, err);
}

int mgCalibration_turnDegS(const mgCalibration *cal, double percent, double *deg_s,
                           mgError *err) {
  return tableRate(cal, cal->turn, cal->nturn, "turn", percent, deg_s, err);
}

int mgCalibration_percentForSpeed(const mgCalibration *cal, double cm_s, double *percent,
                                  mgError *err) {
  const mgCalPoint *t = cal->speed;
  int n = cal->nspeed;
  if (!(cm_s > 0) || !isfinite(cm_s))
    return mgError_set(err, MG_EXIT_USAGE, "a speed must be above 0 cm/s, not %g", cm_s);
  for (int i = 0; i < n; i++) {
    if (t[i].rate >= cm_s) {
      /* rate[i-1] < cm_s <= rate[i], so the segment is not flat */
      *percent = i == 0 ? t[0].percent
                        : t[i - 1].percent + (cm_s - t[i - 1].rate) *
                                                 (t[i].percent - t[i - 1].percent) /
                                                 (t[i].rate - t[i - 1].rate);
      return 0;
    }
  }
  return mgError_set(err, MG_EXIT_USAGE,
                     "%s: cannot reach %g cm/s: the speed table tops out at %g cm/s at %g%%",
                     cal->source, cm_s, n ? t[n - 1].rate : 0.0, n ? t[n - 1].percent : 0.0);
}

/* checks one chosen percent against its table; status and where for messages */
static int checkPercent(const mgCalPoint *t, int n, const char *table, const char *key,
                        const char *unit, int percent, int status, const char *where,
                        mgError *err) {
  double rate;
  if (percent < 1 || percent > 100)
    return mgError_set(err, status, "%s: %s must be a whole percent from 1 to 100, not %d",
                       where, key, percent);
  if (interpolate(t, n, percent, &rate) != 0)
    return mgError_set(err, status,
                       "%s: %s %d is outside the %s table (%g%% to %g%%): measure "
                       "the robot at that percent or choose another",
                       where, key, percent, table, n ? t[0].percent : 0.0,
                       n ? t[n - 1].percent : 0.0);
  if (!(rate > 0))
    return mgError_set(err, status, "%s: %s %d gives a rate of 0 %s: the robot would not move",
                       where, key, percent, unit);
  if (rate < MG_CAL_RATE_MIN)
    return mgError_set(err, status,
                       "%s: %s %d gives a rate of %g %s, too slow to time (at least %g)", where,
                       key, percent, rate, unit, MG_CAL_RATE_MIN);
  return 0;
}

int mgCalibration_usePercents(mgCalibration *cal, int advance_percent, int turn_percent,
                              mgError *err) {
  if (checkPercent(cal->speed, cal->nspeed, "speed", "advance percent", "cm/s", advance_percent,
                   MG_EXIT_USAGE, cal->source, err) != 0 ||
      checkPercent(cal->turn, cal->nturn, "turn", "turn percent", "deg/s", turn_percent,
                   MG_EXIT_USAGE, cal->source, err) != 0)
    return -1;
  cal->advance_percent = advance_percent;
  cal->turn_percent = turn_percent;
  return 0;
}

/* the command time to cover |amount| (cm or deg) at the rate table's value
 * for percent with symmetric ramps of accel (0: none), and in *motion_s
 * that time plus the ramp down; 0 for no motion or no positive rate */
static double secondsFor(const mgCalPoint *table, int n, int percent, double amount,
                         double accel, double *motion_s) {
  double rate = 0, d = fabs(amount);
  *motion_s = 0;
  if (amount == 0 || interpolate(table, n, percent, &rate) != 0 || !(rate > 0)) return 0;
  if (!(accel > 0) || d >= rate * rate / accel) {
    *motion_s = d / rate + (accel > 0 ? rate / accel : 0);
    return d / rate;
  }
  double t = sqrt(d / accel); /* up for t to a t, then down for as long */
  *motion_s = 2 * t;
  return t;
}

double mgCalibration_advanceSeconds(const mgCalibration *cal, double advance_cm) {
  double motion_s;
  return secondsFor(cal->speed, cal->nspeed, cal->advance_percent, advance_cm,
                    cal->advance_accel_cm_s2, &motion_s);
}

double mgCalibration_turnSeconds(const mgCalibration *cal, double turn_deg) {
  double motion_s;
  return secondsFor(cal->turn, cal->nturn, cal->turn_percent, turn_deg, cal->turn_accel_deg_s2,
                    &motion_s);
}

double mgCalibration_advanceMotionSeconds(const mgCalibration *cal, double advance_cm) {
  double motion_s;
  secondsFor(cal->speed, cal->nspeed, cal->advance_percent, advance_cm, cal->advance_accel_cm_s2,
             &motion_s);
  return motion_s;
}

double mgCalibration_turnMotionSeconds(const mgCalibration *cal, double turn_deg) {
  double motion_s;
  secondsFor(cal->turn, cal->nturn, cal->turn_percent, turn_deg, cal->turn_accel_deg_s2,
             &motion_s);
  return motion_s;
}

void mgCalibration_builtin(mgCalibration *cal) {
  memset(cal, 0, sizeof *cal);
  snprintf(cal->source, sizeof cal->source, "built-in");
  cal->nspeed = 2;
  cal->speed[0] = (mgCalPoint){0.0, 0.0};
  cal->speed[1] = (mgCalPoint){100.0, MG_CAL_TOP_SPEED_CM_S};
  cal->nturn = 2;
  cal->turn[0] = (mgCalPoint){0.0, 0.0};
  cal->turn[1] = (mgCalPoint){100.0, MG_CAL_TOP_TURN_DEG_S};
  cal->advance_percent = MG_CAL_DEFAULT_PERCENT;
  cal->turn_percent = MG_CAL_DEFAULT_PERCENT;
  cal->settle_s = MG_CAL_DEFAULT_SETTLE_S;
  cal->advance_accel_cm_s2 = MG_CAL_ADVANCE_ACCEL_CM_S2;
  cal->turn_accel_deg_s2 = MG_CAL_TURN_ACCEL_DEG_S2;
  cal->spread = mgSpread_default();
}

/* strtod of a whole token, finite */
static int parseNumber(const char *tok, const char *src, int line, const char *key, double *v,
                       mgError *err) {
  char *end;
  errno = 0;
  *v = strtod(tok, &end);
  if (*end != '\0' || errno == ERANGE || !isfinite(*v))
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s: '%s' is not a finite number", src, line,
                       key, tok);
  return 0;
}

/* appends a table row, keeping the table strictly increasing and monotone */
static int addRow(mgCalPoint *t, int *n, const char *key, const char *unit, double percent,
                  double rate, const char *src, int line, mgError *err) {
  if (percent < 0 || percent > 100)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s: percent %g is outside 0..100", src, line,
                       key, percent);
  if (rate < 0)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s: a rate of %g %s is negative", src, line,
                       key, rate, unit);
  if (rate > 0 && rate < MG_CAL_RATE_MIN)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: %s: a rate of %g %s is too slow to time (0 or at least %g)", src,
                       line, key, rate, unit, MG_CAL_RATE_MIN);
  if (*n >= MG_CAL_ROWS_MAX)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: more than %d %s rows", src, line,
                       MG_CAL_ROWS_MAX, key);
  if (*n > 0 && !(percent > t[*n - 1].percent))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: %s rows must be in increasing percent (%g after %g)", src, line,
                       key, percent, t[*n - 1].percent);
  if (*n > 0 && rate < t[*n - 1].rate)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: %s table is not monotone: %g %s at %g%% is below %g %s at %g%%",
                       src, line, key, rate, unit, percent, t[*n - 1].rate, unit,
                       t[*n - 1].percent);
  t[(*n)++] = (mgCalPoint){percent, rate};
  return 0;
}

/* one setting "key value": whole percent or seconds; line_of marks it seen */
static int setSetting(mgCalibration *cal, const char *key, double v, const char *src, int line,
                      int *line_of, mgError *err) {
  if (*line_of)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s is set twice (first on line %d)", src,
                       line, key, *line_of);
  *line_of = line;
  if (strcmp(key, "settle_s") == 0) {
    if (v < 0 || v > MG_CAL_SETTLE_MAX_S)
      return mgError_set(err, MG_EXIT_INPUT, "%s:%d: settle_s must be 0 to %g s, not %g", src,
                         line, MG_CAL_SETTLE_MAX_S, v);
    cal->settle_s = v;
    return 0;
  }
  if (v != floor(v) || v < 1 || v > 100)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: %s must be a whole percent from 1 to 100, not %g", src, line, key,
                       v);
  if (strcmp(key, "advance_percent") == 0)
    cal->advance_percent = (int)v;
  else
    cal->turn_percent = (int)v;
  return 0;
}

/* "spread turn|advance <abs> <rel>": one term pair of the spread model;
 * line_of[0] / [1] mark turn / advance seen */
static int setSpread(mgCalibration *cal, char **tok, int ntok, const char *src, int line,
                     int line_of[2], mgError *err) {
  int turn = ntok >= 2 && strcmp(tok[1], "turn") == 0;
  if (ntok != 4 || (!turn && strcmp(tok[1], "advance") != 0))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: spread takes 'turn <abs_deg> <rel>' or 'advance <abs_cm> <rel>'",
                       src, line);
  int *seen = &line_of[turn ? 0 : 1];
  if (*seen)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: spread %s is set twice (first on line %d)",
                       src, line, tok[1], *seen);
  *seen = line;
  double a, b;
  if (parseNumber(tok[2], src, line, "spread", &a, err) != 0 ||
      parseNumber(tok[3], src, line, "spread", &b, err) != 0)
    return -1;
  mgSpread s = cal->spread;
  if (turn) {
    s.turn_abs_deg = a;
    s.turn_rel = b;
  } else {
    s.advance_abs_cm = a;
    s.advance_rel = b;
  }
  if (!mgSpread_valid(&s))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: spread %s %g %g: the absolute term must be >= 0 and the "
                       "relative one in 0..1 (a fraction, not a percent)",
                       src, line, tok[1], a, b);
  cal->spread = s;
  return 0;
}

/* "accel advance|turn <rate>": a ramp above 0; line_of[0] / [1] mark turn /
 * advance seen */
static int setAccel(mgCalibration *cal, char **tok, int ntok, const char *src, int line,
                    int line_of[2], mgError *err) {
  int turn = ntok >= 2 && strcmp(tok[1], "turn") == 0;
  if (ntok != 3 || (!turn && strcmp(tok[1], "advance") != 0))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: accel takes 'advance <cm_per_s2>' or 'turn <deg_per_s2>'", src,
                       line);
  int *seen = &line_of[turn ? 0 : 1];
  if (*seen)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: accel %s is set twice (first on line %d)",
                       src, line, tok[1], *seen);
  *seen = line;
  double a;
  if (parseNumber(tok[2], src, line, "accel", &a, err) != 0) return -1;
  if (!(a > 0))
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: accel %s must be above 0, not %g", src, line,
                       tok[1], a);
  *(turn ? &cal->turn_accel_deg_s2 : &cal->advance_accel_cm_s2) = a;
  return 0;
}

int mgCalibration_parse(const char *text, const char *src, mgCalibration *cal, mgError *err) {
  memset(cal, 0, sizeof *cal);
  snprintf(cal->source, sizeof cal->source, "%s", src);
  cal->spread = mgSpread_default();
  int line = 0, advance_line = 0, turn_line = 0, settle_line = 0, spread_line[2] = {0, 0};
  int accel_line[2] = {0, 0};
  const char *p = text;
  while (*p) {
    line++;
    const char *e = strchr(p, '\n');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    char buf[256];
    if (len >= sizeof buf)
      return mgError_set(err, MG_EXIT_INPUT, "%s:%d: line longer than %zu characters", src,
                         line, sizeof buf - 1);
    memcpy(buf, p, len);
    buf[len] = '\0';
    p = e ? e + 1 : p + len;
    char *hash = strchr(buf, '#');
    if (hash) *hash = '\0';

    char *tok[5];
    int ntok = 0;
    for (char *s = strtok(buf, " \t\r"); s; s = strtok(NULL, " \t\r")) {
      if (ntok == 5) break;
      tok[ntok++] = s;
    }
    if (ntok == 0) continue;
    const char *key = tok[0];
    if (strcmp(key, "spread") == 0) {
      if (setSpread(cal, tok, ntok, src, line, spread_line, err) != 0) return -1;
      continue;
    }
    if (strcmp(key, "accel") == 0) {
      if (setAccel(cal, tok, ntok, src, line, accel_line, err) != 0) return -1;
      continue;
    }
    int is_row = strcmp(key, "speed") == 0 || strcmp(key, "turn") == 0;
    int is_setting = strcmp(key, "advance_percent") == 0 || strcmp(key, "turn_percent") == 0 ||
                     strcmp(key, "settle_s") == 0;
    if (!is_row && !is_setting)
      return mgError_set(err, MG_EXIT_INPUT,
                         "%s:%d: unknown entry '%.40s' (expected speed, turn, advance_percent, "
                         "turn_percent, settle_s, spread or accel)",
                         src, line, key);
    int want = is_row ? 3 : 2;
    if (ntok != want)
      return mgError_set(err, MG_EXIT_INPUT, "%s:%d: %s takes %s", src, line, key,
                         is_row ? "<percent> <rate>" : "one number");
    double a, b = 0;
    if (parseNumber(tok[1], src, line, key, &a, err) != 0) return -1;
    if (is_row && parseNumber(tok[2], src, line, key, &b, err) != 0) return -1;
    int rc;
    if (strcmp(key, "speed") == 0)
      rc = addRow(cal->speed, &cal->nspeed, key, "cm/s", a, b, src, line, err);
    else if (strcmp(key, "turn") == 0)
      rc = addRow(cal->turn, &cal->nturn, key, "deg/s", a, b, src, line, err);
    else
      rc = setSetting(cal, key, a, src, line,
                      strcmp(key, "advance_percent") == 0 ? &advance_line
                      : strcmp(key, "turn_percent") == 0  ? &turn_line
                                                          : &settle_line,
                      err);
    if (rc != 0) return -1;
  }
  /* a missing entry is reported at the end of the file, where it should be */
  int end_line = line > 0 ? line : 1;
  if (cal->nspeed == 0)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: no 'speed <percent> <cm_per_s>' rows", src,
                       end_line);
  if (cal->nturn == 0)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: no 'turn <percent> <deg_per_s>' rows", src,
                       end_line);
  if (!advance_line || !turn_line || !settle_line)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: missing '%s'", src, end_line,
                       !advance_line ? "advance_percent <percent>"
                       : !turn_line  ? "turn_percent <percent>"
                                     : "settle_s <seconds>");
  char where[4200];
  snprintf(where, sizeof where, "%s:%d", src, advance_line);
  if (checkPercent(cal->speed, cal->nspeed, "speed", "advance_percent", "cm/s",
                   cal->advance_percent, MG_EXIT_INPUT, where, err) != 0)
    return -1;
  snprintf(where, sizeof where, "%s:%d", src, turn_line);
  if (checkPercent(cal->turn, cal->nturn, "turn", "turn_percent", "deg/s", cal->turn_percent,
                   MG_EXIT_INPUT, where, err) != 0)
    return -1;
  return 0;
}

int mgCalibration_load(const char *path, mgCalibration *cal, mgError *err) {
  char *text;
  size_t len;
  if (mgFile_read(path, MG_CAL_FILE_MAX, &text, &len, err) != 0) return -1;
  if (strlen(text) != len) {
    free(text);
    return mgError_set(err, MG_EXIT_INPUT, "%s:1: not a text file", path);
  }
  int rc = mgCalibration_parse(text, path, cal, err);
  free(text);
  return rc;
}

int mgCalibration_default(mgCalibration *cal, mgError *err) {
  /* the bundled worlds/ directory (mgWorld_bundledDir: an installed
   * binary's own first) holds the shipped file; without one, the same
   * figures built in */
  char dir[4096];
  if (mgWorld_bundledDir(dir, sizeof dir) == 0) {
    char path[4200];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", dir, MG_CAL_DEFAULT_FILE);
    if (stat(path, &st) == 0) return mgCalibration_load(path, cal, err);
  }
  mgCalibration_builtin(cal);
  return 0;
}

int mgCalibration_apply(const char *path, mgWorld *world, mgSpread *spread, mgError *err) {
  mgCalibration cal;
  double cm_s, deg_s;
  if (mgCalibration_load(path, &cal, err) != 0 ||
      mgCalibration_speedCmS(&cal, cal.advance_percent, &cm_s, err) != 0 ||
      mgCalibration_turnDegS(&cal, cal.turn_percent, &deg_s, err) != 0 ||
      mgWorld_calibrateDrive(world, cm_s / 100.0, deg_s * MG_RAD_PER_DEG, err) != 0)
    return -1;
  *spread = cal.spread;
  return 0;
}
