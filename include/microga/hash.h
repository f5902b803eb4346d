/* FNV-1a, 64-bit: the one hash of the project (fitness cache keys, file
 * fingerprints in checkpoints, the checkpoint's own checksum). Not a
 * cryptographic hash: it detects accidents and hand edits, not attacks.
 *
 *   uint64_t h = MG_FNV1A64_OFFSET;
 *   h = mgFnv1a64(h, bytes, n);   (repeat over more bytes) */
#ifndef MICROGA_HASH_H
#define MICROGA_HASH_H

#include <stddef.h>
#include <stdint.h>

#define MG_FNV1A64_OFFSET 0xcbf29ce484222325ull /* the hash of no bytes */

/* h folded over n bytes of data */
uint64_t mgFnv1a64(uint64_t h, const void *data, size_t n);

#endif
