/* Chromosome decoding and the chromosome / plan text formats
 * (layout and formats drawn at the top of include/microga/plan.h). */
#include "microga/plan.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* files we read are tiny; anything larger is not a plan or a chromosome */
#define MG_PLAN_FILE_MAX (1u << 20)
/* sanity bounds on one command, far beyond anything a robot does */
#define MG_TURN_LIMIT_DEG 36000.0
#define MG_ADVANCE_LIMIT_CM 100000.0
/* bounds on a whole plan, so that its simulation ends in seconds: the pool's
 * time limit grows with the plan, so without them 200 commands of 1 km ran
 * for hours. The largest chromosome a codec makes (85 moves of at most 50 cm
 * and 360 degrees: 4,250 cm, 30,600 degrees) stays within them */
#define MG_PLAN_ADVANCE_TOTAL_CM 10000.0 /* 100 m of advances */
#define MG_PLAN_TURN_TOTAL_DEG 36000.0   /* 100 full turns */

mgCodec mgCodec_default(void) {
  mgCodec c = {.moves = 6,
               .turn_bits = 14,
               .advance_bits = 10,
               .turn_min_deg = -360.0,
               .turn_max_deg = 360.0,
               .advance_min_cm = 0.0,
               .advance_max_cm = 50.0};
  return c;
}

int mgCodec_bits(const mgCodec *codec) {
  return codec->moves * (codec->turn_bits + codec->advance_bits);
}

int mgCodec_maxMoves(const mgCodec *codec) {
  int per = codec->turn_bits + codec->advance_bits;
  int by_bits = per > 0 ? MG_CHROM_MAX / per : 0;
  return by_bits < MG_PLAN_MAX / 2 ? by_bits : MG_PLAN_MAX / 2;
}

int mgCodec_movesForBits(const mgCodec *codec, int nbits) {
  int per = codec->turn_bits + codec->advance_bits;
  if (per <= 0 || nbits <= 0 || nbits % per != 0) return 0;
  return nbits / per <= mgCodec_maxMoves(codec) ? nbits / per : 0;
}

int mgCodec_fitChromosome(mgCodec *codec, int moves, const mgChromosome *c, const char *src,
                          mgError *err) {
  codec->moves = moves > 0 ? moves : mgCodec_movesForBits(codec, c->nbits);
  if (codec->moves == 0)
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:1: the chromosome has %d bits, not a whole number of %d-bit moves "
                       "(at most %d)",
                       src, c->nbits, codec->turn_bits + codec->advance_bits,
                       mgCodec_maxMoves(codec));
  if (c->nbits != mgCodec_bits(codec))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:1: the chromosome has %d bits; %d moves of %d + %d bits need %d", src,
                       c->nbits, codec->moves, codec->turn_bits, codec->advance_bits,
                       mgCodec_bits(codec));
  return 0;
}

int mgCodec_validate(const mgCodec *codec, mgError *err) {
  if (codec->moves < 1 || 2 * codec->moves > MG_PLAN_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "moves must be between 1 and %d", MG_PLAN_MAX / 2);
  if (codec->turn_bits < 1 || codec->turn_bits > 30 || codec->advance_bits < 1 ||
      codec->advance_bits > 30)
    return mgError_set(err, MG_EXIT_USAGE, "gene widths must be between 1 and 30 bits");
  if (mgCodec_bits(codec) > MG_CHROM_MAX)
    return mgError_set(err, MG_EXIT_USAGE, "a chromosome of %d bits exceeds %d",
                       mgCodec_bits(codec), MG_CHROM_MAX);
  if (!(codec->turn_max_deg > codec->turn_min_deg) ||
      !(codec->advance_max_cm > codec->advance_min_cm) || codec->advance_min_cm < 0)
    return mgError_set(err, MG_EXIT_USAGE, "gene ranges must be increasing, advances >= 0");
  return 0;
}

uint32_t mgChromosome_gene(const mgChromosome *c, int first, int nbits) {
  uint32_t v = 0;
  for (int i = 0; i < nbits; i++) v |= (uint32_t)(c->bit[first + i] & 1u) << i;
  return v;
}

void mgChromosome_setGene(mgChromosome *c, int first, int nbits, uint32_t v) {
  for (int i = 0; i < nbits; i++) c->bit[first + i] = (uint8_t)((v >> i) & 1u);
}

int mgCodec_geneSpan(const mgCodec *codec, int g, int *first, int *nbits) {
  int block = codec->turn_bits + codec->advance_bits, turn = (g % 2) == 0;
  *first = (g / 2) * block + (turn ? 0 : codec->turn_bits);
  *nbits = turn ? codec->turn_bits : codec->advance_bits;
  return turn;
}

