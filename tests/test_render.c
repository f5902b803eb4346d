/* Render module tests: a hand-built scene (a rotated wall, a goal, a start,
 * a straight trajectory with a contact) drawn in the top view and read back
 * from its PNG; the pixel of every checked world point comes from the same
 * camera mapping the renderer loads into OpenGL. Also: the perspective view
 * honours that mapping, size and view parsing, the log-vs-world check, and
 * atomic PNG output that leaves nothing behind on failure. Runs without a
 * display (DISPLAY is removed first). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ensure.h"
#include "render_pixels.h"
#include "microga/render.h"

static const double kPi = 3.14159265358979323846;

/* rotation about z by yaw, row-major */
static mgPose poseXyYaw(double x, double y, double z, double yaw) {
  mgPose p;
  memset(&p, 0, sizeof p);
  p.pos[0] = x;
  p.pos[1] = y;
  p.pos[2] = z;
  p.rot[0] = cos(yaw);
  p.rot[1] = -sin(yaw);
  p.rot[3] = sin(yaw);
  p.rot[4] = cos(yaw);
  p.rot[8] = 1;
  return p;
}

/* wall: 1.0 x 0.1 x 0.2 m box at (1, 0.5) turned 90 deg, so it runs along y
 * from 0 to 1 and is 10 cm thick in x; goal (2, -0.5) r 0.2; start (0, 0) +x */
static void buildWorld(mgWorld *w, mgGeom *wall) {
  memset(w, 0, sizeof *w);
  memset(wall, 0, sizeof *wall);
  snprintf(w->name, sizeof w->name, "test");
  snprintf(w->path, sizeof w->path, "some/dir/test.world");
  w->has_ground = 1;
  w->ground.type = MG_SHAPE_PLANE;
  w->ground.normal[2] = 1;
  w->ground.pose = poseXyYaw(0, 0, 0, 0);
  wall->type = MG_SHAPE_BOX;
  wall->size[0] = 1.0;
  wall->size[1] = 0.1;
  wall->size[2] = 0.2;
  wall->pose = poseXyYaw(1.0, 0.5, 0.1, kPi / 2);
  w->nobstacles = 1;
  w->obstacles = wall;
  w->start = poseXyYaw(0, 0, 0, 0);
  w->goal[0] = 2.0;
  w->goal[1] = -0.5;
  w->goal_tolerance_m = 0.2;
  w->robot.bounding_radius_m = 0.08;
}

/* a one-link robot: a 6 cm box that meets obstacles (bitmask 2, the drive's
 * obstacleBitmask) inside a 7 cm sphere that only meets the ground (1) */
static void buildRobot(mgWorld *w, mgLink *link, mgGeom geoms[2]) {
  memset(link, 0, sizeof *link);
  memset(geoms, 0, 2 * sizeof *geoms);
  link->pose = poseXyYaw(0, 0, 0.07, 0);
  geoms[0].type = MG_SHAPE_SPHERE;
  geoms[0].radius = 0.07;
  geoms[0].pose = poseXyYaw(0, 0, 0, 0);
  geoms[0].collide_bitmask = 1;
  geoms[1].type = MG_SHAPE_BOX;
  geoms[1].size[0] = geoms[1].size[1] = 0.06;
  geoms[1].size[2] = 0.05;
  geoms[1].pose = poseXyYaw(0, 0, 0, 0);
  geoms[1].collide_bitmask = 2;
  link->ngeoms = 2;
  link->geoms = geoms;
  w->robot.nlinks = 1;
  w->robot.links = link;
  w->robot.drive.nparams = 1;
  snprintf(w->robot.drive.params[0].key, sizeof w->robot.drive.params[0].key, "obstacleBitmask");
  w->robot.drive.params[0].value = 2;
}

