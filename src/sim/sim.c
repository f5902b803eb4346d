/* ODE simulation of the robot running a plan (see include/microga/sim.h).
 *
 * One run builds everything from the immutable mgWorld and tears it down:
 *
 *   mgWorld (const) ──build──> mgSimData: ODE world, two collision spaces
 *                                 static space: ground plane + obstacles
 *                                 robot space:  one geom per robot collision,
 *                                               attached to its link's body
 *                              bodies: one per link, body frame = COM frame
 *                              hinges: one per revolute joint; the drive's
 *                                      two have velocity motors
 *                              balls: one per ball joint (casters); fixed
 *                                      joints were welded by the loader
 *
 *   per step: sense (axle midpoint, heading) -> drive primitive -> hinge
 *   speeds -> robot-vs-static collision (dSpaceCollide2, or the static
 *   index below when the static side is the larger) -> dWorldStep
 *
 * Contacts: a robot geom touches a static geom when their collide_bitmasks
 * share a bit of that static geom's layer (the drive plugin's groundBitmask
 * for the ground, obstacleBitmask for obstacles), so the wheel spheres roll
 * on the ground and the true-width wheel cylinders meet the walls. A
 * contact's friction is the smaller <mu> of its two collisions' <surface>,
 * the solver's ERP, CFM and contact limits come from the world's
 * <physics><ode><constraints> (defaults in world.h). The first
 * robot-obstacle contact is recorded with the robot's pose at that moment;
 * in optimiser mode (stop_at_contact) the run ends there, before the step.
 *
 * ODE keeps process-wide collider tables: each run calls dInitODE2 and
 * dCloseODE itself, so nothing outlives a run and runs do not depend on
 * each other. microga runs simulations from one thread per process. */
#include "microga/sim.h"

#include <math.h>
#include <ode/ode.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drive.h"
#include "snapshot.h"

#define MG_SIM_CONTACTS_PER_PAIR 8
#define MG_SIM_TIPPED_RAD (45.0 * MG_PI / 180.0)

typedef enum mgPartKind { MG_PART_ROBOT, MG_PART_GROUND, MG_PART_OBSTACLE } mgPartKind;

/* what a geom is, stored as its ODE user data */
typedef struct mgGeomTag {
  mgPartKind kind;
  unsigned mask; /* collide_bitmask */
  double mu;     /* the surface's Coulomb friction */
  int skip;      /* robot geoms: 0, or the static kind it never touches (wheel tyres) */
} mgGeomTag;

/* The static geoms in the order dSpaceCollide2 visits them, and a uniform
 * XY grid of their AABBs; see collideStatic. */
typedef struct mgStaticIndex {
  int n;               /* static geoms; 0: no index, dSpaceCollide2 is used */
  dGeomID *geom;       /* in static_space's iteration order */
  dReal (*aabb)[6];    /* ODE's AABB of each (they never move) */
  double x0, y0;       /* grid origin (m) */
  double inv_cell;     /* 1 / cell side (1/m) */
  int nx, ny;          /* cells along x and y */
  int *cell_start;     /* nx * ny + 1 offsets into cell_item */
  int *cell_item;      /* geom indices of each cell, ascending */
  int nalways;
  int *always;         /* ascending indices of geoms in no cell (planes, huge boxes) */
  unsigned *seen;      /* per geom: the query stamp that last took it */
  unsigned stamp;
  int *cand;           /* one query's candidates, n capacity */
  int nrobot;          /* robot geoms, and per step their IDs and AABBs */
  dGeomID *rgeom;
  dReal (*raabb)[6];
} mgStaticIndex;

/* the mutable side of one run (the world model stays const) */
typedef struct mgSimData {
  const mgWorld *model;
  const mgDriveDef *drive;
  dWorldID world;
  dSpaceID robot_space, static_space;
  dJointGroupID contact_group;
  int nbodies;
  dBodyID *bodies;     /* one per robot link */
  int ntags;
  mgGeomTag *tags;     /* one per geom, robot and static */
  dJointID hinge[2];   /* left, right drive hinges */
  dBodyID wheel[2];    /* their wheel bodies */
  dBodyID canonical;   /* the first link's body: it carries the model frame */
  mgPose model_in_body;/* model frame in the canonical body's frame */
  int touching;        /* a robot-obstacle contact in this step's collision pass */
  mgStaticIndex index;
} mgSimData;

/* ------------------------------------------------- ODE <-> mgPose frames */

static void toOde(const double r[9], dMatrix3 R) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) R[4 * i + j] = r[3 * i + j];
    R[4 * i + 3] = 0;
  }
}

static mgPose bodyPose(dBodyID b) {
  mgPose p;
  const dReal *pos = dBodyGetPosition(b), *R = dBodyGetRotation(b);
  for (int i = 0; i < 3; i++) {
    p.pos[i] = pos[i];
    for (int j = 0; j < 3; j++) p.rot[3 * i + j] = R[4 * i + j];
  }
  return p;
}

/* ---------------------------------------------------------------- build */

