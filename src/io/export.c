/* Plan export: text, JSON, ARSDK3 C and node-sumo JavaScript
 * (formats listed in include/microga/export.h).
 *
 * JSON shape (numbers in the units their names say; unknown values null):
 *
 *   {"format": "microga-plan", "format_version": 1,
 *    "units": {"degrees": "...", "centimetres": "...", ...},
 *    "commands": [{"index": 1, "type": "turn", "degrees": 45.5, "duration_s": 0.2275},
 *                 {"index": 2, "type": "advance", "centimetres": 50, "duration_s": 0.277},
 *                 ...],
 *    "total_duration_s": <sum of duration_s>,
 *    "motion_duration_s": <the same with every command's ramp down>,
 *    "settle_s": 0.5, "script_duration_s": <total + settle_s per moving command>,
 *    "calibration": {"source", "advance_percent", "advance_speed_cm_s",
 *                    "turn_percent", "turn_rate_deg_s", "settle_s",
 *                    "advance_accel_cm_s2", "turn_accel_deg_s2"},
 *    "provenance": {"world", "seed", "chromosome", "predicted_final_pose":
 *                   {"x_m", "y_m", "yaw_deg"}, "predicted_distance_m",
 *                   "predicted_collision", ["spread_success_rate", "spread_samples",]
 *                   "microga_version"}}
 *
 * The spread keys appear only when the info has them (the optimiser's
 * validation of its best plan under the robot's spread), so an export
 * without them is what it always was.
 *
 * duration_s is how long a command is held, from the calibration's rates
 * and ramps (mgCalibration_advanceSeconds: the robot still moves for its
 * ramp down after it, which settle_s must cover); the robot
 * programs skip zero commands and wait settle_s more after every other one
 * so it has stopped before the next starts (the ARSDK program settles after
 * each quarter-turn piece of a long turn, so it takes a little longer). JSON strings are escaped; bytes that are not UTF-8 become
 * U+FFFD. Text that goes into comments of the generated programs and plan
 * files is printable ASCII with everything else escaped (commentPut). */
#include "microga/export.h"
#include "export_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef MICROGA_VERSION
#define MICROGA_VERSION "unknown"
#endif


typedef struct {
  const char *name;
  const char *ext;
} mgFormatName;

static const mgFormatName formats[] = {
    [MG_EXPORT_TEXT] = {"text", "plan"},
    [MG_EXPORT_JSON] = {"json", "json"},
    [MG_EXPORT_ARSDK] = {"arsdk", "c"},
    [MG_EXPORT_NODE_SUMO] = {"node-sumo", "js"},
    [MG_EXPORT_ROS2] = {"ros2", "py"},
};
#define MG_NFORMATS ((int)(sizeof formats / sizeof formats[0]))

mgExportInfo mgExport_defaultInfo(void) {
  mgExportInfo info;
  memset(&info, 0, sizeof info);
  return info;
}

int mgExport_parseFormat(const char *name, mgExportFormat *fmt, mgError *err) {
  for (int i = 0; i < MG_NFORMATS; i++)
    if (strcmp(name, formats[i].name) == 0) {
      *fmt = (mgExportFormat)i;
      return 0;
    }
  return mgError_set(err, MG_EXIT_USAGE,
                     "unknown export format '%.100s' (expected text, json, arsdk, node-sumo or ros2)",
                     name);
}

const char *mgExport_name(mgExportFormat fmt) {
  return (int)fmt >= 0 && (int)fmt < MG_NFORMATS ? formats[fmt].name : "unknown";
}

const char *mgExport_extension(mgExportFormat fmt) {
  return (int)fmt >= 0 && (int)fmt < MG_NFORMATS ? formats[fmt].ext : "out";
}

/* --- formatting and checks ---------------------------------------------- */

/* text written for a one-line comment of C, JS, Python or a plan file, as
 * printable ASCII: every other byte (controls, DEL, UTF-8 and so also
 * U+2028/U+2029, which end a JS line comment) becomes \xNN, a backslash
 * too, so a name reads back unambiguously and can never end the comment
 * (no line break, no backslash-newline splice); a '/' beside a '*' becomes
 * \x2f, so no block comment ends or opens (-Wcomment), and the second '?' of
 * "??" becomes \x3f, so no trigraph forms */
