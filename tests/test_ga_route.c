/* The distance field's shortest way as a plan (src/search/route.c) and the
 * improved micro-GA that starts from it: on maze2 the route's moves,
 * driven as commanded (turns in place, straight advances) from the start,
 * end within the goal's tolerance without crossing an inflated wall; with
 * fewer moves than the trace's chords the route takes the fewest moves
 * maze2 needs (4), the chromosome holds its first three and they get
 * nearer by about their length; and the GA's first population holds
 * the route as its last member, the other four the same random plans as
 * without it. The legs --robust starts from: see testLegs; the encoder's
 * heading over 85 moves: testEncodeHeading. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "search/ga_improved.h"
#include "microga/optimiser.h"
#include "microga/clearmap.h"
#include "microga/rng.h"
#include "microga/route.h"
#include "microga/spread.h"

typedef struct Maze {
  mgWorld *world;
  mgDistfield *field, *margin;
} Maze;

static void loadMaze2(Maze *m) {
  const char *src = getenv("MICROGA_SOURCE_DIR");
  char path[4096];
  snprintf(path, sizeof path, "%s/worlds/maze2.world", src ? src : "..");
  mgError err = {0};
  ENSURE(mgWorld_load(path, &m->world, &err) == 0);
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = m->world->robot.bounding_radius_m;
  ENSURE(mgDistfield_build(m->world, m->world->goal, &def, &m->field, &err) == 0);
  def.inflate_m += MG_ROUTE_MARGIN_M;
  ENSURE(mgDistfield_build(m->world, m->world->goal, &def, &m->margin, &err) == 0);
}

static void freeMaze(Maze *m) {
  mgDistfield_free(m->field);
  mgDistfield_free(m->margin);
  mgWorld_free(m->world);
}

static int route(const Maze *m, const mgCodec *codec, mgChromosome *c) {
  const double *s = m->world->start_xyzrpy;
  return mgRoute_chromosome(m->margin, m->field, s[0], s[1], s[5],
                            0.5 * m->world->goal_tolerance_m, codec, c);
}

/* drives the plan as commanded from the start; returns the number of
 * centimetre samples inside the fitness field's inflated walls and puts
 * the end point in end[] */
static int driveIn(const Maze *m, const mgDistfield *walls, const mgCodec *codec,
                   const mgChromosome *c, double end[2]) {
  mgPlan plan;
  mgCodec_decode(codec, c, &plan);
  double x = m->world->start_xyzrpy[0], y = m->world->start_xyzrpy[1];
  double heading = m->world->start_xyzrpy[5];
  int blocked = 0;
  for (int i = 0; i < plan.n; i++) {
    if (plan.cmd[i].type == MG_CMD_TURN) {
      heading += plan.cmd[i].value * MG_RAD_PER_DEG;
      continue;
    }
    for (double cm = 1.0; cm <= plan.cmd[i].value; cm += 1.0)
      blocked += mgDistfield_blocked(walls, x + cm / 100.0 * cos(heading),
                                     y + cm / 100.0 * sin(heading));
    x += plan.cmd[i].value / 100.0 * cos(heading);
    y += plan.cmd[i].value / 100.0 * sin(heading);
  }
  end[0] = x, end[1] = y;
  return blocked;
}

static int drive(const Maze *m, const mgCodec *codec, const mgChromosome *c, double end[2]) {
  return driveIn(m, m->field, codec, c, end);
}