static mgGeomTag *newTag(mgSimData *sd, mgPartKind kind, const mgGeom *g) {
  mgGeomTag *t = &sd->tags[sd->ntags++];
  t->kind = kind;
  t->mask = g->collide_bitmask;
  t->mu = g->mu;
  t->skip = 0;
  return t;
}

/* A drive wheel's cylinder that touches the ground meets it as a sphere of
 * its radius, and only walls as the cylinder: a rigid cylinder stands on
 * the two ends of its tread, and turning in place makes one of them slip
 * against the ground's friction (a Gazebo model's mu of 100 locks the
 * pivot). The sphere's single contact is where a tyre's patch would be.
 * The Tuk-Tuk model does this itself with collide_bitmasks, so its rims
 * never touch the ground and get no sphere. */
static int isRollingTyre(const mgSimData *sd, const mgGeom *g, int wheel_link) {
  return wheel_link && g->type == MG_SHAPE_CYLINDER && (g->collide_bitmask & sd->drive->ground_layer);
}

/* how many tyre spheres buildRobot adds */
static int tyreCount(const mgWorld *w, const mgDriveDef *drive) {
  const mgRobotModel *r = &w->robot;
  int n = 0;
  for (int k = 0; k < r->njoints; k++) {
    if (strcmp(r->joints[k].name, r->drive.left_joint) != 0 &&
        strcmp(r->joints[k].name, r->drive.right_joint) != 0)
      continue;
    for (int i = 0; i < r->nlinks; i++) {
      if (strcmp(r->links[i].name, r->joints[k].child) != 0) continue;
      for (int g = 0; g < r->links[i].ngeoms; g++)
        n += r->links[i].geoms[g].type == MG_SHAPE_CYLINDER &&
             (r->links[i].geoms[g].collide_bitmask & drive->ground_layer);
    }
  }
  return n;
}

/* an ODE geom for g in space (not placed yet); NULL for a plane, made by the caller */
static dGeomID makeShape(dSpaceID space, const mgGeom *g) {
  switch (g->type) {
    case MG_SHAPE_BOX: return dCreateBox(space, g->size[0], g->size[1], g->size[2]);
    case MG_SHAPE_CYLINDER: return dCreateCylinder(space, g->radius, g->length);
    case MG_SHAPE_SPHERE: return dCreateSphere(space, g->radius);
    case MG_SHAPE_PLANE: break;
  }
  return NULL;
}

static void addStatic(mgSimData *sd, const mgGeom *g, mgPartKind kind) {
  dGeomID geom;
  if (g->type == MG_SHAPE_PLANE) {
    double n[3];
    mgPose_rotate(&g->pose, g->normal, n);
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int i = 0; i < 3; i++) n[i] /= len;
    geom = dCreatePlane(sd->static_space, n[0], n[1], n[2],
                        n[0] * g->pose.pos[0] + n[1] * g->pose.pos[1] + n[2] * g->pose.pos[2]);
  } else {
    dMatrix3 R = {0}; /* every element is set by toOde */
    geom = makeShape(sd->static_space, g);
    toOde(g->pose.rot, R);
    dGeomSetPosition(geom, g->pose.pos[0], g->pose.pos[1], g->pose.pos[2]);
    dGeomSetRotation(geom, R);
  }
  dGeomSetData(geom, newTag(sd, kind, g));
}

static int linkIndex(const mgRobotModel *r, const char *name) {
  for (int i = 0; i < r->nlinks; i++)
    if (strcmp(r->links[i].name, name) == 0) return i;
  return -1;
}

static int jointIndex(const mgRobotModel *r, const char *name) {
  for (int i = 0; i < r->njoints; i++)
    if (strcmp(r->joints[i].name, name) == 0) return i;
  return -1;
}