uint32_t mgCodec_gene(const mgCodec *codec, const mgChromosome *c, int g) {
  int first, nbits;
  mgCodec_geneSpan(codec, g, &first, &nbits);
  return mgChromosome_gene(c, first, nbits);
}

void mgCodec_setGene(const mgCodec *codec, mgChromosome *c, int g, uint32_t v) {
  int first, nbits;
  mgCodec_geneSpan(codec, g, &first, &nbits);
  mgChromosome_setGene(c, first, nbits, v);
}

/* gene g's range and its highest code, as a double */
static void geneRange(const mgCodec *codec, int g, double *lo, double *hi, double *levels) {
  int turn = (g % 2) == 0, nbits = turn ? codec->turn_bits : codec->advance_bits;
  *lo = turn ? codec->turn_min_deg : codec->advance_min_cm;
  *hi = turn ? codec->turn_max_deg : codec->advance_max_cm;
  *levels = (double)((1u << nbits) - 1u);
}

double mgCodec_level(const mgCodec *codec, int g, uint32_t v) {
  double lo, hi, levels;
  geneRange(codec, g, &lo, &hi, &levels);
  return lo + (double)v * (hi - lo) / levels;
}

double mgCodec_command(const mgCodec *codec, int g, uint32_t v) {
  double value = mgCodec_level(codec, g, v);
  /* the same heading the short way round: a third of the spread of 275 deg
   * for -85; + 0.0 makes -360 deg's -0 a plain 0 */
  if ((g % 2) == 0 && codec->short_turns) value = remainder(value, 360.0) + 0.0;
  return value;
}

uint32_t mgCodec_nearest(const mgCodec *codec, int g, double value) {
  double lo, hi, levels;
  geneRange(codec, g, &lo, &hi, &levels);
  double c = (value - lo) / (hi - lo) * levels;
  if (c < 0) c = 0;
  if (c > levels) c = levels;
  return (uint32_t)lround(c);
}

uint32_t mgCodec_zeroTurn(const mgCodec *codec) {
  if (codec->short_turns && remainder(codec->turn_min_deg, 360.0) == 0.0) return 0;
  return mgCodec_nearest(codec, 0, 0.0);
}

void mgCodec_decode(const mgCodec *codec, const mgChromosome *c, mgPlan *plan) {
  plan->n = 0;
  for (int g = 0; g < 2 * codec->moves; g++)
    plan->cmd[plan->n++] = (mgCommand){(g % 2) == 0 ? MG_CMD_TURN : MG_CMD_ADVANCE,
                                       mgCodec_command(codec, g, mgCodec_gene(codec, c, g))};
}

#define MG_CHROM_HEADER "# microga chromosome:"

/* the header comment at p (its text after MG_CHROM_HEADER, up to the line's end) */
static int parseHeader(const char *p, const char *src, int line, mgChromosomeHeader *h,
                       mgError *err) {
  int moves = 0, used = 0;
  char turns[8] = "";
  const char *e = strchr(p, '\n');
  size_t len = e ? (size_t)(e - p) : strlen(p);
  char buf[128];
  if (len >= sizeof buf) len = sizeof buf - 1;
  memcpy(buf, p, len);
  buf[len] = '\0';
  if (sscanf(buf, " moves %d, turns %7[a-z] %n", &moves, turns, &used) != 2 || buf[used] != '\0' ||
      moves < 1 || moves > MG_PLAN_MAX / 2 ||
      (strcmp(turns, "short") != 0 && strcmp(turns, "long") != 0))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: a chromosome header reads \"" MG_CHROM_HEADER
                       " moves N, turns short|long\"",
                       src, line);
  h->known = 1;
  h->moves = moves;
  h->short_turns = strcmp(turns, "short") == 0;
  return 0;
}

