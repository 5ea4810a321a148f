/* fit_angles.c — the joint angles fitted to one frame's measured markers
 * (ad_kinematics_fit_frame, ad_kinematics_marker_jacobian) and the
 * angle-smoothing path built on it: per-frame fits, then the angles
 * smoothed and differentiated, then forward kinematics (kinematics.h).
 *
 * Pipeline position: the default path before issue 9 (AD_KIN_ANGLE_
 * SMOOTHING, kept for comparison): between the marker trial and inverse
 * dynamics (eq. 30). Because q comes from forward kinematics of the model,
 * Ψ(q) = 0 holds exactly; the paper notes ≈ 10 % torque differences
 * without this refinement (its §6.5). The default now smooths the markers
 * instead (consistent.c).
 */
#include "armdyn/euler.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/kinematics.h"
#include "armdyn/linalg.h"
#include "armdyn/pose.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NJ = AD_N_JOINT_ANGLES };

/* Marker k of segment s in its body frame (origin at the CoM). */
static AdVec3 marker_body(const AdModel *m, const AdStaticTrial *st, int s, int k)
{
  return ad_v3_add(st->marker_anat[s][k], ad_v3(m->body[s].a, 0, 0));
}

/* Model marker positions for angles th: pred[9]. */
static AdStatus predict(AdVec3 pred[AD_N_DYN_MARKERS], AdFkResult *fk, const AdModel *m,
                        const AdStaticTrial *st, const double th[NJ])
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, th, sizeof js.angle);
  AdStatus status = ad_fk_solve(m, &js, fk, NULL);
  if (status != AD_OK)
    return status;
  for (int s = 0; s < 3; s++)
    for (int k = 0; k < 3; k++)
      pred[3 * s + k] = ad_v3_add(ad_q_pos(fk->q, s), ad_m3_mul_v(fk->R[s], marker_body(m, st, s, k)));
  return AD_OK;
}

/* ∂marker/∂θ_j for all markers: a marker on body s moves with every joint
 * j proximal to it as a point on a body turning about the ground axis a_j
 * through the joint centre P_j, ∂m/∂θ_j = a_j × (m − P_j). The axes are
 * those of the elementary rotations of forward_kinematics.h, in ground,
 * at the pose fk: shoulder −Y, then Rot_Y(−π/2 − θ0) ẑ, then the arm's x;
 * elbow −(arm y), then the forearm's x; wrist −(forearm y), then the
 * hand's z. (The tests check these columns against finite differences of
 * the forward kinematics.) jac: 27 × 7 row-major. */
static const int body_of[NJ] = {0, 0, 0, 1, 1, 2, 2};

static void joint_axes(AdVec3 axis[NJ], AdVec3 centre[NJ], const AdFkResult *fk,
                       const double th[NJ])
{
  double phi = -AD_PI / 2 - th[0];
  axis[0] = ad_v3(0, -1, 0);
  axis[1] = ad_v3(sin(phi), 0, cos(phi));
  axis[2] = ad_m3_col(fk->R[0], 0);
  axis[3] = ad_v3_scale(ad_m3_col(fk->R[0], 1), -1.0);
  axis[4] = ad_m3_col(fk->R[1], 0);
  axis[5] = ad_v3_scale(ad_m3_col(fk->R[1], 1), -1.0);
  axis[6] = ad_m3_col(fk->R[2], 2);
  static const int centre_of[NJ] = {AD_FK_SHOULDER, AD_FK_SHOULDER, AD_FK_SHOULDER, AD_FK_ELBOW,
                                    AD_FK_ELBOW, AD_FK_WRIST, AD_FK_WRIST};
  for (int j = 0; j < NJ; j++)
    centre[j] = fk->point[centre_of[j]];
}

static void jacobian(double jac[27 * NJ], const AdFkResult *fk, const double th[NJ],
                     const AdVec3 pred[AD_N_DYN_MARKERS])
{
  AdVec3 axis[NJ], centre[NJ];
  joint_axes(axis, centre, fk, th);
  for (int i = 0; i < AD_N_DYN_MARKERS; i++) {
    int s = i / 3;
    for (int j = 0; j < NJ; j++) {
      AdVec3 v = body_of[j] <= s ? ad_v3_cross(axis[j], ad_v3_sub(pred[i], centre[j]))
                                 : ad_v3(0, 0, 0);
      jac[(3 * i + 0) * NJ + j] = v.x;
      jac[(3 * i + 1) * NJ + j] = v.y;
      jac[(3 * i + 2) * NJ + j] = v.z;
    }
  }
}