#define NREC 41
/* a straight run from the start (0, 0) to (0.8, -0.8), a contact at (0.6, -0.6) */
static void buildLog(mgLog *log, mgLogRecord *recs, double (*contacts)[4]) {
  memset(log, 0, sizeof *log);
  snprintf(log->header.world, sizeof log->header.world, "elsewhere/test.world");
  for (int i = 0; i < NREC; i++) {
    memset(&recs[i], 0, sizeof recs[i]);
    recs[i].t_s = i * 0.1;
    recs[i].pos[0] = 0.8 * i / (NREC - 1);
    recs[i].pos[1] = -0.8 * i / (NREC - 1);
    recs[i].rpy[2] = -kPi / 4;
  }
  log->nrecords = NREC;
  log->records = recs;
  contacts[0][0] = 3.0;
  contacts[0][1] = 0.6;
  contacts[0][2] = -0.6;
  contacts[0][3] = 0.0;
  log->ncontacts = 1;
  log->contacts = contacts;
  log->result.final_pos[0] = 0.8;
  log->result.final_pos[1] = -0.8;
  log->result.final_rpy[2] = -kPi / 4;
  log->result.sim_seconds = 4.0;
}

/* does colour appear within one pixel of world point (x, y, z)? for 1 px
 * lines, whose pixel may be either neighbour of an exact pixel edge */
static int colourNear(const mgImage *img, const mgCamera *cam, double x, double y, unsigned colour) {
  double p[3] = {x, y, 0}, px[2];
  ENSURE(mgCamera_project(cam, p, px) == 0);
  for (int dj = -1; dj <= 1; dj++)
    for (int di = -1; di <= 1; di++) {
      int i = (int)floor(px[0]) + di, j = (int)floor(px[1]) + dj;
      if (i >= 0 && i < img->width_px && j >= 0 && j < img->height_px &&
          mgImage_pixel(img, i, j) == colour)
        return 1;
    }
  return 0;
}

static int dirEntries(const char *dir) {
  DIR *d = opendir(dir);
  ENSURE(d != NULL);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
  closedir(d);
  return n;
}

static void testParsing(void) {
  int w = 1, h = 1;
  ENSURE(mgRender_parseSize("800x600", &w, &h) == 0 && w == 800 && h == 600);
  ENSURE(mgRender_parseSize("16x8192", &w, &h) == 0 && w == 16 && h == 8192);
  const char *bad[] = {"", "800", "800x", "x600", "800x600x2", "-800x600", "+800x600", "15x600",
                       "8193x600", "800X600", "800 x600", "abcxdef", "0800x0600x", "99999999x1"};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    w = h = 7;
    ENSURE(mgRender_parseSize(bad[k], &w, &h) == -1);
    ENSURE(w == 7 && h == 7);
  }
  mgView v = MG_VIEW_TOP;
  ENSURE(mgRender_parseView("perspective", &v) == 0 && v == MG_VIEW_PERSPECTIVE);
  ENSURE(mgRender_parseView("top", &v) == 0 && v == MG_VIEW_TOP);
  ENSURE(mgRender_parseView("Top", &v) == -1 && v == MG_VIEW_TOP);
  mgRenderDef def = mgRender_defaultDef();
  ENSURE(def.view == MG_VIEW_TOP && def.width_px == 1024 && def.height_px == 768);
}