int mgChromosome_parseHeader(const char *text, const char *src, mgChromosome *c,
                             mgChromosomeHeader *h, mgError *err) {
  int line = 1, line_start = 1;
  c->nbits = 0;
  if (h) memset(h, 0, sizeof *h);
  if (strncmp(text, MG_UTF8_BOM, 3) == 0) text += 3;
  for (const char *p = text; *p; p++) {
    if (*p == '#' && line_start) { /* a comment line; the header says how to decode */
      if (h && strncmp(p, MG_CHROM_HEADER, strlen(MG_CHROM_HEADER)) == 0 &&
          parseHeader(p + strlen(MG_CHROM_HEADER), src, line, h, err) != 0)
        return -1;
      while (p[1] && p[1] != '\n') p++;
    } else if (*p == '0' || *p == '1') {
      if (c->nbits >= MG_CHROM_MAX)
        return mgError_set(err, MG_EXIT_INPUT, "%s:%d: more than %d bits", src, line,
                           MG_CHROM_MAX);
      c->bit[c->nbits++] = (uint8_t)(*p - '0');
      line_start = 0;
    } else if (*p == '\n') {
      line++;
      line_start = 1;
    } else if (*p != ',' && !isspace((unsigned char)*p)) {
      return mgError_set(err, MG_EXIT_INPUT,
                         "%s:%d: unexpected character '%c' in a chromosome (only 0, 1, "
                         "commas and spaces)",
                         src, line, isprint((unsigned char)*p) ? *p : '?');
    } else if (*p == ',') {
      line_start = 0;
    }
  }
  if (c->nbits == 0) return mgError_set(err, MG_EXIT_INPUT, "%s:1: no chromosome bits", src);
  return 0;
}

int mgChromosome_parse(const char *text, const char *src, mgChromosome *c, mgError *err) {
  return mgChromosome_parseHeader(text, src, c, NULL, err);
}

int mgChromosome_readHeader(const char *path, mgChromosome *c, mgChromosomeHeader *h,
                            mgError *err) {
  char *text;
  if (mgFile_read(path, MG_PLAN_FILE_MAX, &text, NULL, err) != 0) return -1;
  int rc = mgChromosome_parseHeader(text, path, c, h, err);
  free(text);
  return rc;
}

int mgChromosome_read(const char *path, mgChromosome *c, mgError *err) {
  return mgChromosome_readHeader(path, c, NULL, err);
}

int mgCodec_applyHeader(mgCodec *codec, const mgChromosomeHeader *h, int moves, int short_turns,
                        const char *src, mgError *err) {
  if (moves > 0 && moves != h->moves)
    return mgError_set(err, MG_EXIT_USAGE, "--moves %d contradicts %s's header (moves %d)", moves,
                       src, h->moves);
  if (short_turns && !h->short_turns)
    return mgError_set(err, MG_EXIT_USAGE, "--short-turns contradicts %s's header (turns long)",
                       src);
  codec->moves = h->moves;
  codec->short_turns = h->short_turns;
  return 0;
}

int mgCodec_forChromosome(mgCodec *codec, const mgChromosomeHeader *h, int moves, int short_turns,
                          const mgChromosome *c, const char *src, mgError *err) {
  if (h && h->known) {
    if (mgCodec_applyHeader(codec, h, moves, short_turns, src, err) != 0) return -1;
    moves = h->moves;
    short_turns = h->short_turns;
  }
  codec->short_turns = short_turns;
  return mgCodec_fitChromosome(codec, moves, c, src, err);
}

void mgChromosome_format(const mgChromosome *c, char *buf) {
  for (int i = 0; i < c->nbits; i++) buf[i] = (char)('0' + c->bit[i]);
  buf[c->nbits] = '\0';
}

void mgChromosome_write(const mgChromosome *c, FILE *fp) {
  for (int i = 0; i < c->nbits; i++) fputc('0' + c->bit[i], fp);
  fputc('\n', fp);
}

void mgChromosome_writeCodec(const mgChromosome *c, const mgCodec *codec, FILE *fp) {
  fprintf(fp, MG_CHROM_HEADER " moves %d, turns %s\n", codec->moves,
          codec->short_turns ? "short" : "long");
  mgChromosome_write(c, fp);
}