static void commentPut(FILE *fp, const char *text) {
  const char *s = text ? text : "";
  for (const char *p = s; *p; p++) {
    unsigned char c = (unsigned char)*p;
    int star_slash = c == '/' && ((p > s && p[-1] == '*') || p[1] == '*');
    int trigraph = c == '?' && p > s && p[-1] == '?';
    if (c < 0x20 || c > 0x7e || c == '\\' || star_slash || trigraph)
      fprintf(fp, "\\x%02x", c);
    else
      fputc(c, fp);
  }
}

/* the shortest %g form of v that reads back to the same double (at most
 * 17 digits), so 0.45 prints as 0.45 and not 0.45000000000000001 */
static const char *shortest(double v, char buf[32]) {
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(buf, 32, "%.*g", digits, v);
    if (strtod(buf, NULL) == v) break;
  }
  return buf;
}

/* a JSON number that reads back to the same double, or null */
static void jsonNumber(FILE *fp, double v) {
  char buf[32];
  fputs(isfinite(v) ? shortest(v, buf) : "null", fp);
}

/* the plan's commands are what every format can express */
static int checkPlan(const mgPlan *plan, mgError *err) {
  if (plan->n < 1 || plan->n > MG_PLAN_MAX)
    return mgError_set(err, MG_EXIT_INPUT, "the plan has no commands to export");
  for (int i = 0; i < plan->n; i++) {
    const mgCommand *c = &plan->cmd[i];
    if (!isfinite(c->value) || (c->type != MG_CMD_TURN && c->type != MG_CMD_ADVANCE))
      return mgError_set(err, MG_EXIT_INPUT, "plan command %d is not a finite turn or advance",
                         i + 1);
    if (c->type == MG_CMD_ADVANCE && c->value < 0)
      return mgError_set(err, MG_EXIT_INPUT,
                         "plan command %d: advance of %g cm is negative (the robot does not "
                         "reverse)",
                         i + 1, c->value);
  }
  return 0;
}

/* the calibrated rates at the chosen percentages (cal already validated) */
static void rates(const mgCalibration *cal, double *cm_s, double *deg_s) {
  if (mgCalibration_speedCmS(cal, cal->advance_percent, cm_s, NULL) != 0) *cm_s = 0;
  if (mgCalibration_turnDegS(cal, cal->turn_percent, deg_s, NULL) != 0) *deg_s = 0;
}

static double commandSeconds(const mgCalibration *cal, const mgCommand *c) {
  return c->type == MG_CMD_TURN ? mgCalibration_turnSeconds(cal, c->value)
                                : mgCalibration_advanceSeconds(cal, c->value);
}

/* the command's whole motion, its ramp down included (s) */
static double motionSeconds(const mgCalibration *cal, const mgCommand *c) {
  return c->type == MG_CMD_TURN ? mgCalibration_turnMotionSeconds(cal, c->value)
                                : mgCalibration_advanceMotionSeconds(cal, c->value);
}

/* motion plus one settle margin per command that moves (s) */
static double scriptSeconds(const mgCalibration *cal, const mgPlan *plan) {
  double total_s = 0;
  for (int i = 0; i < plan->n; i++) {
    double s = commandSeconds(cal, &plan->cmd[i]);
    total_s += s > 0 ? s + cal->settle_s : 0;
  }
  return total_s;
}

/* "turn 45.5" / "advance 17.6", as the plan file writes it */
static void commandText(const mgCommand *c, char *buf, size_t size) {
  char num[32];
  snprintf(buf, size, "%s %s", c->type == MG_CMD_TURN ? "turn" : "advance",
           shortest(c->value, num));
}

