/* mgbench: the in-process measurements of bench/bench.sh (not a test; speed
 * is never asserted anywhere).
 *
 *   mgbench --world FILE [--moves N] [--count N] [--seed S] [--pool]
 *
 * Draws `count` random chromosomes (seeded, so every run of the benchmark
 * sees the same plans), decodes them with the paper's codec at `moves`
 * moves and simulates each in optimiser mode (stop at first contact, no
 * log), exactly what a pool worker does. With --pool it then evaluates the
 * same plans through the forked pool with 1 job, in rounds that compare
 * in process / one pool batch / one plan per pool batch back to back (the
 * overhead), and the whole set as one batch with 1 and 2 jobs (throughput).
 *
 * Output, one CSV row per figure, no header:
 *
 *   world,moves,metric,value,unit
 *   maze2.world,6,us_per_step_cpu,7.12,us
 *
 * CPU time (CLOCK_PROCESS_CPUTIME_ID / getrusage) is what a loaded shared
 * machine does not inflate; wall figures are printed beside it. A pool
 * evaluation's CPU is the parent's plus its reaped children's. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "microga/fitness.h"
#include "microga/plan.h"
#include "microga/pool.h"
#include "microga/rng.h"
#include "microga/sim.h"
#include "microga/world.h"

#define MG_BENCH_COUNT_MAX 100000

static double clockSeconds(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static double tvSeconds(struct timeval tv) { return (double)tv.tv_sec + (double)tv.tv_usec * 1e-6; }

/* CPU seconds of this process (who = RUSAGE_SELF) or of its reaped children */
static double usageCpu(int who) {
  struct rusage ru;
  getrusage(who, &ru);
  return tvSeconds(ru.ru_utime) + tvSeconds(ru.ru_stime);
}

static long usageMaxRssKb(int who) {
  struct rusage ru;
  getrusage(who, &ru);
  return ru.ru_maxrss; /* kilobytes on Linux */
}

