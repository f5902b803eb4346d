/* Render settings, scene extent, cameras and the log-vs-world check
 * (see include/microga/render.h).
 *
 * Both views are a projection matrix P and a modelview matrix V, column-major
 * as OpenGL takes them. The renderer loads exactly these into GL, and
 * mgCamera_project applies the same P * V followed by the viewport mapping:
 *
 *   clip = P * V * (x y z 1)'      ndc = clip.xyz / clip.w
 *   px   = (ndc.x + 1) / 2 * width_px
 *   py   = (1 - ndc.y) / 2 * height_px      (image y grows downwards)
 *
 * so a test can predict the pixel of any world point. */
#include <ctype.h>
#include <math.h>
#include <string.h>

#include "microga/render.h"
#include "render_int.h"

/* default margin around the fitted extent (m) */
#define DEFAULT_MARGIN_M 0.1
/* perspective camera: vertical field of view and elevation above the ground */
#define PERSPECTIVE_FOV_DEG 45.0
#define PERSPECTIVE_ELEVATION_DEG 50.0
#define PERSPECTIVE_FIT_ITERATIONS 30 /* bisection steps of the camera distance */
/* log check thresholds (documented in render.h) */
#define LOG_START_TOLERANCE_M 0.25
#define LOG_OUTSIDE_LIMIT_M 5.0


mgRenderDef mgRender_defaultDef(void) {
  mgRenderDef def;
  def.view = MG_VIEW_TOP;
  def.width_px = 1024;
  def.height_px = 768;
  def.margin_m = DEFAULT_MARGIN_M;
  return def;
}

int mgRender_parseView(const char *text, mgView *view) {
  if (strcmp(text, "top") == 0) {
    *view = MG_VIEW_TOP;
    return 0;
  }
  if (strcmp(text, "perspective") == 0) {
    *view = MG_VIEW_PERSPECTIVE;
    return 0;
  }
  return -1;
}

/* digits only, no sign, no overflow: 1..5 digits is enough for the bounds */
static int parseDimension(const char *s, size_t len, int *out) {
  if (len == 0 || len > 5) return -1;
  int v = 0;
  for (size_t i = 0; i < len; i++) {
    if (!isdigit((unsigned char)s[i])) return -1;
    v = v * 10 + (s[i] - '0');
  }
  if (v < MG_RENDER_SIZE_MIN || v > MG_RENDER_SIZE_MAX) return -1;
  *out = v;
  return 0;
}

int mgRender_parseSize(const char *text, int *width_px, int *height_px) {
  const char *x = strchr(text, 'x');
  if (!x || strchr(x + 1, 'x')) return -1;
  int w, h;
  if (parseDimension(text, (size_t)(x - text), &w) != 0 ||
      parseDimension(x + 1, strlen(x + 1), &h) != 0)
    return -1;
  *width_px = w;
  *height_px = h;
  return 0;
}

void mgRender_robotPose(const mgWorld *world, const mgLog *log, double pos[3], double *yaw_rad) {
  if (log) {
    memcpy(pos, log->result.final_pos, sizeof(double) * 3);
    *yaw_rad = log->result.final_rpy[2];
  } else {
    memcpy(pos, world->start.pos, sizeof(double) * 3);
    /* rot is row-major: yaw from the first column (r00, r10) */
    *yaw_rad = atan2(world->start.rot[3], world->start.rot[0]);
  }
}

/* grows box (xmin ymin xmax ymax) to hold the disc (x, y, r) */
static void boxAdd(double box[4], double x, double y, double r) {
  if (x - r < box[0]) box[0] = x - r;
  if (y - r < box[1]) box[1] = y - r;
  if (x + r > box[2]) box[2] = x + r;
  if (y + r > box[3]) box[3] = y + r;
}

