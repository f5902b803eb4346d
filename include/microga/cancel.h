/* Stop signals noticed by long phases that run with them blocked.
 *
 * The optimiser, batch and eval keep SIGINT, SIGTERM and SIGHUP blocked so
 * that a signal never lands in the middle of a file write or a fork. Phases
 * that can take long before the pool's first batch (loading a world, building
 * the distance field) poll here every few milliseconds of work and give up
 * with exit status 128 + signal, as a shell reports a death by that signal.
 *
 *   if (mgCancel_check(err) != 0) return -1;   (inside a long loop)
 *
 * sigpending() reads the process's own pending set, so nothing here is
 * global state of ours, and a pending signal stays pending for the caller. */
#ifndef MICROGA_CANCEL_H
#define MICROGA_CANCEL_H

#include "microga/common.h"

/* the lowest-numbered pending stop signal (SIGHUP, SIGINT, SIGTERM), or 0 */
int mgCancel_pending(void);
/* 0 when no stop signal is pending; else -1 with err->status 128 + signal
 * and the message "interrupted by SIGINT" (or SIGTERM, SIGHUP) */
int mgCancel_check(mgError *err);

#endif
