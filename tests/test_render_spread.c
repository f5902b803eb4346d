/* The spread picture (mgRender_spreadImage) on obstacle1 with hand-made
 * logs: without samples it is the single-trajectory picture byte for byte;
 * with them every sample's line is blended over the ground (darker where
 * two coincide), its end point and first contact are dotted in their
 * colours, the nominal path stays on top, the view grows to hold a
 * sample that strays outside the nominal picture, and a legend in a corner
 * names the marks. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "io/render_int.h"
#include "render_pixels.h"
#include "world_fixture.h"

#define NREC 50

/* a straight log from (0, 0) to (x, y) */
static void line(mgLog *l, mgLogRecord *rec, double x, double y) {
  memset(l, 0, sizeof *l);
  for (int i = 0; i < NREC; i++) {
    double f = (double)i / (NREC - 1);
    memset(&rec[i], 0, sizeof rec[i]);
    rec[i].t_s = f;
    rec[i].pos[0] = f * x;
    rec[i].pos[1] = f * y;
  }
  l->nrecords = NREC;
  l->records = rec;
  l->result.final_pos[0] = x;
  l->result.final_pos[1] = y;
  l->result.final_rpy[2] = atan2(y, x);
}

static unsigned red(unsigned rgb) { return rgb >> 16; }

int main(void) {
  unsetenv("DISPLAY");
  mgWorld *world = loadBundledWorld("obstacle1.world");
  mgError err = {0};
  static mgLogRecord rec[5][NREC];
  mgLog nominal, s[4];
  line(&nominal, rec[0], 2.0, 0.0);
  line(&s[0], rec[1], 1.2, 0.9);
  line(&s[1], rec[2], 1.2, 0.9); /* the same as s[0]: where samples pile up */
  line(&s[2], rec[3], 1.2, -0.9);
  s[2].result.collided = 1;
  s[2].result.contact_pos[0] = 1.08;
  s[2].result.contact_pos[1] = -0.81;
  line(&s[3], rec[4], 0.5, 1.6); /* outside the nominal picture */
  int reached[4] = {1, 1, 0, 0};
  mgRenderDef def = mgRender_defaultDef();

  /* no samples: exactly the single-trajectory picture */
  mgImage plain, none, img;
  ENSURE(mgRender_image(world, &nominal, &def, &plain, &err) == 0);
  ENSURE(mgRender_spreadImage(world, &nominal, s, reached, 0, &def, &none, &err) == 0);
  ENSURE(memcmp(plain.rgb, none.rgb, (size_t)def.width_px * def.height_px * 3) == 0);

  /* the nominal view would not hold s[3]'s end; the spread view does */
  mgCamera cam0, cam;
  mgRender_camera(world, &nominal, &def, &cam0);
  double far[3] = {0.5, 1.6, 0}, px[2];
  ENSURE(mgCamera_project(&cam0, far, px) == 0);
  ENSURE(px[1] < 0);
  mgRender_cameraSpread(world, &nominal, s, 4, &def, &cam);
  ENSURE(mgRender_spreadImage(world, &nominal, s, reached, 4, &def, &img, &err) == 0);

  /* a lone sample line: the ground blended towards MG_COLOR_SPREAD */
  unsigned lone = colourAt(&img, &cam, 0.96, -0.72, 0);
  ENSURE(red(lone) > red(MG_COLOR_SPREAD) && red(lone) < red(MG_COLOR_GROUND));
  ENSURE((lone & 0xff) > (MG_COLOR_SPREAD & 0xff) - 1 && lone != MG_COLOR_GROUND);
  /* two coinciding samples are darker than one */
  unsigned pair = colourAt(&img, &cam, 0.96, 0.72, 0);
  ENSURE(red(pair) < red(lone) && red(pair) > red(MG_COLOR_SPREAD));
  /* end points and the first contact, over the lines */
  ENSURE(colourAt(&img, &cam, 1.2, 0.9, 0) == MG_COLOR_SPREAD_HIT);
  ENSURE(colourAt(&img, &cam, 1.2, -0.9, 0) == MG_COLOR_SPREAD_MISS);
  ENSURE(colourAt(&img, &cam, 0.5, 1.6, 0) == MG_COLOR_SPREAD_MISS);
  ENSURE(colourAt(&img, &cam, 1.08, -0.81, 0) == MG_COLOR_CONTACT);
  /* the nominal path is drawn over the samples, the ground elsewhere is untouched */
  ENSURE(colourAt(&img, &cam, 1.5, 0, 0) == MG_COLOR_PATH);
  ENSURE(colourAt(&img, &cam, 1.5, 0.9, 0) == MG_COLOR_GROUND ||
         colourAt(&img, &cam, 1.5, 0.9, 0) == MG_COLOR_GRID_FINE);

  /* the legend: a panel in one corner holding a swatch of every mark and
   * line the picture uses, in their exact colours, and its text */
  {
    int x0 = img.width_px, y0 = img.height_px, x1 = -1, y1 = -1;
    for (int j = 0; j < img.height_px; j++)
      for (int i = 0; i < img.width_px; i++)
        if (mgImage_pixel(&img, i, j) == MG_COLOR_LEGEND) {
          if (i < x0) x0 = i;
          if (i > x1) x1 = i;
          if (j < y0) y0 = j;
          if (j > y1) y1 = j;
        }
    ENSURE(x1 > x0 + 100 && y1 > y0 + 60); /* five rows of text at 2 px a font pixel */
    ENSURE(x1 - x0 < img.width_px / 3 && y1 - y0 < img.height_px / 3);
    ENSURE((x0 < img.width_px / 2) != (x1 >= img.width_px / 2)); /* in a corner */
    const unsigned marks[] = {MG_COLOR_SPREAD_HIT, MG_COLOR_SPREAD_MISS, MG_COLOR_CONTACT,
                              MG_COLOR_SPREAD, MG_COLOR_PATH, MG_COLOR_LEGEND_INK};
    for (size_t m = 0; m < sizeof marks / sizeof marks[0]; m++) {
      int found = 0;
      for (int j = y0; j <= y1 && !found; j++)
        for (int i = x0; i <= x1 && !found; i++) found = mgImage_pixel(&img, i, j) == marks[m];
      ENSURE(found);
    }
    ENSURE(mgRender_legendScale(1024) == 2 && mgRender_legendScale(800) == 1);
  }

  /* the PNG is that image */
  char path[] = "render-spread-XXXXXX";
  int fd = mkstemp(path);
  ENSURE(fd >= 0);
  close(fd);
  mgImage back;
  ENSURE(mgRender_spreadPng(world, &nominal, s, reached, 4, NULL, path, &err) == 0);
  ENSURE(mgPng_read(path, &back, &err) == 0);
  ENSURE(back.width_px == img.width_px && back.height_px == img.height_px);
  ENSURE(memcmp(back.rgb, img.rgb, (size_t)img.width_px * img.height_px * 3) == 0);
  ENSURE(unlink(path) == 0);

  mgImage_free(&back);
  mgImage_free(&img);
  mgImage_free(&none);
  mgImage_free(&plain);
  mgWorld_free(world);
  printf("spread picture: all checks passed\n");
  return 0;
}
