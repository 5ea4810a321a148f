/* ad_analysis_run() (core/src/analysis/analysis.c) where eq. 30 degenerates:
 * the virtual subject's wrist flexion sweeps through 90° (the one singular
 * geometry, invdyn.h). Frames within a fraction of a degree of it must come
 * out flagged near_singular (valid, finite numbers, never a silent NaN);
 * frames a few degrees away must not be flagged; the fitted wrist angle
 * follows the truth. Both kinematics paths. */
#include "ad_test.h"
#include "armdyn/analysis.h"
#include "armdyn/vlab_trial.h"

#include <math.h>

enum { N = 120 };

static AdTrc *trial_trc(const AdVlabSubject *s, size_t n, size_t first_role, size_t n_markers,
                        const double *angles /* n × 7 */)
{
  AdTrc *t = ad_trc_new(n, n_markers, 60.0);
  AdProtocol p = ad_protocol_default();
  for (size_t k = 0; k < n_markers; k++)
    ad_trc_set_name(t, k, p.name[first_role + k]);
  for (size_t f = 0; f < n; f++) {
    AdVec3 mk[AD_MK_N_ROLES];
    AD_CHECK(ad_vlab_markers(mk, s, angles + 7 * f, NULL) == AD_OK);
    for (size_t k = 0; k < n_markers; k++)
      ad_trc_set_point(t, f, k, mk[first_role + k]);
  }
  return t;
}

static void test_wrist_through_90(void)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  double deg = AD_PI / 180.0;
  double st_ang[7], dyn[N * 7];
  for (int j = 0; j < 7; j++)
    st_ang[j] = s.static_angle[j];
  /* Wrist flexion 80° → 100° at constant rate; the rest held. */
  for (size_t f = 0; f < N; f++) {
    double a[7] = {0.3, 0.2, 0.1, 0.9, 0.3, (80.0 + 20.0 * (double)f / (N - 1)) * deg, 0.05};
    for (int j = 0; j < 7; j++)
      dyn[7 * f + (size_t)j] = a[j];
  }
  AdTrc *st = trial_trc(&s, 1, 0, AD_MK_N_ROLES, st_ang);
  AdTrc *dy = trial_trc(&s, N, AD_MK_DYNAMIC, 9, dyn);
  for (int path = 0; path < 2; path++) {
    AdAnalysisOptions o = ad_analysis_default_options();
    o.mass_kg = 65.0;
    o.height_m = 1.74;
    o.anthropometry = AD_ANTHRO_PAPER;
    o.path = path == 0 ? AD_KIN_CONSISTENT : AD_KIN_RAW;
    AdAnalysis *a = NULL;
    AdError err;
    ad_error_clear(&err);
    AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
    if (!a)
      continue;
    int flagged_near = 0, n_near = 0, flagged_far = 0, silent_nan = 0;
    double e_wrist = 0.0;
    for (size_t f = 10; f + 10 < N; f++) {
      double wf = dyn[7 * f + AD_JA_WRIST_FLEXION] / deg, off = fabs(wf - 90.0);
      if (a->valid[f]) {
        for (int j = 0; j < AD_NTORQUE; j++)
          silent_nan += !isfinite(a->torque[f * AD_NTORQUE + (size_t)j]);
        e_wrist = fmax(e_wrist, fabs(a->angle[f * 7 + AD_JA_WRIST_FLEXION] / deg - wf));
      }
      if (off < 0.3) {
        n_near++;
        flagged_near += a->valid[f] && a->near_singular[f];
      } else if (off > 3.0) {
        flagged_far += a->near_singular[f];
      }
    }
    AD_CHECK(n_near >= 2);
    AD_CHECK_MSG(flagged_near == n_near, "path %d: %d of %d frames at 90 deg flagged", path,
                 flagged_near, n_near);
    AD_CHECK_MSG(flagged_far == 0, "path %d: %d frames 3 deg or more from 90 deg flagged", path,
                 flagged_far);
    AD_CHECK_MSG(silent_nan == 0, "path %d: %d NaN torques in valid frames", path, silent_nan);
    AD_CHECK_MSG(e_wrist < 0.01, "path %d: wrist flexion off by %g deg", path, e_wrist);
    ad_analysis_free(a);
  }
  ad_trc_free(st);
  ad_trc_free(dy);
}

int main(void)
{
  AD_TEST_RUN(test_wrist_through_90);
  return ad_test_finish();
}