static void testTopView(const char *dir) {
  mgWorld world;
  mgGeom wall;
  buildWorld(&world, &wall);
  mgLog log;
  mgLogRecord recs[NREC];
  double contacts[1][4];
  buildLog(&log, recs, contacts);

  mgRenderDef def = mgRender_defaultDef();
  def.width_px = 640;
  def.height_px = 400;
  char path[512];
  snprintf(path, sizeof path, "%s/top.png", dir);
  mgError err = {0};
  ENSURE(mgRender_png(&world, &log, &def, path, &err) == 0);
  ENSURE(dirEntries(dir) == 1); /* no temporary file left beside it */
  mgImage img;
  ENSURE(mgPng_read(path, &img, &err) == 0);
  ENSURE(img.width_px == 640 && img.height_px == 400);

  mgCamera cam;
  mgRender_camera(&world, &log, &def, &cam);
  /* square pixels: one metre is as many pixels along x as along y */
  double o[3] = {0, 0, 0}, d[3] = {1, 1, 0}, po[2], pd[2];
  ENSURE(mgCamera_project(&cam, o, po) == 0 && mgCamera_project(&cam, d, pd) == 0);
  ENSURE_NEAR(pd[0] - po[0], po[1] - pd[1], 1e-9);
  ENSURE(pd[0] - po[0] > 50); /* and +y is up in the image */
  /* the whole extent is inside the picture */
  double corners[4][3] = {{-0.08, -0.8, 0}, {2.2, -0.8, 0}, {2.2, 1.0, 0}, {-0.08, 1.0, 0}};
  for (int k = 0; k < 4; k++) {
    double px[2];
    ENSURE(mgCamera_project(&cam, corners[k], px) == 0);
    ENSURE(px[0] >= 0 && px[0] <= 640 && px[1] >= 0 && px[1] <= 400);
  }

  ENSURE(colourAt(&img, &cam, 2.0, -0.5, 0) == MG_COLOR_GOAL);
  ENSURE(colourAt(&img, &cam, 2.12, -0.42, 0) == MG_COLOR_GOAL);
  ENSURE(colourAt(&img, &cam, 2.25, -0.25, 0) == MG_COLOR_GROUND);
  /* wall midpoint and a point on it; just beside it lies ground, which it
   * would cover if its 90 deg yaw were ignored */
  ENSURE(colourAt(&img, &cam, 1.0, 0.5, 0.2) == MG_COLOR_WALL);
  ENSURE(colourAt(&img, &cam, 1.02, 0.93, 0.2) == MG_COLOR_WALL);
  ENSURE(colourAt(&img, &cam, 1.25, 0.55, 0) == MG_COLOR_GROUND);
  ENSURE(colourAt(&img, &cam, 0.75, 0.55, 0) == MG_COLOR_GROUND);
  /* trajectory, the contact on it, the start marker; grid lines at 1 m */
  ENSURE(colourAt(&img, &cam, 0.3, -0.3, 0) == MG_COLOR_PATH);
  ENSURE(colourAt(&img, &cam, 0.45, -0.45, 0) == MG_COLOR_PATH);
  ENSURE(colourAt(&img, &cam, 0.6, -0.6, 0) == MG_COLOR_CONTACT);
  ENSURE(colourAt(&img, &cam, 0.03, 0.0, 0) == MG_COLOR_START);
  /* heading arrow 0.6..1.6 bounding radii (8 cm) ahead of the final pose, at -45 deg */
  ENSURE(colourAt(&img, &cam, 0.8 + 0.088 * cos(kPi / 4), -0.8 - 0.088 * sin(kPi / 4), 0) ==
         MG_COLOR_HEADING);
  ENSURE(colourAt(&img, &cam, 0.8 + 0.088 * cos(kPi / 4), -0.8 + 0.088 * sin(kPi / 4), 0) !=
         MG_COLOR_HEADING);
  ENSURE(colourNear(&img, &cam, 1.0, -0.65, MG_COLOR_GRID));
  ENSURE(colourNear(&img, &cam, 1.55, 0.0, MG_COLOR_GRID));
  ENSURE(colourNear(&img, &cam, 1.55, 0.1, MG_COLOR_GRID_FINE));
  ENSURE(!colourNear(&img, &cam, 1.55, 0.15, MG_COLOR_GRID_FINE));
  mgImage_free(&img);

  /* the world alone: no trajectory where it was, the robot and its heading
   * at the start, drawn as its obstacle layer only (the box, not the sphere) */
  mgLink link;
  mgGeom geoms[2];
  buildRobot(&world, &link, geoms);
  snprintf(path, sizeof path, "%s/world.png", dir);
  ENSURE(mgRender_png(&world, NULL, &def, path, &err) == 0);
  ENSURE(mgPng_read(path, &img, &err) == 0);
  mgRender_camera(&world, NULL, &def, &cam);
  ENSURE(colourAt(&img, &cam, 0.45, -0.45, 0) == MG_COLOR_GROUND);
  ENSURE(colourAt(&img, &cam, 2.0, -0.5, 0) == MG_COLOR_GOAL);
  ENSURE(colourAt(&img, &cam, 1.0, 0.5, 0.2) == MG_COLOR_WALL);
  ENSURE(colourAt(&img, &cam, 0.088, 0.0, 0) == MG_COLOR_HEADING);
  ENSURE(colourAt(&img, &cam, 0.0, 0.02, 0) == MG_COLOR_ROBOT);
  ENSURE(colourAt(&img, &cam, -0.02, -0.02, 0) == MG_COLOR_ROBOT);
  ENSURE(colourAt(&img, &cam, 0.015, 0.05, 0) == MG_COLOR_GROUND); /* off the grid lines */
  ENSURE(colourAt(&img, &cam, -0.05, 0.015, 0) == MG_COLOR_GROUND);
  mgImage_free(&img);

  /* a contact where the robot ends: the dot (7 px = 3.5 cm) shows over the
   * robot's 6 cm box, which shows around it */
  contacts[0][1] = 0.8;
  contacts[0][2] = -0.8;
  ENSURE(mgRender_image(&world, &log, &def, &img, &err) == 0);
  mgRender_camera(&world, &log, &def, &cam);
  ENSURE(colourAt(&img, &cam, 0.8, -0.8, 0) == MG_COLOR_CONTACT);
  ENSURE(colourAt(&img, &cam, 0.8 - 0.025 * sin(kPi / 4), -0.8 - 0.025 * cos(kPi / 4), 0) ==
         MG_COLOR_ROBOT);
  mgImage_free(&img);
}

