/* Render of the shipped maze (worlds/maze2.world, through the real loader)
 * with the fixture log tests/data/render/maze2-path.log (through the real
 * state log reader): walls, goal and trajectory appear where the camera
 * mapping puts them, in both views. MICROGA_SOURCE_DIR names the source tree. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "render_pixels.h"
#include "microga/render.h"

int main(void) {
  unsetenv("DISPLAY");
  const char *src = getenv("MICROGA_SOURCE_DIR");
  ENSURE(src != NULL);
  char world_path[4096], log_path[4096];
  snprintf(world_path, sizeof world_path, "%s/worlds/maze2.world", src);
  snprintf(log_path, sizeof log_path, "%s/tests/data/render/maze2-path.log", src);
  mgError err = {0};
  mgWorld *world = NULL;
  if (mgWorld_load(world_path, &world, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  mgLog log;
  memset(&log, 0, sizeof log);
  if (mgStatelog_read(log_path, &log, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  ENSURE(mgRender_checkLog(world, &log, "maze2-path.log", &err) == 0);

  /* the extent is the outer walls (x -0.505..2.505, y -0.755..0.755) */
  double box[4];
  mgRender_extent(world, &log, box);
  ENSURE_NEAR(box[0], -0.505, 1e-9);
  ENSURE_NEAR(box[2], 2.505, 1e-9);
  ENSURE_NEAR(box[1], -0.755, 1e-9);
  ENSURE_NEAR(box[3], 0.755, 1e-9);

  mgRenderDef def = mgRender_defaultDef();
  def.width_px = 800;
  def.height_px = 600;
  mgImage img;
  mgCamera cam;
  ENSURE(mgRender_image(world, &log, &def, &img, &err) == 0);
  mgRender_camera(world, &log, &def, &cam);
  /* 1 cm walls are ~2.4 px wide here: their centre lines are wall-coloured */
  ENSURE(colourAt(&img, &cam, 0.5, -0.375, 0.2) == MG_COLOR_WALL);  /* inner wall 1 */
  ENSURE(colourAt(&img, &cam, 1.0, 0.375, 0.2) == MG_COLOR_WALL);   /* inner wall 2 */
  ENSURE(colourAt(&img, &cam, 2.5, -0.3, 0.2) == MG_COLOR_WALL);    /* east wall */
  ENSURE(colourAt(&img, &cam, 1.25, 0.75, 0.2) == MG_COLOR_WALL);   /* north wall */
  ENSURE(colourAt(&img, &cam, 0.53, 0.375, 0) == MG_COLOR_GROUND);  /* the gap above wall 1 */
  ENSURE(colourAt(&img, &cam, 0.375, 0.4, 0) == MG_COLOR_PATH);     /* fixture path legs */
  ENSURE(colourAt(&img, &cam, 0.75, -0.15, 0) == MG_COLOR_PATH);
  ENSURE(colourAt(&img, &cam, 2.15, -0.1, 0) == MG_COLOR_GOAL);
  /* the robot at the final record: its body there, its rims beside it, its
   * heading arrow ahead along yaw 0.7509 rad */
  double yaw = 0.75092906239794044, r = world->robot.bounding_radius_m;
  ENSURE(colourAt(&img, &cam, 1.95, 0.02, 0.1) == MG_COLOR_ROBOT);
  ENSURE(colourAt(&img, &cam, 1.95 - 0.0625 * sin(yaw), 0.02 + 0.0625 * cos(yaw), 0.1) == MG_COLOR_ROBOT);
  ENSURE(colourAt(&img, &cam, 1.95 + 0.04 * cos(yaw) - 0.0625 * sin(yaw),
                  0.02 + 0.04 * sin(yaw) + 0.0625 * cos(yaw), 0.1) == MG_COLOR_ROBOT);
  ENSURE(colourAt(&img, &cam, 1.95 + 1.1 * r * cos(yaw), 0.02 + 1.1 * r * sin(yaw), 0.3) ==
         MG_COLOR_HEADING);
  mgImage_free(&img);

  def.view = MG_VIEW_PERSPECTIVE;
  ENSURE(mgRender_image(world, &log, &def, &img, &err) == 0);
  mgRender_camera(world, &log, &def, &cam);
  ENSURE(colourAt(&img, &cam, 0.75, -0.15, 0) == MG_COLOR_PATH);
  ENSURE(colourAt(&img, &cam, 2.15, -0.12, 0) == MG_COLOR_GOAL);
  ENSURE(colourAt(&img, &cam, 1.6, 0.3, 0) == MG_COLOR_GROUND);
  /* every outer wall corner is in the picture */
  for (int k = 0; k < 4; k++) {
    double p[3] = {k & 1 ? 2.505 : -0.505, k & 2 ? 0.755 : -0.755, 0.2}, px[2];
    ENSURE(mgCamera_project(&cam, p, px) == 0);
    ENSURE(px[0] >= 0 && px[0] <= 800 && px[1] >= 0 && px[1] <= 600);
  }
  mgImage_free(&img);
  mgLog_free(&log);
  mgWorld_free(world);
  printf("render maze2: all checks passed\n");
  return 0;
}
