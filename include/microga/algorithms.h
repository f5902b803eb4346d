/* The table of optimiser algorithms by name (--algorithm NAME). A new
 * algorithm is one file that defines its mgOptimiserClass (optimiser.h)
 * plus one entry in the table in src/search/algorithms.c. */
#ifndef MICROGA_ALGORITHMS_H
#define MICROGA_ALGORITHMS_H

#include <stddef.h>

#include "microga/optimiser.h"

#define MG_ALGORITHM_DEFAULT "microga" /* measured better than paper on every shipped world */

/* the class named name, or NULL */
const mgOptimiserClass *mgAlgorithms_find(const char *name);
/* the i-th class (table order), or NULL past the end */
const mgOptimiserClass *mgAlgorithms_at(int i);
/* "paper or microga" (every name, table order) into buf */
void mgAlgorithms_names(char *buf, size_t size);

#endif
