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

/* The fit stops when its step is below RTS_FIT_TOL (rad): a tenth of the
 * joint coordinates' noise at 0.5 px (≥ 1e-3 rad), or below RTS_FIT_REL of
 * the fit's own standard deviation (the step's Mahalanobis size, stepᵀ JᵀJ
 * step over the frame's marker variance; issue 9, 2026-12-17: the
 * pronation and wrist angles' noise is 10–100 × RTS_FIT_TOL, so the
 * absolute tolerance alone took a 4th iteration on 3 of 4 frames).
 * Gauss–Newton converges here by a factor of 10–20 per step (measured), so
 * the pose is then within about 1e-5 rad, or 0.01 standard deviations, of
 * the least-squares optimum. Measured on bench-kinematics's trial: 0.1
 * saves 2.4 M of 61 M instructions and moves every output by ≤ 6e-4
 * relative (bench-rts-check; 0.3: 3.6 M, 6e-3). */
#define RTS_FIT_TOL 1e-4
#define RTS_FIT_REL 0.1

/* Two more rules (issue 9, the fourth round of speed, 2026-12-17):
 *  - the chord: after a step below RTS_FIT_CHORD standard deviations and
 *    RTS_FIT_CHORD_RAD (rad, the largest of its 7 coordinates) the next
 *    iterations keep J and the Cholesky factor of JᵀJ (the markers'
 *    positions only, no Jacobian, no factorisation). J changes by about
 *    the step's angle, so the fixed point moves by about that fraction of
 *    the residual's projection. Without the bound in radians a step of
 *    1 σ on a poorly held angle (pronation at 2 px, 2 cm clusters: σ up to
 *    0.2 rad) kept a J far off, and one 10 s trial of
 *    bench-kinematics-matrix went from 1.9 to 31 % on T32z2;
 *  - what is left: the last two steps' ratio ρ (√(dec / dec_prev)) is the
 *    contraction, so the error after a step is about ρ |step|; the fit
 *    stops when that is below RTS_FIT_LEFT standard deviations (0.01
 *    until the eleventh round, what the rule on the step leaves: 0.1 × a
 *    contraction of 0.05–0.1; 0.03 since, 2026-12-18: 2.47 → 2.15
 *    iterations a frame with the 3-fit start below). Against the same
 *    fits run on to 1e-10 of their variance, over bench-kinematics-matrix's
 *    248 000 fits the fits stopped within 0.1 σ (the fit's own metric) in
 *    99.98 % before, 99.93 % after (at most 2.1 σ both; RTS_FIT_LEFT 0.1:
 *    98.1 %, and a stop on any step below 1 σ: 94.4 %, a 2 px T32z2 cell
 *    7.4 → 188 %).
 * Measured: README, "Speed, fourth round"; doc/kinematics.md, eleventh. */
#define RTS_FIT_CHORD 1.0
#define RTS_FIT_CHORD_RAD 0.01
#define RTS_FIT_LEFT 0.03

/* The largest turn of the arm from the trial's mean orientation that has a
 * measurement (rad, 330°): J_l(φ), and with it the information of φ, is
 * singular at 360°. */
#define RTS_MAX_TURN (330.0 * AD_PI / 180.0)

/* Gauss–Newton on the markers mk that are present (pr) from (e1, th); 1
 * when it settles with every segment within AD_KIN_MAX_RESIDUAL_M. a: JᵀJ at the last pose
 * where J was evaluated (full, symmetric; the chord's, below), rss: Σ |residual|² at the
 * last pose (m²). Always inlined into gn_fit's plain and AVX2 versions (wide: the pose's
 * too, kin_pose_markers; without FMA, the same bits; issue 9's ≤ 2 ms). */
