/* Gazebo diff-drive robot models: fixed joints welded (mass, inertia and
 * collisions carried to the parent), ball joints, links without
 * <inertial> (SDF's defaults and a warning), sensors and plugins recorded,
 * mesh visuals ignored and mesh collisions refused at file:line, each drive
 * plugin spelling read into the same drive, the SDF 1.4 axis frame, the
 * shipped burger_class and pioneer_class models driving a turn and an
 * advance, and mgWorld_replaceRobot. Robots are inline XML of our own. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/sim.h"
#include "microga/world.h"
#include "sim/drive.h"

#define NEAR(a, b, tol) (fabs((a) - (b)) <= (tol))

static const char *const GOAL =
    "<model name=\"goal\"><static>true</static><pose>2 0 0 0 0 0</pose><link name=\"l\">"
    "<visual name=\"v\"><geometry><cylinder><radius>0.2</radius><length>0.001</length>"
    "</cylinder></geometry></visual></link></model>\n";

/* a wheel link at y (m), radius 0.05: its cylinder along y */
#define WHEEL(name, y)                                                                       \
  "<link name=\"" name "\"><pose>0 " y " 0.05 -1.5707963267948966 0 0</pose>"                \
  "<inertial><mass>0.05</mass><inertia><ixx>4e-5</ixx><iyy>4e-5</iyy><izz>6e-5</izz>"       \
  "</inertia></inertial><collision name=\"c\"><geometry><cylinder><radius>0.05</radius>"     \
  "<length>0.02</length></cylinder></geometry></collision>"                                 \
  "<visual name=\"v\"><geometry><mesh><uri>model://nowhere/wheel.dae</uri></mesh></geometry>" \
  "</visual></link>\n"
#define HINGE(name, child)                                                                  \
  "<joint name=\"" name "\" type=\"revolute\"><parent>body</parent><child>" child "</child>" \
  "<axis><xyz>0 0 1</xyz></axis></joint>\n"

/* a robot: footprint -fixed-> body (0.5 kg at x = -0.05), two wheels, a
 * ball caster, an IMU link without <inertial>, and the plugin given */
static char *robotWorld(const char *plugin, const char *extra_link) {
  static char xml[16384];
  snprintf(xml, sizeof xml,
           "<sdf version=\"1.6\">\n<world name=\"t\">\n"
           "<include><uri>model://ground_plane</uri></include>\n"
           "<model name=\"bot\">\n"
           "<link name=\"footprint\"><inertial><mass>0.1</mass><inertia><ixx>1e-4</ixx>"
           "<iyy>1e-4</iyy><izz>1e-4</izz></inertia></inertial></link>\n"
           "<link name=\"body\"><pose>0 0 0.02 0 0 0</pose><inertial><pose>-0.05 0 0.05 0 0 0</pose>"
           "<mass>0.5</mass><inertia><ixx>1e-3</ixx><iyy>2e-3</iyy><izz>3e-3</izz></inertia>"
           "</inertial><collision name=\"box\"><pose>-0.05 0 0.05 0 0 0</pose><geometry><box>"
           "<size>0.1 0.1 0.06</size></box></geometry></collision>"
           "<visual name=\"shell\"><geometry><mesh><uri>model://nowhere/shell.stl</uri></mesh>"
           "</geometry></visual></link>\n"
           "<link name=\"imu_link\"><pose>0 0 0.05 0 0 0</pose><sensor name=\"imu\" type=\"imu\">"
           "<plugin name=\"p\" filename=\"libgazebo_ros_imu_sensor.so\"/></sensor></link>\n"
           WHEEL("wl", "0.1") WHEEL("wr", "-0.1")
           "<link name=\"caster\"><pose>-0.12 0 0.01 0 0 0</pose><inertial><mass>0.01</mass>"
           "<inertia><ixx>1e-7</ixx><iyy>1e-7</iyy><izz>1e-7</izz></inertia></inertial>"
           "<collision name=\"ball\"><geometry><sphere><radius>0.01</radius></sphere></geometry>"
           "</collision></link>\n%s"
           "<joint name=\"base\" type=\"fixed\"><parent>footprint</parent><child>body</child></joint>\n"
           "<joint name=\"imu_joint\" type=\"fixed\"><parent>body</parent><child>imu_link</child></joint>\n"
           HINGE("jl", "wl") HINGE("jr", "wr")
           "<joint name=\"swivel\" type=\"ball\"><parent>body</parent><child>caster</child></joint>\n"
           "%s\n<plugin name=\"js\" filename=\"libgazebo_ros_joint_state_publisher.so\"/>\n"
           "</model>\n%s</world></sdf>\n",
           extra_link, plugin, GOAL);
  return xml;
}

