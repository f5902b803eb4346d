/* Plan export: format names, the text export reading back to the identical
 * plan, JSON escaping and timings, what the robot programs contain, and
 * atomic files that never leave half an export behind. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "microga/export.h"

/* the output of one export as a malloc'd string */
static char *exportString(mgExportFormat fmt, const mgPlan *plan, const mgExportInfo *info,
                          const mgCalibration *cal) {
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  mgError err = {0};
  ENSURE(fp != NULL);
  if (mgExport_write(fmt, plan, info, cal, fp, &err) != 0) {
    fprintf(stderr, "export failed: %s\n", err.msg);
    ENSURE(0);
  }
  ENSURE(fclose(fp) == 0);
  return buf;
}

/* a plan decoded from a fixed chromosome, plus values that print awkwardly */
static void samplePlan(mgPlan *plan) {
  mgCodec codec = mgCodec_default();
  mgChromosome c;
  c.nbits = mgCodec_bits(&codec);
  for (int i = 0; i < c.nbits; i++) c.bit[i] = (uint8_t)((i * 7 + i / 5) % 3 == 0);
  mgCodec_decode(&codec, &c, plan);
  ENSURE(plan->n == 12);
  const mgCommand extra[] = {{MG_CMD_TURN, 0.1 + 0.2},          {MG_CMD_ADVANCE, 1e-300},
                             {MG_CMD_TURN, -359.99999999999994}, {MG_CMD_ADVANCE, 0.0},
                             {MG_CMD_TURN, -0.0},                {MG_CMD_ADVANCE, 49.951124144672532}};
  for (size_t i = 0; i < sizeof extra / sizeof extra[0]; i++) plan->cmd[plan->n++] = extra[i];
}

static void testFormatNames(void) {
  const char *names[] = {"text", "json", "arsdk", "node-sumo"};
  const char *exts[] = {"plan", "json", "c", "js"};
  mgError err = {0};
  for (int i = 0; i < 4; i++) {
    mgExportFormat fmt;
    ENSURE(mgExport_parseFormat(names[i], &fmt, &err) == 0);
    ENSURE((int)fmt == i);
    ENSURE(strcmp(mgExport_extension(fmt), exts[i]) == 0);
    ENSURE(strcmp(mgExport_name(fmt), names[i]) == 0);
  }
  mgExportFormat fmt = MG_EXPORT_JSON;
  ENSURE(mgExport_parseFormat("JSON", &fmt, &err) == -1);
  ENSURE(err.status == MG_EXIT_USAGE);
  ENSURE(strstr(err.msg, "'JSON'") && strstr(err.msg, "node-sumo"));
  ENSURE(mgExport_parseFormat("", &fmt, &err) == -1);
}

/* the text export, written with a hostile world name, reads back exactly */
static void testTextRoundTrip(void) {
  mgPlan plan, back;
  mgError err = {0};
  samplePlan(&plan);
  mgExportInfo info = mgExport_defaultInfo();
  info.world = "evil\nturn 999\radvance 5";
  info.has_seed = 1;
  info.seed = UINT64_MAX;
  info.chromosome = "0101";
  info.has_prediction = 1;
  info.final_x_m = 1.98;
  info.final_y_m = -0.02;
  info.final_yaw_deg = 3.5;
  info.distance_m = 0.028;
  char path[] = "test_export_text.plan";
  unlink(path);
  ENSURE(mgExport_writeFile(MG_EXPORT_TEXT, &plan, &info, NULL, path, &err) == 0);
  ENSURE(mgPlan_read(path, &back, &err) == 0);
  ENSURE(back.n == plan.n);
  for (int i = 0; i < plan.n; i++) {
    ENSURE(back.cmd[i].type == plan.cmd[i].type);
    ENSURE(memcmp(&back.cmd[i].value, &plan.cmd[i].value, sizeof(double)) == 0 ||
           back.cmd[i].value == plan.cmd[i].value); /* -0.0 reads as -0 too */
  }
  char *text = exportString(MG_EXPORT_TEXT, &plan, &info, NULL);
  ENSURE(strstr(text, "# world: evil\\x0aturn 999\\x0dadvance 5\n"));
  ENSURE(strstr(text, "# seed: 18446744073709551615\n"));
  ENSURE(strstr(text, "# chromosome: 0101\n"));
  ENSURE(strstr(text, "x 1.9800 m, y -0.0200 m, yaw 3.50 deg; distance to goal 0.0280 m"));
  free(text);
  unlink(path);
}

