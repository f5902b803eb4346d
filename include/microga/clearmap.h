/* How far the robot's centre is from the walls: the Euclidean distance
 * transform of a distance field's blocked cells.
 *
 * The legs of route.h keep the margin they were traced at and no more:
 * the fewest-legs cut puts their corners on the trace, at exactly that
 * margin from a wall. A map of each point's clearance lets them be nudged
 * wider (mgRoute_legs) and tells how wide a plan keeps (mgClearmap_plan).
 *
 *   mgClearmap *m;  mgClearmap_build(field, &m, &err);
 *   double c = mgClearmap_at(m, x, y);  (m beyond field's inflation)
 *   mgClearmap_free(m);
 *
 * The exact squared distance transform (Felzenszwalb and Huttenlocher's
 * lower envelope of parabolas, by columns then rows) costs time in
 * proportion to the field's cells. Read-only once built. */
#ifndef MICROGA_CLEARMAP_H
#define MICROGA_CLEARMAP_H

#include "microga/common.h"
#include "microga/distfield.h"
#include "microga/plan.h"
#include "microga/spread.h"

#include <stdint.h>

typedef struct mgClearmap mgClearmap;

/* the clearance of every cell of field: the distance (m) from its centre
 * to the nearest blocked cell's centre, less half a cell (the blocked
 * region's edge), 0 in a blocked cell; -1 with err when memory runs out */
int mgClearmap_build(const mgDistfield *field, mgClearmap **out, mgError *err);
void mgClearmap_free(mgClearmap *map);

/* the clearance (m) at (x, y): bilinear between the four nearest cell
 * centres, 0 off the grid */
double mgClearmap_at(const mgClearmap *map, double x_m, double y_m);
/* the clearance (m) of the cell holding (x, y), its centre's: no point of
 * that cell is nearer a blocked cell than this less a cell's diagonal; 0
 * off the grid (a cell as mgDistfield_blocked finds it) */
double mgClearmap_cell(const mgClearmap *map, double x_m, double y_m);
/* reading points 1..n of a segment, step_m apart, to the first blocked
 * one: the next to read after point k, which vouches that the next
 * vouched_m are clear. Past them, but never past n, which is always read:
 * a point off the grid counts as blocked, and the grid is convex, so a
 * skipped point lies on it when the next point read does */
int mgClearmap_nextPoint(int k, int n, double vouched_m, double step_m);
/* the least clearance (m) along the segment a -> b, read every half cell */
double mgClearmap_segment(const mgClearmap *map, const double a[2], const double b[2]);
/* the least clearance (m) along plan's nominal way from (x, y) facing
 * yaw_rad: each turn in place, each advance straight (the kinematics the
 * legs are drawn with; a plan the simulation drifts off is not seen) */
double mgClearmap_plan(const mgClearmap *map, double x_m, double y_m, double yaw_rad,
                       const mgPlan *plan);

/* THE SPREAD WITHOUT PHYSICS. Samples [first, first + n) of stream
 * (spread.h: the simulator's own perturbed commands) executed on those
 * kinematics from start (x, y in m, yaw in rad): how many keep a clearance
 * above 0 all the way (read every cell) and end within tolerance_m of goal. A sample costs
 * microseconds, not a simulation's milliseconds, so many candidate legs can
 * be ranked before one is simulated; the inflation by the robot's bounding
 * radius makes it stricter than the simulated robot */
int mgClearmap_spread(const mgClearmap *map, const double start[3], const mgPlan *plan,
                      const mgSpread *spread, uint64_t stream, long first, int n,
                      const double goal[2], double tolerance_m);

#endif
