/* The raw kinematics path (core/src/kinematics/raw.c) against an analytic
 * rigid motion of each segment: markers moved by a known rotation about a
 * fixed axis and a known translation; q, q̇, q̈ compared with the
 * closed-form Euler parameters and their derivatives; whole turns keep
 * the Euler parameters on one sign. Also: gaps longer
 * than the limit give excluded, flagged frames, never NaN-valued valid
 * ones. */
#include "ad_test.h"
#include "armdyn/euler.h"
#include "armdyn/kinematics.h"

#include <math.h>

#define PI 3.14159265358979323846

static AdStaticTrial make_static(void)
{
  AdStaticTrial st = {0};
  st.side = AD_SIDE_RIGHT;
  st.joint[0] = ad_v3(0, 0, 0);
  st.joint[1] = ad_v3(0, 0, -0.269);
  st.joint[2] = ad_v3(0.05, 0, -0.53);
  st.joint[3] = ad_v3(0.07, 0, -0.60);
  for (int s = 0; s < 3; s++) {
    AdVec3 x = ad_v3_unit(ad_v3_sub(st.joint[s], st.joint[s + 1]));
    AdVec3 y = ad_v3(0, 1, 0);
    st.R_ground_anat[s] = ad_m3_from_cols(x, y, ad_v3_cross(x, y));
    st.length_m[s] = ad_v3_norm(ad_v3_sub(st.joint[s], st.joint[s + 1]));
    for (int k = 0; k < 3; k++) {
      AdVec3 local = ad_v3(-0.3 * st.length_m[s] * (k + 1) / 3.0, 0.03 * cos(2.1 * k),
                           0.03 * sin(2.1 * k) + 0.04);
      st.marker_anat[s][k] = local;
      st.marker[s][k] = ad_v3_add(st.joint[s], ad_m3_mul_v(st.R_ground_anat[s], local));
    }
  }
  return st;
}

/* Segment s at time t: rotation φ(t) about axis u_s through the static CoM,
 * translation d(t). */
static void motion(int s, double t, double *phi, double *phid, double *phidd, AdVec3 *d,
                   AdVec3 *dd, AdVec3 *ddd)
{
  double w = 2.0 * PI * (0.4 + 0.15 * s), amp = 0.6 - 0.1 * s;
  *phi = amp * sin(w * t);
  *phid = amp * w * cos(w * t);
  *phidd = -amp * w * w * sin(w * t);
  double v = 2.0 * PI * 0.3;
  *d = ad_v3(0.05 * sin(v * t), 0.02 * t * t, -0.03 * cos(v * t));
  *dd = ad_v3(0.05 * v * cos(v * t), 0.04 * t, 0.03 * v * sin(v * t));
  *ddd = ad_v3(-0.05 * v * v * sin(v * t), 0.04, 0.03 * v * v * cos(v * t));
}

static const AdVec3 axes[3] = {{0.2, 1.0, 0.1}, {0.0, 0.8, -0.5}, {1.0, 0.3, 0.3}};

