/* Robot / obstacle clearance with libccd (see include/microga/clearance.h).
 *
 * Each shape is a libccd support function in world coordinates:
 *
 *   support(d) = pos + R * s(R^T d)     s = the local shape's farthest point along d
 *     box      s = (sgn dx * hx, sgn dy * hy, sgn dz * hz)
 *     cylinder s = (r * dxy / |dxy|, sgn dz * length / 2)     (axis = local z)
 *     sphere   s = r * d / |d|
 *
 * plus an optional margin m that grows the shape by a sphere of radius m
 * (support + m d / |d|). Overlap: GJK + EPA gives the depth. A gap g: the
 * shapes touch once one grows by g, so g is found by bisecting m with MPR
 * intersection tests between 0 and the centre distance (which bounds the
 * gap of two convex shapes whose centres lie inside them). Planes never
 * reach libccd: a convex shape's signed distance to a plane is the support
 * point against the normal, measured along it. */
#include "microga/clearance.h"

#include <ccd/ccd.h>
#include <math.h>
#include <string.h>

/* bisection stops when the gap is known to this precision (m) */
#define MG_CLEARANCE_TOL_M 1e-7
#define MG_CLEARANCE_MAX_ITERS 1000
/* a layer covering every collide_bitmask bit (SDF masks are 16 bits) */
#define MG_CLEARANCE_MASK_ALL 65535.0

/* a posed convex shape as libccd sees it */
typedef struct mgConvex {
  const mgGeom *geom;
  mgPose pose;     /* world frame */
  double margin_m; /* grown by this radius */
} mgConvex;

static void localSupport(const mgGeom *g, const double d[3], double s[3]) {
  switch (g->type) {
    case MG_SHAPE_BOX:
      for (int i = 0; i < 3; i++) s[i] = (d[i] >= 0 ? 0.5 : -0.5) * g->size[i];
      break;
    case MG_SHAPE_CYLINDER: {
      double n = sqrt(d[0] * d[0] + d[1] * d[1]);
      s[0] = n > 0 ? g->radius * d[0] / n : 0;
      s[1] = n > 0 ? g->radius * d[1] / n : 0;
      s[2] = (d[2] >= 0 ? 0.5 : -0.5) * g->length;
      break;
    }
    case MG_SHAPE_SPHERE: {
      double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int i = 0; i < 3; i++) s[i] = n > 0 ? g->radius * d[i] / n : 0;
      break;
    }
    case MG_SHAPE_PLANE: /* never given to libccd */
      s[0] = s[1] = s[2] = 0;
      break;
  }
}

/* farthest world point of c along world direction d */
static void worldSupport(const mgConvex *c, const double d[3], double out[3]) {
  const double *R = c->pose.rot;
  double dl[3], s[3] = {0, 0, 0};
  for (int i = 0; i < 3; i++) dl[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
  localSupport(c->geom, dl, s);
  double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int i = 0; i < 3; i++) {
    out[i] = c->pose.pos[i] + R[3 * i] * s[0] + R[3 * i + 1] * s[1] + R[3 * i + 2] * s[2];
    if (n > 0) out[i] += c->margin_m * d[i] / n;
  }
}

static void ccdSupport(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *vec) {
  double d[3] = {ccdVec3X(dir), ccdVec3Y(dir), ccdVec3Z(dir)}, p[3];
  worldSupport(obj, d, p);
  ccdVec3Set(vec, p[0], p[1], p[2]);
}

static void ccdCenter(const void *obj, ccd_vec3_t *center) {
  const mgConvex *c = obj;
  ccdVec3Set(center, c->pose.pos[0], c->pose.pos[1], c->pose.pos[2]);
}

static void initCcd(ccd_t *ccd) {
  CCD_INIT(ccd);
  ccd->support1 = ccdSupport;
  ccd->support2 = ccdSupport;
  ccd->center1 = ccdCenter;
  ccd->center2 = ccdCenter;
  ccd->max_iterations = MG_CLEARANCE_MAX_ITERS;
  ccd->epa_tolerance = MG_CLEARANCE_TOL_M;
  ccd->mpr_tolerance = MG_CLEARANCE_TOL_M;
}

/* signed distance from convex c to a plane geom posed at plane_world */
static double planeDistance(const mgConvex *c, const mgGeom *plane, const mgPose *plane_world) {
  double n[3], down[3], p[3];
  const double *R = plane_world->rot;
  for (int i = 0; i < 3; i++)
    n[i] = R[3 * i] * plane->normal[0] + R[3 * i + 1] * plane->normal[1] + R[3 * i + 2] * plane->normal[2];
  double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int i = 0; i < 3; i++) {
    n[i] /= len;
    down[i] = -n[i];
  }
  worldSupport(c, down, p);
  return (p[0] - plane_world->pos[0]) * n[0] + (p[1] - plane_world->pos[1]) * n[1] +
         (p[2] - plane_world->pos[2]) * n[2];
}

