/* memory.c — ad_memory_keep (memory.h): glibc's mmap and trim thresholds
 * set once (C11 call_once: the Monte Carlo's threads may call it together)
 * to the largest values its dynamic rule would reach, DEFAULT_MMAP_THRESHOLD_MAX
 * (4 MiB × sizeof(long)) and twice that.
 *
 * Pipeline position: common, below every stage that calls it. */
#include "armdyn/memory.h"

#include <threads.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

static once_flag keep_once = ONCE_FLAG_INIT;

static void keep(void)
{
#if defined(__GLIBC__)
  int mmap_max = (int)(4 * 1024 * 1024 * sizeof(long));
  mallopt(M_MMAP_THRESHOLD, mmap_max);
  mallopt(M_TRIM_THRESHOLD, 2 * mmap_max);
#endif
}

void ad_memory_keep(void)
{
  call_once(&keep_once, keep);
}
