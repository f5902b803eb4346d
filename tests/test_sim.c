/* Simulation fidelity and contracts on the shipped worlds:
 * - the paper's Table 2 turns and Table 3 advances land inside the paper's
 *   simulation bounds, and far inside them (0.25 deg, 2 mm);
 * - zero-length commands take no time; a plan lasts the sum of its moves;
 * - the final pose at the default step and at a quarter of it agree (1 cm);
 * - driving straight into a wall: contact reported at the wall, the robot
 *   stays on the near side; optimiser mode ends right there;
 * - the same plan in two processes gives the same log bytes;
 * - the log a run writes reads back to the run's result;
 * - a model the simulator cannot drive is refused with status 3. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ensure.h"
#include "world_fixture.h"
#include "microga/sim.h"

#define DEG (3.14159265358979323846 / 180.0)

static char tmpdir[256];

static mgPlan planOf(const char *text) {
  mgPlan p;
  mgError err = {0};
  ENSURE(mgPlan_parse(text, "test", &p, &err) == 0);
  return p;
}

static mgSimResult run(const mgWorld *w, const char *plan_text, double step_s, int stop) {
  mgPlan plan = planOf(plan_text);
  mgSimDef def = mgSim_defaultDef();
  def.step_s = step_s;
  def.stop_at_contact = stop;
  mgSimResult r;
  mgError err = {0};
  if (mgSim_run(w, &plan, &def, NULL, &r, &err) != 0) {
    fprintf(stderr, "%s: %s\n", plan_text, err.msg);
    exit(1);
  }
  ENSURE(isfinite(r.final_pos[0]) && isfinite(r.final_pos[1]) && isfinite(r.final_rpy[2]));
  return r;
}

/* Table 2: commanded turn, the paper's simulated range (deg) */
static const double table2[][3] = {{360, 358, 361}, {180, 179, 181}, {90, 89, 91},
                                   {45, 43, 46},    {10, 9, 11},     {5, 4, 7}};
/* Table 3: commanded advance, the paper's simulated range (cm) */
static const double table3[][3] = {{100, 98, 102}, {50, 48, 52}, {25, 24, 27},
                                   {15, 14, 16},   {10, 9, 11},  {5, 3, 7}};

static void testTables(const mgWorld *w) {
  for (int i = 0; i < 6; i++) {
    for (int sign = 1; sign >= -1; sign -= 2) {
      char plan[64];
      snprintf(plan, sizeof plan, "turn %g", sign * table2[i][0]);
      mgSimResult r = run(w, plan, 0, 0);
      /* unwrap the final yaw next to the command */
      double yaw = r.final_rpy[2] / DEG, want = sign * table2[i][0];
      yaw += 360.0 * round((want - yaw) / 360.0);
      printf("table 2: %-10s -> %9.4f deg (error %+.4f)\n", plan, yaw, yaw - want);
      ENSURE(sign * yaw >= table2[i][1] && sign * yaw <= table2[i][2]);
      ENSURE_NEAR(yaw, want, 0.25);
      /* in place: the model origin stays within 5 mm of the start */
      ENSURE(hypot(r.final_pos[0], r.final_pos[1]) < 0.005);
      ENSURE(!r.collided && !r.tipped);
    }
  }
  for (int i = 0; i < 6; i++) {
    char plan[64];
    snprintf(plan, sizeof plan, "advance %g", table3[i][0]);
    mgSimResult r = run(w, plan, 0, 0);
    double cm = r.final_pos[0] * 100;
    printf("table 3: %-12s -> %9.4f cm (error %+.4f), lateral %+.4f cm, yaw %+.4f deg\n", plan,
           cm, cm - table3[i][0], r.final_pos[1] * 100, r.final_rpy[2] / DEG);
    ENSURE(cm >= table3[i][1] && cm <= table3[i][2]);
    ENSURE_NEAR(cm, table3[i][0], 0.2);
    ENSURE(fabs(r.final_pos[1]) < 0.002 && fabs(r.final_rpy[2]) < 0.25 * DEG);
    ENSURE(fabs(r.final_pos[2]) < 0.002 && !r.tipped);
  }
}

static void testDurations(const mgWorld *w) {
  /* zero-length commands take (almost) no time */
  mgSimResult z = run(w, "turn 0; advance 0; turn 0; advance 0", 0, 0);
  ENSURE(z.sim_seconds < 0.01);
  ENSURE(hypot(z.final_pos[0], z.final_pos[1]) < 1e-4);
  /* a plan lasts the sum of its primitives: no sleeps between them */
  mgSimResult a = run(w, "turn 90", 0, 0), b = run(w, "advance 30", 0, 0);
  mgSimResult ab = run(w, "turn 90; advance 30", 0, 0);
  printf("durations: turn 90 %.3f s + advance 30 %.3f s = %.3f s; together %.3f s\n",
         a.sim_seconds, b.sim_seconds, a.sim_seconds + b.sim_seconds, ab.sim_seconds);
  ENSURE_NEAR(ab.sim_seconds, a.sim_seconds + b.sim_seconds, 0.05);
  ENSURE(a.sim_seconds > 0.2 && a.sim_seconds < 2.0 && b.sim_seconds > 0.2 && b.sim_seconds < 2.0);
  /* and ends where the two moves put it: 30 cm along +y */
  ENSURE_NEAR(ab.final_pos[0], 0.0, 0.003);
  ENSURE_NEAR(ab.final_pos[1], 0.30, 0.003);
}

