/* The distance field's shortest way as a chromosome (include/microga/route.h). */
#include "microga/route.h"

#include "microga/stop.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ROUTE_STEP_M 0.02       /* trace step */
#define ROUTE_DIRECTIONS 64     /* directions a trace step tries */
#define ROUTE_MAX_POINTS 20000  /* 400 m of trace */
#define ROUTE_CHECK_M 0.01      /* a chord is checked for blocked cells every cm */
#define ROUTE_BFS_CELL_M 0.04   /* the fewest-moves search's cells */
#define ROUTE_BFS_RAYS 96       /* directions a move is tried in */
#define ROUTE_BFS_GOAL 1.5      /* it ends within this many stop_m of the goal */
#define ROUTE_START_FREE_M 0.06 /* a chord from a start inside the inflation may leave it */
#define ROUTE_BFS_MAX_CELLS 4000000L /* the fewest-moves search's memory bound (24 bytes a cell) */
#define ROUTE_REACH_MARGIN_M 1.0 /* the search's box: the plan's reach around the start plus this */
#define ROUTE_POLL_CELLS 256 /* cells of the search between polls for a stop signal */
#define ROUTE_WIDEN_LEGS 128        /* legs widened at most (a plan has at most 85 moves) */
#define ROUTE_WIDEN_STEP_M 0.04     /* the first nudge */
#define ROUTE_WIDEN_STEP_MIN_M 0.004 /* the last (halved from the first) */
#define ROUTE_WIDEN_DIRECTIONS 8
#define ROUTE_WIDEN_PASSES 50       /* passes over the vertices a step, at most */
#define ROUTE_WIDEN_EPS_M 1e-4      /* a clearance wider by less is the same */
#define ROUTE_POLISH_STEP_M 0.02    /* the polish's first nudge */
#define ROUTE_POLISH_PASSES 10

/* 1 when the chord a -> b crosses no blocked cell (the part within
 * ROUTE_START_FREE_M of a is skipped when a itself is blocked), read every
 * ROUTE_CHECK_M. With fc (f's clearance map), a point in a free cell
 * vouches for the points nearer than its cell's clearance less a cell's
 * diagonal, which are not read (mgClearmap_nextPoint) */
static int chordClear(const mgDistfield *f, const mgClearmap *fc, const double *a,
                      const double *b) {
  double dx = b[0] - a[0], dy = b[1] - a[1], len = hypot(dx, dy), h = 0.0;
  int n = (int)ceil(len / ROUTE_CHECK_M), skip = mgDistfield_blocked(f, a[0], a[1]), nx, ny;
  if (fc) mgDistfield_size(f, &h, &nx, &ny);
  for (int k = 1; k <= n;) {
    double t = (double)k / n, x = a[0] + t * dx, y = a[1] + t * dy;
    if (skip && t * len < ROUTE_START_FREE_M) {
      k++;
      continue;
    }
    if (mgDistfield_blocked(f, x, y)) return 0;
    /* a diagonal and a margin for rounding */
    k = fc ? mgClearmap_nextPoint(k, n, mgClearmap_cell(fc, x, y) - 1.5 * h, len / n) : k + 1;
  }
  return 1;
}

/* 1 when f's value at (x, y) blends only free cells: a blocked cell holds
 * the distance of the nearest free cell plus the way in, which may be the
 * free cell across a thin wall, so values next to a wall may leak */
static int clearOfWalls(const mgDistfield *f, double x, double y) {
  double h;
  int nx, ny;
  mgDistfield_size(f, &h, &nx, &ny);
  return !mgDistfield_blocked(f, x, y) && !mgDistfield_blocked(f, x - h, y - h) &&
         !mgDistfield_blocked(f, x + h, y - h) && !mgDistfield_blocked(f, x - h, y + h) &&
         !mgDistfield_blocked(f, x + h, y + h);
}

