/* libccd clearance: shapes whose gap or depth is known by hand, and the
 * Tuk-Tuk in maze2 at poses whose nearest wall is known. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/clearance.h"

static mgGeom box(double x, double y, double z) {
  mgGeom g;
  memset(&g, 0, sizeof g);
  g.type = MG_SHAPE_BOX;
  g.size[0] = x, g.size[1] = y, g.size[2] = z;
  g.collide_bitmask = 0xffff;
  return g;
}

static mgGeom cylinder(double r, double len) {
  mgGeom g = box(0, 0, 0);
  g.type = MG_SHAPE_CYLINDER;
  g.radius = r;
  g.length = len;
  return g;
}

static mgGeom sphere(double r) {
  mgGeom g = box(0, 0, 0);
  g.type = MG_SHAPE_SPHERE;
  g.radius = r;
  return g;
}

static mgPose at(double x, double y, double z, double roll, double pitch, double yaw) {
  double v[6] = {x, y, z, roll, pitch, yaw};
  return mgPose_fromXyzRpy(v);
}

static double pair(const mgGeom *a, mgPose pa, const mgGeom *b, mgPose pb) {
  double d;
  mgError err = {0};
  ENSURE(mgClearance_pair(a, &pa, b, &pb, 1.0, &d, &err) == 0);
  return d;
}

int main(void) {
  const double half_pi = 1.5707963267948966;
  mgGeom b10 = box(0.1, 0.1, 0.1), wall = box(0.01, 1.0, 0.2);

  /* two 10 cm boxes 1 cm apart, and the same seen rotated by 90 deg in yaw */
  ENSURE_NEAR(pair(&b10, at(0, 0, 0, 0, 0, 0), &b10, at(0.11, 0, 0, 0, 0, 0)), 0.01, 1e-6);
  ENSURE_NEAR(pair(&b10, at(0, 0, 0, 0, 0, half_pi), &b10, at(0, 0.11, 0, 0, 0, 0)), 0.01, 1e-6);
  /* overlapping by 2 cm */
  ENSURE_NEAR(pair(&b10, at(0, 0, 0, 0, 0, 0), &b10, at(0.08, 0, 0, 0, 0, 0)), -0.02, 1e-5);
  /* a 45 deg box: its corner reaches 0.05 * sqrt(2) along x */
  ENSURE_NEAR(pair(&b10, at(0, 0, 0, 0, 0, half_pi / 2), &wall, at(0.1, 0, 0, 0, 0, 0)),
              0.1 - 0.005 - 0.05 * 1.4142135623730951, 1e-6);

  /* a sphere touching a box face, 3 mm clear of it, and 4 mm into it */
  mgGeom s5 = sphere(0.05);
  ENSURE_NEAR(pair(&s5, at(0, 0, 0, 0, 0, 0), &b10, at(0.1, 0, 0, 0, 0, 0)), 0.0, 1e-5);
  ENSURE_NEAR(pair(&s5, at(0, 0, 0, 0, 0, 0), &b10, at(0.103, 0, 0, 0, 0, 0)), 0.003, 1e-6);
  ENSURE_NEAR(pair(&s5, at(0, 0, 0, 0, 0, 0), &b10, at(0.096, 0, 0, 0, 0, 0)), -0.004, 1e-5);

  /* a wheel-like cylinder (axis along y) 5 mm into a wall, and 2 cm clear of it */
  mgGeom wheel = cylinder(0.058, 0.03);
  ENSURE_NEAR(pair(&wheel, at(0, 0, 0.058, half_pi, 0, 0), &wall, at(0.058, 0, 0.1, 0, 0, 0)),
              -0.005 - 0.0, 1e-5);
  ENSURE_NEAR(pair(&wheel, at(0, 0, 0.058, half_pi, 0, 0), &wall, at(0.083, 0, 0.1, 0, 0, 0)),
              0.02, 1e-6);
  /* the same cylinder end-on (flat face toward the wall, axis along x) */
  ENSURE_NEAR(pair(&wheel, at(0, 0, 0.058, 0, half_pi, 0), &wall, at(0.03, 0, 0.1, 0, 0, 0)),
              0.03 - 0.005 - 0.015, 1e-6);

  /* planes: exact, on either side */
  mgGeom ground;
  memset(&ground, 0, sizeof ground);
  ground.type = MG_SHAPE_PLANE;
  ground.normal[2] = 1;
  ENSURE_NEAR(pair(&s5, at(0, 0, 0.07, 0, 0, 0), &ground, at(0, 0, 0, 0, 0, 0)), 0.02, 1e-12);
  ENSURE_NEAR(pair(&ground, at(0, 0, 0, 0, 0, 0), &b10, at(0, 0, 0.03, 0, 0, 0)), -0.02, 1e-12);
  {
    double d;
    mgError err = {0};
    mgPose id = mgPose_identity();
    ENSURE(mgClearance_pair(&ground, &id, &ground, &id, 1.0, &d, &err) == -1);
    /* gaps beyond max_m are reported as max_m */
    mgPose far = at(5, 0, 0, 0, 0, 0);
    ENSURE(mgClearance_pair(&s5, &id, &b10, &far, 0.25, &d, &err) == 0);
    ENSURE(d == 0.25);
  }

  /* the robot in maze2 */
  mgWorld *w = loadBundledWorld("maze2.world");
  mgError err = {0};
  mgClearanceResult c;
  mgPose start = at(0, 0, 0, 0, 0, 0);
  ENSURE(mgClearance_robot(w, &start, 1.0, &c, &err) == 0);
  /* nearest: the tail skid (x = -0.085) to the west wall's face (x = -0.495) */
  ENSURE_NEAR(c.distance_m, 0.410, 1e-5);
  ENSURE(c.obstacle >= 0 && strcmp(w->obstacles[c.obstacle].model, "wall_west") == 0);
  ENSURE(strcmp(w->robot.links[c.link].geoms[c.geom].name, "tail_skid") == 0);
  /* wheel fronts (x + 0.058) 3 mm into inner wall 1's face at x = 0.495 */
  mgPose pushed = at(0.44, -0.2, 0, 0, 0, 0);
  ENSURE(mgClearance_robot(w, &pushed, 1.0, &c, &err) == 0);
  ENSURE_NEAR(c.distance_m, -0.003, 2e-5);
  ENSURE(strcmp(w->obstacles[c.obstacle].model, "inner_wall_1") == 0);
  ENSURE(strstr(w->robot.links[c.link].geoms[c.geom].name, "rim") != NULL);
  /* the ground-only wheel spheres are not obstacle geometry: the sphere would
   * reach 4 cm beyond the rim sideways, the rim stays 2 cm clear */
  mgPose beside = at(1.5, 0.745 - 0.0775 - 0.02, 0, 0, 0, 0);
  ENSURE(mgClearance_robot(w, &beside, 1.0, &c, &err) == 0);
  ENSURE_NEAR(c.distance_m, 0.02, 1e-5);
  mgWorld_free(w);
  puts("clearance ok");
  return 0;
}