static int cmpDouble(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* the q-quantile (0..1) of v[0..n-1], nearest rank; sorts v */
static double quantile(double *v, int n, double q) {
  qsort(v, (size_t)n, sizeof *v, cmpDouble);
  int k = (int)ceil(q * n) - 1;
  return v[k < 0 ? 0 : k >= n ? n - 1 : k];
}

static const char *baseName(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

typedef struct Bench {
  const char *world_name;
  int moves;
} Bench;

static void row(const Bench *b, const char *metric, double value, const char *unit) {
  printf("%s,%d,%s,%.6g,%s\n", b->world_name, b->moves, metric, value, unit);
}

static int usage(void) {
  fprintf(stderr, "usage: mgbench --world FILE [--moves N] [--count N] [--seed S] [--pool]\n");
  return 2;
}

int main(int argc, char **argv) {
  const char *world_path = NULL;
  int moves = 6, count = 200, pool_too = 0;
  unsigned long long seed = 2022;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--pool") == 0) pool_too = 1;
    else if (i + 1 >= argc) return usage();
    else if (strcmp(argv[i], "--world") == 0) world_path = argv[++i];
    else if (strcmp(argv[i], "--moves") == 0) moves = atoi(argv[++i]);
    else if (strcmp(argv[i], "--count") == 0) count = atoi(argv[++i]);
    else if (strcmp(argv[i], "--seed") == 0) seed = strtoull(argv[++i], NULL, 10);
    else return usage();
  }
  if (!world_path || count < 1 || count > MG_BENCH_COUNT_MAX) return usage();

  mgError err = {0};
  mgWorld *world = NULL;
  if (mgWorld_load(world_path, &world, &err) != 0) {
    fprintf(stderr, "mgbench: %s\n", err.msg);
    return 3;
  }
  mgCodec codec = mgCodec_default();
  codec.moves = moves;
  if (mgCodec_validate(&codec, &err) != 0) {
    fprintf(stderr, "mgbench: --moves %d: %s\n", moves, err.msg);
    mgWorld_free(world);
    return 2;
  }
  mgPlan *plans = malloc(sizeof *plans * (size_t)count);
  mgEvaluation *evs = malloc(sizeof *evs * (size_t)count);
  double *cpu = malloc(sizeof *cpu * (size_t)count), *wall = malloc(sizeof *wall * (size_t)count);
  if (!plans || !evs || !cpu || !wall) {
    fprintf(stderr, "mgbench: out of memory\n");
    return 1;
  }
  mgRng rng;
  mgRng_seed(&rng, seed);
  static mgChromosome c;
  c.nbits = mgCodec_bits(&codec);
  for (int i = 0; i < count; i++) {
    for (int k = 0; k < c.nbits; k++) c.bit[k] = (uint8_t)(mgRng_next(&rng) >> 63);
    mgCodec_decode(&codec, &c, &plans[i]);
  }
  Bench b = {baseName(world_path), moves};
  double dt = world->physics.step_s > 0 ? world->physics.step_s : 0.002;

  /* in process: what one pool child does, minus the fork and the log file */
  mgPoolDef pdef = mgPool_defaultDef();
  double sim_total_s = 0, cpu_total_s = 0, wall_total_s = 0;
  long collided = 0;
  for (int i = 0; i < count; i++) {
    mgSimResult res;
    double c0 = clockSeconds(CLOCK_PROCESS_CPUTIME_ID), w0 = clockSeconds(CLOCK_MONOTONIC);
    if (mgSim_run(world, &plans[i], &pdef.sim, NULL, &res, &err) != 0) {
      fprintf(stderr, "mgbench: plan %d: %s\n", i, err.msg);
      return 1;
    }
    cpu[i] = clockSeconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
    wall[i] = clockSeconds(CLOCK_MONOTONIC) - w0;
    cpu_total_s += cpu[i];
    wall_total_s += wall[i];
    sim_total_s += res.sim_seconds;
    collided += res.collided;
  }
  double steps = sim_total_s / dt;
  row(&b, "plans", count, "count");
  row(&b, "collided", (double)collided, "count");
  row(&b, "step_s", dt, "s");
  row(&b, "steps", steps, "count");
  row(&b, "us_per_step_cpu", cpu_total_s / steps * 1e6, "us");
  row(&b, "sim_s_per_cpu_s", sim_total_s / cpu_total_s, "ratio");
  row(&b, "sim_s_per_wall_s", sim_total_s / wall_total_s, "ratio");
  double inproc_cpu_med = quantile(cpu, count, 0.5) * 1e3;
  double inproc_wall_med = quantile(wall, count, 0.5) * 1e3;
  row(&b, "inproc_cpu_ms_median", inproc_cpu_med, "ms");
  row(&b, "inproc_cpu_ms_p90", quantile(cpu, count, 0.9) * 1e3, "ms");
  row(&b, "inproc_wall_ms_median", inproc_wall_med, "ms");
  row(&b, "inproc_wall_ms_p90", quantile(wall, count, 0.9) * 1e3, "ms");

  if (pool_too) {
    mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m,
                                     MG_FITNESS_COLLISION_PENALTY_RADII, world->robot.bounding_radius_m);
    /* three pools with 1 job, alive for every round as in a run: rounds of
     * ~10 plans with prefix reuse off and on, and one plan per batch. Their
     * workers live until mgPool_free, and a child's CPU time reaches
     * RUSAGE_CHILDREN only once it is reaped, so a pool's CPU is its
     * workers' (read after its free, which adds one fork and exit, as a
     * run pays) plus the parent's own time during its batches */
    enum { P_OFF, P_ON, P_SINGLE, NPOOLS };
    mgPool *pools[NPOOLS] = {NULL, NULL, NULL};
    double parent_cpu[NPOOLS] = {0, 0, 0}, pool_wall[NPOOLS] = {0, 0, 0}, pool_cpu[NPOOLS];
    pdef.jobs = 1;
    for (int k = 0; k < NPOOLS; k++) {
      mgPoolDef d = pdef;
      if (k == P_OFF) d.prefix_cache_bytes = 0;
      if (mgPool_create(world, &fit, &d, &pools[k], &err) != 0) {
        fprintf(stderr, "mgbench: %s\n", err.msg);
        return 1;
      }
    }
    /* overhead: the set in rounds, each round measured four ways back to
     * back, so a load change on a shared machine hits them all alike */
    const int rounds = count >= 20 ? count / 10 : 1; /* ~10 plans a round: a GA generation's batch */
    double in_cpu = 0, in_wall = 0;
    for (int r = 0; r < rounds; r++) {
      int lo = count * r / rounds, hi = count * (r + 1) / rounds;
      double c0 = clockSeconds(CLOCK_PROCESS_CPUTIME_ID), w0 = clockSeconds(CLOCK_MONOTONIC);
      for (int i = lo; i < hi; i++) {
        mgSimResult res;
        if (mgSim_run(world, &plans[i], &pdef.sim, NULL, &res, &err) != 0) return 1;
      }
      in_cpu += clockSeconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
      in_wall += clockSeconds(CLOCK_MONOTONIC) - w0;
      for (int k = 0; k < NPOOLS; k++) {
        /* one plan per batch: the latency of a single evaluation */
        int step = k == P_SINGLE ? 1 : hi - lo;
        for (int i = lo; i < hi; i += step) {
          c0 = usageCpu(RUSAGE_SELF);
          w0 = clockSeconds(CLOCK_MONOTONIC);
          if (mgPool_evaluate(pools[k], &plans[i], step, &evs[i], &err) != 0) {
            fprintf(stderr, "mgbench: pool: %s\n", err.msg);
            return 1;
          }
          double w = clockSeconds(CLOCK_MONOTONIC) - w0;
          parent_cpu[k] += usageCpu(RUSAGE_SELF) - c0;
          pool_wall[k] += w;
          if (k == P_SINGLE) wall[i] = w;
        }
      }
    }
    long reused = mgPool_stats(pools[P_ON])->reused_steps;
    for (int k = 0; k < NPOOLS; k++) {
      double c0 = usageCpu(RUSAGE_CHILDREN);
      mgPool_free(pools[k]);
      pool_cpu[k] = usageCpu(RUSAGE_CHILDREN) - c0 + parent_cpu[k];
    }
    row(&b, "pool_batch_plans", (double)count / rounds, "count");
    row(&b, "pool_overhead_cpu_batch_reuse_off", pool_cpu[P_OFF] / in_cpu, "ratio");
    row(&b, "pool_overhead_wall_batch_reuse_off", pool_wall[P_OFF] / in_wall, "ratio");
    row(&b, "pool_overhead_cpu_batch", pool_cpu[P_ON] / in_cpu, "ratio");
    row(&b, "pool_overhead_wall_batch", pool_wall[P_ON] / in_wall, "ratio");
    row(&b, "pool_batch_reused_steps", (double)reused, "count");
    row(&b, "pool_overhead_cpu_single", pool_cpu[P_SINGLE] / in_cpu, "ratio");
    row(&b, "pool_single_cpu_ms_mean", pool_cpu[P_SINGLE] / count * 1e3, "ms");
    double pool_wall_med = quantile(wall, count, 0.5) * 1e3;
    row(&b, "pool_wall_ms_median", pool_wall_med, "ms");
    row(&b, "pool_wall_ms_p90", quantile(wall, count, 0.9) * 1e3, "ms");
    row(&b, "pool_overhead_wall_median", pool_wall_med / inproc_wall_med, "ratio");
    mgPool *pool = NULL;

    /* throughput: the whole set as one batch */
    double rate[3] = {0, 0, 0};
    for (int jobs = 1; jobs <= 2; jobs++) {
      pdef.jobs = jobs;
      if (mgPool_create(world, &fit, &pdef, &pool, &err) != 0) {
        fprintf(stderr, "mgbench: %s\n", err.msg);
        return 1;
      }
      double c0 = usageCpu(RUSAGE_SELF) + usageCpu(RUSAGE_CHILDREN);
      double w0 = clockSeconds(CLOCK_MONOTONIC);
      if (mgPool_evaluate(pool, plans, count, evs, &err) != 0) {
        fprintf(stderr, "mgbench: pool: %s\n", err.msg);
        return 1;
      }
      double w = clockSeconds(CLOCK_MONOTONIC) - w0;
      double cs = usageCpu(RUSAGE_SELF) + usageCpu(RUSAGE_CHILDREN) - c0;
      mgPool_free(pool);
      rate[jobs] = count / w;
      char name[64];
      snprintf(name, sizeof name, "evals_per_wall_s_jobs%d", jobs);
      row(&b, name, rate[jobs], "1/s");
      snprintf(name, sizeof name, "evals_per_cpu_s_jobs%d", jobs);
      row(&b, name, count / cs, "1/s");
    }
    row(&b, "speedup_jobs2", rate[2] / rate[1], "ratio");
    row(&b, "child_maxrss_kb", (double)usageMaxRssKb(RUSAGE_CHILDREN), "kB");
  }
  row(&b, "parent_maxrss_kb", (double)usageMaxRssKb(RUSAGE_SELF), "kB");
  free(plans);
  free(evs);
  free(cpu);
  free(wall);
  mgWorld_free(world);
  return 0;
}
