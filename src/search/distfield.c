/* Geodesic distance-to-goal field (see include/microga/distfield.h).
 *
 *   y ^   cell (i, j) has its centre at (x0 + (i + 0.5) h, y0 + (j + 0.5) h)
 *     |   +---+---+---+        dist[j * nx + i]   metres to the goal
 *     |   |   | # |   |        flags[j * nx + i]  BLOCKED: centre within
 *     |   +---+---+---+                           inflate_m of an obstacle
 *     +-----------------> x                       REACHED: reached from the
 *                                                 goal through free cells
 *
 * Rasterising tests each obstacle only against the cells of its own
 * inflated footprint's bounding box (a wall plane: one binary search per
 * row, its distance being monotonic along a row), so the cost is the
 * cells covered, not cells x obstacles; the test itself is the same
 * per-cell predicate as always, so the blocked set is exactly the one a
 * test of every cell against every obstacle gives.
 *
 * Dijkstra runs twice over one binary heap: from the goal through free
 * cells, keyed by distance; then from every cell reached on into the rest,
 * keyed by the way in alone, so an unreachable or blocked cell is "as far
 * as the NEAREST reached cell plus the way in". Keyed by the sum instead, a
 * cell in a thin wall's band would take the far side's distance whenever
 * that side is nearer the goal, and a robot that hits the wall (its centre
 * always lies in the band on its own side) would be scored as if it had
 * got through. Moves: 8 king moves and 8 knight moves; a diagonal or
 * knight move needs the cells it sweeps to be open too, so no path cuts a
 * corner of a one-cell wall.
 *
 * Both phases poll for a pending stop signal (stop.h) every
 * MG_DF_POLL_CELLS cells of work, a few milliseconds. */
#include "microga/distfield.h"

#include "microga/stop.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MG_DF_MOVES 16
#define MG_DF_POLL_CELLS 16384    /* cells tested or settled between polls for a signal */
#define MG_DF_REACH_MARGIN_M 1.0  /* walls this far past the reach still shape the way round */
#define MG_DF_BLOCKED 1
#define MG_DF_REACHED 2

struct mgDistfield {
  int nx, ny;
  double x0, y0, h; /* grid origin and cell size (m) */
  double *dist;     /* nx * ny (m) */
  unsigned char *flags; /* nx * ny: MG_DF_BLOCKED | MG_DF_REACHED */
};

typedef struct HeapItem {
  double d;
  long cell;
} HeapItem;

typedef struct Heap {
  HeapItem *a;
  long n, cap;
} Heap;

mgDistfieldDef mgDistfield_defaultDef(void) {
  mgDistfieldDef d = {0.01, 0.0, 0.25, 4000000L, 0.0};
  return d;
}

mgDistfieldDef mgDistfield_planDef(const mgWorld *world, const mgCodec *codec) {
  mgDistfieldDef d = mgDistfield_defaultDef();
  d.inflate_m = world->robot.bounding_radius_m;
  d.reach_m = codec->moves * fmax(fabs(codec->advance_min_cm), fabs(codec->advance_max_cm)) /
              100.0; /* cm -> m */
  return d;
}

static int heapPush(Heap *hp, double d, long cell) {
  if (hp->n == hp->cap) {
    long cap = hp->cap ? hp->cap * 2 : 4096;
    HeapItem *a = realloc(hp->a, sizeof *a * (size_t)cap);
    if (!a) return -1;
    hp->a = a;
    hp->cap = cap;
  }
  long i = hp->n++;
  while (i > 0 && hp->a[(i - 1) / 2].d > d) {
    hp->a[i] = hp->a[(i - 1) / 2];
    i = (i - 1) / 2;
  }
  hp->a[i].d = d;
  hp->a[i].cell = cell;
  return 0;
}

