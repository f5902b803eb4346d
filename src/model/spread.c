/* The real robot's spread and perturbed executions (see include/microga/spread.h). */
#include "microga/spread.h"

#include <math.h>

#include "microga/rng.h"

/* Table 2's robot column: 360 -> 354..366, 10 -> 8..12 deg; a + 360 b = 6 and
 * a + 10 b = 2 give 1.9 deg + 1.1 %, rounded up to the 2 deg + 1.2 %
 * so that 90 -> +-3.1 and 5 -> +-2.1 stay inside the measured rows' widths */
#define MG_SPREAD_TURN_ABS_DEG 2.0
#define MG_SPREAD_TURN_REL 0.012
/* Table 3's robot column: 100 -> 94..107, 50 -> 45..55, 10 -> 8..12 cm */
#define MG_SPREAD_ADVANCE_ABS_CM 2.0
#define MG_SPREAD_ADVANCE_REL 0.05
#define MG_WILSON_Z 1.959963984540054 /* two-sided 95 % */

mgSpread mgSpread_default(void) {
  mgSpread s = {MG_SPREAD_TURN_ABS_DEG, MG_SPREAD_TURN_REL, MG_SPREAD_ADVANCE_ABS_CM,
                MG_SPREAD_ADVANCE_REL};
  return s;
}

int mgSpread_valid(const mgSpread *s) {
  return isfinite(s->turn_abs_deg) && s->turn_abs_deg >= 0 && isfinite(s->turn_rel) &&
         s->turn_rel >= 0 && s->turn_rel < 1 && isfinite(s->advance_abs_cm) &&
         s->advance_abs_cm >= 0 && isfinite(s->advance_rel) && s->advance_rel >= 0 &&
         s->advance_rel < 1;
}

double mgSpread_halfWidth(const mgSpread *s, const mgCommand *cmd) {
  if (cmd->type == MG_CMD_TURN) return s->turn_abs_deg + s->turn_rel * fabs(cmd->value);
  return s->advance_abs_cm + s->advance_rel * fabs(cmd->value);
}

uint64_t mgSpread_stream(uint64_t seed, int purpose) {
  uint64_t x = seed ^ (0x9e3779b97f4a7c15ull * (uint64_t)purpose);
  mgRng_splitmix64(&x);
  return mgRng_splitmix64(&x);
}

double mgSpread_unit(uint64_t stream, long k, int j) {
  /* two splitmix64 rounds over (stream, k, j): independent of draw order */
  uint64_t x = stream ^ ((uint64_t)k * 0xd1b54a32d192ed03ull);
  uint64_t h = mgRng_splitmix64(&x);
  x = h ^ ((uint64_t)(unsigned)j * 0xaef17502108ef2d9ull);
  h = mgRng_splitmix64(&x);
  return (double)(h >> 11) * (2.0 / 9007199254740992.0) - 1.0; /* 53 bits -> [-1, 1) */
}

void mgSpread_perturb(const mgSpread *s, const mgPlan *plan, uint64_t stream, long k,
                      mgPlan *out) {
  out->n = plan->n;
  for (int j = 0; j < plan->n; j++) {
    const mgCommand *c = &plan->cmd[j];
    double v = c->value + mgSpread_unit(stream, k, j) * mgSpread_halfWidth(s, c);
    if (c->type == MG_CMD_ADVANCE && v < 0) v = 0;
    /* a zero command stays zero: a skipped move is not executed at all */
    if (c->value == 0) v = 0;
    out->cmd[j].type = c->type;
    out->cmd[j].value = v;
  }
}

void mgSpread_wilson(long successes, long n, double *lo, double *hi) {
  if (n <= 0) {
    *lo = 0;
    *hi = 1;
    return;
  }
  double p = (double)successes / (double)n, z2 = MG_WILSON_Z * MG_WILSON_Z;
  double den = 1 + z2 / (double)n;
  double centre = (p + z2 / (2.0 * (double)n)) / den;
  double half = MG_WILSON_Z * sqrt(p * (1 - p) / (double)n + z2 / (4.0 * (double)n * (double)n)) / den;
  /* at 0 and n successes the bound is exactly 0 or 1, not a rounding residue */
  *lo = successes == 0 ? 0.0 : fmax(0.0, centre - half);
  *hi = successes == n ? 1.0 : fmin(1.0, centre + half);
}