/* provenance lines, each starting with prefix (a comment leader) */
static void provenance(FILE *fp, const char *prefix, const mgExportInfo *info) {
  fprintf(fp, "%sexported by microga ", prefix);
  commentPut(fp, info->version ? info->version : MICROGA_VERSION);
  if (info->world) {
    fprintf(fp, "\n%sworld: ", prefix);
    commentPut(fp, info->world);
  }
  fputc('\n', fp);
  if (info->has_seed) fprintf(fp, "%sseed: %llu\n", prefix, (unsigned long long)info->seed);
  if (info->chromosome) {
    fprintf(fp, "%schromosome: ", prefix);
    commentPut(fp, info->chromosome);
    fputc('\n', fp);
  }
  if (info->has_prediction)
    fprintf(fp,
            "%spredicted final pose (simulation): x %.4f m, y %.4f m, yaw %.2f deg; "
            "distance to goal %.4f m%s\n",
            prefix, info->final_x_m, info->final_y_m, info->final_yaw_deg, info->distance_m,
            info->collided ? " (touched an obstacle)" : "");
  if (info->has_spread)
    fprintf(fp,
            "%sunder the robot's spread (simulation): reached the goal untouched in %.1f %% of "
            "%ld executions\n",
            prefix, 100 * info->spread_success_rate, info->spread_samples);
}

/* --- text --------------------------------------------------------------- */

static void writeText(const mgPlan *plan, const mgExportInfo *info, FILE *fp) {
  fputs("# microga plan: one command a line, 'turn <degrees>' (+ = counter-clockwise seen\n"
        "# from above) or 'advance <centimetres>'\n",
        fp);
  provenance(fp, "# ", info);
  mgPlan_write(plan, fp);
}

/* --- json --------------------------------------------------------------- */

static void writeJson(const mgPlan *plan, const mgExportInfo *info, const mgCalibration *cal,
                      FILE *fp) {
  double cm_s, deg_s, total_s = 0, motion_s = 0;
  rates(cal, &cm_s, &deg_s);
  fputs("{\n  \"format\": \"microga-plan\",\n  \"format_version\": 1,\n", fp);
  fputs("  \"units\": {\"degrees\": \"degrees, positive = counter-clockwise seen from above\", "
        "\"centimetres\": \"centimetres, straight ahead\", \"duration_s\": \"seconds the "
        "command is held, from the calibration's rates and ramps\", \"x_m\": \"metres\", \"yaw_deg\": \"degrees\"},\n",
        fp);
  fputs("  \"commands\": [\n", fp);
  for (int i = 0; i < plan->n; i++) {
    const mgCommand *c = &plan->cmd[i];
    double s = commandSeconds(cal, c);
    total_s += s;
    motion_s += motionSeconds(cal, c);
    fprintf(fp, "    {\"index\": %d, \"type\": \"%s\", \"%s\": ", i + 1,
            c->type == MG_CMD_TURN ? "turn" : "advance",
            c->type == MG_CMD_TURN ? "degrees" : "centimetres");
    jsonNumber(fp, c->value);
    fputs(", \"duration_s\": ", fp);
    jsonNumber(fp, s);
    fprintf(fp, "}%s\n", i + 1 < plan->n ? "," : "");
  }
  fputs("  ],\n  \"total_duration_s\": ", fp);
  jsonNumber(fp, total_s);
  fputs(",\n  \"motion_duration_s\": ", fp);
  jsonNumber(fp, motion_s);
  fputs(",\n  \"settle_s\": ", fp);
  jsonNumber(fp, cal->settle_s);
  fputs(",\n  \"script_duration_s\": ", fp);
  jsonNumber(fp, scriptSeconds(cal, plan));
  fputs(",\n  \"calibration\": {\"source\": ", fp);
  mgJson_string(fp, cal->source);
  fprintf(fp, ", \"advance_percent\": %d, \"advance_speed_cm_s\": ", cal->advance_percent);
  jsonNumber(fp, cm_s);
  fprintf(fp, ", \"turn_percent\": %d, \"turn_rate_deg_s\": ", cal->turn_percent);
  jsonNumber(fp, deg_s);
  fputs(", \"settle_s\": ", fp);
  jsonNumber(fp, cal->settle_s);
  fputs(", \"advance_accel_cm_s2\": ", fp);
  jsonNumber(fp, cal->advance_accel_cm_s2);
  fputs(", \"turn_accel_deg_s2\": ", fp);
  jsonNumber(fp, cal->turn_accel_deg_s2);
  fputs("},\n  \"provenance\": {\"world\": ", fp);
  mgJson_string(fp, info->world);
  fputs(", \"seed\": ", fp);
  if (info->has_seed)
    fprintf(fp, "%llu", (unsigned long long)info->seed);
  else
    fputs("null", fp);
  fputs(", \"chromosome\": ", fp);
  mgJson_string(fp, info->chromosome);
  if (info->has_prediction) {
    fputs(", \"predicted_final_pose\": {\"x_m\": ", fp);
    jsonNumber(fp, info->final_x_m);
    fputs(", \"y_m\": ", fp);
    jsonNumber(fp, info->final_y_m);
    fputs(", \"yaw_deg\": ", fp);
    jsonNumber(fp, info->final_yaw_deg);
    fputs("}, \"predicted_distance_m\": ", fp);
    jsonNumber(fp, info->distance_m);
    fprintf(fp, ", \"predicted_collision\": %s", info->collided ? "true" : "false");
  } else {
    fputs(", \"predicted_final_pose\": null, \"predicted_distance_m\": null, "
          "\"predicted_collision\": null",
          fp);
  }
  if (info->has_spread) {
    fputs(", \"spread_success_rate\": ", fp);
    jsonNumber(fp, info->spread_success_rate);
    fprintf(fp, ", \"spread_samples\": %ld", info->spread_samples);
  }
  fputs(", \"microga_version\": ", fp);
  mgJson_string(fp, info->version ? info->version : MICROGA_VERSION);
  fputs("}\n}\n", fp);
}