static void testPerspective(void) {
  mgWorld world;
  mgGeom wall;
  buildWorld(&world, &wall);
  mgRenderDef def = mgRender_defaultDef();
  def.view = MG_VIEW_PERSPECTIVE;
  def.width_px = 320;
  def.height_px = 240;
  mgImage img;
  mgError err = {0};
  ENSURE(mgRender_image(&world, NULL, &def, &img, &err) == 0);
  ENSURE(img.width_px == 320 && img.height_px == 240);
  mgCamera cam;
  mgRender_camera(&world, NULL, &def, &cam);
  /* the goal and ground are unlit even here, so their colours are exact */
  ENSURE(colourAt(&img, &cam, 2.0, -0.5, 0) == MG_COLOR_GOAL);
  ENSURE(colourAt(&img, &cam, 1.5, -0.25, 0) == MG_COLOR_GROUND);
  /* the camera is behind the start: the start is lower in the picture than the goal */
  double s[3] = {0, 0, 0}, g[3] = {2, -0.5, 0}, ps[2], pg[2];
  ENSURE(mgCamera_project(&cam, s, ps) == 0 && mgCamera_project(&cam, g, pg) == 0);
  ENSURE(ps[1] > pg[1]);
  /* a lit wall is neither ground nor background; its shade is not exact */
  unsigned c = colourAt(&img, &cam, 1.0, 0.5, 0.2);
  ENSURE(c != MG_COLOR_GROUND && c != MG_COLOR_BACKGROUND && c != MG_COLOR_GRID);
  ENSURE((c >> 16) > (c & 0xff)); /* reddish, like MG_COLOR_WALL */
  mgImage_free(&img);
}

/* a 2 mm wall in a 64 px map is a twentieth of a pixel thick: it must
 * still show (as a 1 px line), or a big maze's map would lose its walls */
static void testThinWall(void) {
  mgWorld world;
  mgGeom wall;
  buildWorld(&world, &wall);
  wall.size[1] = 0.002;
  mgRenderDef def = mgRender_defaultDef();
  def.width_px = def.height_px = 64;
  mgImage img;
  mgError err = {0};
  ENSURE(mgRender_image(&world, NULL, &def, &img, &err) == 0);
  mgCamera cam;
  mgRender_camera(&world, NULL, &def, &cam);
  for (double y = 0.1; y < 0.95; y += 0.2) ENSURE(colourNear(&img, &cam, 1.0, y, MG_COLOR_WALL));
  ENSURE(!colourNear(&img, &cam, 1.2, 0.5, MG_COLOR_WALL));
  mgImage_free(&img);
}

