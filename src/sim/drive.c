/* Differential-drive parameters and the turn / advance motion primitives
 * (see drive.h).
 *
 * Both primitives are closed loops on what the simulation measures, not
 * timed open-loop commands, because that is how the robot's own firmware
 * executes "turn" and "advance":
 *
 *   speed command (advance: m/s, turn: rad/s), e = remaining error
 *
 *     |  ramp at the acceleration limit
 *     |  /------------- limit -----------\    braking curve sqrt(2 a |e|)
 *     | /                                 \   then gain * e near the end
 *     |/                                   \_
 *     +------------------------------------------> time
 *
 * The command follows min(limit, sqrt(2 a |e|), gain |e|), changed by at
 * most a * dt per step, so the robot accelerates and brakes at the model's
 * limits and creeps the last millimetres. Advance also holds the start
 * heading (headingGain); turn pivots with no forward speed command.
 * A primitive ends when the error is within tolerance and the robot is
 * nearly still, or at its time limit (profile time + settleTimeout). */
#include "drive.h"

#include <math.h>
#include <stddef.h>
#include <string.h>


/* a controller parameter that must be a positive number */
typedef struct mgDriveParamSpec {
  const char *key;
  size_t offset;
} mgDriveParamSpec;

#define MG_DRIVE_FIELD(key, field) {key, offsetof(mgDriveDef, field)}

static const mgDriveParamSpec mgDriveSpecs[] = {
    MG_DRIVE_FIELD("wheelSeparation", separation_m),
    MG_DRIVE_FIELD("wheelTorque", torque_nm),
    MG_DRIVE_FIELD("wheelAcceleration", wheel_accel_radps2),
    MG_DRIVE_FIELD("maxSpeed", max_speed_mps),
    MG_DRIVE_FIELD("maxAcceleration", max_accel_mps2),
    MG_DRIVE_FIELD("maxYawRate", max_yaw_rate_radps),
    MG_DRIVE_FIELD("maxYawAcceleration", max_yaw_accel_radps2),
    MG_DRIVE_FIELD("distanceGain", distance_gain_ps),
    MG_DRIVE_FIELD("yawGain", yaw_gain_ps),
    MG_DRIVE_FIELD("headingGain", heading_gain_ps),
    MG_DRIVE_FIELD("distanceTolerance", distance_tol_m),
    MG_DRIVE_FIELD("yawTolerance", yaw_tol_rad),
    MG_DRIVE_FIELD("settleSpeed", settle_speed_mps),
    MG_DRIVE_FIELD("settleYawRate", settle_yaw_rate_radps),
    MG_DRIVE_FIELD("settleTimeout", settle_timeout_s),
};

/* a collide_bitmask layer: SDF masks are 16 bits */

static int readLayer(const mgRobotModel *robot, const char *key, unsigned *out, mgError *err) {
  double v = mgDrive_param(&robot->drive, key, (double)MG_COLLIDE_BITMASK_ALL);
  if (!(v >= 1 && v <= MG_COLLIDE_BITMASK_ALL) || v != floor(v))
    return mgError_set(err, MG_EXIT_INPUT, "%s: drive plugin: %s must be a bitmask from 1 to %u",
                       robot->path, key, MG_COLLIDE_BITMASK_ALL);
  *out = (unsigned)v;
  return 0;
}

int mgDriveDef_fromModel(const mgRobotModel *robot, mgDriveDef *def, mgError *err) {
  memset(def, 0, sizeof *def);
  if (!robot->drive.left_joint[0] || !robot->drive.right_joint[0])
    return mgError_set(err, MG_EXIT_INPUT, "%s: drive plugin names no leftJoint / rightJoint",
                       robot->path);
  double diameter = mgDrive_param(&robot->drive, "wheelDiameter", NAN);
  if (!(diameter > 0))
    return mgError_set(err, MG_EXIT_INPUT, "%s: drive plugin: wheelDiameter %s", robot->path,
                       isnan(diameter) ? "is missing" : "must be positive");
  def->wheel_radius_m = diameter / 2;
  for (size_t i = 0; i < sizeof mgDriveSpecs / sizeof mgDriveSpecs[0]; i++) {
    double v = mgDrive_param(&robot->drive, mgDriveSpecs[i].key, NAN);
    if (!(v > 0) || !isfinite(v))
      return mgError_set(err, MG_EXIT_INPUT, "%s: drive plugin: %s %s", robot->path,
                         mgDriveSpecs[i].key, isnan(v) ? "is missing" : "must be positive");
    memcpy((char *)def + mgDriveSpecs[i].offset, &v, sizeof v); /* a double field at that offset */
  }
  if (readLayer(robot, "groundBitmask", &def->ground_layer, err) != 0 ||
      readLayer(robot, "obstacleBitmask", &def->obstacle_layer, err) != 0)
    return -1;
  return 0;
}

