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


/* Where each number comes from. The drive's geometry and limits are read
 * under every plugin's spelling, first match wins:
 *
 *                  ROS 1 / Tuk-Tuk     ROS 2                   libDiffDrivePlugin  gz-sim
 *   wheel radius   wheelDiameter / 2   wheel_diameter / 2      (wheel geometry)    wheel_radius
 *   separation     wheelSeparation     wheel_separation        (hinge anchors)     wheel_separation
 *   torque         wheelTorque         max_wheel_torque        torque              (see below)
 *   acceleration   wheelAcceleration   max_wheel_acceleration  -                   max_linear_acceleration
 *
 * A model that writes microga's controller parameters (maxSpeed ... settleTimeout,
 * the Tuk-Tuk's) is read exactly as written: every one must be there and
 * wheelAcceleration is the wheel's rad/s^2. Any other model is a Gazebo
 * model that knows nothing of them: its accelerations are Gazebo's m/s^2
 * at the wheel rim (0: unlimited), the controller parameters it lacks take
 * microga's gentle defaults below (scaled to its wheel base), and a model
 * without a torque limit (gz-sim drives the wheel speed directly) gets
 * enough torque to lift its own weight on one wheel. */

/* a controller parameter that must be a positive number */
typedef struct mgDriveParamSpec {
  const char *key;
  size_t offset;
} mgDriveParamSpec;

#define MG_DRIVE_FIELD(key, field) {key, offsetof(mgDriveDef, field)}

