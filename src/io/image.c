/* Images: the RGB buffer the renderer draws into, and PNG files through
 * libpng's simplified API (render.h). Separate from the renderer so the
 * legend and the tests read pixels without depending on it. */
#include <stdlib.h>
#include <string.h>

#include <png.h>

#include "microga/render.h"

unsigned mgImage_pixel(const mgImage *img, int x, int y) {
  const unsigned char *p = img->rgb + ((size_t)y * (size_t)img->width_px + (size_t)x) * 3;
  return (unsigned)p[0] << 16 | (unsigned)p[1] << 8 | (unsigned)p[2];
}

void mgImage_free(mgImage *img) {
  if (!img) return;
  free(img->rgb);
  img->rgb = NULL;
  img->width_px = img->height_px = 0;
}

int mgPng_write(const char *path, const mgImage *img, mgError *err) {
  if (!img->rgb || img->width_px <= 0 || img->height_px <= 0)
    return mgError_set(err, MG_EXIT_RUNTIME, "%s: empty image", path);
  mgAtomicFile af;
  if (mgAtomicFile_open(&af, path, err) != 0) return -1;
  png_image pi;
  memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  pi.width = (png_uint_32)img->width_px;
  pi.height = (png_uint_32)img->height_px;
  pi.format = PNG_FORMAT_RGB;
  int row_stride = img->width_px * 3;
  if (!png_image_write_to_stdio(&pi, af.fp, 0, img->rgb, row_stride, NULL)) {
    mgError_set(err, MG_EXIT_RUNTIME, "%s: cannot write PNG: %s", path, pi.message);
    png_image_free(&pi);
    mgAtomicFile_abort(&af);
    return -1;
  }
  png_image_free(&pi);
  return mgAtomicFile_commit(&af, err);
}

int mgPng_read(const char *path, mgImage *img, mgError *err) {
  memset(img, 0, sizeof *img);
  png_image pi;
  memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path))
    return mgError_set(err, MG_EXIT_INPUT, "%s: not a readable PNG: %s", path, pi.message);
  if (pi.width == 0 || pi.height == 0 || pi.width > MG_RENDER_SIZE_MAX * 4u ||
      pi.height > MG_RENDER_SIZE_MAX * 4u) {
    png_image_free(&pi);
    return mgError_set(err, MG_EXIT_INPUT, "%s: PNG of %ux%u pixels is out of bounds", path,
                       (unsigned)pi.width, (unsigned)pi.height);
  }
  pi.format = PNG_FORMAT_RGB;
  size_t bytes = (size_t)pi.width * pi.height * 3;
  unsigned char *rgb = malloc(bytes);
  if (!rgb) {
    png_image_free(&pi);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  }
  /* a white background for any alpha the file has */
  png_color white = {255, 255, 255};
  if (!png_image_finish_read(&pi, &white, rgb, (png_int_32)(pi.width * 3), NULL)) {
    free(rgb);
    mgError_set(err, MG_EXIT_INPUT, "%s: broken PNG: %s", path, pi.message);
    png_image_free(&pi);
    return -1;
  }
  img->width_px = (int)pi.width;
  img->height_px = (int)pi.height;
  img->rgb = rgb;
  return 0;
}