static void testStepConvergence(const mgWorld *empty, const mgWorld *maze) {
  static const char *plans[] = {
      "turn 30; advance 45; turn -75; advance 20; turn 120; advance 50; turn -200; advance 10;"
      " turn 15; advance 35; turn -5; advance 5",
      "turn 360; advance 50; turn -360; advance 50",
  };
  for (int i = 0; i < 2; i++) {
    mgSimResult coarse = run(empty, plans[i], 0, 0);
    mgSimResult fine = run(empty, plans[i], empty->physics.step_s / 4, 0);
    double d = hypot(coarse.final_pos[0] - fine.final_pos[0], coarse.final_pos[1] - fine.final_pos[1]);
    printf("step convergence (empty, plan %d): %.2f mm apart, yaw %.3f deg apart\n", i, d * 1000,
           (coarse.final_rpy[2] - fine.final_rpy[2]) / DEG);
    ENSURE(d < 0.01);
  }
  /* a collision-free path through maze2's two openings */
  const char *through = "turn 35; advance 45; turn -35; advance 30; turn -70; advance 45;"
                        " turn 70; advance 40";
  mgSimResult coarse = run(maze, through, 0, 0);
  mgSimResult fine = run(maze, through, maze->physics.step_s / 4, 0);
  double d = hypot(coarse.final_pos[0] - fine.final_pos[0], coarse.final_pos[1] - fine.final_pos[1]);
  printf("step convergence (maze2): end (%.4f, %.4f) vs (%.4f, %.4f), %.2f mm apart\n",
         coarse.final_pos[0], coarse.final_pos[1], fine.final_pos[0], fine.final_pos[1], d * 1000);
  ENSURE(!coarse.collided && !fine.collided);
  ENSURE(coarse.final_pos[0] > 1.0); /* it did pass both inner walls */
  ENSURE(d < 0.01);
}

static void testWall(const mgWorld *maze) {
  /* inner wall 1: x = 0.5 (faces at 0.495 / 0.505), y in [-0.75, 0]; aim at y = -0.2 */
  const char *plan = "turn -30; advance 40; turn 30; advance 50; advance 50";
  mgSimResult pre = run(maze, "turn -30; advance 40; turn 30", 0, 0);
  mgSimResult r = run(maze, plan, 0, 0);
  double wheel_front = 0.058; /* wheel radius: the rims are the front of the robot */
  printf("wall: contact at t %.3f s, x %.4f; final x %.4f y %.4f\n", r.contact_t_s,
         r.contact_pos[0], r.final_pos[0], r.final_pos[1]);
  ENSURE(!pre.collided);
  ENSURE(r.collided && !r.stopped_at_contact && !r.tipped);
  ENSURE_NEAR(r.contact_pos[0] + wheel_front, 0.495, 0.004);
  ENSURE(r.contact_pos[1] < -0.1);
  ENSURE(r.final_pos[0] + wheel_front < 0.495 + 0.003 && r.final_pos[0] > 0.3);
  ENSURE(r.contact_t_s > pre.sim_seconds && r.contact_t_s < r.sim_seconds);

  mgSimResult s = run(maze, plan, 0, 1);
  ENSURE(s.collided && s.stopped_at_contact);
  ENSURE(s.contact_t_s == r.contact_t_s && s.sim_seconds == s.contact_t_s);
  ENSURE(s.final_pos[0] == s.contact_pos[0] && s.final_pos[1] == s.contact_pos[1]);
  ENSURE(s.contact_pos[0] == r.contact_pos[0]);
}

/* runs plan in a forked child that writes its log to path */
static void childRun(const mgWorld *w, const char *plan_text, const char *path) {
  fflush(stdout);
  pid_t pid = fork();
  ENSURE(pid >= 0);
  if (pid == 0) {
    mgPlan plan = planOf(plan_text);
    mgSimDef def = mgSim_defaultDef();
    mgSimResult r;
    mgError err = {0};
    FILE *fp = fopen(path, "w");
    mgStatelogWriter lw = {.fp = fp};
    int ok = fp && mgSim_run(w, &plan, &def, &lw, &r, &err) == 0 && fclose(fp) == 0;
    _exit(ok ? 0 : 1);
  }
  int st;
  ENSURE(waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0);
}

