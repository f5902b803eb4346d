/* Geodesic distance field: distances around a wall computed by hand (a
 * straight line where the goal is in sight, tangents and arcs around the
 * inflated wall end where it is not), the field's treatment of blocked and
 * off-grid points, the guide fitness rules, maze2's S-passage, the shipped
 * worlds' fields pinned cell by cell, the grid bound to the robot's reach,
 * reachability of the goal, and a stop signal during a build. */
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/distfield.h"

static const double kPi = 3.14159265358979323846;

/* a world with one wall box (x 0.99..1.01, y -1..1), start (2, 0) */
static void wallWorld(mgWorld *w, mgGeom *wall) {
  memset(w, 0, sizeof *w);
  memset(wall, 0, sizeof *wall);
  wall->type = MG_SHAPE_BOX;
  wall->size[0] = 0.02, wall->size[1] = 2.0, wall->size[2] = 0.2;
  double p[6] = {1.0, 0.0, 0.1, 0, 0, 0};
  wall->pose = mgPose_fromXyzRpy(p);
  w->nobstacles = 1;
  w->obstacles = wall;
  double s[6] = {2.0, 0.0, 0.0, 0, 0, 0};
  w->start = mgPose_fromXyzRpy(s);
}

/* within the grid's error: never shorter than the true path by more than
 * a cell or two, never longer than 3% (16-neighbour direction error) */
static void ensureGeodesic(double got, double want) {
  if (!(got >= want - 0.02 && got <= want * 1.03 + 0.02)) {
    fprintf(stderr, "geodesic %.5f m, expected %.5f m\n", got, want);
    exit(1);
  }
}

static void testWall(void) {
  mgWorld w;
  mgGeom wall;
  wallWorld(&w, &wall);
  const double goal[2] = {0.0, 0.0}, r = 0.1;
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = r;
  mgDistfield *f;
  mgError err = {0};
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == 0);

  /* in sight of the goal: straight lines */
  ensureGeodesic(mgDistfield_distance(f, 0.5, 0.0), 0.5);
  ensureGeodesic(mgDistfield_distance(f, 0.0, 0.7), 0.7);
  ensureGeodesic(mgDistfield_distance(f, -0.3, -0.8), hypot(0.3, 0.8));
  ENSURE_NEAR(mgDistfield_distance(f, 0.0, 0.0), 0.0, 0.01);

  /* behind the wall, (2, 0): tangent from the goal to the circle of radius
   * r around the corner (0.99, 1), arc to the top, 2 cm along the top, the
   * mirrored arc and tangent down to (2, 0) */
  double d = hypot(0.99, 1.0), t = sqrt(d * d - r * r);
  double tangent_angle = atan2(-1.0, -0.99) + 2 * kPi - acos(r / d); /* where the tangent touches */
  double want = 2 * t + 2 * r * (tangent_angle - kPi / 2) + 0.02;
  ENSURE(want > 2.9 && want < 3.0); /* the hand figure itself: ~2.97 m, 2 m in a straight line */
  ensureGeodesic(mgDistfield_distance(f, 2.0, 0.0), want);
  /* just past the wall end the path is a tangent and a short arc */
  double y = 1.3; /* (1.0, 1.3) is in sight of the goal over the wall's top */
  ENSURE(!mgDistfield_blocked(f, 1.0, y));
  ensureGeodesic(mgDistfield_distance(f, 1.0, y), hypot(1.0, y));

  /* blocked: inside the wall and within r of it; still finite and ranked
   * by how far the point is from the free space on its own side */
  ENSURE(mgDistfield_blocked(f, 1.0, 0.0));
  ENSURE(mgDistfield_blocked(f, 0.93, 0.0));
  ENSURE(!mgDistfield_blocked(f, 0.85, 0.0));
  double in_wall = mgDistfield_distance(f, 0.98, 0.0), near = mgDistfield_distance(f, 0.93, 0.0);
  ENSURE(isfinite(in_wall) && in_wall >= 0.98 && in_wall < 1.05);
  ENSURE(near >= 0.92 && near < in_wall);
  /* on the start's side of the wall, the way on from that side: the
   * goal's side, 2 cm away through the wall, does not count */
  ENSURE(mgDistfield_blocked(f, 1.08, 0.0));
  double edge = mgDistfield_distance(f, 1.13, 0.0); /* free, round the top: ~2.7 m */
  double back = mgDistfield_distance(f, 1.08, 0.0), deeper = mgDistfield_distance(f, 1.03, 0.0);
  ENSURE(!mgDistfield_blocked(f, 1.13, 0.0) && edge > 2.6);
  ENSURE(back > edge + 0.03 && back < edge + 0.07 && deeper > back + 0.04);

  /* off the grid: the straight line to the border is added */
  ensureGeodesic(mgDistfield_distance(f, 0.0, 10.0), 10.0);
  ENSURE(mgDistfield_blocked(f, 0.0, 10.0));
  ENSURE(mgDistfield_distance(f, NAN, 0.0) == MG_FITNESS_FAILED);

  /* the guide fitness */
  mgEvaluation ev;
  memset(&ev, 0, sizeof ev);
  ev.failure = MG_EVAL_OK;
  ev.sim.final_pos[0] = 2.0;
  ev.distance_m = 2.0;
  ensureGeodesic(mgDistfield_fitness(f, &ev, 0.3), want); /* behind the wall: geodesic */
  ev.sim.final_pos[0] = 0.1, ev.distance_m = 0.1, ev.reached = 1;
  ENSURE(mgDistfield_fitness(f, &ev, 0.3) == 0.1); /* reached: the plain distance */
  ev.reached = 0, ev.collided = 1;
  ev.sim.contact_pos[0] = 0.93;
  ENSURE_NEAR(mgDistfield_fitness(f, &ev, 0.3), near + 0.3, 1e-12); /* contact + penalty */
  /* a crash into the thin wall from the start's side, its centre 7 cm from
   * the wall at first contact, scores worse than stopping 20 cm short of
   * it on the same side: the goal's side is not credited to the crash */
  ev.sim.contact_pos[0] = 1.08, ev.distance_m = 1.08;
  double crash = mgDistfield_fitness(f, &ev, 0.3);
  ev.collided = 0, ev.sim.final_pos[0] = 1.21, ev.distance_m = 1.21;
  double short_of_it = mgDistfield_fitness(f, &ev, 0.3);
  ENSURE(short_of_it > edge && short_of_it < edge + 0.02);
  ENSURE(crash > short_of_it + 0.3);
  mgFitness_failed(MG_EVAL_CRASH, &ev);
  ENSURE(mgDistfield_fitness(f, &ev, 0.3) == MG_FITNESS_FAILED);
  mgDistfield_free(f);

  /* bad definitions are usage errors */
  def.cell_m = 0;
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) != 0 && err.status == MG_EXIT_USAGE);
  ENSURE(f == NULL);
}

