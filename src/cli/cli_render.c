/* `microga render`: draws a world, and optionally a state log's trajectory,
 * into a PNG (see include/microga/render.h for views and colours).
 *
 *   microga render --world FILE [--log FILE] -o FILE.png
 *                  [--view top|perspective] [--size WxH] [--goal X,Y] [--tolerance R]
 *
 * The log must belong to the world (mgRender_checkLog); the picture is
 * rendered whole in memory and then written atomically, so a failure never
 * leaves a partial PNG. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "microga/render.h"

/* --tolerance bounds (m): a goal disc from a millimetre to 10 m */
#define MIN_TOLERANCE_M 0.001
#define MAX_TOLERANCE_M 10.0

static void usage(FILE *fp) {
  fputs("usage: microga render --world FILE [--log FILE] -o FILE.png\n"
        "                      [--view top|perspective] [--size WxH]\n"
        "                      [--goal X,Y] [--tolerance R]\n"
        "  --world FILE   world to draw (SDF); found like `microga --world`\n"
        "  --log FILE     state log whose trajectory, contacts and final pose to draw\n"
        "  -o FILE.png    output picture, written atomically (also --output FILE.png)\n"
        "  --view V       top (orthographic map, default) or perspective\n"
        "  --size WxH     picture size in pixels, each 16..8192 (default 1024x768)\n"
        "  --goal X,Y     draw the goal here (m) instead of the world's, as a run\n"
        "                 given --goal used it\n"
        "  --tolerance R  goal tolerance radius (m) to draw\n",
        fp);
}

int mgCli_render(int argc, char **argv) {
  const char *world_name = NULL, *log_name = NULL, *out = NULL;
  mgRenderDef def = mgRender_defaultDef();
  double goal[2] = {0, 0}, tolerance_m = 0; /* overrides, as the optimiser run takes them */
  int have_goal;
  const char *goal_text = NULL, *tolerance_text = NULL, *view_text = NULL, *size_text = NULL;
  const mgCliOption opts[] = {
      {"world", 0, &world_name, NULL},     {"log", 0, &log_name, NULL},
      {"output", 'o', &out, NULL},         {"goal", 0, &goal_text, NULL},
      {"tolerance", 0, &tolerance_text, NULL}, {"view", 0, &view_text, NULL},
      {"size", 0, &size_text, NULL},
  };
  int rc = mgCli_parseArgs("render", argc, argv, opts, MG_CLI_NOPTS(opts), usage);
  if (rc >= 0) return rc;
  if (goal_text && mgCli_parseXY("--goal", goal_text, goal) != 0) return MG_EXIT_USAGE;
  have_goal = goal_text != NULL;
  if (tolerance_text && mgCli_parseDouble("--tolerance", tolerance_text, MIN_TOLERANCE_M,
                                          MAX_TOLERANCE_M, &tolerance_m) != 0)
    return MG_EXIT_USAGE;
  if (view_text && mgRender_parseView(view_text, &def.view) != 0) {
    fprintf(stderr, "microga: --view expects top or perspective, not '%s'\n", view_text);
    return MG_EXIT_USAGE;
  }
  if (size_text && mgRender_parseSize(size_text, &def.width_px, &def.height_px) != 0) {
    fprintf(stderr, "microga: --size expects WxH with each %d..%d pixels, not '%s'\n",
            MG_RENDER_SIZE_MIN, MG_RENDER_SIZE_MAX, size_text);
    return MG_EXIT_USAGE;
  }
  if (!world_name || !out) {
    fprintf(stderr, "microga: render needs --world FILE and -o FILE.png\n");
    usage(stderr);
    return MG_EXIT_USAGE;
  }

  mgWorld *world = NULL;
  int status = mgCli_loadWorld(world_name, &world);
  if (status != 0) return status;
  /* the world's own path (found on MICROGA_WORLD_PATH) and the log */
  const char *const inputs[][2] = {{"--world", world->path}, {"--log", log_name}};
  if (mgCli_checkNotInput("render", "-o", out, inputs, 2) != 0) {
    mgWorld_free(world);
    return MG_EXIT_USAGE;
  }
  if (have_goal) memcpy(world->goal, goal, sizeof goal);
  if (tolerance_m > 0) world->goal_tolerance_m = tolerance_m;
  mgError err = {0};
  if (mgRender_pngFromLog(world, log_name, &def, out, &err) != 0) status = mgCli_fail(&err);
  mgWorld_free(world);
  return status;
}
