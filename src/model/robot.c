/* The robot model: turns a robot <model> (SDF 1.6) into an mgRobotModel.
 *
 *   <model name="tuktuk">
 *     <link name="chassis">            pose in the model frame
 *       <pose>x y z r p y</pose>
 *       <inertial><pose/><mass/><inertia><ixx/>..<izz/></inertia></inertial>
 *       <collision name="body">        pose in the link frame
 *         <pose/><geometry>box|cylinder|sphere</geometry>
 *         <surface><contact><collide_bitmask>2</collide_bitmask></contact></surface>
 *       </collision>
 *     </link>
 *     <joint name="left_wheel_hinge" type="revolute">
 *       <parent>chassis</parent><child>left_wheel</child>
 *       <pose/>                        pose in the child link frame
 *       <axis><xyz>0 1 0</xyz></axis>  in the joint frame (or the model
 *     </joint>                         frame with <use_parent_model_frame>)
 *     <plugin filename="libgazebo_ros_diff_drive.so">
 *       <leftJoint/><rightJoint/>      joint names
 *       <wheelSeparation>0.125</wheelSeparation> ... every numeric child
 *     </plugin>                        is kept by its element name
 *   </model>
 *
 * SDF defaults apply to what is missing: identity poses, mass 1 kg, unit
 * inertia, axis 0 0 1, collide_bitmask 0xffff. A link without <inertial>
 * (common in Gazebo models: base_footprint, imu_link) gets those defaults
 * and a warning when 1 kg is not negligible beside the robot.
 *
 * Joints: revolute (and continuous) are hinges, ball joints (casters) are
 * ball-and-socket joints; a fixed joint welds its child link to its parent
 * here, at load time: the child's mass and inertia are added to the
 * parent's about their common centre of mass, its collisions move to the
 * parent link's frame, and joints naming it name the parent instead, so the
 * simulation never sees it. In an SDF 1.4 file an axis is written in the
 * model frame (sdformat's 1.4 -> 1.5 conversion adds
 * use_parent_model_frame); from 1.5 on in the joint frame.
 *
 * <sensor>s and plugins other than the drive are recorded, not simulated;
 * visuals are never read (a mesh visual is fine), a mesh collision is an
 * error: microga collides only boxes, cylinders and spheres.
 *
 * The drive plugin's joints are <leftJoint>/<rightJoint> (gazebo_ros_diff_drive
 * for ROS 1) or <left_joint>/<right_joint> (gazebo_ros_diff_drive for ROS 2,
 * libDiffDrivePlugin, gz-sim-diff-drive-system); drive.c reads the numeric
 * parameters under each plugin's names. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "microga/world.h"
#include "sdf.h"

/* SDF's default <collide_bitmask> */
/* cap circles of a cylinder are sampled this finely for its reach */
#define MG_CYLINDER_SAMPLES 720

double mgDrive_param(const mgDrive *drive, const char *key, double fallback) {
  for (int i = 0; i < drive->nparams; i++)
    if (strcmp(drive->params[i].key, key) == 0) return drive->params[i].value;
  return fallback;
}

/* a plugin is a differential drive when its library says so:
 * libgazebo_ros_diff_drive.so, libDiffDrivePlugin.so, ... */
static int isDrivePlugin(const xmlNode *plugin) {
  char file[256], flat[256];
  mgSdf_prop(plugin, "filename", file, sizeof file);
  size_t n = 0;
  for (const char *s = file; *s && n + 1 < sizeof flat; s++)
    if (*s != '_' && *s != '-') flat[n++] = (char)tolower((unsigned char)*s);
  flat[n] = '\0';
  return strstr(flat, "diffdrive") != NULL;
}

int mgRobot_hasDrive(const xmlNode *model) {
  for (xmlNode *p = mgSdf_child(model, "plugin"); p; p = mgSdf_next(p, "plugin"))
    if (isDrivePlugin(p)) return 1;
  return 0;
}

void mgRobot_free(mgRobotModel *robot) {
  for (int i = 0; robot->links && i < robot->nlinks; i++) free(robot->links[i].geoms);
  free(robot->links);
  free(robot->joints);
  free(robot->sensors);
  free(robot->warnings);
  memset(robot, 0, sizeof *robot);
}