static HeapItem heapPop(Heap *hp) {
  HeapItem top = hp->a[0], last = hp->a[--hp->n];
  long i = 0;
  for (;;) {
    long c = 2 * i + 1;
    if (c >= hp->n) break;
    if (c + 1 < hp->n && hp->a[c + 1].d < hp->a[c].d) c++;
    if (hp->a[c].d >= last.d) break;
    hp->a[i] = hp->a[c];
    i = c;
  }
  if (hp->n > 0) hp->a[i] = last;
  return top;
}

/* local coordinates of world point p in the frame of pose */
static void toLocal(const mgPose *pose, const double p[3], double out[3]) {
  double d[3] = {p[0] - pose->pos[0], p[1] - pose->pos[1], p[2] - pose->pos[2]};
  for (int r = 0; r < 3; r++)
    out[r] = pose->rot[0 * 3 + r] * d[0] + pose->rot[1 * 3 + r] * d[1] + pose->rot[2 * 3 + r] * d[2];
}

/* distance (m) from the ground point (x, y) to a box of half extents he
 * placed at pose, measured at the box centre's height */
static double boxDistance(const mgPose *pose, const double he[3], double x, double y) {
  double p[3] = {x, y, pose->pos[2]}, l[3], s = 0.0;
  toLocal(pose, p, l);
  for (int k = 0; k < 3; k++) {
    double e = fabs(l[k]) - he[k];
    if (e > 0) s += e * e;
  }
  return sqrt(s);
}

/* the obstacle's footprint distance (m) from (x, y); 0 inside;
 * DBL_MAX for geometry that is no wall (a horizontal plane) */
static double obstacleDistance(const mgGeom *g, double x, double y) {
  const mgPose *p = &g->pose;
  switch (g->type) {
    case MG_SHAPE_BOX: {
      double he[3] = {g->size[0] / 2, g->size[1] / 2, g->size[2] / 2};
      return boxDistance(p, he, x, y);
    }
    case MG_SHAPE_CYLINDER: {
      if (fabs(p->rot[8]) > 0.7) /* local z mostly vertical: an upright disc */
        return fmax(hypot(x - p->pos[0], y - p->pos[1]) - g->radius, 0.0);
      double he[3] = {g->radius, g->radius, g->length / 2};
      return boxDistance(p, he, x, y);
    }
    case MG_SHAPE_SPHERE:
      return fmax(hypot(x - p->pos[0], y - p->pos[1]) - g->radius, 0.0);
    case MG_SHAPE_PLANE: {
      double n[3];
      for (int r = 0; r < 3; r++)
        n[r] = p->rot[r * 3 + 0] * g->normal[0] + p->rot[r * 3 + 1] * g->normal[1] +
               p->rot[r * 3 + 2] * g->normal[2];
      double hn = hypot(n[0], n[1]);
      if (hn < 0.1) return DBL_MAX; /* a floor or ceiling, not a wall */
      double s = ((x - p->pos[0]) * n[0] + (y - p->pos[1]) * n[1]) / hn;
      return s > 0 ? s : 0.0; /* the solid side is behind the normal */
    }
  }
  return DBL_MAX;
}

/* grows [lo, hi] to hold the obstacle's horizontal extent; planes have none */
static void obstacleExtent(const mgGeom *g, double lo[2], double hi[2]) {
  double he[3];
  switch (g->type) {
    case MG_SHAPE_BOX: he[0] = g->size[0] / 2, he[1] = g->size[1] / 2, he[2] = g->size[2] / 2; break;
    case MG_SHAPE_CYLINDER: he[0] = he[1] = g->radius, he[2] = g->length / 2; break;
    case MG_SHAPE_SPHERE: he[0] = he[1] = he[2] = g->radius; break;
    default: return;
  }
  for (int c = 0; c < 8; c++) {
    double l[3] = {(c & 1) ? he[0] : -he[0], (c & 2) ? he[1] : -he[1], (c & 4) ? he[2] : -he[2]};
    double w[3];
    mgPose_apply(&g->pose, l, w);
    for (int k = 0; k < 2; k++) {
      if (w[k] < lo[k]) lo[k] = w[k];
      if (w[k] > hi[k]) hi[k] = w[k];
    }
  }
}

