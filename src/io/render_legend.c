/* The spread picture's legend, drawn into the finished image's pixels: a
 * panel in the corner that hides the least of the picture (the one whose
 * pixels are most often plain ground or grid; top-left on a tie) with one
 * row per mark,
 *
 *   +--------------------------+
 *   | [o] reached goal         |   o: MG_COLOR_SPREAD_HIT dot
 *   | [o] missed               |      MG_COLOR_SPREAD_MISS dot
 *   | [o] first contact        |      MG_COLOR_CONTACT dot
 *   | [-] samples              |   -: MG_COLOR_SPREAD line
 *   | [-] nominal plan         |      MG_COLOR_PATH line
 *   +--------------------------+
 *
 * Text is a 5 x 7 pixel font (g and p descend 2 more) of the few letters
 * the labels use, scaled by whole pixels with the picture (x1 up to 1023 px
 * wide, x2 from 1024, ...), so the legend stays exact flat colours like the
 * rest of the top view. */
#include <string.h>

#include "render_int.h"

#define GLYPH_W 5
#define GLYPH_H 9 /* 7 above the baseline, 2 for the descenders of g and p */
#define LEGEND_SCALE_PX 1024 /* picture width per step of the font scale */
#define LEGEND_MARGIN 6      /* panel from the picture's corner, and padding (font px) */
#define LEGEND_SWATCH 7      /* swatch square (font px) */
#define LEGEND_ROW 11        /* row pitch (font px) */

/* rows top to bottom, bit 4 the leftmost pixel; rows left out are blank */
typedef struct Glyph {
  char c;
  unsigned char rows[GLYPH_H];
} Glyph;

static const Glyph kGlyphs[] = {
    {'a', {0x00, 0x00, 0x0e, 0x01, 0x0f, 0x11, 0x0f}},
    {'c', {0x00, 0x00, 0x0e, 0x10, 0x10, 0x11, 0x0e}},
    {'d', {0x01, 0x01, 0x0d, 0x13, 0x11, 0x11, 0x0f}},
    {'e', {0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e}},
    {'f', {0x06, 0x09, 0x08, 0x1c, 0x08, 0x08, 0x08}},
    {'g', {0x00, 0x00, 0x0f, 0x11, 0x11, 0x11, 0x0f, 0x01, 0x0e}},
    {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0x00, 0x0c, 0x04, 0x04, 0x04, 0x0e}},
    {'l', {0x0c, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}},
    {'m', {0x00, 0x00, 0x1a, 0x15, 0x15, 0x11, 0x11}},
    {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0x00, 0x00, 0x0e, 0x11, 0x11, 0x11, 0x0e}},
    {'p', {0x00, 0x00, 0x1e, 0x11, 0x11, 0x11, 0x1e, 0x10, 0x10}},
    {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0x00, 0x00, 0x0f, 0x10, 0x0e, 0x01, 0x1e}},
    {'t', {0x08, 0x08, 0x1c, 0x08, 0x08, 0x09, 0x06}},
};

typedef struct LegendRow {
  unsigned color;
  int line; /* 1: a line swatch (a trajectory), 0: a dot */
  const char *label;
} LegendRow;

static const LegendRow kRows[] = {
    {MG_COLOR_SPREAD_HIT, 0, "reached goal"},
    {MG_COLOR_SPREAD_MISS, 0, "missed"},
    {MG_COLOR_CONTACT, 0, "first contact"},
    {MG_COLOR_SPREAD, 1, "samples"},
    {MG_COLOR_PATH, 1, "nominal plan"},
};
#define LEGEND_ROWS ((int)(sizeof kRows / sizeof kRows[0]))

/* a rectangle of font pixels (x, y, w, h) at scale s, clipped to the image */
static void fill(mgImage *img, int s, int x, int y, int w, int h, unsigned rgb) {
  for (int j = y * s; j < (y + h) * s && j < img->height_px; j++)
    for (int i = x * s; i < (x + w) * s && i < img->width_px; i++) {
      unsigned char *p = img->rgb + ((size_t)j * img->width_px + i) * 3;
      p[0] = (unsigned char)(rgb >> 16);
      p[1] = (unsigned char)(rgb >> 8 & 0xff);
      p[2] = (unsigned char)(rgb & 0xff);
    }
}

