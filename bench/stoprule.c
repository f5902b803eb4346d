/* The stop rule (include/microga/stoprule.h) off line:
 *
 *   stoprule_bench table
 *   stoprule_bench record WORLD PLAN N [SEED [JOBS]] > FILE
 *   stoprule_bench decide FILE...
 *   stoprule_bench policy K MOVES START FINALIST...
 *
 * table: the exact chance of acceptance and mean sample count of the
 * default sequential test and of a few alternatives, at true rates from
 * 90 to 100 %. record: the outcomes (1 reached untouched, 0 not) of
 * samples 0..N-1 of the validate stream of SEED (default 0) for the plan
 * file PLAN under the default spread, as `microga replay --spread N
 * --spread-seed SEED` simulates them, one line of 0s and 1s. decide: for
 * each recorded FILE, the default test on its outcomes in consecutive
 * ranges of n_max (the repeated confirmations of one plan, each on fresh
 * samples); with two or more files, the default race among them, each
 * plan's arm reading its own file from the start. policy: the calls a
 * robust run makes, on recordings indexed by sample number (samples 0..K-1
 * stand for the scored ones): the start's confirmation and the budget it
 * leaves, each finalist's confirmation on the next fresh range until one
 * is accepted, else the race among all of them on ranges after those. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "microga/fitness.h"
#include "microga/plan.h"
#include "microga/pool.h"
#include "microga/robust.h"
#include "microga/robust_policy.h"
#include "microga/spread.h"
#include "microga/stoprule.h"
#include "microga/world.h"

#define MG_BENCH_OUTCOMES_MAX 1000000
/* the collision rule's penalty in bounding radii (DESIGN 5); a sample's
 * success does not depend on it */
#define MG_BENCH_PENALTY_RADII 3.0

typedef struct Outcomes {
  const char *path;
  unsigned char *ok;
  int n;
} Outcomes;

/* the fixed rule it replaces: at most 1 failure in 48 fresh samples */
#define MG_BENCH_FIXED_N 48

static void printDesign(const char *name, const mgStopRuleDef *def) {
  static const double rates[] = {0.90, 0.93, 0.95, 0.96, 0.97, 0.975, 0.98, 0.99, 1.0};
  printf("%s: p0 %.3g p1 %.3g alpha %.3g beta %.3g n_max %d\n", name, def->p0, def->p1, def->alpha,
         def->beta, def->n_max);
  printf("| true rate | accepted | mean samples | at most 1 of %d failed |\n|---|---|---|---|\n",
         MG_BENCH_FIXED_N);
  for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++) {
    double acc, mean_n, p = rates[i];
    if (mgStopRule_operating(def, p, &acc, &mean_n) != 0) {
      fputs("out of memory\n", stderr);
      exit(1);
    }
    double fixed =
        pow(p, MG_BENCH_FIXED_N) + MG_BENCH_FIXED_N * (1.0 - p) * pow(p, MG_BENCH_FIXED_N - 1);
    printf("| %.3f | %.4f | %.1f | %.4f |\n", p, acc, mean_n, fixed);
  }
}

static int table(void) {
  mgStopRuleDef def = mgStopRule_default();
  printDesign("default", &def);
  mgStopRuleDef shorter = def;
  shorter.n_max = 400;
  printDesign("truncated at 400", &shorter);
  mgStopRuleDef looser = def;
  looser.beta = 0.10;
  printDesign("beta 0.10", &looser);
  mgStopRuleDef before = def;
  before.p1 = 0.98;
  printDesign("p1 0.98 (the default until the 6-move runs had to end in seconds)", &before);
  mgStopRuleDef wider = def;
  wider.p1 = 0.99;
  printDesign("p1 0.99", &wider);
  return 0;
}

