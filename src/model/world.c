/* The world loader: an SDF 1.6 world file -> the immutable mgWorld.
 *
 *   <sdf version="1.6">
 *     <world name="maze2">
 *       <physics type="ode">                 optional; defaults in world.h
 *         <max_step_size>0.003</max_step_size>
 *         <ode><solver><type>world</type><iters>50</iters></solver>
 *           <constraints><erp/><cfm/><contact_surface_layer/>
 *             <contact_max_correcting_vel/></constraints></ode>
 *       </physics>
 *       <gravity>0 0 -9.8</gravity>          optional
 *       <include><uri>model://ground_plane</uri></include>   built in: z = 0
 *       <model name="wall_north">            static: every collision is an
 *         <static>true</static>              obstacle, pose composed
 *         <pose/><link><pose/><collision><pose/><geometry/></collision></link>
 *       </model>                             world <- model <- link <- collision
 *       <include><uri>model://tuktuk</uri><pose>0 0 0 0 0 0</pose></include>
 *       <model name="goal">                  static, no collision; its visual
 *         <static>true</static><pose>2 0 0 0 0 0</pose>     cylinder radius
 *         <link><visual><geometry><cylinder><radius>0.2</radius>  is the
 *       </model>                                          goal tolerance
 *     </world>
 *   </sdf>
 *
 * The robot is the one non-static model (inline or included) that carries
 * a differential-drive plugin; it goes into mgRobotModel (robot.c), never
 * into the obstacles. An <include>'s pose replaces the included model's own
 * pose and its <name> renames it, as in Gazebo. Unknown elements are
 * ignored; geometry microga cannot collide with is an error. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "microga/stop.h"
#include "microga/world.h"
#include "sdf.h"

/* includes nest at most this deep (a model including itself stops here) */
#define MG_INCLUDE_DEPTH_MAX 8
/* physics steps beyond this are not a simulation of a 200 g robot */
#define MG_STEP_MAX_S 0.1
/* finer steps make a 12 s plan take minutes: every evaluation would time out */
#define MG_STEP_MIN_S 1e-4
#define MG_ITERS_MAX 100000
/* obstacles in one world: a maze has tens; includes can fan out to millions,
 * which would take minutes and gigabytes before the first simulation */
#define MG_WORLD_OBSTACLES_MAX 100000
/* collisions read between two polls for a stop signal (each include polls
 * too): a few microseconds each, so a signal is seen within a millisecond */
#define MG_WORLD_POLL_EVERY 64

typedef struct Loader {
  mgWorld *w;
  int cap;              /* obstacles allocated */
  int has_robot, has_goal;
  char robot_at[4200];  /* "file:line" of the robot, for a duplicate's message */
  char goal_at[4200];
  unsigned collisions;  /* read so far, for MG_WORLD_POLL_EVERY */
  int record;           /* list the files read in w->files (loaded from a file) */
} Loader;

static int addObstacle(Loader *L, const mgGeom *g, mgError *err) {
  mgWorld *w = L->w;
  if (w->nobstacles == L->cap) {
    int cap = L->cap ? 2 * L->cap : 16;
    mgGeom *grown = realloc(w->obstacles, (size_t)cap * sizeof *grown);
    if (!grown) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
    w->obstacles = grown;
    L->cap = cap;
  }
  w->obstacles[w->nobstacles++] = *g;
  return 0;
}

/* a static plane is the ground when it is the first one; any other
 * geometry (and any further plane) is an obstacle */
static int addStatic(Loader *L, const mgGeom *g, mgError *err) {
  if (g->type == MG_SHAPE_PLANE && !L->w->has_ground) {
    L->w->has_ground = 1;
    L->w->ground = *g;
    return 0;
  }
  return addObstacle(L, g, err);
}

/* <ode><constraints>: ERP in [0, 1], the others >= 0 (c may be NULL) */
static int parseConstraints(const mgSdfDoc *doc, const xmlNode *c, mgPhysics *ph, mgError *err) {
  const struct { const char *name; double *out; double max; } keys[] = {
      {"erp", &ph->erp, 1.0},
      {"cfm", &ph->cfm, INFINITY},
      {"contact_surface_layer", &ph->contact_surface_layer_m, INFINITY},
      {"contact_max_correcting_vel", &ph->contact_max_correcting_mps, INFINITY}};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    if (mgSdf_childNumber(doc, c, keys[i].name, *keys[i].out, keys[i].out, err) != 0) return -1;
    if (!(*keys[i].out >= 0 && *keys[i].out <= keys[i].max))
      return mgSdf_fail(doc, mgSdf_child(c, keys[i].name), err, "<%s> %g is out of range (0 to %g)",
                        keys[i].name, *keys[i].out, keys[i].max);
  }
  return 0;
}

