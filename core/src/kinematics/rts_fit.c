/* rts_fit.c — one frame's fit of the joint-space Kalman / RTS kinematics'
 * measurement stage (rts_measure.c): Gauss–Newton on the frame's measured
 * markers from a start pose, with its stopping rules (the step, the step in
 * the fit's own standard deviations, the chord, what is left). Split from
 * rts_measure.c (issue 9, 2026-12-18) with no change to the code: the same
 * bits.
 *
 * Pipeline position: inside rts_measure, once or twice a frame (from the
 * extrapolated pose, else from the segments' SVD poses).
 */
#include "kin_lsq.h"
#include "rts_internal.h"
#include "rts_taylor.h"

#include <math.h>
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

/* Gauss–Newton on the markers mk that are present (pr) from (e1, th); 1
 * when it settles with every segment within AD_KIN_MAX_RESIDUAL_M. a: JᵀJ at the last pose
 * where J was evaluated (full, symmetric; the chord's, below), rss: Σ |residual|² at the
 * last pose (m²). Always inlined into rts_fit's plain and AVX2 versions (wide: the pose's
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

int rts_fit(AdQuat *e1, double th[4], double a[KIN_NV * KIN_NV], double *rss, const AdModel *m,
            const AdStaticTrial *st, const AdVec3 mk[AD_N_DYN_MARKERS],
            const unsigned char pr[AD_N_DYN_MARKERS])
{
#if RTS_AVX2
  if (rts_avx2())
    return gn_fit_avx2(e1, th, a, rss, m, st, mk, pr);
#endif
  return gn_fit_body(e1, th, a, rss, m, st, mk, pr, 0);
}