static const int kMove[MG_DF_MOVES][2] = {{1, 0},  {-1, 0}, {0, 1},   {0, -1}, {1, 1},  {1, -1},
                                          {-1, 1}, {-1, -1}, {1, 2},  {2, 1},  {-1, 2}, {-2, 1},
                                          {1, -2}, {2, -1}, {-1, -2}, {-2, -1}};

static int openCell(const mgDistfield *f, int i, int j) {
  return i >= 0 && j >= 0 && i < f->nx && j < f->ny &&
         !(f->flags[(long)j * f->nx + i] & MG_DF_BLOCKED);
}

/* a move from (i, j) by (di, dj) sweeps only free cells */
static int moveOpen(const mgDistfield *f, int i, int j, int di, int dj) {
  if (!openCell(f, i + di, j + dj)) return 0;
  if (abs(di) + abs(dj) == 1) return 1;
  if (abs(di) == 1 && abs(dj) == 1) return openCell(f, i + di, j) && openCell(f, i, j + dj);
  /* knight: the two cells of the straight line's path */
  int si = di > 0 ? 1 : -1, sj = dj > 0 ? 1 : -1;
  if (abs(di) == 2) return openCell(f, i + si, j) && openCell(f, i + si, j + sj);
  return openCell(f, i, j + sj) && openCell(f, i + si, j + sj);
}

/* Dijkstra from the heap's contents through open moves into open cells */
static int propagate(mgDistfield *f, Heap *hp, mgError *err) {
  double len[MG_DF_MOVES];
  for (int m = 0; m < MG_DF_MOVES; m++) len[m] = f->h * hypot(kMove[m][0], kMove[m][1]);
  long settled = 0;
  while (hp->n > 0) {
    if (++settled % MG_DF_POLL_CELLS == 0 && mgStop_check(err) != 0) return -1;
    HeapItem it = heapPop(hp);
    if (it.d > f->dist[it.cell]) continue; /* stale entry */
    int i = (int)(it.cell % f->nx), j = (int)(it.cell / f->nx);
    for (int m = 0; m < MG_DF_MOVES; m++) {
      if (!moveOpen(f, i, j, kMove[m][0], kMove[m][1])) continue;
      long c = (long)(j + kMove[m][1]) * f->nx + (i + kMove[m][0]);
      double d = it.d + len[m];
      if (d < f->dist[c]) {
        f->dist[c] = d;
        if (heapPush(hp, d, c) != 0)
          return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (distance field)");
      }
    }
  }
  return 0;
}

/* Dijkstra on into the cells not REACHED, the heap keyed by way[] (m from
 * the nearest reached cell, 0 there): a cell takes the distance of its
 * nearest reached cell plus the way in, the smaller distance on a tie.
 * Returns -1 with err on a stop signal or for memory */
static int propagateIn(mgDistfield *f, Heap *hp, double *way, mgError *err) {
  double len[MG_DF_MOVES];
  for (int m = 0; m < MG_DF_MOVES; m++) len[m] = f->h * hypot(kMove[m][0], kMove[m][1]);
  long settled = 0;
  while (hp->n > 0) {
    if (++settled % MG_DF_POLL_CELLS == 0 && mgStop_check(err) != 0) return -1;
    HeapItem it = heapPop(hp);
    if (it.d > way[it.cell]) continue; /* stale entry */
    int i = (int)(it.cell % f->nx), j = (int)(it.cell / f->nx);
    for (int m = 0; m < MG_DF_MOVES; m++) {
      int a = i + kMove[m][0], b = j + kMove[m][1];
      if (a < 0 || b < 0 || a >= f->nx || b >= f->ny) continue;
      long c = (long)b * f->nx + a;
      if (f->flags[c] & MG_DF_REACHED) continue;
      double w = it.d + len[m], d = f->dist[it.cell] + len[m];
      if (w < way[c] || (w == way[c] && d < f->dist[c])) {
        way[c] = w;
        f->dist[c] = d;
        if (heapPush(hp, w, c) != 0)
          return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (distance field)");
      }
    }
  }
  return 0;
}

