/* Every obstacle shape at its world pose stops the robot where geometry
 * says: the robot drives straight along +x from the origin (wheel rims'
 * front at x + 0.058, chassis box front at x + 0.045 between z 0.033 and
 * 0.083, rims at |y| in [0.0475, 0.0775]) into one obstacle of a small
 * inline world, and the first contact must come at the model-frame x where
 * the first robot part meets that obstacle:
 *
 *   box wall, face at x = 0.495                      rims:  0.495 - 0.058
 *   the same wall built rotated 90 deg in yaw        rims:  0.495 - 0.058
 *   sphere r 0.03 at (0.5, 0, 0.058)                 body:  0.47 - 0.045
 *   upright cylinder r 0.03 at (0.5, 0)              body:  0.47 - 0.045
 *   lying cylinder r 0.02 along y at z 0.058         rims:  0.48 - 0.058
 *   upright cylinder r 0.01 at (0.5, 0.0625)         left rim only (cylinder
 *                                                    vs cylinder)
 *   a vertical plane x = 0.5 (normal -x)             rims:  0.5 - 0.058
 *
 * In replay mode the robot pushes on and stays on the near side (libccd:
 * less than 3 mm into the obstacle at the end); hit square on, it stays
 * where it touched. The thin pillar, hit off-centre, turns the robot about
 * it instead. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/clearance.h"
#include "microga/sim.h"

static const char *worldHead =
    "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\"><world name=\"shapes\">\n"
    "<include><uri>model://ground_plane</uri></include>\n"
    "<include><uri>model://tuktuk</uri><pose>0 0 0 0 0 0</pose></include>\n"
    "<model name=\"goal\"><static>true</static><pose>2 0 0 0 0 0</pose><link name=\"l\">"
    "<visual name=\"v\"><geometry><cylinder><radius>0.2</radius><length>0.001</length>"
    "</cylinder></geometry></visual></link></model>\n";

typedef struct ShapeCase {
  const char *name;
  const char *model; /* the obstacle's <model> */
  double contact_x;  /* model-frame x at first contact (m) */
  int square;        /* hit square on: replay ends where the contact began */
} ShapeCase;

static mgWorld *worldWith(const char *model) {
  const char *src = getenv("MICROGA_SOURCE_DIR");
  ENSURE(src != NULL);
  char name[4096], *xml = malloc(8192);
  ENSURE(xml != NULL);
  snprintf(name, sizeof name, "%s/worlds/shapes.world", src);
  int n = snprintf(xml, 8192, "%s%s\n</world></sdf>\n", worldHead, model);
  mgWorld *w;
  mgError err = {0};
  if (mgWorld_loadString(xml, (size_t)n, name, &w, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  free(xml);
  ENSURE(w->nobstacles == 1);
  return w;
}

#define STATIC_MODEL(pose, geometry)                                                  \
  "<model name=\"obstacle\"><static>true</static><pose>" pose "</pose><link name=\"l\">" \
  "<collision name=\"c\"><geometry>" geometry "</geometry></collision></link></model>"

static const ShapeCase cases[] = {
    {"box wall", STATIC_MODEL("0.5 0 0.1 0 0 0", "<box><size>0.01 1 0.2</size></box>"),
     0.495 - 0.058, 1},
    {"rotated box wall", STATIC_MODEL("0.5 0 0.1 0 0 1.5707963267948966",
                                      "<box><size>1 0.01 0.2</size></box>"),
     0.495 - 0.058, 1},
    {"sphere", STATIC_MODEL("0.5 0 0.058 0 0 0", "<sphere><radius>0.03</radius></sphere>"),
     0.47 - 0.045, 1},
    {"upright cylinder", STATIC_MODEL("0.5 0 0.1 0 0 0",
                                      "<cylinder><radius>0.03</radius><length>0.2</length></cylinder>"),
     0.47 - 0.045, 1},
    {"lying cylinder", STATIC_MODEL("0.5 0 0.058 1.5707963267948966 0 0",
                                    "<cylinder><radius>0.02</radius><length>0.5</length></cylinder>"),
     0.48 - 0.058, 1},
    {"thin pillar, rim only", STATIC_MODEL("0.5 0.0625 0.1 0 0 0",
                                           "<cylinder><radius>0.01</radius><length>0.2</length></cylinder>"),
     0.49 - 0.058, 0},
    {"vertical plane", STATIC_MODEL("0.5 0 0 0 0 0", "<plane><normal>-1 0 0</normal></plane>"),
     0.5 - 0.058, 1},
};

int main(void) {
  mgPlan plan;
  mgError err = {0};
  ENSURE(mgPlan_parse("advance 50; advance 20", "test", &plan, &err) == 0);
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    mgWorld *w = worldWith(cases[i].model);
    mgSimDef def = mgSim_defaultDef();
    mgSimResult stop, replay;
    def.stop_at_contact = 1;
    ENSURE(mgSim_run(w, &plan, &def, NULL, &stop, &err) == 0);
    def.stop_at_contact = 0;
    ENSURE(mgSim_run(w, &plan, &def, NULL, &replay, &err) == 0);
    printf("%-22s contact at x %.4f (geometry %.4f), replay ends at x %.4f y %.4f\n",
           cases[i].name, stop.contact_pos[0], cases[i].contact_x, replay.final_pos[0],
           replay.final_pos[1]);
    ENSURE(stop.collided && stop.stopped_at_contact);
    /* one step at the top speed of a 50 cm advance is ~1.7 mm */
    ENSURE_NEAR(stop.contact_pos[0], cases[i].contact_x, 0.004);
    ENSURE(fabs(stop.contact_pos[1]) < 0.002);
    ENSURE(replay.collided && !replay.tipped);
    if (cases[i].square) ENSURE(replay.final_pos[0] < cases[i].contact_x + 0.004);
    double v[6] = {replay.final_pos[0], replay.final_pos[1], replay.final_pos[2],
                   replay.final_rpy[0], replay.final_rpy[1], replay.final_rpy[2]};
    mgPose end = mgPose_fromXyzRpy(v);
    mgClearanceResult c;
    ENSURE(mgClearance_robot(w, &end, 0.05, &c, &err) == 0);
    ENSURE(c.distance_m > -0.003 && c.distance_m < 0.003);
    mgWorld_free(w);
  }
  puts("sim shapes ok");
  return 0;
}