/* maze2: the S through the inner walls' ends is longer than the straight
 * line, and a point under the first wall must go round it */
static void testMaze2(void) {
  const char *src = getenv("MICROGA_SOURCE_DIR");
  char path[4096];
  snprintf(path, sizeof path, "%s/worlds/maze2.world", src ? src : "..");
  mgWorld *w;
  mgError err = {0};
  ENSURE(mgWorld_load(path, &w, &err) == 0);
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = w->robot.bounding_radius_m;
  mgDistfield *f;
  ENSURE(mgDistfield_build(w, w->goal, &def, &f, &err) == 0);
  double start = mgDistfield_distance(f, 0.0, 0.0);
  /* hand estimate: tangent to the circle of radius R (bounding radius +
   * half a wall) round (0.5, 0), the crossing tangent between that circle
   * and the one round (1, 0), tangent on to the goal, plus the arcs: ~2.1 m against 2 m straight */
  ENSURE(start > 2.05 && start < 2.3);
  ENSURE(mgDistfield_blocked(f, 0.5, -0.3) && mgDistfield_blocked(f, 1.0, 0.3));
  ENSURE(!mgDistfield_blocked(f, 0.75, 0.0));
  /* (0.3, -0.5) is 1.77 m from the goal in a line but must climb over the
   * first wall's end: farther than (0.75, 0.3), 1.29 m in a line and one wall away */
  double under = mgDistfield_distance(f, 0.3, -0.5), between = mgDistfield_distance(f, 0.75, 0.3);
  ENSURE(under > between + 0.5);
  ENSURE(between > hypot(1.25, 0.3) + 0.1);
  mgDistfield_free(f);
  mgWorld_free(w);
}