/* --- robot programs ------------------------------------------------------ */

/* the block comment both programs open with, each line after prefix */
static void programHeader(FILE *fp, const char *prefix, const char *what, const mgPlan *plan,
                          const mgExportInfo *info, const mgCalibration *cal) {
  double cm_s, deg_s, total_s = 0;
  rates(cal, &cm_s, &deg_s);
  for (int i = 0; i < plan->n; i++) total_s += commandSeconds(cal, &plan->cmd[i]);
  fprintf(fp, "%sParrot Tuk-Tuk (Jumping Sumo) %s: runs a microga plan of %d commands\n",
          prefix, what, plan->n);
  fprintf(fp, "%sopen loop, timed from a calibration.\n", prefix);
  provenance(fp, prefix, info);
  fprintf(fp, "%scalibration: ", prefix);
  commentPut(fp, cal->source);
  fputc('\n', fp);
  fprintf(fp, "%s  advance at %d %% = %.6g cm/s, turn at %d %% = %.6g deg/s, settle %.6g s\n",
          prefix, cal->advance_percent, cm_s, cal->turn_percent, deg_s, cal->settle_s);
  fprintf(fp, "%s  ramps %.6g cm/s^2 and %.6g deg/s^2 (0: at once)\n", prefix,
          cal->advance_accel_cm_s2, cal->turn_accel_deg_s2);
  fprintf(fp, "%s  motion %.3f s, with settling %.3f s\n", prefix, total_s,
          scriptSeconds(cal, plan));
  fprintf(fp, "%sTimings are only as good as the calibration, and the shipped default is\n"
              "%sa datasheet estimate: measure your robot (worlds/calibration/tuktuk-default.cal\n"
              "%ssays how) and export again with --calibration.\n",
          prefix, prefix, prefix);
}

/* ARSDK program, part 1: the header comment, includes and the tuning
 * constants taken from the calibration */
