/* libFuzzer harness: mgCalibration_parse (src/model/calibration.c) on arbitrary
 * text. On success the tables must be the monotone tables the header
 * promises, the chosen percentages drivable, and every timing query
 * finite and non-negative (the exported robot scripts sleep for them). */
#include <math.h>

#include "fuzz.h"
#include "microga/calibration.h"

#define FUZZ_SRC "fuzz.cal"

static void checkTable(const mgCalPoint *t, int n) {
  FUZZ_CHECK(n >= 1 && n <= MG_CAL_ROWS_MAX);
  for (int i = 0; i < n; i++) {
    FUZZ_CHECK(t[i].percent >= 0 && t[i].percent <= 100 && t[i].rate >= 0);
    FUZZ_CHECK(isfinite(t[i].rate));
    if (i > 0) FUZZ_CHECK(t[i].percent > t[i - 1].percent && t[i].rate >= t[i - 1].rate);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = fuzz_text(data, size);
  mgCalibration cal;
  mgError err = {0};
  int rc = mgCalibration_parse(text, FUZZ_SRC, &cal, &err);
  free(text);
  if (rc != 0) {
    fuzz_checkError(&err, FUZZ_SRC);
    return 0;
  }
  FUZZ_CHECK(err.status == 0);
  checkTable(cal.speed, cal.nspeed);
  checkTable(cal.turn, cal.nturn);
  FUZZ_CHECK(cal.advance_percent >= 1 && cal.advance_percent <= 100);
  FUZZ_CHECK(cal.turn_percent >= 1 && cal.turn_percent <= 100);
  FUZZ_CHECK(cal.settle_s >= 0 && cal.settle_s <= 60);

  double rate;
  FUZZ_CHECK(mgCalibration_speedCmS(&cal, cal.advance_percent, &rate, &err) == 0 && rate > 0);
  FUZZ_CHECK(mgCalibration_turnDegS(&cal, cal.turn_percent, &rate, &err) == 0 && rate > 0);
  const double cms[] = {0.5, 10.0, 100.0, 361.0};
  const double deg[] = {0.0, 1e-3, 90.0, -360.0, 36000.0};
  for (size_t i = 0; i < sizeof deg / sizeof deg[0]; i++) {
    double s = mgCalibration_turnSeconds(&cal, deg[i]);
    FUZZ_CHECK(isfinite(s) && s >= 0);
    s = mgCalibration_advanceSeconds(&cal, fabs(deg[i]));
    FUZZ_CHECK(isfinite(s) && s >= 0);
  }
  for (size_t i = 0; i < sizeof cms / sizeof cms[0]; i++) {
    double percent;
    if (mgCalibration_percentForSpeed(&cal, cms[i], &percent, &err) == 0) {
      FUZZ_CHECK(isfinite(percent) && percent >= cal.speed[0].percent &&
                 percent <= cal.speed[cal.nspeed - 1].percent);
    } else {
      FUZZ_CHECK(err.status == MG_EXIT_USAGE);
    }
  }
  return 0;
}
