/* test_memory_keep.c — an analysis leaves the process' allocator keeping
 * the memory it frees (armdyn/memory.h, issue 9, 2026-12-18). Before,
 * glibc gave the analysis' freed temporaries back to the kernel or kept
 * them depending on the order of the process' earlier allocations, and in
 * bench-uncertainty's process every analysis came back to 756 fresh pages
 * (8–13 ms CPU on the machine measured, the computation 2.3 ms). Checked
 * with more memory than a 2 s analysis takes (4 MB, so that glibc's
 * own raised trim threshold — twice the analysis' largest block, here
 * 0.66 MB — does not decide it): after one analysis of a 2 s trial, 4 MB
 * of 64 kB blocks taken, written and freed, then again, touch at most 64
 * fresh pages the second time (measured: 0; without ad_memory_keep about
 * 1000, the heap's top given back each time). Also ad_memory_keep called again is harmless. Skipped
 * under valgrind and AddressSanitizer (their own allocators) and off
 * glibc. About 0.05 s. */
#include "ad_test.h"
#include "motion_lab.h"

#include "armdyn/analysis.h"
#include "armdyn/memory.h"

#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#if defined(__has_include)
#if __has_include(<valgrind/valgrind.h>)
#include <valgrind/valgrind.h>
#endif
#endif
#ifndef RUNNING_ON_VALGRIND
#define RUNNING_ON_VALGRIND 0
#endif

/* glibc's allocator only (AddressSanitizer and other libcs have their own:
 * the test skips there, and these would be unused). */
#if !defined(__SANITIZE_ADDRESS__) && defined(__GLIBC__)
static long fresh_pages(void)
{
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

/* Fresh pages touched by taking and writing 64 blocks of 64 kB (4 MB, the
 * heap's: each below glibc's first mmap threshold) and freeing them. */
static long blocks_pages(void)
{
  enum { NB = 64, SZ = 64 << 10 };
  unsigned char *p[NB];
  long f0 = fresh_pages();
  for (int i = 0; i < NB; i++) {
    p[i] = malloc(SZ);
    if (p[i])
      memset(p[i], 1, SZ);
  }
  long f = fresh_pages() - f0;
  for (int i = 0; i < NB; i++) {
    AD_CHECK(p[i] && p[i][SZ - 1] == 1);
    free(p[i]);
  }
  return f;
}
#endif

static void kept_after_analysis(void)
{
#if defined(__SANITIZE_ADDRESS__) || !defined(__GLIBC__)
  printf("SKIP kept_after_analysis: not glibc's allocator\n");
  AD_CHECK(1);
  return;
#else
  if (RUNNING_ON_VALGRIND) {
    printf("SKIP kept_after_analysis: valgrind's allocator\n");
    AD_CHECK(1);
    return;
  }
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdVlabTrial *t = NULL;
  AD_CHECK(ad_motion_random(&mo, 7, 2.0, NULL) == AD_OK &&
           ad_vlab_trial_new(&t, &s, &mo, 60.0, 120, 30, NULL) == AD_OK);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 5);
  AdTrc *st, *dy;
  ml_measure(&st, &dy, t, 0.0, 1e-3, &rng);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  AdAnalysis *a = NULL;
  AD_CHECK(st && dy && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK);
  ad_analysis_free(a);
  long first = blocks_pages(), second = blocks_pages();
  printf("4 MB of blocks after an analysis: %ld fresh pages, then %ld\n", first, second);
  AD_CHECK_MSG(second >= 0 && second <= 64, "%ld fresh pages the second time > 64", second);
  ad_memory_keep(); /* again: the same thresholds */
  long third = blocks_pages();
  AD_CHECK_MSG(third >= 0 && third <= 64, "%ld fresh pages the third time > 64", third);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
#endif
}

int main(void)
{
  AD_TEST_RUN(kept_after_analysis);
  return ad_test_finish();
}
