/* The distance field's build on one world, as the optimiser builds it:
 *
 *   distfield WORLD [REACH_M [DUMP]]
 *
 * inflation by the robot's bounding radius, 1 cm cells, and the grid bound
 * to REACH_M (m) around the start (default 3: 6 moves x 50 cm; 0 = the
 * whole world). Prints the grid, the CPU seconds of the build and an FNV-1a
 * hash of every cell's distance bits and blocked flag; DUMP names a file
 * that receives the raw distances (nx * ny doubles, row by row). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "microga/distfield.h"

static double cpuSeconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv) {
  if (argc < 2 || argc > 4) {
    fputs("usage: distfield WORLD [REACH_M [DUMP]]\n", stderr);
    return 2;
  }
  mgWorld *w;
  mgError err = {0};
  if (mgWorld_load(argv[1], &w, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    return err.status;
  }
  mgDistfieldDef def = mgDistfield_defaultDef();
  def.inflate_m = w->robot.bounding_radius_m;
  def.reach_m = argc > 2 ? atof(argv[2]) : 3.0;
  mgDistfield *f;
  double t0 = cpuSeconds();
  if (mgDistfield_build(w, w->goal, &def, &f, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    mgWorld_free(w);
    return err.status;
  }
  double cpu_s = cpuSeconds() - t0;
  double h;
  int nx, ny;
  mgDistfield_size(f, &h, &nx, &ny);
  uint64_t hash = mgDistfield_hash(f);
  printf("%s: %d obstacles, grid %d x %d cells of %.4g m, build %.3f s CPU, hash %016llx\n",
         argv[1], w->nobstacles, nx, ny, h, cpu_s, (unsigned long long)hash);
  int rc = 0;
  if (argc > 3) {
    const double *d = mgDistfield_values(f);
    FILE *fp = fopen(argv[3], "wb");
    if (!fp || fwrite(d, sizeof *d, (size_t)nx * ny, fp) != (size_t)nx * ny) rc = 1;
    if (fp && fclose(fp) != 0) rc = 1;
  }
  mgDistfield_free(f);
  mgWorld_free(w);
  return rc;
}