/* The second-order part of the Hessian of ½ Σ |m_i − p_i|²:
 * S_jk = Σ_i (m_i − p_i) · ∂²m_i/∂θ_j∂θ_k. Turning joint k (proximal to or
 * equal to j) turns a_j, P_j and m_i rigidly about a_k, so for k ≤ j
 *   ∂²m/∂θ_k∂θ_j = (a_k × a_j) × (m − P_j) + a_j × (a_k × (m − P_j)).
 * Adding S to JᵀJ makes the step Newton's: quadratic convergence even
 * where the noisy markers leave a direction (the humeral rotation) weakly
 * determined, where Gauss–Newton alone converges only linearly.
 * s_low: lower triangle (j ≥ k), NJ × NJ row-major, added to. */
static void second_order(double s_low[NJ * NJ], const AdFkResult *fk, const double th[NJ],
                         const AdVec3 pred[AD_N_DYN_MARKERS], const AdVec3 pos[AD_N_DYN_MARKERS],
                         const unsigned char present[AD_N_DYN_MARKERS])
{
  AdVec3 axis[NJ], centre[NJ];
  joint_axes(axis, centre, fk, th);
  /* With r = m − P_j and e = m − p: e·((a_k × a_j) × r) = (a_k × a_j)·(r × e)
   * and e·(a_j × (a_k × r)) = a_k·(r × (e × a_j)); the marker sums
   * W_j = Σ r × e and V_j = Σ r × (e × a_j) are taken once per joint. */
  for (int j = 0; j < NJ; j++) {
    AdVec3 wsum = ad_v3(0, 0, 0), vsum = ad_v3(0, 0, 0);
    for (int i = 3 * body_of[j]; i < AD_N_DYN_MARKERS; i++) {
      if (!present[i])
        continue;
      AdVec3 r = ad_v3_sub(pred[i], centre[j]), e = ad_v3_sub(pred[i], pos[i]);
      wsum = ad_v3_add(wsum, ad_v3_cross(r, e));
      vsum = ad_v3_add(vsum, ad_v3_cross(r, ad_v3_cross(e, axis[j])));
    }
    for (int k = 0; k <= j; k++)
      s_low[j * NJ + k] +=
          ad_v3_dot(ad_v3_cross(axis[k], axis[j]), wsum) + ad_v3_dot(axis[k], vsum);
  }
}

AdStatus ad_kinematics_marker_jacobian(double jac[27 * 7], AdVec3 pred[AD_N_DYN_MARKERS],
                                       const AdModel *m, const AdStaticTrial *st,
                                       const double angle[7])
{
  AdFkResult fk;
  AdStatus status = predict(pred, &fk, m, st, angle);
  if (status == AD_OK)
    jacobian(jac, &fk, angle, pred);
  return status;
}

static double cost(const AdVec3 pred[AD_N_DYN_MARKERS], const AdVec3 pos[AD_N_DYN_MARKERS],
                   const unsigned char present[AD_N_DYN_MARKERS])
{
  double c = 0.0;
  for (int i = 0; i < AD_N_DYN_MARKERS; i++)
    if (present[i]) {
      AdVec3 e = ad_v3_sub(pred[i], pos[i]);
      c += ad_v3_dot(e, e);
    }
  return c;
}