static void testJson(void) {
  mgPlan plan = {.n = 4,
                 .cmd = {{MG_CMD_TURN, 90}, {MG_CMD_ADVANCE, 50}, {MG_CMD_TURN, -45},
                         {MG_CMD_ADVANCE, 0}}};
  mgCalibration cal;
  mgCalibration_builtin(&cal);
  mgExportInfo info = mgExport_defaultInfo();
  info.world = "a\"b\\c\x01\xc3\xa9\xff.world"; /* quote, backslash, control, é, bad byte */
  info.version = "9.9";
  char *json = exportString(MG_EXPORT_JSON, &plan, &info, &cal);
  ENSURE(strstr(json, "\"world\": \"a\\\"b\\\\c\\u0001\xc3\xa9\\ufffd.world\""));
  ENSURE(strstr(json, "{\"index\": 1, \"type\": \"turn\", \"degrees\": 90, \"duration_s\": 0.45}"));
  /* shortest form that reads back to sqrt(50 / 150) exactly: 50 cm at
   * 180.5 cm/s with the model's 150 cm/s^2 ramps never reaches full speed */
  ENSURE(strstr(json, "{\"index\": 2, \"type\": \"advance\", \"centimetres\": 50, "
                      "\"duration_s\": 0.5773502691896257}"));
  /* and the digits written read back to the exact seconds the calibration gives */
  const char *d = strstr(json, "\"centimetres\": 50, \"duration_s\": ");
  ENSURE(d && strtod(d + strlen("\"centimetres\": 50, \"duration_s\": "), NULL) ==
                  mgCalibration_advanceSeconds(&cal, 50));
  ENSURE(strstr(json, "{\"index\": 3, \"type\": \"turn\", \"degrees\": -45, \"duration_s\": 0.225}"));
  ENSURE(strstr(json, "\"total_duration_s\": 1.2523502691896258,"));
  ENSURE(strstr(json, "{\"index\": 4, \"type\": \"advance\", \"centimetres\": 0, \"duration_s\": 0}"));
  ENSURE(strstr(json, "\"seed\": null"));
  ENSURE(strstr(json, "\"chromosome\": null"));
  ENSURE(strstr(json, "\"predicted_final_pose\": null"));
  ENSURE(strstr(json, "\"microga_version\": \"9.9\""));
  ENSURE(strstr(json, "\"source\": \"built-in\""));
  ENSURE(strstr(json, "\"advance_speed_cm_s\": 180.5"));
  free(json);
}

