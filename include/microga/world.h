/* The immutable world model: what a world file (SDF 1.6 subset) describes.
 *
 * mgWorld_load parses the file once with libxml2 and resolves the robot
 * include (model://tuktuk -> worlds/models/tuktuk/model.sdf). Everything
 * after loading only reads the model; the simulation keeps its own state
 * (mjModel / mjData split). Forked children inherit it and never re-parse.
 *
 * Frames: obstacle poses are world-frame (model -> link -> collision already
 * composed). Robot link poses are in the robot model frame, collision and
 * inertial poses in their link frame, exactly as SDF nests them; the start
 * pose places the robot model frame in the world. */
#ifndef MICROGA_WORLD_H
#define MICROGA_WORLD_H

#include <stdint.h>

#include "microga/common.h"
#include "microga/geom.h"


typedef struct mgLink {
  char name[MG_NAME_MAX];
  mgPose pose;           /* link frame in the robot model frame */
  double mass_kg;
  mgPose inertial_pose;  /* centre of mass frame in the link frame */
  double inertia[6];     /* ixx ixy ixz iyy iyz izz about the COM (kg m^2) */
  int ngeoms;
  mgGeom *geoms;         /* ngeoms collision geometries, poses in the link frame */
} mgLink;

/* a positive finite mass and a positive definite inertia tensor, as ODE needs */
int mgLink_massPhysical(const mgLink *link);

/* the joints the simulation builds; fixed joints never get here (the
 * loader welds the child link to its parent) */
typedef enum mgJointType { MG_JOINT_REVOLUTE, MG_JOINT_BALL } mgJointType;

typedef struct mgJoint {
  char name[MG_NAME_MAX];
  mgJointType type;         /* revolute (also SDF's continuous) or ball (a caster) */
  char parent[MG_NAME_MAX]; /* link name */
  char child[MG_NAME_MAX];  /* link name */
  mgPose pose;              /* joint frame in the child link frame */
  double axis[3];           /* unit axis in the joint frame (SDF 1.6 <axis><xyz>) */
} mgJoint;

/* differential-drive <plugin>: joints by name, every numeric child element
 * (wheelSeparation, wheelDiameter, wheelTorque, ... and any controller
 * parameter the model adds) kept by its element name, SI units as written */
#define MG_DRIVE_PARAMS_MAX 48
typedef struct mgDriveParam {
  char key[MG_NAME_MAX];
  double value;
} mgDriveParam;

/* one plugin spelling of the two drive joints, as written: leftJoint /
 * rightJoint (gazebo_ros_diff_drive for ROS 1, microga's Tuk-Tuk), or
 * left_joint / right_joint (gazebo_ros_diff_drive for ROS 2,
 * libDiffDrivePlugin, gz-sim-diff-drive-system) */
typedef struct mgDrive {
  char left_joint[MG_NAME_MAX];
  char right_joint[MG_NAME_MAX];
  char plugin[MG_NAME_MAX]; /* the plugin's filename, for messages */
  int line;                 /* the <plugin> element's line in the robot's file */
  int nparams;
  mgDriveParam params[MG_DRIVE_PARAMS_MAX];
} mgDrive;

/* value of a drive parameter, or fallback when the model does not set it */
double mgDrive_param(const mgDrive *drive, const char *key, double fallback);

/* a <sensor> of a robot link, or a robot <plugin> other than the drive:
 * recorded for `microga world`, never simulated */
typedef struct mgSensor {
  char name[MG_NAME_MAX];
  char type[MG_NAME_MAX];   /* <sensor type=...>; "plugin" for a model plugin */
  char link[MG_NAME_MAX];   /* the link it is on ("" for a model plugin) */
  char plugin[MG_NAME_MAX]; /* its (first) plugin's filename, or "" */
} mgSensor;

/* a warning about a model that loads (e.g. a link weighing SDF's default 1 kg) */
#define MG_WARNING_MAX 640
typedef char mgWarning[MG_WARNING_MAX];

typedef struct mgRobotModel {
  char name[MG_NAME_MAX];
  char path[4096];           /* the model.sdf it came from */
  int nlinks;
  mgLink *links;
  int njoints;
  mgJoint *joints;
  mgDrive drive;
  double bounding_radius_m;  /* max horizontal distance from the model origin of any
                                collision geometry that can touch obstacles (its
                                collide_bitmask meets the drive's obstacleBitmask,
                                default 0xffff); the collision penalty's unit */
  int nwelded;               /* links welded to their parents by fixed joints */
  int nsensors;
  mgSensor *sensors;         /* sensors and other plugins: recorded, not simulated */
  int nwarnings;
  mgWarning *warnings;       /* "file:line: ..." lines, printed when the world loads */
} mgRobotModel;

typedef enum mgSolver { MG_SOLVER_WORLD, MG_SOLVER_QUICK } mgSolver;

/* microga's physics defaults when a world file has no <physics> */
#define MG_DEFAULT_STEP_S 0.002
#define MG_DEFAULT_SOLVER MG_SOLVER_WORLD
#define MG_DEFAULT_ITERS 50
/* <physics><ode><constraints> defaults: microga's own (Gazebo's are cfm 0,
 * contact_max_correcting_vel 100 m/s, contact_surface_layer 0.001 m); the
 * shipped worlds write them out */
#define MG_DEFAULT_ERP 0.2                  /* error reduction per step */
#define MG_DEFAULT_CFM 1e-5                 /* constraint force mixing (ODE's default) */
#define MG_DEFAULT_SURFACE_LAYER_M 0.0002   /* allowed resting penetration */
#define MG_DEFAULT_MAX_CORRECTING_MPS 1.0   /* contact depenetration speed limit */
/* the built-in model://ground_plane's <mu> (Gazebo's ground_plane model says 100) */
#define MG_GROUND_PLANE_MU 100.0

