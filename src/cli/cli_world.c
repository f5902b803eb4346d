/* `microga world --world FILE`: loads a world file the way every other
 * subcommand does and prints what microga understood of it (obstacles in
 * world coordinates, start, goal, physics, robot), one line per item, so a
 * world can be checked before an optimisation is spent on it: it refuses
 * what mgWorld_check refuses and warns, as the optimiser does, when the
 * distance field finds the robot closed in. --json gives the same as one
 * object for programs (a peer planner): every collision with its shape and
 * its pose in the world frame, the robot's as placed at its start. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "microga/distfield.h"
#include "microga/geom.h"
#include "microga/rundir.h"

static void usage(FILE *fp) {
  fputs("usage: microga world --world FILE [--robot model://NAME] [--json]\n"
        "Loads FILE (as written, then in MICROGA_WORLD_PATH, then the bundled worlds/)\n"
        "and prints its obstacles, start, goal, physics and robot; --json prints one\n"
        "JSON object: models, their links and collision shapes, each with its world\n"
        "pose [x, y, z, roll, pitch, yaw] (m, rad; the robot's at its start), lights,\n"
        "start, goal.\n"
        "--robot model://NAME puts that robot at the world's start in place of its own.\n"
        "The robot's sensors and other plugins are listed: microga records them and\n"
        "simulates none.\n"
        "Warns on stderr when the robot looks closed in (no way to the goal keeps its\n"
        "bounding radius clear of the obstacles).\n"
        "Exit status: 0 loaded, 2 usage error, 3 bad world file.\n",
        fp);
}

/* ---- --json: models -> links -> collisions, as SDF nests them ---- */

/* a collision: name, world pose (x y z m, roll pitch yaw rad), shape */
static void jsonShape(const mgGeom *g, const mgPose *world, FILE *fp) {
  fputs("{\"name\":", fp);
  mgJson_string(fp, g->name);
  double rpy[3];
  mgPose_rpy(world, rpy);
  /* + 0.0: a -0 angle is written 0 */
  fprintf(fp, ",\"pose\":[%.17g,%.17g,%.17g,%.17g,%.17g,%.17g]", world->pos[0] + 0.0,
          world->pos[1] + 0.0, world->pos[2] + 0.0, rpy[0] + 0.0, rpy[1] + 0.0, rpy[2] + 0.0);
  switch (g->type) {
  case MG_SHAPE_BOX:
    fprintf(fp, ",\"shape\":\"box\",\"size\":[%.17g,%.17g,%.17g]}", g->size[0], g->size[1],
            g->size[2]);
    break;
  case MG_SHAPE_CYLINDER:
    fprintf(fp, ",\"shape\":\"cylinder\",\"radius\":%.17g,\"length\":%.17g}", g->radius,
            g->length);
    break;
  case MG_SHAPE_SPHERE:
    fprintf(fp, ",\"shape\":\"sphere\",\"radius\":%.17g}", g->radius);
    break;
  case MG_SHAPE_PLANE:
    fprintf(fp, ",\"shape\":\"plane\",\"normal\":[%.17g,%.17g,%.17g]}", g->normal[0],
            g->normal[1], g->normal[2]);
    break;
  }
}

/* static geometry (n geoms, poses in the world frame) regrouped into models and links:
 * the loader adds a model's collisions one after another */
static void jsonStatic(const mgGeom *g, int n, const char *kind, int *first, FILE *fp) {
  for (int i = 0; i < n; i++) {
    int new_model = i == 0 || strcmp(g[i].model, g[i - 1].model) != 0;
    int new_link = new_model || strcmp(g[i].link, g[i - 1].link) != 0;
    if (new_model) {
      fputs(*first ? "" : "]}]},", fp);
      *first = 0;
      fputs("{\"name\":", fp);
      mgJson_string(fp, g[i].model);
      fprintf(fp, ",\"kind\":\"%s\",\"links\":[", kind);
    } else if (new_link) {
      fputs("]},", fp);
    } else {
      fputc(',', fp);
    }
    if (new_link) {
      fputs("{\"name\":", fp);
      mgJson_string(fp, g[i].link);
      fputs(",\"collisions\":[", fp);
    }
    jsonShape(&g[i], &g[i].pose, fp);
  }
}

/* the link a robot collision was written in (welds keep it) */
static const char *geomLink(const mgLink *l, int k) {
  return l->geoms[k].link[0] ? l->geoms[k].link : l->name;
}