static void testRobotPrograms(void) {
  mgPlan plan = {.n = 3, .cmd = {{MG_CMD_TURN, -200}, {MG_CMD_ADVANCE, 36.1}, {MG_CMD_TURN, 30}}};
  mgCalibration cal;
  mgCalibration_builtin(&cal);
  mgExportInfo info = mgExport_defaultInfo();
  info.world = "maze */ int x; /* .world";
  char *c = exportString(MG_EXPORT_ARSDK, &plan, &info, &cal);
  /* the comment stays shut, and opens no other (-Wcomment) */
  ENSURE(strstr(c, "world: maze *\\x2f int x; \\x2f* .world\n") != NULL);
  ENSURE(strstr(c, "{TURN, -3.490658503988659, 1}, /* command 1 of 3: turn -200 (deg)"));
  /* the radians written read back to the exact turn the plan asks for */
  const char *r = strstr(c, "{TURN, ");
  ENSURE(r && strtod(r + strlen("{TURN, "), NULL) == -200.0 / MG_DEG_PER_RAD);
  /* 36.1 cm with the model's ramps: held sqrt(36.1 / 150) s (never at 180.5 cm/s) */
  ENSURE(strstr(c, "{ADVANCE, 0.0, 0.49057789051960615}, /* command 2 of 3: advance 36.1 (cm)"));
  ENSURE(strstr(c, "{TURN, 0.5235987755982988, 0.15}, /* command 3 of 3: turn 30 (deg)"));
  ENSURE(strstr(c, "ARDISCOVERY_Device_InitWifi(device, ARDISCOVERY_PRODUCT_JS, \"JS\""));
  ENSURE(strstr(c, "#define JS_IP_ADDRESS \"192.168.2.1\""));
  ENSURE(strstr(c, "#define JS_DISCOVERY_PORT 44444"));
  ENSURE(strstr(c, "js->sendPilotingAddCapOffset(js, (float)piece_rad)"));
  ENSURE(strstr(c, "js->setPilotingPCMD(js, 1, ADVANCE_PERCENT, 0)"));
  ENSURE(strstr(c, "#define ADVANCE_PERCENT 50"));
  ENSURE(strstr(c, "#define SETTLE_S 0.6 "));
  ENSURE(strstr(c, "ARCONTROLLER_Device_Delete(&deviceController);"));
  free(c);
  char *js = exportString(MG_EXPORT_NODE_SUMO, &plan, &info, &cal);
  ENSURE(strstr(js, "var sumo = require('node-sumo');"));
  ENSURE(strstr(js, "{ action: 'right', speed: 50, ms: 1000 }"));
  ENSURE(strstr(js, "{ action: 'forward', speed: 50, ms: 490.57789051960617 }"));
  ENSURE(strstr(js, "{ action: 'left', speed: 50, ms: 150 }"));
  ENSURE(strstr(js, "var SETTLE_MS = 600;"));
  ENSURE(strstr(js, "process.exit(code)"));
  free(js);
}

static void testErrorsLeaveNoFile(void) {
  mgPlan plan = {.n = 2, .cmd = {{MG_CMD_TURN, 10}, {MG_CMD_ADVANCE, -1}}};
  mgError err = {0};
  char path[] = "test_export_atomic.json";
  char tmp[64];
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  ENSURE(mgFile_writeAtomic(path, "old\n", 4, &err) == 0);
  /* a negative advance is no plan for a robot that does not reverse */
  ENSURE(mgExport_writeFile(MG_EXPORT_JSON, &plan, NULL, NULL, path, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "command 2") && strstr(err.msg, "negative"));
  char *text;
  ENSURE(mgFile_read(path, 64, &text, NULL, &err) == 0);
  ENSURE(strcmp(text, "old\n") == 0); /* the old file is untouched */
  free(text);
  ENSURE(access(tmp, F_OK) != 0);     /* and no temporary is left */
  plan.n = 0;
  ENSURE(mgExport_writeFile(MG_EXPORT_TEXT, &plan, NULL, NULL, path, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "no commands"));
  /* a calibration filled in by hand is checked too */
  mgCalibration cal;
  mgCalibration_builtin(&cal);
  cal.advance_percent = 0;
  plan.n = 1;
  ENSURE(mgExport_writeFile(MG_EXPORT_ARSDK, &plan, NULL, &cal, path, &err) == -1);
  ENSURE(strstr(err.msg, "advance percent"));
  ENSURE(mgExport_writeFile(MG_EXPORT_TEXT, &plan, NULL, NULL, "no-such-dir/x.plan", &err) == -1);
  ENSURE(err.status == MG_EXIT_RUNTIME);
  /* a good export replaces the old file whole */
  ENSURE(mgExport_writeFile(MG_EXPORT_JSON, &plan, NULL, NULL, path, &err) == 0);
  ENSURE(mgFile_read(path, 1 << 16, &text, NULL, &err) == 0);
  /* turn 10 is shorter than 200^2 / 1718.9 deg: held sqrt(10 / 1718.9) s */
  ENSURE(text[0] == '{' && strstr(text, "\"total_duration_s\": 0.07627426940531408,"));
  free(text);
  ENSURE(access(tmp, F_OK) != 0);
  unlink(path);
}

int main(void) {
  testFormatNames();
  testTextRoundTrip();
  testJson();
  testRobotPrograms();
  testErrorsLeaveNoFile();
  return 0;
}
