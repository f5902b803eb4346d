/* `microga export --format gazebo --world FILE`: simulates the plan in the
 * world (as replay does, on past any contact) and writes a copy of the
 * world in which the robot is an actor playing that trajectory
 * (src/io/export_gazebo.c), for Gazebo classic. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "io/export_gazebo.h"
#include "microga/sim.h"
#include "microga/statelog.h"

#define MG_GAZEBO_RECORD_PERIOD 10 /* steps between trajectory records */

/* the plan's state log, simulated into a temporary file and read back */
static int simulate(const mgWorld *world, const mgPlan *plan, mgLog *log, mgError *err) {
  const char *dir = getenv("TMPDIR");
  char path[4096];
  snprintf(path, sizeof path, "%s/microga-gazebo-XXXXXX", dir && *dir ? dir : "/tmp");
  int fd = mkstemp(path);
  if (fd < 0) return mgError_set(err, MG_EXIT_RUNTIME, "cannot create a temporary log");
  FILE *fp = fdopen(fd, "w");
  if (!fp) {
    close(fd);
    unlink(path);
    return mgError_set(err, MG_EXIT_RUNTIME, "cannot write the temporary log");
  }
  mgSimDef def = mgSim_defaultDef();
  def.stop_at_contact = 0;
  def.record_period = MG_GAZEBO_RECORD_PERIOD;
  mgStatelogWriter w = {0};
  w.fp = fp;
  mgSimResult res;
  int rc = mgSim_run(world, plan, &def, &w, &res, err);
  if (fclose(fp) != 0 && rc == 0) rc = mgError_set(err, MG_EXIT_RUNTIME, "cannot write the temporary log");
  if (rc == 0) rc = mgStatelog_read(path, log, err);
  unlink(path);
  return rc;
}

int mgCli_exportGazebo(const char *world_name, const mgPlan *plan, const char *out) {
  if (!world_name) {
    fprintf(stderr, "microga: export --format gazebo needs --world FILE\n");
    return MG_EXIT_USAGE;
  }
  mgWorld *world;
  int status = mgCli_loadWorld(world_name, &world);
  if (status != 0) return status;
  mgError err = {0};
  mgLog log;
  memset(&log, 0, sizeof log);
  int rc = simulate(world, plan, &log, &err);
  if (rc == 0) {
    if (out && strcmp(out, "-") != 0) {
      mgAtomicFile af;
      rc = mgAtomicFile_open(&af, out, &err);
      if (rc == 0 && (rc = mgExport_gazeboWorld(world, &log, af.fp, &err)) != 0) mgAtomicFile_abort(&af);
      else if (rc == 0) rc = mgAtomicFile_commit(&af, &err);
    } else {
      rc = mgExport_gazeboWorld(world, &log, stdout, &err);
    }
  }
  mgLog_free(&log);
  mgWorld_free(world);
  return rc == 0 ? MG_EXIT_OK : mgCli_fail(&err);
}
