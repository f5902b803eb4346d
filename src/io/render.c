/* Off-screen rendering of a world and a trajectory with OSMesa and legacy
 * fixed-function OpenGL (see include/microga/render.h for what is drawn).
 *
 * One call = one OSMesa context rendering into a malloc'd RGBA buffer, read
 * back as an mgImage (GL's rows run bottom-up, an mgImage's top-down, so the
 * rows are flipped), context destroyed. Nothing needs a display. microga
 * does not link OSMesa: each call dlopens it and reaches every entry point
 * through a table in its own mgGl (see loadGl).
 *
 * The robot is drawn as the geometry that can touch obstacles (its collide
 * bitmask meets the drive plugin's obstacleBitmask, when the model has one).
 *
 * Layers in the top view stack by height (depth test, less-or-equal):
 *
 *   z (m)  0      ground          0.001  grid lines      0.002  goal disc
 *          0.003  goal outline    0.004  start marker    0.010  trajectory
 *          real   obstacles, robot
 *   then, over everything: contacts (square dots at 0.012) and the heading arrow
 *
 * In memory an mgImage is the pixels row after row, top row first:
 *
 *   rgb: | R G B | R G B | ... width_px ... |   row 0 (top)
 *        | R G B | ...                      |   row 1
 *        ...                                    row height_px - 1 (bottom)
 *
 * On disk it is an 8-bit RGB PNG written with libpng's simplified API into
 * an mgAtomicFile, so a failed write never leaves a partial picture. */
#define _GNU_SOURCE /* RTLD_NODELETE */
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "microga/render.h"
#include "render_int.h"

/* OSMesa is loaded when a picture is rendered, not at start-up: it pulls in
 * libLLVM (~43 MB of mapped pages) that an optimiser run without --png never
 * needs. MICROGA_OSMESA_LIBRARY names another library (or, in the tests, a
 * missing one). */
#define MG_OSMESA_LIBRARY "libOSMesa.so.8"

/* every GL / OSMesa entry point this file calls: X(return type, name without
 * its gl prefix, parameters); OSMesa's keep their whole name */
#define MG_GL_FUNCTIONS(X)                                                   \
  X(void, Begin, (GLenum))                                                   \
  X(void, BlendFunc, (GLenum, GLenum))                                       \
  X(void, Clear, (GLbitfield))                                               \
  X(void, ClearColor, (GLclampf, GLclampf, GLclampf, GLclampf))              \
  X(void, ClearDepth, (GLclampd))                                            \
  X(void, Color3ub, (GLubyte, GLubyte, GLubyte))                             \
  X(void, Color4ub, (GLubyte, GLubyte, GLubyte, GLubyte))                    \
  X(void, ColorMaterial, (GLenum, GLenum))                                   \
  X(void, DepthFunc, (GLenum))                                               \
  X(void, Disable, (GLenum))                                                 \
  X(void, Enable, (GLenum))                                                  \
  X(void, End, (void))                                                       \
  X(void, Finish, (void))                                                    \
  X(GLenum, GetError, (void))                                                \
  X(void, Lightfv, (GLenum, GLenum, const GLfloat *))                        \
  X(void, LineWidth, (GLfloat))                                              \
  X(void, LoadMatrixd, (const GLdouble *))                                   \
  X(void, MatrixMode, (GLenum))                                              \
  X(void, MultMatrixd, (const GLdouble *))                                   \
  X(void, Normal3d, (GLdouble, GLdouble, GLdouble))                          \
  X(void, Normal3dv, (const GLdouble *))                                     \
  X(void, PointSize, (GLfloat))                                              \
  X(void, PopMatrix, (void))                                                 \
  X(void, PushMatrix, (void))                                                \
  X(void, Rotated, (GLdouble, GLdouble, GLdouble, GLdouble))                 \
  X(void, ShadeModel, (GLenum))                                              \
  X(void, Translated, (GLdouble, GLdouble, GLdouble))                        \
  X(void, Vertex3d, (GLdouble, GLdouble, GLdouble))                          \
  X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))
#define MG_OSMESA_FUNCTIONS(X)                                               \
  X(OSMesaContext, OSMesaCreateContextAttribs, (const int *, OSMesaContext)) \
  X(void, OSMesaDestroyContext, (OSMesaContext))                             \
  X(GLboolean, OSMesaMakeCurrent, (OSMesaContext, void *, GLenum, GLsizei, GLsizei))

