/* The gene codec (plan.h): gene spans of the default layout, codes written
 * and read back, levels and the commands mgCodec_decode makes of them
 * (short_turns wraps a turn, -360 deg's code to exactly 0), the nearest
 * code and its clamping, and the least turn with and without short_turns. */
#include <string.h>

#include "ensure.h"
#include "microga/plan.h"

int main(void) {
  mgCodec k = mgCodec_default();
  int first, nbits;
  ENSURE(mgCodec_geneSpan(&k, 0, &first, &nbits) == 1 && first == 0 && nbits == 14);
  ENSURE(mgCodec_geneSpan(&k, 1, &first, &nbits) == 0 && first == 14 && nbits == 10);
  ENSURE(mgCodec_geneSpan(&k, 10, &first, &nbits) == 1 && first == 120 && nbits == 14);
  ENSURE(mgCodec_geneSpan(&k, 11, &first, &nbits) == 0 && first == 134 && nbits == 10);

  /* a code written is the code read, LSB first, neighbours untouched */
  mgChromosome c = {.nbits = mgCodec_bits(&k)};
  memset(c.bit, 1, sizeof c.bit);
  mgCodec_setGene(&k, &c, 2, 5u); /* bits 24..37: 1 0 1 0 ... */
  ENSURE(mgCodec_gene(&k, &c, 2) == 5u);
  ENSURE(c.bit[23] == 1 && c.bit[24] == 1 && c.bit[25] == 0 && c.bit[26] == 1 && c.bit[37] == 0);
  ENSURE(c.bit[38] == 1 && mgCodec_gene(&k, &c, 3) == 1023u);
  mgChromosome_setGene(&c, 38, 10, 700u);
  ENSURE(mgChromosome_gene(&c, 38, 10) == 700u && mgCodec_gene(&k, &c, 3) == 700u);

  /* levels: linear over the range; the turn's top code is +360 deg */
  ENSURE(mgCodec_level(&k, 0, 0u) == -360.0 && mgCodec_level(&k, 0, 16383u) == 360.0);
  ENSURE(mgCodec_level(&k, 1, 1023u) == 50.0 && mgCodec_level(&k, 1, 0u) == 0.0);
  ENSURE_NEAR(mgCodec_level(&k, 1, 512u), 512.0 * 50.0 / 1023.0, 1e-12);
  /* commands: without short_turns the level; with them wrapped, -360 to +0 */
  ENSURE(mgCodec_command(&k, 0, 0u) == -360.0);
  mgCodec s = k;
  s.short_turns = 1;
  double zero = mgCodec_command(&s, 0, 0u);
  ENSURE(zero == 0.0 && !signbit(zero));
  ENSURE_NEAR(mgCodec_command(&s, 0, 14000u), mgCodec_level(&s, 0, 14000u) - 360.0, 1e-9);
  ENSURE(mgCodec_command(&s, 1, 1023u) == 50.0); /* an advance is never wrapped */

  /* nearest: half a level rounds away from 0; clamped to the range; a
   * level's own code for every advance code */
  ENSURE(mgCodec_nearest(&k, 0, 0.0) == 8192u); /* 8191.5 */
  ENSURE(mgCodec_nearest(&k, 0, -1000.0) == 0u && mgCodec_nearest(&k, 0, 1000.0) == 16383u);
  ENSURE(mgCodec_nearest(&k, 1, -3.0) == 0u && mgCodec_nearest(&k, 1, 1e6) == 1023u);
  for (uint32_t v = 0; v < 1024u; v++) ENSURE(mgCodec_nearest(&k, 1, mgCodec_level(&k, 1, v)) == v);

  /* the least turn: exactly 0 with short_turns from -360, else the nearest */
  ENSURE(mgCodec_zeroTurn(&s) == 0u && mgCodec_command(&s, 0, mgCodec_zeroTurn(&s)) == 0.0);
  ENSURE(mgCodec_zeroTurn(&k) == 8192u);
  mgCodec h = s;
  h.turn_min_deg = -180.0, h.turn_max_deg = 180.0;
  ENSURE(mgCodec_zeroTurn(&h) == 8192u);

  /* decode is the commands of the genes in order */
  mgPlan plan;
  mgCodec_decode(&s, &c, &plan);
  ENSURE(plan.n == 12);
  for (int g = 0; g < 12; g++) {
    ENSURE(plan.cmd[g].type == (g % 2 ? MG_CMD_ADVANCE : MG_CMD_TURN));
    ENSURE(plan.cmd[g].value == mgCodec_command(&s, g, mgCodec_gene(&s, &c, g)));
  }
  ENSURE(plan.cmd[3].value == 700.0 * 50.0 / 1023.0);
  printf("test_codec: ok\n");
  return 0;
}
