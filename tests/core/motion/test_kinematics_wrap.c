/* The consistent path across a short gap when a joint angle passes ±180°
 * (core/src/kinematics/consistent.c). After a frame without all markers
 * the per-frame fit restarts from the segments' SVD poses, whose angles lie
 * in (−π, π]; unless they are brought onto the branch of the frames
 * before, the angle jumps by 2π inside one run and the spline "fills" the
 * gap through that jump. Truth: the virtual subject moving its shoulder
 * flexion at a constant rate from 160° to 200° (θ̈ = 0, θ̇ known). */
#include "ad_test.h"
#include "armdyn/kinematics.h"
#include "armdyn/vlab_trial.h"

#include <math.h>

enum { N = 60 };

static void test_flexion_through_180_with_gap(void)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdVec3 mk[AD_MK_N_ROLES];
  AD_CHECK(ad_vlab_markers(mk, &s, s.static_angle, NULL) == AD_OK);
  AdTrc *t = ad_trc_new(1, AD_MK_N_ROLES, 60.0);
  AdProtocol p = ad_protocol_default();
  for (int r = 0; r < AD_MK_N_ROLES; r++) {
    ad_trc_set_name(t, (size_t)r, p.name[r]);
    ad_trc_set_point(t, 0, (size_t)r, mk[r]);
  }
  AdStaticTrial st;
  AD_CHECK(ad_static_trial_build(&st, t, &p, AD_SIDE_RIGHT, NULL) == AD_OK);
  ad_trc_free(t);
  AdModel m = s.model;
  m.shoulder_centre = ad_v3(0, 0, 0);

  double rate = 60.0, deg = AD_PI / 180.0;
  double th0 = 160.0 * deg, rate_rad = 40.0 * deg / ((N - 1) / rate); /* rad/s */
  double base[7] = {0.0, 0.15, 0.2, 0.6, 0.3, 0.1, -0.05};
  AdMarkerTrial *mt = ad_marker_trial_new(N, rate);
  AdTrialKinematics *k = ad_trial_kinematics_new(N, rate);
  AD_CHECK(mt && k);
  for (size_t f = 0; f < N; f++) {
    double ang[7];
    for (int j = 0; j < 7; j++)
      ang[j] = base[j];
    ang[0] = th0 + rate_rad * (double)f / rate;
    AD_CHECK(ad_vlab_markers(mk, &s, ang, NULL) == AD_OK);
    for (int i = 0; i < AD_N_DYN_MARKERS; i++) {
      mt->pos[f * AD_N_DYN_MARKERS + (size_t)i] = ad_static_to_analysis(&st, mk[AD_MK_DYNAMIC + i]);
      mt->present[f * AD_N_DYN_MARKERS + (size_t)i] = 1;
    }
  }
  /* One frame just past 180° loses a hand marker: a 1-frame gap, filled. */
  size_t gap = 33;
  mt->present[gap * AD_N_DYN_MARKERS + 7] = 0;
  AdSmoothOptions o = ad_smooth_default_options();
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_kinematics_consistent(k, &m, &st, mt, &o, &err) == AD_OK, "%s", err.message);
  int n_valid = 0;
  double e_ang = 0.0, e_rate = 0.0, e_acc = 0.0;
  for (size_t f = 5; f + 5 < N; f++) {
    if (!k->valid[f])
      continue;
    n_valid++;
    double truth = th0 + rate_rad * (double)f / rate;
    /* Compare on the circle: the branch is the fit's choice, continuity is not. */
    double d = remainder(k->theta[f * 7] - truth, 2.0 * AD_PI);
    e_ang = fmax(e_ang, fabs(d));
    e_rate = fmax(e_rate, fabs(k->theta_d[f * 7] - rate_rad));
    e_acc = fmax(e_acc, fabs(k->theta_dd[f * 7]));
  }
  AD_CHECK(n_valid == N - 10);
  AD_CHECK_MSG(e_ang < 1e-3, "flexion error %g rad", e_ang);
  AD_CHECK_MSG(e_rate < 1e-2, "flexion rate error %g rad/s", e_rate);
  AD_CHECK_MSG(e_acc < 0.5, "flexion acceleration %g rad/s^2, truth 0", e_acc);
  ad_marker_trial_free(mt);
  ad_trial_kinematics_free(k);
}

int main(void)
{
  AD_TEST_RUN(test_flexion_through_180_with_gap);
  return ad_test_finish();
}