static int buildRobot(mgSimData *sd, mgError *err) {
  const mgRobotModel *r = &sd->model->robot;
  const mgPose *start = &sd->model->start;
  if (r->nlinks < 1) return mgError_set(err, MG_EXIT_INPUT, "%s: robot has no links", r->path);
  int drive_joint[2] = {jointIndex(r, sd->model->robot.drive.left_joint),
                        jointIndex(r, sd->model->robot.drive.right_joint)};
  for (int k = 0; k < 2; k++)
    if (drive_joint[k] < 0)
      return mgError_set(err, MG_EXIT_INPUT, "%s: drive plugin joint '%s' is not a joint of the model",
                         r->path, k ? r->drive.right_joint : r->drive.left_joint);

  int wheel_link[2] = {linkIndex(r, r->joints[drive_joint[0]].child),
                       linkIndex(r, r->joints[drive_joint[1]].child)};
  for (int i = 0; i < r->nlinks; i++) {
    const mgLink *l = &r->links[i];
    int on_wheel = i == wheel_link[0] || i == wheel_link[1];
    dMass m;
    /* checked here, because ODE complains on stderr about what it rejects */
    if (!mgLink_massPhysical(l))
      return mgError_set(err, MG_EXIT_INPUT, "%s: link '%s': mass and inertia are not physical",
                         r->path, l->name);
    dMassSetParameters(&m, l->mass_kg, 0, 0, 0, l->inertia[0], l->inertia[3], l->inertia[5],
                       l->inertia[1], l->inertia[2], l->inertia[4]);
    mgPose link_w = mgPose_compose(start, &l->pose);
    mgPose com_w = mgPose_compose(&link_w, &l->inertial_pose);
    dMatrix3 R = {0}; /* every element is set by toOde */
    dBodyID b = dBodyCreate(sd->world);
    dBodySetMass(b, &m);
    dBodySetPosition(b, com_w.pos[0], com_w.pos[1], com_w.pos[2]);
    toOde(com_w.rot, R);
    dBodySetRotation(b, R);
    sd->bodies[i] = b;
    if (i == 0) {
      mgPose com_model = mgPose_compose(&l->pose, &l->inertial_pose);
      sd->canonical = b;
      sd->model_in_body = mgPose_inverse(&com_model);
    }
    mgPose body_from_link = mgPose_inverse(&l->inertial_pose);
    for (int g = 0; g < l->ngeoms; g++) {
      const mgGeom *geom = &l->geoms[g];
      if (geom->type == MG_SHAPE_PLANE)
        return mgError_set(err, MG_EXIT_INPUT, "%s:%d: a robot link cannot have plane geometry",
                           r->path, geom->line);
      dGeomID gid = makeShape(sd->robot_space, geom);
      mgPose off = mgPose_compose(&body_from_link, &geom->pose);
      dGeomSetBody(gid, b);
      dGeomSetOffsetPosition(gid, off.pos[0], off.pos[1], off.pos[2]);
      toOde(off.rot, R);
      dGeomSetOffsetRotation(gid, R);
      mgGeomTag *tag = newTag(sd, MG_PART_ROBOT, geom);
      dGeomSetData(gid, tag);
      if (isRollingTyre(sd, geom, on_wheel)) {
        tag->skip = MG_PART_GROUND;
        dGeomID tyre = dCreateSphere(sd->robot_space, geom->radius);
        dGeomSetBody(tyre, b);
        dGeomSetOffsetPosition(tyre, off.pos[0], off.pos[1], off.pos[2]);
        mgGeomTag *t = newTag(sd, MG_PART_ROBOT, geom);
        t->skip = MG_PART_OBSTACLE;
        dGeomSetData(tyre, t);
      }
    }
  }

  for (int j = 0; j < r->njoints; j++) {
    const mgJoint *jt = &r->joints[j];
    int parent = linkIndex(r, jt->parent), child = linkIndex(r, jt->child);
    if (parent < 0 || child < 0 || parent == child)
      return mgError_set(err, MG_EXIT_INPUT, "%s: joint '%s' does not join two links of the model",
                         r->path, jt->name);
    mgPose child_w = mgPose_compose(start, &r->links[child].pose);
    mgPose frame_w = mgPose_compose(&child_w, &jt->pose);
    if (jt->type == MG_JOINT_BALL) { /* a caster: free to turn every way about its anchor */
      dJointID b = dJointCreateBall(sd->world, 0);
      dJointAttach(b, sd->bodies[child], sd->bodies[parent]);
      dJointSetBallAnchor(b, frame_w.pos[0], frame_w.pos[1], frame_w.pos[2]);
      continue;
    }
    double axis[3];
    mgPose_rotate(&frame_w, jt->axis, axis);
    dJointID h = dJointCreateHinge(sd->world, 0);
    dJointAttach(h, sd->bodies[child], sd->bodies[parent]);
    dJointSetHingeAnchor(h, frame_w.pos[0], frame_w.pos[1], frame_w.pos[2]);
    dJointSetHingeAxis(h, axis[0], axis[1], axis[2]);
    for (int k = 0; k < 2; k++) {
      if (j != drive_joint[k]) continue;
      sd->hinge[k] = h;
      sd->wheel[k] = sd->bodies[child];
      dJointSetHingeParam(h, dParamFMax, sd->drive->torque_nm);
      dJointSetHingeParam(h, dParamVel, 0);
    }
  }
  if (drive_joint[0] == drive_joint[1])
    return mgError_set(err, MG_EXIT_INPUT, "%s: leftJoint and rightJoint are the same joint", r->path);
  return 0;
}

/* ------------------------------------------------------- static index
 *
 * ODE's dSpaceCollide2 on two simple spaces loops over the one with fewer
 * geoms outside (collision_space.cpp). With fewer robot geoms than static
 * ones, for each robot geom in the robot space's order it passes each
 * static geom in the static space's order to collideAABBs, which calls the
 * near callback when their AABBs overlap (the same-body, category/collide
 * bits and AABBTest checks always pass here: static geoms have no body, no
 * bits are set, and only user geoms override AABBTest). That is a test of
 * every static geom every step. The index yields a superset of the static
 * geoms whose AABB overlaps the robot's from a grid, and collideStatic runs
 * the same loops over it in the same order, so the same pairs reach the
 * callback in the same order and the contacts (the solver's rows) are
 * unchanged. The other case (static side not larger, as in obstacle1) is
 * left to dSpaceCollide2. */