static void testCheckLog(void) {
  mgWorld world;
  mgGeom wall;
  buildWorld(&world, &wall);
  mgLog log;
  mgLogRecord recs[NREC];
  double contacts[1][4];
  buildLog(&log, recs, contacts);
  mgError err = {0};
  ENSURE(mgRender_checkLog(&world, &log, "a.log", &err) == 0);
  snprintf(log.header.world, sizeof log.header.world, "worlds/maze2.world");
  ENSURE(mgRender_checkLog(&world, &log, "a.log", &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "a.log") && strstr(err.msg, "maze2.world"));
  buildLog(&log, recs, contacts);
  recs[0].pos[0] = 0.5; /* starts half a metre from the start */
  err.status = 0;
  ENSURE(mgRender_checkLog(&world, &log, "b.log", &err) == -1 && err.status == MG_EXIT_INPUT);
  buildLog(&log, recs, contacts);
  recs[20].pos[0] = 9.0; /* 6.8 m beyond the extent's right edge (x 2.2) */
  err.status = 0;
  ENSURE(mgRender_checkLog(&world, &log, "c.log", &err) == -1 && err.status == MG_EXIT_INPUT);
  recs[20].pos[0] = 6.0; /* 3.8 m beyond: a long plan in an open stage */
  ENSURE(mgRender_checkLog(&world, &log, "c.log", &err) == 0);
  log.header.world[0] = '\0'; /* no world recorded: only the geometry is checked */
  ENSURE(mgRender_checkLog(&world, &log, "c.log", &err) == 0);
}

static void testUnwritable(const char *dir) {
  mgWorld world;
  mgGeom wall;
  buildWorld(&world, &wall);
  mgRenderDef def = mgRender_defaultDef();
  def.width_px = def.height_px = 64;
  char path[512];
  mgError err = {0};
  /* a missing directory, and a regular file used as a directory */
  snprintf(path, sizeof path, "%s/missing/out.png", dir);
  ENSURE(mgRender_png(&world, NULL, &def, path, &err) == -1);
  ENSURE(err.status == MG_EXIT_RUNTIME && strstr(err.msg, "out.png"));
  snprintf(path, sizeof path, "%s/plain", dir);
  FILE *fp = fopen(path, "w");
  ENSURE(fp && fclose(fp) == 0);
  snprintf(path, sizeof path, "%s/plain/out.png", dir);
  err.status = 0;
  ENSURE(mgRender_png(&world, NULL, &def, path, &err) == -1 && err.status == MG_EXIT_RUNTIME);
  /* an existing directory as the output: the rename fails, nothing remains */
  snprintf(path, sizeof path, "%s/adir", dir);
  ENSURE(mkdir(path, 0755) == 0);
  err.status = 0;
  ENSURE(mgRender_png(&world, NULL, &def, path, &err) == -1 && err.status == MG_EXIT_RUNTIME);
  ENSURE(dirEntries(dir) == 2); /* plain and adir */
  ENSURE(rmdir(path) == 0);
  snprintf(path, sizeof path, "%s/plain", dir);
  ENSURE(unlink(path) == 0);
  /* an image size outside the bounds is refused before any GL work */
  def.width_px = 8193;
  snprintf(path, sizeof path, "%s/big.png", dir);
  ENSURE(mgRender_png(&world, NULL, &def, path, &err) == -1);
  ENSURE(dirEntries(dir) == 0);
  /* reading something that is not a PNG */
  mgImage img;
  ENSURE(mgPng_read("no-such-file.png", &img, &err) == -1 && err.status == MG_EXIT_INPUT);
}

int main(void) {
  unsetenv("DISPLAY");
  char dir[] = "render-test.XXXXXX";
  ENSURE(mkdtemp(dir) != NULL);
  testParsing();
  testTopView(dir);
  char path[512];
  snprintf(path, sizeof path, "%s/top.png", dir);
  ENSURE(unlink(path) == 0);
  snprintf(path, sizeof path, "%s/world.png", dir);
  ENSURE(unlink(path) == 0);
  testPerspective();
  testThinWall();
  testCheckLog();
  testUnwritable(dir);
  ENSURE(rmdir(dir) == 0);
  printf("render: all checks passed\n");
  return 0;
}
