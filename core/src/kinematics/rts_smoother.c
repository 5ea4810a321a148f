/* rts_smoother.c — kinematics by a Kalman filter and Rauch–Tung–Striebel
 * smoother in joint space with the markers as measurements (kinematics.h,
 * AD_KIN_RTS; `armdyn-cli analyse --kinematics rts`), after De Groote et
 * al. 2008 (J Biomech 41:3390).
 *
 * Pipeline position: between the marker trial and inverse dynamics (eq.
 * 30); the default since 2026-12-17 (issue 9), the consistent path
 * (consistent.c) the alternative.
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
 *     form (rts_filter.c; the smoothed covariance is not needed);
 *  5. per frame: the arm's orientation e1 = Exp(φ) e_ref, its angular
 *     velocity ω = J_l(φ) φ̇ and acceleration ω̇ = J_l φ̈ + J̇_l φ̇ (J̇_l by
 *     a central difference along φ̇), the angles with their rates; then q,
 *     q̇, q̈ along the chain (chain_output.c), so Ψ = 0, Ψq q̇ = 0, Ψq q̈ = γ.
 * Frames without a measurement inside the trial are predicted by the
 * model (filled) when the gap is at most max_gap_frames, else excluded;
 * so are frames before the first and after the last measurement. With a
 * fixed smoothing method (`--cutoff`) every coordinate takes that
 * equivalent cut-off instead of the likelihood's choice. With
 * AdSmoothOptions.rts_levels the levels of steps 2 and 3 are recorded, or
 * taken from an earlier run instead of chosen (the Monte Carlo's samples,
 * uncertainty.h rts_nominal_levels); without it, the same bits as before.
 * With AdSmoothOptions.rts_gains as well, the filter's gains are recorded,
 * or, given with the levels and their qw, steps 3 and 4 are only the
 * linear recursion on them (rts_gains.c; the linearised Monte Carlo).
 * Memory: steps 3 and 4 at most about 4.2 MB whatever the trial's length
 * (rts_filter.c); per frame the measurements (0.5 kB) and the smoothed
 * states (0.3 kB).
 */
#include "rts_gains.h"
#include "rts_internal.h"
#include "rts_taylor.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Step 5: the state of frame f from the smoothed x (scaled units). Always
 * inlined into a plain and an AVX2 version (rts_taylor.h; without FMA: the
 * same bits), rts_left_jacobian with it. */
static RTS_ALWAYS_INLINE void to_state_body(KinState *s, const double *x, AdQuat e_ref,
                                            double dt)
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

#if RTS_AVX2
RTS_TARGET_AVX2 static void to_state_avx2(KinState *s, const double *x, AdQuat e_ref, double dt)
{
  to_state_body(s, x, e_ref, dt);
}
#endif

static void to_state(KinState *s, const double *x, AdQuat e_ref, double dt, int wide)
{
#if RTS_AVX2
  if (wide) {
    to_state_avx2(s, x, e_ref, dt);
    return;
  }
#endif
  (void)wide;
  to_state_body(s, x, e_ref, dt);
}

/* AdTrialKinematics.n_filled as the raw and consistent paths count it
 * (their markers' smoothing, smooth.h): per marker, each run of its seen
 * frames whose gaps are at most max_gap_frames (of min_run_frames or more,
 * with 4 seen or more) adds its missing frames, 3 samples each (x, y, z).
 * The filter's own bridging is counted in frames, not in samples of
 * signals; issue 9, 2026-12-18: a 4-frame gap of every marker was 0 here
 * (its frames excluded around failed fits) and 108 with the consistent
 * path. */
static int markers_filled(const AdMarkerTrial *mt, const AdSmoothOptions *o)
{
  size_t n = mt->n_frames, f, first, last, np;
  int sum = 0;
  for (int i = 0; i < AD_N_DYN_MARKERS; i++)
    for (f = 0; ad_smooth_next_run(mt->present + i, AD_N_DYN_MARKERS, n, f, o->max_gap_frames,
                                   &first, &last, &np);
         f = last + 1)
      if (ad_smooth_run_kept(o, first, last, np))
        sum += 3 * (int)(last - first + 1 - np);
  return sum;
}