static void test_analytic_motion(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdStaticTrial st = make_static();
  size_t n = 360;
  double rate = 60.0;
  AdMarkerTrial *mt = ad_marker_trial_new(n, rate);
  for (size_t f = 0; f < n; f++)
    for (int s = 0; s < 3; s++) {
      double phi, pd, pdd;
      AdVec3 d, dd, ddd;
      motion(s, f / rate, &phi, &pd, &pdd, &d, &dd, &ddd);
      AdMat3 r = ad_quat_to_rot(ad_quat_from_axis_angle(axes[s], phi));
      AdVec3 com = ad_v3_sub(st.joint[s], ad_v3_scale(ad_m3_col(st.R_ground_anat[s], 0), m.body[s].a));
      for (int k = 0; k < 3; k++) {
        AdVec3 b = ad_v3_add(ad_v3_add(ad_m3_mul_v(r, ad_v3_sub(st.marker[s][k], com)), com), d);
        mt->pos[f * 9 + (size_t)(3 * s + k)] = b;
        mt->present[f * 9 + (size_t)(3 * s + k)] = 1;
      }
    }
  AdTrialKinematics *kin = ad_trial_kinematics_new(n, rate);
  AdSmoothOptions so = ad_smooth_default_options();
  AdError err;
  AD_CHECK_MSG(ad_kinematics_raw(kin, &m, &st, mt, &so, &err) == AD_OK, "%s", err.message);
  double eq = 0, eqd = 0, eqdd = 0, epsi = 0;
  for (size_t f = 30; f < n - 30; f++) {
    AD_CHECK(kin->valid[f]);
    for (int s = 0; s < 3; s++) {
      double phi, pd, pdd;
      AdVec3 d, dd, ddd;
      motion(s, f / rate, &phi, &pd, &pdd, &d, &dd, &ddd);
      AdVec3 u = ad_v3_unit(axes[s]);
      AdQuat ef = ad_quat_from_axis_angle(u, phi);
      AdQuat efd = ad_quat_scale(ad_quat(-sin(phi / 2), cos(phi / 2) * u.x, cos(phi / 2) * u.y,
                                         cos(phi / 2) * u.z), pd / 2);
      AdQuat efdd = ad_quat_add(
          ad_quat_scale(ad_quat(-sin(phi / 2), cos(phi / 2) * u.x, cos(phi / 2) * u.y,
                                cos(phi / 2) * u.z), pdd / 2),
          ad_quat_scale(ef, -pd * pd / 4));
      AdQuat ea = ad_quat_from_rot(st.R_ground_anat[s]);
      AdQuat e = ad_quat_mul(ef, ea), ed = ad_quat_mul(efd, ea), edd = ad_quat_mul(efdd, ea);
      AdQuat got = ad_q_eul(kin->q + f * AD_NQ, s);
      double sign = ad_quat_dot(got, e) < 0 ? -1.0 : 1.0;
      AdVec3 com = ad_v3_add(ad_v3_sub(st.joint[s], ad_v3_scale(ad_m3_col(st.R_ground_anat[s], 0),
                                                               m.body[s].a)), d);
      eq = fmax(eq, ad_v3_norm(ad_v3_sub(ad_q_pos(kin->q + f * AD_NQ, s), com)));
      eqd = fmax(eqd, ad_v3_norm(ad_v3_sub(ad_q_pos(kin->qd + f * AD_NQ, s), dd)));
      eqdd = fmax(eqdd, ad_v3_norm(ad_v3_sub(ad_q_pos(kin->qdd + f * AD_NQ, s), ddd)));
      for (int c = 0; c < 4; c++) {
        eq = fmax(eq, fabs(got.e[c] - sign * e.e[c]));
        eqd = fmax(eqd, fabs(kin->qd[f * AD_NQ + (size_t)AD_Q_EUL(s) + (size_t)c] - sign * ed.e[c]));
        eqdd = fmax(eqdd,
                    fabs(kin->qdd[f * AD_NQ + (size_t)AD_Q_EUL(s) + (size_t)c] - sign * edd.e[c]));
      }
      epsi = fmax(epsi, kin->residual_m[f * 3 + (size_t)s]);
    }
  }
  printf("raw path, analytic motion: max error q %.2e, qd %.2e, qdd %.2e; GCV cut-offs %.1f-%.1f Hz\n",
         eq, eqd, eqdd, kin->cutoff_min_hz, kin->cutoff_max_hz);
  AD_CHECK(eq < 1e-6 && eqd < 1e-4 && eqdd < 1e-2);
  AD_CHECK(epsi < 1e-6);
  /* Euler parameters stay on one sign from frame to frame. */
  int flips = 0;
  for (size_t f = 1; f < n; f++)
    for (int s = 0; s < 3; s++)
      flips += ad_quat_dot(ad_q_eul(kin->q + f * AD_NQ, s), ad_q_eul(kin->q + (f - 1) * AD_NQ, s)) < 0;
  AD_CHECK(flips == 0);

  /* A long gap of one forearm marker: its frames are excluded and flagged. */
  for (size_t f = 100; f < 140; f++)
    mt->present[f * 9 + 4] = 0;
  for (size_t f = 200; f < 205; f++) /* a short one is filled */
    mt->present[f * 9 + 7] = 0;
  AD_CHECK_MSG(ad_kinematics_raw(kin, &m, &st, mt, &so, &err) == AD_OK, "%s", err.message);
  int bad = 0;
  for (size_t f = 0; f < n; f++) {
    int expect = !(f >= 100 && f < 140);
    bad += kin->valid[f] != expect;
    if (!kin->valid[f])
      bad += !isnan(kin->q[f * AD_NQ]);
    else
      for (int j = 0; j < AD_NQ; j++)
        bad += !isfinite(kin->qdd[f * AD_NQ + (size_t)j]);
  }
  AD_CHECK(bad == 0);
  AD_CHECK(kin->n_filled == 15);
  /* Every path's counts are of its own run: an output filled before (by
   * the raw path above, then by the other paths) gives the counts of a
   * fresh one. */
  for (size_t f = 300; f < 304; f++) /* every marker, 4 frames */
    for (int j = 0; j < 9; j++)
      mt->present[f * 9 + (size_t)j] = 0;
  AdStatus (*paths[3])(AdTrialKinematics *, const AdModel *, const AdStaticTrial *,
                       const AdMarkerTrial *, const AdSmoothOptions *, AdError *) = {
      ad_kinematics_consistent, ad_kinematics_rts, ad_kinematics_raw};
  for (int k = 0; k < 3; k++) {
    AdTrialKinematics *fresh = ad_trial_kinematics_new(n, rate);
    AD_CHECK(paths[k](fresh, &m, &st, mt, &so, &err) == AD_OK);
    AD_CHECK(paths[k](kin, &m, &st, mt, &so, &err) == AD_OK);
    AD_CHECK_MSG(kin->n_filled == fresh->n_filled, "path %d: %d filled, %d in a fresh output", k,
                 kin->n_filled, fresh->n_filled);
    /* And the same count on every path (kinematics.h): by hand 27 × 4 + 3 × 5 marker samples,
     * whether or not the frames around them are then fitted (here the segments do not move
     * as the model's chain, so most fits fail; the RTS path counted 0 until 2026-12-18). */
    AD_CHECK_MSG(fresh->n_filled == 27 * 4 + 3 * 5, "path %d: %d filled, %d by hand", k,
                 fresh->n_filled, 27 * 4 + 3 * 5);
    ad_trial_kinematics_free(fresh);
  }
  ad_trial_kinematics_free(kin);
  ad_marker_trial_free(mt);
}

