/* rts_measure.c — the measurement stage of the joint-space Kalman / RTS
 * kinematics (rts_smoother.c): in every frame whose 9 markers are all
 * measured, or at least 2 of each segment's 3 (then from the previous
 * frame's fit), the model of chain.c is fitted to the measured
 * (unsmoothed) markers, and the fit is expressed in the smoother's
 * coordinates z with its covariance per unit marker variance (a missing
 * marker's rows left out of J).
 *
 * Pipeline position: between the marker trial and the filter
 * (rts_internal.h).
 *
 * Why a pseudo-measurement: with the markers m = p(z) + ε, ε ~ N(0, σ² I)
 * (27 coordinates), linearised at the per-frame least-squares fit ẑ
 * (p(z) ≈ p(ẑ) + J T (z − ẑ)), the Kalman update with the 27 markers and
 * the update with the 7-vector ẑ of covariance σ² (Tᵀ JᵀJ T)⁻¹ give the
 * same posterior to first order (in information form both add
 * Tᵀ JᵀJ T / σ² to the prior's information; the Gauss–Newton fit is the
 * iterated update's measurement part); relinearising at the smoothed state
 * would change only J, by about the noise over the lever arms (1e-2 at
 * 1 mm over 5 cm). J: the 27 × 7 marker Jacobian of chain.c (columns 0–2:
 * small rotations of the arm about the ground axes). T: ∂(ground rotation
 * vector)/∂φ = J_l(φ), the left Jacobian of SO(3) (Barfoot 2017, State
 * Estimation for Robotics, ch. 7), the angles as they are.
 */
#include "kin_lsq.h"
#include "rts_internal.h"
#include "rts_taylor.h"

#include "armdyn/forward_kinematics.h"
#include "armdyn/pose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The largest turn of the arm from the trial's mean orientation that has a
 * measurement (rad, 330°): J_l(φ), and with it the information of φ, is
 * singular at 360°. */
#define RTS_MAX_TURN (330.0 * AD_PI / 180.0)

/* Start from the segments' SVD poses, the angles on the branch of near. */
static int svd_start(AdQuat *e1, double th[4], const AdModel *m, const AdStaticTrial *st,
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
  if (ad_fk_angles_from_rotations(R, m->alpha, ang, NULL, NULL) != AD_OK)
    for (int j = 3; j < AD_N_JOINT_ANGLES; j++)
      ang[j] = 0.0;
  AdQuat e = ad_quat_from_rot(R[0]);
  *e1 = e_near ? ad_quat_continuous(*e_near, e) : e;
  for (int j = 0; j < 4; j++)
    th[j] = near ? near[j] + remainder(ang[3 + j] - near[j], 2.0 * AD_PI) : ang[3 + j];
  return 1;
}

/* The pseudo-measurement's covariance per unit marker variance, r = (Tᵀ A
 * T)⁻¹ with A = JᵀJ at the fit (full, symmetric) and T = diag(J_l(φ), I):
 * 0 when Tᵀ A T is not positive definite. Always inlined into a plain and
 * an AVX2 version (rts_taylor.h; without FMA: the same bits), the loops
 * unrolled, and each unit column's solve started at its 1 (the products
 * with its leading zeros left out: they leave the sums as they are). */
