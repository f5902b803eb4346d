/* Robot calibration: how fast the real Tuk-Tuk drives and turns at a given
 * command percentage, used to time the exported robot scripts.
 *
 * Two monotone tables, interpolated piecewise-linearly and never
 * extrapolated (a percentage outside a table is an error, not a guess):
 *
 *   percent  0 ......... 50 ......... 100
 *   speed    0 cm/s ... 180.5 ... 361 cm/s     (forward speed)
 *   turn     0 deg/s .. 200 ..... 400 deg/s    (spin in place)
 *
 * plus the percentages the scripts drive and turn at, a settle margin
 * waited after every command, the accelerations (`accel advance` /
 * `accel turn` lines; at once without them), and the robot's spread (spread.h): optional
 * `spread turn` / `spread advance` lines, mgSpread_default() without them. The file format is drawn at the top of
 * src/model/calibration.c; worlds/calibration/tuktuk-default.cal is the shipped
 * default (a datasheet estimate that must be measured on the real robot). */
#ifndef MICROGA_CALIBRATION_H
#define MICROGA_CALIBRATION_H

#include "microga/common.h"
#include "microga/spread.h"

#define MG_CAL_ROWS_MAX 32 /* rows in one table */

/* one table row: at `percent` command strength the robot moves at `rate` */
typedef struct mgCalPoint {
  double percent; /* command strength, 0..100 */
  double rate;    /* speed table: cm/s; turn table: deg/s */
} mgCalPoint;

typedef struct mgCalibration {
  char source[4096];                  /* the file it came from, or "built-in" */
  int nspeed;
  mgCalPoint speed[MG_CAL_ROWS_MAX];  /* percent -> forward speed (cm/s), percent increasing */
  int nturn;
  mgCalPoint turn[MG_CAL_ROWS_MAX];   /* percent -> spin rate (deg/s), percent increasing */
  int advance_percent;                /* speed percent the scripts drive at, 1..100 */
  int turn_percent;                   /* speed percent the scripts turn at, 1..100 */
  double settle_s;                    /* wait after each command (s) */
  /* how fast the robot gets up to speed and stops again (symmetric ramps);
   * 0 = at once. The default is the simulated Tuk-Tuk's (model.sdf's
   * maxAcceleration and maxYawAcceleration), so that a command's timing and
   * the simulation are one model of the robot */
  double advance_accel_cm_s2;
  double turn_accel_deg_s2;
  mgSpread spread;                    /* how far the robot strays from a command;
                                         mgSpread_default() unless the file sets it */
} mgCalibration;

/* the shipped default's file name inside the bundled worlds/ directory */
#define MG_CAL_DEFAULT_FILE "calibration/tuktuk-default.cal"

/* parses calibration text; src names it in messages. Errors ("src:line:
 * message", MG_EXIT_INPUT): unknown keys, bad numbers, rows out of order
 * or not monotone, missing keys, a spread term given twice or invalid, and chosen percentages the tables cannot
 * drive at (outside a table, or a rate of zero there). */
int mgCalibration_parse(const char *text, const char *src, mgCalibration *cal, mgError *err);
/* reads and parses a calibration file (MG_EXIT_INPUT when unreadable) */
int mgCalibration_load(const char *path, mgCalibration *cal, mgError *err);
/* the built-in table: the same figures as the shipped file (361 cm/s and
 * 400 deg/s at 100 %, linear from 0; 50 %; settle 0.6 s; the model's
 * accelerations, 150 cm/s^2 and 30 rad/s^2) */
void mgCalibration_builtin(mgCalibration *cal);
/* loads the shipped default from the bundled worlds/ directory (source tree,
 * then installed). Only when no such file exists does it fall back to
 * mgCalibration_builtin (source "built-in"); a shipped file that exists but
 * does not parse is an error, never silently replaced. */
int mgCalibration_default(mgCalibration *cal, mgError *err);

/* forward speed (cm/s) / spin rate (deg/s) at percent, interpolated; -1 with
 * MG_EXIT_USAGE when percent is outside the table */
int mgCalibration_speedCmS(const mgCalibration *cal, double percent, double *cm_s, mgError *err);
int mgCalibration_turnDegS(const mgCalibration *cal, double percent, double *deg_s, mgError *err);
/* the lowest percent (within the table) that reaches cm_s; -1 with
 * MG_EXIT_USAGE naming the table's top speed when it cannot */
int mgCalibration_percentForSpeed(const mgCalibration *cal, double cm_s, double *percent,
                                  mgError *err);

/* sets the drive / turn percentages (e.g. from the command line); -1 with
 * MG_EXIT_USAGE when the tables cannot drive at them */
int mgCalibration_usePercents(mgCalibration *cal, int advance_percent, int turn_percent,
                              mgError *err);

/* how long (s) one advance / turn is commanded at the chosen percentages,
 * without the settle margin; 0 for a zero command. With an acceleration a
 * and the table's rate v, a robot that ramps up at a and, once stopped,
 * ramps down at a covers v T in T = d / v when d >= v^2 / a (what the ramp
 * up loses the ramp down gives back), and a T^2 in T = sqrt(d / a) for a
 * shorter d, when it never reaches v; it then moves on for its ramp down,
 * mgCalibration_*MotionSeconds. cal must have parsed or passed
 * mgCalibration_usePercents. */
double mgCalibration_advanceSeconds(const mgCalibration *cal, double advance_cm);
double mgCalibration_turnSeconds(const mgCalibration *cal, double turn_deg);
/* the whole motion (s) of that command: its time plus the ramp down */
double mgCalibration_advanceMotionSeconds(const mgCalibration *cal, double advance_cm);
double mgCalibration_turnMotionSeconds(const mgCalibration *cal, double turn_deg);

/* --calibration FILE of a run: the robot's measured speeds at the file's
 * advance_percent / turn_percent become world's drive limits, and *spread
 * the file's spread, which the run optimises and validates under */
struct mgWorld;
int mgCalibration_apply(const char *path, struct mgWorld *world, mgSpread *spread, mgError *err);

#endif