void mgRender_geomBounds(const mgGeom *g, double lo[3], double hi[3]) {
  double half[3];
  switch (g->type) {
    case MG_SHAPE_BOX:
      for (int k = 0; k < 3; k++) half[k] = 0.5 * g->size[k];
      break;
    case MG_SHAPE_CYLINDER:
      half[0] = half[1] = g->radius;
      half[2] = 0.5 * g->length;
      break;
    default: /* sphere; planes are not drawn */
      half[0] = half[1] = half[2] = g->radius;
      break;
  }
  /* axis-aligned bounds of the rotated local box: |R| * half */
  for (int r = 0; r < 3; r++) {
    double e = 0;
    for (int c = 0; c < 3; c++) e += fabs(g->pose.rot[r * 3 + c]) * half[c];
    lo[r] = g->pose.pos[r] - e;
    hi[r] = g->pose.pos[r] + e;
  }
}

/* the extent without margin, and the highest point of the scene */
static void sceneExtent(const mgWorld *world, const mgLog *log, double box[4], double *zmax) {
  box[0] = box[1] = HUGE_VAL;
  box[2] = box[3] = -HUGE_VAL;
  *zmax = 0;
  for (int i = 0; i < world->nobstacles; i++) {
    const mgGeom *g = &world->obstacles[i];
    if (g->type == MG_SHAPE_PLANE) continue;
    double lo[3], hi[3];
    mgRender_geomBounds(g, lo, hi);
    boxAdd(box, lo[0], lo[1], 0);
    boxAdd(box, hi[0], hi[1], 0);
    if (hi[2] > *zmax) *zmax = hi[2];
  }
  boxAdd(box, world->start.pos[0], world->start.pos[1], world->robot.bounding_radius_m);
  boxAdd(box, world->goal[0], world->goal[1], world->goal_tolerance_m);
  double pos[3], yaw;
  mgRender_robotPose(world, log, pos, &yaw);
  boxAdd(box, pos[0], pos[1], world->robot.bounding_radius_m);
  double robot_top = pos[2] + 2 * world->robot.bounding_radius_m;
  if (robot_top > *zmax) *zmax = robot_top;
  if (log) {
    for (int i = 0; i < log->nrecords; i++)
      boxAdd(box, log->records[i].pos[0], log->records[i].pos[1], 0);
    for (int i = 0; i < log->ncontacts; i++) boxAdd(box, log->contacts[i][1], log->contacts[i][2], 0);
  }
}

void mgRender_extent(const mgWorld *world, const mgLog *log, double box[4]) {
  double zmax;
  sceneExtent(world, log, box, &zmax);
}

/* column-major 4x4 helpers */
static void matIdentity(double m[16]) {
  memset(m, 0, sizeof(double) * 16);
  m[0] = m[5] = m[10] = m[15] = 1;
}

