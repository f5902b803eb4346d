/* libFuzzer harness: what `microga eval` does with each input line, on
 * arbitrary bytes. The input is split into lines as eval splits it
 * (newline, a CR before it dropped); each line is parsed as a plan and as
 * a chromosome with the source "stdin", as eval does, and every error
 * message is written through mgJson_string as eval writes it. The JSON
 * written must be valid UTF-8 with no raw control character, whatever the
 * line held. (cli_eval.c's buffering is covered by the eval_json_fuzz test
 * on the real binary.) */
#include "fuzz.h"
#include "microga/plan.h"

/* s[0..n) is valid UTF-8 (RFC 3629: no overlongs, surrogates or > U+10FFFF)
 * with no byte below 0x20 */
static int validJsonText(const unsigned char *s, size_t n) {
  for (size_t i = 0; i < n;) {
    unsigned c = s[i];
    size_t len = c < 0x80 ? 1 : c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3
                 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    if (len == 0 || c < 0x20 || i + len > n) return 0;
    for (size_t k = 1; k < len; k++)
      if ((s[i + k] & 0xc0) != 0x80) return 0;
    if (len == 3 && ((c == 0xe0 && s[i + 1] < 0xa0) || (c == 0xed && s[i + 1] >= 0xa0))) return 0;
    if (len == 4 && ((c == 0xf0 && s[i + 1] < 0x90) || (c == 0xf4 && s[i + 1] >= 0x90))) return 0;
    i += len;
  }
  return 1;
}

static void checkEscaped(const char *msg) {
  char *out = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&out, &len);
  FUZZ_CHECK(fp != NULL);
  mgJson_string(fp, msg);
  FUZZ_CHECK(fclose(fp) == 0);
  FUZZ_CHECK(len >= 2 && out[0] == '"' && out[len - 1] == '"');
  FUZZ_CHECK(validJsonText((const unsigned char *)out, len));
  free(out);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = fuzz_text(data, size);
  static mgPlan plan;
  static mgChromosome chrom;
  for (char *line = text; line < text + size;) {
    char *nl = memchr(line, '\n', (size_t)(text + size - line));
    char *end = nl ? nl : text + size;
    *end = '\0';
    if (end > line && end[-1] == '\r') end[-1] = '\0';
    mgError err = {0};
    if (mgPlan_parse(line, "stdin", &plan, &err) != 0) {
      fuzz_checkError(&err, "stdin");
      checkEscaped(err.msg);
    }
    memset(&err, 0, sizeof err);
    if (mgChromosome_parse(line, "stdin", &chrom, &err) != 0) {
      fuzz_checkError(&err, "stdin");
      checkEscaped(err.msg);
    }
    checkEscaped(line); /* raw input bytes, the worst case */
    line = end + 1;
  }
  free(text);
  return 0;
}