AdStatus ad_kinematics_rts(AdTrialKinematics *out, const AdModel *m, const AdStaticTrial *st,
                           const AdMarkerTrial *mt, const AdSmoothOptions *smooth, AdError *err)
{
  AD_ASSERT(out && m && st && mt && smooth && out->n_frames == mt->n_frames);
  enum { N = RTS_NX, Z = RTS_NZ };
  size_t n = mt->n_frames;
  double dt = 1.0 / mt->rate_hz;
  RtsMeas *z = malloc(sizeof *z * (n + 1));
  double *xs = NULL, *qw = NULL;
  if (!z)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
  AdQuat e_ref;
  double sigma2;
  double fixed = smooth->method == AD_SMOOTH_SPLINE_GCV ? 0.0 : smooth->cutoff_hz;
  AdRtsLevels *lv = fixed == 0.0 ? smooth->rts_levels : NULL;
  int given = lv && lv->have;
  int given_qw = given && lv->qw && lv->n_frames == n;
  /* With gains given as well (AdRtsGains): step 1 from the recorded fits
   * (rts_gains_fit.c), steps 3 and 4 the linear pass only (rts_gains.c),
   * where this trial is measured in the recorded frames; else the whole. */
  AdRtsGains *gn = lv ? smooth->rts_gains : NULL;
  long n_fit = gn && given ? rts_gains_measure(z, &e_ref, &sigma2, gn, m, st, mt) : 0;
  if (n_fit <= 0)
    n_fit = rts_measure(z, &e_ref, &sigma2, m, st, mt);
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
  /* Step 2; with levels given (AdRtsLevels) theirs instead of a search. */
  double q[Z], sc[Z];
  out->cutoff_min_hz = HUGE_VAL;
  out->cutoff_max_hz = 0.0;
  double fc[Z];
  if (given) {
    memcpy(q, lv->q, sizeof q);
    memcpy(sc, lv->sc, sizeof sc);
    memcpy(fc, lv->fc, sizeof fc);
  } else {
    rts_ml_noise(q, sc, fc, z, n, sigma2, mt->rate_hz, fixed);
  }
  for (int j = 0; j < Z; j++) {
    /* At least (10 µm)² of marker noise: exact data would otherwise make
     * the filter's covariances lose their positive definiteness. */
    if (sc[j] < RTS_MIN_VAR) {
      q[j] *= RTS_MIN_VAR / sc[j];
      sc[j] = RTS_MIN_VAR;
    }
    out->cutoff_min_hz = fmin(out->cutoff_min_hz, fc[j]);
    out->cutoff_max_hz = fmax(out->cutoff_max_hz, fc[j]);
  }
  /* Steps 3 and 4 (rts_filter.c). */
  xs = malloc(sizeof(double) * N * (n + 1));
  qw = malloc(sizeof(double) * Z * (n + 1));
  size_t first = n, last = 0;
  /* With a fixed cut-off (--cutoff) the noise stays one level. */
  int local = fixed == 0.0;
  if (given_qw && qw)
    memcpy(qw, lv->qw, sizeof(double) * Z * n);
  int linear = xs && given && local && gn && rts_gains_smooth(xs, &first, &last, gn, z, n);
  if (!linear &&
      (!xs || !qw || (local && !given_qw && !rts_local_noise(qw, z, n, q, sc, mt->rate_hz)) ||
       !rts_filter_smooth_tv(xs, &first, &last, z, n, q, local ? qw : NULL, sc, RTS_SEG))) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
    goto done;
  }
  /* Empty gains record this run's (and, with no levels given, its fits). */
  if (gn && !ad_rts_gains_frames(gn) && rts_gains_record(gn, z, n, q, local ? qw : NULL, sc) &&
      !given)
    rts_gains_record_fit(gn, z, e_ref, sigma2, n_fit, m, st, mt);
  if (lv && !given) {
    memcpy(lv->q, q, sizeof q);
    memcpy(lv->sc, sc, sizeof sc);
    memcpy(lv->fc, fc, sizeof fc);
    if (lv->qw && lv->n_frames == n)
      memcpy(lv->qw, qw, sizeof(double) * Z * n);
    lv->have = 1;
  }
  /* Step 5. Gaps longer than max_gap_frames are excluded. */
  double prev_ang[3] = {0};
  int have_ang = 0, wide = rts_avx2();
  size_t f = 0;
  out->n_filled = markers_filled(mt, smooth);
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
        to_state(&s, xs + f * N, e_ref, dt, wide);
        kin_emit_frame(out, f, &s, prev_ang, &have_ang, m, st, mt);
      }
    }
    if (f <= last) {
      KinState s;
      to_state(&s, xs + f * N, e_ref, dt, wide);
      kin_emit_frame(out, f, &s, prev_ang, &have_ang, m, st, mt);
      f++;
    }
  }
done:
  free(z);
  free(xs);
  free(qw);
  return status;
}