/* Each segment turning whole turns about its axis (φ = 2π·0.4·t, three
 * turns in 7.5 s): any canonical Euler parameters of the poses change
 * sign twice a turn; the path must keep them on one sign, so that q and
 * its derivatives (q̇ from the markers) agree with central differences of q. */
static void test_full_turns_keep_sign(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdStaticTrial st = make_static();
  size_t n = 450;
  double rate = 60.0, w = 2.0 * PI * 0.4;
  AdMarkerTrial *mt = ad_marker_trial_new(n, rate);
  for (size_t f = 0; f < n; f++)
    for (int s = 0; s < 3; s++) {
      AdMat3 r = ad_quat_to_rot(ad_quat_from_axis_angle(axes[s], w * (double)f / rate));
      AdVec3 com = ad_v3_sub(st.joint[s], ad_v3_scale(ad_m3_col(st.R_ground_anat[s], 0), m.body[s].a));
      for (int k = 0; k < 3; k++) {
        mt->pos[f * 9 + (size_t)(3 * s + k)] =
            ad_v3_add(ad_m3_mul_v(r, ad_v3_sub(st.marker[s][k], com)), com);
        mt->present[f * 9 + (size_t)(3 * s + k)] = 1;
      }
    }
  AdTrialKinematics *kin = ad_trial_kinematics_new(n, rate);
  AdSmoothOptions so = ad_smooth_default_options();
  AdError err;
  AD_CHECK_MSG(ad_kinematics_raw(kin, &m, &st, mt, &so, &err) == AD_OK, "%s", err.message);
  int flips = 0;
  double efd = 0.0;
  for (size_t f = 1; f + 1 < n; f++)
    for (int s = 0; s < 3; s++) {
      flips += ad_quat_dot(ad_q_eul(kin->q + f * AD_NQ, s),
                           ad_q_eul(kin->q + (f - 1) * AD_NQ, s)) < 0;
      if (f < 30 || f + 30 > n)
        continue;
      AdQuat a = ad_q_eul(kin->q + (f + 1) * AD_NQ, s), b = ad_q_eul(kin->q + (f - 1) * AD_NQ, s);
      AdQuat d = ad_q_eul(kin->qd + f * AD_NQ, s);
      for (int c = 0; c < 4; c++)
        efd = fmax(efd, fabs((a.e[c] - b.e[c]) * rate / 2.0 - d.e[c]));
    }
  AD_CHECK_MSG(flips == 0, "%d sign flips of the Euler parameters", flips);
  /* |ė| = ω/2 ≈ 1.26 /s; central differences err by ~ (ω/2)³h²/6 ≈ 1e-4. */
  AD_CHECK_MSG(efd < 1e-3, "Euler parameter rates differ from central differences by %g", efd);
  ad_trial_kinematics_free(kin);
  ad_marker_trial_free(mt);
}

int main(void)
{
  AD_TEST_RUN(test_analytic_motion);
  AD_TEST_RUN(test_full_turns_keep_sign);
  return ad_test_finish();
}