#define MG_INDEX_SPAN_MAX 64 /* cells a geom may cover before it is tested every step */

static int finiteXY(const dReal b[6]) {
  return isfinite(b[0]) && isfinite(b[1]) && isfinite(b[2]) && isfinite(b[3]);
}

/* the grid cell of coordinate v along an axis of n cells from origin o;
 * monotone in v, so overlapping intervals map to overlapping cell ranges */
static int cellOf(double v, double o, double inv_cell, int n) {
  double f = floor((v - o) * inv_cell);
  if (!(f >= 0)) return 0;
  if (f >= n - 1) return n - 1;
  return (int)f;
}

/* the cell rectangle of b: 0, or -1 when it covers more than MG_INDEX_SPAN_MAX cells */
static int cellRange(const mgStaticIndex *ix, const dReal b[6], int r[4]) {
  r[0] = cellOf(b[0], ix->x0, ix->inv_cell, ix->nx);
  r[1] = cellOf(b[1], ix->x0, ix->inv_cell, ix->nx);
  r[2] = cellOf(b[2], ix->y0, ix->inv_cell, ix->ny);
  r[3] = cellOf(b[3], ix->y0, ix->inv_cell, ix->ny);
  return (double)(r[1] - r[0] + 1) * (r[3] - r[2] + 1) > MG_INDEX_SPAN_MAX ? -1 : 0;
}

static void freeIndex(mgStaticIndex *ix) {
  free(ix->geom);
  free(ix->aabb);
  free(ix->cell_start);
  free(ix->cell_item);
  free(ix->always);
  free(ix->seen);
  free(ix->cand);
  free(ix->rgeom);
  free(ix->raabb);
  memset(ix, 0, sizeof *ix);
}

/* builds sd->index over the static space when it holds more geoms than the
 * robot space; -1 when out of memory */
static int buildIndex(mgSimData *sd) {
  mgStaticIndex *ix = &sd->index;
  int n = dSpaceGetNumGeoms(sd->static_space);
  int nr = dSpaceGetNumGeoms(sd->robot_space);
  memset(ix, 0, sizeof *ix);
  if (n <= nr) return 0;
  ix->nrobot = nr;
  ix->rgeom = malloc(sizeof *ix->rgeom * (size_t)(nr > 0 ? nr : 1));
  ix->raabb = malloc(sizeof *ix->raabb * (size_t)(nr > 0 ? nr : 1));
  if (!ix->rgeom || !ix->raabb) goto oom;
  ix->geom = malloc(sizeof *ix->geom * (size_t)n);
  ix->aabb = malloc(sizeof *ix->aabb * (size_t)n);
  ix->always = malloc(sizeof *ix->always * (size_t)n);
  ix->seen = calloc((size_t)n, sizeof *ix->seen);
  ix->cand = malloc(sizeof *ix->cand * (size_t)n);
  if (!ix->geom || !ix->aabb || !ix->always || !ix->seen || !ix->cand) goto oom;
  double bx0 = INFINITY, bx1 = -INFINITY, by0 = INFINITY, by1 = -INFINITY;
  int nfinite = 0;
  for (int i = 0; i < n; i++) {
    ix->geom[i] = dSpaceGetGeom(sd->static_space, i);
    dGeomGetAABB(ix->geom[i], ix->aabb[i]);
    const dReal *b = ix->aabb[i];
    if (!finiteXY(b)) continue;
    nfinite++;
    bx0 = fmin(bx0, b[0]), bx1 = fmax(bx1, b[1]);
    by0 = fmin(by0, b[2]), by1 = fmax(by1, b[3]);
  }
  /* about one cell per geom over their bounding rectangle (or line) */
  double w = nfinite ? bx1 - bx0 : 0, h = nfinite ? by1 - by0 : 0;
  double cell = w * h > 0 ? sqrt(w * h / nfinite) : fmax(w, h) / (nfinite > 0 ? nfinite : 1);
  if (!(cell > 0)) cell = 1.0;
  double nxf = ceil(w / cell), nyf = ceil(h / cell);
  while (nxf * nyf > 4.0 * n + 16) cell *= 2, nxf = ceil(w / cell), nyf = ceil(h / cell);
  ix->x0 = nfinite ? bx0 : 0;
  ix->y0 = nfinite ? by0 : 0;
  ix->inv_cell = 1.0 / cell;
  ix->nx = nxf >= 1 ? (int)nxf : 1;
  ix->ny = nyf >= 1 ? (int)nyf : 1;
  size_t ncells = (size_t)ix->nx * (size_t)ix->ny;
  ix->cell_start = calloc(ncells + 1, sizeof *ix->cell_start);
  if (!ix->cell_start) goto oom;
  /* two passes: count per cell, then fill in ascending geom order */
  size_t items = 0;
  for (int i = 0; i < n; i++) {
    int r[4];
    if (!finiteXY(ix->aabb[i]) || cellRange(ix, ix->aabb[i], r) != 0) continue;
    for (int y = r[2]; y <= r[3]; y++)
      for (int x = r[0]; x <= r[1]; x++) ix->cell_start[(size_t)y * ix->nx + x + 1]++;
    items += (size_t)(r[1] - r[0] + 1) * (size_t)(r[3] - r[2] + 1);
  }
  for (size_t c = 0; c < ncells; c++) ix->cell_start[c + 1] += ix->cell_start[c];
  ix->cell_item = malloc(sizeof *ix->cell_item * (items > 0 ? items : 1));
  int *fill = malloc(sizeof *fill * ncells);
  if (!ix->cell_item || !fill) {
    free(fill);
    goto oom;
  }
  memcpy(fill, ix->cell_start, sizeof *fill * ncells);
  for (int i = 0; i < n; i++) {
    int r[4];
    if (!finiteXY(ix->aabb[i]) || cellRange(ix, ix->aabb[i], r) != 0) {
      ix->always[ix->nalways++] = i;
      continue;
    }
    for (int y = r[2]; y <= r[3]; y++)
      for (int x = r[0]; x <= r[1]; x++) ix->cell_item[fill[(size_t)y * ix->nx + x]++] = i;
  }
  free(fill);
  ix->n = n;
  return 0;
oom:
  freeIndex(ix);
  return -1;
}

