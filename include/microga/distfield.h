/* Geodesic distance-to-goal field over a world's ground plane.
 *
 * A regular grid covers the obstacles' footprints, the start and the goal
 * (plus a margin), and with a reach no more than the square the robot can
 * reach around its start (and the goal), so a far obstacle neither
 * widens nor coarsens it. A cell is blocked when its centre is within inflate_m
 * (the robot's bounding radius) of an obstacle's footprint, so the free
 * cells are where the robot's centre can be. Distances are found once, in
 * the parent before any fork, by Dijkstra from the goal over 16 neighbours
 * (the 8 of a king plus knight moves, whose direction error is under 3%),
 * first through free cells only, then on into blocked or unreachable cells,
 * each taking the distance of its nearest reached cell plus the way in, so
 * every query is finite and a contact position inside the inflation ranks
 * by the way on from the side the robot is on, never from across a thin wall.
 *
 *   mgDistfieldDef d = mgDistfield_defaultDef();  d.inflate_m = radius;
 *   mgDistfield *f;  mgDistfield_build(world, goal, &d, &f, &err);
 *   double m = mgDistfield_distance(f, x, y);     (bilinear between centres)
 *   mgDistfield_free(f);
 *
 * The build costs time in proportion to the cells: each obstacle is
 * tested only against the cells of its inflated footprint's bounding box.
 * It polls for a pending stop signal (stop.h) every few milliseconds.
 * The field is read-only after building, so forked children may share it.
 * It only guides selection: no distance the user sees comes from it. */
#ifndef MICROGA_DISTFIELD_H
#define MICROGA_DISTFIELD_H

#include "microga/common.h"
#include "microga/fitness.h"
#include "microga/plan.h"
#include "microga/world.h"

#include <stdint.h>

typedef struct mgDistfieldDef {
  double cell_m;    /* 0.01: grid spacing (m); grown when the grid would pass max_cells */
  double inflate_m; /* 0: clearance the robot's centre keeps from obstacles (m) */
  double margin_m;  /* 0.25: extra border around everything the grid covers (m) */
  long max_cells;   /* 4,000,000: memory bound (a cell is 9 bytes) */
  double reach_m;   /* 0: the grid covers the whole world; else how far (m) the robot's centre
                     * can get from the start (moves x the longest advance): the grid keeps
                     * within that square around the start, grown to hold the goal, plus
                     * margin_m + inflate_m + 1 m */
} mgDistfieldDef;

typedef struct mgDistfield mgDistfield;

/* 1 cm cells, no inflation, 25 cm margin, 4 M cells at most, no reach bound */
mgDistfieldDef mgDistfield_defaultDef(void);
/* the default def for plans of codec in world: obstacles inflated by the
 * robot's bounding radius, the grid bounded by the plan's reach (moves x
 * the longest advance) */
mgDistfieldDef mgDistfield_planDef(const mgWorld *world, const mgCodec *codec);
/* builds the field of world with the goal at goal[0..1] (m). Obstacles
 * project onto the ground plane: boxes and spheres by their horizontal
 * section through their centre, cylinders as upright discs or (lying)
 * boxes, planes with a horizontal normal as half planes; geometry entirely
 * above the robot's reach is still an obstacle (conservative). Returns -1
 * with err (MG_EXIT_USAGE for a bad def, MG_EXIT_RUNTIME for memory,
 * 128 + signal when a stop signal is pending: mgStop_check). */
int mgDistfield_build(const mgWorld *world, const double goal[2], const mgDistfieldDef *def,
                      mgDistfield **out, mgError *err);
void mgDistfield_free(mgDistfield *field);

/* geodesic distance (m) from (x, y) to the goal: bilinear between the four
 * surrounding cell centres; beyond the grid, the distance to its border
 * is added. Always finite and >= 0. */
double mgDistfield_distance(const mgDistfield *field, double x_m, double y_m);
/* 1 when the cell containing (x, y) is blocked (inflated obstacle) or off the grid */
int mgDistfield_blocked(const mgDistfield *field, double x_m, double y_m);
/* the grid's cell size (m) and cell counts along x and y */
void mgDistfield_size(const mgDistfield *field, double *cell_m, int *nx, int *ny);
/* the grid's lowest corner (m): cell (i, j) has its centre at
 * (x0 + (i + 0.5) cell_m, y0 + (j + 0.5) cell_m) */
void mgDistfield_origin(const mgDistfield *field, double *x0_m, double *y0_m);
/* every cell's distance (m), nx * ny row by row from the grid's lowest x and
 * y (cell (i, j) at [j * nx + i]), and whether cell (i, j) is blocked */
const double *mgDistfield_values(const mgDistfield *field);
int mgDistfield_cellBlocked(const mgDistfield *field, int i, int j);
/* FNV-1a (64-bit) over every cell's distance bits and blocked flag, row by
 * row: a fingerprint that pins a field bit for bit (tests, bench) */
uint64_t mgDistfield_hash(const mgDistfield *field);
/* 1 when the goal can be reached through free cells from a free cell whose
 * centre is within radius_m of (x, y) (or from the cell holding it); 0 when
 * the inflated obstacles close (x, y) off from the goal */
int mgDistfield_reaches(const mgDistfield *field, double x_m, double y_m, double radius_m);
/* the check of a closed-in robot, for `microga world` and the optimiser:
 * 1 when the goal cannot be reached from world's start (mgDistfield_reaches
 * within the robot's bounding radius), with msg (of size n) holding
 * "FILE:LINE: ..." at the robot's include; else 0. A warning, not an
 * error: the inflation by the bounding radius is conservative (a gap
 * narrower than twice the radius may still pass the robot) */
int mgDistfield_checkStart(const mgDistfield *field, const mgWorld *world, char *msg, size_t n);

/* the improved algorithm's guide fitness (m, minimised) of one evaluation:
 *   failed:   MG_FITNESS_FAILED
 *   reached:  the plain distance (so fitness <= tolerance means the goal)
 *   contact:  geodesic distance at first contact (from the robot's side
 *             of the wall it touched) + penalty_m
 *   else:     max(geodesic distance of the final position, plain distance)
 * The plain fitness (ev->fitness) stays what summaries report. */
double mgDistfield_fitness(const mgDistfield *field, const mgEvaluation *ev, double penalty_m);

#endif
