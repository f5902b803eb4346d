/* Simulation snapshots at command boundaries (see src/sim/snapshot.h). */
#include "snapshot.h"

#include <stdint.h>
#include <string.h>

#define MG_SNAPSHOT_MAGIC 0x6d67736e61703031ull /* "mgsnap01" */
#define MG_SNAPSHOT_HEAD_WORDS 14
#define MG_SNAPSHOT_DRIVE_WORDS 13
#define MG_SNAPSHOT_BODY_WORDS 25 /* pos 3, quaternion 4, rotation 12, lvel 3, avel 3 */
#define MG_SNAPSHOT_GEOMS_MAX 256

/* a field added to the controller state must be added to the snapshot too */
_Static_assert(sizeof(mgDriveState) == 8 + 12 * sizeof(double),
               "mgDriveState changed: update the drive words of src/sim/snapshot.c");

typedef struct Words {
  unsigned char *p;
  size_t at, cap; /* in words */
  int bad;        /* overflow */
} Words;

static void putU(Words *w, uint64_t u) {
  if (w->at >= w->cap) {
    w->bad = 1;
    return;
  }
  memcpy(w->p + 8 * w->at++, &u, 8);
}

static void putD(Words *w, double d) {
  uint64_t u;
  memcpy(&u, &d, 8);
  putU(w, u);
}

static void putN(Words *w, const dReal *v, int n) {
  for (int i = 0; i < n; i++) putD(w, v[i]);
}

static uint64_t getU(Words *w) {
  uint64_t u = 0;
  if (w->at >= w->cap) {
    w->bad = 1;
    return 0;
  }
  memcpy(&u, w->p + 8 * w->at++, 8);
  return u;
}

static double getD(Words *w) {
  uint64_t u = getU(w);
  double d;
  memcpy(&d, &u, 8);
  return d;
}

static void getN(Words *w, dReal *v, int n) {
  for (int i = 0; i < n; i++) v[i] = getD(w);
}

/* the robot's geoms by ordinal: bodies in link order, each body's geom list */
static int robotGeoms(const mgSimView *v, dGeomID *out, int max) {
  int n = 0;
  for (int b = 0; b < v->nbodies; b++)
    for (dGeomID g = dBodyGetFirstGeom(v->bodies[b]); g; g = dBodyGetNextGeom(g)) {
      if (n >= max) return -1;
      out[n++] = g;
    }
  return n;
}

static int ordinalOf(const dGeomID *geoms, int n, dGeomID g) {
  for (int i = 0; i < n; i++)
    if (geoms[i] == g) return i;
  return -1;
}

size_t mgSnapshot_capture(const mgSimView *v, const mgSimProgress *p, void *buf, size_t cap) {
  dGeomID geoms[MG_SNAPSHOT_GEOMS_MAX];
  int ngeoms = robotGeoms(v, geoms, MG_SNAPSHOT_GEOMS_MAX);
  if (ngeoms < 0 || dSpaceGetNumGeoms(v->robot_space) != ngeoms) return 0;
  Words w = {buf, 0, cap / 8, 0};
  putU(&w, MG_SNAPSHOT_MAGIC);
  putU(&w, (uint64_t)p->ncmds);
  putU(&w, (uint64_t)v->nbodies);
  putU(&w, (uint64_t)ngeoms);
  putU(&w, (uint64_t)p->steps);
  putU(&w, (uint64_t)p->was_touching);
  putU(&w, (uint64_t)p->stopped);
  putU(&w, (uint64_t)p->collided);
  putU(&w, (uint64_t)dRandGetSeed());
  putD(&w, p->contact_t_s);
  for (int i = 0; i < 3; i++) putD(&w, p->contact_pos[i]);
  putD(&w, dJointGetHingeParam(v->hinge[0], dParamVel));
  putD(&w, dJointGetHingeParam(v->hinge[1], dParamVel));
  const mgDriveState *d = &p->drive;
  putU(&w, (uint64_t)d->type);
  putD(&w, d->target);
  putD(&w, d->start_axle[0]);
  putD(&w, d->start_axle[1]);
  putD(&w, d->start_yaw_rad);
  putD(&w, d->turned_rad);
  putD(&w, d->last_yaw_rad);
  putD(&w, d->elapsed_s);
  putD(&w, d->time_limit_s);
  putD(&w, d->v_cmd_mps);
  putD(&w, d->w_cmd_radps);
  putD(&w, d->wheel_cmd[0]);
  putD(&w, d->wheel_cmd[1]);
  for (int b = 0; b < v->nbodies; b++) {
    dBodyID body = v->bodies[b];
    putN(&w, dBodyGetPosition(body), 3);
    putN(&w, dBodyGetQuaternion(body), 4);
    putN(&w, dBodyGetRotation(body), 12);
    putN(&w, dBodyGetLinearVel(body), 3);
    putN(&w, dBodyGetAngularVel(body), 3);
  }
  for (int i = 0; i < ngeoms; i++) {
    int k = ordinalOf(geoms, ngeoms, dSpaceGetGeom(v->robot_space, i));
    if (k < 0) return 0;
    putU(&w, (uint64_t)k);
  }
  return w.bad ? 0 : 8 * w.at;
}