static RTS_ALWAYS_INLINE int pseudo_cov_body(double r[KIN_NV * KIN_NV], const double phi[3],
                                             const double a[KIN_NV * KIN_NV])
{
  /* Information per unit variance in z: Tᵀ (JᵀJ) T, T = diag(J_l, I). */
  double jl[9], info[KIN_NV * KIN_NV];
  rts_left_jacobian(jl, phi);
  KIN_UNROLL
  for (int i = 0; i < KIN_NV; i++) /* the angles' block as it is */
    KIN_UNROLL
    for (int c = 0; c < KIN_NV; c++)
      info[i * KIN_NV + c] = a[i * KIN_NV + c];
  KIN_UNROLL
  for (int i = 0; i < 3; i++) /* J_lᵀ A (rows 0–2) */
    KIN_UNROLL
    for (int c = 0; c < KIN_NV; c++) {
      double v = 0.0;
      KIN_UNROLL
      for (int l = 0; l < 3; l++)
        v += jl[3 * l + i] * a[l * KIN_NV + c];
      info[i * KIN_NV + c] = v;
    }
  KIN_UNROLL
  for (int i = 0; i < KIN_NV; i++) { /* (J_lᵀ A) J_l (columns 0–2), mirrored */
    double v[3];
    KIN_UNROLL
    for (int c = 0; c < 3; c++) {
      v[c] = 0.0;
      KIN_UNROLL
      for (int l = 0; l < 3; l++)
        v[c] += info[i * KIN_NV + l] * jl[3 * l + c];
    }
    for (int c = 0; c < 3; c++)
      info[i * KIN_NV + c] = v[c];
  }
  KIN_UNROLL
  for (int i = 0; i < 3; i++)
    KIN_UNROLL
    for (int c = 3; c < KIN_NV; c++)
      info[c * KIN_NV + i] = info[i * KIN_NV + c];
  /* r = info⁻¹, column by column through the Cholesky factor. */
  if (!chol7(info))
    return 0;
  KIN_UNROLL
  for (int c = 0; c < KIN_NV; c++) {
    double col[KIN_NV] = {0};
    col[c] = 1.0;
    chol7_solve_from(info, col, c);
    KIN_UNROLL
    for (int i = 0; i < KIN_NV; i++)
      r[i * KIN_NV + c] = col[i];
  }
  return 1;
}

#if RTS_AVX2
RTS_TARGET_AVX2 static int pseudo_cov_avx2(double r[KIN_NV * KIN_NV], const double phi[3],
                                           const double a[KIN_NV * KIN_NV])
{
  return pseudo_cov_body(r, phi, a);
}
#endif

static int pseudo_cov(double r[KIN_NV * KIN_NV], const double phi[3],
                      const double a[KIN_NV * KIN_NV])
{
#if RTS_AVX2
  if (rts_avx2())
    return pseudo_cov_avx2(r, phi, a);
#endif
  return pseudo_cov_body(r, phi, a);
}