/* the loaded library and its entry points, owned by one render call */
typedef struct mgGl {
  void *lib; /* dlopen handle */
#define MG_GL_FIELD(ret, name, params) ret(GLAPIENTRY *name) params;
  MG_GL_FUNCTIONS(MG_GL_FIELD)
  MG_OSMESA_FUNCTIONS(MG_GL_FIELD)
#undef MG_GL_FIELD
} mgGl;

/* the table's types are the headers' prototypes (checked, never called) */
#define MG_GL_CHECK(ret, name, params)                                      \
  _Static_assert(_Generic(&gl##name, ret(GLAPIENTRY *) params: 1, default: 0), \
                 "gl" #name " has another type in GL/gl.h");
#define MG_OSMESA_CHECK(ret, name, params)                                \
  _Static_assert(_Generic(&name, ret(GLAPIENTRY *) params: 1, default: 0), \
                 #name " has another type in GL/osmesa.h");
MG_GL_FUNCTIONS(MG_GL_CHECK)
MG_OSMESA_FUNCTIONS(MG_OSMESA_CHECK)

/* dlopens OSMesa and fills gl; MG_EXIT_RUNTIME naming the library and the
 * loader's reason when it or an entry point is missing (gl then holds
 * nothing to unload) */
static int loadGl(mgGl *gl, mgError *err) {
  memset(gl, 0, sizeof *gl);
  const char *name = getenv("MICROGA_OSMESA_LIBRARY");
  if (!name || !*name) name = MG_OSMESA_LIBRARY;
  /* never unmapped: llvmpipe's threads and caches may outlive a context */
  gl->lib = dlopen(name, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!gl->lib)
    return mgError_set(err, MG_EXIT_RUNTIME,
                       "cannot render a picture: OSMesa (off-screen OpenGL, Debian's libosmesa6) "
                       "is not available: %s", dlerror());
  const char *missing = NULL;
  /* POSIX: a function pointer is stored through a void * from dlsym */
#define MG_GL_LOAD(ret, fname, params) \
  if (!missing && !(*(void **)&gl->fname = dlsym(gl->lib, "gl" #fname))) missing = "gl" #fname;
#define MG_OSMESA_LOAD(ret, fname, params) \
  if (!missing && !(*(void **)&gl->fname = dlsym(gl->lib, #fname))) missing = #fname;
  MG_GL_FUNCTIONS(MG_GL_LOAD)
  MG_OSMESA_FUNCTIONS(MG_OSMESA_LOAD)
#undef MG_GL_LOAD
#undef MG_OSMESA_LOAD
  if (missing) {
    dlclose(gl->lib);
    memset(gl, 0, sizeof *gl);
    return mgError_set(err, MG_EXIT_RUNTIME, "cannot render a picture: %s has no %s", name, missing);
  }
  return 0;
}

static void unloadGl(mgGl *gl) {
  if (gl->lib) dlclose(gl->lib);
  memset(gl, 0, sizeof *gl);
}

#define Z_GRID_M 0.001
#define Z_GOAL_M 0.002
#define Z_GOAL_EDGE_M 0.003
#define Z_START_M 0.004
#define Z_SPREAD_M 0.007 /* sample trajectories, under the nominal path */
#define Z_PATH_M 0.010
#define Z_CONTACT_M 0.012 /* drawn over everything but the heading arrow */
#define CONTACT_DOT_PX 7.0
#define SPREAD_DOT_PX 5.0      /* a sample's contact and end point */
#define SPREAD_LINE_PX 2.0
/* a sample line's opacity: SPREAD_ALPHA_SUM / n, so n lines on one pixel
 * add up to about the same darkness for any n, within these bounds */
#define SPREAD_ALPHA_SUM 16.0
#define SPREAD_ALPHA_MIN 0.08
#define SPREAD_ALPHA_MAX 0.6
#define START_MARKER_LENGTH_M 0.12
#define START_MARKER_WIDTH_M 0.08
#define MARKER_MIN_PX 16.0 /* top view: start and heading arrows never shorter */
#define HEADING_MIN_LENGTH_M 0.08
#define HEADING_GAP 0.6 /* heading arrow starts this many bounding radii ahead */
#define GRID_FINE_SPACING_M 0.1
#define GRID_FINE_MIN_PX 6.0 /* 10 cm lines only when at least this far apart */
#define WALL_MIN_PX 2.0      /* top view: walls never drawn thinner (grid lines are 1 px) */
#define ROUND_SEGMENTS 48    /* discs and cylinders */
#define SPHERE_STACKS 16
#define ALL_BITS_MASK 65535.0 /* SDF's default collide_bitmask */


static void color(const mgGl *gl, unsigned rgb) {
  gl->Color3ub((GLubyte)(rgb >> 16), (GLubyte)(rgb >> 8 & 0xff), (GLubyte)(rgb & 0xff));
}

/* multiplies the modelview by an mgPose (row-major rotation + translation) */
static void multPose(const mgGl *gl, const mgPose *p) {
  GLdouble m[16] = {p->rot[0], p->rot[3], p->rot[6], 0, p->rot[1], p->rot[4], p->rot[7], 0,
                    p->rot[2], p->rot[5], p->rot[8], 0, p->pos[0], p->pos[1], p->pos[2], 1};
  gl->MultMatrixd(m);
}

/* a box of full extents size, centred on the origin, with face normals */
static void drawBox(const mgGl *gl, const double size[3]) {
  double x = size[0] / 2, y = size[1] / 2, z = size[2] / 2;
  static const int faces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                  {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  static const double normals[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  gl->Begin(GL_QUADS);
  for (int f = 0; f < 6; f++) {
    gl->Normal3dv(normals[f]);
    for (int k = 0; k < 4; k++) {
      int v = faces[f][k]; /* bit 0: +x, bit 1: +y, bit 2: +z */
      gl->Vertex3d(v & 1 ? x : -x, v & 2 ? y : -y, v & 4 ? z : -z);
    }
  }
  gl->End();
}

/* a cylinder along local z, centred on the origin */
static void drawCylinder(const mgGl *gl, double r, double len) {
  double h = len / 2;
  gl->Begin(GL_QUAD_STRIP);
  for (int i = 0; i <= ROUND_SEGMENTS; i++) {
    double a = 2 * MG_PI * i / ROUND_SEGMENTS;
    gl->Normal3d(cos(a), sin(a), 0);
    gl->Vertex3d(r * cos(a), r * sin(a), h);
    gl->Vertex3d(r * cos(a), r * sin(a), -h);
  }
  gl->End();
  for (int cap = -1; cap <= 1; cap += 2) {
    gl->Begin(GL_TRIANGLE_FAN);
    gl->Normal3d(0, 0, cap);
    gl->Vertex3d(0, 0, cap * h);
    for (int i = 0; i <= ROUND_SEGMENTS; i++) {
      double a = 2 * MG_PI * i / ROUND_SEGMENTS * cap;
      gl->Vertex3d(r * cos(a), r * sin(a), cap * h);
    }
    gl->End();
  }
}

static void drawSphere(const mgGl *gl, double r) {
  for (int s = 0; s < SPHERE_STACKS; s++) {
    double a0 = MG_PI * s / SPHERE_STACKS - MG_PI / 2, a1 = MG_PI * (s + 1) / SPHERE_STACKS - MG_PI / 2;
    gl->Begin(GL_QUAD_STRIP);
    for (int i = 0; i <= ROUND_SEGMENTS; i++) {
      double b = 2 * MG_PI * i / ROUND_SEGMENTS;
      gl->Normal3d(cos(a1) * cos(b), cos(a1) * sin(b), sin(a1));
      gl->Vertex3d(r * cos(a1) * cos(b), r * cos(a1) * sin(b), r * sin(a1));
      gl->Normal3d(cos(a0) * cos(b), cos(a0) * sin(b), sin(a0));
      gl->Vertex3d(r * cos(a0) * cos(b), r * cos(a0) * sin(b), r * sin(a0));
    }
    gl->End();
  }
}

/* one geometry in the current frame; planes are not drawn */
static void drawGeom(const mgGl *gl, const mgGeom *g) {
  gl->PushMatrix();
  multPose(gl, &g->pose);
  if (g->type == MG_SHAPE_BOX) drawBox(gl, g->size);
  if (g->type == MG_SHAPE_CYLINDER) drawCylinder(gl, g->radius, g->length);
  if (g->type == MG_SHAPE_SPHERE) drawSphere(gl, g->radius);
  gl->PopMatrix();
}

/* the edges of one geometry as 1 px lines: in a map of a big maze a 1 cm
 * wall is thinner than a pixel and its faces would cover no pixel centre */
static void drawGeomEdges(const mgGl *gl, const mgGeom *g) {
  gl->PushMatrix();
  multPose(gl, &g->pose);
  gl->Begin(GL_LINES);
  if (g->type == MG_SHAPE_BOX) {
    /* 12 edges: pairs of corners (bit 0: +x, bit 1: +y, bit 2: +z) one bit apart */
    double h[3] = {g->size[0] / 2, g->size[1] / 2, g->size[2] / 2};
    for (int v = 0; v < 8; v++)
      for (int bit = 1; bit < 8; bit <<= 1)
        if (!(v & bit)) {
          int u = v | bit;
          gl->Vertex3d(v & 1 ? h[0] : -h[0], v & 2 ? h[1] : -h[1], v & 4 ? h[2] : -h[2]);
          gl->Vertex3d(u & 1 ? h[0] : -h[0], u & 2 ? h[1] : -h[1], u & 4 ? h[2] : -h[2]);
        }
  } else {
    /* cylinder: both caps and four side lines; sphere: three great circles */
    int cyl = g->type == MG_SHAPE_CYLINDER;
    double r = g->radius, h = cyl ? g->length / 2 : 0;
    for (int i = 0; i < ROUND_SEGMENTS; i++) {
      double a0 = 2 * MG_PI * i / ROUND_SEGMENTS, a1 = 2 * MG_PI * (i + 1) / ROUND_SEGMENTS;
      for (int side = -1; side <= 1; side += 2) {
        gl->Vertex3d(r * cos(a0), r * sin(a0), side * h);
        gl->Vertex3d(r * cos(a1), r * sin(a1), side * h);
      }
      if (!cyl) {
        gl->Vertex3d(r * cos(a0), 0, r * sin(a0));
        gl->Vertex3d(r * cos(a1), 0, r * sin(a1));
      }
      if (cyl && i % (ROUND_SEGMENTS / 4) == 0) {
        gl->Vertex3d(r * cos(a0), r * sin(a0), -h);
        gl->Vertex3d(r * cos(a0), r * sin(a0), h);
      }
    }
  }
  gl->End();
  gl->PopMatrix();
}

static void drawDisc(const mgGl *gl, double cx, double cy, double z, double r) {
  gl->Begin(GL_TRIANGLE_FAN);
  gl->Vertex3d(cx, cy, z);
  for (int i = 0; i <= ROUND_SEGMENTS; i++) {
    double a = 2 * MG_PI * i / ROUND_SEGMENTS;
    gl->Vertex3d(cx + r * cos(a), cy + r * sin(a), z);
  }
  gl->End();
}

static void drawCircle(const mgGl *gl, double cx, double cy, double z, double r) {
  gl->Begin(GL_LINE_LOOP);
  for (int i = 0; i < ROUND_SEGMENTS; i++) {
    double a = 2 * MG_PI * i / ROUND_SEGMENTS;
    gl->Vertex3d(cx + r * cos(a), cy + r * sin(a), z);
  }
  gl->End();
}

/* ground quad and grid over [x0, x1] x [y0, y1]; px_per_m decides the fine grid */
static void drawGround(const mgGl *gl, const double area[4], double px_per_m, double line_px) {
  color(gl, MG_COLOR_GROUND);
  gl->Begin(GL_QUADS);
  gl->Vertex3d(area[0], area[1], 0);
  gl->Vertex3d(area[2], area[1], 0);
  gl->Vertex3d(area[2], area[3], 0);
  gl->Vertex3d(area[0], area[3], 0);
  gl->End();
  gl->LineWidth((GLfloat)line_px);
  for (int pass = 0; pass < 2; pass++) {
    double step = pass == 0 ? GRID_FINE_SPACING_M : 1.0;
    if (pass == 0 && step * px_per_m < GRID_FINE_MIN_PX) continue;
    color(gl, pass == 0 ? MG_COLOR_GRID_FINE : MG_COLOR_GRID);
    /* integer multiples of step, counted so the lines never drift */
    long i0 = (long)ceil(area[0] / step), i1 = (long)floor(area[2] / step);
    long j0 = (long)ceil(area[1] / step), j1 = (long)floor(area[3] / step);
    gl->Begin(GL_LINES);
    for (long i = i0; i <= i1; i++) {
      gl->Vertex3d(i * step, area[1], Z_GRID_M);
      gl->Vertex3d(i * step, area[3], Z_GRID_M);
    }
    for (long j = j0; j <= j1; j++) {
      gl->Vertex3d(area[0], j * step, Z_GRID_M);
      gl->Vertex3d(area[2], j * step, Z_GRID_M);
    }
    gl->End();
  }
}

/* a flat triangle at (x, y, z) pointing along yaw */
static void drawArrow(const mgGl *gl, double x, double y, double z, double yaw, double length,
                      double width) {
  double c = cos(yaw), s = sin(yaw);
  double tip[2] = {x + c * length * 2 / 3, y + s * length * 2 / 3};
  double back[2] = {x - c * length / 3, y - s * length / 3};
  gl->Begin(GL_TRIANGLES);
  gl->Vertex3d(tip[0], tip[1], z);
  gl->Vertex3d(back[0] - s * width / 2, back[1] + c * width / 2, z);
  gl->Vertex3d(back[0] + s * width / 2, back[1] - c * width / 2, z);
  gl->End();
}

/* the robot's collision geometry at its drawn pose, with 1 px edges when asked */
static void drawRobot(const mgGl *gl, const mgWorld *world, const mgLog *log, int edges) {
  gl->PushMatrix();
  if (log) {
    /* R = Rz(yaw) Ry(pitch) Rx(roll), as SDF and the log define it */
    const double *p = log->result.final_pos, *rpy = log->result.final_rpy;
    gl->Translated(p[0], p[1], p[2]);
    gl->Rotated(rpy[2] * 180 / MG_PI, 0, 0, 1);
    gl->Rotated(rpy[1] * 180 / MG_PI, 0, 1, 0);
    gl->Rotated(rpy[0] * 180 / MG_PI, 1, 0, 0);
  } else {
    multPose(gl, &world->start);
  }
  color(gl, MG_COLOR_ROBOT);
  /* the shape obstacles meet: a model that layers its contacts (wheel
   * spheres for the ground, true-width rims for walls) names the obstacle
   * layer in its drive plugin; without it every geometry is drawn */
  unsigned obstacle_mask =
      (unsigned)mgDrive_param(&world->robot.drive, "obstacleBitmask", ALL_BITS_MASK);
  for (int l = 0; l < world->robot.nlinks; l++) {
    const mgLink *link = &world->robot.links[l];
    gl->PushMatrix();
    multPose(gl, &link->pose);
    for (int g = 0; g < link->ngeoms; g++)
      if (link->geoms[g].collide_bitmask & obstacle_mask) {
        drawGeom(gl, &link->geoms[g]);
        if (edges) drawGeomEdges(gl, &link->geoms[g]);
      }
    gl->PopMatrix();
  }
  gl->PopMatrix();
}

/* the spread picture's samples; n = 0 for every other picture */
typedef struct mgSpreadSamples {
  const mgLog *logs;
  const int *reached;
  int n;
} mgSpreadSamples;

static void drawSpreadPaths(const mgGl *gl, const mgSpreadSamples *sp, double scale_px) {
  double alpha = SPREAD_ALPHA_SUM / sp->n;
  if (alpha < SPREAD_ALPHA_MIN) alpha = SPREAD_ALPHA_MIN;
  if (alpha > SPREAD_ALPHA_MAX) alpha = SPREAD_ALPHA_MAX;
  gl->Enable(GL_BLEND);
  gl->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl->Color4ub(MG_COLOR_SPREAD >> 16, MG_COLOR_SPREAD >> 8 & 0xff, MG_COLOR_SPREAD & 0xff,
               (GLubyte)lround(alpha * 255));
  gl->LineWidth((GLfloat)(SPREAD_LINE_PX * scale_px));
  for (int k = 0; k < sp->n; k++) {
    const mgLog *l = &sp->logs[k];
    gl->Begin(GL_LINE_STRIP);
    for (int i = 0; i < l->nrecords; i++)
      gl->Vertex3d(l->records[i].pos[0], l->records[i].pos[1], Z_SPREAD_M);
    gl->Vertex3d(l->result.final_pos[0], l->result.final_pos[1], Z_SPREAD_M);
    gl->End();
  }
  gl->Disable(GL_BLEND);
}

/* each sample's first contact and end point, over everything (depth test off) */
static void drawSpreadDots(const mgGl *gl, const mgSpreadSamples *sp, double scale_px) {
  gl->PointSize((GLfloat)(SPREAD_DOT_PX * scale_px));
  gl->Begin(GL_POINTS);
  for (int k = 0; k < sp->n; k++) {
    const mgSimResult *r = &sp->logs[k].result;
    color(gl, sp->reached[k] ? MG_COLOR_SPREAD_HIT : MG_COLOR_SPREAD_MISS);
    gl->Vertex3d(r->final_pos[0], r->final_pos[1], Z_CONTACT_M);
  }
  color(gl, MG_COLOR_CONTACT);
  for (int k = 0; k < sp->n; k++) {
    const mgSimResult *r = &sp->logs[k].result;
    if (r->collided) gl->Vertex3d(r->contact_pos[0], r->contact_pos[1], Z_CONTACT_M);
  }
  gl->End();
}

/* g at least min_m across in the ground plane; a box's local z is its
 * height only when it stands upright, so only an upright box's x and y are
 * widened (a tilted one, or a round shape, is drawn as it is) */
static void widenForMap(mgGeom *g, double min_m) {
  const double upright = 1 - 1e-9; /* |R_zz| of an upright box */
  if (g->type == MG_SHAPE_BOX && fabs(g->pose.rot[8]) >= upright)
    for (int k = 0; k < 2; k++)
      if (g->size[k] < min_m) g->size[k] = min_m;
  if (g->type == MG_SHAPE_CYLINDER && fabs(g->pose.rot[8]) >= upright && 2 * g->radius < min_m)
    g->radius = min_m / 2;
}

static void drawScene(const mgGl *gl, const mgWorld *world, const mgLog *log, const mgCamera *cam,
                      const mgSpreadSamples *sp) {
  int top = cam->view == MG_VIEW_TOP;
  /* pixels per metre at the ground (top view), to size lines and markers */
  double px_per_m = top ? cam->proj[0] * cam->width_px / 2 : 0;
  double scale_px = cam->width_px / 1024.0; /* perspective: lines grow with the picture */
  if (scale_px < 1) scale_px = 1;
  if (world->has_ground) {
    double area[4];
    if (top) {
      /* exactly the visible rectangle: invert the ortho matrix */
      double sx = cam->proj[0], sy = cam->proj[5], tx = cam->proj[12], ty = cam->proj[13];
      area[0] = (-1 - tx) / sx;
      area[2] = (1 - tx) / sx;
      area[1] = (-1 - ty) / sy;
      area[3] = (1 - ty) / sy;
    } else {
      /* a generous floor around the extent, to the horizon of the far plane */
      double w = cam->extent[2] - cam->extent[0], h = cam->extent[3] - cam->extent[1];
      double pad = 1.5 * (w > h ? w : h) + 1;
      area[0] = cam->extent[0] - pad;
      area[1] = cam->extent[1] - pad;
      area[2] = cam->extent[2] + pad;
      area[3] = cam->extent[3] + pad;
    }
    drawGround(gl, area, px_per_m, top ? 1 : scale_px); /* perspective: no 10 cm lines */
  }

  color(gl, MG_COLOR_GOAL);
  drawDisc(gl, world->goal[0], world->goal[1], Z_GOAL_M, world->goal_tolerance_m);
  color(gl, MG_COLOR_GOAL_EDGE);
  gl->LineWidth((GLfloat)(2 * scale_px));
  drawCircle(gl, world->goal[0], world->goal[1], Z_GOAL_EDGE_M, world->goal_tolerance_m);

  color(gl, MG_COLOR_START);
  double start_yaw = atan2(world->start.rot[3], world->start.rot[0]);
  /* in a map of a big world the markers keep a visible size in pixels */
  double min_marker_m = top ? MARKER_MIN_PX / px_per_m : 0;
  double start_len = START_MARKER_LENGTH_M > min_marker_m ? START_MARKER_LENGTH_M : min_marker_m;
  drawArrow(gl, world->start.pos[0], world->start.pos[1], Z_START_M, start_yaw, start_len,
            start_len * START_MARKER_WIDTH_M / START_MARKER_LENGTH_M);

  if (sp->n > 0) drawSpreadPaths(gl, sp, scale_px);
  if (log) {
    color(gl, MG_COLOR_PATH);
    gl->LineWidth((GLfloat)(3 * scale_px));
    gl->Begin(GL_LINE_STRIP);
    for (int i = 0; i < log->nrecords; i++)
      gl->Vertex3d(log->records[i].pos[0], log->records[i].pos[1], Z_PATH_M);
    gl->Vertex3d(log->result.final_pos[0], log->result.final_pos[1], Z_PATH_M);
    gl->End();
  }

  if (!top) {
    gl->Enable(GL_LIGHTING);
    gl->Enable(GL_NORMALIZE); /* poses are rotations, but be safe with scaled normals */
  }
  color(gl, MG_COLOR_WALL);
  gl->LineWidth(1);
  /* top view: a wall thinner than WALL_MIN_PX is drawn that wide about its
   * centre line, so that it stands out from the 1 px grid lines it may lie
   * on (a grid maze's 1 m cell walls); thicker ones are exactly to scale */
  double wall_min_m = top ? WALL_MIN_PX / px_per_m : 0;
  for (int i = 0; i < world->nobstacles; i++)
    if (world->obstacles[i].type != MG_SHAPE_PLANE) {
      mgGeom g = world->obstacles[i];
      if (top) widenForMap(&g, wall_min_m);
      drawGeom(gl, &g);
      if (top) drawGeomEdges(gl, &g);
    }
  drawRobot(gl, world, log, top);
  gl->Disable(GL_LIGHTING);

  /* contacts are robot positions, so the robot would hide them: on top */
  if (log) {
    gl->Disable(GL_DEPTH_TEST);
    if (sp->n > 0) drawSpreadDots(gl, sp, scale_px);
    color(gl, MG_COLOR_CONTACT);
    gl->PointSize((GLfloat)(CONTACT_DOT_PX * scale_px));
    gl->Begin(GL_POINTS);
    for (int i = 0; i < log->ncontacts; i++)
      gl->Vertex3d(log->contacts[i][1], log->contacts[i][2], Z_CONTACT_M);
    if (log->result.collided)
      gl->Vertex3d(log->result.contact_pos[0], log->result.contact_pos[1], Z_CONTACT_M);
    gl->End();
    gl->Enable(GL_DEPTH_TEST);
  }

  /* top view: a heading arrow on top of the robot (it would float in perspective) */
  if (!top) return;
  gl->Disable(GL_DEPTH_TEST);
  double pos[3], yaw;
  mgRender_robotPose(world, log, pos, &yaw);
  /* it starts just ahead of the robot (HEADING_GAP of its bounding radius)
   * so the robot's own shape stays visible */
  double r = world->robot.bounding_radius_m;
  double len = r < HEADING_MIN_LENGTH_M ? HEADING_MIN_LENGTH_M : r;
  if (len < min_marker_m) len = min_marker_m;
  double centre = HEADING_GAP * r + len / 3; /* drawArrow's back is len/3 behind */
  color(gl, MG_COLOR_HEADING);
  drawArrow(gl, pos[0] + centre * cos(yaw), pos[1] + centre * sin(yaw), pos[2] + 2 * r, yaw, len,
            len / 2);
  gl->Enable(GL_DEPTH_TEST);
}

static void setUpGl(const mgGl *gl, const mgCamera *cam) {
  gl->Viewport(0, 0, cam->width_px, cam->height_px);
  gl->ClearColor(1, 1, 1, 1); /* MG_COLOR_BACKGROUND */
  gl->ClearDepth(1);
  gl->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl->Enable(GL_DEPTH_TEST);
  gl->DepthFunc(GL_LEQUAL);
  /* exact flat colours: nothing may blend, smooth or dither them */
  gl->Disable(GL_DITHER);
  gl->Disable(GL_BLEND);
  gl->Disable(GL_LINE_SMOOTH);
  gl->Disable(GL_POINT_SMOOTH);
  gl->Disable(GL_POLYGON_SMOOTH);
  gl->Disable(GL_CULL_FACE);
  gl->ShadeModel(GL_FLAT);
  gl->MatrixMode(GL_PROJECTION);
  gl->LoadMatrixd(cam->proj);
  gl->MatrixMode(GL_MODELVIEW);
  gl->LoadMatrixd(cam->modelview);
  if (cam->view == MG_VIEW_PERSPECTIVE) {
    gl->ShadeModel(GL_SMOOTH);
    /* a directional light from above and behind the camera's left; set while
     * the modelview holds the view, so the direction is in world frame */
    GLfloat dir[4] = {-0.4f, -0.3f, 1.0f, 0.0f};
    GLfloat ambient[4] = {0.45f, 0.45f, 0.45f, 1}, diffuse[4] = {0.65f, 0.65f, 0.65f, 1};
    gl->Lightfv(GL_LIGHT0, GL_POSITION, dir);
    gl->Lightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    gl->Lightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    gl->Enable(GL_LIGHT0);
    gl->ColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    gl->Enable(GL_COLOR_MATERIAL);
  }
}

/* mgRender_image's drawing, with OSMesa loaded */
static int renderWith(const mgGl *gl, const mgWorld *world, const mgLog *log,
                      const mgSpreadSamples *sp, const mgRenderDef *def, mgImage *img,
                      mgError *err) {
  mgCamera cam;
  mgRender_camera(world, log, def, &cam);
  if (sp->n > 0) mgRender_cameraSpread(world, log, sp->logs, sp->n, def, &cam);

  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                         OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  OSMesaContext ctx = gl->OSMesaCreateContextAttribs(attribs, NULL);
  if (!ctx) return mgError_set(err, MG_EXIT_RUNTIME, "cannot create an OSMesa rendering context");
  size_t w = (size_t)def->width_px, h = (size_t)def->height_px;
  unsigned char *rgba = malloc(w * h * 4);
  unsigned char *rgb = malloc(w * h * 3);
  if (!rgba || !rgb) {
    free(rgba);
    free(rgb);
    gl->OSMesaDestroyContext(ctx);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for a %zux%zu image", w, h);
  }
  if (!gl->OSMesaMakeCurrent(ctx, rgba, GL_UNSIGNED_BYTE, def->width_px, def->height_px)) {
    free(rgba);
    free(rgb);
    gl->OSMesaDestroyContext(ctx);
    return mgError_set(err, MG_EXIT_RUNTIME, "cannot bind a %zux%zu OSMesa buffer", w, h);
  }
  setUpGl(gl, &cam);
  drawScene(gl, world, log, &cam, sp);
  gl->Finish();
  GLenum gl_err = gl->GetError();
  gl->OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
  gl->OSMesaDestroyContext(ctx);
  if (gl_err != GL_NO_ERROR) {
    free(rgba);
    free(rgb);
    return mgError_set(err, MG_EXIT_RUNTIME, "OpenGL error 0x%x while rendering", (unsigned)gl_err);
  }
  /* OSMesa's row 0 is the bottom one */
  for (size_t row = 0; row < h; row++) {
    const unsigned char *src = rgba + (h - 1 - row) * w * 4;
    unsigned char *dst = rgb + row * w * 3;
    for (size_t x = 0; x < w; x++) memcpy(dst + x * 3, src + x * 4, 3);
  }
  free(rgba);
  img->width_px = def->width_px;
  img->height_px = def->height_px;
  img->rgb = rgb;
  return 0;
}

static int renderImage(const mgWorld *world, const mgLog *log, const mgSpreadSamples *sp,
                       const mgRenderDef *def, mgImage *img, mgError *err) {
  memset(img, 0, sizeof *img);
  if (def->width_px < MG_RENDER_SIZE_MIN || def->width_px > MG_RENDER_SIZE_MAX ||
      def->height_px < MG_RENDER_SIZE_MIN || def->height_px > MG_RENDER_SIZE_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "image size %dx%d is outside %d..%d", def->width_px,
                       def->height_px, MG_RENDER_SIZE_MIN, MG_RENDER_SIZE_MAX);
  mgGl gl;
  if (loadGl(&gl, err) != 0) return -1;
  int rc = renderWith(&gl, world, log, sp, def, img, err);
  unloadGl(&gl);
  return rc;
}

int mgRender_image(const mgWorld *world, const mgLog *log, const mgRenderDef *def, mgImage *img,
                   mgError *err) {
  mgSpreadSamples none = {NULL, NULL, 0};
  return renderImage(world, log, &none, def, img, err);
}

int mgRender_spreadImage(const mgWorld *world, const mgLog *nominal, const mgLog *samples,
                         const int *reached, int n, const mgRenderDef *def, mgImage *img,
                         mgError *err) {
  mgSpreadSamples sp = {samples, reached, n > 0 ? n : 0};
  if (renderImage(world, nominal, &sp, def, img, err) != 0) return -1;
  if (sp.n > 0) mgRender_spreadLegend(img);
  return 0;
}

int mgRender_spreadPng(const mgWorld *world, const mgLog *nominal, const mgLog *samples,
                       const int *reached, int n, const mgRenderDef *def, const char *path,
                       mgError *err) {
  mgRenderDef fallback = mgRender_defaultDef();
  mgImage img;
  if (mgRender_spreadImage(world, nominal, samples, reached, n, def ? def : &fallback, &img,
                           err) != 0)
    return -1;
  int rc = mgPng_write(path, &img, err);
  mgImage_free(&img);
  return rc;
}

int mgRender_png(const mgWorld *world, const mgLog *log, const mgRenderDef *def, const char *path,
                 mgError *err) {
  mgImage img;
  if (mgRender_image(world, log, def, &img, err) != 0) return -1;
  int rc = mgPng_write(path, &img, err);
  mgImage_free(&img);
  return rc;
}

int mgRender_pngFromLog(const mgWorld *world, const char *log_path, const mgRenderDef *def,
                        const char *png_path, mgError *err) {
  mgRenderDef fallback = mgRender_defaultDef();
  if (!def) def = &fallback;
  if (!log_path) return mgRender_png(world, NULL, def, png_path, err);
  mgLog log;
  memset(&log, 0, sizeof log);
  int rc = -1;
  if (mgStatelog_read(log_path, &log, err) == 0 &&
      mgRender_checkLog(world, &log, log_path, err) == 0)
    rc = mgRender_png(world, &log, def, png_path, err);
  mgLog_free(&log);
  return rc;
}
