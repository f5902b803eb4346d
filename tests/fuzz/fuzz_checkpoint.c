/* libFuzzer harness: the checkpoint reader (mgCheckpoint_read, src/
 * checkpoint.c), through its public API and read-only. The input goes into
 * an anonymous in-memory file (memfd_create) read back through
 * /proc/self/fd/N. A refused checkpoint says where ("path:..."); an
 * accepted one has a definition within the limits a run can have, and a
 * path for each file it records. */
#define _GNU_SOURCE
#include <sys/mman.h>
#include <unistd.h>

#include "fuzz.h"
#include "microga/checkpoint.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  int fd = memfd_create("fuzz-checkpoint", MFD_CLOEXEC);
  FUZZ_CHECK(fd >= 0);
  for (size_t done = 0; done < size;) {
    ssize_t n = write(fd, data + done, size - done);
    FUZZ_CHECK(n > 0);
    done += (size_t)n;
  }
  char path[64];
  snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
  mgCheckpoint *ck = NULL;
  mgError err = {0};
  int rc = mgCheckpoint_read(path, &ck, &err);
  close(fd);
  if (rc != 0) {
    FUZZ_CHECK(ck == NULL);
    fuzz_checkError(&err, path);
    return 0;
  }
  FUZZ_CHECK(ck != NULL && mgCheckpoint_def(ck) != NULL);
  /* the files the world's load read: each a path with its hash */
  const mgCheckpointDef *d = mgCheckpoint_def(ck);
  FUZZ_CHECK(d->nfiles >= 0 && (d->nfiles == 0 || d->files != NULL));
  for (int k = 0; k < d->nfiles; k++) FUZZ_CHECK(d->files[k].path && d->files[k].path[0]);
  mgCheckpoint_free(ck);
  return 0;
}
