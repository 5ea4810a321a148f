/* test_rts_scratch.c — the working memory a thread keeps between analyses
 * (armdyn/scratch.h, issue 9, 2026-12-18). The RTS kinematics' 3.5 MB of
 * temporaries for a 10 s trial were freed and taken again by every
 * analysis; whenever glibc had given them back to the kernel in between
 * (its heap trimmed, its large blocks unmapped) they came back as fresh
 * pages, about 750–940 page faults, 6–11 ms on the machine measured (the
 * computation 2.3 ms). Checked: a slot's buffer is kept and reused, a
 * request above AD_SCRATCH_MAX_BYTES is not kept, two threads have their
 * own, a thread's buffers are freed when it ends (valgrind's leak check);
 * and the effect: after malloc_trim(0) a second default analysis of a
 * 10 s, 60 Hz trial (1 mm of marker noise) takes at most 450 fresh pages
 * (measured: 224, the returned analysis' arrays and the marker trial;
 * before the scratch memory 938). About 0.1 s. */
#include "ad_test.h"
#include "motion_lab.h"

#include "armdyn/analysis.h"
#include "armdyn/scratch.h"

#include <stdint.h>
#include <string.h>
#include <sys/resource.h>
#include <threads.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

static void scratch_kept(void)
{
  unsigned char *p = ad_scratch_get(AD_SCRATCH_RTS_FRAMES, 1000);
  AD_CHECK(p != NULL);
  if (!p)
    return;
  memset(p, 7, 1000);
  ad_scratch_free(AD_SCRATCH_RTS_FRAMES, p);
  unsigned char *q = ad_scratch_get(AD_SCRATCH_RTS_FRAMES, 500);
  AD_CHECK(q == p); /* kept, the same buffer */
  AD_CHECK(q && q[499] == 7);
  ad_scratch_free(AD_SCRATCH_RTS_FRAMES, q);
  unsigned char *r = ad_scratch_get(AD_SCRATCH_RTS_FRAMES, 100000);
  AD_CHECK(r != NULL);
  if (r)
    memset(r, 1, 100000); /* grown: all of it writable (valgrind) */
  ad_scratch_free(AD_SCRATCH_RTS_FRAMES, r);
  AD_CHECK(ad_scratch_get(AD_SCRATCH_RTS_FRAMES, 99999) == r);
  ad_scratch_free(AD_SCRATCH_RTS_FRAMES, r);
  /* Another slot: its own buffer. */
  unsigned char *o = ad_scratch_get(AD_SCRATCH_RTS_ANCHORS, 1000);
  AD_CHECK(o != NULL && o != r);
  ad_scratch_free(AD_SCRATCH_RTS_ANCHORS, o);
  /* Above the bound: an ordinary block, not the kept one, freed by
   * ad_scratch_free (else valgrind reports it lost). */
  size_t big = AD_SCRATCH_MAX_BYTES + 1;
  unsigned char *b = ad_scratch_get(AD_SCRATCH_RTS_FRAMES, big);
  AD_CHECK(b != NULL && b != r);
  if (b)
    b[big - 1] = 1;
  ad_scratch_free(AD_SCRATCH_RTS_FRAMES, b);
  AD_CHECK(ad_scratch_get(AD_SCRATCH_RTS_FRAMES, 10) == r); /* the kept one stays */
}

static int in_thread(void *arg)
{
  void **out = arg;
  out[0] = ad_scratch_get(AD_SCRATCH_RTS_FRAMES, 1000);
  out[1] = ad_scratch_get(AD_SCRATCH_RTS_MEAS, 1 << 20);
  if (out[1])
    memset(out[1], 0, 1 << 20);
  /* Not given back: the thread's end frees them. */
  return 0;
}

static void scratch_threads(void)
{
  void *mine = ad_scratch_get(AD_SCRATCH_RTS_FRAMES, 1000), *theirs[2] = {NULL, NULL};
  thrd_t t;
  AD_CHECK(thrd_create(&t, in_thread, theirs) == thrd_success);
  thrd_join(t, NULL);
  AD_CHECK(theirs[0] != NULL && theirs[1] != NULL);
  AD_CHECK(theirs[0] != mine); /* each thread its own */
  ad_scratch_free(AD_SCRATCH_RTS_FRAMES, mine);
}

static long fresh_pages(void)
{
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

static void analysis_fresh_pages(void)
{
#if defined(__SANITIZE_ADDRESS__)
  printf("SKIP analysis_fresh_pages: AddressSanitizer's allocator\n");
  return;
#elif !defined(__GLIBC__)
  printf("SKIP analysis_fresh_pages: not glibc (malloc_trim)\n");
  return;
#else
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdVlabTrial *t = NULL;
  AD_CHECK(ad_motion_random(&mo, 7, 10.0, NULL) == AD_OK &&
           ad_vlab_trial_new(&t, &s, &mo, 60.0, 600, 30, NULL) == AD_OK);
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
  a = NULL;
  malloc_trim(0);
  long f0 = fresh_pages();
  AD_CHECK(st && dy && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK);
  long pages = fresh_pages() - f0;
  printf("second analysis after malloc_trim: %ld fresh pages\n", pages);
  AD_CHECK_MSG(pages <= 450, "%ld fresh pages > 450", pages);
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
#endif
}

int main(void)
{
  AD_TEST_RUN(scratch_kept);
  AD_TEST_RUN(scratch_threads);
  AD_TEST_RUN(analysis_fresh_pages);
  return ad_test_finish();
}
