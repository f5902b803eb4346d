/* Internal: the SDF reading toolkit shared by the world loader (world.c)
 * and the robot model parser (robot.c).
 *
 * sdf.c parses XML with libxml2 under hard limits (no DTD, no entities, no
 * network, bounded size and depth), turns libxml2's errors into
 * "file:line: message", and reads the typed values SDF is made of: numbers,
 * poses, booleans, names and collision geometry. It also resolves
 * model://NAME URIs to a model's SDF file. robot.c turns a robot <model>
 * into an mgRobotModel. Nothing here keeps state between calls. */
#ifndef MICROGA_SDF_H
#define MICROGA_SDF_H

#include <libxml/tree.h>
#include <stdint.h>

#include "microga/common.h"
#include "microga/geom.h"

struct mgRobotModel; /* world.h */

/* world and model files larger than this are not SDF we mean to read */
#define MG_SDF_FILE_MAX (16u << 20) /* bytes */
/* any coordinate, size or angle beyond this is a typo, not a maze */
#define MG_SDF_VALUE_LIMIT 1.0e6
#define MG_SDF_TEXT_MAX 8192 /* bytes of an element's text the readers take, whitespace too */
/* the newest SDF version microga reads (model.config may offer several) */
#define MG_SDF_VERSION_MAX 1.6

/* a parsed document and the name its messages use */
typedef struct mgSdfDoc {
  xmlDocPtr doc;
  char path[4096];
  uint64_t hash; /* FNV-1a 64 of the bytes parsed (hash.h) */
} mgSdfDoc;

/* reads and parses a file (size-checked before reading); MG_EXIT_INPUT on error */
int mgSdf_read(const char *path, mgSdfDoc *doc, mgError *err);
/* parses len bytes of XML; name is used in messages */
int mgSdf_parse(const char *xml, size_t len, const char *name, mgSdfDoc *doc, mgError *err);
void mgSdf_free(mgSdfDoc *doc);

/* first element child of parent called name (any name when NULL), or NULL */
xmlNode *mgSdf_child(const xmlNode *parent, const char *name);
/* the next element sibling after node called name (any when NULL), or NULL */
xmlNode *mgSdf_next(const xmlNode *node, const char *name);
int mgSdf_line(const xmlNode *node);
/* sets err to "path:line: message" (MG_EXIT_INPUT) and returns -1 */
int mgSdf_fail(const mgSdfDoc *doc, const xmlNode *node, mgError *err, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* node's text (xmlNodeGetContent's, without its allocation) into buf;
 * -1 when it does not fit (buf then holds what did) */
int mgSdf_content(const xmlNode *node, char *buf, size_t size);
/* attribute name's value into buf: 1, 0 when node has none (buf ""), -1
 * when it does not fit */
int mgSdf_prop(const xmlNode *node, const char *name, char *buf, size_t size);
/* an element's text, trimmed, into buf; error when longer than size - 1 */
int mgSdf_text(const mgSdfDoc *doc, const xmlNode *node, char *buf, size_t size, mgError *err);
/* an attribute's value into buf ("" when absent); error when too long */
int mgSdf_attr(const mgSdfDoc *doc, const xmlNode *node, const char *name, char *buf,
               size_t size, mgError *err);
/* exactly n finite numbers (whitespace separated) in node's text */
int mgSdf_numbers(const mgSdfDoc *doc, const xmlNode *node, int n, double *out, mgError *err);
/* the number in child `name` of parent, or fallback when there is no such child */
int mgSdf_childNumber(const mgSdfDoc *doc, const xmlNode *parent, const char *name,
                      double fallback, double *out, mgError *err);
/* as mgSdf_childNumber, and the value must be > 0 */
int mgSdf_childPositive(const mgSdfDoc *doc, const xmlNode *parent, const char *name,
                        double fallback, double *out, mgError *err);
/* a <collision>'s <surface><friction><ode><mu>: >= 0, MG_DEFAULT_MU when absent */
int mgSdf_surfaceMu(const mgSdfDoc *doc, const xmlNode *collision, double *mu, mgError *err);
/* true|false|1|0 in node's text */
int mgSdf_bool(const mgSdfDoc *doc, const xmlNode *node, int *out, mgError *err);
/* parent's <pose> child: 6 numbers, identity when absent; xyzrpy and
 * present may be NULL */
int mgSdf_pose(const mgSdfDoc *doc, const xmlNode *parent, mgPose *pose, double xyzrpy[6],
               int *present, mgError *err);

/* the <geometry> of a <collision> or <visual>: box, cylinder, sphere or
 * plane, with sizes checked; any other shape is an error naming it. Fills
 * type and sizes only (pose, names and bitmask are the caller's). */
int mgSdf_geometry(const mgSdfDoc *doc, const xmlNode *owner, mgGeom *geom, mgError *err);

/* resolves a model URI written at node of doc to the model's SDF file:
 * model://NAME is looked up in each MICROGA_MODEL_PATH dir, then each
 * GAZEBO_MODEL_PATH dir, then the bundled worlds/models/; file://PATH is
 * a model directory (or SDF file) relative to doc's directory. A model
 * directory's model.config names the file (default model.sdf). */
/* It writes the model.config it read into config (config->path "" when it
 * read none; config->doc is always NULL), with the hash of its bytes, so a
 * world's loader can list every file a load depends on. */
int mgSdf_findModel(const mgSdfDoc *doc, const xmlNode *node, const char *uri, char *path,
                    size_t path_size, mgSdfDoc *config, mgError *err);

/* the bundled worlds/ directory into buf: the source tree's, then the
 * installed one, then <dir of /proc/self/exe>/../share/microga/worlds;
 * -1 when none exists */
int mgSdf_bundledDir(char *buf, size_t size);

/* does this <sdf> root hold lights and no model (model://sun)? */
int mgSdf_isLightOnly(const xmlNode *root);
/* refuses an <actor> with file:line and the converter to use; always -1 */
int mgSdf_refuseActor(const mgSdfDoc *doc, const xmlNode *actor, mgError *err);

/* --- robot.c --- */

/* fills robot from a robot <model> element (non-static, with a drive plugin) */
int mgRobot_parse(const mgSdfDoc *doc, const xmlNode *model, struct mgRobotModel *robot,
                  mgError *err);
/* does this <model> carry a differential-drive plugin? */
int mgRobot_hasDrive(const xmlNode *model);
/* frees the links and joints and zeroes robot */
void mgRobot_free(struct mgRobotModel *robot);

#endif
