/* Render end to end with the real simulation: a plan that threads
 * worlds/maze2.world is simulated (mgSim_run writing a state log), the log is
 * read back and drawn; the robot appears at the simulated final pose and the
 * recorded trajectory where its records are. MICROGA_SOURCE_DIR names the
 * source tree. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "world_fixture.h"
#include "render_pixels.h"
#include "microga/plan.h"
#include "microga/render.h"
#include "microga/sim.h"

int main(void) {
  unsetenv("DISPLAY");
  mgWorld *world = loadBundledWorld("maze2.world");
  mgError err = {0};
  /* up, over inner wall 1's end, down between the walls, under inner wall 2, to the goal */
  const char *text = "turn 90\nadvance 40\nturn -90\nadvance 75\nturn -90\nadvance 80\n"
                     "turn 90\nadvance 75\nturn 38.66\nadvance 64\n";
  mgPlan plan;
  ENSURE(mgPlan_parse(text, "inline plan", &plan, &err) == 0);

  char dir[] = "render-sim.XXXXXX", log_path[64];
  ENSURE(mkdtemp(dir) != NULL);
  snprintf(log_path, sizeof log_path, "%s/run.log", dir);
  FILE *fp = fopen(log_path, "w");
  ENSURE(fp != NULL);
  mgStatelogWriter w = {0};
  w.fp = fp;
  mgSimDef def = mgSim_defaultDef();
  mgSimResult res;
  if (mgSim_run(world, &plan, &def, &w, &res, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  ENSURE(fclose(fp) == 0);
  mgLog log;
  memset(&log, 0, sizeof log);
  ENSURE(mgStatelog_read(log_path, &log, &err) == 0);
  ENSURE(mgRender_checkLog(world, &log, log_path, &err) == 0);
  ENSURE(log.nrecords > 10);

  mgRenderDef rdef = mgRender_defaultDef();
  rdef.width_px = 800;
  rdef.height_px = 600;
  mgImage img;
  mgCamera cam;
  ENSURE(mgRender_image(world, &log, &rdef, &img, &err) == 0);
  mgRender_camera(world, &log, &rdef, &cam);
  const double *f = res.final_pos;
  ENSURE(colourAt(&img, &cam, f[0], f[1], 0.1) == MG_COLOR_ROBOT);
  /* records away from the start marker and the robot lie on the drawn path */
  int checked = 0;
  for (int i = 0; i < log.nrecords; i += log.nrecords / 20) {
    const double *p = log.records[i].pos;
    if (hypot(p[0] - f[0], p[1] - f[1]) < 0.2 || hypot(p[0], p[1]) < 0.15) continue;
    ENSURE(colourAt(&img, &cam, p[0], p[1], 0) == MG_COLOR_PATH);
    checked++;
  }
  ENSURE(checked >= 10);
  ENSURE(colourAt(&img, &cam, 2.1, -0.15, 0) == MG_COLOR_GOAL);
  mgImage_free(&img);

  ENSURE(unlink(log_path) == 0);
  ENSURE(rmdir(dir) == 0);
  mgLog_free(&log);
  mgWorld_free(world);
  printf("render of a simulated maze2 run: all checks passed\n");
  return 0;
}
