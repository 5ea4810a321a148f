/* scratch.c — each thread's kept working memory (scratch.h): one buffer
 * per slot in thread-local storage, grown by malloc (the old one freed,
 * its contents not kept), freed at the thread's end by a C11 tss
 * destructor; the main thread's stay until the process ends (still
 * reachable: valgrind's and LeakSanitizer's roots include thread-local
 * storage).
 *
 * Pipeline position: common, below every stage that calls it. */
#include "armdyn/scratch.h"

#include <stdlib.h>
#include <threads.h>

typedef struct {
  void *p[AD_SCRATCH_N];
  size_t n[AD_SCRATCH_N];
} Slots;

static _Thread_local Slots slots;
static once_flag key_once = ONCE_FLAG_INIT;
static tss_t key;
static int have_key;

static void release(void *v)
{
  Slots *s = v;
  for (int i = 0; i < AD_SCRATCH_N; i++) {
    free(s->p[i]);
    s->p[i] = NULL;
    s->n[i] = 0;
  }
}

static void make_key(void)
{
  have_key = tss_create(&key, release) == thrd_success;
}

void *ad_scratch_get(AdScratchSlot slot, size_t bytes)
{
  if (bytes == 0)
    bytes = 1;
  if (bytes > AD_SCRATCH_MAX_BYTES || (int)slot < 0 || slot >= AD_SCRATCH_N)
    return malloc(bytes);
  if (slots.n[slot] >= bytes)
    return slots.p[slot];
  call_once(&key_once, make_key);
  /* The destructor runs only for a thread whose value is set. */
  if (!have_key || tss_set(key, &slots) != thrd_success)
    return malloc(bytes);
  free(slots.p[slot]);
  slots.p[slot] = malloc(bytes);
  slots.n[slot] = slots.p[slot] ? bytes : 0;
  return slots.p[slot];
}

void ad_scratch_free(AdScratchSlot slot, void *p)
{
  if (p && !((int)slot >= 0 && slot < AD_SCRATCH_N && p == slots.p[slot]))
    free(p);
}
