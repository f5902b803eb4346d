/* Stop signals: SIGINT, SIGTERM and SIGHUP, the signals that end a run.
 *
 * The optimiser, batch, eval and the pool keep them blocked so that a
 * signal never lands in the middle of a file write or a fork; each phase
 * then notices a pending one and ends cleanly:
 *
 *   sigset_t old;
 *   mgStop_block(&old);                         (for the whole command)
 *   ... if (mgStop_check(err) != 0) return -1;  (inside a long loop)
 *   mgStop_restore(&old);                       (a pending stop stays pending)
 *
 * Phases that can take long before the pool's first batch (loading a
 * world, building the distance field) poll every few milliseconds of work.
 * A stop ends a command with exit status 128 + signal, as a shell reports
 * a death by that signal, and is reported one way: "interrupted by SIGINT"
 * (SIGTERM, SIGHUP), mgStop_fail's message.
 *
 * sigpending() reads the process's own pending set, so nothing here is
 * global state of ours, and a pending signal stays pending for the caller
 * until mgStop_take takes it. */
#ifndef MICROGA_STOP_H
#define MICROGA_STOP_H

#include <signal.h>

#include "microga/common.h"

/* set = exactly the stop signals (a caller may add its own, e.g. SIGCHLD) */
void mgStop_signals(sigset_t *set);
/* blocks the stop signals; the previous mask into *old when not NULL */
void mgStop_block(sigset_t *old);
/* unblocks them: a stop then ends the process at once (a second ^C while
 * an interrupted run writes its files, each renamed into place whole) */
void mgStop_unblock(void);
/* sets the mask back to *old: a stop still pending stays so for the caller
 * (or is delivered, when *old does not block it) */
void mgStop_restore(const sigset_t *old);

/* the lowest-numbered pending stop signal (SIGHUP, SIGINT, SIGTERM), or 0 */
int mgStop_pending(void);
/* takes (consumes) the lowest pending stop signal and returns it, or 0 */
int mgStop_take(void);
/* takes every pending stop signal: before mgStop_restore once a stop has
 * decided the exit status, so restoring the mask cannot then kill the process */
void mgStop_takeAll(void);
/* "SIGINT", "SIGTERM", "SIGHUP" (and "SIGPIPE", which also stops eval);
 * "a signal" for any other */
const char *mgStop_name(int sig);
/* -1 with err->status 128 + sig and the message "interrupted by SIGINT" */
int mgStop_fail(mgError *err, int sig);
/* 0 when no stop signal is pending; else mgStop_fail (the signal stays pending) */
int mgStop_check(mgError *err);

#endif
