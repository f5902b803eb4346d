/* Calibration tables: parsing (with file:line errors), piecewise-linear
 * interpolation, inversion, timing, and that the shipped default file says
 * the same as the built-in table. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ensure.h"
#include "microga/calibration.h"

/* a calibration with a dead zone and uneven rows, as a measured one looks */
static const char measured[] =
    "# measured on the lab floor\n"
    "speed 10 0\n"
    "speed 30 60      # cm/s\n"
    "speed 60 150\n"
    "speed 80 210\n"
    "\n"
    "turn  20 90\r\n" /* CRLF line endings read too */
    "turn  80 330\r\n"
    "advance_percent 60\n"
    "turn_percent    50\n"
    "settle_s 0.25\n";

static void testBuiltin(void) {
  mgCalibration cal;
  double v;
  mgCalibration_builtin(&cal);
  ENSURE(strcmp(cal.source, "built-in") == 0);
  ENSURE(mgCalibration_speedCmS(&cal, 50, &v, NULL) == 0);
  ENSURE_NEAR(v, 180.5, 1e-12);
  ENSURE(mgCalibration_speedCmS(&cal, 100, &v, NULL) == 0);
  ENSURE_NEAR(v, 361.0, 1e-12);
  ENSURE(mgCalibration_turnDegS(&cal, 50, &v, NULL) == 0);
  ENSURE_NEAR(v, 200.0, 1e-12);
  ENSURE(cal.advance_percent == 50 && cal.turn_percent == 50);
  ENSURE_NEAR(cal.settle_s, 0.6, 0);
  /* the simulated Tuk-Tuk's ramps: 1.5 m/s^2 and 30 rad/s^2 */
  ENSURE_NEAR(cal.advance_accel_cm_s2, 150.0, 0);
  ENSURE_NEAR(cal.turn_accel_deg_s2, 30.0 * 180.0 / MG_PI, 1e-12);
  /* the contract the JSON test relies on: 50 cm at 50 % (180.5 cm/s) is
   * shorter than 180.5^2 / 150 = 217 cm, so the robot never reaches
   * 180.5 cm/s: held sqrt(50 / 150) s, then as long again to stop */
  ENSURE_NEAR(mgCalibration_advanceSeconds(&cal, 50.0), sqrt(50.0 / 150.0), 1e-15);
  ENSURE_NEAR(mgCalibration_advanceMotionSeconds(&cal, 50.0), 2 * sqrt(50.0 / 150.0), 1e-15);
  /* 90 deg is longer than 200^2 / 1718.9 = 23.3 deg: held 90 / 200 s, and
   * the ramp down (200 / 1718.9 s) follows */
  ENSURE_NEAR(mgCalibration_turnSeconds(&cal, -90.0), 0.45, 1e-15);
  ENSURE_NEAR(mgCalibration_turnMotionSeconds(&cal, -90.0), 0.45 + 200.0 / cal.turn_accel_deg_s2,
              1e-15);
  ENSURE_NEAR(mgCalibration_turnSeconds(&cal, 360.0), 1.8, 1e-15);
  ENSURE(mgCalibration_advanceMotionSeconds(&cal, 0.0) == 0.0);
  ENSURE(mgCalibration_advanceSeconds(&cal, 0.0) == 0.0);
  ENSURE(mgCalibration_turnSeconds(&cal, 0.0) == 0.0);
}

/* the shipped file and the fallback table must never drift apart */
static void testDefaultIsShippedFile(void) {
  mgCalibration def, builtin;
  mgError err = {0};
  ENSURE(mgCalibration_default(&def, &err) == 0);
  ENSURE(strstr(def.source, MG_CAL_DEFAULT_FILE) != NULL);
  mgCalibration_builtin(&builtin);
  ENSURE(def.nspeed == builtin.nspeed && def.nturn == builtin.nturn);
  for (int i = 0; i < def.nspeed; i++) {
    ENSURE(def.speed[i].percent == builtin.speed[i].percent);
    ENSURE(def.speed[i].rate == builtin.speed[i].rate);
  }
  for (int i = 0; i < def.nturn; i++) {
    ENSURE(def.turn[i].percent == builtin.turn[i].percent);
    ENSURE(def.turn[i].rate == builtin.turn[i].rate);
  }
  ENSURE(def.advance_percent == builtin.advance_percent);
  ENSURE(def.turn_percent == builtin.turn_percent);
  ENSURE(def.settle_s == builtin.settle_s);
  ENSURE(def.advance_accel_cm_s2 == builtin.advance_accel_cm_s2);
  ENSURE(def.turn_accel_deg_s2 == builtin.turn_accel_deg_s2);
}

