/* The robust search's policy (--robust K): where it starts, when it stops
 * and which plan it answers with. The run (run.h) asks it; it sees the
 * search only through the fitness cache, the optimiser's current best and a
 * sampler (robust.h), so a test drives it with a fake sampler.
 *
 *   start      the legs (route.h) in the widest field, of
 *              MG_POLICY_LEGS_MARGIN_CM down to 0 beyond the fitness's
 *              (1 cm steps, 5 mm at and below 5 cm: a hard stage's way may
 *              need every move at full length and leave a centimetre or
 *              two), that reach the goal's centre within the plan's moves;
 *              else the nominal search's route
 *   confirm    a best plan that passed all K scored samples is tried on
 *              `confirm` fresh ones (samples K.. of the optimise stream);
 *              the count goes into its cache entry, so a checkpoint keeps it
 *   stop rule  the run stops on a confirmed best: at most
 *              MG_POLICY_CONFIRM_FAIL of its fresh samples failed
 *              (mgPolicy_stopRule, the one place that decides it), or when
 *              its simulation budget is spent
 *   re-test    a run the stop rule did not end tries its
 *              MG_POLICY_FINALISTS best tried plans and its start on
 *              MG_POLICY_FINAL more fresh samples each (after the
 *              confirmation's), and answers with the one that passed the
 *              largest share of all its samples
 *   answer     otherwise the tried plan that passed the largest share of its
 *              samples, then the most samples, the lowest fitness, the lowest
 *              bits: the K samples a plan was selected on flatter it, K + the
 *              fresh ones less so */
#ifndef MICROGA_ROBUST_POLICY_H
#define MICROGA_ROBUST_POLICY_H

#include "microga/cache.h"
#include "microga/distfield.h"
#include "microga/plan.h"
#include "microga/robust.h"
#include "microga/world.h"

#define MG_POLICY_CONFIRM 48      /* fresh samples of a confirmation */
#define MG_POLICY_CONFIRM_FAIL 1  /* failures among them that still stop the run */
#define MG_POLICY_FINALISTS 3
#define MG_POLICY_FINAL 200       /* fresh samples of each finalist in the re-test */
/* the run's simulations (retries aside, which depend on the machine's load)
 * after which a robust run stops */
#define MG_POLICY_SIMULATIONS 12000L
#define MG_POLICY_LEGS_STOP_M 0.02 /* the start's legs end this near the goal's centre (m) */
#define MG_POLICY_LEGS_CUT_M 0.04  /* their trace keeps this much wider of the walls (m) */
/* the legs' clearance beyond the robot's radius, at most: more lengthens the
 * way, and each metre of it spreads the end (docs/optimiser.md) */
#define MG_POLICY_LEGS_MARGIN_CM 15
#define MG_POLICY_LEGS_FINE_MM 50 /* below this margin, 5 mm steps instead of 10 */

typedef struct mgPolicy {
  const mgRobustDef *def;    /* K, the race; def->samples 0: not a robust run */
  const mgCodec *codec;
  mgCache *cache;            /* every evaluated chromosome, confirmations included */
  mgSampler sampler;         /* def's spread and optimise stream */
  int confirm;               /* fresh samples of a confirmation (0: no stop rule) */
  const mgChromosome *start; /* the first population's way to the goal, or NULL */
  int answered;              /* answer holds the re-test's choice */
  mgChromosome answer;
} mgPolicy;

/* a policy for def (samples > 0) over cache and sampler; confirm is
 * MG_POLICY_CONFIRM, less where K + it would pass MG_ROBUST_K_MAX (the
 * checkpointed sample counts stay within it) */
mgPolicy mgPolicy_make(const mgRobustDef *def, const mgCodec *codec, mgCache *cache,
                       mgSampler sampler);

/* START. The nominal search's route (route.h: the shortest way round the
 * walls, its trace MG_ROUTE_MARGIN_M wider than field's inflation), and for
 * a robust run (robust 1) the legs above, into *route; the moves the way
 * needs when there is one (more than codec->moves: route holds its first
 * codec->moves, the plan cannot get there), 0 when none, -1 when a
 * distance field fails (a stop signal: 128 + signal).
 * field is the fitness's distance field (the guide) */
int mgPolicy_start(const mgWorld *world, const double goal[2], const mgDistfield *field,
                   const mgCodec *codec, double tolerance_m, int robust, mgChromosome *route,
                   mgError *err);

/* after each generation: confirms best when it passed all K scored samples
 * and was not tried yet; -1 only when the sampler fails */
int mgPolicy_confirm(mgPolicy *p, const mgChromosome *best, mgError *err);
/* THE STOP RULE: 1 when best was confirmed (its fresh samples had at most
 * MG_POLICY_CONFIRM_FAIL failures) */
int mgPolicy_stopRule(const mgPolicy *p, const mgChromosome *best);
/* the stop rule, or simulations (retries aside) past MG_POLICY_SIMULATIONS */
int mgPolicy_done(const mgPolicy *p, const mgChromosome *best, long simulations);
/* the re-test of a run the stop rule did not end (see above); -1 when the
 * sampler fails, with no answer chosen */
int mgPolicy_retest(mgPolicy *p, mgError *err);
/* the run's answer: the re-test's choice, else the best tried plan (above),
 * else best itself (a nominal run, or a best that missed the goal) */
void mgPolicy_answer(const mgPolicy *p, const mgChromosome *best, mgChromosome *answer);

#endif
