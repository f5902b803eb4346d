/* FNV-1a 64 (see include/microga/hash.h): per byte, xor then multiply by
 * the FNV prime. */
#include "microga/hash.h"

#define MG_FNV1A64_PRIME 0x100000001b3ull

uint64_t mgFnv1a64(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) {
    h ^= p[i];
    h *= MG_FNV1A64_PRIME;
  }
  return h;
}