static void testInterpolation(void) {
  mgCalibration cal;
  mgError err = {0};
  double v;
  ENSURE(mgCalibration_parse(measured, "lab.cal", &cal, &err) == 0);
  ENSURE(cal.nspeed == 4 && cal.nturn == 2);
  const double at[][2] = {{10, 0}, {20, 30}, {30, 60}, {45, 105}, {60, 150}, {70, 180}, {80, 210}};
  for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
    ENSURE(mgCalibration_speedCmS(&cal, at[i][0], &v, &err) == 0);
    ENSURE_NEAR(v, at[i][1], 1e-12);
  }
  ENSURE(mgCalibration_turnDegS(&cal, 50, &v, &err) == 0);
  ENSURE_NEAR(v, 210.0, 1e-12);
  /* never extrapolated */
  ENSURE(mgCalibration_speedCmS(&cal, 9.99, &v, &err) == -1);
  ENSURE(err.status == MG_EXIT_USAGE);
  ENSURE(strstr(err.msg, "lab.cal") && strstr(err.msg, "10% to 80%"));
  ENSURE(mgCalibration_speedCmS(&cal, 80.01, &v, &err) == -1);
  ENSURE(mgCalibration_turnDegS(&cal, 19, &v, &err) == -1);
  /* timing at the chosen 60 % (150 cm/s) and 50 % (210 deg/s) */
  ENSURE_NEAR(mgCalibration_advanceSeconds(&cal, 30.0), 0.2, 1e-15);
  ENSURE_NEAR(mgCalibration_turnSeconds(&cal, -105.0), 0.5, 1e-15);
  ENSURE_NEAR(cal.settle_s, 0.25, 0);
}

/* accel lines: optional ramps; without them a rate is reached at once */
static void testAccel(void) {
  mgCalibration cal;
  mgError err = {0};
  ENSURE(mgCalibration_parse(measured, "lab.cal", &cal, &err) == 0);
  ENSURE(cal.advance_accel_cm_s2 == 0 && cal.turn_accel_deg_s2 == 0);
  ENSURE_NEAR(mgCalibration_advanceMotionSeconds(&cal, 30.0), 0.2, 1e-15);
  char text[1024];
  snprintf(text, sizeof text, "%saccel advance 100\naccel turn 420\n", measured);
  ENSURE(mgCalibration_parse(text, "ramp.cal", &cal, &err) == 0);
  /* 150 cm/s at 60 %: 150^2 / 100 = 225 cm, so 30 cm is held sqrt(0.3) s */
  ENSURE_NEAR(mgCalibration_advanceSeconds(&cal, 30.0), sqrt(0.3), 1e-15);
  /* 210 deg/s at 50 %: 210^2 / 420 = 105 deg, so 210 deg is held 1 s and
   * stops 0.5 s later */
  ENSURE_NEAR(mgCalibration_turnSeconds(&cal, 210.0), 1.0, 1e-15);
  ENSURE_NEAR(mgCalibration_turnMotionSeconds(&cal, -210.0), 1.5, 1e-15);
  const char *bad[][2] = {{"accel advance 0\n", "must be above 0"},
                          {"accel advance -5\n", "must be above 0"},
                          {"accel sideways 5\n", "accel takes"},
                          {"accel turn\n", "accel takes"},
                          {"accel turn 5\naccel turn 6\n", "set twice"},
                          {"accel turn x\n", "not a finite number"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    snprintf(text, sizeof text, "%s%s", measured, bad[k][0]);
    ENSURE(mgCalibration_parse(text, "bad.cal", &cal, &err) == -1);
    ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "bad.cal:") && strstr(err.msg, bad[k][1]));
  }
}

