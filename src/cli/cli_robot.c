/* --robot model://NAME (replay, eval, world, the run and batch): the world
 * as every subcommand loads it, with that robot put in place of the
 * world's own at the world's start pose (mgWorld_replaceRobot). The goal
 * and its tolerance stay the world's; the bounding radius that the
 * distance field, the route and the collision rule take is the new
 * robot's, because they all read it from world->robot.
 *
 * --calibration FILE (the run): the robot's measured speeds at the file's
 * advance_percent / turn_percent become its drive's limits, and its spread
 * lines the spread that the run optimises and validates under. */
#include <stdio.h>

#include "cli.h"
#include "microga/calibration.h"

int mgCli_loadWorldRobot(const char *name, const char *robot, mgWorld **world) {
  int status = mgCli_loadWorld(name, world);
  if (status != 0 || !robot) return status;
  mgError err = {0};
  if (mgWorld_replaceRobot(*world, robot, &err) != 0) {
    mgWorld_free(*world);
    *world = NULL;
    return mgCli_fail(&err);
  }
  mgWorld_printWarnings(*world, stderr);
  return 0;
}

int mgCli_applyCalibration(mgWorld *world, const char *path, mgSpread *spread) {
  mgCalibration cal;
  mgError err = {0};
  double cm_s, deg_s;
  if (mgCalibration_load(path, &cal, &err) != 0 ||
      mgCalibration_speedCmS(&cal, cal.advance_percent, &cm_s, &err) != 0 ||
      mgCalibration_turnDegS(&cal, cal.turn_percent, &deg_s, &err) != 0 ||
      mgWorld_calibrateDrive(world, cm_s / 100.0, deg_s * MG_RAD_PER_DEG, &err) != 0)
    return mgCli_fail(&err);
  *spread = cal.spread;
  return 0;
}