/* the centre of cell (i, j); the one expression every test uses, so a cell
 * is judged on the same coordinates wherever it is tested */
static double cellX(const mgDistfield *f, long i) { return f->x0 + (i + 0.5) * f->h; }
static double cellY(const mgDistfield *f, long j) { return f->y0 + (j + 0.5) * f->h; }

static int blocks(const mgGeom *g, double inflate_m, double x, double y) {
  return obstacleDistance(g, x, y) <= inflate_m;
}

/* the horizontal extent (m) that holds every point within inflate_m of the
 * footprint obstacleDistance measures (the same cases); 0 for a plane,
 * which has none */
static int footprintExtent(const mgGeom *g, double inflate_m, double lo[2], double hi[2]) {
  const mgPose *p = &g->pose;
  if (g->type == MG_SHAPE_PLANE) return 0;
  int disc = g->type == MG_SHAPE_SPHERE || (g->type == MG_SHAPE_CYLINDER && fabs(p->rot[8]) > 0.7);
  if (disc) {
    double r = g->radius;
    lo[0] = p->pos[0] - r, lo[1] = p->pos[1] - r, hi[0] = p->pos[0] + r, hi[1] = p->pos[1] + r;
  } else {
    /* a box (or a lying cylinder, measured as one): its horizontal section
     * lies within its corners' projection */
    lo[0] = lo[1] = DBL_MAX, hi[0] = hi[1] = -DBL_MAX;
    obstacleExtent(g, lo, hi);
  }
  lo[0] -= inflate_m, lo[1] -= inflate_m, hi[0] += inflate_m, hi[1] += inflate_m;
  return 1;
}

/* the range of cell indices whose centres may lie in [lo, hi] along one
 * axis (grid origin o, n cells), one spare cell each side for rounding;
 * 0 when none does */
static int cellRange(double o, double h, int n, double lo, double hi, int *first, int *last) {
  double a = floor((lo - o) / h - 0.5) - 1, b = ceil((hi - o) / h - 0.5) + 1;
  if (!(a <= n - 1 && b >= 0)) return 0;
  *first = a < 0 ? 0 : (int)a;
  *last = b > n - 1 ? n - 1 : (int)b;
  return 1;
}

/* marks the cells of row j that a wall plane blocks: its distance is a
 * monotonic function of x along the row (each floating-point step of it is
 * monotonic), so the blocked cells are a prefix or a suffix of the row */
static void rasterPlaneRow(mgDistfield *f, const mgGeom *g, double inflate_m, int j) {
  double y = cellY(f, j);
  unsigned char *row = &f->flags[(long)j * f->nx];
  int first = blocks(g, inflate_m, cellX(f, 0), y);
  int last = blocks(g, inflate_m, cellX(f, f->nx - 1), y);
  if (first == last) {
    if (first)
      for (int i = 0; i < f->nx; i++) row[i] |= MG_DF_BLOCKED;
    return;
  }
  /* lo keeps first's answer, hi last's */
  int lo = 0, hi = f->nx - 1;
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (blocks(g, inflate_m, cellX(f, mid), y) == first)
      lo = mid;
    else
      hi = mid;
  }
  int from = first ? 0 : hi, to = first ? lo : f->nx - 1;
  for (int i = from; i <= to; i++) row[i] |= MG_DF_BLOCKED;
}

/* counts cells of work and polls for a stop signal every MG_DF_POLL_CELLS */
static int workDone(long *work, long cells, mgError *err) {
  *work += cells;
  if (*work < MG_DF_POLL_CELLS) return 0;
  *work = 0;
  return mgStop_check(err);
}

