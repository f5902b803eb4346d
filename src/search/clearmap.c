/* The walls' clearance map (see include/microga/clearmap.h). */
#include "microga/clearmap.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

struct mgClearmap {
  int nx, ny;
  double x0, y0, h; /* the field's grid (m) */
  double *c;        /* nx * ny clearances (m), [j * nx + i] */
};

/* the squared distance transform of f (n values, stride apart) in place:
 * f[q] = min over p of (q - p)^2 + f[p] (the lower envelope of the
 * parabolas rooted at each p); v, z and d are scratch of n, n + 1 and n.
 * Free cells enter as a large integer, not infinity, so the arithmetic
 * stays exact */
static void transform1d(double *f, long stride, int n, int *v, double *z, double *d) {
  int k = 0;
  v[0] = 0, z[0] = -DBL_MAX, z[1] = DBL_MAX;
  for (int q = 1; q < n; q++) {
    const double fq = f[q * stride] + (double)q * q;
    double s;
    for (;;) {
      int p = v[k];
      s = (fq - (f[p * stride] + (double)p * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      k--;
    }
    k++;
    v[k] = q, z[k] = s, z[k + 1] = DBL_MAX;
  }
  for (int q = 0, j = 0; q < n; q++) {
    while (z[j + 1] < q) j++;
    double dq = q - v[j];
    d[q] = dq * dq + f[v[j] * stride];
  }
  for (int q = 0; q < n; q++) f[q * stride] = d[q];
}

int mgClearmap_build(const mgDistfield *field, mgClearmap **out, mgError *err) {
  mgClearmap *m = calloc(1, sizeof *m);
  if (!m) return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for the clearance map");
  mgDistfield_size(field, &m->h, &m->nx, &m->ny);
  mgDistfield_origin(field, &m->x0, &m->y0);
  const int nx = m->nx, ny = m->ny, n = nx > ny ? nx : ny;
  m->c = malloc(sizeof *m->c * (size_t)nx * (size_t)ny);
  int *v = malloc(sizeof *v * (size_t)n);
  double *z = malloc(sizeof *z * (size_t)(n + 1)), *d = malloc(sizeof *d * (size_t)n);
  if (!m->c || !v || !z || !d) {
    free(v), free(z), free(d);
    mgClearmap_free(m);
    return mgError_set(err, MG_EXIT_RUNTIME, "out of memory for the clearance map");
  }
  /* more than any squared distance on the grid, in whole cells */
  const double far = 4.0 * ((double)nx * nx + (double)ny * ny);
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++)
      m->c[(long)j * nx + i] = mgDistfield_cellBlocked(field, i, j) ? 0.0 : far;
  for (int i = 0; i < nx; i++) transform1d(&m->c[i], nx, ny, v, z, d);
  for (int j = 0; j < ny; j++) transform1d(&m->c[(long)j * nx], 1, nx, v, z, d);
  for (long k = 0; k < (long)nx * ny; k++) {
    /* a field with nothing blocked: as far as the grid's diagonal */
    double cells = m->c[k] >= far ? hypot(nx, ny) : sqrt(m->c[k]);
    m->c[k] = cells > 0 ? (cells - 0.5) * m->h : 0.0;
  }
  free(v), free(z), free(d);
  *out = m;
  return 0;
}

void mgClearmap_free(mgClearmap *map) {
  if (!map) return;
  free(map->c);
  free(map);
}

double mgClearmap_at(const mgClearmap *map, double x_m, double y_m) {
  double u = (x_m - map->x0) / map->h, w = (y_m - map->y0) / map->h; /* in cells from the corner */
  if (!(u >= 0 && w >= 0 && u <= map->nx && w <= map->ny)) return 0.0;
  /* between centres; the outer half cells take their centre's value */
  u = fmin(fmax(u - 0.5, 0.0), map->nx - 1.0), w = fmin(fmax(w - 0.5, 0.0), map->ny - 1.0);
  int i = (int)u, j = (int)w;
  if (i > map->nx - 2) i = map->nx > 1 ? map->nx - 2 : 0;
  if (j > map->ny - 2) j = map->ny > 1 ? map->ny - 2 : 0;
  double fu = map->nx > 1 ? u - i : 0.0, fw = map->ny > 1 ? w - j : 0.0;
  const double *c = &map->c[(long)j * map->nx + i];
  const int di = map->nx > 1, dj = map->ny > 1 ? map->nx : 0;
  return (1 - fw) * ((1 - fu) * c[0] + fu * c[di]) + fw * ((1 - fu) * c[dj] + fu * c[dj + di]);
}

double mgClearmap_cell(const mgClearmap *map, double x_m, double y_m) {
  double u = (x_m - map->x0) / map->h, w = (y_m - map->y0) / map->h;
  if (!(u >= 0 && w >= 0 && u < map->nx && w < map->ny)) return 0.0;
  return map->c[(long)floor(w) * map->nx + (long)floor(u)];
}

int mgClearmap_nextPoint(int k, int n, double vouched_m, double step_m) {
  double points = floor(vouched_m / step_m); /* past k */
  if (k >= n || !(points >= 1.0)) return k + 1;
  return points >= n - k ? n : k + (int)points + 1;
}

double mgClearmap_segment(const mgClearmap *map, const double a[2], const double b[2]) {
  double dx = b[0] - a[0], dy = b[1] - a[1];
  int n = (int)ceil(hypot(dx, dy) / (0.5 * map->h));
  double least = mgClearmap_at(map, a[0], a[1]);
  for (int k = 1; k <= n; k++) {
    double c = mgClearmap_at(map, a[0] + dx * k / n, a[1] + dy * k / n);
    if (c < least) least = c;
  }
  return least;
}

double mgClearmap_plan(const mgClearmap *map, double x_m, double y_m, double yaw_rad,
                       const mgPlan *plan) {
  double at[2] = {x_m, y_m}, least = mgClearmap_at(map, x_m, y_m);
  for (int i = 0; i < plan->n; i++) {
    const mgCommand *cmd = &plan->cmd[i];
    if (cmd->type == MG_CMD_TURN) {
      yaw_rad += cmd->value * MG_RAD_PER_DEG;
      continue;
    }
    double to[2] = {at[0] + cos(yaw_rad) * cmd->value / 100.0, at[1] + sin(yaw_rad) * cmd->value / 100.0};
    double c = mgClearmap_segment(map, at, to);
    if (c < least) least = c;
    at[0] = to[0], at[1] = to[1];
  }
  return least;
}

/* 1 / sqrt(2), less a margin for rounding */
static const double kVouch = 0.70;

int mgClearmap_spread(const mgClearmap *map, const double start[3], const mgPlan *plan,
                      const mgSpread *spread, uint64_t stream, long first, int n,
                      const double goal[2], double tolerance_m) {
  int successes = 0;
  mgPlan p;
  for (long k = first; k < first + n; k++) {
    mgSpread_perturb(spread, plan, stream, k, &p);
    double yaw = start[2], at[2] = {start[0], start[1]};
    int clear = mgClearmap_at(map, at[0], at[1]) > 0;
    for (int i = 0; i < p.n && clear; i++) {
      const mgCommand *cmd = &p.cmd[i];
      if (cmd->type == MG_CMD_TURN) {
        yaw += cmd->value * MG_RAD_PER_DEG;
        continue;
      }
      double dx = cos(yaw) * cmd->value / 100.0, dy = sin(yaw) * cmd->value / 100.0;
      /* the points a cell apart, to the first contact. A point of
       * clearance c vouches for every point closer than c / sqrt(2) (the
       * bilinear map's steepest slope), so those are not read: the
       * outcome is that of reading them all */
      const int steps = (int)ceil(cmd->value / 100.0 / map->h);
      const double step_m = cmd->value / 100.0 / (steps > 0 ? steps : 1);
      for (int s = 1; s <= steps && clear;) {
        const double c = mgClearmap_at(map, at[0] + dx * s / steps, at[1] + dy * s / steps);
        clear = c > 0;
        s = mgClearmap_nextPoint(s, steps, c * kVouch, step_m);
      }
      at[0] += dx, at[1] += dy;
    }
    successes += clear && hypot(at[0] - goal[0], at[1] - goal[1]) <= tolerance_m;
  }
  return successes;
}