static void destroySim(mgSimData *sd) {
  if (sd->contact_group) dJointGroupDestroy(sd->contact_group);
  if (sd->robot_space) dSpaceDestroy(sd->robot_space);
  if (sd->static_space) dSpaceDestroy(sd->static_space);
  if (sd->world) dWorldDestroy(sd->world);
  free(sd->bodies);
  free(sd->tags);
  freeIndex(&sd->index);
  memset(sd, 0, sizeof *sd);
}

static int buildSim(mgSimData *sd, const mgWorld *w, const mgDriveDef *drive, mgError *err) {
  memset(sd, 0, sizeof *sd);
  sd->model = w;
  sd->drive = drive;
  int ngeoms = w->nobstacles + 1 + tyreCount(w, drive);
  for (int i = 0; i < w->robot.nlinks; i++) ngeoms += w->robot.links[i].ngeoms;
  sd->bodies = calloc((size_t)(w->robot.nlinks > 0 ? w->robot.nlinks : 1), sizeof *sd->bodies);
  sd->tags = calloc((size_t)ngeoms, sizeof *sd->tags);
  if (!sd->bodies || !sd->tags) {
    destroySim(sd);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  }
  sd->world = dWorldCreate();
  dWorldSetGravity(sd->world, w->physics.gravity[0], w->physics.gravity[1], w->physics.gravity[2]);
  dWorldSetERP(sd->world, w->physics.erp);
  dWorldSetCFM(sd->world, w->physics.cfm);
  dWorldSetContactSurfaceLayer(sd->world, w->physics.contact_surface_layer_m);
  dWorldSetContactMaxCorrectingVel(sd->world, w->physics.contact_max_correcting_mps);
  if (w->physics.solver == MG_SOLVER_QUICK)
    dWorldSetQuickStepNumIterations(sd->world, w->physics.iters > 0 ? w->physics.iters : MG_DEFAULT_ITERS);
  /* a handful of geoms a side: simple spaces beat hashing */
  sd->robot_space = dSimpleSpaceCreate(0);
  sd->static_space = dSimpleSpaceCreate(0);
  sd->contact_group = dJointGroupCreate(0);
  if (w->has_ground) addStatic(sd, &w->ground, MG_PART_GROUND);
  for (int i = 0; i < w->nobstacles; i++) addStatic(sd, &w->obstacles[i], MG_PART_OBSTACLE);
  if (buildRobot(sd, err) != 0) {
    destroySim(sd);
    return -1;
  }
  if (buildIndex(sd) != 0) {
    destroySim(sd);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  }
  return 0;
}

/* ------------------------------------------------------------- per step */

static void nearCallback(void *data, dGeomID a, dGeomID b) {
  mgSimData *sd = data;
  const mgGeomTag *ta = dGeomGetData(a), *tb = dGeomGetData(b);
  if (ta->kind != MG_PART_ROBOT) {
    dGeomID g = a;
    const mgGeomTag *t = ta;
    a = b, ta = tb, b = g, tb = t;
  }
  if (ta->kind != MG_PART_ROBOT || tb->kind == MG_PART_ROBOT) return;
  if (ta->skip && (int)tb->kind == ta->skip) return;
  unsigned layer = tb->kind == MG_PART_GROUND ? sd->drive->ground_layer : sd->drive->obstacle_layer;
  if (!(ta->mask & tb->mask & layer)) return;
  dContactGeom cg[MG_SIM_CONTACTS_PER_PAIR];
  int n = dCollide(a, b, MG_SIM_CONTACTS_PER_PAIR, cg, sizeof cg[0]);
  if (n <= 0) return;
  double mu = fmin(ta->mu, tb->mu); /* Gazebo's ODE takes the smaller */
  if (tb->kind == MG_PART_OBSTACLE) sd->touching = 1;
  for (int i = 0; i < n; i++) {
    dContact c;
    memset(&c, 0, sizeof c);
    c.surface.mode = dContactApprox1;
    c.surface.mu = mu;
    c.geom = cg[i];
    dJointID j = dJointCreateContact(sd->world, sd->contact_group, &c);
    dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
  }
}