static int parsePhysics(const mgSdfDoc *doc, const xmlNode *world, mgPhysics *ph, mgError *err) {
  ph->step_s = MG_DEFAULT_STEP_S;
  ph->erp = MG_DEFAULT_ERP;
  ph->cfm = MG_DEFAULT_CFM;
  ph->contact_surface_layer_m = MG_DEFAULT_SURFACE_LAYER_M;
  ph->contact_max_correcting_mps = MG_DEFAULT_MAX_CORRECTING_MPS;
  ph->solver = MG_DEFAULT_SOLVER;
  ph->iters = MG_DEFAULT_ITERS;
  ph->gravity[0] = 0, ph->gravity[1] = 0, ph->gravity[2] = -9.8;
  xmlNode *p = mgSdf_child(world, "physics");
  if (p) {
    char type[32];
    if (mgSdf_attr(doc, p, "type", type, sizeof type, err) != 0) return -1;
    if (type[0] && strcmp(type, "ode") != 0)
      return mgSdf_fail(doc, p, err, "<physics type='%s'> is not supported (ode is)", type);
    if (mgSdf_childPositive(doc, p, "max_step_size", MG_DEFAULT_STEP_S, &ph->step_s, err) != 0)
      return -1;
    if (ph->step_s > MG_STEP_MAX_S)
      return mgSdf_fail(doc, mgSdf_child(p, "max_step_size"), err,
                        "<max_step_size> %g s is too coarse (limit %g s)", ph->step_s,
                        MG_STEP_MAX_S);
    if (ph->step_s < MG_STEP_MIN_S)
      return mgSdf_fail(doc, mgSdf_child(p, "max_step_size"), err,
                        "<max_step_size> %g s is too fine: every evaluation would time out "
                        "(limit %g s)", ph->step_s, MG_STEP_MIN_S);
    xmlNode *solver = mgSdf_child(mgSdf_child(p, "ode"), "solver");
    xmlNode *t = mgSdf_child(solver, "type");
    if (t) {
      char s[32];
      if (mgSdf_text(doc, t, s, sizeof s, err) != 0) return -1;
      if (strcmp(s, "world") == 0)
        ph->solver = MG_SOLVER_WORLD;
      else if (strcmp(s, "quick") == 0)
        ph->solver = MG_SOLVER_QUICK;
      else
        return mgSdf_fail(doc, t, err, "solver <type> must be world or quick, not '%s'", s);
    }
    xmlNode *it = mgSdf_child(solver, "iters");
    if (it) {
      double v;
      if (mgSdf_numbers(doc, it, 1, &v, err) != 0) return -1;
      if (v != floor(v) || v < 1 || v > MG_ITERS_MAX)
        return mgSdf_fail(doc, it, err, "<iters> must be a whole number from 1 to %d, not %g",
                          MG_ITERS_MAX, v);
      ph->iters = (int)v;
    }
    if (parseConstraints(doc, mgSdf_child(mgSdf_child(p, "ode"), "constraints"), ph, err) != 0)
      return -1;
    /* real_time_factor and real_time_update_rate: microga runs flat out */
  }
  /* SDF 1.6 puts gravity in <world>; older files had it in <physics> */
  xmlNode *g = mgSdf_child(world, "gravity");
  if (!g) g = mgSdf_child(p, "gravity");
  if (g && mgSdf_numbers(doc, g, 3, ph->gravity, err) != 0) return -1;
  /* the wheels drive only while gravity presses them on the ground */
  if (g && !(ph->gravity[2] < 0))
    return mgSdf_fail(doc, g, err, "<gravity> must point down (-z), not %g %g %g", ph->gravity[0],
                      ph->gravity[1], ph->gravity[2]);
  return 0;
}

static void where(const mgSdfDoc *doc, const xmlNode *node, char *buf, size_t size) {
  snprintf(buf, size, "%s:%d", doc->path, mgSdf_line(node));
}

static int loadGoal(Loader *L, const mgSdfDoc *doc, const xmlNode *model, const mgPose *frame,
                    mgError *err) {
  xmlNode *found = NULL;
  mgPose at = *frame;
  for (xmlNode *l = mgSdf_child(model, "link"); l; l = mgSdf_next(l, "link")) {
    if (mgSdf_child(l, "collision"))
      return mgSdf_fail(doc, mgSdf_child(l, "collision"), err,
                        "the goal must have no <collision> (it is a target, not an obstacle)");
    for (xmlNode *v = mgSdf_child(l, "visual"); v && !found; v = mgSdf_next(v, "visual")) {
      xmlNode *cyl = mgSdf_child(mgSdf_child(v, "geometry"), "cylinder");
      if (!cyl) continue;
      mgPose lp, vp;
      if (mgSdf_pose(doc, l, &lp, NULL, NULL, err) != 0 ||
          mgSdf_pose(doc, v, &vp, NULL, NULL, err) != 0 ||
          mgSdf_childPositive(doc, cyl, "radius", 0.0, &L->w->goal_tolerance_m, err) != 0)
        return -1;
      mgPose lw = mgPose_compose(frame, &lp);
      at = mgPose_compose(&lw, &vp);
      found = v;
    }
  }
  if (!found)
    return mgSdf_fail(doc, model, err,
                      "the goal needs a <visual> with <cylinder> geometry (its radius is the "
                      "goal tolerance)");
  L->w->goal[0] = at.pos[0];
  L->w->goal[1] = at.pos[1];
  L->has_goal = 1;
  return 0;
}

