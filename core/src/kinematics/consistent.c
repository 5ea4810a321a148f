/* consistent.c — the consistent kinematics (kinematics.h; the default until
 * 2026-12-17, now rts_smoother.c's): the markers are
 * smoothed first (marker_smoothing.c, GCV), then in every frame the model
 * is fitted to the smoothed markers and their velocities and accelerations
 * are projected into joint space, so q, q̇, q̈ satisfy the 14 constraints
 * (DESIGN §3, beyond the paper a) and carry what the markers carry.
 *
 * Pipeline position: between the marker trial and inverse dynamics (eq.
 * 30), `--kinematics consistent`.
 *
 * Per frame, in the coordinates of chain.c (the arm's orientation, no
 * gimbal lock, and the 4 elbow and wrist angles):
 *  1. pose: Gauss–Newton on Σ |p_i(pose) − m_i|² over the 9 smoothed
 *     markers, started from the last three fitted poses extrapolated (or
 *     the last one advanced by its velocity and acceleration; the first
 *     frame, and the first after a gap, from the segments' SVD poses);
 *  2. velocity: J v = ṁ in the least-squares sense, J the 27 × 7 marker
 *     Jacobian (v: the arm's angular velocity and the 4 angle rates);
 *  3. acceleration: J v̇ = m̈ − J̇ v (J̇ v is the markers' acceleration at
 *     v̇ = 0), least squares weighted by each coordinate's cut-off⁻⁴
 *     (below: its smoothed acceleration's noise grows as fc⁵, the signal
 *     its smoothing loses grows as fc falls);
 *  4. pronation once more, in joint space (pronation.c): fitted alone to
 *     the measured forearm and hand markers and smoothed as a signal of
 *     its own;
 *  5. q, q̇, q̈ along the chain; the Cardan shoulder angles (reported
 *     angles) from the arm's orientation (chain_output.c).
 * Steps 1–3 run frame by frame, step 4 over the trial, step 5 frame by
 * frame again.
 * Why (issue 9): smoothing the fitted joint angles instead (the path of
 * fit_angles.c), GCV per angle chose cut-offs from each angle's own noise;
 * where the Cardan angles of a motion are not as smooth as its markers (a
 * shoulder moving in a plane that mixes flexion and rotation) that lost
 * signal the markers keep, and at 90° of abduction the Cardan angles
 * themselves break down.
 */
#include "kin_internal.h"
#include "kin_lsq.h"

#include "armdyn/forward_kinematics.h"
#include "armdyn/pose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Fitted state of one frame. */
typedef struct {
  AdQuat e1;
  double th[4];
  KinPose pose;
  double jac[3 * AD_N_DYN_MARKERS * KIN_NV];
  double fac[KIN_NV * KIN_NV]; /* Cholesky factor of JᵀJ at the pose */
  AdVec3 pred[AD_N_DYN_MARKERS];
} Fit;

/* The model markers at the pose in fit and, with_jac, their Jacobian and
 * the Cholesky factor of JᵀJ there (0 when it is not positive definite);
 * step = (JᵀJ)⁻¹ Jᵀ (mk − pred) with the Jacobian and factor held in fit;
 * seg: each segment's RMS residual. */
static int eval_pose(Fit *fit, double step[KIN_NV], double seg[3], int with_jac,
                     const AdModel *m, const AdStaticTrial *st, const AdVec3 mk[AD_N_DYN_MARKERS])
{
  kin_pose(&fit->pose, m, fit->e1, fit->th);
  kin_markers(fit->pred, with_jac ? fit->jac : NULL, &fit->pose, m, st);
  AdVec3 res[AD_N_DYN_MARKERS];
  for (int s = 0; s < 3; s++) {
    double ss = 0.0;
    for (int k = 0; k < 3; k++) {
      res[3 * s + k] = ad_v3_sub(mk[3 * s + k], fit->pred[3 * s + k]);
      ss += ad_v3_dot(res[3 * s + k], res[3 * s + k]);
    }
    seg[s] = sqrt(ss / 3.0);
  }
  if (with_jac) {
    jtj(fit->fac, fit->jac);
    if (!chol7(fit->fac))
      return 0;
  }
  jt_mul(step, fit->jac, res);
  chol7_solve(fit->fac, step);
  return 1;
}