/* overlap of a and b along unit u: how far b must move along u to clear a */
static double overlapAlong(const mgConvex *a, const mgConvex *b, const double u[3]) {
  double pa[3], pb[3], nu[3] = {-u[0], -u[1], -u[2]};
  worldSupport(a, u, pa);
  worldSupport(b, nu, pb);
  return (pa[0] - pb[0]) * u[0] + (pa[1] - pb[1]) * u[1] + (pa[2] - pb[2]) * u[2];
}

static void normalise(double v[3]) {
  double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; i++) v[i] /= n;
}

/* EPA builds a polytope inside the Minkowski difference, so on curved
 * shapes its depth falls short (a 4 mm sphere overlap reads 3.95 mm). The
 * depth is min over directions of the overlap along them: search the
 * directions around EPA's answer, halving the step, for that minimum. */
static double refineDepth(const mgConvex *a, const mgConvex *b, double u[3], double epa_depth) {
  const double start_step_rad = 0.05, end_step_rad = 1e-7;
  /* EPA's direction is unreliable for grazing contacts: also start from
   * both shapes' axes (box face normals, cylinder axes) and the centre line */
  double best = INFINITY, cand[14][3];
  int ncand = 0;
  if (u[0] * u[0] + u[1] * u[1] + u[2] * u[2] > 0) memcpy(cand[ncand++], u, sizeof cand[0]);
  for (int s = 0; s < 2; s++) {
    const double *R = (s ? b : a)->pose.rot;
    for (int k = 0; k < 3; k++)
      for (int sign = -1; sign <= 1; sign += 2)
        for (int i = 0; i < 3; i++) cand[ncand + (k * 2 + (sign > 0))][i] = sign * R[3 * i + k];
    ncand += 6;
  }
  double c[3], cn = 0;
  for (int i = 0; i < 3; i++) {
    c[i] = b->pose.pos[i] - a->pose.pos[i];
    cn += c[i] * c[i];
  }
  if (cn > 0) memcpy(cand[ncand++], c, sizeof c);
  for (int k = 0; k < ncand; k++) {
    normalise(cand[k]);
    double o = overlapAlong(a, b, cand[k]);
    if (o < best) {
      best = o;
      memcpy(u, cand[k], sizeof cand[k]);
    }
  }
  if (!isfinite(best)) return epa_depth;
  const int max_moves = 2000;
  int moves = 0;
  for (double step = start_step_rad; step > end_step_rad && moves < max_moves; moves++) {
    /* two unit vectors perpendicular to u */
    double e1[3] = {0, 0, 0}, e2[3];
    e1[fabs(u[0]) < 0.6 ? 0 : fabs(u[1]) < 0.6 ? 1 : 2] = 1;
    double k = e1[0] * u[0] + e1[1] * u[1] + e1[2] * u[2];
    for (int i = 0; i < 3; i++) e1[i] -= k * u[i];
    normalise(e1);
    e2[0] = u[1] * e1[2] - u[2] * e1[1];
    e2[1] = u[2] * e1[0] - u[0] * e1[2];
    e2[2] = u[0] * e1[1] - u[1] * e1[0];
    int moved = 0;
    for (int t = 0; t < 4 && !moved; t++) {
      const double *e = t < 2 ? e1 : e2;
      double sgn = t % 2 ? -step : step, v[3];
      for (int i = 0; i < 3; i++) v[i] = u[i] + sgn * e[i];
      normalise(v);
      double o = overlapAlong(a, b, v);
      if (o < best) {
        best = o;
        memcpy(u, v, sizeof v);
        moved = 1;
      }
    }
    if (!moved) step /= 2;
  }
  return best;
}

