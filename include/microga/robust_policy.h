/* The robust search's policy (--robust K): where it starts, when it stops
 * and which plan it answers with. The run (run.h) asks it; it sees the
 * search only through the fitness cache, the optimiser's current best and a
 * sampler (robust.h), so a test drives it with a fake sampler.
 *
 *   start      the legs (route.h) in the widest field, of
 *              MG_POLICY_LEGS_MARGIN_CM down to 0 beyond the fitness's
 *              (1 cm steps, 5 mm at and below 5 cm: a hard stage's way may
 *              need every move at full length and leave a centimetre or
 *              two), that reach the goal's centre within the plan's moves,
 *              their corners nudged wider of the walls; else the nominal
 *              search's route. Without --moves (mgPolicy_moves) the
 *              widening's cap is the one the kinematic spread
 *              (clearmap.h) passes most often, and the corners are then
 *              polished on it: more clearance lengthens the way, and each
 *              metre of it spreads the end
 *   confirm    after each generation, the best plan when it passed all but
 *              MG_POLICY_TEST_SLACK of its K scored samples (a 98 % plan
 *              passes all 16 only 72 % of the time), then, unless that test
 *              accepted it, the start, whatever its samples (it was built,
 *              not selected on them), each once, by the sequential test of
 *              stoprule.h (mgStopRule_default: accepts a plan at 95 % with
 *              a chance of 5.0 %, rejects one at 98 % with 12.2 %) on its
 *              own fresh range of the optimise stream: samples K + c x
 *              n_max.. for the c-th plan tested (c counts the cache's
 *              tested entries, so a checkpoint needs no counter). Its
 *              counts go into its cache entry (test_samples, test_failures),
 *              which gives the decision back
 *   stop rule  the run stops once the best plan's test accepted it
 *              (mgPolicy_stopRule, the one place that decides it), or when
 *              the budget of mgStopRule_budget is spent: 200 simulations
 *              a move, times the chance that the start is below p1 and
 *              the chance that it is above MG_POLICY_HOPELESS given all
 *              its samples (those of the moves' choice too), within
 *              200..12,000 (a 6-move world's search, its tests and race
 *              end in about 10 s on 2 cores; a long maze whose start
 *              fails most of the time searches the least)
 *   re-test    a run the stop rule did not end races its
 *              MG_POLICY_FINALISTS best tried plans and its start
 *              (mgStopRace_default) on ranges after every confirmation's,
 *              each arm starting from its test's fresh samples and the
 *              kinematic spread's count (mgPolicy.kin), and answers with
 *              the race's leader
 *   answer     otherwise the tried plan that passed the largest share of its
 *              samples, then the most samples, the lowest fitness, the lowest
 *              bits: the K samples a plan was selected on flatter it, K + the
 *              fresh ones less so */
#ifndef MICROGA_ROBUST_POLICY_H
#define MICROGA_ROBUST_POLICY_H

#include "microga/cache.h"
#include "microga/clearmap.h"
#include "microga/distfield.h"
#include "microga/plan.h"
#include "microga/robust.h"
#include "microga/stoprule.h"
#include "microga/world.h"

#define MG_POLICY_FINALISTS 3
#define MG_POLICY_TEST_SLACK 1 /* scored failures a best may have and be tested */
#define MG_POLICY_CONFIRM_BATCH 32 /* fresh samples simulated at a time */
/* the budget (mgStopBudgetDef): simulations a move, and its clamp; the
 * simulations are counted without retries, which depend on the load */
#define MG_POLICY_PER_MOVE 200L
#define MG_POLICY_SIMULATIONS_MIN 200L
#define MG_POLICY_SIMULATIONS 12000L
#define MG_POLICY_HOPELESS 0.5 /* the budget's floor (mgStopBudgetDef.floor) */
#define MG_POLICY_LEGS_STOP_M 0.02 /* the start's legs end this near the goal's centre (m) */
#define MG_POLICY_LEGS_CUT_M 0.04  /* their trace keeps this much wider of the walls (m) */
/* the legs' clearance beyond the robot's radius, at most: more lengthens the
 * way, and each metre of it spreads the end (docs/optimiser.md) */
#define MG_POLICY_LEGS_MARGIN_CM 15
#define MG_POLICY_LEGS_FINE_MM 50 /* below this margin, 5 mm steps instead of 10 */

/* what a policy's own simulations are for, for the run's progress */
enum { MG_POLICY_PHASE_CONFIRM = 1, MG_POLICY_PHASE_RETEST = 2, MG_POLICY_PHASE_LEGS = 3 };
/* before each batch of a phase: samples done and the phase's most */
typedef void (*mgPolicyPhase)(void *user, int phase, int done, int total);