static void arsdkPrologue(const mgPlan *plan, const mgExportInfo *info, const mgCalibration *cal,
                          FILE *fp) {
  double cm_s, deg_s;
  char num[32];
  rates(cal, &cm_s, &deg_s);
  fputs("/*\n", fp);
  programHeader(fp, " * ", "program for ARSDK3 (libARController)", plan, info, cal);
  fputs(" *\n"
        " * Build against the ARSDK3 libraries and run with the computer on the robot's\n"
        " * Wi-Fi, e.g.:\n"
        " *   cc -std=c11 -o plan plan.c -I$ARSDK/include -L$ARSDK/lib \\\n"
        " *      -larcontroller -lardiscovery -larsal\n"
        " */\n"
        "#define _POSIX_C_SOURCE 200809L\n"
        "#include <errno.h>\n"
        "#include <signal.h>\n"
        "#include <stdint.h>\n"
        "#include <stdio.h>\n"
        "#include <string.h>\n"
        "#include <time.h>\n"
        "\n"
        "#include <libARDiscovery/ARDiscovery.h>\n"
        "#include <libARController/ARController.h>\n"
        "\n"
        "#define JS_IP_ADDRESS \"192.168.2.1\"\n"
        "#define JS_DISCOVERY_PORT 44444\n"
        "#define CONNECT_TIMEOUT_S 10.0\n"
        "#define CONNECT_POLL_S 0.1\n",
        fp);
  fprintf(fp,
          "#define SETTLE_S %s /* wait after every command (s) */\n"
          "#define ADVANCE_PERCENT %d /* %.6g cm/s */\n"
          "/* cap offsets beyond half a turn are ambiguous: larger turns go in quarters */\n"
          "#define MAX_OFFSET_RAD 1.5707963267948966\n"
          "\n",
          shortest(cal->settle_s, num), cal->advance_percent, cm_s);
}

/* part 2: the plan as a table of steps, each with its plan line in a comment */
static void arsdkSteps(const mgPlan *plan, const mgCalibration *cal, FILE *fp) {
  double cm_s, deg_s;
  char num[32], num2[32];
  rates(cal, &cm_s, &deg_s);
  fputs("enum { TURN, ADVANCE };\n"
        "\n"
        "/* one plan command: a turn (rad, + = counter-clockwise) or an advance, and\n"
        " * its calibrated motion time (s) */\n"
        "typedef struct {\n"
        "  int kind;\n"
        "  double turn_rad;\n"
        "  double motion_s;\n"
        "} Step;\n"
        "\n"
        "static const Step steps[] = {\n",
        fp);
  for (int i = 0; i < plan->n; i++) {
    const mgCommand *c = &plan->cmd[i];
    char text[64];
    commandText(c, text, sizeof text);
    double s = commandSeconds(cal, c);
    if (c->type == MG_CMD_TURN)
      fprintf(fp, "    {TURN, %s, %s}, /* command %d of %d: %s (deg) at %.6g deg/s */\n",
              shortest(c->value / MG_DEG_PER_RAD, num), shortest(s, num2), i + 1, plan->n, text,
              deg_s);
    else
      fprintf(fp, "    {ADVANCE, 0.0, %s}, /* command %d of %d: %s (cm) at %.6g cm/s */\n",
              shortest(s, num), i + 1, plan->n, text, cm_s);
  }
  fputs("};\n", fp);
}

