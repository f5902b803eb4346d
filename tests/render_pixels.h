/* Pixel checks shared by the render tests: the colour of the pixel a world
 * point maps to, through the same camera mapping the renderer uses. */
#ifndef MICROGA_TESTS_RENDER_PIXELS_H
#define MICROGA_TESTS_RENDER_PIXELS_H

#include <math.h>

#include "ensure.h"
#include "microga/render.h"

static inline unsigned colourAt(const mgImage *img, const mgCamera *cam, double x, double y,
                                double z) {
  double p[3] = {x, y, z}, px[2];
  ENSURE(mgCamera_project(cam, p, px) == 0);
  int i = (int)floor(px[0]), j = (int)floor(px[1]);
  ENSURE(i >= 0 && i < img->width_px && j >= 0 && j < img->height_px);
  return mgImage_pixel(img, i, j);
}

#endif