/* Gauss–Newton from the state in fit; 1 when it settles within the
 * residual bound. Steps are limited to 0.3 rad (a trust region for starts
 * far from the minimum). (Tried for issue 9: a first step with the
 * previous frame's Jacobian, without a new one, made the fit slower —
 * again in round 3: 6 % more instructions; accepting a first step below
 * 3 mrad, or chord steps with the Jacobian kept after one, saved one
 * evaluation per frame (10 % of the analysis) but left the projections'
 * Jacobian up to 3 mrad from the final pose: the noise-free conformance
 * trial's torques 0.0002 → 0.017 % of range.) */
static int fit_pose(Fit *fit, const AdModel *m, const AdStaticTrial *st,
                    const AdVec3 mk[AD_N_DYN_MARKERS])
{
  for (int it = 0; it < 40; it++) {
    double step[KIN_NV], seg[3];
    if (!eval_pose(fit, step, seg, 1, m, st, mk))
      return 0;
    double norm = 0.0; /* fmax's result (a NaN step left out), without its call */
    for (int j = 0; j < KIN_NV; j++)
      norm = fabs(step[j]) > norm ? fabs(step[j]) : norm;
    if (!(norm < 1e3))
      return 0;
    /* Gauss–Newton converges linearly at about the ratio of the residuals
     * to the lever arms (≤ 1e-2 here): after a step below 1e-4 rad the
     * pose is within ~1e-6 rad, and the Jacobian of the pose before that
     * last step (kept for the projections) within 1e-4 of its value — a
     * relative error below 1e-4 in the projected velocities (typically
     * 1e-5). Issue 9: 1e-5 took a third iteration per frame; the matrix's
     * errors change by at most 0.01 % of range. */
    int last = norm < 1e-4;
    if (last)
      for (int s = 0; s < 3; s++)
        if (seg[s] > AD_KIN_MAX_RESIDUAL_M)
          return 0;
    double scale = norm > 0.3 ? 0.3 / norm : 1.0;
    fit->e1 = ad_quat_mul(ad_quat_from_rotvec(ad_v3_scale(ad_v3(step[0], step[1], step[2]), scale)),
                          fit->e1);
    ad_quat_normalize(&fit->e1);
    for (int j = 0; j < 4; j++)
      fit->th[j] += scale * step[3 + j];
    if (last)
      return 1;
  }
  return 0;
}

/* Starting pose from the segments' SVD poses (angles on the branch of
 * `near` when given). */
static int svd_start(Fit *fit, const AdModel *m, const AdStaticTrial *st,
                     const AdVec3 mk[AD_N_DYN_MARKERS], const double *near, const AdQuat *e_near)
{
  AdMat3 R[3];
  for (int s = 0; s < 3; s++) {
    AdRigidFit rf;
    if (ad_pose_rigid_fit(&rf, st->marker[s], mk + 3 * s, NULL, 3, AD_POSE_MIN_SPREAD_M, NULL) !=
        AD_OK)
      return 0;
    R[s] = ad_m3_mul(rf.R, st->R_ground_anat[s]);
  }
  double ang[AD_N_JOINT_ANGLES];
  AdQuat e1 = ad_quat_from_rot(R[0]);
  /* The arm's own orientation does not need the Cardan angles; the elbow
   * and wrist angles do (the shoulder's gimbal lock only spoils 0–2). */
  if (ad_fk_angles_from_rotations(R, m->alpha, ang, NULL, NULL) != AD_OK)
    for (int j = 3; j < AD_N_JOINT_ANGLES; j++)
      ang[j] = 0.0;
  fit->e1 = e_near ? ad_quat_continuous(*e_near, e1) : e1;
  for (int j = 0; j < 4; j++)
    fit->th[j] = near ? near[j] + remainder(ang[3 + j] - near[j], 2.0 * AD_PI) : ang[3 + j];
  return 1;
}

