/* World loader tests: pose math and SDF pose composition, each geometry,
 * physics and gravity, the robot model and its drive plugin, model:// and
 * world file resolution, and the numbers of every shipped world. Worlds
 * are inline XML; the test robot lives in tests/data/world/models. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensure.h"
#include "microga/hash.h"
#include "microga/world.h"

#define PI 3.14159265358979323846
#define TOL 1e-12

/* a world around body: the test robot, a goal at (2, 0) r 0.2 */
static mgWorld *loadBody(const char *body) {
  char xml[16384];
  snprintf(xml, sizeof xml,
           "<sdf version=\"1.6\">\n<world name=\"t\">\n%s"
           "<include><uri>model://testbot</uri></include>\n"
           "<model name=\"goal\"><static>true</static><pose>2 0 0 0 0 0</pose><link name=\"l\">"
           "<visual name=\"v\"><geometry><cylinder><radius>0.2</radius><length>0.001</length>"
           "</cylinder></geometry></visual></link></model>\n"
           "</world></sdf>\n",
           body);
  mgWorld *w = NULL;
  mgError err = {0};
  if (mgWorld_loadString(xml, strlen(xml), "test.world", &w, &err) != 0) {
    fprintf(stderr, "load failed: %s\n", err.msg);
    exit(1);
  }
  ENSURE(err.status == 0);
  return w;
}

static const mgGeom *findObstacle(const mgWorld *w, const char *model, const char *name) {
  for (int i = 0; i < w->nobstacles; i++)
    if (strcmp(w->obstacles[i].model, model) == 0 && strcmp(w->obstacles[i].name, name) == 0)
      return &w->obstacles[i];
  fprintf(stderr, "no obstacle %s/%s\n", model, name);
  exit(1);
}