/* the trace from (x, y) down check's distance into pts (2 doubles a
 * point); returns its points, or 0 when it ends no nearer than a step. A
 * step goes to the nearest of the directions clear of margin's walls, else
 * (round a wall's end) of check's, else (only out of a start inside check's
 * walls) of any. Values are read only where they blend free cells of check
 * (clearOfWalls): a blocked cell holds the distance of the nearest free cell
 * plus the way in, which may be across a thin wall, so it may leak. */
static int trace(const mgDistfield *margin, const mgDistfield *check, double x, double y,
                 double stop_m, double *pts, double *end_m) {
  int n = 0;
  double d = mgDistfield_distance(check, x, y), d0 = d;
  pts[2 * n] = x, pts[2 * n + 1] = y, n++;
  while (d > stop_m && n < ROUTE_MAX_POINTS) {
    if (n % ROUTE_POLL_CELLS == 0 && mgStop_pending() != 0) break;
    double best[3] = {d, d, d}, bx[3] = {x, x, x}, by[3] = {y, y, y};
    for (int k = 0; k < ROUTE_DIRECTIONS; k++) {
      double a = 2.0 * MG_PI * k / ROUTE_DIRECTIONS;
      double px = x + ROUTE_STEP_M * cos(a), py = y + ROUTE_STEP_M * sin(a);
      double pd = mgDistfield_distance(check, px, py);
      /* 0: clear of margin's walls, 1: of check's, 2: any */
      int tier = !clearOfWalls(check, px, py) ? 2 : clearOfWalls(margin, px, py) ? 0 : 1;
      for (int t = tier; t < 3; t++)
        if (pd < best[t]) best[t] = pd, bx[t] = px, by[t] = py;
    }
    int t = best[0] < d ? 0 : best[1] < d ? 1 : !clearOfWalls(check, x, y) ? 2 : -1;
    if (t < 0) break; /* as near as it gets */
    x = bx[t], y = by[t], d = best[t];
    pts[2 * n] = x, pts[2 * n + 1] = y, n++;
  }
  *end_m = d;
  return d < d0 - ROUTE_STEP_M ? n : 0;
}

/* mgRoute_encode (route.h) */
int mgRoute_encode(const double *v, int nv, double start_yaw_rad, const mgCodec *codec,
                   mgChromosome *c) {
  *c = (mgChromosome){.nbits = mgCodec_bits(codec)};
  int moves = 0;
  /* the heading the decoded turns give, not the chords' own: each turn
   * makes good the rounding of those before it, so the quantisation of
   * up to 85 turns does not add up along the way */
  double heading = start_yaw_rad, last = start_yaw_rad; /* rad; last: the last chord's */
  for (int i = 0; i + 1 < nv; i++) {
    double dx = v[2 * i + 2] - v[2 * i], dy = v[2 * i + 3] - v[2 * i + 1];
    double want = atan2(dy, dx);
    /* a move straight on from the last chord (a leg split, mgRoute_legs) turns exactly 0 */
    int straight = fabs(remainder(want - last, 2.0 * MG_PI) * MG_DEG_PER_RAD) < 1e-9;
    if (moves < codec->moves) {
      double turn_deg = remainder(want - heading, 2.0 * MG_PI) * MG_DEG_PER_RAD;
      uint32_t turn = straight ? mgCodec_zeroTurn(codec) : mgCodec_nearest(codec, 2 * moves, turn_deg);
      mgCodec_setGene(codec, c, 2 * moves, turn);
      mgCodec_setGene(codec, c, 2 * moves + 1,
                      mgCodec_nearest(codec, 2 * moves + 1, hypot(dx, dy) * 100.0));
      heading += mgCodec_command(codec, 2 * moves, turn) * MG_RAD_PER_DEG;
    }
    last = want;
    moves++;
  }
  for (int m = moves; m < codec->moves; m++) {
    mgCodec_setGene(codec, c, 2 * m, mgCodec_zeroTurn(codec));
    mgCodec_setGene(codec, c, 2 * m + 1, mgCodec_nearest(codec, 2 * m + 1, 0.0));
  }
  return moves;
}

