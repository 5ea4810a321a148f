/* rts_internal.h — private: what the files of the joint-space Kalman /
 * Rauch–Tung–Striebel kinematics (kinematics.h, AD_KIN_RTS) share. Not
 * installed.
 *
 *  - rts_measure.c: per frame, the model fitted to the measured markers
 *    (the pseudo-measurement of the 7 joint coordinates; the fit itself:
 *    rts_fit.c) and its covariance per unit marker variance;
 *  - rts_noise.c: each coordinate's process noise by maximum likelihood
 *    (the scalar filters' likelihoods: rts_loglik.c),
 *    rts_local_noise.c: made to vary over the trial;
 *  - rts_filter_step.c: one frame of the coupled forward filter, and
 *    rts_filter.c: the filter over the trial and the backward pass
 *    (rts_filter.h between the two);
 *  - rts_smoother.c: the whole path and its output.
 *
 * Coordinates z (7): the arm's orientation as the rotation vector φ of
 * R_arm R_ref⁻¹ (ground; R_ref the trial's mean arm orientation), then the
 * 4 elbow and wrist angles of chain.c (rad). State per coordinate, in
 * units of the frame interval dt: (z, ż dt, z̈ dt², …), RTS_B values.
 */
#ifndef ARMDYN_RTS_INTERNAL_H
#define ARMDYN_RTS_INTERNAL_H

#include "kin_internal.h"

#include <math.h>

/* States per coordinate: z and its first RTS_B − 1 derivatives; the
 * process noise drives derivative RTS_B. Measured (issue 9, bench-
 * kinematics-matrix): 3 (white jerk, the quintic spline's model) left the
 * accelerations twice as noisy as the consistent default; 4, 5 and 6 each
 * better; 5 had the fewest losses. The likelihood itself, asked to choose
 * among 3..6, preferred 3 or 4 (it judges the fit of the angles, not of
 * their second derivatives), so the order is fixed. */
#define RTS_B 5
enum { RTS_NZ = KIN_NV, RTS_NX = RTS_B * KIN_NV };

/* RTS_UNROLL_ALL: rts_model's loops unrolled, so that where it is inlined
 * F and Q1 are constants (products by 1 gone; rts_loglik.c and
 * rts_local_noise.c: 2.2 M instructions less on a 10 s trial, the same
 * bits). */
#if defined(__GNUC__)
#define RTS_UNROLL _Pragma("GCC unroll 8")
#define RTS_UNROLL_ALL _Pragma("GCC unroll 16")
#else
#define RTS_UNROLL
#define RTS_UNROLL_ALL
#endif

/* The process model in units of the frame interval: F (transition,
 * F_ij = 1/(j − i)! for j ≥ i) and Q1 (noise covariance per unit spectral
 * density, Q1_ij = 1/((B−1−i)! (B−1−j)! (2B−1−i−j)): the integral over one
 * interval of the products of the transition's last column). */
static inline void rts_model(double F[RTS_B][RTS_B], double Q1[RTS_B][RTS_B])
{
  double fact[2 * RTS_B] = {1.0};
  RTS_UNROLL_ALL
  for (int i = 1; i < 2 * RTS_B; i++)
    fact[i] = fact[i - 1] * i;
  RTS_UNROLL_ALL
  for (int i = 0; i < RTS_B; i++)
    RTS_UNROLL_ALL
    for (int j = 0; j < RTS_B; j++) {
      F[i][j] = j >= i ? 1.0 / fact[j - i] : 0.0;
      Q1[i][j] = 1.0 / (fact[RTS_B - 1 - i] * fact[RTS_B - 1 - j] * (2 * RTS_B - 1 - i - j));
    }
}


/* M ← F M Fᵀ for one RTS_B × RTS_B block (F upper triangular); sym: M is
 * symmetric (only its upper triangle is computed, then mirrored). */
static inline void rts_fmf(double M[RTS_B][RTS_B], double F[RTS_B][RTS_B], int sym)
{
  double A[RTS_B][RTS_B];
  RTS_UNROLL
  for (int a = 0; a < RTS_B; a++)
    RTS_UNROLL
    for (int c = 0; c < RTS_B; c++) {
      double v = M[a][c];
      RTS_UNROLL
      for (int k = a + 1; k < RTS_B; k++)
        v += F[a][k] * M[k][c];
      A[a][c] = v;
    }
  RTS_UNROLL
  for (int a = 0; a < RTS_B; a++)
    RTS_UNROLL
    for (int c = sym ? a : 0; c < RTS_B; c++) {
      double v = A[a][c];
      RTS_UNROLL
      for (int k = c + 1; k < RTS_B; k++)
        v += A[a][k] * F[c][k];
      M[a][c] = v;
      if (sym)
        M[c][a] = v;
    }
}

/* One frame's pseudo-measurement. */
typedef struct {
  int have;                  /* 1: the model fitted (rts_measure: which frames) */
  double z[RTS_NZ];          /* φ (rad, ground), elbow and wrist angles (rad) */
  double r[RTS_NZ * RTS_NZ]; /* covariance of z per unit marker variance, rad²/m²:
                                (Tᵀ JᵀJ T)⁻¹, T = ∂(rotation vector of the step in
                                ground, angles)/∂z */
} RtsMeas;

/* Fits the model to every frame's measured markers (Gauss–Newton, from the
 * previous frame's fit, else the segments' SVD poses); fills z[0..n) and
 * *e_ref, *sigma2 (marker noise variance from the fit residuals, m², 3 per
 * marker present − 7 degrees of freedom per frame). Returns the number of fitted frames, −1
 * when out of memory. */
