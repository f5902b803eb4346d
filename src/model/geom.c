/* Rigid transforms (see include/microga/geom.h). Rotations are row-major
 * 3x3 matrices; SDF's pose angles are R = Rz(yaw) Ry(pitch) Rx(roll). */
#include "microga/geom.h"

#include <math.h>
#include <string.h>

mgPose mgPose_identity(void) {
  mgPose p = {{0, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
  return p;
}

mgPose mgPose_fromXyzRpy(const double v[6]) {
  double cr = cos(v[3]), sr = sin(v[3]), cp = cos(v[4]), sp = sin(v[4]);
  double cy = cos(v[5]), sy = sin(v[5]);
  /* R = Rz(yaw) Ry(pitch) Rx(roll), as SDF defines the pose angles */
  mgPose p = {{v[0], v[1], v[2]},
              {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
               sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
               -sp, cp * sr, cp * cr}};
  return p;
}

void mgPose_rpy(const mgPose *pose, double rpy[3]) {
  const double *r = pose->rot;
  double c = sqrt(r[0] * r[0] + r[3] * r[3]); /* |cos(pitch)| */
  rpy[1] = atan2(-r[6], c);
  /* gimbal lock: roll and yaw share one axis; put it all in yaw */
  if (c < 1e-12) {
    rpy[0] = 0.0;
    rpy[2] = atan2(-r[1], r[4]);
  } else {
    rpy[0] = atan2(r[7], r[8]);
    rpy[2] = atan2(r[3], r[0]);
  }
}

mgPose mgPose_compose(const mgPose *a, const mgPose *b) {
  mgPose out;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++)
      out.rot[3 * i + j] = a->rot[3 * i] * b->rot[j] + a->rot[3 * i + 1] * b->rot[3 + j] +
                           a->rot[3 * i + 2] * b->rot[6 + j];
    out.pos[i] = a->rot[3 * i] * b->pos[0] + a->rot[3 * i + 1] * b->pos[1] +
                 a->rot[3 * i + 2] * b->pos[2] + a->pos[i];
  }
  return out;
}

void mgPose_apply(const mgPose *pose, const double p[3], double out[3]) {
  double q[3];
  for (int i = 0; i < 3; i++)
    q[i] = pose->rot[3 * i] * p[0] + pose->rot[3 * i + 1] * p[1] + pose->rot[3 * i + 2] * p[2] +
           pose->pos[i];
  memcpy(out, q, sizeof q);
}

void mgPose_rotate(const mgPose *pose, const double v[3], double out[3]) {
  double q[3];
  for (int i = 0; i < 3; i++)
    q[i] = pose->rot[3 * i] * v[0] + pose->rot[3 * i + 1] * v[1] + pose->rot[3 * i + 2] * v[2];
  memcpy(out, q, sizeof q);
}

mgPose mgPose_inverse(const mgPose *a) {
  mgPose p;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) p.rot[3 * i + j] = a->rot[3 * j + i];
  mgPose_rotate(&p, a->pos, p.pos);
  for (int i = 0; i < 3; i++) p.pos[i] = -p.pos[i];
  return p;
}

int mgGeom_contains(const mgGeom *g, const double p[3]) {
  double d[3], l[3];
  for (int i = 0; i < 3; i++) d[i] = p[i] - g->pose.pos[i];
  for (int i = 0; i < 3; i++) /* R^T d: the point in the geom's frame */
    l[i] = g->pose.rot[i] * d[0] + g->pose.rot[3 + i] * d[1] + g->pose.rot[6 + i] * d[2];
  switch (g->type) {
    case MG_SHAPE_BOX:
      return fabs(l[0]) <= g->size[0] / 2 && fabs(l[1]) <= g->size[1] / 2 &&
             fabs(l[2]) <= g->size[2] / 2;
    case MG_SHAPE_CYLINDER: return hypot(l[0], l[1]) <= g->radius && fabs(l[2]) <= g->length / 2;
    case MG_SHAPE_SPHERE: return l[0] * l[0] + l[1] * l[1] + l[2] * l[2] <= g->radius * g->radius;
    case MG_SHAPE_PLANE: return g->normal[0] * l[0] + g->normal[1] * l[1] + g->normal[2] * l[2] <= 0;
  }
  return 0;
}