static void matMul(const double a[16], const double b[16], double out[16]) {
  double r[16];
  for (int c = 0; c < 4; c++)
    for (int row = 0; row < 4; row++) {
      double s = 0;
      for (int k = 0; k < 4; k++) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  memcpy(out, r, sizeof r);
}

/* what glOrtho(l, r, b, t, n, f) multiplies by */
static void matOrtho(double m[16], double l, double r, double b, double t, double n, double f) {
  matIdentity(m);
  m[0] = 2 / (r - l);
  m[5] = 2 / (t - b);
  m[10] = -2 / (f - n);
  m[12] = -(r + l) / (r - l);
  m[13] = -(t + b) / (t - b);
  m[14] = -(f + n) / (f - n);
}

/* what gluPerspective(fovy, aspect, n, f) multiplies by */
static void matPerspective(double m[16], double fovy_rad, double aspect, double n, double f) {
  double c = 1 / tan(fovy_rad / 2);
  memset(m, 0, sizeof(double) * 16);
  m[0] = c / aspect;
  m[5] = c;
  m[10] = (f + n) / (n - f);
  m[11] = -1;
  m[14] = 2 * f * n / (n - f);
}

/* what gluLookAt(eye, centre, up) multiplies by */
static void matLookAt(double m[16], const double eye[3], const double at[3], const double up[3]) {
  double f[3] = {at[0] - eye[0], at[1] - eye[1], at[2] - eye[2]};
  double fl = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (int k = 0; k < 3; k++) f[k] /= fl;
  double s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2],
                 f[0] * up[1] - f[1] * up[0]};
  double sl = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (int k = 0; k < 3; k++) s[k] /= sl;
  double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
  matIdentity(m);
  for (int k = 0; k < 3; k++) {
    m[k * 4 + 0] = s[k];
    m[k * 4 + 1] = u[k];
    m[k * 4 + 2] = -f[k];
  }
  m[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
  m[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
  m[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
}

/* the perspective camera at dist (m) from the look-at point above (cx, cy):
 * behind the start, opposite its heading, PERSPECTIVE_ELEVATION_DEG up */
static void perspectiveAt(mgCamera *cam, const mgWorld *world, double cx, double cy, double radius,
                          double dist) {
  double aspect = (double)cam->width_px / cam->height_px;
  double start_yaw = atan2(world->start.rot[3], world->start.rot[0]);
  double elev = PERSPECTIVE_ELEVATION_DEG * MG_PI / 180;
  double at[3] = {cx, cy, 0.25 * cam->zmax_m};
  double eye[3] = {at[0] - dist * cos(elev) * cos(start_yaw),
                   at[1] - dist * cos(elev) * sin(start_yaw), at[2] + dist * sin(elev)};
  double up[3] = {0, 0, 1};
  matLookAt(cam->modelview, eye, at, up);
  double near_m = dist - 2 * radius, far_m = dist + 4 * radius;
  if (near_m < 0.01 * dist) near_m = 0.01 * dist;
  matPerspective(cam->proj, PERSPECTIVE_FOV_DEG * MG_PI / 180, aspect, near_m, far_m);
}

/* the camera for def fitting box (xmin ymin xmax ymax, m) and zmax (m) */
static void cameraForBox(const mgWorld *world, const double box[4], double zmax,
                         const mgRenderDef *def, mgCamera *cam) {
  memset(cam, 0, sizeof *cam);
  cam->view = def->view;
  cam->width_px = def->width_px;
  cam->height_px = def->height_px;
  cam->zmax_m = zmax;
  memcpy(cam->extent, box, sizeof cam->extent);
  double aspect = (double)def->width_px / def->height_px;
  double cx = 0.5 * (box[0] + box[2]), cy = 0.5 * (box[1] + box[3]);
  double half_w = 0.5 * (box[2] - box[0]) + def->margin_m;
  double half_h = 0.5 * (box[3] - box[1]) + def->margin_m;
  /* a degenerate scene (a point) still gets a metre of view */
  if (half_w < 0.5 && half_h < 0.5) half_w = half_h = 0.5;

  if (def->view == MG_VIEW_TOP) {
    /* widen the short side so pixels stay square */
    if (half_w / half_h < aspect)
      half_w = half_h * aspect;
    else
      half_h = half_w / aspect;
    /* eye frame = world frame: z up towards the viewer; depth covers the
     * scene from 1 m below the ground to 1 m above its highest point */
    double ztop = cam->zmax_m + 1, zbottom = -1;
    matOrtho(cam->proj, cx - half_w, cx + half_w, cy - half_h, cy + half_h, -ztop, -zbottom);
    matIdentity(cam->modelview);
    return;
  }

  /* perspective: from the bounding sphere's distance (which surely fits),
   * move in while the corners of the extent's box (margin included, ground
   * to highest point) all stay inside the picture */
  double radius = sqrt(half_w * half_w + half_h * half_h + 0.25 * cam->zmax_m * cam->zmax_m);
  double fovy = PERSPECTIVE_FOV_DEG * MG_PI / 180;
  double fov_narrow = aspect >= 1 ? fovy : 2 * atan(tan(fovy / 2) * aspect);
  double far_dist = radius / sin(fov_narrow / 2), near_dist = 0.1 * far_dist;
  double corners[8][3];
  for (int k = 0; k < 8; k++) {
    corners[k][0] = k & 1 ? cx + half_w : cx - half_w;
    corners[k][1] = k & 2 ? cy + half_h : cy - half_h;
    corners[k][2] = k & 4 ? cam->zmax_m : 0;
  }
  for (int iter = 0; iter < PERSPECTIVE_FIT_ITERATIONS; iter++) {
    double mid = 0.5 * (near_dist + far_dist);
    perspectiveAt(cam, world, cx, cy, radius, mid);
    int fits = 1;
    for (int k = 0; k < 8 && fits; k++) {
      double px[2];
      fits = mgCamera_project(cam, corners[k], px) == 0 && px[0] >= 0 && px[1] >= 0 &&
             px[0] <= cam->width_px && px[1] <= cam->height_px;
    }
    if (fits)
      far_dist = mid;
    else
      near_dist = mid;
  }
  perspectiveAt(cam, world, cx, cy, radius, far_dist);
}

void mgRender_camera(const mgWorld *world, const mgLog *log, const mgRenderDef *def, mgCamera *cam) {
  double box[4], zmax;
  sceneExtent(world, log, box, &zmax);
  cameraForBox(world, box, zmax, def, cam);
}

void mgRender_cameraSpread(const mgWorld *world, const mgLog *log, const mgLog *samples, int n,
                           const mgRenderDef *def, mgCamera *cam) {
  double box[4], zmax;
  sceneExtent(world, log, box, &zmax);
  for (int k = 0; k < n; k++) {
    const mgLog *l = &samples[k];
    for (int i = 0; i < l->nrecords; i++) boxAdd(box, l->records[i].pos[0], l->records[i].pos[1], 0);
    boxAdd(box, l->result.final_pos[0], l->result.final_pos[1], world->robot.bounding_radius_m);
  }
  cameraForBox(world, box, zmax, def, cam);
}

int mgCamera_project(const mgCamera *cam, const double p[3], double px[2]) {
  double m[16];
  matMul(cam->proj, cam->modelview, m);
  double clip[4];
  for (int row = 0; row < 4; row++)
    clip[row] = m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row];
  if (clip[3] <= 0) return -1;
  px[0] = (clip[0] / clip[3] + 1) / 2 * cam->width_px;
  px[1] = (1 - clip[1] / clip[3]) / 2 * cam->height_px;
  return 0;
}

static const char *baseName(const char *path) {
  const char *slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

/* how far (x, y) lies outside box, 0 inside (m) */
static double outside(const double box[4], double x, double y) {
  double dx = x < box[0] ? box[0] - x : x > box[2] ? x - box[2] : 0;
  double dy = y < box[1] ? box[1] - y : y > box[3] ? y - box[3] : 0;
  return sqrt(dx * dx + dy * dy);
}

int mgRender_checkLog(const mgWorld *world, const mgLog *log, const char *log_name, mgError *err) {
  const char *lw = baseName(log->header.world), *ww = baseName(world->path);
  if (lw[0] && ww[0] && strcmp(lw, ww) != 0)
    return mgError_set(err, MG_EXIT_INPUT, "%s: log was recorded in world '%s', not '%s'", log_name,
                       lw, ww);
  if (log->nrecords > 0) {
    double dx = log->records[0].pos[0] - world->start.pos[0];
    double dy = log->records[0].pos[1] - world->start.pos[1];
    double d = sqrt(dx * dx + dy * dy);
    if (!(d <= LOG_START_TOLERANCE_M))
      return mgError_set(err, MG_EXIT_INPUT,
                         "%s: trajectory starts at (%.3f, %.3f), %.2f m from the world's start "
                         "(%.3f, %.3f): not a log of this world",
                         log_name, log->records[0].pos[0], log->records[0].pos[1], d,
                         world->start.pos[0], world->start.pos[1]);
  }
  /* the world's own extent: no log */
  double box[4], zmax;
  sceneExtent(world, NULL, box, &zmax);
  for (int i = 0; i < log->nrecords + log->ncontacts; i++) {
    double x = i < log->nrecords ? log->records[i].pos[0] : log->contacts[i - log->nrecords][1];
    double y = i < log->nrecords ? log->records[i].pos[1] : log->contacts[i - log->nrecords][2];
    double out = outside(box, x, y);
    if (!(out <= LOG_OUTSIDE_LIMIT_M))
      return mgError_set(err, MG_EXIT_INPUT,
                         "%s: position (%.3f, %.3f) lies %.1f m outside the world's extent: not a "
                         "log of this world",
                         log_name, x, y, out);
  }
  double out = outside(box, log->result.final_pos[0], log->result.final_pos[1]);
  if (!(out <= LOG_OUTSIDE_LIMIT_M))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s: final position lies %.1f m outside the world's extent: not a log of "
                       "this world",
                       log_name, out);
  return 0;
}