static void testMaze2(void) {
  Maze m;
  loadMaze2(&m);
  mgCodec codec = mgCodec_default();
  mgChromosome c;
  int moves = route(&m, &codec, &c);
  /* maze2 needs 4 moves of 50 cm; the chords' ends lie on the trace */
  printf("maze2 route: %d moves\n", moves);
  ENSURE(moves >= 4 && moves <= 6);
  ENSURE(c.nbits == mgCodec_bits(&codec));
  double end[2];
  ENSURE(drive(&m, &codec, &c, end) == 0);
  double miss = hypot(end[0] - m.world->goal[0], end[1] - m.world->goal[1]);
  printf("maze2 route ends %.3f m from the goal\n", miss);
  ENSURE(miss <= 0.5 * m.world->goal_tolerance_m + 0.02);
  /* the unused moves stand still */
  mgPlan plan;
  mgCodec_decode(&codec, &c, &plan);
  for (int i = 2 * moves; i < plan.n; i++) ENSURE(fabs(plan.cmd[i].value) < 0.05);

  /* 3 moves, fewer than the trace's chords: the fewest moves instead,
   * of which the chromosome holds the first three, up to 1.5 m nearer.
   * maze2's way round the inflated walls is 2.10 m (the field's distance
   * at the start): 4 moves of at most 50 cm would have to follow it within
   * a few cm to end 15 cm from the goal; the search's moves take 5 */
  mgCodec three = codec;
  three.moves = 3;
  mgChromosome t;
  int fewest = route(&m, &three, &t);
  printf("maze2 with 3 moves: the way takes %d\n", fewest);
  ENSURE(fewest == 5);
  ENSURE(t.nbits == mgCodec_bits(&three));
  ENSURE(drive(&m, &three, &t, end) == 0);
  const double *s = m.world->start_xyzrpy;
  double gain = mgDistfield_distance(m.field, s[0], s[1]) -
                mgDistfield_distance(m.field, end[0], end[1]);
  printf("3 moves of the route: %.3f m nearer\n", gain);
  ENSURE(gain > 1.0 && gain <= 1.5 + 0.02);

  /* as many moves as the route says it takes get there: every move's
   * length is within the longest advance (a move snapped to a cell centre
   * after its ray was checked could be 2.8 cm longer, and the decoded
   * plan, clamped to 50 cm, fell short) and clear between its ends */
  for (int n = 4; n <= 5; n++) {
    mgCodec k = codec;
    k.moves = n;
    mgChromosome r;
    int need = route(&m, &k, &r);
    if (need > n) continue;
    ENSURE(drive(&m, &k, &r, end) == 0);
    miss = hypot(end[0] - m.world->goal[0], end[1] - m.world->goal[1]);
    printf("maze2 with %d moves: the route takes %d and ends %.3f m from the goal\n", n, need,
           miss);
    ENSURE(miss <= 1.5 * 0.5 * m.world->goal_tolerance_m + 0.005);
  }
  freeMaze(&m);
}

static mgDistfield *inflated(const Maze *m, double margin_m) {
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = m->world->robot.bounding_radius_m + margin_m;
  mgDistfield *f;
  mgError err = {0};
  ENSURE(mgDistfield_build(m->world, m->world->goal, &def, &f, &err) == 0);
  return f;
}

/* --robust's start (mgRoute_legs): on maze2 with 9 cm beyond the robot's
 * radius, 4 straight legs in the plan's 6 moves, split where a leg is
 * longer than an advance with an exact 0 deg turn (short turns), kept out
 * of the 9 cm inflation and ending at the goal's centre; at 7 cm a cut
 * for the fewest legs takes 7 moves in 3 legs where the fewest moves take
 * 6 in 4; at 15 cm the way from the start is shut, and nothing is written */