AdStatus ad_kinematics_consistent(AdTrialKinematics *out, const AdModel *m,
                                  const AdStaticTrial *st, const AdMarkerTrial *mt,
                                  const AdSmoothOptions *smooth, AdError *err)
{
  AD_ASSERT(out && m && st && mt && smooth && out->n_frames == mt->n_frames);
  size_t n = mt->n_frames;
  KinState *x = malloc(sizeof *x * (n + 1));
  unsigned char *ok = calloc(2 * n + 1, 1), *have_turns = ok + n;
  KinTurns *turns = malloc(sizeof *turns * (n + 1));
  if (!x || !ok || !turns) {
    free(x);
    free(ok);
    free(turns);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
  }
  KinMarkers km;
  AdStatus status = kin_smooth_markers(&km, out, mt, smooth, err);
  if (status != AD_OK) {
    free(x);
    free(ok);
    free(turns);
    return status;
  }
  /* Acceleration weights (step 3), scaled to at most 1. */
  double wacc[3 * AD_N_DYN_MARKERS], fc_lo = HUGE_VAL;
  for (int r = 0; r < 3 * AD_N_DYN_MARKERS; r++)
    if (km.fc[r] > 0.0)
      fc_lo = fmin(fc_lo, km.fc[r]);
  for (int r = 0; r < 3 * AD_N_DYN_MARKERS; r++)
    wacc[r] = km.fc[r] > 0.0 && fc_lo < HUGE_VAL ? pow(fc_lo / km.fc[r], 4.0) : 1.0;
  /* Why fc⁻⁴ and not fc⁻⁵, the inverse of the noise variance alone (issue 9,
   * bench-kinematics-matrix --means, 16 draws per condition): a marker
   * coordinate that hardly moves gets a GCV cut-off down to 0.5 Hz, and
   * with fc⁻⁵ almost all the weight, though its heavily smoothed
   * acceleration has lost signal; on the 2 s forward reach shoulder
   * flexion then lost to raw in every noise model (3 mm: 4.36 % against
   * 3.24 %; fc⁻⁴ 3.43 %, fc⁻³ 2.83 %). fc⁻⁴ leaves 1 loss to raw on the
   * means instead of 13 (components of ≥ 0.5 N·m range) and no worst
   * mean worse by more than 0.02; fc⁻³ also widened the uncertainty
   * bands of the random motions past 98 % coverage (core-unc-coverage). */
  double dt = 1.0 / mt->rate_hz;
  Fit fit;
  memset(&fit, 0, sizeof fit);
  fit.e1 = ad_quat_identity();
  double v[KIN_NV] = {0}, vd[KIN_NV] = {0};
  int have = 0; /* consecutive fitted frames just before this one (capped at 3) */
  size_t n_fitted = 0;
  /* Steps 1–3 on the smoothed markers. */
  /* (A frame's output is written once, by step 5: cleared there when it
   * was not fitted.) */
  for (size_t f = 0; f < n; f++) {
    AdVec3 mk[AD_N_DYN_MARKERS], mv[AD_N_DYN_MARKERS], ma[AD_N_DYN_MARKERS];
    int valid = 1;
    for (int i = 0; i < AD_N_DYN_MARKERS && valid; i++) {
      size_t r = (size_t)(3 * i) * n + f;
      valid = km.valid[r] && km.valid[r + n] && km.valid[r + 2 * n];
      mk[i] = ad_v3(km.pos[r], km.pos[r + n], km.pos[r + 2 * n]);
      mv[i] = ad_v3(km.vel[r], km.vel[r + n], km.vel[r + 2 * n]);
      ma[i] = ad_v3(km.acc[r], km.acc[r + n], km.acc[r + 2 * n]);
    }
    int fitted = 0;
    if (valid) {
      Fit start = fit;
      if (have >= 3) {
        /* Extrapolate the last three fitted poses (second differences,
         * the arm's orientation by its increments). Within ~1e-3 rad: the
         * smoothed noise left in the markers has a large jerk. */
        const KinState *a = &x[f - 1], *b = &x[f - 2], *c = &x[f - 3];
        AdVec3 d1 = ad_quat_log(ad_quat_mul(a->e1, ad_quat_conj(b->e1)));
        AdVec3 d2 = ad_quat_log(ad_quat_mul(b->e1, ad_quat_conj(c->e1)));
        fit.e1 = ad_quat_mul(ad_quat_from_rotvec(ad_v3_sub(ad_v3_scale(d1, 2.0), d2)), a->e1);
        ad_quat_normalize(&fit.e1);
        for (int j = 0; j < 4; j++)
          fit.th[j] = 3.0 * a->th[j] - 3.0 * b->th[j] + c->th[j];
      } else if (have) {
        /* Advance the last pose by its velocity and acceleration. */
        double adv[KIN_NV];
        for (int j = 0; j < KIN_NV; j++)
          adv[j] = v[j] * dt + 0.5 * vd[j] * dt * dt;
        fit.e1 = ad_quat_mul(ad_quat_from_rotvec(ad_v3(adv[0], adv[1], adv[2])), fit.e1);
        ad_quat_normalize(&fit.e1);
        for (int j = 0; j < 4; j++)
          fit.th[j] += adv[3 + j];
      }
      if (have)
        fitted = fit_pose(&fit, m, st, mk);
      if (!fitted && svd_start(&fit, m, st, mk, n_fitted ? start.th : NULL,
                               n_fitted ? &start.e1 : NULL))
        fitted = fit_pose(&fit, m, st, mk);
      if (!fitted && n_fitted)
        fit = start;
    }
    have = fitted ? (have < 3 ? have + 1 : 3) : 0;
    if (!fitted)
      continue;
    n_fitted++;
    /* Velocity and acceleration: least squares with the factor of JᵀJ. */
    jt_mul(v, fit.jac, mv);
    chol7_solve(fit.fac, v);
    KinMotion mo;
    AdVec3 bias_v[AD_N_DYN_MARKERS], bias_a[AD_N_DYN_MARKERS];
    double zero[KIN_NV] = {0};
    kin_motion(&mo, bias_v, bias_a, fit.pred, NULL, NULL, NULL, &fit.pose, m, st, v, zero);
    for (int i = 0; i < AD_N_DYN_MARKERS; i++)
      bias_a[i] = ad_v3_sub(ma[i], bias_a[i]);
    /* Weighted (step 3): coordinate r's smoothed acceleration carries
     * noise of variance ∝ σ² fc_r⁵ (white noise through a low-pass at its
     * GCV cut-off, differentiated twice), so its weight is fc_r⁻⁴ (not
     * fc_r⁻⁵: the lowest cut-offs also lose signal, see wacc above);
     * equal weights let the fastest, noisiest markers' acceleration noise
     * into the whole chain (issue 9: shoulder flexion lost to raw). */
    double awt[KIN_NV * KIN_NV];
    jtwj(awt, vd, fit.jac, wacc, bias_a);
    if (chol7(awt)) {
      chol7_solve(awt, vd);
    } else {
      jt_mul(vd, fit.jac, bias_a);
      chol7_solve(fit.fac, vd);
    }
    x[f].e1 = fit.e1;
    memcpy(x[f].th, fit.th, sizeof fit.th);
    memcpy(x[f].v, v, sizeof v);
    memcpy(x[f].vd, vd, sizeof vd);
    ok[f] = 1;
  }
  if (n_fitted == 0) {
    for (size_t f = 0; f < n; f++)
      kin_clear_frame(out, f);
    kin_markers_free(&km);
    free(x);
    free(ok);
    free(turns);
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "no frame has the 9 dynamic markers in a pose the model can fit");
  }
  kin_pronation_pass(x, ok, turns, have_turns, out, m, st, mt, smooth, km.w);
  kin_markers_free(&km);
  double prev_ang[3] = {0};
  int have_ang = 0;
  for (size_t f = 0; f < n; f++)
    if (ok[f])
      kin_emit_frame_turns(out, f, &x[f], have_turns[f] ? &turns[f] : NULL, prev_ang, &have_ang,
                           m, st, mt);
    else
      kin_clear_frame(out, f);
  free(x);
  free(ok);
  free(turns);
  return AD_OK;
}