long rts_measure(RtsMeas *z, AdQuat *e_ref, double *sigma2, const AdModel *m,
                 const AdStaticTrial *st, const AdMarkerTrial *mt)
{
  size_t n = mt->n_frames;
  AdQuat *e = malloc(sizeof *e * (n + 1));
  double(*jtj_f)[KIN_NV * KIN_NV] = malloc(sizeof *jtj_f * (n + 1));
  if (!e || !jtj_f) {
    free(e);
    free(jtj_f);
    return -1;
  }
  AdQuat e1 = ad_quat_identity(), e_last = e1, e_prev = e1, e_prev2 = e1, sum = ad_quat(0, 0, 0, 0);
  double th[4] = {0}, th_last[4] = {0}, th_prev[4] = {0}, th_prev2[4] = {0}, rss_sum = 0.0;
  long dof = 0; /* of the residuals: 3 per marker present − 7 per frame */
  long n_fit = 0;
  int run = 0; /* consecutive fitted frames before this one */
  for (size_t f = 0; f < n; f++) {
    z[f].have = 0;
    const unsigned char *pr = mt->present + f * AD_N_DYN_MARKERS;
    const AdVec3 *mk = mt->pos + f * AD_N_DYN_MARKERS;
    /* A frame with markers missing is fitted to those present when every
     * segment still has 2 of its 3 (its rotation about their line is then
     * held by the joint centre), from the previous frame's fit only (the
     * SVD start needs all 3). */
    int all = 1, enough = 1, n_present = 0;
    for (int s = 0; s < 3; s++) {
      int np = (pr[3 * s] != 0) + (pr[3 * s + 1] != 0) + (pr[3 * s + 2] != 0);
      all &= np == 3;
      enough &= np >= 2;
      n_present += np;
    }
    if (!enough || (!all && !run)) {
      run = 0;
      continue;
    }
    double rss = 0.0;
    int ok = 0;
    if (run) {
      if (run > 2) {
        /* The least-squares line through the last 3 fits, at this frame:
         * (4 x₀ + x₋₁ − 2 x₋₂) / 3, the quaternions (on one sign) the same
         * way, normalised. Its noise is 21/9 ≈ 2.33 σ² against the line through
         * the last 2 fits' 5 σ² (σ²: one fit's), so the first step is
         * shorter: 2.71 → 2.47 iterations a frame on bench-kinematics's
         * trial (issue 9, eleventh round: doc/kinematics.md). */
        for (int k = 0; k < 4; k++)
          e1.e[k] = (4.0 * e_last.e[k] + e_prev.e[k] - 2.0 * e_prev2.e[k]) / 3.0;
        for (int j = 0; j < 4; j++)
          th[j] = (4.0 * th_last[j] + th_prev[j] - 2.0 * th_prev2[j]) / 3.0;
      } else {
        /* The pose extrapolated linearly: the arm turned again by its last
         * step (ground), the angles by theirs. */
        e1 = run > 1 ? ad_quat_mul(ad_quat_mul(e_last, ad_quat_conj(e_prev)), e_last) : e_last;
        for (int j = 0; j < 4; j++)
          th[j] = run > 1 ? 2.0 * th_last[j] - th_prev[j] : th_last[j];
      }
      ad_quat_normalize(&e1);
      ok = rts_fit(&e1, th, jtj_f[f], &rss, m, st, mk, pr);
    }
    if (!ok && all && svd_start(&e1, th, m, st, mk, n_fit ? th_last : NULL, n_fit ? &e_last : NULL))
      ok = rts_fit(&e1, th, jtj_f[f], &rss, m, st, mk, pr);
    if (!ok) {
      run = 0;
      continue;
    }
    if (n_fit) {
      e1 = ad_quat_continuous(e_last, e1);
      /* The angles unwrapped to the last fit's: each is a revolute joint's, so θ and θ ± 2π
       * are the same pose, and a fit that lands a turn away (a restart from the SVD pose, or
       * a poorly held forearm at 2 px with 2 cm clusters: 3 of 288 such 10 s trials) would
       * be a 2π step to the filter (errors of 340–680 % of range, issue 9). */
      for (int j = 0; j < 4; j++)
        th[j] += 2.0 * AD_PI * nearbyint((th_last[j] - th[j]) / (2.0 * AD_PI));
    }
    memcpy(th_prev2, th_prev, sizeof th);
    memcpy(th_prev, th_last, sizeof th);
    memcpy(th_last, th, sizeof th);
    e_prev2 = e_prev;
    e_prev = e_last;
    e_last = e1;
    run++;
    n_fit++;
    e[f] = e1;
    z[f].have = 1;
    memcpy(z[f].z + 3, th, sizeof th);
    rss_sum += rss;
    dof += 3 * n_present - KIN_NV;
    AdQuat a = ad_quat_continuous(sum.e[0] != 0.0 || sum.e[1] != 0.0 || sum.e[2] != 0.0 ||
                                          sum.e[3] != 0.0 ? sum : e1, e1);
    for (int k = 0; k < 4; k++)
      sum.e[k] += a.e[k];
  }
  *sigma2 = dof > 0 ? rss_sum / (double)dof : 0.0;
  if (n_fit) {
    ad_quat_normalize(&sum); /* the chordal mean of the arm's orientations */
    *e_ref = sum;
  } else {
    *e_ref = ad_quat_identity();
  }
  AdQuat ref_c = ad_quat_conj(*e_ref);
  for (size_t f = 0; f < n; f++) {
    if (!z[f].have)
      continue;
    /* The rotation vector of the step from the reference, unwrapped: the
     * e[f] are on one sign from frame to frame, so the step's quaternion
     * is too, and its angle 2 atan2(|ê|, e0) runs on continuously past
     * 180° (where the shorter-way logarithm would jump by 2π) up to 360°,
     * where J_l is singular; frames more than RTS_MAX_TURN from the
     * reference have no measurement. */
    AdQuat d = ad_quat_mul(e[f], ref_c);
    double sn = sqrt(d.e[1] * d.e[1] + d.e[2] * d.e[2] + d.e[3] * d.e[3]);
    double ang = 2.0 * atan2(sn, d.e[0]), k = sn > 0.0 ? ang / sn : 2.0;
    if (ang > RTS_MAX_TURN) {
      z[f].have = 0;
      n_fit--;
      continue;
    }
    z[f].z[0] = k * d.e[1], z[f].z[1] = k * d.e[2], z[f].z[2] = k * d.e[3];
    if (!pseudo_cov(z[f].r, z[f].z, jtj_f[f]))
      z[f].have = 0;
  }
  free(e);
  free(jtj_f);
  return n_fit;
}
