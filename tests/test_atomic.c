/* mgAtomicFile catches a failing write wherever it shows: a write that
 * fails inside fprintf (sticky ferror), data that only fails when fflush
 * writes it, fwrite in mgFile_writeAtomic; each time the old file stays
 * byte-identical and no temporary file is left. Writes are made to fail
 * with RLIMIT_FSIZE and SIGXFSZ ignored (EFBIG), which works as root.
 * Planted symlinks (at the temporary name an older build predicted,
 * "<name>.tmp.<pid>", and at the target itself) are never followed: the
 * file they point to stays as it was and the target becomes a regular
 * file with the mode fopen would give it. */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ensure.h"
#include "microga/common.h"

static char g_dir[4096], g_file[4200];

/* the whole contents of path are text */
static int holds(const char *path, const char *text) {
  char *got;
  size_t len;
  mgError err;
  if (mgFile_read(path, 1000, &got, &len, &err) != 0) return 0;
  int same = len == strlen(text) && memcmp(got, text, len) == 0;
  free(got);
  return same;
}

/* symlinks at the predicted temporary name and at the target, both to a
 * file outside the directory: neither is written through */
static void plantedSymlinks(const char *victim) {
  char predicted[4300];
  mgError err = {0};
  ENSURE(mgFile_writeAtomic(victim, "victim\n", 7, &err) == 0);
  snprintf(predicted, sizeof predicted, "%s.tmp.%ld", g_file, (long)getpid());
  ENSURE(symlink(victim, predicted) == 0);
  ENSURE(mgFile_writeAtomic(g_file, "through\n", 8, &err) == 0);
  ENSURE(holds(victim, "victim\n") && holds(g_file, "through\n"));
  struct stat st;
  ENSURE(lstat(g_file, &st) == 0 && S_ISREG(st.st_mode));
  mode_t mask = umask(0);
  umask(mask);
  ENSURE((st.st_mode & 0777) == (0666 & ~mask));
  ENSURE(lstat(predicted, &st) == 0 && S_ISLNK(st.st_mode)); /* left alone */
  ENSURE(unlink(predicted) == 0);

  /* the target itself a symlink: replaced by a regular file */
  ENSURE(unlink(g_file) == 0 && symlink(victim, g_file) == 0);
  ENSURE(mgFile_writeAtomic(g_file, "old\n", 4, &err) == 0);
  ENSURE(holds(victim, "victim\n") && holds(g_file, "old\n"));
  ENSURE(lstat(g_file, &st) == 0 && S_ISREG(st.st_mode));
  ENSURE(unlink(victim) == 0);
}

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
  char victim[4300];
  snprintf(victim, sizeof victim, "%s.victim", g_dir);
  plantedSymlinks(victim);
  intact();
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