/* greedy chords along the trace into v (2 doubles a vertex, the start
 * first); returns the vertices */
static int traceChords(const mgDistfield *check, const double *pts, int n, double reach_m,
                       double *v) {
  int nv = 0;
  v[2 * nv] = pts[0], v[2 * nv + 1] = pts[1], nv++;
  for (int i = 0; i < n - 1;) {
    /* the farthest trace point a clear chord within reach gets to (at
     * least the next one: the trace's own steps are clear or it is stuck
     * in the inflation anyway) */
    int j = i + 1;
    for (int k = i + 2; k < n; k++) {
      const double *a = &pts[2 * i], *b = &pts[2 * k];
      if (hypot(b[0] - a[0], b[1] - a[1]) > reach_m) break;
      if (chordClear(check, NULL, a, b)) j = k;
    }
    v[2 * nv] = pts[2 * j], v[2 * nv + 1] = pts[2 * j + 1], nv++;
    i = j;
  }
  return nv;
}

/* the fewest moves of at most reach_m clear of f's blocked cells from
 * (x, y) to within stop_m of the goal (by check's distance), breadth first
 * over ROUTE_BFS_CELL_M cells of the box [x0, x1] x [y0, y1], a move
 * walking one of ROUTE_BFS_RAYS rays from the vertex the last move ended
 * at, checked every ROUTE_CHECK_M to its first blocked point: it may end
 * at each point where the ray enters a cell not visited yet, and that
 * point (not the cell's centre, which the ray did not check) is the
 * cell's vertex. The vertices into v (the start first), at most
 * max_moves + 1 of them; 0 when none is within max_moves, the box has more
 * than ROUTE_BFS_MAX_CELLS cells, memory runs out or a stop signal is
 * pending (stop.h) */
static int fewestMoves(const mgDistfield *f, const mgDistfield *check, double x, double y,
                       double stop_m, double reach_m, const double box[4], int max_moves,
                       double *v) {
  const double g = ROUTE_BFS_CELL_M, ds = ROUTE_CHECK_M;
  int i0 = (int)floor((box[0] - x) / g), j0 = (int)floor((box[2] - y) / g);
  int nx = (int)ceil((box[1] - x) / g) - i0 + 1, ny = (int)ceil((box[3] - y) / g) - j0 + 1;
  long cells = (long)nx * ny;
  if (cells > ROUTE_BFS_MAX_CELLS) return 0;
  int *pred = malloc(sizeof *pred * (size_t)cells), *layer = malloc(sizeof *layer * (size_t)cells);
  double *at = malloc(sizeof *at * 2 * (size_t)cells); /* each visited cell's vertex (m) */
  if (!pred || !layer || !at) {
    free(pred), free(layer), free(at);
    return 0;
  }
  for (long k = 0; k < cells; k++) pred[k] = -2; /* unvisited */
  int start = (0 - i0) * ny + (0 - j0), nl = 0, found = -1, stopped = 0;
  pred[start] = -1;
  at[2 * start] = x, at[2 * start + 1] = y;
  layer[nl++] = start;
  int steps = (int)floor(reach_m / ds + 1e-9);
  for (int moves = 1; moves <= max_moves && found < 0 && nl > 0 && !stopped; moves++) {
    int head = 0, tail = nl; /* this layer is layer[head..tail); the next is appended */
    double best = DBL_MAX;
    for (int q = head; q < tail; q++) {
      if (q % ROUTE_POLL_CELLS == 0 && mgStop_pending() != 0) {
        stopped = 1;
        break;
      }
      int c = layer[q];
      double cx = at[2 * c], cy = at[2 * c + 1];
      for (int r = 0; r < ROUTE_BFS_RAYS; r++) {
        double a = 2.0 * MG_PI * r / ROUTE_BFS_RAYS, ca = cos(a), sa = sin(a);
        for (int s = 1; s <= steps; s++) {
          double px = cx + ca * s * ds, py = cy + sa * s * ds;
          if (mgDistfield_blocked(f, px, py)) break;
          int ci = (int)lround((px - x) / g) - i0, cj = (int)lround((py - y) / g) - j0;
          if (ci < 0 || ci >= nx || cj < 0 || cj >= ny) break;
          int k = ci * ny + cj;
          if (pred[k] != -2) continue;
          pred[k] = c;
          at[2 * k] = px, at[2 * k + 1] = py;
          layer[nl++] = k;
          double d = mgDistfield_distance(check, px, py);
          if (d <= ROUTE_BFS_GOAL * stop_m && d < best) best = d, found = k;
        }
      }
    }
    memmove(layer, layer + tail, sizeof *layer * (size_t)(nl - tail));
    nl -= tail;
  }
  int nv = 0;
  if (found >= 0 && !stopped) {
    for (int k = found; k >= 0; k = pred[k]) nv++;
    int i = nv;
    for (int k = found; k >= 0; k = pred[k]) {
      i--;
      v[2 * i] = at[2 * k], v[2 * i + 1] = at[2 * k + 1];
    }
  }
  free(pred), free(layer), free(at);
  return nv;
}