static void testLegs(void) {
  Maze m;
  loadMaze2(&m);
  mgCodec codec = mgCodec_default();
  codec.short_turns = 1;
  const double *s = m.world->start_xyzrpy;
  mgDistfield *field = inflated(&m, 0.09), *wide = inflated(&m, 0.13);
  mgChromosome c;
  int moves = mgRoute_legs(wide, field, NULL, s[0], s[1], s[5], 0.02, &codec, &c, NULL);
  printf("maze2 legs at 9 cm: %d moves\n", moves);
  ENSURE(moves == 6);
  mgPlan plan;
  mgCodec_decode(&codec, &c, &plan);
  int straight = 0;
  for (int i = 0; i < plan.n; i += 2) {
    straight += plan.cmd[i].value == 0.0;
    ENSURE(plan.cmd[i + 1].value > 0 && plan.cmd[i + 1].value <= codec.advance_max_cm);
  }
  printf("maze2 legs: %d moves straight on\n", straight);
  ENSURE(straight == 2);
  double end[2];
  ENSURE(driveIn(&m, field, &codec, &c, end) == 0);
  double miss = hypot(end[0] - m.world->goal[0], end[1] - m.world->goal[1]);
  printf("maze2 legs end %.4f m from the goal's centre\n", miss);
  ENSURE(miss <= 0.03);
  /* cut for the fewest legs instead: at 7 cm maze2's way takes 6 moves in
   * 4 legs or 7 in 3 (a turn other than 0 deg starts each), the second
   * out of the same inflation and ending at the goal's centre too */
  mgCodec roomy = codec;
  roomy.moves = 12;
  mgDistfield *f7 = inflated(&m, 0.07), *w7 = inflated(&m, 0.11);
  const mgRouteLegsDef legs_first = {NULL, NULL, 0, NULL, NULL, 0, 1, NULL};
  const mgRouteLegsDef *cuts[2] = {NULL, &legs_first};
  int want_moves[2] = {6, 7}, want_legs[2] = {4, 3};
  for (int k = 0; k < 2; k++) {
    mgChromosome legs;
    int n = mgRoute_legs(w7, f7, cuts[k], s[0], s[1], s[5], 0.02, &roomy, &legs, NULL);
    mgCodec_decode(&roomy, &legs, &plan);
    int turns = 0;
    for (int i = 0; i < plan.n; i += 2) turns += plan.cmd[i].value != 0.0;
    printf("maze2 at 7 cm cut for the fewest %s: %d moves in %d legs\n", k ? "legs" : "moves", n,
           turns);
    ENSURE(n == want_moves[k] && turns == want_legs[k]);
    ENSURE(driveIn(&m, f7, &roomy, &legs, end) == 0);
    ENSURE(hypot(end[0] - m.world->goal[0], end[1] - m.world->goal[1]) <= 0.03);
  }
  /* the field's own clearance map skips chord points, not legs: both cuts
   * come out bit for bit as without it */
  mgClearmap *f7_clear;
  mgError err = {0};
  ENSURE(mgClearmap_build(f7, &f7_clear, &err) == 0);
  for (int k = 0; k < 2; k++) {
    mgRouteLegsDef with = {NULL, NULL, 0, NULL, NULL, 0, k, f7_clear};
    mgChromosome read_all, skipped;
    int n = mgRoute_legs(w7, f7, cuts[k], s[0], s[1], s[5], 0.02, &roomy, &read_all, NULL);
    ENSURE(mgRoute_legs(w7, f7, &with, s[0], s[1], s[5], 0.02, &roomy, &skipped, NULL) == n);
    ENSURE(memcmp(&read_all, &skipped, sizeof read_all) == 0);
  }
  mgClearmap_free(f7_clear);
  mgDistfield_free(f7);
  mgDistfield_free(w7);
  /* without short turns no gene decodes to exactly 0 deg: the nearest */
  mgCodec plain = codec;
  plain.short_turns = 0;
  mgChromosome p;
  ENSURE(mgRoute_legs(wide, field, NULL, s[0], s[1], s[5], 0.02, &plain, &p, NULL) == 6);
  mgCodec_decode(&plain, &p, &plan);
  for (int i = 0; i < plan.n; i += 2) ENSURE(plan.cmd[i].value != 0.0);
  mgDistfield_free(field);
  mgDistfield_free(wide);
  field = inflated(&m, 0.15), wide = inflated(&m, 0.19);
  mgChromosome untouched = c;
  ENSURE(mgRoute_legs(wide, field, NULL, s[0], s[1], s[5], 0.02, &codec, &c, NULL) == 0);
  ENSURE(memcmp(&c, &untouched, sizeof c) == 0);
  mgDistfield_free(field);
  mgDistfield_free(wide);
  freeMaze(&m);
}

/* a field's grid: its cell (m), cells and corner */
typedef struct Grid {
  double h, x0, y0;
  int nx, ny;
} Grid;

/* maze2, its fitness field's clearance map into *map and its grid */
static void loadMapped(Maze *m, mgClearmap **map, Grid *g) {
  loadMaze2(m);
  mgError err = {0};
  ENSURE(mgClearmap_build(m->field, map, &err) == 0);
  mgDistfield_size(m->field, &g->h, &g->nx, &g->ny);
  mgDistfield_origin(m->field, &g->x0, &g->y0);
}