/* flags every cell whose centre is within inflate_m of an obstacle */
static int rasterise(mgDistfield *f, const mgWorld *world, double inflate_m, mgError *err) {
  long work = 0;
  for (int o = 0; o < world->nobstacles; o++) {
    const mgGeom *g = &world->obstacles[o];
    double lo[2], hi[2];
    int i0, i1, j0, j1;
    if (!footprintExtent(g, inflate_m, lo, hi)) {
      for (int j = 0; j < f->ny; j++) {
        rasterPlaneRow(f, g, inflate_m, j);
        if (workDone(&work, f->nx, err) != 0) return -1;
      }
      continue;
    }
    if (workDone(&work, 1, err) != 0) return -1;
    if (!cellRange(f->x0, f->h, f->nx, lo[0], hi[0], &i0, &i1) ||
        !cellRange(f->y0, f->h, f->ny, lo[1], hi[1], &j0, &j1))
      continue;
    for (int j = j0; j <= j1; j++) {
      double y = cellY(f, j);
      unsigned char *row = &f->flags[(long)j * f->nx];
      for (int i = i0; i <= i1; i++)
        if (!(row[i] & MG_DF_BLOCKED) && blocks(g, inflate_m, cellX(f, i), y))
          row[i] |= MG_DF_BLOCKED;
      if (workDone(&work, i1 - i0 + 1, err) != 0) return -1;
    }
  }
  return 0;
}

/* 1 when a move from cell c lands on a cell not REACHED */
static int touchesUnreached(const mgDistfield *f, long c) {
  int i = (int)(c % f->nx), j = (int)(c / f->nx);
  for (int m = 0; m < MG_DF_MOVES; m++) {
    int a = i + kMove[m][0], b = j + kMove[m][1];
    if (a >= 0 && b >= 0 && a < f->nx && b < f->ny && !(f->flags[(long)b * f->nx + a] & MG_DF_REACHED))
      return 1;
  }
  return 0;
}

/* the grid's bounds: the obstacles, the start and the goal plus pad; with
 * a reach, no farther than the square the robot can reach around the
 * start (and the goal) plus pad and MG_DF_REACH_MARGIN_M */
static void gridBounds(const mgWorld *world, const double goal[2], const mgDistfieldDef *def,
                       double lo[2], double hi[2]) {
  lo[0] = hi[0] = goal[0], lo[1] = hi[1] = goal[1];
  for (int k = 0; k < 2; k++) {
    lo[k] = fmin(lo[k], world->start.pos[k]);
    hi[k] = fmax(hi[k], world->start.pos[k]);
  }
  for (int o = 0; o < world->nobstacles; o++) obstacleExtent(&world->obstacles[o], lo, hi);
  double pad = def->margin_m + def->inflate_m;
  lo[0] -= pad, lo[1] -= pad, hi[0] += pad, hi[1] += pad;
  if (def->reach_m <= 0) return;
  double m = pad + MG_DF_REACH_MARGIN_M;
  for (int k = 0; k < 2; k++) {
    lo[k] = fmax(lo[k], fmin(world->start.pos[k] - def->reach_m, goal[k]) - m);
    hi[k] = fmin(hi[k], fmax(world->start.pos[k] + def->reach_m, goal[k]) + m);
  }
}

