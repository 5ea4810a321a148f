/* The per-frame joint-angle fit of the consistent path
 * (core/src/kinematics/consistent.c): its analytic marker Jacobian against
 * central finite differences of the forward kinematics, exact recovery of
 * known angles from noise-free markers of the virtual lab's subject from
 * a distant start, the least-squares property with noisy markers, and a
 * segment with a missing marker refused; and the whole path across a short
 * gap while shoulder flexion passes 180°. */
#include "ad_test.h"
#include "armdyn/kinematics.h"
#include "armdyn/vlab_trial.h"

#include <math.h>

/* The static trial of the virtual subject, in its analysis frame. */
static AdStaticTrial subject_static(AdVlabSubject *s, AdModel *m)
{
  ad_vlab_subject_default(s, ad_v3(0.3, 0.5, 0.9));
  AdVec3 mk[AD_MK_N_ROLES];
  ad_vlab_markers(mk, s, s->static_angle, NULL);
  AdTrc *t = ad_trc_new(1, AD_MK_N_ROLES, 60.0);
  AdProtocol p = ad_protocol_default();
  for (int r = 0; r < AD_MK_N_ROLES; r++) {
    ad_trc_set_name(t, (size_t)r, p.name[r]);
    ad_trc_set_point(t, 0, (size_t)r, mk[r]);
  }
  AdStaticTrial st;
  AD_CHECK(ad_static_trial_build(&st, t, &p, AD_SIDE_RIGHT, NULL) == AD_OK);
  ad_trc_free(t);
  *m = s->model;
  m->shoulder_centre = ad_v3(0, 0, 0); /* the analysis frame's origin */
  return st;
}

static const double poses[3][7] = {{0.3, 0.2, -0.1, 0.8, 0.4, 0.1, -0.05},
                                   {1.2, 0.5, 0.6, 1.9, 1.2, -0.5, 0.3},
                                   {-0.2, -0.1, 0.3, 0.2, -0.1, 0.6, -0.3}};

static void test_jacobian_fd(void)
{
  AdVlabSubject s;
  AdModel m;
  AdStaticTrial st = subject_static(&s, &m);
  for (int p = 0; p < 3; p++) {
    double jac[27 * 7], th[7];
    AdVec3 pred[9], plus[9], minus[9];
    for (int j = 0; j < 7; j++)
      th[j] = poses[p][j];
    AD_CHECK(ad_kinematics_marker_jacobian(jac, pred, &m, &st, th) == AD_OK);
    double worst = 0.0;
    for (int j = 0; j < 7; j++) {
      double h = 1e-6, tp[7], tm[7], dummy[27 * 7];
      for (int k = 0; k < 7; k++)
        tp[k] = tm[k] = th[k];
      tp[j] += h;
      tm[j] -= h;
      ad_kinematics_marker_jacobian(dummy, plus, &m, &st, tp);
      ad_kinematics_marker_jacobian(dummy, minus, &m, &st, tm);
      for (int i = 0; i < 9; i++) {
        AdVec3 fd = ad_v3_scale(ad_v3_sub(plus[i], minus[i]), 0.5 / h);
        double an[3] = {jac[(3 * i) * 7 + j], jac[(3 * i + 1) * 7 + j], jac[(3 * i + 2) * 7 + j]};
        worst = fmax(worst, fabs(fd.x - an[0]) + fabs(fd.y - an[1]) + fabs(fd.z - an[2]));
      }
    }
    AD_CHECK_MSG(worst < 1e-8, "pose %d: Jacobian differs from finite differences by %g", p,
                 worst);
  }
}

