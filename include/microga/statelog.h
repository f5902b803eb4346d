/* State log: the text record of one simulation.
 * The exact line format is documented at the top of src/sim/statelog.c.
 *
 * The writer is what a simulation (in a forked child or in-process) writes;
 * the reader is how the parent gets the result back, and how replay and
 * render read a trajectory. A log without its final record, or with any
 * malformed line, is rejected: a wrong pose is worse than none. */
#ifndef MICROGA_STATELOG_H
#define MICROGA_STATELOG_H

#include <stdio.h>

#include "microga/common.h"

#define MG_STATELOG_VERSION 1

/* the outcome of one simulation, as carried by the log's final record */
typedef struct mgSimResult {
  double final_pos[3];   /* robot model frame origin, world (m) */
  double final_rpy[3];   /* roll pitch yaw (rad) */
  int collided;          /* any robot geometry touched an obstacle */
  double contact_t_s;    /* time of first contact (s), when collided */
  double contact_pos[3]; /* robot position at first contact (m), when collided */
  double sim_seconds;    /* simulated time actually run (s) */
  int stopped_at_contact;/* the run ended early at first contact */
  int tipped;            /* the chassis ended up tipped over (|roll| or |pitch| > 45 deg) */
} mgSimResult;

/* one recorded step */
typedef struct mgLogRecord {
  double t_s;
  double pos[3]; /* m */
  double rpy[3]; /* rad */
  int contact;   /* 1 when the robot touched an obstacle during this step */
} mgLogRecord;

typedef struct mgLogHeader {
  int version;
  char world[4096];  /* world file path */
  char plan[8192];   /* the plan as "turn 10; advance 20; ..." */
  double step_s;     /* physics step (s) */
  int record_period; /* steps between records */
} mgLogHeader;

/* --- writer --- */
typedef struct mgStatelogWriter {
  FILE *fp;
  int records;
  int begun; /* the header has been written (set by mgStatelog_begin) */
} mgStatelogWriter;

/* writes the header lines to fp (which the caller owns). mgSim_run calls it
 * itself when handed a writer that has fp set but has not begun
 * (mgStatelogWriter w = {.fp = fp}), so callers need not build a header */
int mgStatelog_begin(mgStatelogWriter *w, FILE *fp, const mgLogHeader *h, mgError *err);
int mgStatelog_record(mgStatelogWriter *w, const mgLogRecord *r, mgError *err);
/* a contact event (first contact and later ones) */
int mgStatelog_contact(mgStatelogWriter *w, double t_s, const double pos[3], mgError *err);
/* the final record; always the last line; flushes */
int mgStatelog_end(mgStatelogWriter *w, const mgSimResult *res, mgError *err);

/* --- reader --- */
typedef struct mgLog {
  mgLogHeader header;
  int nrecords;
  mgLogRecord *records; /* malloc'd */
  int ncontacts;
  double (*contacts)[4]; /* t x y z of each contact event, malloc'd */
  mgSimResult result;    /* from the final record */
} mgLog;

/* reads a whole log; MG_EXIT_INPUT with "file:line: message" when it is
 * truncated, garbled or has no final record */
int mgStatelog_read(const char *path, mgLog *log, mgError *err);
/* only the final result (what the pool needs); same validation */
int mgStatelog_readResult(const char *path, mgSimResult *res, mgError *err);
void mgLog_free(mgLog *log);

#endif