/* collideAABBs' test, b1 the static geom's AABB, b2 the robot's */
static int disjoint(const dReal b1[6], const dReal b2[6]) {
  return b1[0] > b2[1] || b1[1] < b2[0] || b1[2] > b2[3] || b1[3] < b2[2] || b1[4] > b2[5] ||
         b1[5] < b2[4];
}

static int ascending(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

/* the robot-vs-static pass of one step: what dSpaceCollide2(robot_space,
 * static_space) does, over the index's candidates when there is an index */
static void collideStatic(mgSimData *sd) {
  mgStaticIndex *ix = &sd->index;
  if (ix->n == 0) {
    dSpaceCollide2((dGeomID)sd->robot_space, (dGeomID)sd->static_space, sd, nearCallback);
    return;
  }
  dReal u[6] = {INFINITY, -INFINITY, INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (int i = 0; i < ix->nrobot; i++) {
    ix->rgeom[i] = dSpaceGetGeom(sd->robot_space, i);
    dGeomGetAABB(ix->rgeom[i], ix->raabb[i]);
    for (int k = 0; k < 6; k += 2) {
      u[k] = fmin(u[k], ix->raabb[i][k]);
      u[k + 1] = fmax(u[k + 1], ix->raabb[i][k + 1]);
    }
  }
  int nc = 0;
  if (!finiteXY(u)) { /* cannot happen for finite shapes; every geom then */
    for (int k = 0; k < ix->n; k++) ix->cand[nc++] = k;
  } else {
    if (++ix->stamp == 0) { /* wrapped: forget old stamps */
      memset(ix->seen, 0, sizeof *ix->seen * (size_t)ix->n);
      ix->stamp = 1;
    }
    int x0 = cellOf(u[0], ix->x0, ix->inv_cell, ix->nx), x1 = cellOf(u[1], ix->x0, ix->inv_cell, ix->nx);
    int y0 = cellOf(u[2], ix->y0, ix->inv_cell, ix->ny), y1 = cellOf(u[3], ix->y0, ix->inv_cell, ix->ny);
    for (int y = y0; y <= y1; y++)
      for (int x = x0; x <= x1; x++) {
        size_t c = (size_t)y * ix->nx + x;
        for (int j = ix->cell_start[c]; j < ix->cell_start[c + 1]; j++) {
          int k = ix->cell_item[j];
          if (ix->seen[k] == ix->stamp) continue;
          ix->seen[k] = ix->stamp;
          /* apart from the robot's AABB: apart from each of its geoms' */
          if (!disjoint(ix->aabb[k], u)) ix->cand[nc++] = k;
        }
      }
    for (int j = 0; j < ix->nalways; j++)
      if (!disjoint(ix->aabb[ix->always[j]], u)) ix->cand[nc++] = ix->always[j];
    qsort(ix->cand, (size_t)nc, sizeof *ix->cand, ascending);
  }
  /* dSpaceCollide2's loops and collideAABBs' test, g1 static, g2 robot */
  for (int i = 0; i < ix->nrobot; i++) {
    const dReal *b2 = ix->raabb[i];
    for (int j = 0; j < nc; j++) {
      if (disjoint(ix->aabb[ix->cand[j]], b2)) continue;
      nearCallback(sd, ix->rgeom[i], ix->geom[ix->cand[j]]);
    }
  }
}

static mgPose modelPose(const mgSimData *sd) {
  mgPose b = bodyPose(sd->canonical);
  return mgPose_compose(&b, &sd->model_in_body);
}

static void sense(const mgSimData *sd, mgDriveSense *s) {
  dVector3 l, r, vl, vr;
  dJointGetHingeAnchor(sd->hinge[0], l);
  dJointGetHingeAnchor(sd->hinge[1], r);
  dBodyGetPointVel(sd->wheel[0], l[0], l[1], l[2], vl);
  dBodyGetPointVel(sd->wheel[1], r[0], r[1], r[2], vr);
  s->axle[0] = (l[0] + r[0]) / 2;
  s->axle[1] = (l[1] + r[1]) / 2;
  /* forward = the axle (right -> left) turned clockwise: pitching does not change it */
  double ax = l[0] - r[0], ay = l[1] - r[1];
  s->yaw_rad = atan2(-ax, ay);
  s->speed_mps = ((vl[0] + vr[0]) * cos(s->yaw_rad) + (vl[1] + vr[1]) * sin(s->yaw_rad)) / 2;
  s->yaw_rate_radps = dBodyGetAngularVel(sd->canonical)[2];
}

static void poseRecord(const mgSimData *sd, double t, int contact, mgLogRecord *rec) {
  mgPose p = modelPose(sd);
  rec->t_s = t;
  memcpy(rec->pos, p.pos, sizeof rec->pos);
  mgPose_rpy(&p, rec->rpy);
  rec->contact = contact;
}

/* "turn 10; advance 20; ..." for the log header, cut with "..." when too long */
static void planText(const mgPlan *plan, char *buf, size_t size) {
  size_t at = 0;
  buf[0] = '\0';
  for (int i = 0; i < plan->n; i++) {
    char one[64];
    int n = snprintf(one, sizeof one, "%s%s %.17g", i ? "; " : "",
                     plan->cmd[i].type == MG_CMD_TURN ? "turn" : "advance", plan->cmd[i].value);
    if (at + (size_t)n + 4 >= size) {
      snprintf(buf + at, size - at, "...");
      return;
    }
    memcpy(buf + at, one, (size_t)n + 1);
    at += (size_t)n;
  }
}

/* ODE's messages as ODE prints them, minus its LCP solver's pivot reports */
static void odeMessage(int errnum, const char *msg, va_list ap) {
  if (errnum == d_ERR_LCP) return;
  fprintf(stderr, "\nODE Message %d: ", errnum);
  vfprintf(stderr, msg, ap);
  fprintf(stderr, "\n");
}

mgSimDef mgSim_defaultDef(void) {
  mgSimDef d = {.step_s = 0.0, .stop_at_contact = 0, .record_period = 10};
  return d;
}

static mgSimView simView(const mgSimData *sd) {
  mgSimView v = {sd->robot_space, sd->model->robot.nlinks, sd->bodies, {sd->hinge[0], sd->hinge[1]}};
  return v;
}

/* hands the state after the plan's first c commands to px->save */
static void saveSnapshot(const mgSimData *sd, mgSimPrefix *px, int c, long steps, int was_touching,
                         int stopped, const mgDriveState *st, const mgSimResult *res) {
  mgSimProgress p = {c, steps, was_touching, stopped, *st, res->collided, res->contact_t_s,
                     {res->contact_pos[0], res->contact_pos[1], res->contact_pos[2]}};
  mgSimView v = simView(sd);
  unsigned char buf[MG_SNAPSHOT_MAX_BYTES];
  size_t size = mgSnapshot_capture(&v, &p, buf, sizeof buf);
  if (size > 0) px->save(px->user, c, buf, size);
}

/* the stepping loop over the plan, on a built simulation; from the state
 * of a snapshot when from is not NULL, with snapshots to px->save */
static int runPlan(mgSimData *sd, const mgPlan *plan, const mgSimDef *def, double dt,
                   mgStatelogWriter *log, const mgSimProgress *from, mgSimPrefix *px,
                   mgSimResult *res, mgError *err) {
  int period = def->record_period >= 1 ? def->record_period : 1;
  long steps = from ? from->steps : 0;
  double t = steps * dt;
  int was_touching = from ? from->was_touching : 0, stop = 0, recorded_last = 1;
  mgLogRecord rec;
  if (log) {
    poseRecord(sd, t, 0, &rec);
    if (mgStatelog_record(log, &rec, err) != 0) return -1;
  }
  mgDriveState st;
  mgDrive_init(&st);
  int first = 0;
  if (from) {
    st = from->drive;
    first = from->ncmds;
    res->collided = from->collided;
    res->contact_t_s = from->contact_t_s;
    memcpy(res->contact_pos, from->contact_pos, sizeof res->contact_pos);
    stop = res->stopped_at_contact = from->stopped;
  }
  for (int c = first; c < plan->n && !stop; c++) {
    mgDriveSense s;
    double wheel[2];
    if (px && px->save && c > first) saveSnapshot(sd, px, c, steps, was_touching, 0, &st, res);
    sense(sd, &s);
    mgDrive_start(sd->drive, &st, &plan->cmd[c], &s);
    for (;;) {
      sense(sd, &s);
      if (mgDrive_step(sd->drive, &st, &s, dt, wheel)) break;
      dJointSetHingeParam(sd->hinge[0], dParamVel, wheel[0]);
      dJointSetHingeParam(sd->hinge[1], dParamVel, wheel[1]);

      sd->touching = 0;
      collideStatic(sd);
      if (sd->touching && !was_touching) {
        mgPose p = modelPose(sd);
        if (!res->collided) {
          res->collided = 1;
          res->contact_t_s = t;
          memcpy(res->contact_pos, p.pos, sizeof res->contact_pos);
        }
        if (log && mgStatelog_contact(log, t, p.pos, err) != 0) return -1;
        if (def->stop_at_contact) {
          res->stopped_at_contact = 1;
          stop = 1;
          /* any plan with these leading commands ends here the same way */
          if (px && px->save) saveSnapshot(sd, px, c + 1, steps, was_touching, 1, &st, res);
          dJointGroupEmpty(sd->contact_group);
          break;
        }
      }
      was_touching = sd->touching;

      if (sd->model->physics.solver == MG_SOLVER_QUICK)
        dWorldQuickStep(sd->world, dt);
      else
        dWorldStep(sd->world, dt);
      dJointGroupEmpty(sd->contact_group);
      steps++;
      t = steps * dt;
      const dReal *p = dBodyGetPosition(sd->canonical);
      if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]))
        return mgError_set(err, MG_EXIT_RUNTIME, "simulation diverged at t = %.3f s", t);
      recorded_last = 0;
      if (log && steps % period == 0) {
        poseRecord(sd, t, sd->touching, &rec);
        if (mgStatelog_record(log, &rec, err) != 0) return -1;
        recorded_last = 1;
      }
    }
  }
  if (px) {
    if (px->save && !stop && plan->n > first)
      saveSnapshot(sd, px, plan->n, steps, was_touching, 0, &st, res);
    px->reused_steps = from ? from->steps : 0;
    px->simulated_steps = steps - px->reused_steps;
  }
  poseRecord(sd, t, 0, &rec);
  if (log && !recorded_last && mgStatelog_record(log, &rec, err) != 0) return -1;
  memcpy(res->final_pos, rec.pos, sizeof res->final_pos);
  memcpy(res->final_rpy, rec.rpy, sizeof res->final_rpy);
  res->sim_seconds = t;
  res->tipped = fabs(rec.rpy[0]) > MG_SIM_TIPPED_RAD || fabs(rec.rpy[1]) > MG_SIM_TIPPED_RAD;
  return 0;
}

