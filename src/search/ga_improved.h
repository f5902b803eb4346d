/* The improved micro-GA (--algorithm microga), a peer of the paper's
 * (ga_paper.h) behind the optimiser interface (optimiser.h). The shape and
 * the algorithm are described at the top of ga_improved.c. */
#ifndef MICROGA_GA_IMPROVED_H
#define MICROGA_GA_IMPROVED_H

#include "microga/ga.h"
#include "microga/optimiser.h"

extern const mgOptimiserClass mgGaImproved_class;

/* --- operators, exposed for tests --- */

/* genes are addressed as plan.h's codec does (mgCodec_geneSpan, _setGene) */
/* crossover on gene boundaries: child = dominant, then each gene is taken
 * whole from other with probability take (at least one gene when take > 0);
 * returns the genes taken */
int mgGaImp_geneCrossover(const mgCodec *codec, const mgChromosome *dominant,
                          const mgChromosome *other, double take, mgRng *rng,
                          mgChromosome *child);
/* creep mutation of gene g: its integer value moves by delta steps; turn
 * genes wrap round (-360 and +360 deg are the same heading), advance genes
 * clamp to their range */
void mgGaImp_creep(const mgCodec *codec, mgChromosome *c, int g, long delta);
/* local refinement: copies best into child and creeps k >= 1 random genes
 * (k geometric, mean ~1.5) by a normal step of sigma x the gene's range */
void mgGaImp_refine(const mgCodec *codec, const mgChromosome *best, double sigma, mgRng *rng,
                    mgChromosome *child);

/* compaction: child = src without its moves m..m+len-1 (len 1 or 2, m+len
 * <= n-1; of two random such runs the one whose commanded straight-line
 * displacement is shorter), their turns folded into move m+len's (wrapped to
 * +-180 deg, so later headings are kept), later moves shifted up len, and
 * len new last moves: a turn of about 0 (a normal step of sigma x range) and
 * a uniform advance. Returns m and sets *dropped = len, or returns -1
 * (child untouched, *dropped 0) for a one-move codec */
int mgGaImp_compact(const mgCodec *codec, const mgChromosome *src, double sigma, mgRng *rng,
                    mgChromosome *child, int *dropped);

#endif
