/* Rigid transforms and collision geometry: the vocabulary shared by the
 * SDF reader, the world model, the simulation and the renderer. */
#ifndef MICROGA_GEOM_H
#define MICROGA_GEOM_H

#define MG_NAME_MAX 64

/* a rigid transform: p_parent = rot * p_local + pos */
typedef struct mgPose {
  double pos[3]; /* m */
  double rot[9]; /* row-major rotation matrix */
} mgPose;

/* identity transform */
mgPose mgPose_identity(void);
/* SDF <pose>x y z roll pitch yaw</pose> (m, rad; R = Rz(yaw) Ry(pitch) Rx(roll)) */
mgPose mgPose_fromXyzRpy(const double xyzrpy[6]);
/* roll, pitch, yaw (rad) of a pose's rotation */
void mgPose_rpy(const mgPose *pose, double rpy[3]);
/* parent * child: child expressed in parent's frame -> in the grandparent frame */
mgPose mgPose_compose(const mgPose *parent, const mgPose *child);
/* out = pose applied to point p */
void mgPose_apply(const mgPose *pose, const double p[3], double out[3]);
/* out = pose's rotation applied to vector v (no translation) */
void mgPose_rotate(const mgPose *pose, const double v[3], double out[3]);
/* the inverse transform */
mgPose mgPose_inverse(const mgPose *pose);

typedef enum mgShapeType { MG_SHAPE_BOX, MG_SHAPE_CYLINDER, MG_SHAPE_SPHERE, MG_SHAPE_PLANE } mgShapeType;

/* one collision geometry */
typedef struct mgGeom {
  mgShapeType type;
  double size[3];            /* box: full extents along local x, y, z (m) */
  double radius;             /* cylinder, sphere (m) */
  double length;             /* cylinder, along local z (m) */
  double normal[3];          /* plane, unit normal in the geom frame */
  mgPose pose;               /* obstacles: world frame; robot: link frame */
  unsigned collide_bitmask;  /* surface/contact/collide_bitmask, default 0xffff */
  double mu;                 /* surface/friction/ode/mu (Coulomb), default MG_DEFAULT_MU */
  char model[MG_NAME_MAX];   /* owning model's name */
  char name[MG_NAME_MAX];    /* collision element's name */
  char link[MG_NAME_MAX];    /* owning link's name as written (a robot's welded links keep theirs) */
  int line;                  /* line of the <collision> element in its file */
} mgGeom;

/* whether point p (in the frame g->pose is given in) lies inside g's solid
 * (a plane: on or below it) */
int mgGeom_contains(const mgGeom *g, const double p[3]);

/* SDF's <mu> when a collision has none. A contact's friction is the
 * smaller of its two surfaces', as in Gazebo's ODE */
#define MG_DEFAULT_MU 1.0

#endif