/* notes that the load read doc's file (once per path: a model included a
 * thousand times is one file) */
static int noteFile(mgWorld *w, const mgSdfDoc *doc, mgError *err) {
  for (int i = 0; i < w->nfiles; i++)
    if (strcmp(w->files[i].path, doc->path) == 0) return 0;
  mgWorldFile *grown = realloc(w->files, sizeof *grown * (size_t)(w->nfiles + 1));
  if (!grown) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  w->files = grown;
  if (!(w->files[w->nfiles].path = strdup(doc->path)))
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  w->files[w->nfiles++].hash = doc->hash;
  return 0;
}

static int loadInclude(Loader *L, const mgSdfDoc *doc, const xmlNode *inc, const mgPose *parent,
                       int parent_static, int depth, mgError *err);

static int isIdentity(const mgPose *p) {
  mgPose id = mgPose_identity();
  return memcmp(p, &id, sizeof id) == 0;
}

/* what an enclosing <include> says about the model it brings in */
typedef struct Include {
  const mgSdfDoc *doc;  /* the including file, for messages about the model as a whole */
  const xmlNode *node;  /* the <include> element */
  const char *rename;   /* <name>, "" when absent */
  const double *pose;   /* <pose>, NULL when absent */
  int is_static;        /* <static>, -1 when absent */
} Include;

/* one <model>: the goal, the robot, or static geometry (with nested
 * models); inc is NULL unless an <include> brought it in */
static int loadModel(Loader *L, const mgSdfDoc *doc, const xmlNode *model, const mgPose *parent,
                     int parent_static, const Include *inc, int depth, mgError *err) {
  /* "a second robot" belongs to the <include> line, not inside the model file */
  const mgSdfDoc *at_doc = inc ? inc->doc : doc;
  const xmlNode *at = inc ? inc->node : model;
  char name[MG_NAME_MAX];
  if (mgSdf_attr(doc, model, "name", name, sizeof name, err) != 0) return -1;
  if (inc && inc->rename[0]) snprintf(name, sizeof name, "%s", inc->rename);
  if (!name[0]) return mgSdf_fail(doc, model, err, "<model> needs a name");
  int is_static = parent_static;
  xmlNode *st = mgSdf_child(model, "static");
  if (st && mgSdf_bool(doc, st, &is_static, err) != 0) return -1;
  if (inc && inc->is_static >= 0) is_static = inc->is_static;
  double xyzrpy[6];
  mgPose local;
  if (inc && inc->pose) {
    memcpy(xyzrpy, inc->pose, sizeof xyzrpy);
    local = mgPose_fromXyzRpy(xyzrpy);
  } else if (mgSdf_pose(doc, model, &local, xyzrpy, NULL, err) != 0) {
    return -1;
  }
  mgPose frame = mgPose_compose(parent, &local);

  if (strcmp(name, "goal") == 0) {
    if (!is_static) return mgSdf_fail(at_doc, at, err, "the goal model must be <static>");
    if (L->has_goal)
      return mgSdf_fail(at_doc, at, err, "a second goal model (the first is at %s)", L->goal_at);
    where(at_doc, at, L->goal_at, sizeof L->goal_at);
    snprintf(L->w->goal_at, sizeof L->w->goal_at, "%s", L->goal_at);
    return loadGoal(L, doc, model, &frame, err);
  }
  if (!is_static) {
    if (!mgRobot_hasDrive(model))
      return mgSdf_fail(at_doc, at, err,
                        "model '%s' is neither static nor a robot with a drive plugin (microga "
                        "simulates only the robot)", name);
    if (L->has_robot)
      return mgSdf_fail(at_doc, at, err, "a second robot '%s' (the first is at %s)", name,
                        L->robot_at);
    if (mgRobot_parse(doc, model, &L->w->robot, err) != 0) return -1;
    L->has_robot = 1;
    mgRobotModel *r = &L->w->robot;
    snprintf(r->name, sizeof r->name, "%s", name);
    for (int i = 0; i < r->nlinks; i++) /* an include's <name> renames the geometry's owner too */
      for (int k = 0; k < r->links[i].ngeoms; k++)
        snprintf(r->links[i].geoms[k].model, MG_NAME_MAX, "%s", name);
    where(at_doc, at, L->robot_at, sizeof L->robot_at);
    snprintf(L->w->robot_at, sizeof L->w->robot_at, "%s", L->robot_at);
    L->w->start = frame;
    if (isIdentity(parent)) {
      memcpy(L->w->start_xyzrpy, xyzrpy, sizeof xyzrpy);
    } else { /* nested: the written pose is not the world pose */
      memcpy(L->w->start_xyzrpy, frame.pos, sizeof frame.pos);
      mgPose_rpy(&frame, L->w->start_xyzrpy + 3);
    }
    return 0;
  }

  for (xmlNode *l = mgSdf_child(model, "link"); l; l = mgSdf_next(l, "link")) {
    mgPose lp;
    if (mgSdf_pose(doc, l, &lp, NULL, NULL, err) != 0) return -1;
    mgPose lw = mgPose_compose(&frame, &lp);
    for (xmlNode *c = mgSdf_child(l, "collision"); c; c = mgSdf_next(c, "collision")) {
      mgGeom g = {0};
      mgPose cp;
      if (mgSdf_attr(doc, l, "name", g.link, sizeof g.link, err) != 0 ||
          mgSdf_attr(doc, c, "name", g.name, sizeof g.name, err) != 0 ||
          mgSdf_pose(doc, c, &cp, NULL, NULL, err) != 0 || mgSdf_geometry(doc, c, &g, err) != 0)
        return -1;
      snprintf(g.model, sizeof g.model, "%s", name);
      g.pose = mgPose_compose(&lw, &cp);
      g.line = mgSdf_line(c);
      g.collide_bitmask = MG_COLLIDE_BITMASK_ALL; /* walls collide with everything */
      if (mgSdf_surfaceMu(doc, c, &g.mu, err) != 0) return -1;
      if (++L->collisions % MG_WORLD_POLL_EVERY == 0 && mgStop_check(err) != 0) return -1;
      if (L->w->nobstacles >= MG_WORLD_OBSTACLES_MAX)
        return mgSdf_fail(doc, c, err, "more than %d obstacles in the world (includes included)",
                          MG_WORLD_OBSTACLES_MAX);
      if (addStatic(L, &g, err) != 0) return -1;
    }
  }
  for (xmlNode *m = mgSdf_child(model, "model"); m; m = mgSdf_next(m, "model"))
    if (loadModel(L, doc, m, &frame, is_static, NULL, depth + 1, err) != 0) return -1;
  for (xmlNode *i = mgSdf_child(model, "include"); i; i = mgSdf_next(i, "include"))
    if (loadInclude(L, doc, i, &frame, is_static, depth + 1, err) != 0) return -1;
  return 0;
}

