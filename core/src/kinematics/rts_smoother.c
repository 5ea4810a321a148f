/* rts_smoother.c — kinematics by a Kalman filter and Rauch–Tung–Striebel
 * smoother in joint space with the markers as measurements (kinematics.h,
 * AD_KIN_RTS; `armdyn-cli analyse --kinematics rts`), after De Groote et
 * al. 2008 (J Biomech 41:3390).
 *
 * Pipeline position: between the marker trial and inverse dynamics (eq.
 * 30), an alternative to the consistent default (consistent.c).
 *
 *  1. per frame the model is fitted to the measured markers (rts_measure.c):
 *     the pseudo-measurement z of the 7 coordinates (the arm's rotation
 *     vector φ about the trial's mean orientation and the 4 elbow and wrist
 *     angles) with covariance σ² r_k;
 *  2. each coordinate's process noise (white noise on its 5th derivative)
 *     and measurement scale by maximum likelihood (rts_noise.c);
 *  3. the coupled 35-state Kalman filter (per coordinate z and its first 4
 *     derivatives, times dt^k; Särkkä 2013, Bayesian Filtering and
 *     Smoothing, Theorem 4.2):
 *       prediction  x⁻ = F x,  P⁻ = F P Fᵀ + Q,
 *       update      S = H P⁻ Hᵀ + R,  K = P⁻ Hᵀ S⁻¹,
 *                   x = x⁻ + K (z − H x⁻),  P = P⁻ − K S Kᵀ,
 *     H picking the 7 coordinates, R = D r_k D with D = diag(√ŝ_j) (the
 *     fit's correlations between coordinates kept, each coordinate's scale
 *     its own), Q block-diagonal per coordinate (rts_noise.c);
 *  4. the RTS backward pass (Rauch, Tung & Striebel 1965, AIAA J 3:1445;
 *     Särkkä 2013, Theorem 8.2): x̂_k = x_k + P_k Fᵀ (P⁻_{k+1})⁻¹
 *     (x̂_{k+1} − x⁻_{k+1}), computed in the equivalent Bryson–Frazier
 *     form (step 4 below; the smoothed covariance is not needed);
 *  5. per frame: the arm's orientation e1 = Exp(φ) e_ref, its angular
 *     velocity ω = J_l(φ) φ̇ and acceleration ω̇ = J_l φ̈ + J̇_l φ̇ (J̇_l by
 *     a central difference along φ̇), the angles with their rates; then q,
 *     q̇, q̈ along the chain (chain_output.c), so Ψ = 0, Ψq q̇ = 0, Ψq q̈ = γ.
 * Frames without a measurement inside the trial are predicted by the
 * model (filled) when the gap is at most max_gap_frames, else excluded;
 * so are frames before the first and after the last measurement. With a
 * fixed smoothing method (`--cutoff`) every coordinate takes that
 * equivalent cut-off instead of the likelihood's choice.
 * Memory: the predicted covariances and the gains, 35 × 42 doubles per
 * frame (12 kB: 7 MB for 10 s at 60 Hz).
 */
#include "rts_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Cholesky of the symmetric positive definite n × n a in place (lower
 * triangle); 0 when it is not. */
static int chol_n(double *a, int n)
{
  for (int j = 0; j < n; j++) {
    double d = a[j * n + j];
    for (int k = 0; k < j; k++)
      d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0.0))
      return 0;
    d = sqrt(d);
    a[j * n + j] = d;
    for (int i = j + 1; i < n; i++) {
      double s = a[i * n + j];
      for (int k = 0; k < j; k++)
        s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / d;
    }
  }
  return 1;
}

static void chol_solve_n(const double *l, int n, double *b)
{
  for (int i = 0; i < n; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++)
      s -= l[i * n + k] * b[k];
    b[i] = s / l[i * n + i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = b[i];
    for (int k = i + 1; k < n; k++)
      s -= l[k * n + i] * b[k];
    b[i] = s / l[i * n + i];
  }
}

/* x⁻ = F x and P⁻ = F P Fᵀ + Q: F acts on each coordinate's RTS_B
 * states, so each 5 × 5 block of P (coordinates j, l) becomes F P_jl Fᵀ;
 * the blocks with l ≥ j are computed, the others mirrored. */
