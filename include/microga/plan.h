/* Plans (turn / advance command sequences) and the chromosomes that encode them.
 *
 * Chromosome layout, for the default codec:
 *
 *   bit 0                                                         bit 143
 *   | turn 14 | adv 10 | turn 14 | adv 10 | ... 6 moves ... | turn 14 | adv 10 |
 *
 * A gene's first bit is its least significant. Decoding is linear:
 *   turn_deg   = turn_min + v * (turn_max - turn_min) / (2^turn_bits - 1)
 *   advance_cm = adv_min  + v * (adv_max  - adv_min)  / (2^adv_bits  - 1)
 *
 * Chromosome file: the bits as '0'/'1' characters; commas and white space
 * are ignored, so the paper's "0, 1, 1, ..." form reads too. A line whose
 * first non-blank character is '#' is a comment; a run writes one header
 * comment that says how to decode the bits,
 *   # microga chromosome: moves 6, turns short
 * ("turns long": every turn as coded, -360..360 deg; "short": the same
 * heading the short way round), so every reader decodes them as written.
 * Plan file: one command a line, "turn <degrees>" or "advance <centimetres>";
 * '#' starts a comment; blank lines are ignored. Positive turn = +yaw (CCW).
 * Limits the reader enforces, each refused at the line that breaks it:
 * MG_PLAN_MAX commands, |turn| <= 36,000 degrees and 0 <= advance <=
 * 100,000 cm a command, and in all at most 10,000 cm of advances and
 * 36,000 degrees of turning (so any plan simulates in seconds). */
#ifndef MICROGA_PLAN_H
#define MICROGA_PLAN_H

#include <stdint.h>
#include <stdio.h>

#include "microga/common.h"

#define MG_PLAN_MAX 512   /* commands in one plan */
#define MG_CHROM_MAX 2048 /* bits in one chromosome */

typedef enum mgCommandType { MG_CMD_TURN, MG_CMD_ADVANCE } mgCommandType;

typedef struct mgCommand {
  mgCommandType type;
  double value; /* turn: degrees (+ = CCW); advance: centimetres (>= 0) */
} mgCommand;

typedef struct mgPlan {
  int n;
  mgCommand cmd[MG_PLAN_MAX];
} mgPlan;

typedef struct mgChromosome {
  int nbits;
  uint8_t bit[MG_CHROM_MAX]; /* 0 or 1 */
} mgChromosome;

typedef struct mgCodec {
  int moves;            /* turn/advance pairs */
  int turn_bits;        /* bits of a turn gene */
  int advance_bits;     /* bits of an advance gene */
  double turn_min_deg, turn_max_deg;
  double advance_min_cm, advance_max_cm;
  int short_turns;      /* 1: a turn decodes to the same heading change within -180..180 deg */
} mgCodec;

/* the paper's codec: 6 moves, 14 + 10 bits, -360..360 deg, 0..50 cm */
mgCodec mgCodec_default(void);
/* bits per chromosome (moves * (turn_bits + advance_bits)) */
int mgCodec_bits(const mgCodec *codec);
/* the most moves a chromosome of codec's gene widths holds: within
 * MG_CHROM_MAX bits and MG_PLAN_MAX commands (85 for the default widths) */
int mgCodec_maxMoves(const mgCodec *codec);
/* the moves of a chromosome of nbits bits in codec's gene widths, or 0 when
 * nbits is not a whole number of moves within mgCodec_maxMoves */
int mgCodec_movesForBits(const mgCodec *codec, int nbits);
/* sets codec->moves for the chromosome c read from src: moves when > 0,
 * else as many as its bits hold; MG_EXIT_INPUT ("src:1: ...") when its
 * length does not fit */
int mgCodec_fitChromosome(mgCodec *codec, int moves, const mgChromosome *c, const char *src,
                          mgError *err);
/* checks bit widths (1..30), ranges and total size; MG_EXIT_USAGE on error */
int mgCodec_validate(const mgCodec *codec, mgError *err);
/* decodes into alternating turn / advance commands; chromosome must have
 * mgCodec_bits(codec) bits */
void mgCodec_decode(const mgCodec *codec, const mgChromosome *c, mgPlan *plan);

/* One gene at a time, for the operators and encoders that work on genes:
 * gene g is move g / 2's turn (g even) or advance (g odd). A gene's code v
 * is its unsigned value, 0 .. 2^nbits - 1. */

