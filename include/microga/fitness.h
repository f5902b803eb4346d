/* Fitness of one simulated plan, and the record of one
 * evaluation that the pool, the cache and the command line pass around.
 *
 * fitness (m, minimised) =
 *   no contact:  |final position - goal|            (ground plane, x y)
 *   contact:     |position at first contact - goal| + collision penalty
 *   failed run:  MG_FITNESS_FAILED                   (crash, hang, bad log, NaN)
 * Collision penalty: penalty_radii (3) x bounding radius, from the authors' Micro AG.c.
 * reached = no contact and distance <= tolerance. */
#ifndef MICROGA_FITNESS_H
#define MICROGA_FITNESS_H

#include "microga/statelog.h"

/* fitness of a failed evaluation (m): finite so means and sorting stay
 * well defined, and far beyond any distance in a maze (1000 km) */
#define MG_FITNESS_FAILED 1.0e6
/* the collision penalty in bounding radii (the authors' Micro AG.c): every
 * command's default, mgGaDef.collision_penalty_radii */
#define MG_FITNESS_COLLISION_PENALTY_RADII 3.0

/* why an evaluation produced no result; MG_EVAL_OK when it did */
typedef enum mgEvalFailure {
  MG_EVAL_OK = 0,
  MG_EVAL_CRASH,   /* the child died of a signal (segfault, abort, kill) */
  MG_EVAL_EXIT,    /* the child exited with a non-zero status (simulation error) */
  MG_EVAL_TIMEOUT, /* the child ran past its time limit and was killed */
  MG_EVAL_LOG,     /* missing, truncated or garbled state log */
  MG_EVAL_NAN,     /* the log parsed but carried a non-finite pose */
  MG_EVAL_FAILURE_KINDS
} mgEvalFailure;

/* the JSON / summary name of a failure kind ("crash", "exit", ...) */
const char *mgEvalFailure_name(mgEvalFailure kind);

typedef struct mgFitnessDef {
  double goal[2];        /* goal centre (m) */
  double tolerance_m;    /* goal radius (m) */
  double penalty_m;      /* added to the contact distance (m) */
} mgFitnessDef;

/* goal and tolerance from the caller; penalty = penalty_radii x bounding radius */
mgFitnessDef mgFitness_def(const double goal[2], double tolerance_m, double penalty_radii,
                           double bounding_radius_m);

typedef struct mgEvaluation {
  mgSimResult sim;       /* what the simulation reported (zero when failed) */
  mgEvalFailure failure; /* MG_EVAL_OK or why there is no result */
  double fitness;        /* m, minimised (see the top of this file) */
  double distance_m;     /* final position to the goal (m); MG_FITNESS_FAILED when failed */
  int collided;          /* robot touched an obstacle */
  int reached;           /* !collided && distance_m <= tolerance */
  int robust_samples;    /* --robust: perturbed executions scored (0: none) */
  int robust_successes;  /* of those, reached the goal */
  double robust_fitness; /* --robust: the optimiser's fitness (robust.h) */
  int test_samples;      /* the stop rule's test on fresh samples (robust_policy.h):
                            samples counted, 0 when not tested; robust_samples
                            includes them */
  int test_failures;     /* of those, failed */
} mgEvaluation;

/* scores a simulation result; a non-finite pose counts as MG_EVAL_NAN */
void mgFitness_score(const mgFitnessDef *def, const mgSimResult *sim, mgEvaluation *out);
/* the record of a failed evaluation: worst fitness, the given kind */
void mgFitness_failed(mgEvalFailure kind, mgEvaluation *out);
/* 1 when every number a fitness depends on is finite */
int mgFitness_resultFinite(const mgSimResult *sim);

#endif