static void predict(double xp[RTS_NX], double Pp[RTS_NX * RTS_NX], const double x[RTS_NX],
                    const double P[RTS_NX * RTS_NX], const double q[RTS_NZ])
{
  enum { N = RTS_NX, Z = RTS_NZ, B = RTS_B };
  double F[B][B], q1[B][B];
  rts_model(F, q1);
  for (int j = 0; j < Z; j++)
    for (int bi = 0; bi < B; bi++) {
      double v = 0.0;
      for (int bk = bi; bk < B; bk++)
        v += F[bi][bk] * x[bk * Z + j];
      xp[bi * Z + j] = v;
    }
  for (int j = 0; j < Z; j++)
    for (int l = j; l < Z; l++) {
      double M[B][B];
      for (int a = 0; a < B; a++)
        for (int c = 0; c < B; c++)
          M[a][c] = P[(a * Z + j) * N + c * Z + l];
      rts_fmf(M, F, l == j);
      if (l == j)
        for (int a = 0; a < B; a++)
          for (int c = 0; c < B; c++)
            M[a][c] += q[j] * q1[a][c];
      for (int a = 0; a < B; a++)
        for (int c = 0; c < B; c++)
          Pp[(a * Z + j) * N + c * Z + l] = Pp[(c * Z + l) * N + a * Z + j] = M[a][c];
    }
}

/* Measurement update of (x, P) with z of covariance R (7 × 7); K: the
 * gain (N × 7), w = S⁻¹ ν. */
static int update(double x[RTS_NX], double P[RTS_NX * RTS_NX], double K[RTS_NX * RTS_NZ],
                  double w[RTS_NZ], const double z[RTS_NZ], const double R[RTS_NZ * RTS_NZ])
{
  enum { N = RTS_NX, Z = RTS_NZ };
  double S[Z * Z], nu[Z];
  for (int i = 0; i < Z; i++) {
    nu[i] = z[i] - x[i];
    for (int c = 0; c < Z; c++)
      S[i * Z + c] = P[i * N + c] + R[i * Z + c];
  }
  if (!chol_n(S, Z))
    return 0;
  for (int i = 0; i < N; i++) { /* row i of K = (S⁻¹ P_{p,i})ᵀ */
    double b[Z];
    for (int l = 0; l < Z; l++)
      b[l] = P[l * N + i];
    chol_solve_n(S, Z, b);
    memcpy(K + i * Z, b, sizeof b);
  }
  memcpy(w, nu, sizeof nu); /* w = S⁻¹ ν, for the backward pass */
  chol_solve_n(S, Z, w);
  double Pz[Z * N]; /* the rows of P that K multiplies (P_{p,:}), before the update */
  memcpy(Pz, P, sizeof Pz);
  for (int i = 0; i < N; i++) {
    double dx = 0.0;
    for (int l = 0; l < Z; l++)
      dx += K[i * Z + l] * nu[l];
    x[i] += dx;
    for (int c = 0; c <= i; c++) {
      double s = 0.0;
      for (int l = 0; l < Z; l++)
        s += K[i * Z + l] * Pz[l * N + c];
      P[i * N + c] -= s;
      P[c * N + i] = P[i * N + c];
    }
  }
  return 1;
}