/* gene g's first bit and width; returns 1 for a turn gene, 0 for an advance */
int mgCodec_geneSpan(const mgCodec *codec, int g, int *first, int *nbits);
/* gene g's code in c */
uint32_t mgCodec_gene(const mgCodec *codec, const mgChromosome *c, int g);
/* writes code v (its low nbits bits) into gene g of c */
void mgCodec_setGene(const mgCodec *codec, mgChromosome *c, int g, uint32_t v);
/* code v's level in gene g's unit (deg or cm), linear in v over the range;
 * mgCodec_decode gives this, a turn then wrapped with short_turns */
double mgCodec_level(const mgCodec *codec, int g, uint32_t v);
/* what mgCodec_decode makes of code v in gene g: the level, a turn wrapped
 * to -180..180 deg with short_turns */
double mgCodec_command(const mgCodec *codec, int g, uint32_t v);
/* the code whose level is nearest value (deg or cm), clamped to the range */
uint32_t mgCodec_nearest(const mgCodec *codec, int g, double value);
/* the turn code that turns least: with short_turns and a range from a
 * whole turn, the lowest code, which decodes to exactly 0 (and so gets no
 * spread: mgSpread_perturb keeps a zero command zero); else the nearest to 0 */
uint32_t mgCodec_zeroTurn(const mgCodec *codec);

/* the unsigned value of nbits bits starting at bit first (first = LSB) */
uint32_t mgChromosome_gene(const mgChromosome *c, int first, int nbits);
/* writes the low nbits bits of v from bit first on (first = LSB) */
void mgChromosome_setGene(mgChromosome *c, int first, int nbits, uint32_t v);

/* what a chromosome file's header comment says of its codec */
typedef struct mgChromosomeHeader {
  int known;        /* 0: no header (raw bits: the readers' flags decide) */
  int moves;
  int short_turns;
} mgChromosomeHeader;

/* parses the text forms above; src names the input in messages ("file:line:").
 * The header, when h is not NULL, goes into h (a malformed one is an error) */
int mgChromosome_parse(const char *text, const char *src, mgChromosome *c, mgError *err);
int mgChromosome_parseHeader(const char *text, const char *src, mgChromosome *c,
                             mgChromosomeHeader *h, mgError *err);
int mgChromosome_read(const char *path, mgChromosome *c, mgError *err);
int mgChromosome_readHeader(const char *path, mgChromosome *c, mgChromosomeHeader *h,
                            mgError *err);
/* writes the bits as one line of '0'/'1' and a newline */
void mgChromosome_write(const mgChromosome *c, FILE *fp);
/* writes the header line of codec's moves and turn mapping, then the bits */
void mgChromosome_writeCodec(const mgChromosome *c, const mgCodec *codec, FILE *fp);
/* codec (gene widths and ranges set) for chromosome c from src: the
 * header's moves and turn mapping when h->known, else --moves (moves > 0)
 * or as many moves as the bits hold, and --short-turns. A flag that
 * contradicts the header is MG_EXIT_USAGE; a length that does not fit,
 * MG_EXIT_INPUT (see mgCodec_fitChromosome) */
int mgCodec_forChromosome(mgCodec *codec, const mgChromosomeHeader *h, int moves, int short_turns,
                          const mgChromosome *c, const char *src, mgError *err);
/* the header h's moves and turn mapping into codec, when the flags (moves
 * > 0: --moves, short_turns: --short-turns) agree with it; else MG_EXIT_USAGE */
int mgCodec_applyHeader(mgCodec *codec, const mgChromosomeHeader *h, int moves, int short_turns,
                        const char *src, mgError *err);
/* the bits as a NUL-terminated string; buf needs nbits + 1 bytes */
void mgChromosome_format(const mgChromosome *c, char *buf);

/* parses plan text; commands are separated by newlines or ';' */
int mgPlan_parse(const char *text, const char *src, mgPlan *plan, mgError *err);
int mgPlan_read(const char *path, mgPlan *plan, mgError *err);
/* writes the plan file form, one command a line, %.17g so it reads back exactly */
void mgPlan_write(const mgPlan *plan, FILE *fp);
/* total planned distance (cm) and absolute turning (deg) */
double mgPlan_advanceCm(const mgPlan *plan);
double mgPlan_turnDeg(const mgPlan *plan);

#endif
