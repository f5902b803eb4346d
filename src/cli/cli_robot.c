/* --robot model://NAME (replay, eval, world, the run and batch): the world
 * as every subcommand loads it, with that robot put in place of the
 * world's own at the world's start pose (mgWorld_replaceRobot). The goal
 * and its tolerance stay the world's; the bounding radius that the
 * distance field, the route and the collision rule take is the new
 * robot's, because they all read it from world->robot.
 * (--calibration FILE of the run: mgCalibration_apply.) */
#include <stdio.h>

#include "cli.h"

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