int mgRoute_chromosome(const mgDistfield *margin, const mgDistfield *check, double start_x,
                       double start_y, double start_yaw_rad, double stop_m, const mgCodec *codec,
                       mgChromosome *out) {
  double *pts = malloc(sizeof *pts * 2 * ROUTE_MAX_POINTS);
  double *v = malloc(sizeof *v * 2 * (ROUTE_MAX_POINTS + 1));
  double end_m;
  int n = pts && v ? trace(margin, check, start_x, start_y, stop_m, pts, &end_m) : 0;
  if (n < 2) {
    free(pts), free(v);
    return 0;
  }
  const double reach_m = codec->advance_max_cm / 100.0;
  int nv = traceChords(check, pts, n, reach_m, v);
  if (nv - 1 > codec->moves) {
    /* more moves than the plan has: the fewest, within a metre of the
     * trace's box, kept out of the wider inflation, else of the fitness's */
    double box[4] = {start_x, start_x, start_y, start_y};
    for (int i = 0; i < n; i++) {
      box[0] = fmin(box[0], pts[2 * i] - 1.0), box[1] = fmax(box[1], pts[2 * i] + 1.0);
      box[2] = fmin(box[2], pts[2 * i + 1] - 1.0), box[3] = fmax(box[3], pts[2 * i + 1] + 1.0);
    }
    /* no farther than the plan reaches: a far goal's trace may span
     * hundreds of metres, and the search's work grows with the box's cells */
    double far_m = codec->moves * reach_m + ROUTE_REACH_MARGIN_M;
    box[0] = fmax(box[0], start_x - far_m), box[1] = fmin(box[1], start_x + far_m);
    box[2] = fmax(box[2], start_y - far_m), box[3] = fmin(box[3], start_y + far_m);
    double *w = malloc(sizeof *w * 2 * (size_t)nv);
    for (int k = 0; w && k < 2; k++) {
      int nw = fewestMoves(k ? check : margin, check, start_x, start_y, stop_m, reach_m, box,
                           nv - 2, w);
      if (nw >= 2 && nw < nv) {
        memcpy(v, w, sizeof *w * 2 * (size_t)nw);
        nv = nw;
      }
      if (nv - 1 <= codec->moves) break;
    }
    free(w);
  }
  mgChromosome c;
  int moves = mgRoute_encode(v, nv, start_yaw_rad, codec, &c);
  free(pts), free(v);
  *out = c;
  return moves;
}

/* the moves of at most reach_m a leg of len_m takes */
static int legPieces(double len_m, double reach_m) { return (int)ceil(len_m / reach_m - 1e-9); }