/* parses one command "turn 10" / "advance 5.5" held in [s, e) */
static int parseCommand(const char *s, const char *e, const char *src, int line, mgCommand *cmd,
                        mgError *err) {
  const char *start = s;
  char word[16];
  size_t wl = 0;
  while (s < e && isalpha((unsigned char)*s)) {
    if (wl + 1 < sizeof word) word[wl++] = (char)tolower((unsigned char)*s);
    s++;
  }
  word[wl] = '\0';
  if (strcmp(word, "turn") == 0) {
    cmd->type = MG_CMD_TURN;
  } else if (strcmp(word, "advance") == 0) {
    cmd->type = MG_CMD_ADVANCE;
  } else {
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: unknown command '%.*s' (expected 'turn <deg>' or "
                       "'advance <cm>')",
                       src, line, e - start > 40 ? 40 : (int)(e - start), start);
  }
  char num[64];
  while (s < e && isspace((unsigned char)*s)) s++;
  size_t nl = (size_t)(e - s);
  while (nl > 0 && isspace((unsigned char)s[nl - 1])) nl--;
  if (nl == 0 || nl >= sizeof num)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: '%s' needs one number", src, line, word);
  memcpy(num, s, nl);
  num[nl] = '\0';
  char *end;
  double v = strtod(num, &end);
  /* an underflow (ERANGE with a subnormal or zero result) is a value;
   * only an overflow to infinity is not */
  if (*end != '\0' || !isfinite(v))
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: '%s' is not a finite number", src, line,
                       num);
  if (cmd->type == MG_CMD_TURN && fabs(v) > MG_TURN_LIMIT_DEG)
    return mgError_set(err, MG_EXIT_INPUT, "%s:%d: turn of %g degrees is out of range (|turn| <= %g)",
                       src, line, v, MG_TURN_LIMIT_DEG);
  if (cmd->type == MG_CMD_ADVANCE && (v < 0 || v > MG_ADVANCE_LIMIT_CM))
    return mgError_set(err, MG_EXIT_INPUT,
                       "%s:%d: advance of %g cm is out of range (0 to %g; the robot does not "
                       "reverse)",
                       src, line, v, MG_ADVANCE_LIMIT_CM);
  cmd->value = v;
  return 0;
}

int mgPlan_parse(const char *text, const char *src, mgPlan *plan, mgError *err) {
  int line = 1;
  double advance_cm = 0, turn_deg = 0; /* totals so far */
  plan->n = 0;
  const char *p = text;
  if (strncmp(p, MG_UTF8_BOM, 3) == 0) p += 3;
  while (*p) {
    /* one segment: up to newline, ';' or '#' */
    const char *s = p;
    while (*p && *p != '\n' && *p != ';' && *p != '#') p++;
    const char *e = p;
    while (s < e && isspace((unsigned char)*s)) s++;
    if (s < e) {
      if (plan->n >= MG_PLAN_MAX)
        return mgError_set(err, MG_EXIT_INPUT, "%s:%d: more than %d commands", src, line,
                           MG_PLAN_MAX);
      const mgCommand *cmd = &plan->cmd[plan->n];
      if (parseCommand(s, e, src, line, &plan->cmd[plan->n], err) != 0) return -1;
      if (cmd->type == MG_CMD_ADVANCE && (advance_cm += cmd->value) > MG_PLAN_ADVANCE_TOTAL_CM)
        return mgError_set(err, MG_EXIT_INPUT,
                           "%s:%d: the plan advances %.6g cm in all, more than the limit of %g cm",
                           src, line, advance_cm, MG_PLAN_ADVANCE_TOTAL_CM);
      if (cmd->type == MG_CMD_TURN && (turn_deg += fabs(cmd->value)) > MG_PLAN_TURN_TOTAL_DEG)
        return mgError_set(err, MG_EXIT_INPUT,
                           "%s:%d: the plan turns %.6g degrees in all, more than the limit of %g "
                           "degrees",
                           src, line, turn_deg, MG_PLAN_TURN_TOTAL_DEG);
      plan->n++;
    }
    if (*p == '#')
      while (*p && *p != '\n') p++;
    if (*p == '\n') line++;
    if (*p) p++;
  }
  if (plan->n == 0) return mgError_set(err, MG_EXIT_INPUT, "%s:1: the plan has no commands", src);
  return 0;
}

int mgPlan_read(const char *path, mgPlan *plan, mgError *err) {
  char *text;
  size_t len;
  if (mgFile_read(path, MG_PLAN_FILE_MAX, &text, &len, err) != 0) return -1;
  if (strlen(text) != len) {
    free(text);
    return mgError_set(err, MG_EXIT_INPUT, "%s:1: not a text file", path);
  }
  int rc = mgPlan_parse(text, path, plan, err);
  free(text);
  return rc;
}

void mgPlan_write(const mgPlan *plan, FILE *fp) {
  for (int i = 0; i < plan->n; i++)
    fprintf(fp, "%s %.17g\n", plan->cmd[i].type == MG_CMD_TURN ? "turn" : "advance",
            plan->cmd[i].value);
}

double mgPlan_advanceCm(const mgPlan *plan) {
  double sum = 0;
  for (int i = 0; i < plan->n; i++)
    if (plan->cmd[i].type == MG_CMD_ADVANCE) sum += plan->cmd[i].value;
  return sum;
}

double mgPlan_turnDeg(const mgPlan *plan) {
  double sum = 0;
  for (int i = 0; i < plan->n; i++)
    if (plan->cmd[i].type == MG_CMD_TURN) sum += fabs(plan->cmd[i].value);
  return sum;
}
