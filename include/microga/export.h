/* Export of a plan as something to run or read outside microga: the plan
 * text itself, a JSON description with units and timings, or a program that
 * drives the real Parrot Tuk-Tuk (ARSDK3 C, or JavaScript for node-sumo).
 *
 *   format     extension  what it is
 *   text       .plan      the plan file (plan.h) with a '#' header;
 *                         reads back with mgPlan_read to exactly the same plan
 *   json       .json      commands with units and calibrated durations, provenance
 *   arsdk      .c         a C program for Parrot's libARController (Jumping Sumo API)
 *   node-sumo  .js        a node.js program for the npm package node-sumo
 *   ros2       .py        a Python rclpy node publishing geometry_msgs/Twist (cmd_vel)
 *
 * The robot programs are open loop: each command is timed from the
 * calibration (microga/calibration.h), then the robot stops and settles. */
#ifndef MICROGA_EXPORT_H
#define MICROGA_EXPORT_H

#include <stdint.h>
#include <stdio.h>

#include "microga/calibration.h"
#include "microga/common.h"
#include "microga/plan.h"

typedef enum mgExportFormat {
  MG_EXPORT_TEXT,
  MG_EXPORT_JSON,
  MG_EXPORT_ARSDK,
  MG_EXPORT_NODE_SUMO,
  MG_EXPORT_ROS2
} mgExportFormat;

/* where a plan came from; every field is optional (NULL / flag 0 = unknown,
 * and unknown fields are left out of the output or written as null) */
typedef struct mgExportInfo {
  const char *world;      /* world file path or name */
  int has_seed;
  uint64_t seed;          /* optimiser seed, when has_seed */
  const char *chromosome; /* the '0'/'1' string the plan decodes from */
  int has_prediction;     /* the fields below come from a simulation */
  double final_x_m, final_y_m; /* predicted final position (m) */
  double final_yaw_deg;   /* predicted final heading (deg, + = CCW) */
  double distance_m;      /* predicted distance to the goal centre (m) */
  int collided;           /* the simulated robot touched an obstacle */
  int has_spread;         /* the fields below come from executions under the spread */
  long spread_samples;    /* perturbed executions (N), when has_spread */
  double spread_success_rate; /* of those, the fraction that reached the goal untouched */
  const char *version;    /* microga version; NULL = this build's */
} mgExportInfo;

/* an all-unknown info (version NULL = this build's) */
mgExportInfo mgExport_defaultInfo(void);

/* "text", "json", "arsdk", "node-sumo", "ros2" -> fmt; MG_EXIT_USAGE naming the
 * known formats otherwise */
int mgExport_parseFormat(const char *name, mgExportFormat *fmt, mgError *err);
/* the format's name as mgExport_parseFormat takes it */
const char *mgExport_name(mgExportFormat fmt);
/* file extension without the dot: "plan", "json", "c", "js" (best.<ext>) */
const char *mgExport_extension(mgExportFormat fmt);

/* writes plan in format fmt to fp. info may be NULL (nothing known); cal may
 * be NULL for the default calibration (mgCalibration_default), and is not
 * used by the text format. Fails with MG_EXIT_INPUT for a plan the format
 * cannot express (no commands, a negative advance) and with MG_EXIT_RUNTIME
 * on a write error; fp is the caller's (use mgAtomicFile for files). */
int mgExport_write(mgExportFormat fmt, const mgPlan *plan, const mgExportInfo *info,
                   const mgCalibration *cal, FILE *fp, mgError *err);

/* the same, into path atomically (mgAtomicFile): readers see the old file
 * or the whole new one, never half of it */
int mgExport_writeFile(mgExportFormat fmt, const mgPlan *plan, const mgExportInfo *info,
                       const mgCalibration *cal, const char *path, mgError *err);

#endif