/* the vertices (into v, the start first) of the polyline on the trace with
 * the fewest moves of at most reach_m (each leg split evenly), then the
 * fewest legs (legs_first: the fewest legs, then the fewest moves), its
 * legs clear of check's blocked cells (check_clear: check's clearance map,
 * or NULL) and at most max_leg_m long; returns them, or 0 (out of memory) */
static int fewestLegs(const mgDistfield *check, const mgClearmap *check_clear, const double *pts,
                      int n, double reach_m, double max_leg_m, int legs_first, double *v) {
  /* to each point: moves * n + legs, or legs * n + moves (either below n a point) */
  long *cost = malloc(sizeof *cost * (size_t)n);
  int *pred = malloc(sizeof *pred * (size_t)n), nv = 0;
  if (cost && pred) {
    for (int i = 0; i < n; i++) cost[i] = LONG_MAX, pred[i] = -1;
    cost[0] = 0;
    for (int i = 0; i + 1 < n; i++) {
      if (cost[i] == LONG_MAX) continue;
      for (int k = i + 1; k < n; k++) {
        const double *a = &pts[2 * i], *b = &pts[2 * k];
        double len = hypot(b[0] - a[0], b[1] - a[1]);
        if (len > max_leg_m) break;
        /* the trace's own steps are clear or it is stuck in the inflation anyway */
        if (k > i + 1 && !chordClear(check, check_clear, a, b)) continue;
        long pieces = legPieces(len, reach_m);
        long c = cost[i] + (legs_first ? n + pieces : pieces * n + 1);
        if (c < cost[k]) cost[k] = c, pred[k] = i;
      }
    }
    for (int k = n - 1; k >= 0; k = pred[k]) nv++;
    for (int k = n - 1, at = nv - 1; k >= 0; k = pred[k], at--)
      v[2 * at] = pts[2 * k], v[2 * at + 1] = pts[2 * k + 1];
  }
  free(cost), free(pred);
  return nv;
}

/* leg i's clearance (from v[i] to v[i + 1]), at most cap_m */
static double legClearance(const mgClearmap *clear, const double *v, int i, double cap_m) {
  double c = mgClearmap_segment(clear, &v[2 * i], &v[2 * i + 2]);
  return c < cap_m ? c : cap_m;
}

/* the n clearances c in ascending order into out */
static void ascending(const double *c, int n, double *out) {
  for (int i = 0; i < n; i++) {
    int at = i;
    for (; at > 0 && out[at - 1] > c[i]; at--) out[at] = out[at - 1];
    out[at] = c[i];
  }
}

/* 1 when the ascending clearances a are wider than b: at the first leg
 * where they differ by more than ROUTE_WIDEN_EPS_M, a's is larger */
static int wider(const double *a, const double *b, int n) {
  for (int i = 0; i < n; i++)
    if (fabs(a[i] - b[i]) > ROUTE_WIDEN_EPS_M) return a[i] > b[i];
  return 0;
}

/* corner i of v moved from (x, y) by step in direction d of
 * ROUTE_WIDEN_DIRECTIONS; 1 when both its legs stay within their moves'
 * reach (pieces of reach_m) */
static int nudge(double *v, int i, double x, double y, double step, int d, const int *pieces,
                 double reach_m) {
  double a = 2.0 * MG_PI * d / ROUTE_WIDEN_DIRECTIONS;
  v[2 * i] = x + step * cos(a), v[2 * i + 1] = y + step * sin(a);
  const double *p = &v[2 * i - 2], *q = &v[2 * i], *r = &v[2 * i + 2];
  return hypot(q[0] - p[0], q[1] - p[1]) <= pieces[i - 1] * reach_m &&
         hypot(r[0] - q[0], r[1] - q[1]) <= pieces[i] * reach_m;
}

