/* A plan along the distance field's shortest way to the goal, as a
 * chromosome: the improved micro-GA's first population holds it
 * (mgGaDef.route), so its search starts on the way round the walls.
 *
 *   trace:   from the start, 2 cm steps down the fitness field's geodesic
 *            distance (the nearest of 64 directions), keeping out of a
 *            second field inflated MG_ROUTE_MARGIN_M more wherever a step
 *            outside it still gets nearer, until stop_m from the goal
 *   moves:   greedy chords along the trace, each as long as the codec's
 *            longest advance allows and clear of the fitness field's
 *            blocked cells; when they are more than the codec's moves, the
 *            fewest moves instead where that finds fewer (breadth first
 *            over a 4 cm grid within a metre of the trace, the moves clear
 *            of the margin field, else of the fitness field)
 *   encode:  mgRoute_encode: each chord's heading change from the heading
 *            the decoded turns before it give (the start's yaw first),
 *            wrapped to +-180 deg, and its length; moves the way does not
 *            need turn 0 and advance 0; a way that needs more moves than
 *            the codec has keeps its first ones
 *
 * The greedy chords are not the fewest a maze needs (a chord's ends lie on
 * the trace): a stage that needs 6 may take 7 when 7 fit the codec. */
#ifndef MICROGA_ROUTE_H
#define MICROGA_ROUTE_H

#include "microga/clearmap.h"
#include "microga/common.h"
#include "microga/distfield.h"
#include "microga/plan.h"

#define MG_ROUTE_MARGIN_M 0.05 /* clearance beyond the robot's radius the trace keeps (m) */

/* the route from (start_x, start_y) facing start_yaw_rad: traced down
 * field's distance, out of margin's blocked cells where it can (margin: the
 * same world and goal, inflated MG_ROUTE_MARGIN_M more), until stop_m from
 * the goal, into out (mgCodec_bits(codec) bits). Returns the moves the way
 * needs (which may pass codec->moves: out then holds its first
 * codec->moves), or 0 when the trace gets no nearer (out untouched).
 * When the chords need more moves than the codec has, a breadth-first
 * search for the fewest moves runs over the trace's box, clipped to the
 * plan's reach around the start (a far goal's trace spans hundreds of
 * metres). A pending stop signal (stop.h) ends the trace and the search
 * early; the caller's next mgStop_check reports it. */
int mgRoute_chromosome(const mgDistfield *margin, const mgDistfield *field, double start_x,
                       double start_y, double start_yaw_rad, double stop_m, const mgCodec *codec,
                       mgChromosome *out);

/* the moves along vertices v (2 doubles a vertex, nv vertices, the start
 * first) into c (mgCodec_bits(codec) bits): each chord's heading change
 * from the heading the decoded turns before it give (start_yaw_rad first),
 * wrapped to +-180 deg, and its length. Tracking the decoded heading, not
 * the chords', keeps each decoded heading within half a turn level of its
 * chord however many moves there are: the rounding does not add up. A
 * chord straight on from the last turns mgCodec_zeroTurn; moves past the
 * way's end turn so and advance 0. Returns nv - 1, the moves the way needs
 * (c holds the first codec->moves) */
int mgRoute_encode(const double *v, int nv, double start_yaw_rad, const mgCodec *codec,
                   mgChromosome *c);

/* how mgRoute_legs shapes its legs after the cut */
typedef struct mgRouteLegsDef {
  /* the clearance map of the fitness's inflation, or NULL: the legs as cut */
  const mgClearmap *clear;
  /* the caps a leg's clearance counts up to (m; 0: as cut), each tried on
   * the same cut; with more than one, score must rank them */
  const double *caps_m;
  int n_caps;
  /* unless NULL, a score of the legs' chromosome (higher: better): the cap
   * scoring highest is kept (the first among equals), and with max_scores
   * > 0 its corners are then nudged to raise it */
  double (*score)(void *user, const mgChromosome *c);
  void *user;
  int max_scores; /* the polish's nudges scored, at most (0: no polish) */
  /* the cut: 0, the fewest moves, then the fewest legs; 1, the fewest legs,
   * then the fewest moves (longer straight runs, often a move or two more) */
  int legs_first;
  /* unless NULL, the clearance map of mgRoute_legs' field itself
   * (mgClearmap_build(field)): the cut's chords skip the points a free
   * cell's clearance vouches for, with the outcome of reading them all */
  const mgClearmap *field_clear;
} mgRouteLegsDef;

/* which cap mgRoute_legs kept (an index into caps_m) and its score, polished */
typedef struct mgRouteLegsPick {
  int cap;
  double score;
} mgRouteLegsPick;

/* the route for a plan the robot's spread must not push into a wall or
 * off the goal: traced down wide's own distance to within stop_m of the
 * goal, cut into the fewest moves in straight legs clear of field's blocked cells
 * (or the fewest legs, def->legs_first)
 * (field: inflated for the clearance wanted; wide: a little more, so a leg
 * may cut across the trace's bends round a wall), each leg split evenly into
 * moves of at most the longest advance. With def's clearance map, their
 * inner corners are then nudged wider of the walls, each leg's clearance
 * counted up to a cap (a corner the cut leaves at exactly field's margin
 * often has more room across the corridor); of several caps, the one
 * def's score ranks first, polished on it. The trace and the cut are done
 * once whatever the caps. The legs keep their moves, the start and the end
 * their places (def NULL: the legs as cut). A move straight on from the
 * last turns 0 deg, exactly so with codec->short_turns, where it gets no
 * spread (as moves past the way's end, which also advance 0). Returns the
 * moves, or 0 (out and pick untouched) when the trace ends farther than
 * stop_m or the legs need more moves than codec->moves; pick may be NULL */
int mgRoute_legs(const mgDistfield *wide, const mgDistfield *field, const mgRouteLegsDef *def,
                 double start_x, double start_y, double start_yaw_rad, double stop_m,
                 const mgCodec *codec, mgChromosome *out, mgRouteLegsPick *pick);

#endif
