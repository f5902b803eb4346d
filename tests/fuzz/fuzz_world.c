/* libFuzzer harness: the world loader (src/model/world.c, src/model/sdf.c,
 * src/model/robot.c) through mgWorld_loadString on arbitrary bytes.
 *
 * The input is named as a file in a directory that does not exist, so a
 * relative file:// include resolves to nothing, and the model search path
 * variables are cleared, so model:// finds only the bundled models: the
 * outcome depends on the input alone. An accepted world must be what the
 * simulation can build (finite poses, positive sizes, one robot with
 * links, a goal with a positive tolerance) and must print. */
#include <math.h>

#include "fuzz.h"
#include "microga/world.h"

#define FUZZ_SRC "/nonexistent-microga-fuzz/fuzz.world"

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  unsetenv("MICROGA_MODEL_PATH");
  unsetenv("GAZEBO_MODEL_PATH");
  return 0;
}

static void checkPose(const mgPose *p) {
  for (int i = 0; i < 3; i++) FUZZ_CHECK(isfinite(p->pos[i]));
  for (int i = 0; i < 9; i++) FUZZ_CHECK(isfinite(p->rot[i]) && fabs(p->rot[i]) <= 1.0 + 1e-9);
}

static void checkGeom(const mgGeom *g) {
  checkPose(&g->pose);
  FUZZ_CHECK(g->line >= 1);
  switch (g->type) {
  case MG_SHAPE_BOX:
    for (int i = 0; i < 3; i++) FUZZ_CHECK(g->size[i] > 0 && isfinite(g->size[i]));
    break;
  case MG_SHAPE_CYLINDER:
    FUZZ_CHECK(g->radius > 0 && g->length > 0 && isfinite(g->radius) && isfinite(g->length));
    break;
  case MG_SHAPE_SPHERE:
    FUZZ_CHECK(g->radius > 0 && isfinite(g->radius));
    break;
  case MG_SHAPE_PLANE: {
    double n = sqrt(g->normal[0] * g->normal[0] + g->normal[1] * g->normal[1] +
                    g->normal[2] * g->normal[2]);
    FUZZ_CHECK(fabs(n - 1.0) < 1e-9);
    break;
  }
  default:
    FUZZ_CHECK(!"unknown shape type");
  }
  FUZZ_CHECK(memchr(g->model, '\0', sizeof g->model) && memchr(g->name, '\0', sizeof g->name));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mgWorld *w = (mgWorld *)1; /* must come back NULL on failure */
  mgError err = {0};
  if (mgWorld_loadString((const char *)data, size, FUZZ_SRC, &w, &err) != 0) {
    FUZZ_CHECK(w == NULL);
    /* messages about an included model name that file, not the input */
    FUZZ_CHECK_ERR(err.status == MG_EXIT_INPUT || err.status == MG_EXIT_RUNTIME, &err);
    FUZZ_CHECK_ERR(err.msg[0] != '\0' && strchr(err.msg, '\n') == NULL, &err);
    FUZZ_CHECK_ERR(strstr(err.msg, ":") != NULL, &err);
    return 0;
  }
  FUZZ_CHECK(w != NULL && err.status == 0);
  FUZZ_CHECK(w->name[0] != '\0');
  FUZZ_CHECK(w->physics.step_s > 0 && w->physics.step_s <= 0.1);
  FUZZ_CHECK(w->physics.iters >= 1);
  for (int i = 0; i < 3; i++) FUZZ_CHECK(isfinite(w->physics.gravity[i]));
  if (w->has_ground) checkGeom(&w->ground);
  FUZZ_CHECK(w->nobstacles >= 0 && (w->nobstacles == 0 || w->obstacles != NULL));
  for (int i = 0; i < w->nobstacles; i++) checkGeom(&w->obstacles[i]);
  checkPose(&w->start);
  for (int i = 0; i < 6; i++) FUZZ_CHECK(isfinite(w->start_xyzrpy[i]));
  FUZZ_CHECK(isfinite(w->goal[0]) && isfinite(w->goal[1]));
  FUZZ_CHECK(w->goal_tolerance_m > 0 && isfinite(w->goal_tolerance_m));

  const mgRobotModel *r = &w->robot;
  FUZZ_CHECK(r->nlinks >= 1 && r->links != NULL);
  FUZZ_CHECK(r->njoints >= 0 && (r->njoints == 0 || r->joints != NULL));
  FUZZ_CHECK(isfinite(r->bounding_radius_m) && r->bounding_radius_m >= 0);
  for (int i = 0; i < r->nlinks; i++) {
    const mgLink *l = &r->links[i];
    checkPose(&l->pose);
    checkPose(&l->inertial_pose);
    FUZZ_CHECK(l->mass_kg > 0 && isfinite(l->mass_kg));
    for (int k = 0; k < 6; k++) FUZZ_CHECK(isfinite(l->inertia[k]));
    FUZZ_CHECK(l->ngeoms >= 0 && (l->ngeoms == 0 || l->geoms != NULL));
    for (int k = 0; k < l->ngeoms; k++) checkGeom(&l->geoms[k]);
  }
  for (int i = 0; i < r->njoints; i++) {
    const double *a = r->joints[i].axis;
    FUZZ_CHECK(fabs(sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) - 1.0) < 1e-9);
    checkPose(&r->joints[i].pose);
  }
  FUZZ_CHECK(r->drive.nparams >= 0 && r->drive.nparams <= MG_DRIVE_PARAMS_MAX);
  for (int i = 0; i < r->drive.nparams; i++) FUZZ_CHECK(isfinite(r->drive.params[i].value));
  /* the collision layer is cast to unsigned by the loader, render and sim */
  double layer = mgDrive_param(&r->drive, "obstacleBitmask", 1.0);
  FUZZ_CHECK(layer >= 1 && layer <= 0xffff && layer == floor(layer));

  char *out = NULL;
  size_t outlen = 0;
  FILE *fp = open_memstream(&out, &outlen);
  FUZZ_CHECK(fp != NULL);
  mgWorld_print(w, fp);
  FUZZ_CHECK(fclose(fp) == 0 && outlen > 0);
  free(out);
  mgWorld_free(w);
  return 0;
}