static mgWorld *loadShipped(const char *name) {
  const char *src = getenv("MICROGA_SOURCE_DIR");
  char path[4096];
  snprintf(path, sizeof path, "%s/worlds/%s.world", src ? src : "..", name);
  mgWorld *w;
  mgError err = {0};
  if (mgWorld_load(path, &w, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  return w;
}

/* the shipped worlds' fields, as the optimiser builds them (the default
 * plan's reach, 6 x 50 cm) and over the whole world, are bit for bit the
 * recorded ones (the rasteriser of every cell against every obstacle, and
 * the second pass keyed by the way in from the nearest reached cell), so
 * the improved algorithm's pinned results stay what they were */
static void testShippedPinned(void) {
  static const struct {
    const char *world;
    int nx, ny;
    uint64_t hash;
  } pins[] = {
      {"obstacle1", 270, 145, 0xc8b9d5ce3ae34095ULL},
      {"obstacle2", 270, 220, 0x17af598977e0c207ULL},
      {"maze2", 371, 221, 0x68c5701e0afce45eULL},
      {"paper-maze", 371, 221, 0x9b7a9b6482d4475cULL},
      {"maze10x10", 1071, 1071, 0x76d0b9158748a8ecULL},
  };
  for (size_t k = 0; k < sizeof pins / sizeof pins[0]; k++) {
    mgWorld *w = loadShipped(pins[k].world);
    mgDistfieldDef def = mgDistfield_defaultDef();
    def.inflate_m = w->robot.bounding_radius_m;
    /* the big maze once (its build is the slow one), the others both ways */
    for (int bounded = k == 4 ? 1 : 0; bounded <= 1; bounded++) {
      def.reach_m = bounded ? 3.0 : 0.0;
      mgDistfield *f;
      mgError err = {0};
      ENSURE(mgDistfield_build(w, w->goal, &def, &f, &err) == 0);
      double h;
      int nx, ny;
      mgDistfield_size(f, &h, &nx, &ny);
      uint64_t hash = mgDistfield_hash(f);
      if (h != 0.01 || nx != pins[k].nx || ny != pins[k].ny || hash != pins[k].hash) {
        fprintf(stderr, "%s (reach %g m): grid %d x %d of %g m, hash %016llx; want %d x %d, %016llx\n",
                pins[k].world, def.reach_m, nx, ny, h, (unsigned long long)hash, pins[k].nx,
                pins[k].ny, (unsigned long long)pins[k].hash);
        exit(1);
      }
      mgDistfield_free(f);
    }
    mgWorld_free(w);
  }
}

/* a box obstacle of size sx x sy (m), 20 cm high, centred on (x, y) */
static mgGeom boxAt(double x, double y, double sx, double sy) {
  mgGeom g;
  memset(&g, 0, sizeof g);
  g.type = MG_SHAPE_BOX;
  g.size[0] = sx, g.size[1] = sy, g.size[2] = 0.2;
  double p[6] = {x, y, 0.1, 0, 0, 0};
  g.pose = mgPose_fromXyzRpy(p);
  return g;
}

/* an obstacle at (1e6, 1e6) used to stretch the grid to hundreds of
 * metres a cell; bound to the robot's reach the grid keeps its 1 cm cells
 * and the wall's geodesic stays the hand figure */
static void testFarObstacle(void) {
  mgWorld w;
  mgGeom g[2];
  wallWorld(&w, &g[0]);
  g[1] = boxAt(1e6, 1e6, 0.1, 0.1);
  w.obstacles = g;
  w.nobstacles = 2;
  const double goal[2] = {0.0, 0.0};
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = 0.1;
  mgDistfield *f;
  mgError err = {0};
  def.max_cells = 10000; /* enough to show it, quickly */
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == 0);
  double h;
  mgDistfield_size(f, &h, NULL, NULL);
  ENSURE(h > 1000); /* the whole world (reach 0): the cells grow */
  mgDistfield_free(f);
  def.max_cells = mgDistfield_defaultDef().max_cells;
  def.reach_m = 3.0;
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == 0);
  int nx, ny;
  mgDistfield_size(f, &h, &nx, &ny);
  ENSURE(h == 0.01);
  /* x from the goal's side of the wall, -0.35, to the start + reach +
   * 1.35 = 6.35; y from the wall's end, -1.35, to 0 + 3 + 1.35 */
  ENSURE(nx == 670 && ny == 570);
  double d = hypot(0.99, 1.0), t = sqrt(d * d - 0.01);
  double want = 2 * t + 2 * 0.1 * (atan2(-1.0, -0.99) + 2 * kPi - acos(0.1 / d) - kPi / 2) + 0.02;
  ensureGeodesic(mgDistfield_distance(f, 2.0, 0.0), want);
  mgDistfield_free(f);
  def.reach_m = NAN;
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) != 0 && err.status == MG_EXIT_USAGE);
}

/* the goal is reached through free cells from the start, also from a
 * start within the inflation of the wall; not from inside a closed ring */
static void testReaches(void) {
  mgWorld w;
  mgGeom g[5];
  wallWorld(&w, &g[0]);
  const double goal[2] = {0.0, 0.0}, r = 0.1;
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = r;
  mgDistfield *f;
  mgError err = {0};
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == 0);
  ENSURE(mgDistfield_reaches(f, 2.0, 0.0, r));
  ENSURE(mgDistfield_blocked(f, 1.1, 0.0) && mgDistfield_reaches(f, 1.1, 0.0, r));
  mgDistfield_free(f);
  /* a ring of four walls 30 cm around (2, 0): 20 cm of free floor inside */
  g[1] = boxAt(2.3, 0.0, 0.02, 0.62);
  g[2] = boxAt(1.7, 0.0, 0.02, 0.62);
  g[3] = boxAt(2.0, 0.3, 0.62, 0.02);
  g[4] = boxAt(2.0, -0.3, 0.62, 0.02);
  w.obstacles = g;
  w.nobstacles = 5;
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == 0);
  ENSURE(!mgDistfield_blocked(f, 2.0, 0.0));
  ENSURE(!mgDistfield_reaches(f, 2.0, 0.0, r));
  ENSURE(mgDistfield_reaches(f, 0.5, 0.0, r));
  mgDistfield_free(f);
  /* one wall of the ring gone: out through the gap */
  w.nobstacles = 4;
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == 0);
  ENSURE(mgDistfield_reaches(f, 2.0, 0.0, r));
  mgDistfield_free(f);
}