typedef struct mgPolicy {
  const mgRobustDef *def;    /* K, the race; def->samples 0: not a robust run */
  const mgCodec *codec;
  mgCache *cache;            /* every evaluated chromosome, confirmations included */
  mgSampler sampler;         /* def's spread and optimise stream */
  int confirm;               /* 1: confirmations and the stop rule (a robust run) */
  mgStopRuleDef rule;        /* the confirmation's test */
  mgStopRaceDef race;        /* the re-test's race */
  const mgChromosome *start; /* the first population's way to the goal, or NULL */
  int start_n, start_successes; /* its samples in the moves' choice (mgPolicy_moves), if any */
  int answered;              /* answer holds the re-test's choice */
  mgChromosome answer;
  mgPolicyPhase phase;       /* progress, or NULL */
  void *phase_user;
  /* the race's prior beside each finalist's test: its successes in
   * MG_POLICY_KIN_SAMPLES executions under the kinematic spread, on samples
   * the start's legs were not polished on (counted as MG_POLICY_KIN_PRIOR
   * samples); NULL: none */
  int (*kin)(void *user, const mgChromosome *c);
  void *kin_user;
} mgPolicy;
#define MG_POLICY_KIN_PRIOR 200

/* most samples a cache entry holds: K and a confirmation's range */
#define MG_POLICY_SAMPLES_MAX (MG_ROBUST_K_MAX + MG_STOPRULE_N_DEFAULT)

/* a policy for def (samples > 0: a robust run) over cache and sampler,
 * with the default test and race */
mgPolicy mgPolicy_make(const mgRobustDef *def, const mgCodec *codec, mgCache *cache,
                       mgSampler sampler);

/* the kinematic spread the start's legs are ranked on (mgClearmap_spread):
 * the run's spread, its goal tolerance, and a stream of its own */
typedef struct mgPolicyKin {
  const mgSpread *spread;
  uint64_t stream;
  double tolerance_m;
  /* the clearance of the fitness field (mgDistfield_planDef) for plans of
   * clear_moves moves, which legs of as many moves are widened on instead
   * of building it again; NULL: built where needed */
  const mgClearmap *clear;
  int clear_moves;
  /* MG_POLICY_PHASE_LEGS with the steps done and their most (each margin,
   * then each best candidate's polish and simulation; 50 scores of a
   * polish at a time), or NULL */
  mgPolicyPhase phase;
  void *phase_user;
} mgPolicyKin;
#define MG_POLICY_KIN_SAMPLES 1000 /* the legs' ranking and polish use samples 0..999 */
/* chromosome c's (codec's moves) successes in samples [first, first + n)
 * of kin's stream, executed by mgClearmap_spread from world's start on clear */
int mgPolicy_kinSuccesses(const mgPolicyKin *kin, const mgClearmap *clear, const mgWorld *world,
                          const double goal[2], const mgCodec *codec, const mgChromosome *c,
                          long first, int n);
#define MG_POLICY_POLISH_SCORES 600 /* the polish's scores of nudged legs, at most */
#define MG_POLICY_KIN_SAMPLES_MIN 200 /* a long maze's legs: fewer (MG_POLICY_KIN_SAMPLES x 6 / moves) */
/* a long maze's candidates are ranked on samples of their own, after the
 * polish's (0..999) and the race prior's (1000..1999) */
#define MG_POLICY_KIN_RANK_FIRST 2000
#define MG_POLICY_KIN_RANK 2000

/* START. The nominal search's route (route.h: the shortest way round the
 * walls, its trace MG_ROUTE_MARGIN_M wider than field's inflation), and for
 * a robust run (robust 1) the legs above, into *route; the moves the way
 * needs when there is one (more than codec->moves: route holds its first
 * codec->moves, the plan cannot get there), 0 when none, -1 when a
 * distance field fails (a stop signal: 128 + signal).
 * field is the fitness's distance field (the guide) */
int mgPolicy_start(const mgWorld *world, const double goal[2], const mgDistfield *field,
                   const mgCodec *codec, double tolerance_m, int robust, const mgPolicyKin *kin,
                   mgChromosome *route, mgError *err);

