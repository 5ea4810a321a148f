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

enum { RTS_NZ = KIN_NV, RTS_NX = 3 * KIN_NV };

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

/* Process noise of coordinate j (white jerk of spectral density q, scaled
 * units) by maximum likelihood over the measured frames, the measurement
 * variance s r_jj with s profiled out (rts_noise.c). Returns the chosen
 * equivalent cut-off (Hz) and writes q and s. fixed_fc_hz > 0 skips the
 * search and takes that cut-off. */
double rts_ml_noise(double *q, double *s, const RtsMeas *z, size_t n, int j, double sigma2,
                    double rate_hz, double fixed_fc_hz);

/* Log-likelihood (profiled, up to a constant) of coordinate j's
 * measurements for the equivalent cut-off fc_hz; writes the profiled s. */
double rts_loglik(double *s, const RtsMeas *z, size_t n, int j, double sigma2, double fc_hz,
                  double rate_hz);

/* Diffuse start: variance of the scaled rate and acceleration (ż dt, z̈ dt²)
 * at the first measured frame, rad². */
#define RTS_P0_RATE 1.0

#endif