/* the legs' inner vertices v[1 .. nv - 2] nudged, each in turn, to where
 * the legs' clearances (each capped at cap_m) sort widest: the narrowest
 * first, then the next (a leg not the narrowest is widened too), every leg
 * i kept within pieces[i] moves of reach_m; steps of ROUTE_WIDEN_STEP_M
 * halved down to a few mm, until no nudge widens them. The start and the
 * end stay put */
static void widenLegs(const mgClearmap *clear, double *v, int nv, const int *pieces,
                      double reach_m, double cap_m) {
  double leg[ROUTE_WIDEN_LEGS], now[ROUTE_WIDEN_LEGS], trial[ROUTE_WIDEN_LEGS];
  if (nv < 3 || nv - 1 > ROUTE_WIDEN_LEGS) return;
  const int legs = nv - 1;
  for (int i = 0; i < legs; i++) leg[i] = legClearance(clear, v, i, cap_m);
  ascending(leg, legs, now);
  for (double step = ROUTE_WIDEN_STEP_M; step >= ROUTE_WIDEN_STEP_MIN_M; step /= 2)
    for (int pass = 0, moved = 1; moved && pass < ROUTE_WIDEN_PASSES; pass++) {
      moved = 0;
      for (int i = 1; i + 1 < nv; i++) {
        const double x = v[2 * i], y = v[2 * i + 1];
        double best[4] = {x, y, leg[i - 1], leg[i]}; /* the vertex and its two legs */
        for (int d = 0; d < ROUTE_WIDEN_DIRECTIONS; d++) {
          if (!nudge(v, i, x, y, step, d, pieces, reach_m)) continue;
          leg[i - 1] = legClearance(clear, v, i - 1, cap_m);
          leg[i] = legClearance(clear, v, i, cap_m);
          ascending(leg, legs, trial);
          if (wider(trial, now, legs)) {
            memcpy(now, trial, sizeof *now * (size_t)legs);
            best[0] = v[2 * i], best[1] = v[2 * i + 1], best[2] = leg[i - 1], best[3] = leg[i];
          }
        }
        v[2 * i] = best[0], v[2 * i + 1] = best[1], leg[i - 1] = best[2], leg[i] = best[3];
        moved |= best[0] != x || best[1] != y;
      }
    }
}

/* the legs v (nv corners, leg i in pieces[i] equal moves) encoded into c;
 * w: scratch of codec->moves + 1 vertices */
static int encodeLegs(const double *v, int nv, const int *pieces, double start_yaw_rad,
                      const mgCodec *codec, double *w, mgChromosome *c) {
  int nw = 1;
  w[0] = v[0], w[1] = v[1];
  for (int i = 0; i + 1 < nv; i++) {
    const double *a = &v[2 * i], *b = &v[2 * i + 2];
    for (int p = 1; p <= pieces[i]; p++, nw++) {
      w[2 * nw] = a[0] + (b[0] - a[0]) * p / pieces[i];
      w[2 * nw + 1] = a[1] + (b[1] - a[1]) * p / pieces[i];
    }
  }
  return mgRoute_encode(w, nw, start_yaw_rad, codec, c);
}

/* the inner corners nudged, each in turn, to where def's score of the
 * encoded legs is highest (steps of ROUTE_POLISH_STEP_M halved down to
 * ROUTE_WIDEN_STEP_MIN_M, a nudge kept when it scores higher, at most
 * ROUTE_POLISH_PASSES passes a step and def->max_scores scores in all),
 * each leg within its moves' reach */
