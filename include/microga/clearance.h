/* Clearance and penetration between the robot and obstacles, with libccd.
 *
 * ODE finds contacts while it steps; this module answers the geometric
 * question on its own, on the model's convex shapes (box, cylinder, sphere;
 * planes exactly): how far apart are two posed geoms, or how deep is one in
 * the other. Debian's ODE is built without its libccd extension, so this is
 * where GJK/EPA and MPR run: for penetration (GJK + EPA) and for a gap (the
 * smallest margin by which one shape must grow to touch the other, found by
 * bisection on MPR intersection tests). Signed distance: > 0 gap, < 0 depth. */
#ifndef MICROGA_CLEARANCE_H
#define MICROGA_CLEARANCE_H

#include "microga/common.h"
#include "microga/world.h"

/* signed distance (m) between geom a placed at a_world and geom b at
 * b_world (each geom's own pose field is ignored: pass the composed world
 * pose). Gaps beyond max_m are reported as max_m. A plane against a plane
 * is not a question (MG_EXIT_RUNTIME), nor is anything libccd cannot
 * allocate for. */
int mgClearance_pair(const mgGeom *a, const mgPose *a_world, const mgGeom *b,
                     const mgPose *b_world, double max_m, double *dist_m, mgError *err);

typedef struct mgClearanceResult {
  double distance_m; /* smallest signed distance (m), at most max_m */
  int link, geom;    /* the robot geom (robot.links[link].geoms[geom]); -1 if none */
  int obstacle;      /* index into world->obstacles; -1 if none */
} mgClearanceResult;

/* the smallest signed distance between the robot, its model frame at
 * model_pose (links at their model poses: the wheels' hinge spin does not
 * change their round shapes), and any obstacle, over the robot geoms that
 * can touch obstacles (the drive plugin's obstacleBitmask layer, as in the
 * simulation); the ground is not an obstacle */
int mgClearance_robot(const mgWorld *world, const mgPose *model_pose, double max_m,
                      mgClearanceResult *out, mgError *err);

#endif