/* Step 5: the state of frame f from the smoothed x (scaled units). */
static void to_state(KinState *s, const double *x, AdQuat e_ref, double dt)
{
  const double *z = x, *zd = x + RTS_NZ, *zdd = x + 2 * RTS_NZ;
  double phi[3] = {z[0], z[1], z[2]}, pd[3], pdd[3], jl[9], jp[9], jm[9], h = 1e-3;
  for (int i = 0; i < 3; i++)
    pd[i] = zd[i] / dt, pdd[i] = zdd[i] / (dt * dt);
  double a[3], b[3];
  for (int i = 0; i < 3; i++)
    a[i] = phi[i] + h * pd[i], b[i] = phi[i] - h * pd[i];
  rts_left_jacobian(jl, phi);
  rts_left_jacobian(jp, a);
  rts_left_jacobian(jm, b);
  for (int i = 0; i < 3; i++) {
    double w = 0.0, wd = 0.0;
    for (int c = 0; c < 3; c++) {
      w += jl[3 * i + c] * pd[c];
      wd += jl[3 * i + c] * pdd[c] + (jp[3 * i + c] - jm[3 * i + c]) / (2.0 * h) * pd[c];
    }
    s->v[i] = w, s->vd[i] = wd;
  }
  double th = sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]);
  AdQuat ex = ad_quat_identity();
  if (th > 1e-300) {
    double k = sin(0.5 * th) / th;
    ex = ad_quat(cos(0.5 * th), k * phi[0], k * phi[1], k * phi[2]);
  }
  s->e1 = ad_quat_mul(ex, e_ref);
  ad_quat_normalize(&s->e1);
  for (int j = 0; j < 4; j++) {
    s->th[j] = z[3 + j];
    s->v[3 + j] = zd[3 + j] / dt;
    s->vd[3 + j] = zdd[3 + j] / (dt * dt);
  }
}