/* records a <light> (name, or rename when not empty) in w: lights have no
 * geometry, so a light is kept for the record and never simulated */
static int addLight(const mgSdfDoc *doc, const xmlNode *light, const char *rename, mgWorld *w,
                    mgError *err) {
  char name[MG_NAME_MAX];
  if (mgSdf_attr(doc, light, "name", name, sizeof name, err) != 0) return -1;
  if (rename && rename[0]) snprintf(name, sizeof name, "%s", rename);
  if (!name[0]) return mgSdf_fail(doc, light, err, "<light> needs a name");
  char(*grown)[MG_NAME_MAX] = realloc(w->lights, (size_t)(w->nlights + 1) * sizeof *grown);
  if (!grown) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  w->lights = grown;
  snprintf(w->lights[w->nlights++], MG_NAME_MAX, "%s", name);
  return 0;
}

/* model://ground_plane needs no files: a plane z = 0 with normal +z */
static int builtinGround(Loader *L, const xmlNode *inc, const mgPose *frame, const char *rename,
                         mgError *err) {
  mgGeom g = {0};
  g.type = MG_SHAPE_PLANE;
  g.normal[2] = 1.0;
  g.pose = *frame;
  g.collide_bitmask = MG_COLLIDE_BITMASK_ALL;
  g.mu = MG_GROUND_PLANE_MU;
  g.line = mgSdf_line(inc);
  snprintf(g.model, sizeof g.model, "%s", rename[0] ? rename : "ground_plane");
  snprintf(g.link, sizeof g.link, "link");
  snprintf(g.name, sizeof g.name, "collision");
  return addStatic(L, &g, err);
}

