/* sim: the physics numbers come from the SDF. maze2 without its
 * <constraints> block runs bit-identically to the shipped file (the
 * defaults are the values it writes out); a changed <erp>, <cfm>,
 * <contact_max_correcting_vel> or <contact_surface_layer> there, a changed
 * wall <mu> in the world or a changed rim <mu> of the robot changes where a
 * plan that slides along a wall ends. The model's surfaces read as written. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/sim.h"

static char *readWorld(const char *name, char *path, size_t size) {
  snprintf(path, size, "%s/worlds/%s", getenv("MICROGA_SOURCE_DIR"), name);
  FILE *fp = fopen(path, "rb");
  ENSURE(fp != NULL);
  static char text[1 << 16];
  size_t n = fread(text, 1, sizeof text - 1, fp);
  ENSURE(n > 0 && n < sizeof text - 1);
  text[n] = '\0';
  fclose(fp);
  return text;
}

/* the shipped text with the first `from` after `anchor` (NULL: the start)
 * replaced by `to`, loaded */
static mgWorld *variant(const char *text, const char *path, const char *anchor, const char *from,
                        const char *to) {
  static char edited[1 << 16];
  const char *at = anchor ? strstr(text, anchor) : text;
  ENSURE(at != NULL);
  at = strstr(at, from);
  if (!at) fprintf(stderr, "no '%s' in the world\n", from);
  ENSURE(at != NULL);
  snprintf(edited, sizeof edited, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
  mgWorld *w = NULL;
  mgError err = {0};
  if (mgWorld_loadString(edited, strlen(edited), path, &w, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  return w;
}

/* turn toward the inner wall x = 0.5 (y < 0) and push along it, whole plan */
static mgSimResult slide(const mgWorld *w) {
  mgPlan plan;
  mgError err = {0};
  ENSURE(mgPlan_parse("turn -25; advance 60", "slide", &plan, &err) == 0);
  mgSimDef def = mgSim_defaultDef();
  def.stop_at_contact = 0;
  mgSimResult r;
  if (mgSim_run(w, &plan, &def, NULL, &r, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  return r;
}

static int samePose(const mgSimResult *a, const mgSimResult *b) {
  for (int i = 0; i < 3; i++)
    if (a->final_pos[i] != b->final_pos[i] || a->final_rpy[i] != b->final_rpy[i]) return 0;
  return a->sim_seconds == b->sim_seconds && a->collided == b->collided;
}

int main(void) {
  char path[4096];
  const char *text = readWorld("maze2.world", path, sizeof path);
  mgWorld *shipped = loadBundledWorld("maze2.world");
  ENSURE(shipped->physics.erp == 0.2 && shipped->physics.cfm == 1e-5);
  ENSURE(shipped->physics.contact_surface_layer_m == 0.0002);
  ENSURE(shipped->physics.contact_max_correcting_mps == 1.0);
  /* the model's surfaces as written: wheel spheres 1.0, rims and chassis 0.2 */
  const mgRobotModel *r = &shipped->robot;
  ENSURE(strcmp(r->links[0].geoms[0].name, "body") == 0 && r->links[0].geoms[0].mu == 0.2);
  ENSURE(strcmp(r->links[1].geoms[0].name, "left_wheel_ground") == 0 && r->links[1].geoms[0].mu == 1.0);
  ENSURE(strcmp(r->links[1].geoms[1].name, "left_wheel_rim") == 0 && r->links[1].geoms[1].mu == 0.2);
  ENSURE(shipped->obstacles[0].mu == 1.0 && shipped->ground.mu == 100.0);
  mgSimResult base = slide(shipped);
  ENSURE(base.collided);
  printf("shipped: (%.6f, %.6f) yaw %.6f\n", base.final_pos[0], base.final_pos[1], base.final_rpy[2]);

  /* no <constraints>: the defaults are the values the shipped world writes */
  const char *block_start = strstr(text, "<constraints>");
  const char *block_end = strstr(text, "</constraints>");
  ENSURE(block_start && block_end);
  char block[1024];
  snprintf(block, sizeof block, "%.*s", (int)(block_end + strlen("</constraints>") - block_start),
           block_start);
  mgWorld *w = variant(text, path, NULL, block, "");
  mgSimResult same = slide(w);
  ENSURE(samePose(&same, &base));
  mgWorld_free(w);

  /* each constraint and the wall's friction change the outcome */
  const char *edits[][3] = {
      {NULL, "<erp>0.2</erp>", "<erp>0.8</erp>"},
      {NULL, "<cfm>1e-05</cfm>", "<cfm>0.01</cfm>"},
      {NULL, "<contact_max_correcting_vel>1.0<", "<contact_max_correcting_vel>0.01<"},
      {NULL, "<contact_surface_layer>0.0002<", "<contact_surface_layer>0.005<"},
      /* the wall the robot slides along: x = 0.5, y < 0 */
      {"<model name=\"inner_wall_1\">", "<collision name=\"collision\">",
       "<collision name=\"collision\"><surface><friction><ode><mu>0</mu></ode></friction></surface>"},
  };
  for (size_t i = 0; i < sizeof edits / sizeof edits[0]; i++) {
    w = variant(text, path, edits[i][0], edits[i][1], edits[i][2]);
    mgSimResult other = slide(w);
    printf("%s: (%.6f, %.6f) yaw %.6f\n", edits[i][2], other.final_pos[0], other.final_pos[1],
           other.final_rpy[2]);
    ENSURE(!samePose(&other, &base));
    mgWorld_free(w);
  }

  /* the robot's rim friction is the rims' own <mu> */
  mgWorld *rims = loadBundledWorld("maze2.world");
  for (int l = 1; l <= 2; l++) rims->robot.links[l].geoms[1].mu = 0.9;
  mgSimResult grippy = slide(rims);
  printf("rims mu 0.9: (%.6f, %.6f) yaw %.6f\n", grippy.final_pos[0], grippy.final_pos[1],
         grippy.final_rpy[2]);
  ENSURE(!samePose(&grippy, &base));
  mgWorld_free(rims);

  /* a bad value is refused with its line */
  static char bad[1 << 16];
  const char *at = strstr(text, "<erp>0.2</erp>");
  snprintf(bad, sizeof bad, "%.*s<erp>1.5</erp>%s", (int)(at - text), text, at + strlen("<erp>0.2</erp>"));
  mgError err = {0};
  ENSURE(mgWorld_loadString(bad, strlen(bad), path, &w, &err) == -1 && err.status == MG_EXIT_INPUT);
  ENSURE(strstr(err.msg, "<erp> 1.5 is out of range") != NULL);
  mgWorld_free(shipped);
  return 0;
}
