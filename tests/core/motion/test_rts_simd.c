/* test_rts_simd.c — issue 9: the RTS kinematics' AVX2 kernels
 * (chosen by common's simd.c; the scalar filters' lanes of the likelihood
 * and the varying noise, the coupled filter, the fits, the output stage,
 * to_state and eq. 30's block elimination,
 * compiled without FMA) give the same bits as the SSE2 ones that a CPU
 * without AVX2 runs. Three analyses of a virtual-lab trial (2 s of a random
 * motion at 60 Hz, 1 mm of marker noise; the same with a 6-frame gap of one
 * marker; 3 mm), each with the AVX2 kernels allowed and then not
 * (rts_avx2_allow(0)): every torque, angle, hand position and validity
 * flag must be equal bit for bit (memcmp). On a CPU without AVX2 both runs
 * take the SSE2 kernels: the test says so and checks only that they agree. */
#include "ad_test.h"
#include "motion_lab.h"
#include "rts_taylor.h"

#include "armdyn/analysis.h"
#include "armdyn/rng.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static AdAnalysis *analyse(const AdTrc *st, const AdTrc *dy, int avx2)
{
  rts_avx2_allow(avx2);
  AdAnalysisOptions o = ml_options(AD_KIN_RTS);
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  rts_avx2_allow(1);
  return a;
}

static void same_bits(const AdVlabTrial *t, double sigma_m, int gap, const char *what)
{
  AdRng rng;
  ad_rng_seed(&rng, 9);
  AdTrc *st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
  AD_CHECK(st && dy);
  if (!st || !dy)
    return;
  for (size_t f = 40; gap && f < 46; f++) {
    dy->valid[f * dy->n_markers + 4] = 0;
    for (int c = 0; c < 3; c++)
      dy->xyz_m[(f * dy->n_markers + 4) * 3 + (size_t)c] = NAN; /* the 5th marker */
  }
  AdAnalysis *a = analyse(st, dy, 1), *b = analyse(st, dy, 0);
  if (a && b) {
    size_t n = a->n_frames;
    AD_CHECK(b->n_frames == n);
    int valid = 0;
    for (size_t f = 0; f < n; f++)
      valid += a->valid[f];
    int same = memcmp(a->torque, b->torque, n * 7 * sizeof *a->torque) == 0 &&
               memcmp(a->angle, b->angle, n * 7 * sizeof *a->angle) == 0 &&
               memcmp(a->hand_lab, b->hand_lab, n * sizeof *a->hand_lab) == 0 &&
               memcmp(a->valid, b->valid, n) == 0;
    double worst = 0.0;
    for (size_t i = 0; i < n * 7; i++)
      if (isfinite(a->torque[i]) && isfinite(b->torque[i]))
        worst = fmax(worst, fabs(a->torque[i] - b->torque[i]));
    printf("  %s: %d of %zu frames valid; AVX2 against SSE2 kernels: %s (worst torque "
           "difference %.3g N m)\n",
           what, valid, n, same ? "the same bits" : "DIFFERENT", worst);
    AD_CHECK(valid > (int)n / 2);
    AD_CHECK_MSG(same, "%s: the AVX2 and SSE2 kernels' outputs differ", what);
  }
  ad_analysis_free(a);
  ad_analysis_free(b);
  ad_trc_free(st);
  ad_trc_free(dy);
}

int main(void)
{
  rts_avx2_allow(1);
  printf("this CPU %s AVX2: %s\n", rts_avx2() ? "has" : "lacks",
         rts_avx2() ? "both kernels compared" : "the SSE2 kernels only, twice");
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdVlabTrial *t = NULL;
  AD_CHECK(ad_motion_random(&mo, 7, 2.0, NULL) == AD_OK);
  AD_CHECK(ad_vlab_trial_new(&t, &s, &mo, 60.0, 120, 30, NULL) == AD_OK);
  if (t) {
    same_bits(t, 0.001, 0, "random motion, 1 mm");
    same_bits(t, 0.001, 1, "the same with a 6-frame gap");
    same_bits(t, 0.003, 0, "random motion, 3 mm");
  }
  ad_vlab_trial_free(t);
  return ad_test_finish();
}