static int loadInclude(Loader *L, const mgSdfDoc *doc, const xmlNode *inc, const mgPose *parent,
                       int parent_static, int depth, mgError *err) {
  /* every include reads and parses a file: a world fanning out to
   * thousands of them takes seconds, and a stop signal ends it here */
  if (mgStop_check(err) != 0) return -1;
  char uri[1024], rename[MG_NAME_MAX] = "";
  xmlNode *u = mgSdf_child(inc, "uri"), *n = mgSdf_child(inc, "name");
  xmlNode *s = mgSdf_child(inc, "static");
  if (!u) return mgSdf_fail(doc, inc, err, "<include> needs a <uri>");
  if (mgSdf_text(doc, u, uri, sizeof uri, err) != 0) return -1;
  if (n && mgSdf_text(doc, n, rename, sizeof rename, err) != 0) return -1;
  int include_static = -1;
  if (s && mgSdf_bool(doc, s, &include_static, err) != 0) return -1;
  double xyzrpy[6];
  mgPose local;
  int has_pose;
  if (mgSdf_pose(doc, inc, &local, xyzrpy, &has_pose, err) != 0) return -1;
  if (strcmp(uri, "model://ground_plane") == 0) {
    mgPose frame = mgPose_compose(parent, &local);
    return builtinGround(L, inc, &frame, rename, err);
  }
  if (depth >= MG_INCLUDE_DEPTH_MAX)
    return mgSdf_fail(doc, inc, err, "includes nest deeper than %d (a model including itself?)",
                      MG_INCLUDE_DEPTH_MAX);
  char path[4096];
  mgSdfDoc config;
  if (mgSdf_findModel(doc, u, uri, path, sizeof path, &config, err) != 0) return -1;
  if (L->record && config.path[0] && noteFile(L->w, &config, err) != 0) return -1;
  mgSdfDoc sub;
  if (mgSdf_read(path, &sub, err) != 0) return -1;
  if (L->record && noteFile(L->w, &sub, err) != 0) {
    mgSdf_free(&sub);
    return -1;
  }
  xmlNode *root = xmlDocGetRootElement(sub.doc);
  xmlNode *model = strcmp((const char *)root->name, "sdf") == 0 ? mgSdf_child(root, "model")
                   : strcmp((const char *)root->name, "model") == 0 ? root
                                                                     : NULL;
  int rc;
  if (!model && mgSdf_isLightOnly(root)) {
    rc = 0;
    for (xmlNode *l = mgSdf_child(root, "light"); l && rc == 0; l = mgSdf_next(l, "light"))
      rc = addLight(&sub, l, rename, L->w, err);
  } else if (!model)
    rc = mgSdf_fail(&sub, root, err, "no <model> in this file (included from %s:%d)", doc->path,
                    mgSdf_line(inc));
  else {
    Include info = {doc, inc, rename, has_pose ? xyzrpy : NULL, include_static};
    rc = loadModel(L, &sub, model, parent, parent_static, &info, depth + 1, err);
  }
  mgSdf_free(&sub);
  return rc;
}

static int loadWorld(Loader *L, const mgSdfDoc *doc, mgError *err) {
  mgWorld *w = L->w;
  xmlNode *root = xmlDocGetRootElement(doc->doc);
  if (strcmp((const char *)root->name, "sdf") != 0)
    return mgSdf_fail(doc, root, err, "the root element is <%s>, not <sdf>",
                      (const char *)root->name);
  char version[16];
  if (mgSdf_attr(doc, root, "version", version, sizeof version, err) != 0) return -1;
  if (strcmp(version, "1.6") != 0 && strcmp(version, "1.5") != 0 && strcmp(version, "1.4") != 0)
    return mgSdf_fail(doc, root, err, "<sdf version='%s'> is not supported (1.4 to 1.6 are)",
                      version);
  xmlNode *world = mgSdf_child(root, "world");
  if (!world) return mgSdf_fail(doc, root, err, "no <world> in <sdf>");
  if (mgSdf_next(world, "world"))
    return mgSdf_fail(doc, mgSdf_next(world, "world"), err, "more than one <world>");
  if (mgSdf_attr(doc, world, "name", w->name, sizeof w->name, err) != 0) return -1;
  if (!w->name[0]) return mgSdf_fail(doc, world, err, "<world> needs a name");
  if (parsePhysics(doc, world, &w->physics, err) != 0) return -1;
  mgPose origin = mgPose_identity();
  /* in file order, so a duplicate is reported at the second one */
  for (xmlNode *e = mgSdf_child(world, NULL); e; e = mgSdf_next(e, NULL)) {
    int rc = 0;
    if (strcmp((const char *)e->name, "model") == 0)
      rc = loadModel(L, doc, e, &origin, 0, NULL, 0, err);
    else if (strcmp((const char *)e->name, "include") == 0)
      rc = loadInclude(L, doc, e, &origin, 0, 0, err);
    else if (strcmp((const char *)e->name, "light") == 0)
      rc = addLight(doc, e, NULL, w, err);
    else if (strcmp((const char *)e->name, "actor") == 0)
      rc = mgSdf_refuseActor(doc, e, err);
    if (rc != 0) return -1;
  }
  if (!L->has_robot)
    return mgSdf_fail(doc, world, err,
                      "no robot: include one, e.g. <include><uri>model://tuktuk</uri></include>");
  if (!L->has_goal)
    return mgSdf_fail(doc, world, err,
                      "no goal: add a static model named 'goal' with a visual cylinder");
  return 0;
}

/* the obstacle containing p, or NULL */
static const mgGeom *obstacleAt(const mgWorld *w, const double p[3]) {
  for (int i = 0; i < w->nobstacles; i++)
    if (mgGeom_contains(&w->obstacles[i], p)) return &w->obstacles[i];
  return NULL;
}

