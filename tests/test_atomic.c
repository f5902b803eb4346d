/* mgAtomicFile catches a failing write wherever it shows: a write that
 * fails inside fprintf (sticky ferror), data that only fails when fflush
 * writes it, fwrite in mgFile_writeAtomic; each time the old file stays
 * byte-identical and no temporary file is left. Writes are made to fail
 * with RLIMIT_FSIZE and SIGXFSZ ignored (EFBIG), which works as root. */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "ensure.h"
#include "microga/common.h"

static char g_dir[4096], g_file[4200];

static void limitBytes(rlim_t bytes) {
  struct rlimit rl;
  ENSURE(getrlimit(RLIMIT_FSIZE, &rl) == 0);
  rl.rlim_cur = bytes;
  ENSURE(setrlimit(RLIMIT_FSIZE, &rl) == 0);
}

/* the old contents are still there and the directory holds only that file */
static void intact(void) {
  char *text;
  size_t len;
  mgError err;
  ENSURE(mgFile_read(g_file, 1000, &text, &len, &err) == 0);
  ENSURE(len == 4 && memcmp(text, "old\n", 4) == 0);
  free(text);
  DIR *d = opendir(g_dir);
  ENSURE(d);
  struct dirent *e;
  int n = 0;
  while ((e = readdir(d)) != NULL)
    if (e->d_name[0] != '.') {
      ENSURE(strcmp(e->d_name, "out.txt") == 0);
      n++;
    }
  closedir(d);
  ENSURE(n == 1);
}

int main(void) {
  const char *tmp = getenv("TMPDIR");
  snprintf(g_dir, sizeof g_dir, "%s/test_atomic-XXXXXX", tmp && tmp[0] ? tmp : ".");
  ENSURE(mkdtemp(g_dir) != NULL);
  snprintf(g_file, sizeof g_file, "%s/out.txt", g_dir);
  mgError err = {0};
  ENSURE(mgFile_writeAtomic(g_file, "old\n", 4, &err) == 0);
  signal(SIGXFSZ, SIG_IGN);
  struct rlimit saved;
  ENSURE(getrlimit(RLIMIT_FSIZE, &saved) == 0);
  limitBytes(100);

  /* 200 bytes sit in stdio's buffer: only fflush sees the failure */
  mgAtomicFile af;
  ENSURE(mgAtomicFile_open(&af, g_file, &err) == 0);
  for (int i = 0; i < 20; i++) fputs("123456789\n", af.fp);
  ENSURE(!ferror(af.fp));
  memset(&err, 0, sizeof err);
  ENSURE(mgAtomicFile_commit(&af, &err) != 0);
  ENSURE(err.status == MG_EXIT_RUNTIME && strstr(err.msg, "File too large") && strstr(err.msg, "out.txt"));
  intact();

  /* 100 kB: a write inside fprintf fails already (sticky error) */
  ENSURE(mgAtomicFile_open(&af, g_file, &err) == 0);
  for (int i = 0; i < 10000; i++) fputs("123456789\n", af.fp);
  memset(&err, 0, sizeof err);
  ENSURE(mgAtomicFile_commit(&af, &err) != 0 && err.status == MG_EXIT_RUNTIME);
  ENSURE(strstr(err.msg, "write failed"));
  intact();

  /* the whole-buffer wrapper: fwrite of more than the limit */
  static char big[65536];
  memset(big, 'x', sizeof big);
  memset(&err, 0, sizeof err);
  ENSURE(mgFile_writeAtomic(g_file, big, sizeof big, &err) != 0);
  ENSURE(strstr(err.msg, "File too large"));
  intact();

  /* within the limit everything works, and replaces the file */
  ENSURE(mgFile_writeAtomic(g_file, "new\n", 4, &err) == 0);
  ENSURE(setrlimit(RLIMIT_FSIZE, &saved) == 0);
  char *text;
  size_t len;
  ENSURE(mgFile_read(g_file, 1000, &text, &len, &err) == 0 && len == 4 && memcmp(text, "new\n", 4) == 0);
  free(text);

  /* a directory that does not exist: open fails, nothing is made */
  char missing[4300];
  snprintf(missing, sizeof missing, "%s/no/such/file", g_dir);
  ENSURE(mgAtomicFile_open(&af, missing, &err) != 0 && strstr(err.msg, "cannot write"));
  mgAtomicFile_abort(&af);
  unlink(g_file);
  ENSURE(rmdir(g_dir) == 0);
  printf("atomic: ok\n");
  return 0;
}