/* part 3: interrupt handling, waiting, and the turn and advance motions */
static void arsdkMotions(FILE *fp) {
  fputs("\n"
        "/* set by Ctrl-C: the robot stops instead of finishing the plan blind */\n"
        "static volatile sig_atomic_t interrupted;\n"
        "\n"
        "static void onInterrupt(int sig) {\n"
        "  (void)sig;\n"
        "  interrupted = 1;\n"
        "}\n"
        "\n"
        "/* sleeps s seconds, or less when interrupted; returns -1 when interrupted */\n"
        "static int waitSeconds(double s) {\n"
        "  struct timespec ts;\n"
        "  if (s > 0) {\n"
        "    ts.tv_sec = (time_t)s;\n"
        "    ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);\n"
        "    while (nanosleep(&ts, &ts) != 0 && errno == EINTR && !interrupted) {\n"
        "    }\n"
        "  }\n"
        "  return interrupted ? -1 : 0;\n"
        "}\n"
        "\n"
        "static void stateChanged(eARCONTROLLER_DEVICE_STATE newState, eARCONTROLLER_ERROR error,\n"
        "                         void *customData) {\n"
        "  (void)customData;\n"
        "  fprintf(stderr, \"plan: controller state %d (error %d)\\n\", (int)newState, (int)error);\n"
        "}\n"
        "\n"
        "/* turns by turn_rad through cap offsets, waiting for each to finish */\n"
        "static int turnBy(ARCONTROLLER_FEATURE_JumpingSumo_t *js, double turn_rad, double motion_s) {\n"
        "  double left_rad = turn_rad;\n"
        "  while (left_rad != 0.0) {\n"
        "    double piece_rad = left_rad > MAX_OFFSET_RAD    ? MAX_OFFSET_RAD\n"
        "                       : left_rad < -MAX_OFFSET_RAD ? -MAX_OFFSET_RAD\n"
        "                                                    : left_rad;\n"
        "    if (js->sendPilotingAddCapOffset(js, (float)piece_rad) != ARCONTROLLER_OK) return -1;\n"
        "    if (waitSeconds(motion_s * piece_rad / turn_rad + SETTLE_S) != 0) return -1;\n"
        "    left_rad -= piece_rad;\n"
        "  }\n"
        "  return 0;\n"
        "}\n"
        "\n"
        "/* drives straight at ADVANCE_PERCENT for motion_s, then stops and settles */\n"
        "static int advanceFor(ARCONTROLLER_FEATURE_JumpingSumo_t *js, double motion_s) {\n"
        "  if (motion_s <= 0.0) return 0;\n"
        "  if (js->setPilotingPCMD(js, 1, ADVANCE_PERCENT, 0) != ARCONTROLLER_OK) return -1;\n"
        "  int rc = waitSeconds(motion_s);\n"
        "  if (js->setPilotingPCMD(js, 0, 0, 0) != ARCONTROLLER_OK) return -1;\n"
        "  return rc != 0 ? -1 : waitSeconds(SETTLE_S);\n"
        "}\n"
        "\n",
        fp);
}

/* part 4: main(): connect, run the steps, stop in every case */
static void arsdkMain(FILE *fp) {
  fputs("int main(void) {\n"
        "  struct sigaction sa;\n"
        "  memset(&sa, 0, sizeof sa);\n"
        "  sa.sa_handler = onInterrupt;\n"
        "  sigemptyset(&sa.sa_mask);\n"
        "  sigaction(SIGINT, &sa, NULL);\n"
        "  sigaction(SIGTERM, &sa, NULL);\n"
        "\n"
        "  eARDISCOVERY_ERROR discoveryError = ARDISCOVERY_OK;\n"
        "  eARCONTROLLER_ERROR error = ARCONTROLLER_OK;\n"
        "  ARDISCOVERY_Device_t *device = ARDISCOVERY_Device_New(&discoveryError);\n"
        "  if (device == NULL || discoveryError != ARDISCOVERY_OK) {\n"
        "    fprintf(stderr, \"plan: cannot create the discovery device\\n\");\n"
        "    return 1;\n"
        "  }\n"
        "  discoveryError = ARDISCOVERY_Device_InitWifi(device, ARDISCOVERY_PRODUCT_JS, \"JS\",\n"
        "                                               JS_IP_ADDRESS, JS_DISCOVERY_PORT);\n"
        "  if (discoveryError != ARDISCOVERY_OK) {\n"
        "    fprintf(stderr, \"plan: cannot set up Wi-Fi discovery of %s\\n\", JS_IP_ADDRESS);\n"
        "    ARDISCOVERY_Device_Delete(&device);\n"
        "    return 1;\n"
        "  }\n"
        "  ARCONTROLLER_Device_t *deviceController = ARCONTROLLER_Device_New(device, &error);\n"
        "  ARDISCOVERY_Device_Delete(&device);\n"
        "  if (deviceController == NULL || error != ARCONTROLLER_OK) {\n"
        "    fprintf(stderr, \"plan: cannot create the device controller\\n\");\n"
        "    if (deviceController != NULL) ARCONTROLLER_Device_Delete(&deviceController);\n"
        "    return 1;\n"
        "  }\n"
        "  error = ARCONTROLLER_Device_AddStateChangedCallback(deviceController, stateChanged, NULL);\n"
        "  if (error == ARCONTROLLER_OK) error = ARCONTROLLER_Device_Start(deviceController);\n"
        "  int status = error == ARCONTROLLER_OK ? 0 : 1;\n"
        "\n"
        "  /* wait until the controller runs, or give up */\n"
        "  double waited_s = 0.0;\n"
        "  while (status == 0 && ARCONTROLLER_Device_GetState(deviceController, &error) !=\n"
        "                            ARCONTROLLER_DEVICE_STATE_RUNNING) {\n"
        "    if (waited_s >= CONNECT_TIMEOUT_S) {\n"
        "      fprintf(stderr, \"plan: no connection to the robot at %s\\n\", JS_IP_ADDRESS);\n"
        "      status = 1;\n"
        "    }\n"
        "    if (waitSeconds(CONNECT_POLL_S) != 0) status = 1;\n"
        "    waited_s += CONNECT_POLL_S;\n"
        "  }\n"
        "\n"
        "  ARCONTROLLER_FEATURE_JumpingSumo_t *js = deviceController->jumpingSumo;\n"
        "  for (size_t i = 0; status == 0 && i < sizeof steps / sizeof steps[0]; i++) {\n"
        "    int rc = steps[i].kind == TURN ? turnBy(js, steps[i].turn_rad, steps[i].motion_s)\n"
        "                                   : advanceFor(js, steps[i].motion_s);\n"
        "    if (rc != 0) {\n"
        "      fprintf(stderr, \"plan: command %u %s\\n\", (unsigned)(i + 1),\n"
        "              interrupted ? \"interrupted: stopping\" : \"failed\");\n"
        "      status = 1;\n"
        "    }\n"
        "  }\n"
        "\n"
        "  /* stop in every case, then disconnect */\n"
        "  if (status == 0 || ARCONTROLLER_Device_GetState(deviceController, &error) ==\n"
        "                         ARCONTROLLER_DEVICE_STATE_RUNNING)\n"
        "    js->setPilotingPCMD(js, 0, 0, 0);\n"
        "  ARCONTROLLER_Device_Stop(deviceController);\n"
        "  ARCONTROLLER_Device_Delete(&deviceController);\n"
        "  return status;\n"
        "}\n",
        fp);
}