int mgClearance_pair(const mgGeom *a, const mgPose *a_world, const mgGeom *b,
                     const mgPose *b_world, double max_m, double *dist_m, mgError *err) {
  if (a->type == MG_SHAPE_PLANE && b->type == MG_SHAPE_PLANE)
    return mgError_set(err, MG_EXIT_RUNTIME, "clearance between two planes is not defined");
  if (a->type == MG_SHAPE_PLANE || b->type == MG_SHAPE_PLANE) {
    int a_plane = a->type == MG_SHAPE_PLANE;
    mgConvex c = {a_plane ? b : a, a_plane ? *b_world : *a_world, 0};
    double d = planeDistance(&c, a_plane ? a : b, a_plane ? a_world : b_world);
    *dist_m = d < max_m ? d : max_m;
    return 0;
  }
  mgConvex ca = {a, *a_world, 0}, cb = {b, *b_world, 0};
  ccd_t ccd;
  initCcd(&ccd);
  if (ccdMPRIntersect(&ca, &cb, &ccd)) {
    ccd_real_t depth;
    ccd_vec3_t dir, pos;
    int rc = ccdGJKPenetration(&ca, &cb, &ccd, &depth, &dir, &pos);
    if (rc == -2) return mgError_set(err, MG_EXIT_RUNTIME, "clearance: out of memory");
    /* MPR and GJK may disagree on a grazing touch: that is zero depth */
    if (rc != 0) {
      *dist_m = 0.0;
      return 0;
    }
    double u[3] = {ccdVec3X(&dir), ccdVec3Y(&dir), ccdVec3Z(&dir)};
    *dist_m = -refineDepth(&ca, &cb, u, (double)depth);
    return 0;
  }
  double hi = 0;
  for (int i = 0; i < 3; i++) hi += (ca.pose.pos[i] - cb.pose.pos[i]) * (ca.pose.pos[i] - cb.pose.pos[i]);
  hi = sqrt(hi);
  if (hi > max_m) {
    ca.margin_m = max_m;
    if (!ccdMPRIntersect(&ca, &cb, &ccd)) {
      *dist_m = max_m;
      return 0;
    }
    hi = max_m;
  }
  /* invariant: the shapes touch when a grows by hi, not when it grows by lo */
  double lo = 0;
  while (hi - lo > MG_CLEARANCE_TOL_M) {
    ca.margin_m = (lo + hi) / 2;
    if (ccdMPRIntersect(&ca, &cb, &ccd))
      hi = ca.margin_m;
    else
      lo = ca.margin_m;
  }
  *dist_m = (lo + hi) / 2;
  return 0;
}

/* radius of a sphere about the geom's origin that holds it (planes: unbounded) */
static double boundRadius(const mgGeom *g) {
  switch (g->type) {
    case MG_SHAPE_BOX:
      return 0.5 * sqrt(g->size[0] * g->size[0] + g->size[1] * g->size[1] + g->size[2] * g->size[2]);
    case MG_SHAPE_CYLINDER: return sqrt(g->radius * g->radius + 0.25 * g->length * g->length);
    case MG_SHAPE_SPHERE: return g->radius;
    case MG_SHAPE_PLANE: break;
  }
  return INFINITY;
}

/* a lower bound on the gap between a sphere (centre c, radius r) holding a
 * robot geom and obstacle o: exact point-to-box distance for boxes */
static double gapLowerBound(const double c[3], double r, const mgGeom *o) {
  double d[3], q2 = 0;
  for (int i = 0; i < 3; i++) d[i] = c[i] - o->pose.pos[i];
  if (o->type != MG_SHAPE_BOX) return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - r - boundRadius(o);
  for (int i = 0; i < 3; i++) {
    /* the centre in the box frame, clamped to the box */
    double l = o->pose.rot[i] * d[0] + o->pose.rot[3 + i] * d[1] + o->pose.rot[6 + i] * d[2];
    double h = 0.5 * o->size[i], out = fabs(l) > h ? fabs(l) - h : 0;
    q2 += out * out;
  }
  return sqrt(q2) - r;
}

static void poseMul(const mgPose *a, const mgPose *b, mgPose *out) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++)
      out->rot[3 * i + j] = a->rot[3 * i] * b->rot[j] + a->rot[3 * i + 1] * b->rot[3 + j] +
                            a->rot[3 * i + 2] * b->rot[6 + j];
    out->pos[i] = a->pos[i] + a->rot[3 * i] * b->pos[0] + a->rot[3 * i + 1] * b->pos[1] +
                  a->rot[3 * i + 2] * b->pos[2];
  }
}

int mgClearance_robot(const mgWorld *world, const mgPose *model_pose, double max_m,
                      mgClearanceResult *out, mgError *err) {
  const mgRobotModel *r = &world->robot;
  double layer = mgDrive_param(&r->drive, "obstacleBitmask", MG_CLEARANCE_MASK_ALL);
  unsigned mask = layer >= 1 && layer <= MG_CLEARANCE_MASK_ALL ? (unsigned)layer : MG_COLLIDE_BITMASK_ALL;
  out->distance_m = max_m;
  out->link = out->geom = out->obstacle = -1;
  for (int l = 0; l < r->nlinks; l++) {
    mgPose link_w;
    poseMul(model_pose, &r->links[l].pose, &link_w);
    for (int g = 0; g < r->links[l].ngeoms; g++) {
      const mgGeom *rg = &r->links[l].geoms[g];
      mgPose geom_w;
      poseMul(&link_w, &rg->pose, &geom_w);
      for (int o = 0; o < world->nobstacles; o++) {
        const mgGeom *og = &world->obstacles[o];
        double d;
        if (!(rg->collide_bitmask & og->collide_bitmask & mask)) continue;
        /* a lower bound on the gap that cannot beat the best so far: skip */
        if (gapLowerBound(geom_w.pos, boundRadius(rg), og) >= out->distance_m) continue;
        if (mgClearance_pair(rg, &geom_w, og, &og->pose, out->distance_m, &d, err) != 0) return -1;
        if (d < out->distance_m) {
          out->distance_m = d;
          out->link = l;
          out->geom = g;
          out->obstacle = o;
        }
      }
    }
  }
  return 0;
}