static void test_fit_recovers_angles(void)
{
  AdVlabSubject s;
  AdModel m;
  AdStaticTrial st = subject_static(&s, &m);
  for (int p = 0; p < 3; p++) {
    double jac[27 * 7], th[7], fit[7], res[3];
    AdVec3 pos[9];
    unsigned char present[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    for (int j = 0; j < 7; j++) {
      th[j] = poses[p][j];
      fit[j] = th[j] + (j % 2 ? 0.25 : -0.2); /* ≈ 13° off every joint */
    }
    ad_kinematics_marker_jacobian(jac, pos, &m, &st, th);
    AD_CHECK(ad_kinematics_fit_frame(fit, res, &m, &st, pos, present) == AD_OK);
    for (int j = 0; j < 7; j++)
      AD_CHECK_ABS(fit[j], th[j], 1e-8);
    for (int g = 0; g < 3; g++)
      AD_CHECK_ABS(res[g], 0.0, 1e-9);
    /* Noisy markers: the fit is a least-squares minimum (stationary). */
    AdVec3 noisy[9];
    for (int i = 0; i < 9; i++)
      noisy[i] = ad_v3_add(pos[i], ad_v3(0.003 * sin(3.0 * i + p), 0.003 * cos(5.0 * i),
                                         0.002 * sin(7.0 * i + 1)));
    double f2[7];
    for (int j = 0; j < 7; j++)
      f2[j] = th[j];
    AD_CHECK(ad_kinematics_fit_frame(f2, res, &m, &st, noisy, present) == AD_OK);
    AdVec3 pr[9];
    ad_kinematics_marker_jacobian(jac, pr, &m, &st, f2);
    double g[7] = {0}, gmax = 0;
    for (int i = 0; i < 9; i++) {
      AdVec3 e = ad_v3_sub(pr[i], noisy[i]);
      for (int j = 0; j < 7; j++)
        g[j] += jac[(3 * i) * 7 + j] * e.x + jac[(3 * i + 1) * 7 + j] * e.y +
                jac[(3 * i + 2) * 7 + j] * e.z;
    }
    for (int j = 0; j < 7; j++)
      gmax = fmax(gmax, fabs(g[j]));
    AD_CHECK_MSG(gmax < 1e-10, "pose %d: gradient %g at the fit", p, gmax);
    /* From far-away starts the fit either lands on the markers or says it
     * failed: never a pose that leaves them centimetres away. */
    int landed = 0;
    for (int k = 0; k < 12; k++) {
      double z[7];
      for (int j = 0; j < 7; j++)
        z[j] = th[j] + 1.5 * sin(1.7 * k + 2.3 * j);
      AdStatus r = ad_kinematics_fit_frame(z, res, &m, &st, pos, present);
      AD_CHECK(r == AD_OK || r == AD_ERR_NO_CONVERGE);
      if (r == AD_OK) {
        AD_CHECK(res[0] <= AD_KIN_MAX_RESIDUAL_M && res[1] <= AD_KIN_MAX_RESIDUAL_M &&
                 res[2] <= AD_KIN_MAX_RESIDUAL_M);
        landed += res[0] + res[1] + res[2] < 1e-9;
      }
    }
    AD_CHECK(landed > 0);
    /* A segment with two markers is refused, not guessed. */
    present[7] = 0;
    AD_CHECK(ad_kinematics_fit_frame(f2, res, &m, &st, noisy, present) == AD_ERR_BAD_INPUT);
  }
}

/* The consistent path across a short gap when a joint angle passes ±180°
 * (core/src/kinematics/consistent.c). After a frame without all markers
 * the per-frame fit restarts from the segments' SVD poses, whose angles lie
 * in (−π, π]; unless they are brought onto the branch of the frames
 * before, the angle jumps by 2π inside one run and the spline "fills" the
 * gap through that jump. Truth: the virtual subject moving its shoulder
 * flexion at a constant rate from 160° to 200° (θ̈ = 0, θ̇ known). */
enum { N_WRAP = 60 };

static void test_flexion_through_180_with_gap(void)
{
  AdVlabSubject s;
  AdModel m;
  AdStaticTrial st = subject_static(&s, &m);
  AdVec3 mk[AD_MK_N_ROLES];

  double rate = 60.0, deg = AD_PI / 180.0;
  double th0 = 160.0 * deg, rate_rad = 40.0 * deg / ((N_WRAP - 1) / rate); /* rad/s */
  double base[7] = {0.0, 0.15, 0.2, 0.6, 0.3, 0.1, -0.05};
  AdMarkerTrial *mt = ad_marker_trial_new(N_WRAP, rate);
  AdTrialKinematics *k = ad_trial_kinematics_new(N_WRAP, rate);
  AD_CHECK(mt && k);
  for (size_t f = 0; f < N_WRAP; f++) {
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
  for (size_t f = 5; f + 5 < N_WRAP; f++) {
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
  AD_CHECK(n_valid == N_WRAP - 10);
  AD_CHECK_MSG(e_ang < 1e-3, "flexion error %g rad", e_ang);
  AD_CHECK_MSG(e_rate < 1e-2, "flexion rate error %g rad/s", e_rate);
  AD_CHECK_MSG(e_acc < 0.5, "flexion acceleration %g rad/s^2, truth 0", e_acc);
  ad_marker_trial_free(mt);
  ad_trial_kinematics_free(k);
}

int main(void)
{
  AD_TEST_RUN(test_jacobian_fd);
  AD_TEST_RUN(test_fit_recovers_angles);
  AD_TEST_RUN(test_flexion_through_180_with_gap);
  return ad_test_finish();
}