static int record(int argc, char **argv) {
  long n = atol(argv[4]);
  uint64_t seed = argc > 5 ? strtoull(argv[5], NULL, 10) : 0;
  mgError err = {0};
  mgWorld *world = NULL;
  mgPlan plan;
  if (n < 1 || n > MG_ROBUST_SAMPLES_MAX) {
    fprintf(stderr, "N must be 1..%d\n", MG_ROBUST_SAMPLES_MAX);
    return 2;
  }
  if (mgWorld_load(argv[2], &world, &err) != 0 || mgPlan_read(argv[3], &plan, &err) != 0) {
    fprintf(stderr, "%s\n", err.msg);
    mgWorld_free(world);
    return err.status;
  }
  mgFitnessDef fit = mgFitness_def(world->goal, world->goal_tolerance_m, MG_BENCH_PENALTY_RADII,
                                   world->robot.bounding_radius_m);
  mgPoolDef pdef = mgPool_defaultDef();
  pdef.jobs = argc > 6 ? atoi(argv[6]) : 0;
  mgSpread spread = mgSpread_default();
  mgEvaluation *each = malloc(sizeof *each * (size_t)n);
  mgPool *pool = NULL;
  mgRobustStats st;
  int rc = !each || mgPool_create(world, &fit, &pdef, &pool, &err) != 0 ||
           mgRobust_run(pool, &spread, &plan, mgSpread_stream(seed, MG_SPREAD_STREAM_VALIDATE), n,
                        &st, each, &err) != 0;
  if (rc) fprintf(stderr, "%s\n", each ? err.msg : "out of memory");
  for (long k = 0; !rc && k < n; k++) putchar(each[k].reached ? '1' : '0');
  if (!rc) {
    putchar('\n');
    fprintf(stderr, "%s: %ld of %ld samples reached the goal untouched (%.1f %%)\n", argv[3],
            st.successes, st.n, 100.0 * st.rate);
  }
  mgPool_free(pool);
  free(each);
  mgWorld_free(world);
  return rc ? 1 : 0;
}

/* a file of 0s and 1s (anything else ignored) into o */
static int readOutcomes(const char *path, Outcomes *o) {
  *o = (Outcomes){.path = path, .ok = NULL, .n = 0};
  FILE *fp = fopen(path, "r");
  if (!fp) return -1;
  o->ok = malloc(MG_BENCH_OUTCOMES_MAX);
  int c;
  while (o->ok && o->n < MG_BENCH_OUTCOMES_MAX && (c = fgetc(fp)) != EOF)
    if (c == '0' || c == '1') o->ok[o->n++] = c == '1';
  fclose(fp);
  return o->ok ? 0 : -1;
}

static const char *decisionName(mgStopDecision d) {
  return d == MG_STOP_ACCEPT ? "accept" : d == MG_STOP_REJECT ? "reject" : "truncated";
}

/* consecutive tests on one plan's outcomes, as a run's repeated
 * confirmations of it would take them (batches of 16, as a pool would) */
static void decideOne(const Outcomes *o) {
  mgStopRuleDef def = mgStopRule_default();
  int64_t next = 0;
  int accepted = 0, tests = 0, successes = 0;
  for (int i = 0; i < o->n; i++) successes += o->ok[i];
  printf("%s: %d samples, %.2f %% reached\n", o->path, o->n, 100.0 * successes / o->n);
  for (;;) {
    mgStopTest t;
    mgStopRule_begin(&def, &next, &t);
    if (t.first >= o->n) break;
    int want;
    while ((want = mgStopRule_want(&def, &t, 16)) > 0 && t.first + t.n < o->n) {
      int left = (int)(o->n - (t.first + t.n));
      mgStopRule_add(&def, &t, o->ok + t.first + t.n, want < left ? want : left);
    }
    printf("  samples %lld..%lld: %s after %d (%d failed)\n", (long long)t.first,
           (long long)(t.first + t.n - 1),
           t.decision ? decisionName(t.decision) : "undecided at the recording's end", t.n,
           t.failures);
    accepted += t.decision == MG_STOP_ACCEPT;
    tests++;
  }
  printf("  %d of %d tests accepted\n", accepted, tests);
}

static void race(const Outcomes *o, int n) {
  mgStopRaceDef def = mgStopRace_default();
  mgStopArm arms[MG_STOPRACE_ARMS_MAX];
  int64_t next = 0;
  mgStopRace_begin(&def, &next, arms, n);
  int arm, count, total = 0;
  while (mgStopRace_next(&def, arms, n, &arm, &count)) {
    if (arms[arm].n + count > o[arm].n) {
      printf("race: %s has too few samples recorded\n", o[arm].path);
      return;
    }
    mgStopRace_add(&arms[arm], o[arm].ok + arms[arm].n, count);
    total += count;
  }
  int lead = mgStopRace_leader(arms, n);
  printf("race (margin %.2f, delta %.2f, n_min %d, n_max %d): %d samples\n", def.margin, def.delta,
         def.n_min, def.n_max, total);
  for (int i = 0; i < n; i++)
    printf("  %s%s: %d of %d\n", o[i].path, i == lead ? " (answer)" : "", arms[i].successes,
           arms[i].n);
}

/* one confirmation of o on the next range of *next; the samples
 * simulated (a pool's batches of 16: those past the decision included) */