static mgWorld *load(const char *xml) {
  mgWorld *w = NULL;
  mgError err = {0};
  if (mgWorld_loadString(xml, strlen(xml), "bot.world", &w, &err) != 0) {
    fprintf(stderr, "load failed: %s\n", err.msg);
    exit(1);
  }
  return w;
}

/* out = text with the first from replaced by to */
static void replaceFirst(const char *text, const char *from, const char *to, char *out,
                         size_t size) {
  const char *at = strstr(text, from);
  ENSURE(at);
  snprintf(out, size, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
}

static const char *const ROS2 =
    "<plugin name=\"d\" filename=\"libgazebo_ros_diff_drive.so\"><left_joint>jl</left_joint>"
    "<right_joint>jr</right_joint><wheel_separation>0.2</wheel_separation>"
    "<wheel_diameter>0.1</wheel_diameter><max_wheel_torque>2</max_wheel_torque>"
    "<max_wheel_acceleration>0.8</max_wheel_acceleration><command_topic>cmd_vel</command_topic>"
    "</plugin>";

static const mgLink *linkNamed(const mgRobotModel *r, const char *name) {
  for (int i = 0; i < r->nlinks; i++)
    if (strcmp(r->links[i].name, name) == 0) return &r->links[i];
  return NULL;
}

static void testWeld(void) {
  mgWorld *w = load(robotWorld(ROS2, ""));
  const mgRobotModel *r = &w->robot;
  /* footprint + body + imu_link are one link; wheels and caster stay */
  ENSURE(r->nlinks == 4 && r->nwelded == 2 && r->njoints == 3);
  const mgLink *f = linkNamed(r, "footprint");
  ENSURE(f && !linkNamed(r, "body") && !linkNamed(r, "imu_link"));
  ENSURE(NEAR(f->mass_kg, 0.1 + 0.5 + 1.0, 1e-12)); /* imu_link: SDF's default 1 kg */
  /* centre of mass: 0.1 kg at 0, 0.5 kg at (-0.05, 0, 0.07), 1 kg at (0, 0, 0.05) */
  double cx = 0.5 * -0.05 / 1.6, cz = (0.5 * 0.07 + 1.0 * 0.05) / 1.6;
  ENSURE(NEAR(f->inertial_pose.pos[0], cx, 1e-12) && NEAR(f->inertial_pose.pos[2], cz, 1e-12));
  /* izz about the common centre: each own izz plus m d^2 in the xy plane */
  double izz = 1e-4 + 3e-3 + 1.0 + 0.1 * cx * cx + 0.5 * (-0.05 - cx) * (-0.05 - cx) + 1.0 * cx * cx;
  ENSURE(NEAR(f->inertia[5], izz, 1e-12));
  double iyy = 1e-4 + 2e-3 + 1.0 + 0.1 * (cx * cx + cz * cz) +
               0.5 * ((-0.05 - cx) * (-0.05 - cx) + (0.07 - cz) * (0.07 - cz)) +
               1.0 * (cx * cx + (0.05 - cz) * (0.05 - cz));
  ENSURE(NEAR(f->inertia[3], iyy, 1e-12));
  ENSURE(mgLink_massPhysical(f));
  /* the body's box, now in the footprint's frame: z 0.02 + 0.05 */
  ENSURE(f->ngeoms == 1 && strcmp(f->geoms[0].name, "box") == 0);
  ENSURE(NEAR(f->geoms[0].pose.pos[0], -0.05, 1e-12) && NEAR(f->geoms[0].pose.pos[2], 0.07, 1e-12));
  /* joints that named the body name the footprint */
  for (int j = 0; j < r->njoints; j++) ENSURE(strcmp(r->joints[j].parent, "footprint") == 0);
  ENSURE(r->joints[2].type == MG_JOINT_BALL && strcmp(r->joints[2].name, "swivel") == 0);
  ENSURE(r->joints[0].type == MG_JOINT_REVOLUTE);
  /* sensors and the other plugin are recorded */
  ENSURE(r->nsensors == 2);
  ENSURE(strcmp(r->sensors[0].name, "imu") == 0 && strcmp(r->sensors[0].type, "imu") == 0 &&
         strcmp(r->sensors[0].link, "imu_link") == 0 &&
         strcmp(r->sensors[0].plugin, "libgazebo_ros_imu_sensor.so") == 0);
  ENSURE(strcmp(r->sensors[1].type, "plugin") == 0 && strcmp(r->sensors[1].name, "js") == 0);
  /* the imu link's default 1 kg beside 0.66 kg is worth a warning at its line */
  ENSURE(r->nwarnings == 1 && strstr(r->warnings[0], "bot.world:7: link 'imu_link' has no <inertial>"));
  ENSURE(strcmp(r->drive.plugin, "libgazebo_ros_diff_drive.so") == 0);
  mgWorld_free(w);
}

/* each spelling gives the same wheel radius, separation and torque */
static void testSpellings(void) {
  const struct { const char *plugin; double torque; } cases[] = {
      {ROS2, 2.0},
      {"<plugin name=\"d\" filename=\"libgazebo_ros_diff_drive.so\"><leftJoint>jl</leftJoint>"
       "<rightJoint>jr</rightJoint><wheelSeparation>0.2</wheelSeparation>"
       "<wheelDiameter>0.1</wheelDiameter><wheelTorque>2</wheelTorque>"
       "<wheelAcceleration>0.8</wheelAcceleration></plugin>", 2.0},
      /* libDiffDrivePlugin: separation from the hinge anchors, radius from the cylinder */
      {"<plugin name=\"d\" filename=\"libDiffDrivePlugin.so\"><left_joint>jl</left_joint>"
       "<right_joint>jr</right_joint><torque>2</torque></plugin>", 2.0},
      /* gz-sim: no torque limit, so enough to lift the robot on one wheel */
      {"<plugin name=\"gz::sim::systems::DiffDrive\" filename=\"gz-sim-diff-drive-system\">"
       "<left_joint>jl</left_joint><right_joint>jr</right_joint><wheel_separation>0.2"
       "</wheel_separation><wheel_radius>0.05</wheel_radius><max_linear_acceleration>0.8"
       "</max_linear_acceleration><topic>cmd_vel</topic></plugin>", 1.71 * 9.81 * 0.05},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    mgWorld *w = load(robotWorld(cases[i].plugin, ""));
    mgDriveDef def;
    mgError err = {0};
    ENSURE(mgDriveDef_fromModel(&w->robot, &def, &err) == 0);
    ENSURE(NEAR(def.wheel_radius_m, 0.05, 1e-12) && NEAR(def.separation_m, 0.2, 1e-12));
    ENSURE(NEAR(def.torque_nm, cases[i].torque, 1e-9));
    /* Gazebo's accelerations are m/s^2 at the rim; the defaults cap them */
    double accel = i == 2 ? 0.5 : 0.5; /* min(0.8, default 0.5), or the default */
    ENSURE(NEAR(def.max_accel_mps2, accel, 1e-12) && NEAR(def.max_speed_mps, 0.2, 1e-12));
    ENSURE(NEAR(def.wheel_accel_radps2, (i == 2 ? 4 * 0.5 : 0.8) / 0.05, 1e-9));
    mgWorld_free(w);
  }
}

/* refusals name the file and line; a link whose mass is SDF's default
 * beside a heavy robot is not worth a warning */
static void testRefusals(void) {
  mgWorld *w = NULL;
  mgError err = {0};
  char *xml = robotWorld(ROS2, "<link name=\"lidar\"><collision name=\"scan\"><geometry><mesh>"
                               "<uri>model://x/lidar.dae</uri></mesh></geometry></collision></link>\n");
  ENSURE(mgWorld_loadString(xml, strlen(xml), "bot.world", &w, &err) == -1 && !w);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "bot.world:11:") &&
         strstr(err.msg, "collision 'scan': a <mesh> collision cannot be simulated"));
  /* a drive joint that is not a hinge */
  const char *ball = "<plugin name=\"d\" filename=\"libDiffDrivePlugin.so\"><left_joint>jl"
                     "</left_joint><right_joint>swivel</right_joint></plugin>";
  xml = robotWorld(ball, "");
  err.status = 0;
  ENSURE(mgWorld_loadString(xml, strlen(xml), "bot.world", &w, &err) == -1);
  ENSURE(strstr(err.msg, "bot.world:16:") && strstr(err.msg, "drive joint 'swivel' is a ball joint"));
  /* no wheel radius anywhere: the wheel has only a box */
  const char *noradius =
      "<plugin name=\"d\" filename=\"libDiffDrivePlugin.so\"><left_joint>jl</left_joint>"
      "<right_joint>jr</right_joint></plugin>";
  char boxed[16384];
  replaceFirst(robotWorld(noradius, ""), "<cylinder><radius>0.05</radius><length>0.02</length>"
               "</cylinder>", "<box><size>0.1 0.1 0.1</size></box>", boxed, sizeof boxed);
  w = load(boxed);
  mgDriveDef def;
  err.status = 0;
  ENSURE(mgDriveDef_fromModel(&w->robot, &def, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "bot.world:16: drive plugin (libDiffDrivePlugin.so): wheelDiameter is missing"));
  mgWorld_free(w);
}