static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  ENSURE(fp != NULL);
  ENSURE(fseek(fp, 0, SEEK_END) == 0);
  long n = ftell(fp);
  rewind(fp);
  char *buf = malloc((size_t)n + 1);
  ENSURE(buf && fread(buf, 1, (size_t)n, fp) == (size_t)n);
  buf[n] = '\0';
  fclose(fp);
  return buf;
}

static void testDeterminismAndLog(const mgWorld *maze) {
  const char *plan = "turn 20; advance 50; turn -100; advance 45; turn 250; advance 50";
  char a[512], b[512];
  snprintf(a, sizeof a, "%s/a.log", tmpdir);
  snprintf(b, sizeof b, "%s/b.log", tmpdir);
  childRun(maze, plan, a);
  /* something else in between, so nothing carries over by accident */
  childRun(maze, "advance 50; turn 90", b);
  childRun(maze, plan, b);
  char *ta = slurp(a), *tb = slurp(b);
  ENSURE(strcmp(ta, tb) == 0);
  ENSURE(strstr(ta, "\nfinal ") != NULL);
  free(ta);
  free(tb);

  /* the log reads back to what the run returned, in-process as in a child */
  mgLog log;
  mgError err = {0};
  ENSURE(mgStatelog_read(a, &log, &err) == 0);
  mgSimResult r = run(maze, plan, 0, 0);
  ENSURE(log.result.final_pos[0] == r.final_pos[0] && log.result.final_pos[1] == r.final_pos[1]);
  ENSURE(log.result.final_rpy[2] == r.final_rpy[2] && log.result.sim_seconds == r.sim_seconds);
  ENSURE(log.result.collided == r.collided && log.result.contact_t_s == r.contact_t_s);
  ENSURE(log.header.step_s == maze->physics.step_s && log.header.record_period == 10);
  ENSURE(strstr(log.header.plan, "turn 20; advance 50; turn -100") == log.header.plan);
  /* a record at t = 0, one every 10 steps, and one at the end */
  long steps = lround(r.sim_seconds / log.header.step_s);
  ENSURE(log.nrecords == steps / 10 + 1 + (steps % 10 != 0));
  ENSURE(log.records[0].t_s == 0 && log.records[log.nrecords - 1].t_s == r.sim_seconds);
  ENSURE(log.records[log.nrecords - 1].pos[0] == r.final_pos[0]);
  ENSURE(r.collided == (log.ncontacts > 0));
  if (r.collided) ENSURE(log.contacts[0][0] == r.contact_t_s);
  mgLog_free(&log);
}

static void testBadModels(mgWorld *w) {
  mgPlan plan = planOf("advance 10");
  mgSimResult r;
  mgError err = {0};
  mgDrive saved = w->robot.drive;

  snprintf(w->robot.drive.left_joint, sizeof w->robot.drive.left_joint, "no_such_joint");
  ENSURE(mgSim_run(w, &plan, NULL, NULL, &r, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "no_such_joint") && strstr(err.msg, "model.sdf"));
  w->robot.drive = saved;

  for (int i = 0; i < w->robot.drive.nparams; i++)
    if (strcmp(w->robot.drive.params[i].key, "wheelDiameter") == 0) w->robot.drive.params[i].value = -1;
  err.status = 0;
  ENSURE(mgSim_run(w, &plan, NULL, NULL, &r, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "wheelDiameter"));
  w->robot.drive = saved;

  for (int i = 0; i < w->robot.drive.nparams; i++)
    if (strcmp(w->robot.drive.params[i].key, "yawGain") == 0) w->robot.drive.params[i].key[0] = 'X';
  err.status = 0;
  ENSURE(mgSim_run(w, &plan, NULL, NULL, &r, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "yawGain is missing"));
  w->robot.drive = saved;

  double mass = w->robot.links[0].mass_kg;
  w->robot.links[0].mass_kg = 0;
  err.status = 0;
  ENSURE(mgSim_run(w, &plan, NULL, NULL, &r, &err) == -1);
  ENSURE(err.status == MG_EXIT_INPUT && strstr(err.msg, "chassis"));
  w->robot.links[0].mass_kg = mass;
  ENSURE(mgSim_run(w, &plan, NULL, NULL, &r, &err) == 0);
}

int main(void) {
  const char *t = getenv("TMPDIR");
  snprintf(tmpdir, sizeof tmpdir, "%s/mg-sim-XXXXXX", t && *t ? t : "/tmp");
  ENSURE(mkdtemp(tmpdir) != NULL);
  mgWorld *empty = loadBundledWorld("empty.world"), *maze = loadBundledWorld("maze2.world");
  testTables(empty);
  testDurations(empty);
  testStepConvergence(empty, maze);
  testWall(maze);
  testDeterminismAndLog(maze);
  testBadModels(empty);
  mgWorld_free(empty);
  mgWorld_free(maze);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  ENSURE(system(cmd) == 0);
  puts("sim ok");
  return 0;
}