int mgSnapshot_ncmds(const void *snap, size_t size) {
  Words w = {(unsigned char *)snap, 0, size / 8, 0};
  if (getU(&w) != MG_SNAPSHOT_MAGIC) return -1;
  uint64_t n = getU(&w);
  return w.bad || n > (uint64_t)INT32_MAX ? -1 : (int)n;
}

static int sameBits(const dReal *a, const dReal *b, int n) {
  return memcmp(a, b, sizeof a[0] * (size_t)n) == 0;
}

int mgSnapshot_restore(const mgSimView *v, const void *snap, size_t size, mgSimProgress *p) {
  dGeomID geoms[MG_SNAPSHOT_GEOMS_MAX];
  int ngeoms = robotGeoms(v, geoms, MG_SNAPSHOT_GEOMS_MAX);
  Words w = {(unsigned char *)snap, 0, size / 8, 0};
  if (size % 8 != 0 || getU(&w) != MG_SNAPSHOT_MAGIC) return -1;
  memset(p, 0, sizeof *p);
  p->ncmds = (int)getU(&w);
  if (getU(&w) != (uint64_t)v->nbodies || ngeoms < 0 || getU(&w) != (uint64_t)ngeoms) return -1;
  p->steps = (long)getU(&w);
  p->was_touching = (int)getU(&w);
  p->stopped = (int)getU(&w);
  p->collided = (int)getU(&w);
  dRandSetSeed((unsigned long)getU(&w));
  p->contact_t_s = getD(&w);
  for (int i = 0; i < 3; i++) p->contact_pos[i] = getD(&w);
  dJointSetHingeParam(v->hinge[0], dParamVel, getD(&w));
  dJointSetHingeParam(v->hinge[1], dParamVel, getD(&w));
  mgDriveState *d = &p->drive;
  d->type = (mgCommandType)getU(&w);
  d->target = getD(&w);
  d->start_axle[0] = getD(&w);
  d->start_axle[1] = getD(&w);
  d->start_yaw_rad = getD(&w);
  d->turned_rad = getD(&w);
  d->last_yaw_rad = getD(&w);
  d->elapsed_s = getD(&w);
  d->time_limit_s = getD(&w);
  d->v_cmd_mps = getD(&w);
  d->w_cmd_radps = getD(&w);
  d->wheel_cmd[0] = getD(&w);
  d->wheel_cmd[1] = getD(&w);
  for (int b = 0; b < v->nbodies; b++) {
    dReal pos[3], q[4], R[12], lvel[3], avel[3];
    getN(&w, pos, 3);
    getN(&w, q, 4);
    getN(&w, R, 12);
    getN(&w, lvel, 3);
    getN(&w, avel, 3);
    if (w.bad) return -1;
    dBodyID body = v->bodies[b];
    dBodySetPosition(body, pos[0], pos[1], pos[2]);
    /* dBodySetQuaternion normalises again, which can move the last bit of
     * a quaternion the integrator normalised already. ODE documents its
     * getters as pointers into the body's own storage, so the saved
     * quaternion and rotation go there as they were; the setter still runs
     * first for what it tells the geoms (they have moved) */
    dBodySetQuaternion(body, q);
    memcpy((dReal *)dBodyGetQuaternion(body), q, sizeof q);
    memcpy((dReal *)dBodyGetRotation(body), R, sizeof R);
    dBodySetLinearVel(body, lvel[0], lvel[1], lvel[2]);
    dBodySetAngularVel(body, avel[0], avel[1], avel[2]);
    if (!sameBits(dBodyGetPosition(body), pos, 3) || !sameBits(dBodyGetQuaternion(body), q, 4) ||
        !sameBits(dBodyGetRotation(body), R, 12) || !sameBits(dBodyGetLinearVel(body), lvel, 3) ||
        !sameBits(dBodyGetAngularVel(body), avel, 3))
      return -1;
  }
  /* the saved geom order: each add puts a geom first, so add them last to first */
  int order[MG_SNAPSHOT_GEOMS_MAX];
  for (int i = 0; i < ngeoms; i++) {
    uint64_t k = getU(&w);
    if (w.bad || k >= (uint64_t)ngeoms) return -1;
    order[i] = (int)k;
  }
  if (w.bad || w.at != w.cap) return -1;
  for (int i = ngeoms - 1; i >= 0; i--) {
    dSpaceRemove(v->robot_space, geoms[order[i]]);
    dSpaceAdd(v->robot_space, geoms[order[i]]);
  }
  for (int i = 0; i < ngeoms; i++)
    if (dSpaceGetGeom(v->robot_space, i) != geoms[order[i]]) return -1;
  return 0;
}