/* SDF 1.4 writes a hinge axis in the model frame */
static void testAxis14(void) {
  char *xml = robotWorld(ROS2, "");
  /* wheel links turned by roll -90 deg: their z is the model's +y */
  mgWorld *w16 = load(xml);
  ENSURE(NEAR(w16->robot.joints[0].axis[2], 1.0, 1e-12));
  mgWorld_free(w16);
  /* the same axis written as 0 1 0 (model frame) under use_parent_model_frame */
  char buf[16384], buf14[16384];
  replaceFirst(xml, "<axis><xyz>0 0 1</xyz></axis>",
               "<axis><xyz>0 1 0</xyz><use_parent_model_frame>1</use_parent_model_frame></axis>",
               buf, sizeof buf);
  mgWorld *w = load(buf);
  ENSURE(NEAR(w->robot.joints[0].axis[2], 1.0, 1e-9));
  mgWorld_free(w);
  /* and so does a robot in an SDF 1.4 file, without the flag */
  replaceFirst(xml, "<axis><xyz>0 0 1</xyz></axis>", "<axis><xyz>0 1 0</xyz></axis>", buf,
               sizeof buf);
  replaceFirst(buf, "<sdf version=\"1.6\">", "<sdf version=\"1.4\">", buf14, sizeof buf14);
  w = load(buf14);
  ENSURE(NEAR(w->robot.joints[0].axis[2], 1.0, 1e-9));
  mgWorld_free(w);
}

