/* Snapshots of a running simulation at a command boundary, for prefix
 * reuse (see mgSim_runPrefix in include/microga/sim.h). Internal to sim.
 *
 * A snapshot is a flat array of 64-bit words (no padding, so equal states
 * give equal bytes):
 *
 *   magic, ncmds, nbodies, ngeoms, steps, was_touching, stopped, collided, rng seed
 *   contact_t_s, contact_pos[3], hinge velocity commands[2]
 *   drive state: type, target, start_axle[2], start_yaw, turned, last_yaw,
 *                elapsed, time_limit, v_cmd, w_cmd, wheel_cmd[2]
 *   per body (link order): pos[3], quaternion[4], rotation[12], lvel[3], avel[3]
 *   per robot geom: its ordinal (body order, then the body's geom list),
 *                   in the robot space's current order
 *
 * A run stopped at first contact in its command k leaves a snapshot of
 * k + 1 commands marked stopped: every plan with those leading commands
 * stops there too, with the same result, and resumes straight to the end.
 *
 * Why the geom order: ODE moves a geom to the front of its space when its
 * body moves, and the next collision pass visits geoms in that order, which
 * fixes the order of contact joints and so the solver's bits. Static geoms
 * never move, so a fresh build has them in the same order already. Hinges
 * keep no state of their own between steps (anchors and axes are fixed in
 * the bodies' frames at creation), contact joints live for one step only,
 * and dWorldStep carries nothing over from one step to the next: the rest
 * of the state is what a fresh build of the same world holds. */
#ifndef MICROGA_SNAPSHOT_H
#define MICROGA_SNAPSHOT_H

#include <ode/ode.h>
#include <stddef.h>

#include "drive.h"

/* large enough for a robot of up to 32 links with a few geoms each */
#define MG_SNAPSHOT_MAX_BYTES 8192

/* the ODE objects a snapshot reads and writes */
typedef struct mgSimView {
  dSpaceID robot_space;
  int nbodies;
  const dBodyID *bodies; /* one per robot link */
  dJointID hinge[2];     /* left, right drive hinges */
} mgSimView;

/* the stepping loop's own state at a command boundary */
typedef struct mgSimProgress {
  int ncmds;            /* commands completed */
  long steps;           /* physics steps so far */
  int was_touching;     /* the last collision pass touched an obstacle */
  int stopped;          /* the run ended here at first contact (optimiser mode) */
  mgDriveState drive;   /* ramps carry over between commands */
  int collided;         /* first-contact record */
  double contact_t_s;
  double contact_pos[3];
} mgSimProgress;

/* writes the snapshot into buf (cap bytes); its size, or 0 when it does
 * not fit (the model is then too large for reuse) */
size_t mgSnapshot_capture(const mgSimView *v, const mgSimProgress *p, void *buf, size_t cap);

/* sets a freshly built simulation (ODE's RNG included) to the snapshot and
 * fills p; -1 when the snapshot is not one of this model or ODE did not
 * take a value bit for bit (the caller then builds again and starts over) */
int mgSnapshot_restore(const mgSimView *v, const void *snap, size_t size, mgSimProgress *p);

/* the commands completed in a snapshot, or -1 when it is not a snapshot */
int mgSnapshot_ncmds(const void *snap, size_t size);

#endif
