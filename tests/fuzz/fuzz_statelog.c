/* libFuzzer harness: the state log reader (src/sim/statelog.c). The reader
 * takes a path, so the input goes into an anonymous in-memory file
 * (memfd_create) read back through /proc/self/fd/N: nothing touches the
 * file system. Both entry points must agree: mgStatelog_read and
 * mgStatelog_readResult accept the same logs and return the same final
 * result; an accepted log has non-decreasing times and finite numbers. */
#define _GNU_SOURCE
#include <math.h>
#include <sys/mman.h>
#include <unistd.h>

#include "fuzz.h"
#include "microga/statelog.h"

static void checkFinite(const double *v, int n) {
  for (int i = 0; i < n; i++) FUZZ_CHECK(isfinite(v[i]));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  int fd = memfd_create("fuzz-statelog", MFD_CLOEXEC);
  FUZZ_CHECK(fd >= 0);
  for (size_t done = 0; done < size;) {
    ssize_t n = write(fd, data + done, size - done);
    FUZZ_CHECK(n > 0);
    done += (size_t)n;
  }
  char path[64];
  snprintf(path, sizeof path, "/proc/self/fd/%d", fd);

  mgLog log;
  mgSimResult res;
  mgError err = {0}, err2 = {0};
  int rc = mgStatelog_read(path, &log, &err);
  int rc2 = mgStatelog_readResult(path, &res, &err2);
  close(fd);
  FUZZ_CHECK(rc == rc2);
  if (rc != 0) {
    fuzz_checkError(&err, path);
    FUZZ_CHECK(strcmp(err.msg, err2.msg) == 0);
    FUZZ_CHECK(log.records == NULL && log.contacts == NULL);
    return 0;
  }
  FUZZ_CHECK(memcmp(&res, &log.result, sizeof res) == 0);
  FUZZ_CHECK(log.header.version == MG_STATELOG_VERSION);
  FUZZ_CHECK(log.nrecords >= 0 && log.ncontacts >= 0);
  double last = -INFINITY;
  for (int i = 0; i < log.nrecords; i++) {
    const mgLogRecord *r = &log.records[i];
    FUZZ_CHECK(isfinite(r->t_s) && r->t_s >= last);
    checkFinite(r->pos, 3);
    checkFinite(r->rpy, 3);
    FUZZ_CHECK(r->contact == 0 || r->contact == 1);
    last = r->t_s;
  }
  for (int i = 0; i < log.ncontacts; i++) checkFinite(log.contacts[i], 4);
  const mgSimResult *f = &log.result;
  FUZZ_CHECK(f->sim_seconds >= 0 && isfinite(f->sim_seconds));
  checkFinite(f->final_pos, 3);
  checkFinite(f->final_rpy, 3);
  FUZZ_CHECK(f->collided == 0 || f->collided == 1);
  FUZZ_CHECK(f->stopped_at_contact == 0 || f->stopped_at_contact == 1);
  FUZZ_CHECK(f->tipped == 0 || f->tipped == 1);
  FUZZ_CHECK(log.nrecords == 0 || f->sim_seconds >= log.records[log.nrecords - 1].t_s);
  mgLog_free(&log);
  return 0;
}