static void writeArsdk(const mgPlan *plan, const mgExportInfo *info, const mgCalibration *cal,
                       FILE *fp) {
  arsdkPrologue(plan, info, cal, fp);
  arsdkSteps(plan, cal, fp);
  arsdkMotions(fp);
  arsdkMain(fp);
}

static void writeNodeSumo(const mgPlan *plan, const mgExportInfo *info, const mgCalibration *cal,
                          FILE *fp) {
  double cm_s, deg_s;
  char num[32];
  rates(cal, &cm_s, &deg_s);
  programHeader(fp, "// ", "program for node-sumo", plan, info, cal);
  fputs("//\n"
        "// Run with the computer on the robot's Wi-Fi:\n"
        "//   npm install git+https://github.com/forgeByAcision/node-sumo && node plan.js\n"
        "// node-sumo has no turn-by-angle, so turns are timed spins: a positive\n"
        "// (counter-clockwise) turn is left(), a negative one right().\n"
        "'use strict';\n"
        "var sumo = require('node-sumo');\n"
        "\n",
        fp);
  fprintf(fp,
          "var SETTLE_MS = %s; // wait after every command (ms)\n"
          "var CONNECT_TIMEOUT_MS = 10000;\n"
          "\n"
          "// each step: call action(speed) for ms milliseconds, then stop and settle\n"
          "var steps = [\n",
          shortest(cal->settle_s * 1000.0, num));
  for (int i = 0; i < plan->n; i++) {
    const mgCommand *c = &plan->cmd[i];
    char text[64];
    commandText(c, text, sizeof text);
    double ms = commandSeconds(cal, c) * 1000.0;
    if (c->type == MG_CMD_TURN)
      fprintf(fp,
              "  // command %d of %d: %s (deg) at %.6g deg/s\n"
              "  { action: '%s', speed: %d, ms: %s },\n",
              i + 1, plan->n, text, deg_s, c->value >= 0 ? "left" : "right", cal->turn_percent,
              shortest(ms, num));
    else
      fprintf(fp,
              "  // command %d of %d: %s (cm) at %.6g cm/s\n"
              "  { action: 'forward', speed: %d, ms: %s },\n",
              i + 1, plan->n, text, cm_s, cal->advance_percent, shortest(ms, num));
  }
  fputs("];\n"
        "\n"
        "var drone = sumo.createClient();\n"
        "\n"
        "function finish(code) {\n"
        "  drone.stop();\n"
        "  setTimeout(function () { process.exit(code); }, SETTLE_MS);\n"
        "}\n"
        "\n"
        "// Ctrl-C stops the robot instead of leaving it driving\n"
        "process.on('SIGINT', function () {\n"
        "  console.error('plan: interrupted: stopping');\n"
        "  drone.stop();\n"
        "  process.exit(130);\n"
        "});\n"
        "\n"
        "function run(i) {\n"
        "  if (i >= steps.length) {\n"
        "    finish(0);\n"
        "    return;\n"
        "  }\n"
        "  var step = steps[i];\n"
        "  if (!(step.ms > 0)) {\n"
        "    run(i + 1);\n"
        "    return;\n"
        "  }\n"
        "  drone[step.action](step.speed);\n"
        "  setTimeout(function () {\n"
        "    drone.stop();\n"
        "    setTimeout(function () { run(i + 1); }, SETTLE_MS);\n"
        "  }, step.ms);\n"
        "}\n"
        "\n"
        "var connectTimer = setTimeout(function () {\n"
        "  console.error('plan: no connection to the robot');\n"
        "  process.exit(1);\n"
        "}, CONNECT_TIMEOUT_MS);\n"
        "\n"
        "drone.connect(function () {\n"
        "  clearTimeout(connectTimer);\n"
        "  run(0);\n"
        "});\n",
        fp);
}