typedef struct mgPhysics {
  double step_s;       /* <max_step_size> (s) */
  mgSolver solver;     /* <ode><solver><type> world|quick */
  int iters;           /* <ode><solver><iters> (QuickStep only) */
  double gravity[3];   /* m/s^2, default 0 0 -9.8 */
  double erp;                       /* <ode><constraints><erp> */
  double cfm;                       /* <ode><constraints><cfm> */
  double contact_surface_layer_m;   /* <ode><constraints><contact_surface_layer> */
  double contact_max_correcting_mps;/* <ode><constraints><contact_max_correcting_vel> */
} mgPhysics;

/* a file a world's load read: what a result depends on besides the options */
typedef struct mgWorldFile {
  char *path;    /* as opened */
  uint64_t hash; /* FNV-1a 64 of the bytes read (hash.h) */
} mgWorldFile;

typedef struct mgWorld {
  char name[MG_NAME_MAX];
  char path[4096];        /* the world file as opened */
  mgPhysics physics;
  int has_ground;         /* model://ground_plane or a static <plane> model */
  mgGeom ground;          /* the ground plane (world frame) when has_ground */
  int nobstacles;
  mgGeom *obstacles;      /* static collision geometry other than the ground, world frame */
  mgRobotModel robot;
  mgPose start;           /* robot model frame in the world at t = 0 */
  double start_xyzrpy[6]; /* the include's pose as written (m, rad) */
  double goal[2];         /* goal centre in the ground plane (m) */
  double goal_tolerance_m;/* goal visual cylinder radius (m) */
  char robot_at[4200];    /* "file:line" of the robot's model or include */
  char goal_at[4200];     /* "file:line" of the goal model */
  int nlights;            /* <light>s of the world and of light-only models (model://sun) */
  char (*lights)[MG_NAME_MAX]; /* their names: recorded, never simulated (no geometry) */
  int nfiles;             /* mgWorld_load: the world file, then each include's model.config
                           * and SDF file, each once, in the order first read */
  mgWorldFile *files;     /* (none for mgWorld_loadString) */
} mgWorld;

/* loads and validates a world file; on error returns -1 with err set to
 * "file:line: message" and status MG_EXIT_INPUT. *out is NULL on error.
 * A pending (blocked) SIGINT, SIGTERM or SIGHUP stops the load at the next
 * include or within 64 collisions: -1 with status 128 + signal and
 * "interrupted by SIGTERM" (stop.h). */
int mgWorld_load(const char *path, mgWorld **out, mgError *err);
/* parses a world from memory; name is used in messages and to resolve
 * relative paths (pass a path in the directory the XML belongs to) */
int mgWorld_loadString(const char *xml, size_t len, const char *name, mgWorld **out, mgError *err);
void mgWorld_free(mgWorld *world);

/* finds a world given on the command line: as written / in the current
 * directory, then each MICROGA_WORLD_PATH directory, then the bundled
 * worlds/ directory (mgWorld_bundledDir). Writes the path found. */
int mgWorld_resolve(const char *name, char *path, size_t path_size, mgError *err);

/* resolves name (mgWorld_resolve), loads it and, when robot is not NULL,
 * puts that model in its robot's place (mgWorld_replaceRobot): the world
 * every subcommand and the run work on. *world NULL on error */
int mgWorld_open(const char *name, const char *robot, mgWorld **world, mgError *err);

/* the bundled worlds/ directory (models, shipped worlds, calibration) into
 * buf: beside an installed binary (<bin>/../share/microga/worlds), else the
 * source tree's, else the configured install directory; 0, or -1 when
 * none exists or it does not fit */
int mgWorld_bundledDir(char *buf, size_t size);

/* refuses (-1, MG_EXIT_INPUT, "file:line: ...") a world in which no plan
 * can be good: the robot starts inside an obstacle or within the goal
 * tolerance, or the goal centre lies inside an obstacle. The loader itself
 * refuses a physics step below 1e-4 s and gravity that does not point down */
int mgWorld_check(const mgWorld *world, mgError *err);

/* human-readable dump used by `microga world` */
void mgWorld_print(const mgWorld *world, FILE *fp);
/* the robot model's warnings, one "microga: warning: ..." line each */
void mgWorld_printWarnings(const mgWorld *world, FILE *fp);

/* loads the robot of a model URI (model://NAME or file://PATH, resolved as
 * an <include> in the world's file would be) and puts it in place of the
 * world's robot, at the world's start pose. The goal, its tolerance and the
 * obstacles stay the world's; bounding_radius_m (the distance field's,
 * route's and collision rule's unit) becomes the new robot's. On error
 * (MG_EXIT_INPUT, "file:line: ...") the world is unchanged. */
int mgWorld_replaceRobot(mgWorld *world, const char *uri, mgError *err);

/* a calibration's measured top speed (m/s) and turn rate (rad/s) for the
 * robot's drive: they replace the plugin's (or microga's default) limits.
 * Kept as the drive parameters MG_DRIVE_CAL_SPEED / MG_DRIVE_CAL_YAW_RATE. */
#define MG_DRIVE_CAL_SPEED "calibrationSpeed"
#define MG_DRIVE_CAL_YAW_RATE "calibrationYawRate"
int mgWorld_calibrateDrive(mgWorld *world, double speed_mps, double yaw_rate_radps, mgError *err);

#endif
