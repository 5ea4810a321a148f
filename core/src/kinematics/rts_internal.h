/* rts_internal.h — private: what the files of the joint-space Kalman /
 * Rauch–Tung–Striebel kinematics (kinematics.h, AD_KIN_RTS) share. Not
 * installed.
 *
 *  - rts_measure.c: per frame, the model fitted to the measured markers
 *    (the pseudo-measurement of the 7 joint coordinates) and its
 *    covariance per unit marker variance;
 *  - rts_noise.c: each coordinate's process noise by maximum likelihood;
 *  - rts_smoother.c: the coupled forward filter, the backward pass and the
 *    output.
 *
 * Coordinates z (7): the arm's orientation as the rotation vector φ of
 * R_arm R_ref⁻¹ (ground; R_ref the trial's mean arm orientation), then the
 * 4 elbow and wrist angles of chain.c (rad). State per coordinate, in
 * units of the frame interval dt: (z, ż dt, z̈ dt²).
 */
#ifndef ARMDYN_RTS_INTERNAL_H
#define ARMDYN_RTS_INTERNAL_H

#include "kin_internal.h"

/* States per coordinate: z and its first b − 1 derivatives; the process
 * noise drives derivative b (b = 3: white jerk, the quintic spline's
 * model). b is chosen per trial from RTS_BMIN..RTS_BMAX by the likelihood
 * (rts_noise.c). */
enum { RTS_NZ = KIN_NV, RTS_BMIN = 5, RTS_BMAX = 5, RTS_NXMAX = RTS_BMAX * KIN_NV };

/* The process model of order b in units of the frame interval: F
 * (transition, F_ij = 1/(j − i)! for j ≥ i) and Q1 (noise covariance per
 * unit spectral density, Q1_ij = 1/((b−1−i)! (b−1−j)! (2b−1−i−j)): the
 * integral over one interval of the products of the transition's last
 * column). */
static inline void rts_model(double F[RTS_BMAX][RTS_BMAX], double Q1[RTS_BMAX][RTS_BMAX], int b)
{
  double fact[2 * RTS_BMAX] = {1.0};
  for (int i = 1; i < 2 * RTS_BMAX; i++)
    fact[i] = fact[i - 1] * i;
  for (int i = 0; i < b; i++)
    for (int j = 0; j < b; j++) {
      F[i][j] = j >= i ? 1.0 / fact[j - i] : 0.0;
      Q1[i][j] = 1.0 / (fact[b - 1 - i] * fact[b - 1 - j] * (2 * b - 1 - i - j));
    }
}

/* One frame's pseudo-measurement. */
typedef struct {
  int have;                  /* 1: all 9 markers measured and the model fitted */
  double z[RTS_NZ];          /* φ (rad, ground), elbow and wrist angles (rad) */
  double r[RTS_NZ * RTS_NZ]; /* covariance of z per unit marker variance, rad²/m²:
                                (Tᵀ JᵀJ T)⁻¹, T = ∂(rotation vector of the step in
                                ground, angles)/∂z */
} RtsMeas;

/* Fits the model to every frame's measured markers (Gauss–Newton, from the
 * previous frame's fit, else the segments' SVD poses); fills z[0..n) and
 * *e_ref, *sigma2 (marker noise variance from the fit residuals, m², 20
 * degrees of freedom per frame). Returns the number of fitted frames, −1
 * when out of memory. */
long rts_measure(RtsMeas *z, AdQuat *e_ref, double *sigma2, const AdModel *m,
                 const AdStaticTrial *st, const AdMarkerTrial *mt);

/* Left Jacobian of SO(3) at φ (3 × 3 row-major): Exp(φ + δ) ≈
 * Exp(J_l δ) Exp(φ), and ω = J_l(φ) φ̇ for R = Exp(φ) R_ref. */
void rts_left_jacobian(double jl[9], const double phi[3]);

/* Process noise of coordinate j for the model of order b (white noise of
 * spectral density q on derivative b, scaled units) by maximum likelihood
 * over the measured frames, the measurement variance s r_jj with s
 * profiled out (rts_noise.c). Returns the chosen equivalent cut-off (Hz)
 * and writes q, s and the maximum log-likelihood ll (comparable across
 * orders: the same measurements enter). fixed_fc_hz > 0 skips the search
 * and takes that cut-off. */
double rts_ml_noise(double *q, double *s, double *ll, const RtsMeas *z, size_t n, int j, int b,
                    double sigma2, double rate_hz, double fixed_fc_hz);

/* Diffuse start: variance of the scaled rate and acceleration (ż dt, z̈ dt²)
 * at the first measured frame, rad². */
#define RTS_P0_RATE 1.0

/* Smallest marker noise variance the filter assumes, m² ((10 µm)²). */
#define RTS_MIN_VAR 1e-10

#endif
