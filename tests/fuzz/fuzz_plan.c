/* libFuzzer harness: mgPlan_parse (src/base/plan.c) on arbitrary text.
 * On success every command must be a turn or an advance with a finite
 * value inside the reader's limits, and the plan must read back bit for
 * bit from its own written form (%.17g), as best.plan relies on. */
#include <math.h>

#include "fuzz.h"
#include "microga/plan.h"

#define FUZZ_SRC "fuzz.plan"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = fuzz_text(data, size);
  mgPlan plan, back;
  mgError err = {0};
  if (mgPlan_parse(text, FUZZ_SRC, &plan, &err) != 0) {
    fuzz_checkError(&err, FUZZ_SRC);
    free(text);
    return 0;
  }
  free(text);
  FUZZ_CHECK(err.status == 0);
  FUZZ_CHECK(plan.n >= 1 && plan.n <= MG_PLAN_MAX);
  for (int i = 0; i < plan.n; i++) {
    const mgCommand *c = &plan.cmd[i];
    FUZZ_CHECK(c->type == MG_CMD_TURN || c->type == MG_CMD_ADVANCE);
    FUZZ_CHECK(isfinite(c->value));
    if (c->type == MG_CMD_ADVANCE) FUZZ_CHECK(c->value >= 0);
  }
  FUZZ_CHECK(isfinite(mgPlan_advanceCm(&plan)) && isfinite(mgPlan_turnDeg(&plan)));

  /* round trip: write, parse, compare exactly */
  char *out = NULL;
  size_t outlen = 0;
  FILE *fp = open_memstream(&out, &outlen);
  FUZZ_CHECK(fp != NULL);
  mgPlan_write(&plan, fp);
  FUZZ_CHECK(fclose(fp) == 0);
  int rc = mgPlan_parse(out, FUZZ_SRC, &back, &err);
  if (rc != 0) fprintf(stderr, "written plan does not read back: %s\n", err.msg);
  FUZZ_CHECK(rc == 0);
  free(out);
  FUZZ_CHECK(back.n == plan.n);
  for (int i = 0; i < plan.n; i++) {
    FUZZ_CHECK(back.cmd[i].type == plan.cmd[i].type);
    FUZZ_CHECK(memcmp(&back.cmd[i].value, &plan.cmd[i].value, sizeof(double)) == 0);
  }
  return 0;
}