AdStatus ad_kinematics_rts(AdTrialKinematics *out, const AdModel *m, const AdStaticTrial *st,
                           const AdMarkerTrial *mt, const AdSmoothOptions *smooth, AdError *err)
{
  AD_ASSERT(out && m && st && mt && smooth && out->n_frames == mt->n_frames);
  enum { N = RTS_NX, Z = RTS_NZ };
  size_t n = mt->n_frames;
  double dt = 1.0 / mt->rate_hz;
  RtsMeas *z = malloc(sizeof *z * (n + 1));
  double *xs = NULL, *Ps = NULL, *Ks = NULL, *ws = NULL;
  unsigned char *upd = NULL;
  if (!z)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
  AdQuat e_ref;
  double sigma2;
  long n_fit = rts_measure(z, &e_ref, &sigma2, m, st, mt);
  AdStatus status = AD_OK;
  if (n_fit < 0) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
    goto done;
  }
  if (n_fit < (long)fmax(2.0 * RTS_B, (double)smooth->min_run_frames)) {
    status = ad_error_set(err, AD_ERR_DEGENERATE,
                          "only %ld frames have the 9 dynamic markers in a pose the model can fit",
                          n_fit);
    goto done;
  }
  /* Step 2. */
  double q[Z], sc[Z];
  double fixed = smooth->method == AD_SMOOTH_SPLINE_GCV ? 0.0 : smooth->cutoff_hz;
  out->cutoff_min_hz = HUGE_VAL;
  out->cutoff_max_hz = 0.0;
  for (int j = 0; j < Z; j++) {
    double fc = rts_ml_noise(&q[j], &sc[j], z, n, j, sigma2, mt->rate_hz, fixed);
    /* At least (10 µm)² of marker noise: exact data would otherwise make
     * the filter's covariances lose their positive definiteness. */
    if (sc[j] < RTS_MIN_VAR) {
      q[j] *= RTS_MIN_VAR / sc[j];
      sc[j] = RTS_MIN_VAR;
    }
    out->cutoff_min_hz = fmin(out->cutoff_min_hz, fc);
    out->cutoff_max_hz = fmax(out->cutoff_max_hz, fc);
  }
  xs = malloc(sizeof(double) * N * (n + 1));
  Ps = malloc(sizeof(double) * N * N * (n + 1));
  Ks = malloc(sizeof(double) * N * Z * (n + 1));
  ws = malloc(sizeof(double) * Z * (n + 1));
  upd = malloc(n + 1);
  if (!xs || !Ps || !Ks || !ws || !upd) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
    goto done;
  }
  /* Step 3: forward filter. xs, Ps keep each frame's predicted state and
   * covariance (at the first measured frame: the start), Ks and ws the
   * gain and S⁻¹ν of the frames with an update (upd). */
  size_t first = n, last = 0;
  double x[N], P[N * N];
  for (size_t f = 0; f < n; f++) {
    upd[f] = 0;
    if (first < n) {
      predict(xs + f * N, Ps + f * N * N, x, P, q);
      memcpy(x, xs + f * N, sizeof x);
      memcpy(P, Ps + f * N * N, sizeof P);
    }
    if (!z[f].have)
      continue;
    double R[Z * Z];
    for (int i = 0; i < Z; i++)
      for (int c = 0; c < Z; c++)
        R[i * Z + c] = sqrt(sc[i] * sc[c]) * z[f].r[i * Z + c];
    if (first == n) {
      memset(x, 0, sizeof x);
      memset(P, 0, sizeof P);
      for (int i = 0; i < Z; i++) {
        x[i] = z[f].z[i];
        for (int c = 0; c < Z; c++)
          P[i * N + c] = R[i * Z + c];
        for (int bi = 1; bi < RTS_B; bi++)
          P[(bi * Z + i) * N + bi * Z + i] = RTS_P0_RATE;
      }
      memcpy(xs + f * N, x, sizeof x);
      memcpy(Ps + f * N * N, P, sizeof P);
      first = f;
    } else if (!update(x, P, Ks + f * N * Z, ws + f * Z, z[f].z, R)) {
      continue;
    } else {
      upd[f] = 1;
    }
    last = f;
  }
  /* Step 4: the backward pass in the Bryson–Frazier form (Bierman 1973,
   * Int. J. Control 18:65; the same smoothed means as the RTS recursion,
   * without its solve with P⁻): with the adjoint λ (0 after the last frame),
   *   λ̃_k = λ_k − Hᵀ (K_kᵀ λ_k − S_k⁻¹ ν_k)   (at an update; else λ̃_k = λ_k),
   *   x̂_k = x⁻_k + P⁻_k λ̃_k,   λ_{k−1} = Fᵀ λ̃_k. */
  double F[RTS_B][RTS_B], q1[RTS_B][RTS_B], lam[N];
  rts_model(F, q1);
  memset(lam, 0, sizeof lam);
  for (size_t f = last + 1; f-- > first;) {
    if (upd[f]) {
      const double *K = Ks + f * N * Z;
      double u[Z] = {0}; /* Kᵀ λ, before λ changes */
      for (int i = 0; i < N; i++)
        for (int l = 0; l < Z; l++)
          u[l] += K[i * Z + l] * lam[i];
      for (int l = 0; l < Z; l++)
        lam[l] -= u[l] - ws[f * Z + l];
    }
    const double *Pf = Ps + f * N * N;
    for (int i = 0; i < N; i++) {
      double v = 0.0;
      for (int c = 0; c < N; c++)
        v += Pf[i * N + c] * lam[c];
      xs[f * N + i] += v;
    }
    double g[N];
    for (int j = 0; j < Z; j++) /* λ ← Fᵀ λ̃ */
      for (int bi = 0; bi < RTS_B; bi++) {
        double v = 0.0;
        for (int bk = 0; bk <= bi; bk++)
          v += F[bk][bi] * lam[bk * Z + j];
        g[bi * Z + j] = v;
      }
    memcpy(lam, g, sizeof lam);
  }
  /* Step 5. Gaps longer than max_gap_frames are excluded. */
  double prev_ang[3] = {0};
  int have_ang = 0;
  out->n_filled = 0;
  size_t f = 0;
  while (f < n) {
    if (f < first || f > last) {
      kin_clear_frame(out, f++);
      continue;
    }
    size_t g = f;
    while (g <= last && !z[g].have)
      g++;
    int fill = g - f <= (size_t)smooth->max_gap_frames;
    for (; f < g; f++) {
      kin_clear_frame(out, f);
      if (fill) {
        KinState s;
        to_state(&s, xs + f * N, e_ref, dt);
        kin_emit_frame(out, f, &s, prev_ang, &have_ang, m, st, mt);
        out->n_filled++;
      }
    }
    if (f <= last) {
      KinState s;
      to_state(&s, xs + f * N, e_ref, dt);
      kin_emit_frame(out, f, &s, prev_ang, &have_ang, m, st, mt);
      f++;
    }
  }
done:
  free(z);
  free(xs);
  free(Ps);
  free(Ks);
  free(ws);
  free(upd);
  return status;
}
