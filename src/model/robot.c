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
 * inertia, axis 0 0 1, collide_bitmask 0xffff. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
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

static int parseInertial(const mgSdfDoc *doc, const xmlNode *link, mgLink *l, mgError *err) {
  static const char *const keys[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  const double unit[6] = {1, 0, 0, 1, 0, 1}; /* SDF's default inertia */
  xmlNode *in = mgSdf_child(link, "inertial");
  l->mass_kg = 1.0;
  l->inertial_pose = mgPose_identity();
  memcpy(l->inertia, unit, sizeof unit);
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

static int parseLink(const mgSdfDoc *doc, const xmlNode *link, const char *model, mgLink *l,
                     mgError *err) {
  if (nameAttr(doc, link, l->name, err) != 0 ||
      mgSdf_pose(doc, link, &l->pose, NULL, NULL, err) != 0 ||
      parseInertial(doc, link, l, err) != 0)
    return -1;
  int n = countChildren(link, "collision");
  l->geoms = n ? calloc((size_t)n, sizeof *l->geoms) : NULL;
  if (n && !l->geoms) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  for (xmlNode *c = mgSdf_child(link, "collision"); c; c = mgSdf_next(c, "collision")) {
    if (parseCollision(doc, c, model, &l->geoms[l->ngeoms], err) != 0) return -1;
    l->ngeoms++;
  }
  return 0;
}

static int findLink(const mgRobotModel *r, const char *name) {
  for (int i = 0; i < r->nlinks; i++)
    if (strcmp(r->links[i].name, name) == 0) return i;
  return -1;
}

static int parseJoint(const mgSdfDoc *doc, const xmlNode *j, mgRobotModel *r, mgJoint *out,
                      mgError *err) {
  char type[32];
  if (nameAttr(doc, j, out->name, err) != 0 ||
      mgSdf_attr(doc, j, "type", type, sizeof type, err) != 0)
    return -1;
  /* mgJoint has no type: a hinge is the only joint the drive needs */
  if (strcmp(type, "revolute") != 0)
    return mgSdf_fail(doc, j, err, "joint '%s': type '%s' is not supported (revolute only)",
                      out->name, type);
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
  if (xyz && mgSdf_numbers(doc, xyz, 3, a, err) != 0) return -1;
  double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(len > 1e-9)) return mgSdf_fail(doc, xyz, err, "joint '%s': <axis><xyz> is zero", out->name);
  for (int i = 0; i < 3; i++) a[i] /= len;
  int parent_frame = 0;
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

static int parseDrive(const mgSdfDoc *doc, const xmlNode *plugin, mgRobotModel *r, mgError *err) {
  mgDrive *d = &r->drive;
  for (xmlNode *c = mgSdf_child(plugin, NULL); c; c = mgSdf_next(c, NULL)) {
    const char *key = (const char *)c->name;
    if (strcmp(key, "leftJoint") == 0 || strcmp(key, "rightJoint") == 0) {
      char *dst = key[0] == 'l' ? d->left_joint : d->right_joint;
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
    return mgSdf_fail(doc, plugin, err, "drive plugin needs <leftJoint> and <rightJoint>");
  if (strcmp(d->left_joint, d->right_joint) == 0)
    return mgSdf_fail(doc, plugin, err, "<leftJoint> and <rightJoint> are the same joint");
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
  if (!r->links || (nj && !r->joints)) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory");
  for (xmlNode *l = mgSdf_child(model, "link"); l; l = mgSdf_next(l, "link")) {
    mgLink *link = &r->links[r->nlinks];
    if (parseLink(doc, l, r->name, link, err) != 0) {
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
    if (parseJoint(doc, j, r, joint, err) != 0) return -1;
    for (int i = 0; i < r->njoints; i++)
      if (strcmp(r->joints[i].name, joint->name) == 0)
        return mgSdf_fail(doc, j, err, "robot '%s': two joints named '%s'", r->name,
                          joint->name);
    r->njoints++;
  }
  const xmlNode *plugin = NULL;
  for (xmlNode *p = mgSdf_child(model, "plugin"); p; p = mgSdf_next(p, "plugin")) {
    if (!isDrivePlugin(p)) continue;
    if (plugin) return mgSdf_fail(doc, p, err, "robot '%s' has two drive plugins", r->name);
    plugin = p;
  }
  if (!plugin)
    return mgSdf_fail(doc, model, err, "robot '%s' has no differential-drive <plugin>", r->name);
  if (parseDrive(doc, plugin, r, err) != 0) return -1;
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
