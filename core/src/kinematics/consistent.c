/* consistent.c — constraint-consistent kinematics: joint angles fitted to
 * the markers per frame, smoothed and differentiated, then forward
 * kinematics (kinematics.h; DESIGN §3 "beyond the paper" a).
 *
 * Pipeline position: the default path between the marker trial and
 * inverse dynamics (eq. 30). Because q comes from forward kinematics of
 * the model, Ψ(q) = 0 holds exactly; the paper notes ≈ 10 % torque
 * differences without this refinement (its §6.5).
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

/* ∂marker/∂θ_j for all markers: forward kinematics with a unit rate on
 * joint j gives every body point's velocity. jac: 27 × 7 row-major. */
static AdStatus jacobian(double jac[27 * NJ], const AdModel *m, const AdStaticTrial *st,
                         const double th[NJ])
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, th, sizeof js.angle);
  for (int j = 0; j < NJ; j++) {
    for (int i = 0; i < NJ; i++)
      js.rate[i] = i == j;
    AdFkResult fk;
    AdStatus status = ad_fk_solve(m, &js, &fk, NULL);
    if (status != AD_OK)
      return status;
    for (int s = 0; s < 3; s++) {
      AdVec3 w = ad_m3_mul_v(fk.R[s], fk.omega[s]);
      AdVec3 vc = ad_q_pos(fk.qd, s);
      for (int k = 0; k < 3; k++) {
        AdVec3 v = ad_v3_add(vc, ad_v3_cross(w, ad_m3_mul_v(fk.R[s], marker_body(m, st, s, k))));
        int row = 3 * (3 * s + k);
        jac[(row + 0) * NJ + j] = v.x;
        jac[(row + 1) * NJ + j] = v.y;
        jac[(row + 2) * NJ + j] = v.z;
      }
    }
  }
  return AD_OK;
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
  for (int it = 0; it < 30 && !converged; it++) {
    status = jacobian(jac, m, st, th);
    if (status != AD_OK)
      return status;
    double jtj[NJ * NJ] = {0}, jtr[NJ] = {0};
    for (int i = 0; i < AD_N_DYN_MARKERS; i++) {
      if (!present[i])
        continue;
      AdVec3 e = ad_v3_sub(pos[i], pred[i]);
      double ev[3] = {e.x, e.y, e.z};
      for (int r = 0; r < 3; r++) {
        const double *row = jac + (3 * i + r) * NJ;
        for (int a = 0; a < NJ; a++) {
          jtr[a] += row[a] * ev[r];
          for (int b = 0; b <= a; b++)
            jtj[a * NJ + b] += row[a] * row[b];
        }
      }
    }
    /* Levenberg–Marquardt: damp until the step lowers the cost. */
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
        converged = norm < 1e-9 || c - ct < 1e-14 * (1.0 + c);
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
  memcpy(angle, th, sizeof th);
  if (residual_m)
    for (int s = 0; s < 3; s++) {
      double ss = 0.0;
      for (int k = 0; k < 3; k++) {
        AdVec3 e = ad_v3_sub(pred[3 * s + k], pos[3 * s + k]);
        ss += ad_v3_dot(e, e);
      }
      residual_m[s] = sqrt(ss / 3.0);
    }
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

AdStatus ad_kinematics_consistent(AdTrialKinematics *out, const AdModel *m,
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
  double th[NJ] = {0};
  int have = 0;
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
      double guess[NJ];
      memcpy(guess, th, sizeof guess);
      if (!have && !initial_guess(guess, m, st, pos))
        all = 0;
      if (all && ad_kinematics_fit_frame(guess, res, m, st, pos, pr) == AD_OK) {
        memcpy(th, guess, sizeof th);
        fitted[f] = 1;
        have = 1;
        n_fitted++;
      } else {
        have = 0; /* restart from the SVD poses after a failure */
      }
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
  for (int j = 0; j < NJ && status == AD_OK; j++) {
    AdSmoothReport rep;
    status = ad_smooth(w, smooth, mt->rate_hz, n, ang + (size_t)j * n, fitted,
                       sig + (size_t)j * n, sd + (size_t)j * n, sdd + (size_t)j * n,
                       j == 0 ? valid_sig : NULL, &rep, err);
    if (status != AD_OK) {
      char why[AD_ERROR_MESSAGE_SIZE];
      snprintf(why, sizeof why, "%s", err ? err->message : ad_status_str(status));
      ad_error_set(err, status, "%s angle: %s", ad_fk_angle_name(j), why);
      break;
    }
    out->cutoff_min_hz = fmin(out->cutoff_min_hz, rep.cutoff_hz);
    out->cutoff_max_hz = fmax(out->cutoff_max_hz, rep.cutoff_hz);
    out->n_filled += rep.n_filled;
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