/* a random point of the grid */
static void anyPoint(const Grid *g, mgRng *rng, double *p) {
  p[0] = g->x0 + g->nx * g->h * mgRng_double(rng);
  p[1] = g->y0 + g->ny * g->h * mgRng_double(rng);
}

/* p lies on the grid */
static int onGrid(const Grid *g, const double *p) {
  return p[0] > g->x0 && p[1] > g->y0 && p[0] < g->x0 + g->nx * g->h &&
         p[1] < g->y0 + g->ny * g->h;
}

/* the clearance map (clearmap.h) against a brute-force search of the
 * nearest blocked cell, at every 7th cell of maze2's field */
static void testClearmap(void) {
  Maze m;
  mgClearmap *map;
  Grid g;
  loadMapped(&m, &map, &g);
  const double h = g.h, x0 = g.x0, y0 = g.y0;
  const int nx = g.nx, ny = g.ny;
  int checked = 0;
  for (int j = 0; j < ny; j += 7)
    for (int i = 0; i < nx; i += 7) {
      double best = hypot(nx, ny);
      for (int q = 0; q < ny; q++)
        for (int p = 0; p < nx; p++)
          if (mgDistfield_cellBlocked(m.field, p, q)) best = fmin(best, hypot(p - i, q - j));
      double want = best > 0 ? (best - 0.5) * h : 0.0;
      double got = mgClearmap_at(map, x0 + (i + 0.5) * h, y0 + (j + 0.5) * h);
      ENSURE(fabs(got - want) < 1e-9);
      checked++;
    }
  printf("clearance map: %d cells as a brute-force search gives\n", checked);
  ENSURE(checked > 100);
  /* off the grid: no clearance */
  ENSURE(mgClearmap_at(map, x0 - 1.0, y0) == 0.0);
  ENSURE(mgClearmap_cell(map, x0 - 1.0, y0) == 0.0);
  /* a cell's clearance less its diagonal vouches for the points that near
   * any point of it (what the cuts' chords skip on): 20000 random pairs,
   * none of them blocked, and a vouch of the cell's full clearance would
   * reach a blocked cell */
  mgRng rng;
  mgRng_seed(&rng, 9);
  int vouched = 0, overreach = 0;
  for (int k = 0; k < 20000; k++) {
    double p[2];
    anyPoint(&g, &rng, p);
    double c = mgClearmap_cell(map, p[0], p[1]), a = 2.0 * MG_PI * mgRng_double(&rng);
    if (mgDistfield_blocked(m.field, p[0], p[1])) {
      ENSURE(c == 0.0);
      continue;
    }
    double safe = (c - 1.5 * h) * mgRng_double(&rng), full = c * (0.9 + 0.1 * mgRng_double(&rng));
    double q[2] = {p[0] + safe * cos(a), p[1] + safe * sin(a)};
    if (safe > 0 && onGrid(&g, q)) {
      ENSURE(!mgDistfield_blocked(m.field, q[0], q[1]));
      vouched++;
    }
    double r[2] = {p[0] + full * cos(a), p[1] + full * sin(a)};
    overreach += onGrid(&g, r) && mgDistfield_blocked(m.field, r[0], r[1]);
  }
  printf("clearance map: %d points vouched for, none blocked; %d reached at the full clearance\n",
         vouched, overreach);
  ENSURE(vouched > 5000 && overreach > 0);
  mgClearmap_free(map);
  freeMaze(&m);
}

/* one execution of plan from start on map as the kinematic spread defines
 * it (clearmap.h), every cell read: the outcome mgClearmap_spread must give */