/* --- entry points ---------------------------------------------------------- */

int mgExport_write(mgExportFormat fmt, const mgPlan *plan, const mgExportInfo *info,
                   const mgCalibration *cal, FILE *fp, mgError *err) {
  mgExportInfo none = mgExport_defaultInfo();
  mgCalibration def;
  if (!info) info = &none;
  if ((int)fmt < 0 || (int)fmt >= MG_NFORMATS)
    return mgError_set(err, MG_EXIT_USAGE, "unknown export format %d", (int)fmt);
  if (checkPlan(plan, err) != 0) return -1;
  if (!cal && fmt != MG_EXPORT_TEXT) {
    if (mgCalibration_default(&def, err) != 0) return -1;
    cal = &def;
  }
  /* a calibration built by hand must still drive at its own percentages */
  if (cal) {
    mgCalibration check = *cal;
    if (mgCalibration_usePercents(&check, cal->advance_percent, cal->turn_percent, err) != 0)
      return -1;
  }
  switch (fmt) {
    case MG_EXPORT_TEXT: writeText(plan, info, fp); break;
    case MG_EXPORT_JSON: writeJson(plan, info, cal, fp); break;
    case MG_EXPORT_ARSDK: writeArsdk(plan, info, cal, fp); break;
    case MG_EXPORT_NODE_SUMO: writeNodeSumo(plan, info, cal, fp); break;
    case MG_EXPORT_ROS2: mgExport_writeRos2(plan, info, cal, fp); break;
  }
  if (fflush(fp) != 0 || ferror(fp))
    return mgError_set(err, MG_EXIT_RUNTIME, "writing the %s export failed", mgExport_name(fmt));
  return 0;
}

int mgExport_writeFile(mgExportFormat fmt, const mgPlan *plan, const mgExportInfo *info,
                       const mgCalibration *cal, const char *path, mgError *err) {
  mgAtomicFile af;
  if (mgAtomicFile_open(&af, path, err) != 0) return -1;
  if (mgExport_write(fmt, plan, info, cal, af.fp, err) != 0) {
    mgAtomicFile_abort(&af);
    return -1;
  }
  return mgAtomicFile_commit(&af, err);
}