int mgDistfield_build(const mgWorld *world, const double goal[2], const mgDistfieldDef *def,
                      mgDistfield **out, mgError *err) {
  *out = NULL;
  if (!(def->cell_m > 0) || !(def->inflate_m >= 0) || !(def->margin_m >= 0) ||
      def->max_cells < 4 || !(def->reach_m >= 0) || !isfinite(def->reach_m))
    return mgError_set(err, MG_EXIT_USAGE, "distance field: bad cell size, inflation, margin or reach");
  if (mgStop_check(err) != 0) return -1; /* one that came while the world loaded */
  double lo[2], hi[2];
  gridBounds(world, goal, def, lo, hi);
  double h = def->cell_m;
  while (ceil((hi[0] - lo[0]) / h) * ceil((hi[1] - lo[1]) / h) > (double)def->max_cells) h *= 1.5;

  mgDistfield *f = calloc(1, sizeof *f);
  if (!f) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory (distance field)");
  f->h = h;
  f->x0 = lo[0];
  f->y0 = lo[1];
  f->nx = (int)ceil((hi[0] - lo[0]) / h);
  f->ny = (int)ceil((hi[1] - lo[1]) / h);
  if (f->nx < 2) f->nx = 2;
  if (f->ny < 2) f->ny = 2;
  long n = (long)f->nx * f->ny;
  f->dist = malloc(sizeof *f->dist * (size_t)n);
  f->flags = calloc((size_t)n, 1);
  Heap hp = {0};
  double *way = NULL; /* the second pass's key: m from the nearest reached cell */
  if (!f->dist || !f->flags) goto oom;
  for (long c = 0; c < n; c++) f->dist[c] = DBL_MAX;
  if (rasterise(f, world, def->inflate_m, err) != 0) goto fail;

  /* sources: the cells around the goal, at their exact distances */
  int gi = (int)floor((goal[0] - f->x0) / h - 0.5), gj = (int)floor((goal[1] - f->y0) / h - 0.5);
  for (int j = gj - 1; j <= gj + 2; j++)
    for (int i = gi - 1; i <= gi + 2; i++) {
      if (i < 0 || j < 0 || i >= f->nx || j >= f->ny) continue;
      long c = (long)j * f->nx + i;
      f->dist[c] = hypot(f->x0 + (i + 0.5) * h - goal[0], f->y0 + (j + 0.5) * h - goal[1]);
      if (heapPush(&hp, f->dist[c], c) != 0) goto oom;
    }
  if (propagate(f, &hp, err) != 0) goto fail;
  way = malloc(sizeof *way * (size_t)n);
  if (!way) goto oom;
  for (long c = 0; c < n; c++) {
    way[c] = f->dist[c] < DBL_MAX ? 0.0 : DBL_MAX;
    if (f->dist[c] < DBL_MAX) f->flags[c] |= MG_DF_REACHED;
  }
  /* the second pass starts from the reached cells next to an unreached
   * one: the others have nothing to relax (the result is the same, and
   * an open world no longer pays a second pass over all its cells) */
  for (long c = 0; c < n; c++)
    if ((f->flags[c] & MG_DF_REACHED) && touchesUnreached(f, c) &&
        heapPush(&hp, 0.0, c) != 0)
      goto oom;
  if (propagateIn(f, &hp, way, err) != 0) goto fail;
  free(way);
  free(hp.a);
  *out = f;
  return 0;
oom:
  mgError_set(err, MG_EXIT_RUNTIME, "out of memory (distance field)");
fail:
  free(way);
  free(hp.a);
  mgDistfield_free(f);
  return -1;
}

void mgDistfield_free(mgDistfield *field) {
  if (!field) return;
  free(field->dist);
  free(field->flags);
  free(field);
}

void mgDistfield_size(const mgDistfield *f, double *cell_m, int *nx, int *ny) {
  if (cell_m) *cell_m = f->h;
  if (nx) *nx = f->nx;
  if (ny) *ny = f->ny;
}

void mgDistfield_origin(const mgDistfield *f, double *x0_m, double *y0_m) {
  if (x0_m) *x0_m = f->x0;
  if (y0_m) *y0_m = f->y0;
}

const double *mgDistfield_values(const mgDistfield *f) { return f->dist; }

int mgDistfield_cellBlocked(const mgDistfield *f, int i, int j) {
  return (f->flags[(long)j * f->nx + i] & MG_DF_BLOCKED) != 0;
}