/* points are taken at the height of the robot's first link (its chassis) at the start */
int mgWorld_check(const mgWorld *w, mgError *err) {
  double chassis[3];
  mgPose_apply(&w->start, w->robot.links[0].pose.pos, chassis);
  const mgGeom *o = obstacleAt(w, chassis);
  if (o)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s: the robot starts inside obstacle '%s/%s': every plan collides",
                       w->robot_at, o->model, o->name);
  double dx = w->start.pos[0] - w->goal[0], dy = w->start.pos[1] - w->goal[1];
  if (hypot(dx, dy) <= w->goal_tolerance_m)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s: the start lies within the goal tolerance (%g m): every plan reaches "
                       "the goal", w->goal_at, w->goal_tolerance_m);
  double goal[3] = {w->goal[0], w->goal[1], chassis[2]};
  o = obstacleAt(w, goal);
  if (o)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s: the goal lies inside obstacle '%s/%s': no plan can reach it",
                       w->goal_at, o->model, o->name);
  return 0;
}

static int loadDoc(const mgSdfDoc *doc, int record, mgWorld **out, mgError *err) {
  mgWorld *w = calloc(1, sizeof *w);
  if (!w) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  snprintf(w->path, sizeof w->path, "%s", doc->path);
  w->start = mgPose_identity();
  Loader L = {.w = w, .record = record};
  if ((record && noteFile(w, doc, err) != 0) || loadWorld(&L, doc, err) != 0) {
    mgWorld_free(w);
    return -1;
  }
  *out = w;
  return 0;
}

int mgWorld_load(const char *path, mgWorld **out, mgError *err) {
  mgSdfDoc doc;
  *out = NULL;
  if (mgSdf_read(path, &doc, err) != 0) return -1;
  int rc = loadDoc(&doc, 1, out, err);
  mgSdf_free(&doc);
  return rc;
}

int mgWorld_loadString(const char *xml, size_t len, const char *name, mgWorld **out,
                       mgError *err) {
  mgSdfDoc doc;
  *out = NULL;
  if (mgSdf_parse(xml, len, name, &doc, err) != 0) return -1;
  int rc = loadDoc(&doc, 0, out, err);
  mgSdf_free(&doc);
  return rc;
}

void mgWorld_free(mgWorld *world) {
  if (!world) return;
  free(world->obstacles);
  free(world->lights);
  for (int i = 0; i < world->nfiles; i++) free(world->files[i].path);
  free(world->files);
  mgRobot_free(&world->robot);
  free(world);
}

/* ---- another robot ---- */

/* the robot <model> of a parsed model file (the <sdf>'s first model, or the root) */
static xmlNode *modelOf(const mgSdfDoc *doc) {
  xmlNode *root = xmlDocGetRootElement(doc->doc);
  if (strcmp((const char *)root->name, "model") == 0) return root;
  return strcmp((const char *)root->name, "sdf") == 0 ? mgSdf_child(root, "model") : NULL;
}

int mgWorld_replaceRobot(mgWorld *w, const char *uri, mgError *err) {
  /* the URI is resolved as an <include> on the command line would be:
   * model:// on the model paths, file:// from the current directory */
  char xml[1200];
  const char *name = "--robot";
  if (strlen(uri) > 1000 || strpbrk(uri, "<>&\"'"))
    return mgError_set(err, MG_EXIT_INPUT, "%s: not a model URI (model://NAME or file://PATH)", name);
  int len = snprintf(xml, sizeof xml, "<include><uri>%s</uri></include>", uri);
  mgSdfDoc cmd, doc;
  if (mgSdf_parse(xml, (size_t)len, name, &cmd, err) != 0) return -1;
  char path[4096];
  xmlNode *inc = xmlDocGetRootElement(cmd.doc);
  mgSdfDoc config;
  int rc = mgSdf_findModel(&cmd, mgSdf_child(inc, "uri"), uri, path, sizeof path, &config, err);
  mgSdf_free(&cmd);
  /* the new robot's files join the world's list, so a batch redoes a run
   * whose robot was edited */
  if (rc != 0 || (config.path[0] && noteFile(w, &config, err) != 0) ||
      mgSdf_read(path, &doc, err) != 0)
    return -1;
  if (noteFile(w, &doc, err) != 0) {
    mgSdf_free(&doc);
    return -1;
  }
  xmlNode *model = modelOf(&doc);
  mgRobotModel robot;
  int is_static = 0;
  xmlNode *st = mgSdf_child(model, "static");
  if (!model)
    rc = mgSdf_fail(&doc, xmlDocGetRootElement(doc.doc), err, "no <model> in this file");
  else if (st && mgSdf_bool(&doc, st, &is_static, err) != 0)
    rc = -1;
  else if (is_static || !mgRobot_hasDrive(model))
    rc = mgSdf_fail(&doc, model, err, "model is not a robot: it needs a differential-drive "
                    "<plugin> and must not be <static>");
  else
    rc = mgRobot_parse(&doc, model, &robot, err);
  if (rc == 0) {
    mgRobot_free(&w->robot);
    w->robot = robot;
    where(&doc, model, w->robot_at, sizeof w->robot_at);
  }
  mgSdf_free(&doc);
  return rc;
}