static int everyCell(const mgClearmap *map, const double start[3], const mgPlan *p,
                     double h, const double goal[2]) {
  double yaw = start[2], at[2] = {start[0], start[1]};
  int clear = mgClearmap_at(map, at[0], at[1]) > 0;
  for (int i = 0; i < p->n && clear; i++) {
    if (p->cmd[i].type == MG_CMD_TURN) {
      yaw += p->cmd[i].value * MG_RAD_PER_DEG;
      continue;
    }
    double dx = cos(yaw) * p->cmd[i].value / 100.0, dy = sin(yaw) * p->cmd[i].value / 100.0;
    int steps = (int)ceil(p->cmd[i].value / 100.0 / h);
    for (int s = 1; s <= steps && clear; s++)
      clear = mgClearmap_at(map, at[0] + dx * s / steps, at[1] + dy * s / steps) > 0;
    at[0] += dx, at[1] += dy;
  }
  return clear && hypot(at[0] - goal[0], at[1] - goal[1]) <= 0.2;
}

/* the kinematic spread skips the points a clearance vouches for: on 20000
 * random moves from random points of maze2's grid, most of them ending in
 * or clipping a wall, each outcome is that of reading every cell (a skip
 * of twice the safe length fails this) */
static void testSpreadSkips(void) {
  Maze m;
  mgClearmap *map;
  Grid g;
  loadMapped(&m, &map, &g);
  mgRng rng;
  mgRng_seed(&rng, 5);
  mgSpread none = {0, 0, 0, 0};
  int outcomes[2] = {0, 0};
  for (int k = 0; k < 20000; k++) {
    double start[3];
    anyPoint(&g, &rng, start);
    start[2] = 2.0 * MG_PI * mgRng_double(&rng);
    double len_cm = 80.0 * mgRng_double(&rng);
    mgPlan p = {.n = 2};
    p.cmd[0] = (mgCommand){MG_CMD_TURN, 0.0};
    p.cmd[1] = (mgCommand){MG_CMD_ADVANCE, len_cm};
    /* the goal at the move's end: the outcome is the way's */
    double goal[2] = {start[0] + cos(start[2]) * len_cm / 100.0,
                      start[1] + sin(start[2]) * len_cm / 100.0};
    int want = everyCell(map, start, &p, g.h, goal);
    ENSURE(mgClearmap_spread(map, start, &p, &none, 0, 0, 1, goal, 0.2) == want);
    outcomes[want]++;
  }
  printf("kinematic spread: 20000 random moves as every cell read gives (%d clear, %d not)\n",
         outcomes[1], outcomes[0]);
  ENSURE(outcomes[0] > 1000 && outcomes[1] > 1000);
  mgClearmap_free(map);
  freeMaze(&m);
}

/* a score for the polish: minus the distance (m) from where the plan's
 * first move ends to a point `to` */
typedef struct Pull {
  const mgCodec *codec;
  const double *start, *to;
} Pull;

static double pullScore(void *user, const mgChromosome *c) {
  const Pull *pl = user;
  mgPlan plan;
  mgCodec_decode(pl->codec, c, &plan);
  double yaw = pl->start[5] + plan.cmd[0].value * MG_RAD_PER_DEG, d = plan.cmd[1].value / 100.0;
  return -hypot(pl->start[0] + cos(yaw) * d - pl->to[0], pl->start[1] + sin(yaw) * d - pl->to[1]);
}

/* maze2's legs cut at 9 cm keep 9 cm; widened (counted up to 15 cm) their
 * corners move off the walls and keep at least a centimetre more, in the
 * same 6 moves, still ending at the goal's centre; the kinematic spread
 * passes them at least as often; a polish with a score only accepts
 * nudges that raise it */