static int confirm(const mgStopRuleDef *def, const Outcomes *o, int64_t *next, mgStopTest *t) {
  mgStopRule_begin(def, next, t);
  int simulated = 0, want;
  while ((want = mgStopRule_want(def, t, 16)) > 0) {
    if (t->first + t->n + want > o->n) return -1;
    mgStopRule_add(def, t, o->ok + t->first + t->n, want);
    simulated += want;
  }
  return simulated;
}

static int policy(const Outcomes *o, int n, int k, int moves) {
  mgStopRuleDef def = mgStopRule_default();
  int64_t next = k;
  long simulated = 0;
  for (int i = 0; i < n; i++) {
    mgStopTest t;
    int sims = confirm(&def, &o[i], &next, &t);
    if (sims < 0) {
      printf("%s: too few samples recorded (%lld wanted)\n", o[i].path, (long long)next);
      return 3;
    }
    simulated += sims;
    printf("%s %s on samples %lld..%lld: %s after %d (%d failed), %d simulated\n",
           i ? "finalist" : "start", o[i].path, (long long)t.first, (long long)(t.first + t.n - 1),
           decisionName(t.decision), t.n, t.failures, sims);
    if (i == 0) {
      mgStopBudgetDef b = {MG_POLICY_PER_MOVE, MG_POLICY_SIMULATIONS_MIN, MG_POLICY_SIMULATIONS,
                           moves, t.n, t.n - t.failures, def.p1, MG_POLICY_HOPELESS};
      printf("  search budget: %ld simulations\n", mgStopRule_budget(&b));
    }
    if (t.decision == MG_STOP_ACCEPT) {
      printf("answer: %s, %ld confirmation samples\n", o[i].path, simulated);
      return 0;
    }
  }
  mgStopRaceDef rdef = mgStopRace_default();
  mgStopArm arms[MG_STOPRACE_ARMS_MAX];
  mgStopRace_begin(&rdef, &next, arms, n);
  int arm, count;
  while (mgStopRace_next(&rdef, arms, n, &arm, &count)) {
    if (arms[arm].first + arms[arm].n + count > o[arm].n) {
      printf("%s: too few samples recorded for the race (%lld wanted)\n", o[arm].path,
             (long long)next);
      return 3;
    }
    mgStopRace_add(&arms[arm], o[arm].ok + arms[arm].first + arms[arm].n, count);
    simulated += count;
  }
  int lead = mgStopRace_leader(arms, n);
  for (int i = 0; i < n; i++)
    printf("race %s on samples from %lld: %d of %d\n", o[i].path, (long long)arms[i].first,
           arms[i].successes, arms[i].n);
  printf("answer: %s, %ld confirmation and race samples\n", o[lead].path, simulated);
  return 0;
}

/* decide FILE... or policy K MOVES FILE...: files from argv[first] on */
static int decide(int argc, char **argv, int first, int k, int moves) {
  Outcomes o[MG_STOPRACE_ARMS_MAX];
  int n = argc - first, rc = 0;
  if (n > MG_STOPRACE_ARMS_MAX) {
    fprintf(stderr, "at most %d files\n", MG_STOPRACE_ARMS_MAX);
    return 2;
  }
  for (int i = 0; i < n; i++)
    if (readOutcomes(argv[first + i], &o[i]) != 0 || o[i].n == 0) {
      fprintf(stderr, "%s: no outcomes\n", argv[first + i]);
      for (int j = 0; j <= i; j++) free(o[j].ok);
      return 3;
    }
  if (k >= 0) {
    rc = policy(o, n, k, moves);
  } else {
    for (int i = 0; i < n; i++) decideOne(&o[i]);
    if (n > 1) race(o, n);
  }
  for (int i = 0; i < n; i++) free(o[i].ok);
  return rc;
}

int main(int argc, char **argv) {
  if (argc == 2 && strcmp(argv[1], "table") == 0) return table();
  if (argc >= 5 && argc <= 7 && strcmp(argv[1], "record") == 0) return record(argc, argv);
  if (argc >= 3 && strcmp(argv[1], "decide") == 0) return decide(argc, argv, 2, -1, 0);
  if (argc >= 5 && strcmp(argv[1], "policy") == 0 && atoi(argv[2]) >= 0 && atoi(argv[3]) >= 1)
    return decide(argc, argv, 4, atoi(argv[2]), atoi(argv[3]));
  fputs(
      "usage: stoprule_bench table\n"
      "       stoprule_bench record WORLD PLAN N [SEED [JOBS]] > FILE\n"
      "       stoprule_bench decide FILE...\n"
      "       stoprule_bench policy K MOVES START FINALIST...\n",
      stderr);
  return 2;
}