static mgPlan planOf(const char *text) {
  mgPlan p;
  mgError err = {0};
  ENSURE(mgPlan_parse(text, "plan", &p, &err) == 0);
  return p;
}

/* the shipped models turn and advance as commanded (within the simulator's
 * Table 2 / 3 bands) and their ball caster follows */
static void testDrives(const char *world, const char *uri, double advance_tol_m) {
  mgWorld *w;
  mgError err = {0};
  ENSURE(mgWorld_load(world, &w, &err) == 0);
  if (uri) ENSURE(mgWorld_replaceRobot(w, uri, &err) == 0);
  ENSURE(w->robot.nwarnings == 0 && w->robot.nwelded >= 1 && w->robot.nsensors >= 1);
  mgPlan plan = planOf("turn 90\nadvance 40\n");
  mgSimResult res;
  ENSURE(mgSim_run(w, &plan, NULL, NULL, &res, &err) == 0);
  ENSURE(!res.collided && !res.tipped);
  ENSURE(NEAR(res.final_rpy[2] * 180 / 3.14159265358979323846, 90, 1.0));
  ENSURE(NEAR(res.final_pos[1], 0.40, advance_tol_m) && NEAR(res.final_pos[0], 0, 0.02));
  mgWorld_free(w);
}

static void testReplace(const char *dir) {
  char path[4096];
  snprintf(path, sizeof path, "%s/obstacle1.world", dir);
  mgWorld *w;
  mgError err = {0};
  ENSURE(mgWorld_load(path, &w, &err) == 0);
  double start[3] = {w->start.pos[0], w->start.pos[1], w->start.pos[2]}, tol = w->goal_tolerance_m;
  double tuktuk = w->robot.bounding_radius_m;
  ENSURE(mgWorld_replaceRobot(w, "model://nosuchbot", &err) == -1 && err.status == MG_EXIT_INPUT);
  ENSURE(strstr(err.msg, "cannot find model://nosuchbot") && strcmp(w->robot.name, "tuktuk") == 0);
  err.status = 0;
  ENSURE(mgWorld_replaceRobot(w, "model://burger_class", &err) == 0);
  ENSURE(strcmp(w->robot.name, "burger_class") == 0 && w->robot.bounding_radius_m != tuktuk);
  ENSURE(NEAR(w->robot.bounding_radius_m, hypot(0.102, 0.07), 1e-9));
  ENSURE(w->start.pos[0] == start[0] && w->start.pos[1] == start[1] && w->start.pos[2] == start[2]);
  ENSURE(w->goal_tolerance_m == tol && w->nobstacles == 1);
  ENSURE(strstr(w->robot_at, "burger_class/model.sdf:"));
  ENSURE(mgWorld_check(w, &err) == 0);
  /* a static model or one without a drive is not a robot */
  ENSURE(mgWorld_replaceRobot(w, "model://sun", &err) == -1 && strcmp(w->robot.name, "burger_class") == 0);
  mgWorld_free(w);
}

int main(void) {
  const char *dir = MICROGA_WORLDS;
  char path[4096];
  testWeld();
  testSpellings();
  testRefusals();
  testAxis14();
  snprintf(path, sizeof path, "%s/obstacle1-burger.world", dir);
  testDrives(path, NULL, 0.02);
  testDrives(path, "model://pioneer_class", 0.02);
  testReplace(dir);
  puts("test_robots: ok");
  return 0;
}
