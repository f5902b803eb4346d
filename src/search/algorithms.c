/* The table of optimiser algorithms (see include/microga/algorithms.h). */
#include "microga/algorithms.h"

#include <stdio.h>
#include <string.h>

#include "ga_improved.h"
#include "ga_paper.h"

static const mgOptimiserClass *const kAlgorithms[] = {
    &mgGaPaper_class,    /* the paper's micro-GA, unchanged */
    &mgGaImproved_class, /* the improved micro-GA of the same shape */
};
#define NALGORITHMS ((int)(sizeof kAlgorithms / sizeof kAlgorithms[0]))

const mgOptimiserClass *mgAlgorithms_find(const char *name) {
  for (int i = 0; i < NALGORITHMS; i++)
    if (strcmp(kAlgorithms[i]->name, name) == 0) return kAlgorithms[i];
  return NULL;
}

const mgOptimiserClass *mgAlgorithms_at(int i) {
  return i >= 0 && i < NALGORITHMS ? kAlgorithms[i] : NULL;
}

void mgAlgorithms_names(char *buf, size_t size) {
  size_t n = 0;
  buf[0] = '\0';
  for (int i = 0; i < NALGORITHMS && n < size; i++) {
    const char *sep = i == 0 ? "" : i == NALGORITHMS - 1 ? " or " : ", ";
    int w = snprintf(buf + n, size - n, "%s%s", sep, kAlgorithms[i]->name);
    if (w < 0) break;
    n += (size_t)w;
  }
}