static const Glyph *glyph(char c) {
  for (size_t k = 0; k < sizeof kGlyphs / sizeof kGlyphs[0]; k++)
    if (kGlyphs[k].c == c) return &kGlyphs[k];
  return NULL; /* a space, or a letter the labels do not use: blank */
}

static void text(mgImage *img, int s, int x, int y, const char *str) {
  for (; *str; str++, x += GLYPH_W + 1) {
    const Glyph *g = glyph(*str);
    for (int r = 0; g && r < GLYPH_H; r++)
      for (int b = 0; b < GLYPH_W; b++)
        if (g->rows[r] >> (GLYPH_W - 1 - b) & 1) fill(img, s, x + b, y + r, 1, 1, MG_COLOR_LEGEND_INK);
  }
}

int mgRender_legendScale(int width_px) { return width_px / LEGEND_SCALE_PX + 1; }

/* pixels of (x, y, w, h) in font pixels at scale s that are plain ground */
static long plainPixels(const mgImage *img, int s, int x, int y, int w, int h) {
  long n = 0;
  for (int j = y * s; j < (y + h) * s && j < img->height_px; j++)
    for (int i = x * s; i < (x + w) * s && i < img->width_px; i++) {
      unsigned c = mgImage_pixel(img, i, j);
      n += c == MG_COLOR_GROUND || c == MG_COLOR_GRID || c == MG_COLOR_GRID_FINE ||
           c == MG_COLOR_BACKGROUND;
    }
  return n;
}

void mgRender_spreadLegend(mgImage *img) {
  int s = mgRender_legendScale(img->width_px);
  size_t longest = 0;
  for (int k = 0; k < LEGEND_ROWS; k++)
    if (strlen(kRows[k].label) > longest) longest = strlen(kRows[k].label);
  /* in font pixels: margin, padding, swatch, gap, text, padding */
  int pad = LEGEND_MARGIN / 2;
  int w = 2 * pad + LEGEND_SWATCH + pad + (int)longest * (GLYPH_W + 1);
  int h = 2 * pad + LEGEND_ROWS * LEGEND_ROW - (LEGEND_ROW - LEGEND_SWATCH);
  int right = img->width_px / s - LEGEND_MARGIN - w, bottom = img->height_px / s - LEGEND_MARGIN - h;
  int corners[4][2] = {{LEGEND_MARGIN, LEGEND_MARGIN}, {right, LEGEND_MARGIN},
                       {LEGEND_MARGIN, bottom}, {right, bottom}};
  int x0 = LEGEND_MARGIN, y0 = LEGEND_MARGIN;
  long best = -1;
  for (int k = 0; k < 4; k++) {
    if (corners[k][0] < LEGEND_MARGIN || corners[k][1] < LEGEND_MARGIN) continue;
    long n = plainPixels(img, s, corners[k][0] - 1, corners[k][1] - 1, w + 2, h + 2);
    if (n > best) best = n, x0 = corners[k][0], y0 = corners[k][1];
  }
  fill(img, s, x0 - 1, y0 - 1, w + 2, h + 2, MG_COLOR_LEGEND_INK);
  fill(img, s, x0, y0, w, h, MG_COLOR_LEGEND);
  for (int k = 0; k < LEGEND_ROWS; k++) {
    int x = x0 + pad, y = y0 + pad + k * LEGEND_ROW;
    if (kRows[k].line) {
      fill(img, s, x, y + LEGEND_SWATCH / 2 - 1, LEGEND_SWATCH, 2, kRows[k].color);
    } else {
      /* outlined, so that the white mark shows on the light panel */
      fill(img, s, x, y, LEGEND_SWATCH, LEGEND_SWATCH, MG_COLOR_LEGEND_INK);
      fill(img, s, x + 1, y + 1, LEGEND_SWATCH - 2, LEGEND_SWATCH - 2, kRows[k].color);
    }
    text(img, s, x + LEGEND_SWATCH + pad, y, kRows[k].label);
  }
}
