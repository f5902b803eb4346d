/* `microga export --format gazebo`: the plan as Gazebo classic plays it
 * back, the way the paper's authors showed their solution. The world file
 * is copied with its robot element replaced:
 *
 *   <include><uri>model://tuktuk</uri>...</include>      (or <model>)
 *     becomes
 *   <actor name="tuktuk_plan">
 *     <link name="chassis"><pose/><visual/>...</link>    the robot's links,
 *     ...                                               visuals only
 *     <script><loop>false</loop><auto_start>true</auto_start>
 *       <trajectory id="0" type="microga_plan">
 *         <waypoint><time>t</time><pose>x y z r p y</pose></waypoint> ...
 *   </actor>
 *
 * An actor moves without physics, so what Gazebo shows is microga's
 * simulated trajectory, not a second simulation. The document is written
 * in ASCII: every name the files hold reaches the output escaped by libxml2. */
#include "export_gazebo.h"

#include <libxml/tree.h>
#include <stdlib.h>
#include <string.h>

#include "model/sdf.h"

/* at most this many waypoints: Gazebo interpolates between them */
#define MG_GAZEBO_WAYPOINTS_MAX 2000

static xmlNode *addText(xmlNode *parent, const char *name, const char *text) {
  return xmlNewTextChild(parent, NULL, (const xmlChar *)name, (const xmlChar *)text);
}

/* the element of doc at line (the robot's include or model), or NULL */
static xmlNode *elementAt(xmlNode *world, int line) {
  for (xmlNode *e = mgSdf_child(world, NULL); e; e = mgSdf_next(e, NULL))
    if (mgSdf_line(e) == line) return e;
  return NULL;
}

/* the robot's links with their poses and visuals (no physics) into actor */
static int copyLinks(const mgWorld *w, xmlNode *actor, mgError *err) {
  mgSdfDoc model;
  if (mgSdf_read(w->robot.path, &model, err) != 0) return -1;
  xmlNode *root = xmlDocGetRootElement(model.doc);
  xmlNode *m = strcmp((const char *)root->name, "model") == 0 ? root : mgSdf_child(root, "model");
  int n = 0;
  for (xmlNode *l = mgSdf_child(m, "link"); l; l = mgSdf_next(l, "link")) {
    xmlNode *copy = xmlNewChild(actor, NULL, (const xmlChar *)"link", NULL);
    xmlChar *name = xmlGetProp(l, (const xmlChar *)"name");
    xmlNewProp(copy, (const xmlChar *)"name", name ? name : (const xmlChar *)"link");
    xmlFree(name);
    for (xmlNode *c = mgSdf_child(l, NULL); c; c = mgSdf_next(c, NULL))
      if (strcmp((const char *)c->name, "pose") == 0 || strcmp((const char *)c->name, "visual") == 0)
        xmlAddChild(copy, xmlDocCopyNode(c, actor->doc, 1));
    n++;
  }
  mgSdf_free(&model);
  if (n == 0) return mgError_set(err, MG_EXIT_INPUT, "%s: the robot has no <link>", w->robot.path);
  return 0;
}

static void addTrajectory(const mgLog *log, xmlNode *actor) {
  xmlNode *script = xmlNewChild(actor, NULL, (const xmlChar *)"script", NULL);
  addText(script, "loop", "false");
  addText(script, "delay_start", "0");
  addText(script, "auto_start", "true");
  xmlNode *traj = xmlNewChild(script, NULL, (const xmlChar *)"trajectory", NULL);
  xmlNewProp(traj, (const xmlChar *)"id", (const xmlChar *)"0");
  xmlNewProp(traj, (const xmlChar *)"type", (const xmlChar *)"microga_plan");
  int every = log->nrecords / MG_GAZEBO_WAYPOINTS_MAX + 1;
  for (int i = 0; i < log->nrecords; i++) {
    if (i % every != 0 && i != log->nrecords - 1) continue;
    const mgLogRecord *r = &log->records[i];
    char t[64], pose[256];
    snprintf(t, sizeof t, "%.6f", r->t_s);
    snprintf(pose, sizeof pose, "%.6f %.6f %.6f %.6f %.6f %.6f", r->pos[0], r->pos[1], r->pos[2],
             r->rpy[0], r->rpy[1], r->rpy[2]);
    xmlNode *wp = xmlNewChild(traj, NULL, (const xmlChar *)"waypoint", NULL);
    addText(wp, "time", t);
    addText(wp, "pose", pose);
  }
}

int mgExport_gazeboWorld(const mgWorld *w, const mgLog *log, FILE *fp, mgError *err) {
  size_t plen = strlen(w->path);
  const char *at = w->robot_at;
  if (strncmp(at, w->path, plen) != 0 || at[plen] != ':')
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s: the gazebo export replaces the world file's own robot, and this "
                       "robot is not in it (--robot?)", w->path);
  if (log->nrecords < 1) return mgError_set(err, MG_EXIT_RUNTIME, "the plan's log is empty");
  mgSdfDoc doc;
  if (mgSdf_read(w->path, &doc, err) != 0) return -1;
  xmlNode *world = mgSdf_child(xmlDocGetRootElement(doc.doc), "world");
  xmlNode *robot = elementAt(world, atoi(at + plen + 1));
  int rc = 0;
  if (!robot) {
    rc = mgError_set(err, MG_EXIT_INPUT, "%s: the robot is not a direct child of <world>",
                     w->robot_at);
  } else {
    xmlNode *actor = xmlNewDocNode(doc.doc, NULL, (const xmlChar *)"actor", NULL);
    char name[MG_NAME_MAX + 8];
    snprintf(name, sizeof name, "%s_plan", w->robot.name);
    xmlNewProp(actor, (const xmlChar *)"name", (const xmlChar *)name);
    rc = copyLinks(w, actor, err);
    if (rc == 0) {
      addTrajectory(log, actor);
      xmlNode *old = xmlReplaceNode(robot, actor);
      xmlFreeNode(old);
      xmlChar *out = NULL;
      int len = 0;
      /* ASCII: anything else in a name becomes a character reference */
      xmlDocDumpFormatMemoryEnc(doc.doc, &out, &len, "ASCII", 1);
      if (!out || len <= 0 || fwrite(out, 1, (size_t)len, fp) != (size_t)len)
        rc = mgError_set(err, MG_EXIT_RUNTIME, "writing the gazebo export failed");
      xmlFree(out);
    } else {
      xmlFreeNode(actor);
    }
  }
  mgSdf_free(&doc);
  return rc;
}
