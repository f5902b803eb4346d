/* Prefix reuse across the pool's worker socket. Internal to pool.
 *
 * The parent looks a plan up in its prefix cache and sends the snapshot it
 * starts from after the request's commands. The worker runs mgSim_runPrefix,
 * collects the snapshots of the boundaries it simulated, and sends them back
 * right behind its one-byte reply:
 *
 *   reply byte, Trailer {simulated_steps, reused_steps, nsnaps, bytes},
 *   nsnaps x {ncmds, size, snapshot bytes}
 *
 * The parent stores them in its cache (the workers never change theirs). */
#ifndef MICROGA_PREFIX_WIRE_H
#define MICROGA_PREFIX_WIRE_H

#include <stddef.h>

#include "microga/prefix.h"
#include "microga/sim.h"
#include "snapshot.h"

/* the whole of buf over a socket, without SIGPIPE (a dead peer is an
 * error, not a signal), and exactly size bytes back; 0 or -1, EINTR retried */
int mgWire_sendAll(int fd, const void *buf, size_t size);
int mgWire_readAll(int fd, void *buf, size_t size);

/* the largest snapshot a request carries */
#define MG_SNAPSHOT_WIRE_MAX MG_SNAPSHOT_MAX_BYTES

/* the worker's collection of one simulation's snapshots */
typedef struct mgPrefixRecorder {
  int max_ncmds;        /* boundaries up to this many commands are kept */
  int nsnaps;
  size_t len, cap;      /* bytes of buf */
  unsigned char *buf;
} mgPrefixRecorder;

/* an mgSimSnapshotFn: appends to the recorder (a mgPrefixRecorder *) */
void mgPrefixRecorder_save(void *user, int ncmds, const void *snap, size_t size);
void mgPrefixRecorder_free(mgPrefixRecorder *r);

/* worker: the reply byte and the trailer (px and r may be NULL: nothing
 * simulated); 0, or -1 when the socket is gone */
int mgPrefixWire_sendReply(int fd, char reply, const mgSimPrefix *px, const mgPrefixRecorder *r);

/* parent, after reading the reply byte: reads the trailer, adds the step
 * counts and, when cache is not NULL and keep is set, stores the snapshots
 * under plan's prefixes; 0, or -1 when the trailer is missing or broken */
int mgPrefixWire_receive(int fd, mgPrefixCache *cache, const mgPlan *plan, int keep,
                         long *simulated_steps, long *reused_steps);

#endif