uint64_t mgDistfield_hash(const mgDistfield *f) {
  uint64_t hash = 1469598103934665603ULL;
  for (long c = 0; c < (long)f->nx * f->ny; c++) {
    unsigned char bytes[sizeof(double) + 1];
    memcpy(bytes, &f->dist[c], sizeof(double));
    bytes[sizeof(double)] = (f->flags[c] & MG_DF_BLOCKED) != 0;
    for (size_t k = 0; k < sizeof bytes; k++) hash = (hash ^ bytes[k]) * 1099511628211ULL;
  }
  return hash;
}

int mgDistfield_reaches(const mgDistfield *f, double x_m, double y_m, double radius_m) {
  int i0, i1, j0, j1;
  if (!cellRange(f->x0, f->h, f->nx, x_m - radius_m, x_m + radius_m, &i0, &i1) ||
      !cellRange(f->y0, f->h, f->ny, y_m - radius_m, y_m + radius_m, &j0, &j1))
    return 0;
  long home_i = (long)floor((x_m - f->x0) / f->h), home_j = (long)floor((y_m - f->y0) / f->h);
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      int home = i == home_i && j == home_j;
      if (!home && hypot(cellX(f, i) - x_m, cellY(f, j) - y_m) > radius_m) continue;
      if (f->flags[(long)j * f->nx + i] & MG_DF_REACHED) return 1;
    }
  return 0;
}

int mgDistfield_checkStart(const mgDistfield *f, const mgWorld *w, char *msg, size_t n) {
  double r = w->robot.bounding_radius_m;
  if (mgDistfield_reaches(f, w->start.pos[0], w->start.pos[1], r)) return 0;
  snprintf(msg, n,
           "%s: the goal cannot be reached from the start without coming closer than the "
           "robot's bounding radius (%.4g m) to an obstacle: the robot may be closed in",
           w->robot_at, r);
  return 1;
}

double mgDistfield_distance(const mgDistfield *f, double x_m, double y_m) {
  if (!isfinite(x_m) || !isfinite(y_m)) return MG_FITNESS_FAILED;
  /* clamp into the span of cell centres; the rest is a straight line */
  double cx0 = f->x0 + 0.5 * f->h, cy0 = f->y0 + 0.5 * f->h;
  double cx1 = cx0 + (f->nx - 1) * f->h, cy1 = cy0 + (f->ny - 1) * f->h;
  double x = fmin(fmax(x_m, cx0), cx1), y = fmin(fmax(y_m, cy0), cy1);
  double outside = hypot(x_m - x, y_m - y);
  double u = (x - cx0) / f->h, v = (y - cy0) / f->h;
  int i = (int)floor(u), j = (int)floor(v);
  if (i > f->nx - 2) i = f->nx - 2;
  if (j > f->ny - 2) j = f->ny - 2;
  u -= i;
  v -= j;
  const double *d = &f->dist[(long)j * f->nx + i];
  double a = d[0] + (d[1] - d[0]) * u, b = d[f->nx] + (d[f->nx + 1] - d[f->nx]) * u;
  return a + (b - a) * v + outside;
}

int mgDistfield_blocked(const mgDistfield *f, double x_m, double y_m) {
  double u = (x_m - f->x0) / f->h, v = (y_m - f->y0) / f->h;
  if (!(u >= 0 && v >= 0 && u < f->nx && v < f->ny)) return 1;
  return f->flags[(long)floor(v) * f->nx + (long)floor(u)] & MG_DF_BLOCKED;
}

double mgDistfield_fitness(const mgDistfield *field, const mgEvaluation *ev, double penalty_m) {
  if (ev->failure != MG_EVAL_OK) return MG_FITNESS_FAILED;
  if (ev->reached) return ev->distance_m;
  if (ev->collided)
    return mgDistfield_distance(field, ev->sim.contact_pos[0], ev->sim.contact_pos[1]) + penalty_m;
  return fmax(mgDistfield_distance(field, ev->sim.final_pos[0], ev->sim.final_pos[1]),
              ev->distance_m);
}