AdStatus ad_kinematics_fit_frame(double angle[7], double residual_m[3], const AdModel *m,
                                 const AdStaticTrial *st, const AdVec3 pos[AD_N_DYN_MARKERS],
                                 const unsigned char present[AD_N_DYN_MARKERS])
{
  for (int s = 0; s < 3; s++) {
    int k = present[3 * s] + present[3 * s + 1] + present[3 * s + 2];
    if (k < 3)
      return AD_ERR_BAD_INPUT;
    for (int i = 0; i < 3; i++)
      if (!ad_v3_isfinite(pos[3 * s + i]))
        return AD_ERR_BAD_INPUT;
  }
  double th[NJ], jac[27 * NJ];
  memcpy(th, angle, sizeof th);
  AdVec3 pred[AD_N_DYN_MARKERS];
  AdFkResult fk;
  AdStatus status = predict(pred, &fk, m, st, th);
  if (status != AD_OK)
    return status;
  double c = cost(pred, pos, present), mu = 1e-6;
  int converged = 0;
  for (int it = 0; it < 50 && !converged; it++) {
    jacobian(jac, &fk, th, pred);
    double jtj[NJ * NJ] = {0}, jtr[NJ] = {0};
    second_order(jtj, &fk, th, pred, pos, present);
    for (int i = 0; i < AD_N_DYN_MARKERS; i++) {
      if (!present[i])
        continue;
      AdVec3 e = ad_v3_sub(pos[i], pred[i]);
      double ev[3] = {e.x, e.y, e.z};
      /* A marker moves with the joints proximal to its segment only. */
      int ncol = i < 3 ? 3 : i < 6 ? 5 : NJ;
      for (int r = 0; r < 3; r++) {
        const double *row = jac + (3 * i + r) * NJ;
        for (int a = 0; a < ncol; a++) {
          jtr[a] += row[a] * ev[r];
          for (int b = 0; b <= a; b++)
            jtj[a * NJ + b] += row[a] * row[b];
        }
      }
    }
    /* Levenberg–Marquardt on the Newton matrix: damp until the step lowers
     * the cost (and while the matrix is not positive definite). */
    for (int tries = 0; tries < 12; tries++) {
      double a[NJ * NJ], step[NJ];
      for (int r = 0; r < NJ; r++) {
        for (int q = 0; q <= r; q++)
          a[r * NJ + q] = jtj[r * NJ + q];
        a[r * NJ + r] += mu * (1.0 + jtj[r * NJ + r]);
        step[r] = jtr[r];
      }
      if (ad_la_spd_solve(a, NJ, step, 1) != AD_OK) {
        mu *= 10.0;
        continue;
      }
      double trial[NJ], norm = 0.0;
      for (int r = 0; r < NJ; r++) {
        trial[r] = th[r] + step[r];
        norm = fmax(norm, fabs(step[r]));
      }
      AdVec3 pt[AD_N_DYN_MARKERS];
      AdFkResult fkt;
      if (predict(pt, &fkt, m, st, trial) != AD_OK) {
        mu *= 10.0;
        continue;
      }
      double ct = cost(pt, pos, present);
      if (ct <= c || norm < 1e-12) {
        memcpy(th, trial, sizeof th);
        memcpy(pred, pt, sizeof pred);
        fk = fkt;
        /* Newton converges quadratically: after a step of 1e-5 rad the
         * remaining error is of order 1e-10 rad. */
        converged = norm < 1e-5 || c - ct <= 1e-15 + 1e-12 * c;
        c = ct;
        mu = fmax(mu * 0.1, 1e-9);
        break;
      }
      mu *= 10.0;
      if (tries == 11)
        converged = 1; /* no descent left: at the minimum to rounding */
    }
  }
  if (!converged)
    return AD_ERR_NO_CONVERGE;
  double res[3];
  for (int s = 0; s < 3; s++) {
    double ss = 0.0;
    for (int k = 0; k < 3; k++) {
      AdVec3 e = ad_v3_sub(pred[3 * s + k], pos[3 * s + k]);
      ss += ad_v3_dot(e, e);
    }
    res[s] = sqrt(ss / 3.0);
  }
  if (residual_m)
    memcpy(residual_m, res, sizeof res);
  /* A local minimum far from the markers is a failed fit, not a pose. */
  if (res[0] > AD_KIN_MAX_RESIDUAL_M || res[1] > AD_KIN_MAX_RESIDUAL_M ||
      res[2] > AD_KIN_MAX_RESIDUAL_M)
    return AD_ERR_NO_CONVERGE;
  memcpy(angle, th, sizeof th);
  return AD_OK;
}

/* Starting angles from the segments' SVD poses. */
static int initial_guess(double th[NJ], const AdModel *m, const AdStaticTrial *st,
                         const AdVec3 pos[AD_N_DYN_MARKERS])
{
  AdMat3 R[3];
  for (int s = 0; s < 3; s++) {
    AdRigidFit fit;
    if (ad_pose_rigid_fit(&fit, st->marker[s], pos + 3 * s, NULL, 3, AD_POSE_MIN_SPREAD_M,
                          NULL) != AD_OK)
      return 0;
    R[s] = ad_m3_mul(fit.R, st->R_ground_anat[s]);
  }
  return ad_fk_angles_from_rotations(R, m->alpha, th, NULL, NULL) == AD_OK;
}