long rts_measure(RtsMeas *z, AdQuat *e_ref, double *sigma2, const AdModel *m,
                 const AdStaticTrial *st, const AdMarkerTrial *mt);

/* Gauss–Newton on the markers mk that are present (pr) from (e1, th), which
 * it updates (rts_fit.c); 1 when it settles with every segment within
 * AD_KIN_MAX_RESIDUAL_M. a: JᵀJ at the last pose where J was evaluated
 * (full, symmetric), rss: Σ |residual|² at the pose returned (m², to first
 * order). */
int rts_fit(AdQuat *e1, double th[4], double a[KIN_NV * KIN_NV], double *rss, const AdModel *m,
            const AdStaticTrial *st, const AdVec3 mk[AD_N_DYN_MARKERS],
            const unsigned char pr[AD_N_DYN_MARKERS]);

/* Left Jacobian of SO(3) at φ (3 × 3 row-major): Exp(φ + δ) ≈
 * Exp(J_l δ) Exp(φ), and ω = J_l(φ) φ̇ for R = Exp(φ) R_ref. Inline so
 * that the AVX2 versions of its callers (rts_measure.c's pseudo-covariance,
 * rts_smoother.c's to_state) compile it with them (the same bits). */
static inline void rts_left_jacobian(double jl[9], const double phi[3])
{
  double t2 = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2], t = sqrt(t2);
  double a, b; /* (1 − cos θ)/θ², (θ − sin θ)/θ³ */
  if (t < 1e-4) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = (1.0 - cos(t)) / t2;
    b = (t - sin(t)) / (t2 * t);
  }
  const double x = phi[0], y = phi[1], z = phi[2];
  const double k[9] = {0, -z, y, z, 0, -x, -y, x, 0}; /* [φ]× */
  RTS_UNROLL
  for (int i = 0; i < 3; i++)
    RTS_UNROLL
    for (int c = 0; c < 3; c++) /* [φ]×² = φ φᵀ − θ² I */
      jl[3 * i + c] = (i == c ? 1.0 - b * t2 : 0.0) + a * k[3 * i + c] + b * (phi[i] * phi[c]);
}

/* Process noise of each coordinate j (white noise of spectral density
 * q[j] on derivative RTS_B, scaled units) by maximum likelihood over the
 * measured frames, the measurement variance s[j] r_jj with s[j] profiled
 * out (rts_noise.c); fc[j]: the chosen equivalent cut-off (Hz).
 * fixed_fc_hz > 0 skips the search and takes that cut-off. */
void rts_ml_noise(double q[RTS_NZ], double s[RTS_NZ], double fc[RTS_NZ], const RtsMeas *z,
                  size_t n, double sigma2, double rate_hz, double fixed_fc_hz);

/* The profiled log-likelihood ll[g] (−HUGE_VAL when its filter fails) and
 * ŝ sv[g] of m lanes, lane g coordinate jl[g]'s scalar filter with λ lam[g]
 * (rts_loglik.c); p0: the diffuse start's variance of the scaled rate per
 * unit marker variance. Each lane's bits are as alone. */
void rts_loglik_lanes(double *ll, double *sv, const RtsMeas *z, size_t n, const int *jl,
                      const double *lam, int m, double p0);

/* The coupled filter and backward pass over the n frames (rts_filter.c):
 * writes the smoothed state of frames *first..*last (the first and last
 * measured ones; *first = n when none) to xs (RTS_NX per frame, derivative
 * by derivative: xs[f·RTS_NX + a·RTS_NZ + j], scaled units); q: each
 * coordinate's process noise, sc its measurement scale (R = D r D,
 * D = diag(√sc)). Trials longer than seg_frames (rounded up to a multiple
 * of 4 frames) are done in segments of that many frames (RTS_SEG; the
 * results are the same to the bit, the memory bounded). Returns 0 when out
 * of memory. */
int rts_filter_smooth(double *xs, size_t *first, size_t *last, const RtsMeas *z, size_t n,
                      const double q[RTS_NZ], const double sc[RTS_NZ], size_t seg_frames);

/* rts_filter_smooth with a process noise that varies in time: frame f's
 * coordinate j has q[j] qw[f·RTS_NZ + j], the noise of the step from frame
 * f − 1 to f (qw NULL: q throughout, the same bits as rts_filter_smooth). */
int rts_filter_smooth_tv(double *xs, size_t *first, size_t *last, const RtsMeas *z, size_t n,
                         const double q[RTS_NZ], const double *qw, const double sc[RTS_NZ],
                         size_t seg_frames);

/* Per-frame multipliers qw (n × RTS_NZ) of the levels q, ŝ chosen by
 * rts_ml_noise (rts_local_noise.c). Returns 0 when out of memory. */
int rts_local_noise(double *qw, const RtsMeas *z, size_t n, const double q[RTS_NZ],
                    const double s[RTS_NZ], double rate_hz);

/* rts_local_noise's window (± seconds), steps, the bounds of a step's
 * and of the whole multiplier, and its dead zone (a step's ratio within
 * 1/RTS_QW_DEAD..RTS_QW_DEAD is taken as 1). */
#define RTS_LOCAL_HALF_S 0.2
#define RTS_LOCAL_ITERS 3
#define RTS_QW_STEP 10.0
#define RTS_QW_DEAD 3.0
#define RTS_QW_LIM 100.0

/* Segment length of rts_filter_smooth (frames; 4 kB each). */
#define RTS_SEG 1024

/* Diffuse start: variance of the scaled rate and acceleration (ż dt, z̈ dt²)
 * at the first measured frame, rad². */
#define RTS_P0_RATE 1.0

/* Smallest marker noise variance the filter assumes, m² ((10 µm)²). */
#define RTS_MIN_VAR 1e-10

#endif
