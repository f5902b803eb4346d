/* Pictures of a world and a trajectory: off-screen OpenGL (OSMesa) to PNG.
 *
 * A render draws, from bottom to top: the ground with a 1 m grid (and 10 cm
 * lines when they are far enough apart to see), the goal disc with its
 * tolerance radius, the start marker (a triangle pointing along the start
 * heading), the trajectory of a state log as a polyline 1 cm above the
 * ground, every obstacle at its world pose and size (box, cylinder, sphere;
 * planes other than the ground are not drawn), the robot's collision
 * geometry at its final pose (the start pose without a log), then over
 * everything the log's contact events (robot positions while touching an
 * obstacle) as square dots and, in the top view, a heading arrow just ahead
 * of the robot (from 0.6 to 1.6 bounding radii ahead, at least 8 cm long).
 *
 * Views:
 *   top          orthographic map, looking down -z, +x right, +y up; fitted to
 *                the extent (obstacles, start, goal disc, trajectory, robot)
 *                plus a margin, aspect ratio preserved (square pixels).
 *                Flat colours, no lighting, no antialiasing, no dithering: a
 *                pixel inside a shape has exactly that shape's colour below.
 *   perspective  a camera behind the start (opposite its heading), 50 deg
 *                above the ground, looking at the extent's centre, as close
 *                as it can be with the extent's box (margin included) still
 *                whole in the picture; simple lighting on obstacles and
 *                robot, so their colours vary with shading (ground, grid,
 *                goal, start, path and contacts stay unlit and exact). No
 *                heading arrow.
 *
 * Image coordinates: origin at the top-left corner, x right, y down, in
 * pixels; pixel (i, j) covers [i, i+1) x [j, j+1), so its centre is
 * (i + 0.5, j + 0.5). mgCamera_project maps world points to these. */
#ifndef MICROGA_RENDER_H
#define MICROGA_RENDER_H

#include "microga/common.h"
#include "microga/statelog.h"
#include "microga/world.h"

/* flat colours, 0xRRGGBB (exact in the top view) */
#define MG_COLOR_BACKGROUND 0xffffffu /* outside the ground (world without ground) */
#define MG_COLOR_GROUND 0xece8dcu     /* ground plane */
#define MG_COLOR_GRID_FINE 0xdcd8ccu  /* 10 cm grid lines */
#define MG_COLOR_GRID 0xa8a498u       /* 1 m grid lines */
#define MG_COLOR_GOAL 0x3caa3cu       /* goal disc (tolerance radius) */
#define MG_COLOR_GOAL_EDGE 0x1e641eu  /* goal disc outline */
#define MG_COLOR_START 0x1f6fc0u      /* start marker */
#define MG_COLOR_PATH 0xff8c00u       /* trajectory */
#define MG_COLOR_CONTACT 0xd01010u    /* contact events */
#define MG_COLOR_WALL 0x8c3a28u       /* obstacles */
#define MG_COLOR_ROBOT 0x383838u      /* robot geometry */
#define MG_COLOR_HEADING 0xffd700u    /* robot heading arrow */
/* the spread picture (mgRender_spreadImage) */
#define MG_COLOR_SPREAD 0x2850b4u      /* sample trajectories, blended faint over the ground */
#define MG_COLOR_SPREAD_HIT 0xffffffu  /* end point of a sample that reached the goal (inside the green disc) */
#define MG_COLOR_SPREAD_MISS 0x101010u /* end point of one that did not */
#define MG_COLOR_LEGEND 0xf7f5efu      /* its legend's panel, lighter than the ground */
#define MG_COLOR_LEGEND_INK 0x202020u  /* the legend's text, border and swatch outlines */

/* image size bounds for each dimension (px) */
#define MG_RENDER_SIZE_MIN 16
#define MG_RENDER_SIZE_MAX 8192

typedef enum mgView { MG_VIEW_TOP, MG_VIEW_PERSPECTIVE } mgView;

typedef struct mgRenderDef {
  mgView view;
  int width_px;
  int height_px;
  double margin_m; /* space around the extent */
} mgRenderDef;

/* top view, 1024 x 768, 10 cm margin */
mgRenderDef mgRender_defaultDef(void);
/* "top" or "perspective"; -1 (nothing changed) for anything else */
int mgRender_parseView(const char *text, mgView *view);
/* "WxH" with each in MG_RENDER_SIZE_MIN..MG_RENDER_SIZE_MAX, digits only;
 * -1 (nothing changed) when malformed or out of bounds */
int mgRender_parseSize(const char *text, int *width_px, int *height_px);

/* the camera a render uses: the same matrices go to OpenGL and to
 * mgCamera_project, so tests can compute where things must appear */
