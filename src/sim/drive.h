/* Differential drive of the simulated robot: the drive and controller
 * parameters read from the model's diff_drive plugin, and the closed-loop
 * turn / advance motion primitives that turn a measured pose into wheel
 * hinge speed commands. Pure arithmetic: no ODE in here, so the controller
 * can be reasoned about (and tested) on its own. Internal to sim. */
#ifndef MICROGA_DRIVE_H
#define MICROGA_DRIVE_H

#include "microga/common.h"
#include "microga/plan.h"
#include "microga/world.h"

/* every number comes from the model file (worlds/models/tuktuk/model.sdf
 * documents each element) under any of the common plugin spellings; only a
 * Gazebo model without microga's controller parameters gets defaults for
 * them (drive.c lists where each number comes from) */
typedef struct mgDriveDef {
  double wheel_radius_m;       /* wheelDiameter / 2 */
  double separation_m;         /* wheelSeparation */
  double torque_nm;            /* wheelTorque: hinge motor force limit */
  double wheel_accel_radps2;   /* wheelAcceleration: wheel speed command ramp */
  double max_speed_mps;        /* maxSpeed */
  double max_accel_mps2;       /* maxAcceleration */
  double max_yaw_rate_radps;   /* maxYawRate */
  double max_yaw_accel_radps2; /* maxYawAcceleration */
  double distance_gain_ps;     /* distanceGain (1/s) */
  double yaw_gain_ps;          /* yawGain (1/s) */
  double heading_gain_ps;      /* headingGain (1/s) */
  double distance_tol_m;       /* distanceTolerance */
  double yaw_tol_rad;          /* yawTolerance */
  double settle_speed_mps;     /* settleSpeed */
  double settle_yaw_rate_radps;/* settleYawRate */
  double settle_timeout_s;     /* settleTimeout */
  unsigned ground_layer;       /* groundBitmask (65535 when absent: plain SDF masks) */
  unsigned obstacle_layer;     /* obstacleBitmask (65535 when absent) */
} mgDriveDef;

/* reads and checks the plugin parameters; MG_EXIT_INPUT naming the model
 * file and the parameter when one is missing or out of range */
int mgDriveDef_fromModel(const mgRobotModel *robot, mgDriveDef *def, mgError *err);

/* what the controller sees of the robot each step (world frame) */
typedef struct mgDriveSense {
  double axle[2];       /* midpoint of the two wheel hinge anchors (m) */
  double yaw_rad;       /* heading of the axle normal, wrapped to (-pi, pi] */
  double speed_mps;     /* axle midpoint velocity along the heading */
  double yaw_rate_radps;/* chassis angular velocity about world z */
} mgDriveSense;

/* the running primitive and the command ramps that carry over between primitives */
typedef struct mgDriveState {
  mgCommandType type;
  double target;          /* advance: m; turn: rad (signed, unwrapped) */
  double start_axle[2];   /* axle midpoint at the primitive's start (m) */
  double start_yaw_rad;   /* heading at the start (wrapped) */
  double turned_rad;      /* unwrapped yaw change since the start */
  double last_yaw_rad;    /* previous step's heading (for unwrapping) */
  double elapsed_s;       /* time in this primitive */
  double time_limit_s;    /* profile time + settleTimeout */
  double v_cmd_mps;       /* ramped forward speed command */
  double w_cmd_radps;     /* ramped yaw rate command */
  double wheel_cmd[2];    /* ramped left, right hinge speed commands (rad/s) */
} mgDriveState;

/* the state before the first primitive (robot at rest, no command) */
void mgDrive_init(mgDriveState *st);
/* starts command cmd (turn deg / advance cm) from the sensed pose */
void mgDrive_start(const mgDriveDef *def, mgDriveState *st, const mgCommand *cmd,
                   const mgDriveSense *s);
/* one control step of dt_s: fills the left and right hinge speed commands
 * (rad/s, + rolls forward); returns 1 when the primitive has ended (settled
 * within tolerance, or out of time), 0 while it runs. Call it before each
 * physics step; when it returns 1 the step is not needed for this primitive. */
int mgDrive_step(const mgDriveDef *def, mgDriveState *st, const mgDriveSense *s, double dt_s,
                 double wheel_radps[2]);

#endif