static void testInverse(void) {
  mgCalibration cal;
  mgError err = {0};
  double p;
  ENSURE(mgCalibration_parse(measured, "lab.cal", &cal, &err) == 0);
  ENSURE(mgCalibration_percentForSpeed(&cal, 105, &p, &err) == 0);
  ENSURE_NEAR(p, 45.0, 1e-12);
  ENSURE(mgCalibration_percentForSpeed(&cal, 210, &p, &err) == 0);
  ENSURE_NEAR(p, 80.0, 1e-12);
  ENSURE(mgCalibration_percentForSpeed(&cal, 1e-6, &p, &err) == 0);
  ENSURE(p > 10.0 && p < 10.001); /* just out of the dead zone */
  ENSURE(mgCalibration_percentForSpeed(&cal, 211, &p, &err) == -1);
  ENSURE(err.status == MG_EXIT_USAGE && strstr(err.msg, "tops out at 210 cm/s"));
  ENSURE(mgCalibration_percentForSpeed(&cal, 0, &p, &err) == -1);
  /* on a flat stretch the lowest percent that reaches the speed wins */
  const char flat[] = "speed 0 0\nspeed 50 100\nspeed 70 100\nspeed 100 200\n"
                      "turn 0 0\nturn 100 400\nadvance_percent 50\nturn_percent 50\n"
                      "settle_s 0\n";
  ENSURE(mgCalibration_parse(flat, "flat.cal", &cal, &err) == 0);
  ENSURE(mgCalibration_percentForSpeed(&cal, 100, &p, &err) == 0);
  ENSURE_NEAR(p, 50.0, 1e-12);
  ENSURE(mgCalibration_percentForSpeed(&cal, 150, &p, &err) == 0);
  ENSURE_NEAR(p, 85.0, 1e-12);
}

static void testUsePercents(void) {
  mgCalibration cal;
  mgError err = {0};
  ENSURE(mgCalibration_parse(measured, "lab.cal", &cal, &err) == 0);
  ENSURE(mgCalibration_usePercents(&cal, 30, 80, &err) == 0);
  ENSURE(cal.advance_percent == 30 && cal.turn_percent == 80);
  ENSURE_NEAR(mgCalibration_advanceSeconds(&cal, 60.0), 1.0, 1e-15);
  ENSURE_NEAR(mgCalibration_turnSeconds(&cal, 330.0), 1.0, 1e-15);
  /* outside the table, or in the dead zone: refused, nothing changed */
  ENSURE(mgCalibration_usePercents(&cal, 90, 50, &err) == -1);
  ENSURE(err.status == MG_EXIT_USAGE && strstr(err.msg, "outside the speed table"));
  ENSURE(mgCalibration_usePercents(&cal, 10, 50, &err) == -1);
  ENSURE(strstr(err.msg, "rate of 0"));
  ENSURE(mgCalibration_usePercents(&cal, 50, 10, &err) == -1);
  ENSURE(strstr(err.msg, "turn table"));
  ENSURE(cal.advance_percent == 30 && cal.turn_percent == 80);
}

