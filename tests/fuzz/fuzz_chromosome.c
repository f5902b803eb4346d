/* libFuzzer harness: mgChromosome_parse (src/base/plan.c) on arbitrary text.
 * On success the bits must be 0/1, at most MG_CHROM_MAX of them, and the
 * chromosome must read back unchanged from its own written form; decoding
 * a full-length chromosome with the paper's codec must give a plan inside
 * the codec's ranges. */
#include <math.h>

#include "fuzz.h"
#include "microga/plan.h"

#define FUZZ_SRC "fuzz.chromosome"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = fuzz_text(data, size);
  mgChromosome c, back;
  mgError err = {0};
  if (mgChromosome_parse(text, FUZZ_SRC, &c, &err) != 0) {
    fuzz_checkError(&err, FUZZ_SRC);
    free(text);
    return 0;
  }
  FUZZ_CHECK(err.status == 0);
  FUZZ_CHECK(c.nbits >= 1 && c.nbits <= MG_CHROM_MAX);
  for (int i = 0; i < c.nbits; i++) FUZZ_CHECK(c.bit[i] == 0 || c.bit[i] == 1);

  /* round trip through the one-line form */
  char line[MG_CHROM_MAX + 1];
  mgChromosome_format(&c, line);
  FUZZ_CHECK(strlen(line) == (size_t)c.nbits);
  FUZZ_CHECK(mgChromosome_parse(line, FUZZ_SRC, &back, &err) == 0);
  FUZZ_CHECK(back.nbits == c.nbits && memcmp(back.bit, c.bit, (size_t)c.nbits) == 0);

  mgCodec codec = mgCodec_default();
  if (c.nbits == mgCodec_bits(&codec)) {
    mgPlan plan;
    mgCodec_decode(&codec, &c, &plan);
    FUZZ_CHECK(plan.n == 2 * codec.moves);
    for (int i = 0; i < plan.n; i++) {
      const mgCommand *cmd = &plan.cmd[i];
      FUZZ_CHECK(cmd->type == (i % 2 == 0 ? MG_CMD_TURN : MG_CMD_ADVANCE));
      if (cmd->type == MG_CMD_TURN)
        FUZZ_CHECK(cmd->value >= codec.turn_min_deg && cmd->value <= codec.turn_max_deg);
      else
        FUZZ_CHECK(cmd->value >= codec.advance_min_cm && cmd->value <= codec.advance_max_cm);
    }
  }
  free(text);
  return 0;
}
