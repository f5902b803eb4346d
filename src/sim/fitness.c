/* The paper's fitness with the authors' program's collision rule (include/microga/fitness.h).
 * Distances are measured in the ground plane (x, y) only: the robot's height
 * above the floor says nothing about how close it came to the goal. */
#include "microga/fitness.h"

#include <math.h>
#include <string.h>

const char *mgEvalFailure_name(mgEvalFailure kind) {
  switch (kind) {
    case MG_EVAL_OK: return "ok";
    case MG_EVAL_CRASH: return "crash";
    case MG_EVAL_EXIT: return "exit";
    case MG_EVAL_TIMEOUT: return "timeout";
    case MG_EVAL_LOG: return "log";
    case MG_EVAL_NAN: return "nan";
    default: return "unknown";
  }
}

mgFitnessDef mgFitness_def(const double goal[2], double tolerance_m, double penalty_radii,
                           double bounding_radius_m) {
  mgFitnessDef d;
  d.goal[0] = goal[0];
  d.goal[1] = goal[1];
  d.tolerance_m = tolerance_m;
  d.penalty_m = penalty_radii * bounding_radius_m;
  return d;
}

static double planeDistance(const double p[3], const double goal[2]) {
  return hypot(p[0] - goal[0], p[1] - goal[1]);
}

int mgFitness_resultFinite(const mgSimResult *sim) {
  for (int i = 0; i < 3; i++)
    if (!isfinite(sim->final_pos[i]) || !isfinite(sim->final_rpy[i])) return 0;
  if (sim->collided)
    for (int i = 0; i < 3; i++)
      if (!isfinite(sim->contact_pos[i])) return 0;
  return isfinite(sim->sim_seconds);
}

void mgFitness_failed(mgEvalFailure kind, mgEvaluation *out) {
  memset(out, 0, sizeof *out);
  out->failure = kind == MG_EVAL_OK ? MG_EVAL_EXIT : kind;
  out->fitness = MG_FITNESS_FAILED;
  out->distance_m = MG_FITNESS_FAILED;
}

void mgFitness_score(const mgFitnessDef *def, const mgSimResult *sim, mgEvaluation *out) {
  if (!mgFitness_resultFinite(sim)) {
    mgFitness_failed(MG_EVAL_NAN, out);
    return;
  }
  memset(out, 0, sizeof *out);
  out->sim = *sim;
  out->failure = MG_EVAL_OK;
  out->distance_m = planeDistance(sim->final_pos, def->goal);
  out->collided = sim->collided != 0;
  if (out->collided)
    out->fitness = planeDistance(sim->contact_pos, def->goal) + def->penalty_m;
  else
    out->fitness = out->distance_m;
  out->reached = !out->collided && out->distance_m <= def->tolerance_m;
}