/* a name="" attribute: required, non-empty, short enough */
static int nameAttr(const mgSdfDoc *doc, const xmlNode *node, char *out, mgError *err) {
  if (mgSdf_attr(doc, node, "name", out, MG_NAME_MAX, err) != 0) return -1;
  if (!out[0]) return mgSdf_fail(doc, node, err, "<%s> needs a name", (const char *)node->name);
  return 0;
}

static int childName(const mgSdfDoc *doc, const xmlNode *parent, const char *name, char *out,
                     mgError *err) {
  xmlNode *n = mgSdf_child(parent, name);
  if (!n) return mgSdf_fail(doc, parent, err, "<%s> needs <%s>", (const char *)parent->name, name);
  if (mgSdf_text(doc, n, out, MG_NAME_MAX, err) != 0) return -1;
  if (!out[0]) return mgSdf_fail(doc, n, err, "<%s> is empty", name);
  return 0;
}

/* *stated: 2 with <inertial><inertia>, 1 with <inertial> only, 0 without */
static int parseInertial(const mgSdfDoc *doc, const xmlNode *link, mgLink *l, int *stated,
                         mgError *err) {
  static const char *const keys[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  const double unit[6] = {1, 0, 0, 1, 0, 1}; /* SDF's default inertia */
  xmlNode *in = mgSdf_child(link, "inertial");
  l->mass_kg = 1.0;
  l->inertial_pose = mgPose_identity();
  memcpy(l->inertia, unit, sizeof unit);
  *stated = in ? (mgSdf_child(in, "inertia") ? 2 : 1) : 0;
  if (!in) return 0;
  if (mgSdf_pose(doc, in, &l->inertial_pose, NULL, NULL, err) != 0 ||
      mgSdf_childPositive(doc, in, "mass", 1.0, &l->mass_kg, err) != 0)
    return -1;
  xmlNode *tensor = mgSdf_child(in, "inertia");
  for (int i = 0; tensor && i < 6; i++)
    if (mgSdf_childNumber(doc, tensor, keys[i], unit[i], &l->inertia[i], err) != 0) return -1;
  if (!mgLink_massPhysical(l))
    return mgSdf_fail(doc, tensor ? tensor : in, err,
                      "link '%s': <inertia> is not positive definite", l->name);
  return 0;
}

int mgLink_massPhysical(const mgLink *l) {
  /* ODE needs a positive definite tensor (Sylvester: leading minors > 0) */
  const double *I = l->inertia; /* ixx ixy ixz iyy iyz izz */
  double m2 = I[0] * I[3] - I[1] * I[1];
  double m3 = I[0] * (I[3] * I[5] - I[4] * I[4]) - I[1] * (I[1] * I[5] - I[4] * I[2]) +
              I[2] * (I[1] * I[4] - I[3] * I[2]);
  return l->mass_kg > 0 && isfinite(l->mass_kg) && I[0] > 0 && m2 > 0 && m3 > 0 && isfinite(m3);
}

static int parseCollision(const mgSdfDoc *doc, const xmlNode *c, const char *model, mgGeom *g,
                          mgError *err) {
  memset(g, 0, sizeof *g);
  if (nameAttr(doc, c, g->name, err) != 0) return -1;
  snprintf(g->model, sizeof g->model, "%s", model);
  g->line = mgSdf_line(c);
  xmlNode *shape = mgSdf_child(mgSdf_child(c, "geometry"), NULL);
  if (shape && strcmp((const char *)shape->name, "mesh") == 0)
    return mgSdf_fail(doc, shape, err,
                      "collision '%s': a <mesh> collision cannot be simulated (microga collides "
                      "boxes, cylinders and spheres); give the robot primitive collision shapes "
                      "(mesh visuals are fine)", g->name);
  if (mgSdf_pose(doc, c, &g->pose, NULL, NULL, err) != 0 || mgSdf_geometry(doc, c, g, err) != 0)
    return -1;
  if (g->type == MG_SHAPE_PLANE)
    return mgSdf_fail(doc, c, err, "collision '%s': a robot cannot have <plane> geometry",
                      g->name);
  g->collide_bitmask = MG_COLLIDE_BITMASK_ALL;
  if (mgSdf_surfaceMu(doc, c, &g->mu, err) != 0) return -1;
  xmlNode *mask = mgSdf_child(mgSdf_child(mgSdf_child(c, "surface"), "contact"),
                              "collide_bitmask");
  if (mask) {
    char text[32], *end;
    if (mgSdf_text(doc, mask, text, sizeof text, err) != 0) return -1;
    errno = 0;
    unsigned long v = strtoul(text, &end, 0); /* SDF writes it decimal or 0x hex */
    if (!text[0] || *end || errno || text[0] == '-' || v > 0xffffffffu)
      return mgSdf_fail(doc, mask, err, "<collide_bitmask>: '%s' is not an unsigned integer",
                        text);
    g->collide_bitmask = (unsigned)v;
  }
  return 0;
}

static int countChildren(const xmlNode *parent, const char *name) {
  int n = 0;
  for (xmlNode *c = mgSdf_child(parent, name); c; c = mgSdf_next(c, name)) n++;
  return n;
}

/* appends a "file:line: ..." warning to r */
static int addWarning(mgRobotModel *r, const mgSdfDoc *doc, const xmlNode *at, mgError *err,
                      const char *fmt, ...) __attribute__((format(printf, 5, 6)));
static int addWarning(mgRobotModel *r, const mgSdfDoc *doc, const xmlNode *at, mgError *err,
                      const char *fmt, ...) {
  mgWarning *grown = realloc(r->warnings, (size_t)(r->nwarnings + 1) * sizeof *grown);
  if (!grown) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  r->warnings = grown;
  char msg[MG_WARNING_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  snprintf(r->warnings[r->nwarnings++], MG_WARNING_MAX, "%.200s:%d: %.400s", doc->path,
           mgSdf_line(at), msg);
  return 0;
}

/* records a sensor or plugin (names cut to fit: they are for reading only) */
static int addSensor(mgRobotModel *r, const char *name, const char *type, const char *link,
                     const xmlNode *plugin, mgError *err) {
  mgSensor *grown = realloc(r->sensors, (size_t)(r->nsensors + 1) * sizeof *grown);
  if (!grown) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  r->sensors = grown;
  mgSensor *s = &r->sensors[r->nsensors++];
  memset(s, 0, sizeof *s);
  snprintf(s->name, sizeof s->name, "%s", name);
  snprintf(s->type, sizeof s->type, "%s", type);
  snprintf(s->link, sizeof s->link, "%s", link);
  xmlChar *file = plugin ? xmlGetProp(plugin, (const xmlChar *)"filename") : NULL;
  if (file) snprintf(s->plugin, sizeof s->plugin, "%s", (const char *)file);
  xmlFree(file);
  return 0;
}

static int parseSensors(const mgSdfDoc *doc, const xmlNode *link, mgRobotModel *r, const mgLink *l,
                        mgError *err) {
  for (xmlNode *s = mgSdf_child(link, "sensor"); s; s = mgSdf_next(s, "sensor")) {
    char name[MG_NAME_MAX], type[MG_NAME_MAX];
    if (mgSdf_attr(doc, s, "name", name, sizeof name, err) != 0 ||
        mgSdf_attr(doc, s, "type", type, sizeof type, err) != 0 ||
        addSensor(r, name, type, l->name, mgSdf_child(s, "plugin"), err) != 0)
      return -1;
  }
  return 0;
}

static int parseLink(const mgSdfDoc *doc, const xmlNode *link, mgRobotModel *r, mgLink *l,
                     int *stated, mgError *err) {
  if (nameAttr(doc, link, l->name, err) != 0 ||
      mgSdf_pose(doc, link, &l->pose, NULL, NULL, err) != 0 ||
      parseInertial(doc, link, l, stated, err) != 0 || parseSensors(doc, link, r, l, err) != 0)
    return -1;
  int n = countChildren(link, "collision");
  l->geoms = n ? calloc((size_t)n, sizeof *l->geoms) : NULL;
  if (n && !l->geoms) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  for (xmlNode *c = mgSdf_child(link, "collision"); c; c = mgSdf_next(c, "collision")) {
    if (parseCollision(doc, c, r->name, &l->geoms[l->ngeoms], err) != 0) return -1;
    /* the link as written: it stays the collision's after a weld */
    snprintf(l->geoms[l->ngeoms].link, MG_NAME_MAX, "%s", l->name);
    l->ngeoms++;
  }
  return 0;
}

static int findLink(const mgRobotModel *r, const char *name) {
  for (int i = 0; i < r->nlinks; i++)
    if (strcmp(r->links[i].name, name) == 0) return i;
  return -1;
}

/* the <sdf version> of doc is below 1.5: axes are in the model frame there */
static int isSdf14(const mgSdfDoc *doc) {
  xmlNode *root = xmlDocGetRootElement(doc->doc);
  xmlChar *v = root ? xmlGetProp(root, (const xmlChar *)"version") : NULL;
  int old = v && strtod((const char *)v, NULL) < 1.5;
  xmlFree(v);
  return old;
}

/* one <joint>; *fixed is set for a fixed joint (welded by weldFixed) */
static int parseJoint(const mgSdfDoc *doc, const xmlNode *j, mgRobotModel *r, mgJoint *out,
                      int *fixed, mgError *err) {
  char type[32];
  if (nameAttr(doc, j, out->name, err) != 0 ||
      mgSdf_attr(doc, j, "type", type, sizeof type, err) != 0)
    return -1;
  *fixed = strcmp(type, "fixed") == 0;
  if (strcmp(type, "revolute") == 0 || strcmp(type, "continuous") == 0)
    out->type = MG_JOINT_REVOLUTE;
  else if (strcmp(type, "ball") == 0)
    out->type = MG_JOINT_BALL;
  else if (!*fixed)
    return mgSdf_fail(doc, j, err,
                      "joint '%s': type '%s' is not supported (revolute, continuous, ball and "
                      "fixed are)", out->name, type);
  if (childName(doc, j, "parent", out->parent, err) != 0 ||
      childName(doc, j, "child", out->child, err) != 0)
    return -1;
  int child = findLink(r, out->child);
  if (findLink(r, out->parent) < 0)
    return mgSdf_fail(doc, mgSdf_child(j, "parent"), err, "joint '%s': no link named '%s'",
                      out->name, out->parent);
  if (child < 0)
    return mgSdf_fail(doc, mgSdf_child(j, "child"), err, "joint '%s': no link named '%s'",
                      out->name, out->child);
  if (strcmp(out->parent, out->child) == 0)
    return mgSdf_fail(doc, j, err, "joint '%s' joins link '%s' to itself", out->name,
                      out->child);
  if (mgSdf_pose(doc, j, &out->pose, NULL, NULL, err) != 0) return -1;
  double a[3] = {0, 0, 1};
  xmlNode *axis = mgSdf_child(j, "axis"), *xyz = mgSdf_child(axis, "xyz");
  if (out->type != MG_JOINT_REVOLUTE || *fixed) return 0; /* no axis to read */
  if (xyz && mgSdf_numbers(doc, xyz, 3, a, err) != 0) return -1;
  double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(len > 1e-9)) return mgSdf_fail(doc, xyz, err, "joint '%s': <axis><xyz> is zero", out->name);
  for (int i = 0; i < 3; i++) a[i] /= len;
  int parent_frame = isSdf14(doc);
  xmlNode *upmf = mgSdf_child(axis, "use_parent_model_frame");
  if (upmf && mgSdf_bool(doc, upmf, &parent_frame, err) != 0) return -1;
  if (parent_frame) {
    /* the axis is written in the model frame: rotate it into the joint frame */
    mgPose jm = mgPose_compose(&r->links[child].pose, &out->pose);
    for (int i = 0; i < 3; i++)
      out->axis[i] = jm.rot[i] * a[0] + jm.rot[3 + i] * a[1] + jm.rot[6 + i] * a[2];
  } else {
    memcpy(out->axis, a, sizeof a);
  }
  return 0;
}

/* ---- welding fixed joints ---- */

/* R I R^T for a symmetric tensor I (ixx ixy ixz iyy iyz izz) and rotation R (row-major) */
static void rotateInertia(const double R[9], const double I[6], double out[6]) {
  const double M[9] = {I[0], I[1], I[2], I[1], I[3], I[4], I[2], I[4], I[5]};
  double RM[9], F[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      RM[3 * i + j] = R[3 * i] * M[j] + R[3 * i + 1] * M[3 + j] + R[3 * i + 2] * M[6 + j];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      F[3 * i + j] = RM[3 * i] * R[3 * j] + RM[3 * i + 1] * R[3 * j + 1] + RM[3 * i + 2] * R[3 * j + 2];
  const double o[6] = {F[0], F[1], F[2], F[4], F[5], F[8]};
  memcpy(out, o, sizeof o);
}

/* adds mass m with centre c (and tensor I about c) to the point-mass tensor about origin o */
static void addParallelAxis(double sum[6], const double I[6], double m, const double c[3],
                            const double o[3]) {
  double d[3] = {c[0] - o[0], c[1] - o[1], c[2] - o[2]};
  double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  sum[0] += I[0] + m * (dd - d[0] * d[0]);
  sum[1] += I[1] - m * d[0] * d[1];
  sum[2] += I[2] - m * d[0] * d[2];
  sum[3] += I[3] + m * (dd - d[1] * d[1]);
  sum[4] += I[4] - m * d[1] * d[2];
  sum[5] += I[5] + m * (dd - d[2] * d[2]);
}

/* welds link c into link p: one rigid body with both masses about their
 * common centre of mass (frame axes: p's link frame), c's collisions in p's
 * frame; c is removed from r->links */
static int weldLink(mgRobotModel *r, int p, int c, mgError *err) {
  mgLink *P = &r->links[p], *C = &r->links[c];
  mgPose p_inv = mgPose_inverse(&P->pose);
  mgPose c_in_p = mgPose_compose(&p_inv, &C->pose);
  mgPose pc = P->inertial_pose, cc = mgPose_compose(&c_in_p, &C->inertial_pose);
  double m = P->mass_kg + C->mass_kg, com[3], Ip[6], Ic[6], sum[6] = {0};
  for (int i = 0; i < 3; i++) com[i] = (P->mass_kg * pc.pos[i] + C->mass_kg * cc.pos[i]) / m;
  rotateInertia(pc.rot, P->inertia, Ip);
  rotateInertia(cc.rot, C->inertia, Ic);
  addParallelAxis(sum, Ip, P->mass_kg, pc.pos, com);
  addParallelAxis(sum, Ic, C->mass_kg, cc.pos, com);
  mgGeom *geoms = realloc(P->geoms, (size_t)(P->ngeoms + C->ngeoms + 1) * sizeof *geoms);
  if (!geoms) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  P->geoms = geoms;
  for (int k = 0; k < C->ngeoms; k++) {
    mgGeom g = C->geoms[k];
    g.pose = mgPose_compose(&c_in_p, &C->geoms[k].pose);
    P->geoms[P->ngeoms++] = g;
  }
  P->mass_kg = m;
  P->inertial_pose = mgPose_identity();
  memcpy(P->inertial_pose.pos, com, sizeof com);
  memcpy(P->inertia, sum, sizeof sum);
  free(C->geoms);
  memmove(&r->links[c], &r->links[c + 1], (size_t)(r->nlinks - c - 1) * sizeof *r->links);
  r->nlinks--;
  r->nwelded++;
  return 0;
}

/* welds every fixed joint's child to its parent, in file order, and drops
 * those joints; joints naming a welded link name its parent instead */
static int weldFixed(const mgSdfDoc *doc, const xmlNode *model, mgRobotModel *r, int *fixed,
                     mgError *err) {
  const xmlNode *jn = mgSdf_child(model, "joint");
  for (int j = 0; j < r->njoints; j++, jn = mgSdf_next(jn, "joint")) {
    if (!fixed[j]) continue;
    char gone[MG_NAME_MAX], into[MG_NAME_MAX];
    snprintf(gone, sizeof gone, "%s", r->joints[j].child);
    snprintf(into, sizeof into, "%s", r->joints[j].parent);
    if (strcmp(gone, into) == 0)
      return mgSdf_fail(doc, jn, err, "joint '%s': fixed joints close a loop at link '%s'",
                        r->joints[j].name, gone);
    if (weldLink(r, findLink(r, into), findLink(r, gone), err) != 0) return -1;
    for (int k = 0; k < r->njoints; k++) {
      if (strcmp(r->joints[k].parent, gone) == 0) snprintf(r->joints[k].parent, MG_NAME_MAX, "%s", into);
      if (strcmp(r->joints[k].child, gone) == 0) snprintf(r->joints[k].child, MG_NAME_MAX, "%s", into);
    }
  }
  int kept = 0;
  for (int j = 0; j < r->njoints; j++) {
    if (fixed[j]) continue;
    if (strcmp(r->joints[j].parent, r->joints[j].child) == 0)
      return mgError_set(err, MG_EXIT_INPUT, "%s: joint '%s' joins link '%s' to a link welded "
                         "to it by fixed joints", doc->path, r->joints[j].name, r->joints[j].child);
    r->joints[kept++] = r->joints[j];
  }
  r->njoints = kept;
  return 0;
}

/* warns about links that weigh SDF's defaults (1 kg, 1 kg m^2) beside a
 * robot whose other links state far less: a base_footprint or imu_link
 * without <inertial> can triple a small robot's mass */
#define MG_DEFAULT_MASS_WARN 0.05 /* warn when 1 kg is more than this share of the stated mass */
static int warnDefaults(const mgSdfDoc *doc, const xmlNode *model, mgRobotModel *r,
                        const int *stated, mgError *err) {
  double known = 0.0;
  for (int i = 0; i < r->nlinks; i++)
    if (stated[i]) known += r->links[i].mass_kg;
  const xmlNode *ln = mgSdf_child(model, "link");
  for (int i = 0; i < r->nlinks; i++, ln = mgSdf_next(ln, "link")) {
    if (stated[i] == 0 && 1.0 > MG_DEFAULT_MASS_WARN * known) {
      if (addWarning(r, doc, ln, err,
                     "link '%s' has no <inertial>: SDF's default mass 1 kg and inertia 1 kg m^2 "
                     "apply, beside %.3g kg for the links that state theirs", r->links[i].name,
                     known) != 0)
        return -1;
    } else if (stated[i] == 1 && r->links[i].mass_kg < 10.0) {
      if (addWarning(r, doc, ln, err,
                     "link '%s' has a <mass> of %g kg and no <inertia>: SDF's default 1 kg m^2 "
                     "applies (it resists turning like a much larger body)", r->links[i].name,
                     r->links[i].mass_kg) != 0)
        return -1;
    }
  }
  return 0;
}

/* the element's whole text as one finite number, or 0 */
static int plainNumber(const xmlNode *node, double *out) {
  char s[MG_SDF_TEXT_MAX];
  if (mgSdf_content(node, s, sizeof s) != 0) return 0;
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  int ok = end != s && errno != ERANGE && isfinite(v);
  while (ok && isspace((unsigned char)*end)) end++;
  ok = ok && *end == '\0';
  if (ok) *out = v;
  return ok;
}

/* the drive joint element names: ROS 1's, then everyone else's */
static int isJointKey(const char *key, int *right) {
  *right = strcmp(key, "rightJoint") == 0 || strcmp(key, "right_joint") == 0;
  return *right || strcmp(key, "leftJoint") == 0 || strcmp(key, "left_joint") == 0;
}

static int parseDrive(const mgSdfDoc *doc, const xmlNode *plugin, mgRobotModel *r, mgError *err) {
  mgDrive *d = &r->drive;
  xmlChar *file = xmlGetProp(plugin, (const xmlChar *)"filename");
  snprintf(d->plugin, sizeof d->plugin, "%s", file ? (const char *)file : "");
  xmlFree(file);
  d->line = mgSdf_line(plugin);
  for (xmlNode *c = mgSdf_child(plugin, NULL); c; c = mgSdf_next(c, NULL)) {
    const char *key = (const char *)c->name;
    int right;
    if (isJointKey(key, &right)) {
      char *dst = right ? d->right_joint : d->left_joint;
      /* gz-sim lists every wheel of a side; the first one drives */
      if (dst[0]) continue;
      if (mgSdf_text(doc, c, dst, MG_NAME_MAX, err) != 0) return -1;
      int found = 0;
      for (int i = 0; i < r->njoints; i++) found |= strcmp(r->joints[i].name, dst) == 0;
      if (!found) return mgSdf_fail(doc, c, err, "<%s>: no joint named '%s'", key, dst);
      continue;
    }
    /* numbers are parameters; strings (topics, frames, true/false) are Gazebo's */
    double v;
    if (!plainNumber(c, &v)) continue;
    if (strlen(key) >= MG_NAME_MAX)
      return mgSdf_fail(doc, c, err, "plugin parameter name '%.40s...' is too long", key);
    int slot = 0;
    while (slot < d->nparams && strcmp(d->params[slot].key, key) != 0) slot++;
    if (slot == MG_DRIVE_PARAMS_MAX)
      return mgSdf_fail(doc, c, err, "more than %d numeric drive parameters",
                        MG_DRIVE_PARAMS_MAX);
    if (slot == d->nparams) d->nparams++;
    snprintf(d->params[slot].key, MG_NAME_MAX, "%s", key);
    d->params[slot].value = v;
  }
  if (!d->left_joint[0] || !d->right_joint[0])
    return mgSdf_fail(doc, plugin, err,
                      "drive plugin needs <leftJoint> and <rightJoint> (or <left_joint> and "
                      "<right_joint>)");
  if (strcmp(d->left_joint, d->right_joint) == 0)
    return mgSdf_fail(doc, plugin, err, "<leftJoint> and <rightJoint> are the same joint");
  return 0;
}

/* the drive joints must be hinges: a wheel on a fixed or ball joint cannot be driven */
static int checkDriveJoints(const mgSdfDoc *doc, const xmlNode *plugin, const mgRobotModel *r,
                            const int *fixed, mgError *err) {
  for (int i = 0; i < r->njoints; i++) {
    const mgJoint *j = &r->joints[i];
    if (strcmp(j->name, r->drive.left_joint) != 0 && strcmp(j->name, r->drive.right_joint) != 0)
      continue;
    if (fixed[i] || j->type != MG_JOINT_REVOLUTE)
      return mgSdf_fail(doc, plugin, err, "drive joint '%s' is a %s joint; a wheel needs a "
                        "revolute one", j->name, fixed[i] ? "fixed" : "ball");
  }
  return 0;
}

/* farthest horizontal distance from the model origin of geometry g on a
 * link at pose link (model frame) */
static double horizontalReach(const mgPose *link, const mgGeom *g) {
  mgPose m = mgPose_compose(link, &g->pose);
  double best = 0.0, p[3], q[3];
  if (g->type == MG_SHAPE_BOX) {
    for (int k = 0; k < 8; k++) {
      for (int i = 0; i < 3; i++) p[i] = (k >> i & 1 ? 0.5 : -0.5) * g->size[i];
      mgPose_apply(&m, p, q);
      best = fmax(best, hypot(q[0], q[1]));
    }
  } else if (g->type == MG_SHAPE_SPHERE) {
    best = hypot(m.pos[0], m.pos[1]) + g->radius;
  } else if (g->type == MG_SHAPE_CYLINDER) {
    /* the extreme points lie on the two cap circles */
    for (int k = 0; k < 2 * MG_CYLINDER_SAMPLES; k++) {
      double th = 2.0 * MG_PI * (k % MG_CYLINDER_SAMPLES) / MG_CYLINDER_SAMPLES;
      p[0] = g->radius * cos(th);
      p[1] = g->radius * sin(th);
      p[2] = (k < MG_CYLINDER_SAMPLES ? 0.5 : -0.5) * g->length;
      mgPose_apply(&m, p, q);
      best = fmax(best, hypot(q[0], q[1]));
    }
  }
  return best;
}

/* links, joints, the drive plugin and the other plugins, then the welds;
 * stated[nlinks] and fixed[njoints] are scratch */
static int parseParts(const mgSdfDoc *doc, const xmlNode *model, mgRobotModel *r, int *stated,
                      int *fixed, mgError *err) {
  if (!r->links || (mgSdf_child(model, "joint") && !r->joints) || !stated || !fixed)
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  for (xmlNode *l = mgSdf_child(model, "link"); l; l = mgSdf_next(l, "link")) {
    mgLink *link = &r->links[r->nlinks];
    if (parseLink(doc, l, r, link, &stated[r->nlinks], err) != 0) {
      r->nlinks++; /* so its geoms are freed */
      return -1;
    }
    int duplicate = findLink(r, link->name) >= 0;
    r->nlinks++; /* counted first, so a duplicate's geoms are freed too */
    if (duplicate)
      return mgSdf_fail(doc, l, err, "robot '%s': two links named '%s'", r->name, link->name);
  }
  for (xmlNode *j = mgSdf_child(model, "joint"); j; j = mgSdf_next(j, "joint")) {
    mgJoint *joint = &r->joints[r->njoints];
    if (parseJoint(doc, j, r, joint, &fixed[r->njoints], err) != 0) return -1;
    for (int i = 0; i < r->njoints; i++)
      if (strcmp(r->joints[i].name, joint->name) == 0)
        return mgSdf_fail(doc, j, err, "robot '%s': two joints named '%s'", r->name,
                          joint->name);
    r->njoints++;
  }
  const xmlNode *plugin = NULL;
  for (xmlNode *p = mgSdf_child(model, "plugin"); p; p = mgSdf_next(p, "plugin")) {
    if (!isDrivePlugin(p)) {
      char name[MG_NAME_MAX];
      if (mgSdf_attr(doc, p, "name", name, sizeof name, err) != 0 ||
          addSensor(r, name, "plugin", "", p, err) != 0)
        return -1;
      continue;
    }
    if (plugin) return mgSdf_fail(doc, p, err, "robot '%s' has two drive plugins", r->name);
    plugin = p;
  }
  if (!plugin)
    return mgSdf_fail(doc, model, err, "robot '%s' has no differential-drive <plugin>", r->name);
  if (parseDrive(doc, plugin, r, err) != 0 || checkDriveJoints(doc, plugin, r, fixed, err) != 0 ||
      warnDefaults(doc, model, r, stated, err) != 0 || weldFixed(doc, model, r, fixed, err) != 0)
    return -1;
  return 0;
}

static int parseRobot(const mgSdfDoc *doc, const xmlNode *model, mgRobotModel *r, mgError *err) {
  if (nameAttr(doc, model, r->name, err) != 0) return -1;
  if ((size_t)snprintf(r->path, sizeof r->path, "%s", doc->path) >= sizeof r->path)
    return mgError_set(err, MG_EXIT_INPUT, "%s: path too long", doc->path);
  if (mgSdf_child(model, "model") || mgSdf_child(model, "include"))
    return mgSdf_fail(doc, model, err, "robot '%s': nested models are not supported", r->name);
  int nl = countChildren(model, "link"), nj = countChildren(model, "joint");
  if (nl == 0) return mgSdf_fail(doc, model, err, "robot '%s' has no <link>", r->name);
  r->links = calloc((size_t)nl, sizeof *r->links);
  r->joints = nj ? calloc((size_t)nj, sizeof *r->joints) : NULL;
  int *stated = calloc((size_t)nl, sizeof *stated), *fixed = calloc((size_t)nj + 1, sizeof *fixed);
  int rc = parseParts(doc, model, r, stated, fixed, err);
  free(stated);
  free(fixed);
  if (rc != 0) return -1;
  const xmlNode *plugin = NULL;
  for (xmlNode *p = mgSdf_child(model, "plugin"); p && !plugin; p = mgSdf_next(p, "plugin"))
    if (isDrivePlugin(p)) plugin = p;
  /* only geometry that can touch an obstacle counts: ground-only layers
   * (e.g. wheel spheres wider than the real tyre) never meet a wall */
  double layer = mgDrive_param(&r->drive, "obstacleBitmask", MG_COLLIDE_BITMASK_ALL);
  /* checked before the cast: a double outside unsigned's range is undefined there */
  if (!(layer >= 1 && layer <= MG_COLLIDE_BITMASK_ALL) || layer != floor(layer))
    return mgSdf_fail(doc, mgSdf_child(plugin, "obstacleBitmask"), err,
                      "<obstacleBitmask> must be a bitmask from 1 to %u, not %g",
                      MG_COLLIDE_BITMASK_ALL, layer);
  unsigned obstacle_mask = (unsigned)layer;
  int ngeoms = 0;
  for (int i = 0; i < r->nlinks; i++) {
    ngeoms += r->links[i].ngeoms;
    for (int k = 0; k < r->links[i].ngeoms; k++)
      if (r->links[i].geoms[k].collide_bitmask & obstacle_mask)
        r->bounding_radius_m = fmax(r->bounding_radius_m,
                                    horizontalReach(&r->links[i].pose, &r->links[i].geoms[k]));
  }
  if (ngeoms == 0)
    return mgSdf_fail(doc, model, err, "robot '%s' has no <collision> geometry", r->name);
  return 0;
}

int mgRobot_parse(const mgSdfDoc *doc, const xmlNode *model, mgRobotModel *robot,
                  mgError *err) {
  memset(robot, 0, sizeof *robot);
  if (parseRobot(doc, model, robot, err) == 0) return 0;
  mgRobot_free(robot);
  return -1;
}