/* the physics step of a run (s): def's, else the world's, else microga's default */
static double stepOf(const mgWorld *world, const mgSimDef *d) {
  return d->step_s > 0 ? d->step_s : world->physics.step_s > 0 ? world->physics.step_s
                                                               : MG_DEFAULT_STEP_S;
}

void mgSim_logHeader(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
                     mgLogHeader *h) {
  mgSimDef d = def ? *def : mgSim_defaultDef();
  memset(h, 0, sizeof *h);
  h->version = MG_STATELOG_VERSION;
  snprintf(h->world, sizeof h->world, "%s", world->path);
  planText(plan, h->plan, sizeof h->plan);
  h->step_s = stepOf(world, &d);
  h->record_period = d.record_period >= 1 ? d.record_period : 1;
}


/* mgSim_run, and with px (no log) mgSim_runPrefix */
static int simulate(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
                    mgStatelogWriter *log, mgSimPrefix *px, mgSimResult *res, mgError *err) {
  mgDriveDef drive;
  mgSimDef d = def ? *def : mgSim_defaultDef();
  memset(res, 0, sizeof *res);
  double dt = stepOf(world, &d);
  if (mgDriveDef_fromModel(&world->robot, &drive, err) != 0) return -1;
  if (log && !log->begun) {
    mgLogHeader h;
    mgSim_logHeader(world, plan, &d, &h);
    if (mgStatelog_begin(log, log->fp, &h, err) != 0) return -1;
  }

  /* ODE's Dantzig solver reports degenerate pivots (redundant contact rows,
   * e.g. both rims square against a wall) on stderr and carries on with a
   * valid step; only those reports are dropped */
  dMessageFunction *ode_messages = dGetMessageHandler();
  dSetMessageHandler(odeMessage);
  if (!dInitODE2(0) || !dAllocateODEDataForThread(dAllocateMaskAll)) {
    dSetMessageHandler(ode_messages);
    dCloseODE();
    return mgError_set(err, MG_EXIT_RUNTIME, "ODE initialisation failed");
  }
  dRandSetSeed(0);
  mgSimData sd;
  int rc = buildSim(&sd, world, &drive, err);
  mgSimProgress from;
  int resumed = 0;
  if (rc == 0 && px && px->resume) {
    mgSimView v = simView(&sd);
    resumed = mgSnapshot_restore(&v, px->resume, px->resume_size, &from) == 0 &&
              from.ncmds >= 1 && from.ncmds <= plan->n;
    if (!resumed) { /* not this model's: the restore may have moved things, so build again */
      destroySim(&sd);
      dRandSetSeed(0);
      rc = buildSim(&sd, world, &drive, err);
    }
  }
  if (px) px->resumed_ncmds = resumed ? from.ncmds : 0;
  if (rc == 0) {
    rc = runPlan(&sd, plan, &d, dt, log, resumed ? &from : NULL, px, res, err);
    destroySim(&sd);
  }
  dCloseODE();
  dSetMessageHandler(ode_messages);
  if (rc == 0 && log) rc = mgStatelog_end(log, res, err);
  return rc;
}

int mgSim_run(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
              mgStatelogWriter *log, mgSimResult *res, mgError *err) {
  return simulate(world, plan, def, log, NULL, res, err);
}

int mgSim_runPrefix(const mgWorld *world, const mgPlan *plan, const mgSimDef *def,
                    mgSimPrefix *px, mgSimResult *res, mgError *err) {
  return simulate(world, plan, def, NULL, px, res, err);
}