static const mgDriveParamSpec mgDriveSpecs[] = {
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

/* defaults for a Gazebo model without microga's controller parameters */
#define MG_GZ_MAX_SPEED_MPS 0.2       /* a walking pace any indoor robot manages */
#define MG_GZ_MAX_ACCEL_MPS2 0.5
#define MG_GZ_YAW_RATE_SHARE 0.5      /* turn with the wheels at half maxSpeed */
#define MG_GZ_DISTANCE_GAIN_PS 5.0
#define MG_GZ_YAW_GAIN_PS 5.0
#define MG_GZ_HEADING_GAIN_PS 4.0
#define MG_GZ_DISTANCE_TOL_M 0.001
#define MG_GZ_YAW_TOL_RAD 0.002
#define MG_GZ_SETTLE_SPEED_MPS 0.005
#define MG_GZ_SETTLE_YAW_RATE_RADPS 0.02
#define MG_GZ_SETTLE_TIMEOUT_S 2.0
#define MG_GZ_WHEEL_RAMP_SHARE 4.0    /* unlimited wheel ramp: this times the body's */
#define MG_GRAVITY_MPS2 9.81

/* the first of keys the model sets, or NAN */
static double firstParam(const mgDrive *d, const char *const *keys, int n) {
  for (int i = 0; i < n; i++) {
    double v = mgDrive_param(d, keys[i], NAN);
    if (!isnan(v)) return v;
  }
  return NAN;
}
#define MG_FIRST(d, ...) \
  firstParam(d, (const char *const[]){__VA_ARGS__}, \
             (int)(sizeof((const char *const[]){__VA_ARGS__}) / sizeof(const char *)))

/* "model.sdf:151: drive plugin (libDiffDrivePlugin.so): " */
static int driveFail(const mgRobotModel *r, mgError *err, const char *what, const char *key,
                     double v) {
  return mgError_set(err, MG_EXIT_INPUT, "%s:%d: drive plugin (%s): %s %s", r->path,
                     r->drive.line > 0 ? r->drive.line : 1, r->drive.plugin, key,
                     isnan(v) ? what : "must be positive");
}

static int jointOf(const mgRobotModel *r, const char *name) {
  for (int i = 0; i < r->njoints; i++)
    if (strcmp(r->joints[i].name, name) == 0) return i;
  return -1;
}

static int linkOf(const mgRobotModel *r, const char *name) {
  for (int i = 0; i < r->nlinks; i++)
    if (strcmp(r->links[i].name, name) == 0) return i;
  return -1;
}

/* a drive hinge's anchor in the model frame, and its wheel link; -1 when unknown */
static int hingeAnchor(const mgRobotModel *r, const char *joint, double at[3]) {
  int j = jointOf(r, joint), l = j >= 0 ? linkOf(r, r->joints[j].child) : -1;
  if (l < 0) return -1;
  mgPose frame = mgPose_compose(&r->links[l].pose, &r->joints[j].pose);
  memcpy(at, frame.pos, sizeof frame.pos);
  return l;
}

/* libDiffDrivePlugin's way: the wheel's largest round collision */
static double wheelRadius(const mgRobotModel *r, int link) {
  double best = NAN;
  for (int k = 0; link >= 0 && k < r->links[link].ngeoms; k++) {
    const mgGeom *g = &r->links[link].geoms[k];
    if ((g->type == MG_SHAPE_CYLINDER || g->type == MG_SHAPE_SPHERE) && !(g->radius <= best))
      best = g->radius;
  }
  return best;
}

static double robotMass(const mgRobotModel *r) {
  double m = 0;
  for (int i = 0; i < r->nlinks; i++) m += r->links[i].mass_kg;
  return m;
}

/* the wheel radius, separation and torque under any plugin's names */
static int readGeometry(const mgRobotModel *r, mgDriveDef *def, mgError *err) {
  const mgDrive *d = &r->drive;
  double at[2][3];
  int wheel = hingeAnchor(r, d->left_joint, at[0]);
  int right = hingeAnchor(r, d->right_joint, at[1]);
  double diameter = MG_FIRST(d, "wheelDiameter", "wheel_diameter");
  double radius = !isnan(diameter) ? diameter / 2 : MG_FIRST(d, "wheel_radius");
  if (isnan(radius)) radius = wheelRadius(r, wheel);
  if (!(radius > 0) || !isfinite(radius))
    return driveFail(r, err, "is missing (and the left wheel has no round collision)",
                     "wheelDiameter", radius);
  def->wheel_radius_m = radius;
  double sep = MG_FIRST(d, "wheelSeparation", "wheel_separation");
  if (isnan(sep) && wheel >= 0 && right >= 0)
    sep = sqrt((at[0][0] - at[1][0]) * (at[0][0] - at[1][0]) +
               (at[0][1] - at[1][1]) * (at[0][1] - at[1][1]) +
               (at[0][2] - at[1][2]) * (at[0][2] - at[1][2]));
  if (!(sep > 0) || !isfinite(sep)) return driveFail(r, err, "is missing", "wheelSeparation", sep);
  def->separation_m = sep;
  double torque = MG_FIRST(d, "wheelTorque", "max_wheel_torque", "torque");
  if (isnan(torque)) torque = robotMass(r) * MG_GRAVITY_MPS2 * radius;
  if (!(torque > 0) || !isfinite(torque)) return driveFail(r, err, "is missing", "wheelTorque", torque);
  def->torque_nm = torque;
  return 0;
}

/* the controller of a Gazebo model: its own limits where it has them */
static void gazeboController(const mgRobotModel *r, mgDriveDef *def) {
  const mgDrive *d = &r->drive;
  double half = def->separation_m / 2;
  double rim_accel = MG_FIRST(d, "wheelAcceleration", "max_wheel_acceleration",
                              "max_linear_acceleration");
  double speed = MG_FIRST(d, "max_linear_velocity", "max_velocity");
  def->max_speed_mps = speed > 0 ? speed : MG_GZ_MAX_SPEED_MPS;
  def->max_accel_mps2 = rim_accel > 0 ? fmin(rim_accel, MG_GZ_MAX_ACCEL_MPS2) : MG_GZ_MAX_ACCEL_MPS2;
  double yaw = MG_FIRST(d, "max_angular_velocity");
  def->max_yaw_rate_radps = yaw > 0 ? yaw : MG_GZ_YAW_RATE_SHARE * def->max_speed_mps / half;
  double yaw_accel = MG_FIRST(d, "max_angular_acceleration");
  def->max_yaw_accel_radps2 = yaw_accel > 0 ? yaw_accel : def->max_accel_mps2 / half;
  def->wheel_accel_radps2 = (rim_accel > 0 ? rim_accel : MG_GZ_WHEEL_RAMP_SHARE * def->max_accel_mps2) /
                            def->wheel_radius_m;
  def->distance_gain_ps = MG_GZ_DISTANCE_GAIN_PS;
  def->yaw_gain_ps = MG_GZ_YAW_GAIN_PS;
  def->heading_gain_ps = MG_GZ_HEADING_GAIN_PS;
  def->distance_tol_m = MG_GZ_DISTANCE_TOL_M;
  def->yaw_tol_rad = MG_GZ_YAW_TOL_RAD;
  def->settle_speed_mps = MG_GZ_SETTLE_SPEED_MPS;
  def->settle_yaw_rate_radps = MG_GZ_SETTLE_YAW_RATE_RADPS;
  def->settle_timeout_s = MG_GZ_SETTLE_TIMEOUT_S;
  /* a parameter the model does write wins over the default */
  for (size_t i = 0; i < sizeof mgDriveSpecs / sizeof mgDriveSpecs[0]; i++) {
    double v = mgDrive_param(d, mgDriveSpecs[i].key, NAN);
    if (v > 0 && isfinite(v)) memcpy((char *)def + mgDriveSpecs[i].offset, &v, sizeof v);
  }
}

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
  if (readGeometry(robot, def, err) != 0) return -1;
  if (isnan(mgDrive_param(&robot->drive, "maxSpeed", NAN))) {
    gazeboController(robot, def);
  } else { /* microga's own model: every controller parameter as written */
    double accel = mgDrive_param(&robot->drive, "wheelAcceleration", NAN);
    if (!(accel > 0) || !isfinite(accel)) return driveFail(robot, err, "is missing", "wheelAcceleration", accel);
    def->wheel_accel_radps2 = accel;
    for (size_t i = 0; i < sizeof mgDriveSpecs / sizeof mgDriveSpecs[0]; i++) {
      double v = mgDrive_param(&robot->drive, mgDriveSpecs[i].key, NAN);
      if (!(v > 0) || !isfinite(v)) return driveFail(robot, err, "is missing", mgDriveSpecs[i].key, v);
      memcpy((char *)def + mgDriveSpecs[i].offset, &v, sizeof v); /* a double field at that offset */
    }
  }
  /* a calibration's measured speeds win over the plugin's limits */
  double cal_speed = mgDrive_param(&robot->drive, MG_DRIVE_CAL_SPEED, NAN);
  double cal_yaw = mgDrive_param(&robot->drive, MG_DRIVE_CAL_YAW_RATE, NAN);
  if (cal_speed > 0) def->max_speed_mps = cal_speed;
  if (cal_yaw > 0) def->max_yaw_rate_radps = cal_yaw;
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