static void testWiden(void) {
  Maze m;
  loadMaze2(&m);
  mgCodec codec = mgCodec_default();
  codec.short_turns = 1;
  const double *s = m.world->start_xyzrpy, start[3] = {s[0], s[1], s[5]};
  mgDistfield *field = inflated(&m, 0.09), *wide = inflated(&m, 0.13);
  mgClearmap *map;
  mgError err = {0};
  ENSURE(mgClearmap_build(m.field, &map, &err) == 0);
  mgChromosome cut, widened;
  const double cap = 0.15;
  mgRouteLegsDef def = {map, &cap, 1, NULL, NULL, 0, 0, NULL};
  ENSURE(mgRoute_legs(wide, field, NULL, s[0], s[1], s[5], 0.02, &codec, &cut, NULL) == 6);
  ENSURE(mgRoute_legs(wide, field, &def, s[0], s[1], s[5], 0.02, &codec, &widened, NULL) == 6);
  mgPlan pc, pw;
  mgCodec_decode(&codec, &cut, &pc);
  mgCodec_decode(&codec, &widened, &pw);
  double c_cut = mgClearmap_plan(map, s[0], s[1], s[5], &pc);
  double c_wide = mgClearmap_plan(map, s[0], s[1], s[5], &pw);
  printf("maze2 legs at 9 cm: %.2f cm of clearance as cut, %.2f cm widened\n", 100 * c_cut,
         100 * c_wide);
  ENSURE(c_cut >= 0.085 && c_cut < 0.10);
  ENSURE(c_wide >= c_cut + 0.01);
  double end[2];
  ENSURE(driveIn(&m, field, &codec, &widened, end) == 0);
  ENSURE(hypot(end[0] - m.world->goal[0], end[1] - m.world->goal[1]) <= 0.03);
  mgSpread sp = mgSpread_default();
  uint64_t stream = mgSpread_stream(0, MG_SPREAD_STREAM_LEGS);
  int k_cut = mgClearmap_spread(map, start, &pc, &sp, stream, 0, 1000, m.world->goal, 0.2);
  int k_wide = mgClearmap_spread(map, start, &pw, &sp, stream, 0, 1000, m.world->goal, 0.2);
  printf("maze2 legs under the kinematic spread: %d of 1000 as cut, %d widened\n", k_cut, k_wide);
  ENSURE(k_cut > 900 && k_wide > 900);
  /* the same samples, the same count; no spread: the nominal end */
  ENSURE(mgClearmap_spread(map, start, &pw, &sp, stream, 0, 1000, m.world->goal, 0.2) == k_wide);
  mgSpread none = {0, 0, 0, 0};
  ENSURE(mgClearmap_spread(map, start, &pw, &none, stream, 0, 10, m.world->goal, 0.03) == 10);
  ENSURE(mgClearmap_spread(map, start, &pw, &none, stream, 0, 10, m.world->goal, 0.001) == 0);
  /* a polish pulling the first move's end 4 cm back gets it there within
   * the last step's few mm, the end staying at the goal's centre */
  double yaw = s[5] + pw.cmd[0].value * MG_RAD_PER_DEG, d = pw.cmd[1].value / 100.0 - 0.04;
  double to[2] = {s[0] + cos(yaw) * d, s[1] + sin(yaw) * d};
  Pull pl = {&codec, s, to};
  mgRouteLegsDef polish = {map, &cap, 1, pullScore, &pl, 1000, 0, NULL};
  mgChromosome polished;
  ENSURE(mgRoute_legs(wide, field, &polish, s[0], s[1], s[5], 0.02, &codec, &polished, NULL) == 6);
  printf("polished: the first move ends %.4f m from the pull, %.4f m widened\n",
         -pullScore(&pl, &polished), -pullScore(&pl, &widened));
  ENSURE(-pullScore(&pl, &polished) < 0.006 && -pullScore(&pl, &widened) > 0.039);
  ENSURE(driveIn(&m, m.field, &codec, &polished, end) == 0);
  ENSURE(hypot(end[0] - m.world->goal[0], end[1] - m.world->goal[1]) <= 0.03);
  mgClearmap_free(map);
  mgDistfield_free(field);
  mgDistfield_free(wide);
  freeMaze(&m);
}

static int countEval(void *user, const mgChromosome *chroms, int n, double *fitness,
                     mgError *err) {
  (void)chroms, (void)err;
  for (int i = 0; i < n; i++) fitness[i] = 1.0;
  *(long *)user += n;
  return 0;
}

/* the first population: the route in place of the last random member,
 * the others unchanged (the random member is drawn all the same) */