static int setDriveParam(mgDrive *d, const char *key, double v, mgError *err) {
  int slot = 0;
  while (slot < d->nparams && strcmp(d->params[slot].key, key) != 0) slot++;
  if (slot == MG_DRIVE_PARAMS_MAX)
    return mgError_set(err, MG_EXIT_INPUT, "more than %d numeric drive parameters",
                       MG_DRIVE_PARAMS_MAX);
  if (slot == d->nparams) d->nparams++;
  snprintf(d->params[slot].key, MG_NAME_MAX, "%s", key);
  d->params[slot].value = v;
  return 0;
}

int mgWorld_calibrateDrive(mgWorld *w, double speed_mps, double yaw_rate_radps, mgError *err) {
  if (!(speed_mps > 0) || !(yaw_rate_radps > 0) || !isfinite(speed_mps) || !isfinite(yaw_rate_radps))
    return mgError_set(err, MG_EXIT_INPUT, "the calibration's speed %g m/s and turn rate %g rad/s "
                       "must be positive", speed_mps, yaw_rate_radps);
  if (setDriveParam(&w->robot.drive, MG_DRIVE_CAL_SPEED, speed_mps, err) != 0 ||
      setDriveParam(&w->robot.drive, MG_DRIVE_CAL_YAW_RATE, yaw_rate_radps, err) != 0)
    return -1;
  return 0;
}

/* ---- finding world files ---- */

int mgWorld_bundledDir(char *buf, size_t size) { return mgSdf_bundledDir(buf, size); }

static int tryPath(const char *dir, size_t dirlen, const char *name, char *path, size_t size) {
  char candidate[8192];
  if (dirlen > 4096 || (size_t)snprintf(candidate, sizeof candidate, "%.*s/%s", (int)dirlen, dir,
                                        name) >= size)
    return 0;
  if (access(candidate, F_OK) != 0) return 0;
  snprintf(path, size, "%s", candidate);
  return 1;
}

int mgWorld_open(const char *name, const char *robot, mgWorld **world, mgError *err) {
  char path[4096];
  *world = NULL;
  if (mgWorld_resolve(name, path, sizeof path, err) != 0 || mgWorld_load(path, world, err) != 0)
    return -1;
  if (robot && mgWorld_replaceRobot(*world, robot, err) != 0) {
    mgWorld_free(*world);
    *world = NULL;
    return -1;
  }
  return 0;
}

int mgWorld_resolve(const char *name, char *path, size_t path_size, mgError *err) {
  if (!name || !name[0]) return mgError_set(err, MG_EXIT_INPUT, "no world file given");
  if (access(name, F_OK) == 0) {
    if (strlen(name) >= path_size) return mgError_set(err, MG_EXIT_INPUT, "%s: path too long", name);
    snprintf(path, path_size, "%s", name);
    return 0;
  }
  char looked[700] = "the current directory";
  if (name[0] != '/') {
    const char *list = getenv("MICROGA_WORLD_PATH");
    while (list && *list) {
      size_t n = strcspn(list, ":");
      if (n > 0 && tryPath(list, n, name, path, path_size)) return 0;
      size_t used = strlen(looked);
      if (n > 0 && used + n + 8 < sizeof looked)
        snprintf(looked + used, sizeof looked - used, ", %.*s", (int)n, list);
      list += n;
      if (*list == ':') list++;
    }
    char bundled[4096];
    if (mgSdf_bundledDir(bundled, sizeof bundled) == 0) {
      if (tryPath(bundled, strlen(bundled), name, path, path_size)) return 0;
      size_t used = strlen(looked);
      snprintf(looked + used, sizeof looked - used, ", %s", bundled);
    }
  }
  return mgError_set(err, MG_EXIT_INPUT, "%s: world file not found (looked in %s)", name,
                     name[0] == '/' ? "that path" : looked);
}

/* ---- printing ---- */

/* rounds away float dust (1e-17 from a rotation) and the sign of -0 */
static double clean(double v) {
  double r = round(v * 1e9) / 1e9;
  return r == 0.0 ? 0.0 : r;
}

static void printShape(const mgGeom *g, FILE *fp) {
  switch (g->type) {
  case MG_SHAPE_BOX:
    fprintf(fp, "box size %g %g %g", clean(g->size[0]), clean(g->size[1]), clean(g->size[2]));
    break;
  case MG_SHAPE_CYLINDER:
    fprintf(fp, "cylinder radius %g length %g", clean(g->radius), clean(g->length));
    break;
  case MG_SHAPE_SPHERE:
    fprintf(fp, "sphere radius %g", clean(g->radius));
    break;
  case MG_SHAPE_PLANE:
    fprintf(fp, "plane normal %g %g %g", clean(g->normal[0]), clean(g->normal[1]),
            clean(g->normal[2]));
    break;
  }
}

