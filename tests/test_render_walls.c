/* Walls in a map of a big maze (worlds/maze10x10.world: 1 cm walls on a
 * 1 m cell grid, about 0.8 px a centimetre at 1024 x 768): each wall is
 * drawn at least 2 px across, centred on its true line, plus its 1 px edge
 * lines (3 px or more in all), over the 1 m grid line it lies on, so it
 * stands out from the 1 px grid; in maze2's picture (3.2 px a centimetre)
 * the walls keep their true width. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ensure.h"
#include "render_pixels.h"
#include "world_fixture.h"

/* how many pixels of row j around column i, left and right of it, have
 * colour rgb without a break */
static int runAcross(const mgImage *img, int i, int j, unsigned rgb) {
  if (mgImage_pixel(img, i, j) != rgb) return 0;
  int n = 1;
  for (int k = i - 1; k >= 0 && mgImage_pixel(img, k, j) == rgb; k--) n++;
  for (int k = i + 1; k < img->width_px && mgImage_pixel(img, k, j) == rgb; k++) n++;
  return n;
}

/* the drawn width (px) of every thin upright wall running along y, at the
 * middle of its length, checked against [lo, hi]; returns how many */
static int checkWalls(const char *name, int lo, int hi) {
  mgWorld *world = loadBundledWorld(name);
  mgRenderDef def = mgRender_defaultDef();
  mgCamera cam;
  mgRender_camera(world, NULL, &def, &cam);
  mgImage img;
  mgError err = {0};
  ENSURE(mgRender_image(world, NULL, &def, &img, &err) == 0);
  double px_per_m = cam.proj[0] * cam.width_px / 2;
  int checked = 0;
  for (int k = 0; k < world->nobstacles; k++) {
    const mgGeom *g = &world->obstacles[k];
    if (g->type != MG_SHAPE_BOX || g->size[0] > 0.02 || g->size[1] < 0.5) continue;
    double top[3] = {g->pose.pos[0], g->pose.pos[1], g->size[2]}, px[2];
    ENSURE(mgCamera_project(&cam, top, px) == 0);
    int n = runAcross(&img, (int)floor(px[0]), (int)floor(px[1]), MG_COLOR_WALL);
    if (n < lo || n > hi)
      fprintf(stderr, "%s: wall %d at x %.3f drawn %d px wide (1 cm = %.2f px), not %d..%d\n",
              name, k, g->pose.pos[0], n, px_per_m * 0.01, lo, hi);
    ENSURE(n >= lo && n <= hi);
    checked++;
  }
  mgImage_free(&img);
  mgWorld_free(world);
  return checked;
}

int main(void) {
  unsetenv("DISPLAY");
  /* 2 px (the minimum) and the edge lines: 3, or more where they round outside */
  ENSURE(checkWalls("maze10x10.world", 3, 5) >= 10);
  /* 1 cm = 3.2 px: to scale, as before (the same edge lines) */
  ENSURE(checkWalls("maze2.world", 3, 5) == 4);
  printf("walls: all checks passed\n");
  return 0;
}