typedef struct mgCamera {
  mgView view;
  int width_px, height_px;
  double proj[16];     /* projection, column-major (OpenGL order) */
  double modelview[16];/* world -> eye, column-major */
  double extent[4];    /* xmin ymin xmax ymax (m) of what the view fits, before the margin */
  double zmax_m;       /* highest point of the scene (obstacle tops, robot) (m) */
} mgCamera;

/* horizontal extent of a scene: obstacles (planes excluded), the goal disc,
 * discs of the robot's bounding radius at the start and at the drawn pose,
 * and the log's records and contacts when log is not NULL.
 * box = xmin ymin xmax ymax (m) */
void mgRender_extent(const mgWorld *world, const mgLog *log, double box[4]);
/* the camera for def over world (and log, which may be NULL) */
void mgRender_camera(const mgWorld *world, const mgLog *log, const mgRenderDef *def, mgCamera *cam);
/* world point p (m) -> image pixel coordinates px (see the top of this file);
 * returns 0, or -1 when p is behind a perspective camera (px untouched) */
int mgCamera_project(const mgCamera *cam, const double p[3], double px[2]);

/* does log belong to world? MG_EXIT_INPUT with a message naming log_name when
 *  - the log header's world file has another base name than world->path
 *    (skipped when either is empty), or
 *  - its first record is more than 0.25 m (horizontally) from the start, or
 *  - any record, contact or the final position lies more than 5 m outside
 *    the world's own extent (mgRender_extent without the log; a 6-move plan
 *    of the paper's codec travels at most 3 m). */
int mgRender_checkLog(const mgWorld *world, const mgLog *log, const char *log_name, mgError *err);

/* an 8-bit RGB image, rows top first, 3 bytes per pixel */
typedef struct mgImage {
  int width_px, height_px;
  unsigned char *rgb; /* malloc'd, width_px * height_px * 3 */
} mgImage;

/* 0xRRGGBB of pixel (x, y), (x, y) inside the image */
unsigned mgImage_pixel(const mgImage *img, int x, int y);
void mgImage_free(mgImage *img);

/* renders the scene into img (which the caller frees with mgImage_free);
 * log may be NULL (world only). Loads OSMesa on the first call (the
 * library MICROGA_OSMESA_LIBRARY names, default libOSMesa.so.8), so a
 * process that never renders never maps it. MG_EXIT_RUNTIME when the
 * library or one of its entry points is missing or no OSMesa context can
 * be made; needs no display. */
int mgRender_image(const mgWorld *world, const mgLog *log, const mgRenderDef *def, mgImage *img,
                   mgError *err);
/* mgRender_image, then mgPng_write: path is the whole PNG or untouched */
int mgRender_png(const mgWorld *world, const mgLog *log, const mgRenderDef *def, const char *path,
                 mgError *err);

/* the spread picture: the same scene for the nominal log, with under its
 * path every sample's trajectory drawn in MG_COLOR_SPREAD blended at an
 * opacity that falls with n (so where many overlap is darker: the picture
 * shows where the plan fans out), and over everything but the heading
 * arrow each sample's first contact as a small MG_COLOR_CONTACT dot and its
 * end point as a small dot, MG_COLOR_SPREAD_HIT when reached[k] is set and
 * MG_COLOR_SPREAD_MISS otherwise. The view fits the samples too. A legend
 * in the top-left corner names those marks and lines. With n = 0 it draws
 * exactly what mgRender_image draws for nominal (no legend). */
int mgRender_spreadImage(const mgWorld *world, const mgLog *nominal, const mgLog *samples,
                         const int *reached, int n, const mgRenderDef *def, mgImage *img,
                         mgError *err);
/* mgRender_spreadImage, then mgPng_write; def NULL = mgRender_defaultDef() */
int mgRender_spreadPng(const mgWorld *world, const mgLog *nominal, const mgLog *samples,
                       const int *reached, int n, const mgRenderDef *def, const char *path,
                       mgError *err);

/* what `microga render` does, for replay --png and the run's best.png:
 * reads the state log at log_path (NULL: world only; MG_EXIT_INPUT when it
 * is garbled or fails mgRender_checkLog), renders, writes png_path
 * atomically. def NULL = mgRender_defaultDef(). */
int mgRender_pngFromLog(const mgWorld *world, const char *log_path, const mgRenderDef *def,
                        const char *png_path, mgError *err);

/* writes img as an 8-bit RGB PNG atomically (temporary file + rename);
 * on error (MG_EXIT_RUNTIME) no file is left at path or beside it */
int mgPng_write(const char *path, const mgImage *img, mgError *err);
/* reads any PNG into an RGB image; MG_EXIT_INPUT when it is not one */
int mgPng_read(const char *path, mgImage *img, mgError *err);

#endif