static RTS_ALWAYS_INLINE int gn_fit_body(AdQuat *e1, double th[4], double a[KIN_NV * KIN_NV],
                                         double *rss, const AdModel *m, const AdStaticTrial *st,
                                         const AdVec3 mk[AD_N_DYN_MARKERS],
                                         const unsigned char pr[AD_N_DYN_MARKERS], int wide)
{
  double jac[3 * AD_N_DYN_MARKERS * KIN_NV], fac[KIN_NV * KIN_NV];
  int chord = 0; /* 1: J and its factor kept from the last full iteration */
  double dec_prev = 0.0; /* the last step's stepᵀ JᵀJ step (0: none, or scaled down) */
  for (int it = 0; it < 40; it++) {
    KinPose p;
    AdVec3 pred[AD_N_DYN_MARKERS], res[AD_N_DYN_MARKERS];
    double step[KIN_NV], seg[3];
    kin_pose_markers(&p, pred, chord ? NULL : jac, m, st, *e1, th, wide);
    *rss = 0.0;
    int n_pr = 0;
    for (int s = 0; s < 3; s++) {
      double ss = 0.0;
      int np = 0;
      for (int k = 0; k < 3; k++) {
        int i = 3 * s + k;
        if (!pr[i]) { /* a missing marker: no residual, no rows in J */
          res[i] = ad_v3(0, 0, 0);
          if (!chord)
            memset(jac + 3 * i * KIN_NV, 0, sizeof(double) * 3 * KIN_NV);
          continue;
        }
        res[i] = ad_v3_sub(mk[i], pred[i]);
        ss += ad_v3_dot(res[i], res[i]);
        np++;
      }
      seg[s] = sqrt(ss / np);
      *rss += ss;
      n_pr += np;
    }
    if (!chord) {
      jtj(fac, jac);
      KIN_UNROLL
      for (int i = 0; i < KIN_NV; i++)
        KIN_UNROLL
        for (int j = 0; j <= i; j++)
          a[i * KIN_NV + j] = a[j * KIN_NV + i] = fac[i * KIN_NV + j];
      if (!chol7(fac))
        return 0;
    }
    double grad[KIN_NV];
    jt_mul(step, jac, res);
    memcpy(grad, step, sizeof grad);
    chol7_solve(fac, step);
    double norm = 0.0;
    for (int j = 0; j < KIN_NV; j++) /* fmax(norm, |step_j|) without the call (a NaN step_j */
      norm = fabs(step[j]) > norm ? fabs(step[j]) : norm; /* leaves norm, as fmax does) */
    if (!(norm < 1e3))
      return 0;
    double scale = norm > 0.3 ? 0.3 / norm : 1.0;
    *e1 = ad_quat_mul(ad_quat_from_rotvec(ad_v3_scale(ad_v3(step[0], step[1], step[2]), scale)), *e1);
    ad_quat_normalize(e1);
    for (int j = 0; j < 4; j++)
      th[j] += scale * step[3 + j];
    /* The step's size in the fit's own standard deviations: stepᵀ JᵀJ step
     * (= stepᵀ Jᵀ res, the markers' predicted change, m²) over the marker
     * variance rss / dof. */
    double dec = 0.0;
    for (int j = 0; j < KIN_NV; j++)
      dec += step[j] * grad[j];
    double var = *rss / (double)(3 * n_pr - KIN_NV);
    chord = norm < RTS_FIT_CHORD_RAD && dec < RTS_FIT_CHORD * RTS_FIT_CHORD * var;
    /* ρ² = dec / dec_prev: what is left after this step, ρ² dec, below
     * RTS_FIT_LEFT² var. */
    int left = scale == 1.0 && dec_prev > 0.0 && dec < dec_prev &&
               dec * dec < RTS_FIT_LEFT * RTS_FIT_LEFT * var * dec_prev;
    dec_prev = scale == 1.0 ? dec : 0.0;
    if (norm < RTS_FIT_TOL || (scale == 1.0 && dec < RTS_FIT_REL * RTS_FIT_REL * var) || left) {
      /* rss at the pose returned, to first order: the step lowers Σ |res|²
       * by stepᵀ Jᵀ res = dec (exact for a linear model). */
      *rss = *rss > dec ? *rss - dec : 0.0;
      for (int s = 0; s < 3; s++)
        if (seg[s] > AD_KIN_MAX_RESIDUAL_M)
          return 0;
      return 1;
    }
  }
  return 0;
}

#if RTS_AVX2
RTS_TARGET_AVX2 static int gn_fit_avx2(AdQuat *e1, double th[4], double a[KIN_NV * KIN_NV],
                                       double *rss, const AdModel *m, const AdStaticTrial *st,
                                       const AdVec3 mk[AD_N_DYN_MARKERS],
                                       const unsigned char pr[AD_N_DYN_MARKERS])
{
  return gn_fit_body(e1, th, a, rss, m, st, mk, pr, 1);
}
#endif

static int gn_fit(AdQuat *e1, double th[4], double a[KIN_NV * KIN_NV], double *rss,
                  const AdModel *m, const AdStaticTrial *st, const AdVec3 mk[AD_N_DYN_MARKERS],
                  const unsigned char pr[AD_N_DYN_MARKERS])
{
#if RTS_AVX2
  if (rts_avx2())
    return gn_fit_avx2(e1, th, a, rss, m, st, mk, pr);
#endif
  return gn_fit_body(e1, th, a, rss, m, st, mk, pr, 0);
}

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
      ok = gn_fit(&e1, th, jtj_f[f], &rss, m, st, mk, pr);
    }
    if (!ok && all && svd_start(&e1, th, m, st, mk, n_fit ? th_last : NULL, n_fit ? &e_last : NULL))
      ok = gn_fit(&e1, th, jtj_f[f], &rss, m, st, mk, pr);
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