AdStatus ad_kinematics_angle_smoothing(AdTrialKinematics *out, const AdModel *m,
                                       const AdStaticTrial *st, const AdMarkerTrial *mt,
                                       const AdSmoothOptions *smooth, AdError *err)
{
  AD_ASSERT(out && m && st && mt && smooth && out->n_frames == mt->n_frames);
  size_t n = mt->n_frames;
  double *ang = malloc(sizeof(double) * n * NJ * 4 + 1);
  unsigned char *fitted = malloc(n * (NJ + 1) + 1);
  AdSmoother *w = ad_smoother_new(n);
  if (!ang || !fitted || !w) {
    free(ang);
    free(fitted);
    ad_smoother_free(w);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
  }
  double *sig = ang + n * NJ, *sd = sig + n * NJ, *sdd = sd + n * NJ;
  unsigned char *valid_sig = fitted + n;
  /* 1. Per-frame fit. */
  double th[NJ] = {0}, th_prev[NJ] = {0};
  int have = 0; /* consecutive fitted frames just before this one (capped at 2) */
  size_t n_fitted = 0;
  for (size_t f = 0; f < n; f++) {
    const AdVec3 *pos = mt->pos + f * AD_N_DYN_MARKERS;
    const unsigned char *pr = mt->present + f * AD_N_DYN_MARKERS;
    fitted[f] = 0;
    double res[3] = {NAN, NAN, NAN};
    int all = 1;
    for (int i = 0; i < AD_N_DYN_MARKERS; i++)
      all &= pr[i] != 0;
    if (all) {
      /* From the previous frame's angles, or (first frame, after a gap, or
       * when that fails) from the SVD poses of the segments. */
      for (int attempt = have ? 0 : 1; attempt < 2 && !fitted[f]; attempt++) {
        double guess[NJ];
        /* Extrapolate the last two fitted frames (fewer iterations). */
        for (int j = 0; j < NJ; j++)
          guess[j] = have >= 2 ? 2.0 * th[j] - th_prev[j] : th[j];
        if (attempt == 1 && !initial_guess(guess, m, st, pos))
          break;
        /* The SVD start's angles lie in (−π, π]: put each on the branch of
         * the last fitted frame, or a joint passing ±180° across a short
         * gap would jump by 2π inside one smoothed run. */
        if (attempt == 1 && n_fitted > 0)
          for (int j = 0; j < NJ; j++)
            guess[j] = th[j] + remainder(guess[j] - th[j], 2.0 * AD_PI);
        if (ad_kinematics_fit_frame(guess, res, m, st, pos, pr) == AD_OK) {
          memcpy(th_prev, th, sizeof th);
          memcpy(th, guess, sizeof th);
          fitted[f] = 1;
          n_fitted++;
        }
      }
      have = fitted[f] ? (have < 2 ? have + 1 : 2) : 0;
    } else {
      have = 0;
    }
    for (int j = 0; j < NJ; j++)
      ang[(size_t)j * n + f] = fitted[f] ? th[j] : 0.0;
    for (int s = 0; s < 3; s++)
      out->residual_m[f * 3 + (size_t)s] = fitted[f] ? res[s] : (double)NAN;
  }
  if (n_fitted == 0) {
    free(ang);
    free(fitted);
    ad_smoother_free(w);
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "no frame has the 9 dynamic markers in a pose the model can fit");
  }
  /* 2. Smooth and differentiate each angle. */
  out->cutoff_min_hz = HUGE_VAL;
  out->cutoff_max_hz = 0.0;
  out->n_filled = 0;
  AdStatus status = AD_OK;
  AdSmoothReport rep[NJ];
  status = ad_smooth_many(w, smooth, mt->rate_hz, n, NJ, ang, fitted, sig, sd, sdd, valid_sig,
                          rep, err);
  if (status != AD_OK) {
    char why[AD_ERROR_MESSAGE_SIZE];
    snprintf(why, sizeof why, "%s", err ? err->message : ad_status_str(status));
    ad_error_set(err, status, "joint angles: %s", why);
  } else {
    for (int j = 0; j < NJ; j++) {
      out->cutoff_min_hz = fmin(out->cutoff_min_hz, rep[j].cutoff_hz);
      out->cutoff_max_hz = fmax(out->cutoff_max_hz, rep[j].cutoff_hz);
      out->n_filled += rep[j].n_filled;
    }
  }
  /* 3. Forward kinematics of the smoothed angles. */
  for (size_t f = 0; f < n && status == AD_OK; f++) {
    out->valid[f] = 0;
    for (int j = 0; j < AD_NQ; j++)
      out->q[f * AD_NQ + (size_t)j] = out->qd[f * AD_NQ + (size_t)j] =
          out->qdd[f * AD_NQ + (size_t)j] = NAN;
    for (int j = 0; j < NJ; j++)
      out->theta[f * NJ + (size_t)j] = out->theta_d[f * NJ + (size_t)j] =
          out->theta_dd[f * NJ + (size_t)j] = NAN;
    if (!valid_sig[f])
      continue;
    AdJointState js;
    for (int j = 0; j < NJ; j++) {
      js.angle[j] = sig[(size_t)j * n + f];
      js.rate[j] = sd[(size_t)j * n + f];
      js.accel[j] = sdd[(size_t)j * n + f];
    }
    AdFkResult fk;
    if (ad_fk_solve(m, &js, &fk, NULL) != AD_OK)
      continue;
    memcpy(out->q + f * AD_NQ, fk.q, sizeof fk.q);
    memcpy(out->qd + f * AD_NQ, fk.qd, sizeof fk.qd);
    memcpy(out->qdd + f * AD_NQ, fk.qdd, sizeof fk.qdd);
    memcpy(out->theta + f * NJ, js.angle, sizeof js.angle);
    memcpy(out->theta_d + f * NJ, js.rate, sizeof js.rate);
    memcpy(out->theta_dd + f * NJ, js.accel, sizeof js.accel);
    out->valid[f] = 1;
  }
  free(ang);
  free(fitted);
  ad_smoother_free(w);
  return status;
}
