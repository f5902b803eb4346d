/* The spread success rate in an export's provenance: in the JSON
 * provenance and in the header comment of every format when set, and
 * nowhere (the output unchanged, byte for byte) when it is not. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensure.h"
#include "microga/export.h"

/* fmt's output for plan and info, malloc'd */
static char *exported(mgExportFormat fmt, const mgPlan *plan, const mgExportInfo *info,
                      const mgCalibration *cal) {
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  ENSURE(fp != NULL);
  mgError err = {0};
  ENSURE(mgExport_write(fmt, plan, info, cal, fp, &err) == 0);
  ENSURE(fclose(fp) == 0);
  return buf;
}

int main(void) {
  mgCalibration cal;
  mgCalibration_builtin(&cal);
  mgPlan plan;
  mgError err = {0};
  ENSURE(mgPlan_parse("turn 30\nadvance 50\n", "inline plan", &plan, &err) == 0);
  mgExportInfo unset = mgExport_defaultInfo();
  unset.world = "obstacle1.world";
  unset.version = "test";
  /* the numbers alone do nothing without the flag */
  mgExportInfo numbers = unset;
  numbers.spread_samples = 200;
  numbers.spread_success_rate = 0.975;
  mgExportInfo set = numbers;
  set.has_spread = 1;
  const mgExportFormat fmts[] = {MG_EXPORT_TEXT, MG_EXPORT_JSON, MG_EXPORT_ARSDK,
                                 MG_EXPORT_NODE_SUMO};
  const char *line = "under the robot's spread (simulation): reached the goal untouched in "
                     "97.5 % of 200 executions";
  for (size_t i = 0; i < sizeof fmts / sizeof fmts[0]; i++) {
    char *a = exported(fmts[i], &plan, &unset, &cal);
    char *b = exported(fmts[i], &plan, &numbers, &cal);
    char *c = exported(fmts[i], &plan, &set, &cal);
    ENSURE(strcmp(a, b) == 0);
    ENSURE(strstr(a, "spread") == NULL);
    if (fmts[i] == MG_EXPORT_JSON) {
      ENSURE(strstr(c, "\"predicted_collision\": null, \"spread_success_rate\": 0.975, "
                       "\"spread_samples\": 200, \"microga_version\": \"test\"}") != NULL);
    } else {
      ENSURE(strstr(c, line) != NULL);
    }
    /* the spread is one addition, nothing else moves */
    ENSURE(strlen(c) > strlen(a));
    free(a);
    free(b);
    free(c);
  }
  printf("spread provenance in exports: all checks passed\n");
  return 0;
}
