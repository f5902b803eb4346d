/* The real robot's spread: how far the Tuk-Tuk strays from a command, and
 * the success rate of a plan executed under it.
 *
 * Each command gets an independent error drawn uniformly from
 *
 *   turn     +-(turn_abs_deg   + turn_rel    x |turn_deg|)
 *   advance  +-(advance_abs_cm + advance_rel x advance_cm)
 *
 * fitted by default to the robot columns of the paper's Tables 2 and 3
 * (docs/export.md shows the fit against every row). Sample k of a stream
 * draws command j's error from a counter-based hash of (stream, k, j), so a
 * perturbed execution is a pure function of (stream, k, plan): the same for
 * any order, any --jobs, after a resume, and for every plan that shares the
 * commands (common random numbers). */
#ifndef MICROGA_SPREAD_H
#define MICROGA_SPREAD_H

#include <stdint.h>

#include "microga/plan.h"

typedef struct mgSpread {
  double turn_abs_deg;   /* deg */
  double turn_rel;       /* fraction of |turn| */
  double advance_abs_cm; /* cm */
  double advance_rel;    /* fraction of the advance */
} mgSpread;

/* the fit to the paper's robot columns: turn +-(2 deg + 1.2 %), advance +-(2 cm + 5 %) */
mgSpread mgSpread_default(void);
/* 1 when every term is finite and >= 0 (and the relative terms below 1) */
int mgSpread_valid(const mgSpread *s);
/* the half-width of the error of one command (deg or cm) */
double mgSpread_halfWidth(const mgSpread *s, const mgCommand *cmd);

/* the independent streams: samples an optimiser scores with and samples a
 * result is validated with never coincide for one seed; the start's legs
 * are ranked on a stream of their own (seed 0: the same start for every
 * seed) */
enum { MG_SPREAD_STREAM_OPTIMISE = 1, MG_SPREAD_STREAM_VALIDATE = 2, MG_SPREAD_STREAM_LEGS = 3 };
uint64_t mgSpread_stream(uint64_t seed, int purpose);

/* the error factor in [-1, 1) of command j in sample k of a stream */
double mgSpread_unit(uint64_t stream, long k, int j);
/* out = plan with every command perturbed as sample k of stream would
 * execute it; an advance never goes below 0. out may not alias plan. */
void mgSpread_perturb(const mgSpread *s, const mgPlan *plan, uint64_t stream, long k,
                      mgPlan *out);

/* the 95% Wilson score interval of successes in n trials */
void mgSpread_wilson(long successes, long n, double *lo, double *hi);

#endif
