/* Prefix reuse across the pool's worker socket (see src/sim/prefix_wire.h). */
#include "prefix_wire.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#define MG_PREFIX_WIRE_MAX_BYTES (64u << 20) /* a trailer larger than this is broken */

typedef struct Trailer {
  int64_t simulated_steps, reused_steps;
  int32_t nsnaps;
  uint32_t bytes; /* of the snapshot records that follow */
} Trailer;

typedef struct SnapHead {
  int32_t ncmds;
  uint32_t size;
} SnapHead;

void mgPrefixRecorder_save(void *user, int ncmds, const void *snap, size_t size) {
  mgPrefixRecorder *r = user;
  if (ncmds > r->max_ncmds) return;
  size_t need = r->len + sizeof(SnapHead) + size;
  if (need > r->cap) {
    size_t cap = r->cap ? r->cap : 16384;
    while (cap < need) cap *= 2;
    unsigned char *b = realloc(r->buf, cap);
    if (!b) return; /* a snapshot less: only reuse is lost */
    r->buf = b;
    r->cap = cap;
  }
  SnapHead h;
  memset(&h, 0, sizeof h);
  h.ncmds = ncmds;
  h.size = (uint32_t)size;
  memcpy(r->buf + r->len, &h, sizeof h);
  memcpy(r->buf + r->len + sizeof h, snap, size);
  r->len = need;
  r->nsnaps++;
}

void mgPrefixRecorder_free(mgPrefixRecorder *r) {
  free(r->buf);
  memset(r, 0, sizeof *r);
}

int mgWire_sendAll(int fd, const void *buf, size_t size) {
  const char *p = buf;
  while (size > 0) {
    ssize_t put = send(fd, p, size, MSG_NOSIGNAL);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) return -1;
    p += put;
    size -= (size_t)put;
  }
  return 0;
}

int mgWire_readAll(int fd, void *buf, size_t size) {
  char *p = buf;
  while (size > 0) {
    ssize_t got = read(fd, p, size);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return -1;
    p += got;
    size -= (size_t)got;
  }
  return 0;
}

int mgPrefixWire_sendReply(int fd, char reply, const mgSimPrefix *px, const mgPrefixRecorder *r) {
  unsigned char head[1 + sizeof(Trailer)];
  Trailer t;
  memset(&t, 0, sizeof t);
  if (px) {
    t.simulated_steps = px->simulated_steps;
    t.reused_steps = px->reused_steps;
  }
  if (r) {
    t.nsnaps = r->nsnaps;
    t.bytes = (uint32_t)r->len;
  }
  head[0] = (unsigned char)reply;
  memcpy(head + 1, &t, sizeof t);
  if (mgWire_sendAll(fd, head, sizeof head) != 0) return -1;
  return t.bytes ? mgWire_sendAll(fd, r->buf, r->len) : 0;
}

int mgPrefixWire_receive(int fd, mgPrefixCache *cache, const mgPlan *plan, int keep,
                         long *simulated_steps, long *reused_steps) {
  Trailer t;
  if (mgWire_readAll(fd, &t, sizeof t) != 0 || t.nsnaps < 0 || t.bytes > MG_PREFIX_WIRE_MAX_BYTES)
    return -1;
  *simulated_steps += (long)t.simulated_steps;
  *reused_steps += (long)t.reused_steps;
  if (t.bytes == 0) return 0;
  unsigned char *buf = malloc(t.bytes);
  if (!buf) return -1;
  int rc = mgWire_readAll(fd, buf, t.bytes);
  size_t at = 0;
  for (int i = 0; rc == 0 && i < t.nsnaps; i++) {
    SnapHead h;
    if (at + sizeof h > t.bytes) {
      rc = -1;
      break;
    }
    memcpy(&h, buf + at, sizeof h);
    at += sizeof h;
    if (h.size > t.bytes - at) {
      rc = -1;
      break;
    }
    /* in boundary order, so each snapshot's parent prefix is stored first */
    if (cache && keep) mgPrefix_store(cache, plan, h.ncmds, buf + at, h.size);
    at += h.size;
  }
  free(buf);
  return rc;
}