static double clampAbs(double v, double limit) { return v > limit ? limit : v < -limit ? -limit : v; }

/* moves cmd toward want by at most step */
static double ramp(double cmd, double want, double step) {
  return cmd + clampAbs(want - cmd, step);
}

static double wrapAngle(double a) {
  a = fmod(a, 2 * MG_PI);
  if (a > MG_PI) a -= 2 * MG_PI;
  if (a <= -MG_PI) a += 2 * MG_PI;
  return a;
}

/* the speed a trapezoidal profile asks for with |e| still to go */
static double profileSpeed(double e, double limit, double accel, double gain) {
  double m = fabs(e);
  double v = fmin(limit, fmin(sqrt(2 * accel * m), gain * m));
  return e < 0 ? -v : v;
}

/* duration of a rest-to-rest trapezoidal profile over distance d */
static double profileTime(double d, double limit, double accel) {
  d = fabs(d);
  if (d * accel < limit * limit) return 2 * sqrt(d / accel);
  return d / limit + limit / accel;
}

void mgDrive_init(mgDriveState *st) { memset(st, 0, sizeof *st); }

void mgDrive_start(const mgDriveDef *def, mgDriveState *st, const mgCommand *cmd,
                   const mgDriveSense *s) {
  st->type = cmd->type;
  st->start_axle[0] = s->axle[0];
  st->start_axle[1] = s->axle[1];
  st->start_yaw_rad = s->yaw_rad;
  st->last_yaw_rad = s->yaw_rad;
  st->turned_rad = 0;
  st->elapsed_s = 0;
  if (cmd->type == MG_CMD_TURN) {
    st->target = cmd->value * MG_RAD_PER_DEG;
    st->time_limit_s = profileTime(st->target, def->max_yaw_rate_radps, def->max_yaw_accel_radps2);
  } else {
    st->target = cmd->value / 100.0;
    st->time_limit_s = profileTime(st->target, def->max_speed_mps, def->max_accel_mps2);
  }
  st->time_limit_s += def->settle_timeout_s;
}

/* distance travelled along the start heading */
static double travelled(const mgDriveState *st, const mgDriveSense *s) {
  return (s->axle[0] - st->start_axle[0]) * cos(st->start_yaw_rad) +
         (s->axle[1] - st->start_axle[1]) * sin(st->start_yaw_rad);
}

int mgDrive_step(const mgDriveDef *def, mgDriveState *st, const mgDriveSense *s, double dt_s,
                 double wheel_radps[2]) {
  st->turned_rad += wrapAngle(s->yaw_rad - st->last_yaw_rad);
  st->last_yaw_rad = s->yaw_rad;
  int turn = st->type == MG_CMD_TURN;
  double e = turn ? st->target - st->turned_rad : st->target - travelled(st, s);
  double tol = turn ? def->yaw_tol_rad : def->distance_tol_m;
  int still = fabs(s->speed_mps) < def->settle_speed_mps &&
              fabs(s->yaw_rate_radps) < def->settle_yaw_rate_radps;
  if ((fabs(e) < tol && still) || st->elapsed_s >= st->time_limit_s) {
    wheel_radps[0] = st->wheel_cmd[0];
    wheel_radps[1] = st->wheel_cmd[1];
    return 1;
  }

  double v_want, w_want;
  if (turn) {
    w_want = profileSpeed(e, def->max_yaw_rate_radps, def->max_yaw_accel_radps2, def->yaw_gain_ps);
    /* pivot in place; no position hold: pushed by a wall, the robot would
     * otherwise drive back at full speed */
    v_want = 0;
  } else {
    v_want = profileSpeed(e, def->max_speed_mps, def->max_accel_mps2, def->distance_gain_ps);
    w_want = clampAbs(def->heading_gain_ps * wrapAngle(st->start_yaw_rad - s->yaw_rad),
                      def->max_yaw_rate_radps);
  }
  st->v_cmd_mps = ramp(st->v_cmd_mps, v_want, def->max_accel_mps2 * dt_s);
  st->w_cmd_radps = ramp(st->w_cmd_radps, w_want, def->max_yaw_accel_radps2 * dt_s);

  double half = def->separation_m / 2;
  double want[2] = {(st->v_cmd_mps - st->w_cmd_radps * half) / def->wheel_radius_m,
                    (st->v_cmd_mps + st->w_cmd_radps * half) / def->wheel_radius_m};
  for (int i = 0; i < 2; i++) {
    st->wheel_cmd[i] = ramp(st->wheel_cmd[i], want[i], def->wheel_accel_radps2 * dt_s);
    wheel_radps[i] = st->wheel_cmd[i];
  }
  st->elapsed_s += dt_s;
  return 0;
}