static void printPose(const mgPose *p, FILE *fp) {
  double rpy[3];
  mgPose_rpy(p, rpy);
  fprintf(fp, "at %g %g %g rpy %g %g %g", clean(p->pos[0]), clean(p->pos[1]), clean(p->pos[2]),
          clean(rpy[0]), clean(rpy[1]), clean(rpy[2]));
}

void mgWorld_print(const mgWorld *w, FILE *fp) {
  const mgPhysics *ph = &w->physics;
  fprintf(fp, "world %s (%s)\n", w->name, w->path);
  fprintf(fp, "physics step %g s, solver %s, iters %d, gravity %g %g %g m/s^2\n", ph->step_s,
          ph->solver == MG_SOLVER_QUICK ? "quick" : "world", ph->iters, clean(ph->gravity[0]),
          clean(ph->gravity[1]), clean(ph->gravity[2]));
  if (w->has_ground) {
    fprintf(fp, "ground %s/%s ", w->ground.model, w->ground.name);
    printShape(&w->ground, fp);
    fputc(' ', fp);
    printPose(&w->ground.pose, fp);
    fputc('\n', fp);
  } else {
    fprintf(fp, "ground none\n");
  }
  fprintf(fp, "obstacles %d\n", w->nobstacles);
  for (int i = 0; i < w->nobstacles; i++) {
    const mgGeom *g = &w->obstacles[i];
    fprintf(fp, "obstacle %s/%s ", g->model, g->name);
    printShape(g, fp);
    fputc(' ', fp);
    printPose(&g->pose, fp);
    fputc('\n', fp);
  }
  const double *s = w->start_xyzrpy;
  fprintf(fp, "start %g %g %g rpy %g %g %g\n", clean(s[0]), clean(s[1]), clean(s[2]), clean(s[3]),
          clean(s[4]), clean(s[5]));
  for (int i = 0; i < w->nlights; i++) fprintf(fp, "light %s\n", w->lights[i]);
  fprintf(fp, "goal %g %g tolerance %g m\n", clean(w->goal[0]), clean(w->goal[1]),
          clean(w->goal_tolerance_m));
  const mgRobotModel *r = &w->robot;
  double mass = 0.0;
  int ngeoms = 0;
  for (int i = 0; i < r->nlinks; i++) mass += r->links[i].mass_kg, ngeoms += r->links[i].ngeoms;
  fprintf(fp, "robot %s: %d links, %d joints, %d collisions, mass %g kg, bounding radius %.4f m (%s)\n",
          r->name, r->nlinks, r->njoints, ngeoms, clean(mass), r->bounding_radius_m, r->path);
  for (int i = 0; i < r->nlinks; i++) {
    const mgLink *l = &r->links[i];
    fprintf(fp, "robot link %s mass %g kg, %d collisions, ", l->name, clean(l->mass_kg), l->ngeoms);
    printPose(&l->pose, fp);
    fputc('\n', fp);
  }
  for (int i = 0; i < r->njoints; i++) {
    const mgJoint *j = &r->joints[i];
    if (j->type == MG_JOINT_BALL)
      fprintf(fp, "robot joint %s %s -> %s ball\n", j->name, j->parent, j->child);
    else
      fprintf(fp, "robot joint %s %s -> %s axis %g %g %g\n", j->name, j->parent, j->child,
              clean(j->axis[0]), clean(j->axis[1]), clean(j->axis[2]));
  }
  if (r->nwelded)
    fprintf(fp, "robot welded %d link%s to %s parent%s (fixed joints)\n", r->nwelded,
            r->nwelded == 1 ? "" : "s", r->nwelded == 1 ? "its" : "their", r->nwelded == 1 ? "" : "s");
  for (int i = 0; i < r->nsensors; i++) {
    const mgSensor *s = &r->sensors[i];
    if (strcmp(s->type, "plugin") == 0)
      fprintf(fp, "robot plugin %s (%s): recorded, not simulated\n", s->name, s->plugin);
    else
      fprintf(fp, "robot sensor %s type %s on link %s%s%s%s: recorded, not simulated\n", s->name,
              s->type, s->link, s->plugin[0] ? " (plugin " : "", s->plugin, s->plugin[0] ? ")" : "");
  }
  fprintf(fp, "robot drive left %s right %s, %d parameters\n", r->drive.left_joint,
          r->drive.right_joint, r->drive.nparams);
  for (int i = 0; i < r->drive.nparams; i++)
    fprintf(fp, "robot drive %s %g\n", r->drive.params[i].key, r->drive.params[i].value);
}

void mgWorld_printWarnings(const mgWorld *w, FILE *fp) {
  for (int i = 0; i < w->robot.nwarnings; i++)
    fprintf(fp, "microga: warning: %s\n", w->robot.warnings[i]);
}