/* THE NUMBER OF MOVES, for a run that does not fix it. The paper's 6 first:
 * the first legs from MG_POLICY_LEGS_MARGIN_CM down to
 * MG_POLICY_MOVES_MARGIN_MM that fit them, widened and polished on kin
 * (above). Else the candidates: for each margin, widest first (up to
 * MG_POLICY_MOVES_MARGIN_MAX_CM), its legs in the moves they take (at
 * least MG_POLICY_MOVES_PAPER, at most max_moves; the same legs as a wider
 * margin's once; with kin, a second candidate cut for the fewest legs
 * rather than the fewest moves), widened to the cap kin passes most often
 * (up to MG_POLICY_MOVES_CAP_MAX_CM), until the paper's number fits. With
 * a sampler (a robust run) and kin, the MG_POLICY_MOVES_SIMULATED
 * candidates kin passes most often on MG_POLICY_KIN_RANK samples of their
 * own are polished on it, ranked again on those samples, and simulated on
 * the same MG_POLICY_MOVES_SAMPLES_K x k samples (k: robust_k, --robust K)
 * of the sampler's stream from MG_POLICY_MOVES_FIRST_SAMPLE (past every
 * test's range); the one whose simulated and kinematic rates average
 * highest wins, fewer moves among equals: a long maze's spread grows with
 * its length, so a wider way of more moves often does better; its legs are
 * then the run's start. Without, the first candidate at or below
 * MG_POLICY_MOVES_MARGIN_MM. kin's samples for the caps and the polish:
 * MG_POLICY_KIN_SAMPLES for up to 6 moves, fewer for more (a sample's cost
 * grows with the way), at least MG_POLICY_KIN_SAMPLES_MIN */
#define MG_POLICY_MOVES_PAPER 6
#define MG_POLICY_MOVES_MARGIN_MAX_CM 30 /* the widest margin tried (a long maze's corridors are wide) */
#define MG_POLICY_MOVES_CAP_MAX_CM 40 /* the widest their legs are widened to (a 1 m corridor's middle) */
#define MG_POLICY_MOVES_MARGIN_MM 50
#define MG_POLICY_MOVES_SAMPLES_K 8 /* 128 samples with --robust 16 */
#define MG_POLICY_MOVES_SIMULATED 3 /* candidates simulated: the kinematic spread's best */
#define MG_POLICY_MOVES_FIRST_SAMPLE (1L << 40)
typedef struct mgPolicyMoves {
  int moves;       /* the plan's moves */
  double margin_m; /* the margin the legs were cut at (beyond the robot's radius) */
  double clearance_m; /* the least clearance the widened legs keep (clearmap.h) */
  int found;       /* 0: no legs reach the goal in max_moves (moves is then the
                      paper's); 1: legs holds them, a robust run's start */
  int candidates;  /* legs considered */
  int samples, successes; /* the chosen legs' under the spread (0: not sampled) */
  int kin_successes, kin_samples; /* under the kinematic spread */
  mgChromosome legs;
} mgPolicyMoves;
/* codec: the run's gene widths (its moves ignored); sampler NULL: no
 * sampling; kin NULL (a nominal run): the legs widened to their cap, no
 * polish; -1 when a distance field, memory or the sampler fails (a stop
 * signal: 128 + signal) */
int mgPolicy_moves(const mgWorld *world, const double goal[2], const mgCodec *codec,
                   int max_moves, const mgSampler *sampler, int robust_k, const mgPolicyKin *kin,
                   mgPolicyMoves *out, mgError *err);

/* after each generation: confirms the start first (whatever its K scored
 * samples), then best when the start was not accepted, best passed all but
 * MG_POLICY_TEST_SLACK of its K and was not tried yet; -1 only when the
 * sampler fails */
int mgPolicy_confirm(mgPolicy *p, const mgChromosome *best, mgError *err);
/* THE STOP RULE: 1 when the test of best, or of a plan tried before it,
 * accepted it (mgPolicy_answer then answers with that plan) */
int mgPolicy_stopRule(const mgPolicy *p, const mgChromosome *best);
/* best's test decision (MG_STOP_UNDECIDED when it was not tried) */
mgStopDecision mgPolicy_decision(const mgPolicy *p, const mgChromosome *best);
/* the search budget in simulations (mgStopRule_budget of the start's samples) */
long mgPolicy_budget(const mgPolicy *p);
/* the stop rule, or simulations (retries aside) past mgPolicy_budget */
int mgPolicy_done(const mgPolicy *p, const mgChromosome *best, long simulations);
/* the re-test of a run the stop rule did not end (see above); -1 when the
 * sampler fails, with no answer chosen */
int mgPolicy_retest(mgPolicy *p, mgError *err);
/* the run's answer: the re-test's choice, else the best tried plan (above),
 * else best itself (a nominal run, or a best that missed the goal) */
void mgPolicy_answer(const mgPolicy *p, const mgChromosome *best, mgChromosome *answer);

#endif