/* independent reference rotations, multiplied by hand */
static void matmul(const double a[9], const double b[9], double out[9]) {
  double r[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  memcpy(out, r, sizeof r);
}
static void refRpy(double roll, double pitch, double yaw, double out[9]) {
  double rx[9] = {1, 0, 0, 0, cos(roll), -sin(roll), 0, sin(roll), cos(roll)};
  double ry[9] = {cos(pitch), 0, sin(pitch), 0, 1, 0, -sin(pitch), 0, cos(pitch)};
  double rz[9] = {cos(yaw), -sin(yaw), 0, sin(yaw), cos(yaw), 0, 0, 0, 1};
  matmul(rz, ry, out);
  matmul(out, rx, out);
}
static void ensureRot(const double got[9], const double want[9], double tol) {
  for (int i = 0; i < 9; i++) ENSURE_NEAR(got[i], want[i], tol);
}

static void testPoseMath(void) {
  mgPose id = mgPose_identity();
  double p[3] = {1, 2, 3}, q[3];
  mgPose_apply(&id, p, q);
  ENSURE(q[0] == 1 && q[1] == 2 && q[2] == 3);

  double v[6] = {0.1, -0.2, 0.3, 0.4, -0.5, 2.6};
  mgPose a = mgPose_fromXyzRpy(v);
  double want[9], rpy[3];
  refRpy(0.4, -0.5, 2.6, want);
  ensureRot(a.rot, want, TOL);
  mgPose_rpy(&a, rpy);
  ENSURE_NEAR(rpy[0], 0.4, 1e-12);
  ENSURE_NEAR(rpy[1], -0.5, 1e-12);
  ENSURE_NEAR(rpy[2], 2.6, 1e-12);

  /* a quarter turn about z, then a point one metre along local x */
  double yaw90[6] = {1, 0, 0, 0, 0, PI / 2};
  mgPose b = mgPose_fromXyzRpy(yaw90);
  double x1[3] = {1, 0, 0};
  mgPose_apply(&b, x1, q);
  ENSURE_NEAR(q[0], 1, TOL);
  ENSURE_NEAR(q[1], 1, TOL);
  ENSURE_NEAR(q[2], 0, TOL);
  mgPose c = mgPose_compose(&b, &b); /* two quarter turns */
  ENSURE_NEAR(c.pos[0], 1, TOL);
  ENSURE_NEAR(c.pos[1], 1, TOL);
  mgPose_rpy(&c, rpy);
  ENSURE_NEAR(fabs(rpy[2]), PI, 1e-12);

  /* gimbal lock keeps the rotation, with roll folded into yaw */
  double lock[6] = {0, 0, 0, 0.3, PI / 2, 0.5};
  mgPose d = mgPose_fromXyzRpy(lock);
  mgPose_rpy(&d, rpy);
  double back[6] = {0, 0, 0, rpy[0], rpy[1], rpy[2]};
  mgPose e = mgPose_fromXyzRpy(back);
  ensureRot(e.rot, d.rot, 1e-9);
}

static void testYawComposition(void) {
  /* model at (1, 2) turned 90 deg; link 1 m along the model's x; collision
   * 0.5 m along the link's y and 0.1 m up */
  mgWorld *w = loadBody(
      "<model name=\"m\"><static>true</static><pose>1 2 0 0 0 1.5707963267948966</pose>\n"
      "<link name=\"l\"><pose>1 0 0 0 0 0</pose>\n"
      "<collision name=\"c\"><pose>0 0.5 0.1 0 0 0</pose>"
      "<geometry><box><size>0.1 0.2 0.3</size></box></geometry></collision>\n"
      "</link></model>\n");
  ENSURE(w->nobstacles == 1);
  const mgGeom *g = findObstacle(w, "m", "c");
  ENSURE_NEAR(g->pose.pos[0], 0.5, TOL);
  ENSURE_NEAR(g->pose.pos[1], 3.0, TOL);
  ENSURE_NEAR(g->pose.pos[2], 0.1, TOL);
  double want[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1}, rpy[3];
  ensureRot(g->pose.rot, want, TOL);
  mgPose_rpy(&g->pose, rpy);
  ENSURE_NEAR(rpy[2], PI / 2, 1e-12);
  ENSURE(g->line == 5);
  ENSURE(g->collide_bitmask == 0xffff);
  mgWorld_free(w);
}

static void testRollPitchComposition(void) {
  /* roll 90 deg on the model, pitch 90 deg on the link: a collision 1 m
   * along the link's x ends up 1 m along world +y, 1 m up */
  mgWorld *w = loadBody(
      "<model name=\"m\"><static>true</static><pose>0 0 1 1.5707963267948966 0 0</pose>\n"
      "<link name=\"l\"><pose>0 0 0 0 1.5707963267948966 0</pose>\n"
      "<collision name=\"c\"><pose>1 0 0 0 0 0</pose>"
      "<geometry><sphere><radius>0.1</radius></sphere></geometry></collision>\n"
      "</link></model>\n"
      /* arbitrary angles at every level, against the reference matrices */
      "<model name=\"n\"><static>true</static><pose>0.5 -0.5 0.2 0.3 -0.4 1.1</pose>\n"
      "<link name=\"l\"><pose>0.1 0.2 0.3 0.2 0.5 -0.7</pose>\n"
      "<collision name=\"c\"><pose>0.4 -0.1 0.2 -0.6 0.1 0.25</pose>"
      "<geometry><sphere><radius>0.1</radius></sphere></geometry></collision>\n"
      "</link></model>\n");
  const mgGeom *g = findObstacle(w, "m", "c");
  ENSURE_NEAR(g->pose.pos[0], 0, TOL);
  ENSURE_NEAR(g->pose.pos[1], 1, TOL);
  ENSURE_NEAR(g->pose.pos[2], 1, TOL);
  double rx[9], ry[9], want[9];
  refRpy(PI / 2, 0, 0, rx);
  refRpy(0, PI / 2, 0, ry);
  matmul(rx, ry, want);
  ensureRot(g->pose.rot, want, TOL);

  const mgGeom *h = findObstacle(w, "n", "c");
  double rm[9], rl[9], rc[9], r[9];
  refRpy(0.3, -0.4, 1.1, rm);
  refRpy(0.2, 0.5, -0.7, rl);
  refRpy(-0.6, 0.1, 0.25, rc);
  /* p = Rm (Rl pc + pl) + pm */
  double pl[3] = {0.1, 0.2, 0.3}, pc[3] = {0.4, -0.1, 0.2}, pm[3] = {0.5, -0.5, 0.2};
  double t[3], pw[3];
  for (int i = 0; i < 3; i++) t[i] = rl[3 * i] * pc[0] + rl[3 * i + 1] * pc[1] + rl[3 * i + 2] * pc[2] + pl[i];
  for (int i = 0; i < 3; i++) pw[i] = rm[3 * i] * t[0] + rm[3 * i + 1] * t[1] + rm[3 * i + 2] * t[2] + pm[i];
  for (int i = 0; i < 3; i++) ENSURE_NEAR(h->pose.pos[i], pw[i], TOL);
  matmul(rm, rl, r);
  matmul(r, rc, r);
  ensureRot(h->pose.rot, r, TOL);
  mgWorld_free(w);
}

static void testGeometry(void) {
  mgWorld *w = loadBody(
      "<model name=\"floor\"><static>1</static><link name=\"l\">"
      "<collision name=\"p\"><geometry><plane><normal>0 0 2</normal><size>10 10</size></plane>"
      "</geometry></collision></link></model>\n"
      "<model name=\"shapes\"><static>true</static><link name=\"l\">\n"
      "<collision name=\"b\"><geometry><box><size>1 2 3</size></box></geometry></collision>\n"
      "<collision name=\"c\"><geometry><cylinder><radius>0.25</radius><length>0.5</length>"
      "</cylinder></geometry></collision>\n"
      "<collision name=\"s\"><geometry><sphere><radius>0.125</radius></sphere></geometry></collision>\n"
      "<collision name=\"wall\"><geometry><plane><normal>1 0 0</normal></plane></geometry></collision>\n"
      "<visual name=\"v\"><geometry><mesh><uri>x.dae</uri></mesh></geometry></visual>\n"
      "</link></model>\n");
  /* the first static plane is the ground; later ones are obstacles */
  ENSURE(w->has_ground);
  ENSURE(w->ground.type == MG_SHAPE_PLANE);
  ENSURE(strcmp(w->ground.model, "floor") == 0);
  ENSURE_NEAR(w->ground.normal[2], 1.0, TOL);
  ENSURE(w->nobstacles == 4);
  const mgGeom *b = findObstacle(w, "shapes", "b");
  ENSURE(b->type == MG_SHAPE_BOX && b->size[0] == 1 && b->size[1] == 2 && b->size[2] == 3);
  ENSURE(b->line == 5);
  const mgGeom *c = findObstacle(w, "shapes", "c");
  ENSURE(c->type == MG_SHAPE_CYLINDER && c->radius == 0.25 && c->length == 0.5);
  const mgGeom *s = findObstacle(w, "shapes", "s");
  ENSURE(s->type == MG_SHAPE_SPHERE && s->radius == 0.125);
  const mgGeom *p = findObstacle(w, "shapes", "wall");
  ENSURE(p->type == MG_SHAPE_PLANE && p->normal[0] == 1 && p->normal[1] == 0);
  mgWorld_free(w);

  /* model://ground_plane is built in: z = 0, normal +z, no files */
  w = loadBody("<include><uri>model://ground_plane</uri></include>\n");
  ENSURE(w->has_ground && w->nobstacles == 0);
  ENSURE(strcmp(w->ground.model, "ground_plane") == 0);
  ENSURE(w->ground.normal[2] == 1 && w->ground.pose.pos[2] == 0);
  mgWorld_free(w);
}

static void testPhysics(void) {
  mgWorld *w = loadBody("");
  ENSURE(w->physics.step_s == MG_DEFAULT_STEP_S);
  ENSURE(w->physics.solver == MG_DEFAULT_SOLVER);
  ENSURE(w->physics.iters == MG_DEFAULT_ITERS);
  ENSURE(w->physics.gravity[0] == 0 && w->physics.gravity[1] == 0 && w->physics.gravity[2] == -9.8);
  ENSURE(!w->has_ground);
  mgWorld_free(w);

  w = loadBody("<physics name=\"p\" default=\"true\" type=\"ode\"><max_step_size>0.001</max_step_size>"
               "<real_time_factor>1</real_time_factor><real_time_update_rate>1000</real_time_update_rate>"
               "<ode><solver><type>quick</type><iters>20</iters></solver></ode></physics>\n"
               "<gravity>0.5 0 -1.62</gravity>\n");
  ENSURE(w->physics.step_s == 0.001);
  ENSURE(w->physics.solver == MG_SOLVER_QUICK);
  ENSURE(w->physics.iters == 20);
  ENSURE(w->physics.gravity[0] == 0.5 && w->physics.gravity[2] == -1.62);
  mgWorld_free(w);

  w = loadBody("<physics type=\"ode\"><ode><solver><type>world</type></solver></ode></physics>\n");
  ENSURE(w->physics.solver == MG_SOLVER_WORLD && w->physics.step_s == MG_DEFAULT_STEP_S);
  mgWorld_free(w);
}

static mgWorld *loadXml(const char *xml, mgError *err) {
  mgWorld *w = NULL;
  memset(err, 0, sizeof *err);
  if (mgWorld_loadString(xml, strlen(xml), "test.world", &w, err) != 0) {
    ENSURE(w == NULL);
    return NULL;
  }
  return w;
}

#define GOAL_XML                                                                           \
  "<model name=\"goal\"><static>true</static><pose>2 0 0 0 0 0</pose><link name=\"l\">"   \
  "<visual name=\"v\"><geometry><cylinder><radius>0.2</radius><length>0.001</length>"     \
  "</cylinder></geometry></visual></link></model>\n"

static void testRobot(void) {
  mgError err;
  mgWorld *w = loadXml("<sdf version=\"1.6\"><world name=\"r\">\n"
                       "<include><uri>model://testbot</uri><name>bot1</name>"
                       "<pose>0.5 -0.25 0 0 0 0.3</pose></include>\n"
                       "<include><uri>model://testcrate</uri><name>crate2</name>"
                       "<pose>1 1 0 0 0 1.5707963267948966</pose></include>\n"
                       GOAL_XML "</world></sdf>\n",
                       &err);
  if (!w) fprintf(stderr, "%s\n", err.msg);
  ENSURE(w);
  const mgRobotModel *r = &w->robot;
  ENSURE(strcmp(r->name, "bot1") == 0);
  /* model.config lists 1.5 and 1.6 files: the 1.6 one wins */
  ENSURE(strstr(r->path, "testbot/robot.sdf") != NULL);
  ENSURE(r->nlinks == 3 && r->njoints == 2);
  ENSURE(strcmp(r->links[0].name, "chassis") == 0);
  ENSURE_NEAR(r->links[0].pose.pos[2], 0.05, TOL);
  ENSURE(r->links[0].mass_kg == 0.3);
  ENSURE_NEAR(r->links[0].inertial_pose.pos[0], -0.01, TOL);
  ENSURE(r->links[0].inertia[0] == 0.001 && r->links[0].inertia[3] == 0.002 &&
         r->links[0].inertia[5] == 0.0025);
  /* SDF defaults for a link without <inertial> */
  ENSURE(r->links[1].mass_kg == 1.0 && r->links[1].inertia[0] == 1.0 && r->links[1].inertia[1] == 0);
  ENSURE(r->links[1].ngeoms == 1 && r->links[1].geoms[0].type == MG_SHAPE_CYLINDER);
  ENSURE(r->links[1].geoms[0].collide_bitmask == 2);      /* written 0x02 */
  ENSURE(r->links[2].geoms[0].collide_bitmask == 0xffff); /* default */
  ENSURE(strcmp(r->links[1].geoms[0].model, "bot1") == 0);
  /* the wheel cylinder stands upright: its local z is the link's -y */
  ENSURE_NEAR(r->links[1].geoms[0].pose.rot[5], -1.0, TOL);
  ENSURE(strcmp(r->joints[0].parent, "chassis") == 0 && strcmp(r->joints[0].child, "wheel_l") == 0);
  ENSURE_NEAR(r->joints[0].axis[1], 1.0, TOL); /* written 0 2 0, normalised */
  /* use_parent_model_frame: model +y seen from a joint frame turned 90 deg */
  ENSURE_NEAR(r->joints[1].axis[0], 1.0, TOL);
  ENSURE_NEAR(r->joints[1].axis[1], 0.0, TOL);
  ENSURE(strcmp(r->drive.left_joint, "hinge_l") == 0 && strcmp(r->drive.right_joint, "hinge_r") == 0);
  ENSURE(r->drive.nparams == 3); /* strings (topics, true/false) are not parameters */
  ENSURE(mgDrive_param(&r->drive, "wheelSeparation", -1) == 0.16);
  ENSURE(mgDrive_param(&r->drive, "wheelDiameter", -1) == 0.1);
  ENSURE(mgDrive_param(&r->drive, "customGain", -1) == 0.25);
  ENSURE(mgDrive_param(&r->drive, "legacyMode", -1) == -1);
  ENSURE(mgDrive_param(&r->drive, "wheelTorque", 7.5) == 7.5);
  ENSURE_NEAR(r->bounding_radius_m, hypot(0.1, 0.05), 1e-9);
  /* the include pose is the start pose */
  ENSURE(w->start_xyzrpy[0] == 0.5 && w->start_xyzrpy[1] == -0.25 && w->start_xyzrpy[5] == 0.3);
  ENSURE_NEAR(w->start.pos[0], 0.5, TOL);
  ENSURE_NEAR(w->start.rot[3], sin(0.3), TOL);
  /* robot links are not obstacles; the crate is, its own pose replaced by
   * the include's, its link and collision offsets composed */
  ENSURE(w->nobstacles == 1);
  const mgGeom *crate = findObstacle(w, "crate2", "box");
  ENSURE_NEAR(crate->pose.pos[0], 1.0, TOL);
  ENSURE_NEAR(crate->pose.pos[1], 1.1, TOL);
  ENSURE_NEAR(crate->pose.pos[2], 0.2, TOL);
  ENSURE(crate->size[0] == 0.4);
  ENSURE_NEAR(w->goal[0], 2.0, TOL);
  ENSURE(w->goal_tolerance_m == 0.2);
  mgWorld_free(w);

  /* an inline robot: any non-static model with a drive plugin */
  w = loadXml("<sdf version=\"1.6\"><world name=\"r\">\n"
              "<model name=\"inline\"><pose>1 2 0 0 0 0</pose>"
              "<link name=\"a\"><collision name=\"c\"><geometry><sphere><radius>0.05</radius>"
              "</sphere></geometry></collision></link>"
              "<link name=\"b\"><pose>0 0.1 0 0 0 0</pose></link>"
              "<link name=\"c\"><pose>0 -0.1 0 0 0 0</pose></link>"
              "<joint name=\"j1\" type=\"revolute\"><parent>a</parent><child>b</child></joint>"
              "<joint name=\"j2\" type=\"revolute\"><parent>a</parent><child>c</child></joint>"
              "<plugin name=\"d\" filename=\"libgazebo_ros_diff_drive.so\"><leftJoint>j1</leftJoint>"
              "<rightJoint>j2</rightJoint></plugin></model>\n" GOAL_XML "</world></sdf>\n",
              &err);
  if (!w) fprintf(stderr, "%s\n", err.msg);
  ENSURE(w && strcmp(w->robot.name, "inline") == 0 && w->start.pos[1] == 2);
  ENSURE(w->robot.joints[0].axis[2] == 1.0); /* SDF's default axis */
  ENSURE_NEAR(w->robot.bounding_radius_m, 0.05, 1e-12);
  mgWorld_free(w);
}

static void testModelPaths(const char *models) {
  const char *xml = "<sdf version=\"1.6\"><world name=\"p\">\n"
                    "<include><uri>model://testbot</uri></include>\n" GOAL_XML "</world></sdf>\n";
  mgError err;
  char list[8192];
  /* GAZEBO_MODEL_PATH is searched after MICROGA_MODEL_PATH, empty entries skipped */
  unsetenv("MICROGA_MODEL_PATH");
  snprintf(list, sizeof list, "/nonexistent-microga-dir::%s", models);
  setenv("GAZEBO_MODEL_PATH", list, 1);
  mgWorld *w = loadXml(xml, &err);
  ENSURE(w && strstr(w->robot.path, "testbot/robot.sdf"));
  mgWorld_free(w);
  /* not found anywhere: the message names the URI, the line and the places */
  setenv("GAZEBO_MODEL_PATH", "/nonexistent-microga-dir", 1);
  w = loadXml(xml, &err);
  ENSURE(!w && err.status == MG_EXIT_INPUT);
  ENSURE(strncmp(err.msg, "test.world:2: cannot find model://testbot", 41) == 0);
  ENSURE(strstr(err.msg, "/nonexistent-microga-dir") != NULL);
  /* the bundled worlds/models/ is the last place: the shipped robot is there */
  unsetenv("GAZEBO_MODEL_PATH");
  w = loadXml("<sdf version=\"1.6\"><world name=\"p\">\n"
              "<include><uri>model://tuktuk</uri></include>\n" GOAL_XML "</world></sdf>\n", &err);
  if (!w) fprintf(stderr, "%s\n", err.msg);
  ENSURE(w && strcmp(w->robot.name, "tuktuk") == 0);
  ENSURE(strstr(w->robot.path, "worlds/models/tuktuk/model.sdf") != NULL);
  mgWorld_free(w);
  {
    /* a build-tree binary has no <bin>/../share/microga/worlds: the source's */
    char bundled[4096];
    ENSURE(mgWorld_bundledDir(bundled, sizeof bundled) == 0);
    char maze[4200];
    snprintf(maze, sizeof maze, "%s/maze2.world", bundled);
    ENSURE(access(maze, F_OK) == 0);
    char tiny[4];
    ENSURE(mgWorld_bundledDir(tiny, sizeof tiny) == -1);
  }
  setenv("MICROGA_MODEL_PATH", models, 1);

  /* file:// URIs are model directories relative to the world file's own */
  char name[4200];
  snprintf(name, sizeof name, "%s/inline.world", models);
  const char *rel = "<sdf version=\"1.6\"><world name=\"f\">\n"
                    "<include><uri>file://testcrate</uri><pose>0 0 1 0 0 0</pose></include>\n"
                    "<include><uri>model://testbot</uri></include>\n" GOAL_XML "</world></sdf>\n";
  w = NULL;
  memset(&err, 0, sizeof err);
  ENSURE(mgWorld_loadString(rel, strlen(rel), name, &w, &err) == 0);
  ENSURE(w->nobstacles == 1 && strcmp(w->obstacles[0].model, "testcrate") == 0);
  ENSURE_NEAR(w->obstacles[0].pose.pos[2], 1.2, TOL);
  ENSURE(w->nfiles == 0); /* from memory: no file list */
  mgWorld_free(w);
}

static void testResolve(const char *data) {
  char path[4096], list[4200];
  mgError err = {0};
  snprintf(list, sizeof list, "/nonexistent-microga-dir:%s", data);
  setenv("MICROGA_WORLD_PATH", list, 1);
  ENSURE(mgWorld_resolve("tiny.world", path, sizeof path, &err) == 0);
  ENSURE(strcmp(path + strlen(path) - strlen("/world/tiny.world"), "/world/tiny.world") == 0);
  mgWorld *w = NULL;
  ENSURE(mgWorld_load(path, &w, &err) == 0);
  ENSURE(strcmp(w->name, "tiny") == 0 && w->nobstacles == 1 && w->goal_tolerance_m == 0.1);
  ENSURE(strcmp(w->path, path) == 0);
  mgWorld_free(w);
  /* bundled worlds are found from any directory */
  ENSURE(mgWorld_resolve("maze2.world", path, sizeof path, &err) == 0);
  ENSURE(strstr(path, "worlds/maze2.world") != NULL);
  memset(&err, 0, sizeof err);
  ENSURE(mgWorld_resolve("no-such-maze.world", path, sizeof path, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT);
  ENSURE(strncmp(err.msg, "no-such-maze.world: world file not found", 40) == 0);
  ENSURE(strstr(err.msg, "/nonexistent-microga-dir") != NULL);
  ENSURE(mgWorld_resolve("/nonexistent-microga-dir/x.world", path, sizeof path, &err) == -1);
  unsetenv("MICROGA_WORLD_PATH");
}

/* the box's extent along axis i: centre +- size / 2 (axis-aligned boxes) */
static void span(const mgGeom *g, int i, double *lo, double *hi) {
  *lo = g->pose.pos[i] - g->size[i] / 2;
  *hi = g->pose.pos[i] + g->size[i] / 2;
}

/* a wall 1 cm thick centred on the line coord[axis] = at, spanning
 * [from, to] along the other horizontal axis, 20 cm high on the ground */
static void ensureWall(const mgWorld *w, const char *name, int axis, double at, double from,
                       double to) {
  const mgGeom *g = findObstacle(w, name, "collision");
  int other = 1 - axis;
  double lo, hi;
  ENSURE(g->type == MG_SHAPE_BOX);
  ensureRot(g->pose.rot, (double[9]){1, 0, 0, 0, 1, 0, 0, 0, 1}, TOL);
  ENSURE_NEAR(g->pose.pos[axis], at, TOL);
  ENSURE_NEAR(g->size[axis], 0.01, TOL);
  span(g, other, &lo, &hi);
  /* outer walls may overlap by half a thickness to close the corners */
  ENSURE(lo <= from + 1e-9 && lo >= from - 0.0051);
  ENSURE(hi >= to - 1e-9 && hi <= to + 0.0051);
  span(g, 2, &lo, &hi);
  ENSURE_NEAR(lo, 0.0, TOL);
  ENSURE_NEAR(hi, 0.2, TOL);
}

static mgWorld *loadShipped(const char *name) {
  char path[4096];
  mgError err = {0};
  mgWorld *w = NULL;
  if (mgWorld_resolve(name, path, sizeof path, &err) != 0 || mgWorld_load(path, &w, &err) != 0) {
    fprintf(stderr, "%s: %s\n", name, err.msg);
    exit(1);
  }
  /* what every shipped world shares */
  ENSURE(w->has_ground && w->ground.type == MG_SHAPE_PLANE && w->ground.normal[2] == 1);
  for (int i = 0; i < 6; i++) ENSURE(w->start_xyzrpy[i] == 0);
  ENSURE(strcmp(w->robot.name, "tuktuk") == 0 && w->robot.nlinks >= 2);
  ENSURE(w->robot.drive.left_joint[0] && w->robot.drive.right_joint[0]);
  ENSURE(w->robot.bounding_radius_m > 0.05 && w->robot.bounding_radius_m < 0.2);
  ENSURE(w->goal[0] == 2 && w->goal[1] == 0 && w->goal_tolerance_m == 0.2);
  ENSURE(w->physics.step_s == 0.003 && w->physics.solver == MG_SOLVER_WORLD &&
         w->physics.iters == 50 && w->physics.gravity[2] == -9.8);
  return w;
}

static void testShippedWorlds(void) {
  mgWorld *w = loadShipped("maze2.world");
  ENSURE(w->nobstacles == 6);
  ensureWall(w, "wall_west", 0, -0.5, -0.75, 0.75);
  ensureWall(w, "wall_east", 0, 2.5, -0.75, 0.75);
  ensureWall(w, "wall_north", 1, 0.75, -0.5, 2.5);
  ensureWall(w, "wall_south", 1, -0.75, -0.5, 2.5);
  ensureWall(w, "inner_wall_1", 0, 0.5, -0.75, 0.0);
  ensureWall(w, "inner_wall_2", 0, 1.0, 0.0, 0.75);
  mgWorld_free(w);

  w = loadShipped("obstacle1.world");
  ENSURE(w->nobstacles == 1);
  ensureWall(w, "obstacle_1", 0, 0.5, -0.375, 0.375);
  /* every file the load read, first read first, with the hash of its bytes:
   * what a batch must see change (ground_plane is built in, no file) */
  ENSURE(w->nfiles == 3);
  ENSURE(strcmp(w->files[0].path, w->path) == 0);
  ENSURE(strstr(w->files[1].path, "models/tuktuk/model.config") != NULL);
  ENSURE(strcmp(w->files[2].path, w->robot.path) == 0);
  for (int i = 0; i < w->nfiles; i++) {
    char *bytes;
    size_t len;
    mgError err = {0};
    ENSURE(mgFile_read(w->files[i].path, 1 << 24, &bytes, &len, &err) == 0);
    ENSURE(w->files[i].hash == mgFnv1a64(MG_FNV1A64_OFFSET, bytes, len));
    free(bytes);
  }
  mgWorld_free(w);

  w = loadShipped("obstacle2.world");
  ENSURE(w->nobstacles == 2);
  ensureWall(w, "obstacle_1", 0, 0.5, -0.75, 0.0);
  ensureWall(w, "obstacle_2", 0, 1.0, 0.0, 0.75);
  mgWorld_free(w);

  w = loadShipped("empty.world");
  ENSURE(w->nobstacles == 0);
  mgWorld_free(w);
}

int main(void) {
  const char *data = MICROGA_TEST_DATA;
  char models[4096];
  snprintf(models, sizeof models, "%s/models", data);
  setenv("MICROGA_MODEL_PATH", models, 1);
  unsetenv("GAZEBO_MODEL_PATH");
  unsetenv("MICROGA_WORLD_PATH");
  testPoseMath();
  testYawComposition();
  testRollPitchComposition();
  testGeometry();
  testPhysics();
  testRobot();
  testModelPaths(models);
  testResolve(data);
  testShippedWorlds();
  printf("test_world: ok\n");
  return 0;
}