static void openLink(const char *name, int *n, FILE *fp) {
  fputs((*n)++ ? ",{\"name\":" : "{\"name\":", fp);
  mgJson_string(fp, name);
  fputs(",\"collisions\":[", fp);
}

static void printJson(const mgWorld *w, FILE *fp) {
  fputs("{\"world\":", fp);
  mgJson_string(fp, w->name);
  fputs(",\"models\":[", fp);
  int first = 1;
  /* the ground is kept apart from the obstacles, so it is a model of its own */
  if (w->has_ground) jsonStatic(&w->ground, 1, "ground", &first, fp);
  jsonStatic(w->obstacles, w->nobstacles, "static", &first, fp);
  if (!first) fputs("]}]},", fp);
  const mgRobotModel *r = &w->robot;
  fputs("{\"name\":", fp);
  mgJson_string(fp, r->name);
  fputs(",\"kind\":\"robot\",\"links\":[", fp);
  /* links as the file writes them: a link welded to its parent by a fixed
   * joint is one body for the simulation, but keeps its collisions' names;
   * each collision where the robot starts: start * link * collision */
  mgPose start = mgPose_fromXyzRpy(w->start_xyzrpy);
  int nlinks = 0;
  for (int i = 0; i < r->nlinks; i++) {
    const mgLink *l = &r->links[i];
    mgPose link = mgPose_compose(&start, &l->pose);
    if (l->ngeoms == 0) openLink(l->name, &nlinks, fp);
    for (int k = 0; k < l->ngeoms; k++) {
      if (k == 0 || strcmp(geomLink(l, k), geomLink(l, k - 1)) != 0) {
        if (k) fputs("]}", fp);
        openLink(geomLink(l, k), &nlinks, fp);
      } else {
        fputc(',', fp);
      }
      mgPose at = mgPose_compose(&link, &l->geoms[k].pose);
      jsonShape(&l->geoms[k], &at, fp);
    }
    fputs("]}", fp);
  }
  /* the goal's link holds only a visual: microga keeps its centre and radius */
  fputs("]},{\"name\":\"goal\",\"kind\":\"goal\",\"links\":[]}],\"lights\":[", fp);
  for (int i = 0; i < w->nlights; i++) {
    if (i) fputc(',', fp);
    mgJson_string(fp, w->lights[i]);
  }
  const double *s = w->start_xyzrpy;
  fprintf(fp, "],\"start\":[%.17g,%.17g,%.17g,%.17g,%.17g,%.17g]", s[0], s[1], s[2], s[3], s[4],
          s[5]);
  fprintf(fp, ",\"goal\":[%.17g,%.17g],\"goal_tolerance_m\":%.17g}\n", w->goal[0], w->goal[1],
          w->goal_tolerance_m);
}

/* the optimiser's check of a closed-in robot, on the field it would build
 * for the default plan (the paper's codec: moves x the longest advance) */
static int warnClosedIn(const mgWorld *w, mgError *err) {
  mgCodec codec = mgCodec_default();
  mgDistfieldDef def = mgDistfield_planDef(w, &codec);
  mgDistfield *field;
  if (mgDistfield_build(w, w->goal, &def, &field, err) != 0) return -1;
  char msg[sizeof err->msg];
  if (mgDistfield_checkStart(field, w, msg, sizeof msg))
    fprintf(stderr, "microga: warning: %s\n", msg);
  mgDistfield_free(field);
  return 0;
}

int mgCli_world(int argc, char **argv) {
  const char *name = NULL, *robot = NULL;
  int json = 0;
  const mgCliOption opts[] = {
      {"world", 0, &name, NULL}, {"json", 0, NULL, &json}, {"robot", 0, &robot, NULL}};
  int rc = mgCli_parseArgs("world", argc, argv, opts, MG_CLI_NOPTS(opts), usage);
  if (rc >= 0) return rc;
  if (!name) {
    fprintf(stderr, "microga: world: --world FILE is required\n");
    usage(stderr);
    return MG_EXIT_USAGE;
  }
  mgWorld *world;
  int status = mgCli_loadWorldRobot(name, robot, &world);
  if (status != 0) return status;
  mgError err = {0};
  if (mgWorld_check(world, &err) != 0 || warnClosedIn(world, &err) != 0) {
    mgWorld_free(world);
    return mgCli_fail(&err);
  }
  if (json)
    printJson(world, stdout);
  else
    mgWorld_print(world, stdout);
  mgWorld_free(world);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "microga: world: cannot write the output\n");
    return MG_EXIT_RUNTIME;
  }
  return MG_EXIT_OK;
}