static double polishLegs(const mgRouteLegsDef *def, double *v, int nv, const int *pieces,
                         double reach_m, double start_yaw_rad, const mgCodec *codec, double now,
                         double *w) {
  mgChromosome c;
  int scores = 1;
  for (double step = ROUTE_POLISH_STEP_M; step >= ROUTE_WIDEN_STEP_MIN_M && scores < def->max_scores;
       step /= 2)
    for (int pass = 0, moved = 1; moved && pass < ROUTE_POLISH_PASSES; pass++) {
      moved = 0;
      for (int i = 1; i + 1 < nv; i++) {
        const double x = v[2 * i], y = v[2 * i + 1];
        double best[2] = {x, y};
        for (int d = 0; d < ROUTE_WIDEN_DIRECTIONS && scores < def->max_scores; d++) {
          if (!nudge(v, i, x, y, step, d, pieces, reach_m)) continue;
          encodeLegs(v, nv, pieces, start_yaw_rad, codec, w, &c);
          double sc = def->score(def->user, &c);
          scores++;
          if (sc > now) now = sc, best[0] = v[2 * i], best[1] = v[2 * i + 1];
        }
        v[2 * i] = best[0], v[2 * i + 1] = best[1];
        moved |= best[0] != x || best[1] != y;
      }
    }
  return now;
}

int mgRoute_legs(const mgDistfield *wide, const mgDistfield *field, const mgRouteLegsDef *def,
                 double start_x, double start_y, double start_yaw_rad, double stop_m,
                 const mgCodec *codec, mgChromosome *out, mgRouteLegsPick *pick) {
  double *pts = malloc(sizeof *pts * 2 * ROUTE_MAX_POINTS);
  double *v = malloc(sizeof *v * 2 * ROUTE_MAX_POINTS);
  double *w = malloc(sizeof *w * 2 * (size_t)(codec->moves + 1));
  double *cut = malloc(sizeof *cut * 2 * (size_t)(codec->moves + 1));
  double *kept = malloc(sizeof *kept * 2 * (size_t)(codec->moves + 1));
  int *pieces = malloc(sizeof *pieces * (size_t)(codec->moves + 1));
  double end_m = DBL_MAX;
  int n = pts && v && w && cut && kept && pieces
              ? trace(wide, wide, start_x, start_y, stop_m, pts, &end_m)
              : 0;
  int moves = 0;
  if (n >= 2 && end_m <= stop_m) {
    const double reach_m = codec->advance_max_cm / 100.0;
    int nv = fewestLegs(field, def ? def->field_clear : NULL, pts, n, reach_m,
                        codec->moves * reach_m, def && def->legs_first, v),
        total = 0;
    for (int i = 0; i + 1 < nv && total <= codec->moves; i++) {
      pieces[i] = legPieces(hypot(v[2 * i + 2] - v[2 * i], v[2 * i + 3] - v[2 * i + 1]), reach_m);
      total += pieces[i];
    }
    if (nv >= 2 && total <= codec->moves) {
      /* each cap widens the same cut; the one scoring highest is kept */
      const size_t bytes = sizeof *v * 2 * (size_t)nv;
      memcpy(cut, v, bytes);
      memcpy(kept, v, bytes);
      int n_caps = def && def->clear ? def->n_caps : 0, chosen = 0;
      double best = 0.0;
      mgChromosome c;
      for (int k = 0; k < n_caps; k++) {
        memcpy(v, cut, bytes);
        if (def->caps_m[k] > 0) widenLegs(def->clear, v, nv, pieces, reach_m, def->caps_m[k]);
        if (!def->score) {
          memcpy(kept, v, bytes); /* one cap, nothing to rank it on */
          break;
        }
        encodeLegs(v, nv, pieces, start_yaw_rad, codec, w, &c);
        double sc = def->score(def->user, &c);
        if (k == 0 || sc > best) best = sc, chosen = k, memcpy(kept, v, bytes);
      }
      if (n_caps > 0 && def->score && def->max_scores > 0)
        best = polishLegs(def, kept, nv, pieces, reach_m, start_yaw_rad, codec, best, w);
      moves = encodeLegs(kept, nv, pieces, start_yaw_rad, codec, w, out);
      if (pick) pick->cap = chosen, pick->score = best;
    }
  }
  free(pts), free(v), free(w), free(cut), free(kept), free(pieces);
  return moves;
}