/* a wall plane is rasterised by a binary search per row: every cell must
 * still be blocked exactly when the plane's own distance test says so
 * (the same arithmetic as the field's, which a half plane at an angle
 * puts to work on every row) */
static void testWallPlane(void) {
  mgWorld w;
  mgGeom g[2];
  wallWorld(&w, &g[0]);
  memset(&g[1], 0, sizeof g[1]);
  g[1].type = MG_SHAPE_PLANE;
  g[1].normal[0] = -1.0, g[1].normal[1] = 0.0, g[1].normal[2] = 0.0;
  double p[6] = {2.25, 0.0, 0.0, 0, 0, 0.4}; /* facing the start, turned by 0.4 rad */
  g[1].pose = mgPose_fromXyzRpy(p);
  w.obstacles = g;
  w.nobstacles = 2;
  const double goal[2] = {0.0, 0.0}, r = 0.1;
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = r;
  mgDistfield *f;
  mgError err = {0};
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == 0);
  double h, x0, y0;
  int nx, ny;
  mgDistfield_size(f, &h, &nx, &ny);
  mgDistfield_origin(f, &x0, &y0);
  const mgPose *ps = &g[1].pose;
  double n[3];
  for (int k = 0; k < 3; k++)
    n[k] = ps->rot[k * 3 + 0] * g[1].normal[0] + ps->rot[k * 3 + 1] * g[1].normal[1] +
           ps->rot[k * 3 + 2] * g[1].normal[2];
  double hn = hypot(n[0], n[1]);
  long plane_cells = 0, partial_rows = 0;
  for (int j = 0; j < ny; j++) {
    int in_row = 0;
    for (int i = 0; i < nx; i++) {
      double x = x0 + (i + 0.5) * h, y = y0 + (j + 0.5) * h;
      double s = ((x - ps->pos[0]) * n[0] + (y - ps->pos[1]) * n[1]) / hn;
      int plane = (s > 0 ? s : 0.0) <= r;
      /* the box wall lies at x 0.99..1.01, y -1..1: far from the plane */
      if (x > 1.5) ENSURE(mgDistfield_cellBlocked(f, i, j) == plane);
      plane_cells += plane;
      in_row += plane;
    }
    partial_rows += in_row > 0 && in_row < nx;
  }
  ENSURE(plane_cells > 1000 && partial_rows > ny / 2); /* most rows hold its boundary */
  ENSURE(mgDistfield_reaches(f, 2.0, 0.0, r));
  mgDistfield_free(f);
}

/* a SIGTERM pending (blocked, as the optimiser keeps it) before the build
 * of a field of millions of cells stops it with 128 + SIGTERM */
static void testSignal(void) {
  mgWorld w;
  mgGeom g[2];
  wallWorld(&w, &g[0]);
  g[1] = boxAt(0.5, -0.5, 0.5, 0.5); /* a big footprint: much to rasterise */
  w.obstacles = g;
  w.nobstacles = 2;
  const double goal[2] = {0.0, 0.0};
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = 0.1;
  def.cell_m = 0.001; /* 2.7 x 2.35 m of 1 mm cells, grown to 1.5 mm: 2.8 M cells */
  sigset_t term, old;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  ENSURE(sigprocmask(SIG_BLOCK, &term, &old) == 0);
  ENSURE(raise(SIGTERM) == 0);
  mgDistfield *f;
  mgError err = {0};
  ENSURE(mgDistfield_build(&w, goal, &def, &f, &err) == -1);
  ENSURE(err.status == 128 + SIGTERM && f == NULL);
  ENSURE(strstr(err.msg, "interrupted by SIGTERM") != NULL);
  int sig;
  ENSURE(sigwait(&term, &sig) == 0 && sig == SIGTERM); /* taken: no longer pending */
  ENSURE(sigprocmask(SIG_SETMASK, &old, NULL) == 0);
}

int main(void) {
  testWall();
  testMaze2();
  testShippedPinned();
  testFarObstacle();
  testReaches();
  testWallPlane();
  testSignal();
  puts("distfield: ok");
  return 0;
}
