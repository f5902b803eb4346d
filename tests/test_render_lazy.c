/* OSMesa is loaded only when a picture is rendered: before the first render
 * no libOSMesa is mapped into the process; a library that cannot be loaded
 * (MICROGA_OSMESA_LIBRARY naming a missing file) or that lacks an entry
 * point (libm) is an MG_EXIT_RUNTIME error naming it, with no image and no
 * file left; the real library then renders and stays mapped.
 * MICROGA_SOURCE_DIR names the source tree. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/render.h"

/* is a library whose file name contains name mapped into this process? */
static int mapped(const char *name) {
  FILE *fp = fopen("/proc/self/maps", "r");
  ENSURE(fp != NULL);
  char line[4096];
  int found = 0;
  while (fgets(line, sizeof line, fp))
    if (strstr(line, name)) found = 1;
  fclose(fp);
  return found;
}

/* a render that must fail with status 1 and a message containing fragment */
static void ensureFails(const mgWorld *world, const char *fragment) {
  mgRenderDef def = mgRender_defaultDef();
  def.width_px = def.height_px = 32;
  mgError err = {0};
  mgImage img;
  ENSURE(mgRender_image(world, NULL, &def, &img, &err) == -1);
  ENSURE(err.status == MG_EXIT_RUNTIME);
  ENSURE(strstr(err.msg, fragment) != NULL);
  ENSURE(img.rgb == NULL && img.width_px == 0);
  /* through the PNG path: nothing at the output name */
  char png[64];
  snprintf(png, sizeof png, "lazy-%ld.png", (long)getpid());
  memset(&err, 0, sizeof err);
  ENSURE(mgRender_png(world, NULL, &def, png, &err) == -1);
  ENSURE(err.status == MG_EXIT_RUNTIME);
  struct stat st;
  ENSURE(stat(png, &st) != 0);
}

int main(void) {
  unsetenv("DISPLAY");
  mgWorld *world = loadBundledWorld("maze2.world");
  mgError err = {0};
  ENSURE(!mapped("libOSMesa"));

  ENSURE(setenv("MICROGA_OSMESA_LIBRARY", "libmicroga-no-such-osmesa.so.0", 1) == 0);
  ensureFails(world, "libmicroga-no-such-osmesa.so.0");
  ensureFails(world, "OSMesa");
  /* a library that loads but is no OpenGL */
  ENSURE(setenv("MICROGA_OSMESA_LIBRARY", "libm.so.6", 1) == 0);
  ensureFails(world, "libm.so.6 has no glBegin");
  ENSURE(!mapped("libOSMesa"));

  ENSURE(unsetenv("MICROGA_OSMESA_LIBRARY") == 0);
  mgRenderDef def = mgRender_defaultDef();
  def.width_px = def.height_px = 32;
  mgImage img;
  ENSURE(mgRender_image(world, NULL, &def, &img, &err) == 0);
  ENSURE(img.width_px == 32 && img.height_px == 32);
  /* a real picture: the maze's ground and walls cover most of it (at this
   * size each wall is drawn 2 px wide, with its edge lines 3) */
  int ground = 0, wall = 0;
  for (int y = 0; y < 32; y++)
    for (int x = 0; x < 32; x++) {
      ground += mgImage_pixel(&img, x, y) == MG_COLOR_GROUND;
      wall += mgImage_pixel(&img, x, y) == MG_COLOR_WALL;
    }
  printf("32 x 32: %d ground, %d wall pixels\n", ground, wall);
  ENSURE(ground > 32 * 32 / 4 && wall > 32 * 4 && ground + wall > 32 * 32 * 2 / 3);
  mgImage_free(&img);
  ENSURE(mapped("libOSMesa"));
  /* a second render reuses the loaded library */
  ENSURE(mgRender_image(world, NULL, &def, &img, &err) == 0);
  mgImage_free(&img);
  mgWorld_free(world);
  puts("render lazy loading: all checks passed");
  return 0;
}