/* each malformed file names its line and what is wrong */
static void testParseErrors(void) {
  static const char tail[] = "turn 0 0\nturn 100 400\nadvance_percent 50\nturn_percent 50\n"
                             "settle_s 0.5\n";
  struct {
    const char *head; /* lines before tail */
    const char *expect;
  } cases[] = {
      {"speed 0 0\nspeed 50 100\nspeed 40 120\n", "bad.cal:3: speed rows must be in increasing"},
      {"speed 0 0\nspeed 50 100\nspeed 50 120\n", "bad.cal:3: speed rows must be in increasing"},
      {"speed 0 0\nspeed 50 100\nspeed 60 90\n", "bad.cal:3: speed table is not monotone"},
      {"speed 0 0\nspeed 100 3x61\n", "bad.cal:2: speed: '3x61' is not a finite number"},
      {"speed 0 0\nspeed 100 inf\n", "bad.cal:2: speed: 'inf' is not a finite number"},
      {"speed 0 0\nspeed 101 361\n", "bad.cal:2: speed: percent 101 is outside 0..100"},
      {"speed 0 -1\nspeed 100 361\n", "bad.cal:1: speed: a rate of -1 cm/s is negative"},
      {"speed 0 0 0\n", "bad.cal:1: speed takes <percent> <rate>"},
      {"speed 0\n", "bad.cal:1: speed takes <percent> <rate>"},
      {"sped 0 0\n", "bad.cal:1: unknown entry 'sped'"},
      {"speed 0 0\nspeed 100 361\nsettle_s 1\n", "bad.cal:8: settle_s is set twice (first on line 3)"},
      {"speed 0 0\nspeed 100 361\nsettle_s 1 2\n", "bad.cal:3: settle_s takes one number"},
      {"speed 0 0\nspeed 100 361\nadvance_percent 10\n", "bad.cal:6: advance_percent is set twice"},
      {"", "bad.cal:5: no 'speed <percent> <cm_per_s>' rows"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char text[1024];
    mgCalibration cal;
    mgError err = {0};
    snprintf(text, sizeof text, "%s%s", cases[i].head, tail);
    ENSURE(mgCalibration_parse(text, "bad.cal", &cal, &err) == -1);
    if (err.status != MG_EXIT_INPUT || !strstr(err.msg, cases[i].expect)) {
      fprintf(stderr, "case %zu: got '%s', expected '%s'\n", i, err.msg, cases[i].expect);
      ENSURE(0);
    }
  }
  struct {
    const char *text;
    const char *expect;
  } whole[] = {
      {"speed 0 0\nspeed 100 361\nturn 0 0\nturn 100 400\nadvance_percent 50\nturn_percent 50\n",
       "bad.cal:6: missing 'settle_s <seconds>'"},
      {"speed 0 0\nspeed 100 361\nadvance_percent 50\n", "bad.cal:3: no 'turn <percent>"},
      {"speed 0 0\nspeed 100 361\nturn 0 0\nturn 100 400\nadvance_percent 50.5\n",
       "bad.cal:5: advance_percent must be a whole percent from 1 to 100, not 50.5"},
      {"speed 0 0\nspeed 100 361\nturn 0 0\nturn 100 400\nadvance_percent 0\n",
       "bad.cal:5: advance_percent must be a whole percent"},
      {"speed 0 0\nspeed 100 361\nturn 0 0\nturn 100 400\nadvance_percent 50\nturn_percent 50\n"
       "settle_s 61\n",
       "bad.cal:7: settle_s must be 0 to 60 s, not 61"},
      /* the chosen percent must be in the table, at a rate above zero */
      {"speed 0 0\nspeed 40 150\nturn 0 0\nturn 100 400\nadvance_percent 60\nturn_percent 50\n"
       "settle_s 0.5\n",
       "bad.cal:5: advance_percent 60 is outside the speed table (0% to 40%)"},
      {"speed 0 0\nspeed 30 0\nspeed 100 300\nturn 0 0\nturn 100 400\nadvance_percent 20\n"
       "turn_percent 50\nsettle_s 0.5\n",
       "bad.cal:6: advance_percent 20 gives a rate of 0 cm/s"},
      {"speed 0 0\nspeed 100 361\nturn 0 0\nturn 40 400\nturn_percent 50\nadvance_percent 50\n"
       "settle_s 0.5\n",
       "bad.cal:5: turn_percent 50 is outside the turn table"},
      {"", "bad.cal:1: no 'speed"},
  };
  for (size_t i = 0; i < sizeof whole / sizeof whole[0]; i++) {
    mgCalibration cal;
    mgError err = {0};
    ENSURE(mgCalibration_parse(whole[i].text, "bad.cal", &cal, &err) == -1);
    if (err.status != MG_EXIT_INPUT || !strstr(err.msg, whole[i].expect)) {
      fprintf(stderr, "whole case %zu: got '%s', expected '%s'\n", i, err.msg, whole[i].expect);
      ENSURE(0);
    }
  }
}

static void testLoadErrors(void) {
  mgCalibration cal;
  mgError err = {0};
  ENSURE(mgCalibration_load("no-such-dir/none.cal", &cal, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "no-such-dir/none.cal"));
}

int main(void) {
  testBuiltin();
  testDefaultIsShippedFile();
  testInterpolation();
  testInverse();
  testAccel();
  testUsePercents();
  testParseErrors();
  testLoadErrors();
  return 0;
}