static void testFirstPopulation(void) {
  mgGaDef def = mgGa_defaultDef();
  def.generations = 10;
  def.seed = 5;
  mgChromosome r = {.nbits = mgCodec_bits(&def.codec)};
  for (int i = 0; i < r.nbits; i++) r.bit[i] = (uint8_t)(i % 3 == 0);
  mgChromosome plain[MG_GA_POPULATION], routed[MG_GA_POPULATION];
  long calls = 0;
  mgError err = {0};
  mgOptimiser *ga;
  ENSURE(mgOptimiser_create(&mgGaImproved_class, &def, countEval, &calls, &ga, &err) == 0);
  mgOptimiser_population(ga, plain, NULL, NULL);
  mgOptimiser_free(ga);
  def.route = &r;
  ENSURE(mgOptimiser_create(&mgGaImproved_class, &def, countEval, &calls, &ga, &err) == 0);
  mgOptimiser_population(ga, routed, NULL, NULL);
  mgOptimiser_free(ga);
  for (int i = 0; i < MG_GA_POPULATION - 1; i++)
    ENSURE(memcmp(plain[i].bit, routed[i].bit, (size_t)r.nbits) == 0);
  ENSURE(memcmp(routed[MG_GA_POPULATION - 1].bit, r.bit, (size_t)r.nbits) == 0);
  ENSURE(memcmp(plain[MG_GA_POPULATION - 1].bit, r.bit, (size_t)r.nbits) != 0);
  /* a route of another length is refused */
  r.nbits = 48;
  ENSURE(mgGa_validate(&def, &err) != 0 && err.status == MG_EXIT_USAGE);
}

/* mgRoute_encode on a spiral of 85 chords, each turning 100.9 turn levels
 * from the last (a level: 720 / 16383 deg): every turn rounds by 0.4 of a
 * level, so turns encoded from the chords' own headings would be 34 levels
 * (1.5 deg) off by the end; tracking the decoded heading keeps every
 * decoded heading within half a level of its chord. Two chords straight on
 * (from the start's yaw, then along the first) turn mgCodec_zeroTurn. */
static void testEncodeHeading(void) {
  mgCodec codec = mgCodec_default();
  codec.moves = mgCodec_maxMoves(&codec);
  ENSURE(codec.moves == 85);
  const double level_deg = 720.0 / 16383.0, start_yaw = 0.3;
  double v[2 * 86], dir[85], x = 0.0, y = 0.0;
  v[0] = x, v[1] = y;
  for (int i = 0; i < 85; i++) {
    dir[i] = i < 2 ? start_yaw : dir[i - 1] + 100.9 * level_deg * MG_RAD_PER_DEG;
    x += 0.3 * cos(dir[i]), y += 0.3 * sin(dir[i]);
    v[2 * i + 2] = x, v[2 * i + 3] = y;
  }
  mgChromosome c;
  ENSURE(mgRoute_encode(v, 86, start_yaw, &codec, &c) == 85);
  ENSURE(c.nbits == mgCodec_bits(&codec));
  ENSURE(mgCodec_gene(&codec, &c, 0) == mgCodec_zeroTurn(&codec));
  ENSURE(mgCodec_gene(&codec, &c, 2) == mgCodec_zeroTurn(&codec));
  mgPlan plan;
  mgCodec_decode(&codec, &c, &plan);
  double heading = start_yaw, worst = 0.0;
  for (int i = 0; i < 85; i++) {
    heading += plan.cmd[2 * i].value * MG_RAD_PER_DEG;
    ENSURE_NEAR(plan.cmd[2 * i + 1].value, 30.0, 0.5 * 50.0 / 1023.0 + 1e-9);
    if (i < 2) continue;
    double off = fabs(remainder(heading - dir[i], 2.0 * MG_PI)) * MG_DEG_PER_RAD;
    if (off > worst) worst = off;
  }
  ENSURE(worst <= 0.5 * level_deg + 1e-9);
  ENSURE(worst > 0.3 * level_deg); /* the rounding is there, and made good */
  /* a way longer than the codec: its first moves, and the moves it needs */
  mgCodec six = mgCodec_default();
  mgChromosome first;
  ENSURE(mgRoute_encode(v, 86, start_yaw, &six, &first) == 85);
  ENSURE(memcmp(first.bit, c.bit, (size_t)mgCodec_bits(&six)) == 0);
}

int main(void) {
  testEncodeHeading();
  testMaze2();
  testLegs();
  testClearmap();
  testSpreadSkips();
  testWiden();
  testFirstPopulation();
  puts("route: ok");
  return 0;
}
