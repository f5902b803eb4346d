/* The paper's micro-GA (--algorithm paper; its Algorithm 3), kept exactly
 * as the paper and the authors' program define it. The algorithm is drawn
 * at the top of ga_paper.c; callers use it through optimiser.h.
 *
 * Counting. A generation is one pass of: evaluate the members whose fitness
 * is unknown, breed 10 children, evaluate them, rank 15, self-regulate to 5.
 * Evaluations count every chromosome handed to the evaluator (fitness
 * requests, cache hits included): 5 at the start, 10 per generation, and 3
 * after every cycle end that is followed by another generation. The default
 * 300 generations in 30 cycles make 5 + 3000 + 29 x 3 = 3092 evaluations.
 * Parents keep their known fitness and are never re-evaluated. */
#ifndef MICROGA_GA_PAPER_H
#define MICROGA_GA_PAPER_H

#include "microga/ga.h"
#include "microga/optimiser.h"

extern const mgOptimiserClass mgGaPaper_class;

/* --- the paper's own operators, exposed for tests --- */

/* crossover bits of generation gic within cycle: 6 + gic when (cycle + 1)
 * is even, else 23 - gic; clamped to the block size */
int mgGa_serial(int cycle, int generation_in_cycle, int block_bits);
/* copies dominant into child, takes serial random distinct positions of
 * block fragment and serial of a second random block (different from the
 * first when there is more than one) from other, then flips each bit with
 * probability rate. Writes the second block to *second when not NULL. */
void mgGa_crossover(const mgChromosome *dominant, const mgChromosome *other, int block_bits,
                    int nblocks, int fragment, int serial, double rate, mgRng *rng,
                    mgChromosome *child, int *second);

#endif
