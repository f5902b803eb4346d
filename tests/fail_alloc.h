/* Fails the Nth allocation, as SQLite's test harness does, for a test
 * linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc (the core
 * library's calls and the test's own then come here; libxml2's, through
 * xmlMemSetup, too). The counter lives in the test binary only: the
 * library has no hook and no state for it.
 *
 *   for (long n = 1;; n++) {
 *     failAlloc_arm(n);  rc = reader(...);  long seen = failAlloc_disarm();
 *     ...check rc...;    if (seen < n) break;   (no Nth allocation: all covered)
 *   }
 */
#ifndef MICROGA_TESTS_FAIL_ALLOC_H
#define MICROGA_TESTS_FAIL_ALLOC_H

#include <stddef.h>
#include <string.h>

#include <libxml/xmlmemory.h>

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);

static long g_alloc_seen, g_alloc_fail_at; /* allocations since armed; 0: never fail */

/* 1 when this allocation is the one to fail */
static int failAlloc_now(void) { return g_alloc_fail_at > 0 && ++g_alloc_seen == g_alloc_fail_at; }

void *__wrap_malloc(size_t size) { return failAlloc_now() ? NULL : __real_malloc(size); }
void *__wrap_calloc(size_t n, size_t size) { return failAlloc_now() ? NULL : __real_calloc(n, size); }
void *__wrap_realloc(void *p, size_t size) {
  return failAlloc_now() ? NULL : __real_realloc(p, size);
}

static char *failAlloc_strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = __wrap_malloc(n);
  return d ? memcpy(d, s, n) : NULL;
}

/* libxml2's allocations through the counter too (call once, before any parse) */
static void failAlloc_setup(void) {
  xmlMemSetup(free, __wrap_malloc, __wrap_realloc, failAlloc_strdup);
}

static void failAlloc_arm(long n) {
  g_alloc_seen = 0;
  g_alloc_fail_at = n;
}

/* the allocations made since armed; the hook is off again */
static long failAlloc_disarm(void) {
  g_alloc_fail_at = 0;
  return g_alloc_seen;
}

#endif
