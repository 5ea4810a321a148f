/* linear_steps.c — the first-order method's finite-difference steps
 * (linear_bands.c describes the model): ±ε·(1, u, u²) on each dynamic
 * marker coordinate with the pronation step's per-frame signal frozen
 * (g, and a_c + b_c from the offset step), the same on that signal (h),
 * and the nominal's and the base's pronation signals and the refit's exact
 * gains through AdPronationProbe (kinematics.h).
 *
 * Pipeline position: the uncertainty stage, called by linear_bands.c.
 */
#include "linear_internal.h"

#include "armdyn/lab_axes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The 22 series of analysis a at every frame (nf × NS; NaN where invalid). */
static void all_series(double *out, const AdAnalysis *a, size_t nf)
{
  for (size_t f = 0; f < nf; f++)
    for (int k = 0; k < NS; k++)
      out[f * NS + (size_t)k] =
          f < a->n_frames && a->valid[f] ? ad_unc_series_value(a, f, k) : (double)NAN;
}

static double basis(int j, double u)
{
  return j == 0 ? 1.0 : j == 1 ? u : u * u;
}

/* dp (3 × nf × NS, central differences D_j) → out (nf × 3 × NS: per frame
 * the NS values of gx, then of gv, then of ga; NaN where a step had no
 * value). */
static void solve_g(double *out, const double *dp, const AdTrc *dy, size_t nf)
{
  size_t n = dy->n_frames;
  double t0 = dy->time_s[0], t1 = dy->time_s[n - 1], tm = 0.5 * (t0 + t1), h = 0.5 * (t1 - t0);
  for (size_t f = 0; f < nf; f++) {
    double u = f < n ? (dy->time_s[f] - tm) / h : 0.0;
    for (int q = 0; q < NS; q++) {
      size_t i = f * NS + (size_t)q;
      double *o = out + f * 3 * NS + (size_t)q;
      double d0 = dp[i], d1 = dp[nf * NS + i], d2 = dp[2 * nf * NS + i];
      if (!isfinite(d0) || !isfinite(d1) || !isfinite(d2) || f >= n) {
        o[0] = o[NS] = o[2 * NS] = NAN;
        continue;
      }
      /* D1 = gx; D2 = gx u + gv / h; D3 = gx u² + 2 u gv / h + 2 ga / h². */
      o[0] = d0;
      o[NS] = h * (d1 - d0 * u);
      o[2 * NS] = 0.5 * h * h * (d2 - d0 * u * u - 2.0 * u * o[NS] / h);
    }
  }
}

/* Unit k < 9: marker k's three coordinates (g, b); unit 9: the pronation (h). */
static AdStatus lin_unit(LinCtx *cx, int k, AdTrc *work, double *dp, double *sp, double *sig,
                         double *sig_in, AdAnalysisOptions *o)
{
  const AdUncBlock *proto = cx->proto;
  const AdTrc *dy = proto->dy;
  size_t n = cx->n, nf = cx->nf;
  double t0 = dy->time_s[0], t1 = dy->time_s[n - 1], tm = 0.5 * (t0 + t1), h = 0.5 * (t1 - t0);
  AdPronationProbe probe = {NULL, NULL, NULL, NAN, NULL};
  o->smooth.pronation_probe = cx->sig0 ? &probe : NULL;
  int nc = k < 9 ? 3 : 1;
  for (int c = 0; c < nc; c++) {
    size_t m = k < 9 ? (size_t)cx->mk[k] : 0;
    double *dsig = k < 9 ? cx->gb + (size_t)(3 * k + c) * n : NULL;
    for (int j = 0; j < 3; j++)
      for (int sign = -1; sign <= 1; sign += 2) {
        memcpy(work->xyz_m, dy->xyz_m, sizeof(double) * 3 * n * dy->n_markers);
        probe.sig_in = cx->sig0;
        probe.sig_out = k < 9 && j == 0 ? sig : NULL;
        for (size_t f = 0; f < n; f++) {
          double b = sign * LIN_EPS * basis(j, (dy->time_s[f] - tm) / h);
          if (k < 9)
            work->xyz_m[(f * dy->n_markers + m) * 3 + (size_t)c] += b;
          else
            sig_in[f] = cx->sig0[f] + b;
        }
        if (k == 9)
          probe.sig_in = sig_in;
        AdAnalysis *a = NULL;
        if (ad_analysis_run(&a, proto->st, work, o, NULL) != AD_OK)
          return AD_ERR_DEGENERATE;
        all_series(sp, a, nf);
        ad_analysis_free(a);
        double *d = dp + (size_t)j * nf * NS;
        for (size_t i = 0; i < nf * NS; i++)
          d[i] = sign < 0 ? -sp[i] : (d[i] + sp[i]) / (2.0 * LIN_EPS);
        for (size_t f = 0; dsig && probe.sig_out && f < n; f++)
          dsig[f] = sign < 0 ? -sig[f] : (dsig[f] + sig[f]) / (2.0 * LIN_EPS);
      }
    solve_g(k < 9 ? cx->g + (size_t)(3 * k + c) * nf * NS * 3 : cx->hp, dp, dy, nf);
    /* b_c = (a_c + b_c) − a_c, where refitted. */
    for (size_t f = 0; dsig && f < n; f++) {
      double *ga = cx->ga + (size_t)(3 * k + c) * n;
      dsig[f] = isfinite(dsig[f]) && cx->sig0 && isfinite(cx->sig0[f]) ? dsig[f] - ga[f] : 0.0;
    }
  }
  return AD_OK;
}

int ad_unc_lin_steps(void *arg)
{
  LinJob *jb = arg;
  LinCtx *cx = jb->cx;
  const AdTrc *dy = cx->proto->dy;
  size_t n = cx->n, nf = cx->nf;
  AdTrc *work = ad_unc_trc_clone(dy);
  double *dp = malloc(sizeof(double) * (nf * NS * 4 + 2 * n + 1));
  AdSmoother *w = ad_smoother_new(n);
  AdStatus status = work && dp && w ? AD_OK : AD_ERR_NOMEM;
  AdAnalysisOptions o = *cx->proto->aopt;
  o.smooth.workspace = w;
  o.anthro_perturb = NULL;
  for (int k = jb->t; status == AD_OK && k < 10; k += jb->n_threads) {
    if ((k < 9 && cx->mk[k] < 0) || (k == 9 && !cx->sig0))
      continue;
    status = lin_unit(cx, k, work, dp, dp + 3 * nf * NS, dp + 4 * nf * NS,
                      dp + 4 * nf * NS + n, &o);
    if (status == AD_ERR_DEGENERATE)
      jb->failed_marker = k < 9 ? cx->mk[k] : -1;
  }
  ad_trc_free(work);
  free(dp);
  ad_smoother_free(w);
  jb->status = status;
  return 0;
}

/* The nominal's pronation signal, its cut-off and the refit's gains a_c
 * turned into the TRC frame (the analysis frame is the TRC's turned by the
 * lab axes, moved to the static origin and, for a left arm, mirrored in y:
 * a_TRC = Rᵀ M a_analysis). 0 when the kinematics has no such step. */
int ad_unc_lin_nominal_pronation(LinCtx *cx, AdError *err)
{
  const AdUncBlock *proto = cx->proto;
  size_t n = cx->n;
  double *gan = malloc(sizeof(double) * (27 * n + 1));
  AdPronationProbe probe = {cx->sig0, gan, NULL, NAN, NULL};
  AdAnalysisOptions o = *proto->aopt;
  o.anthro_perturb = NULL;
  o.smooth.pronation_probe = &probe;
  for (size_t f = 0; f < n; f++)
    cx->sig0[f] = cx->sigb[f] = NAN;
  AdAnalysis *a = NULL;
  if (!gan || ad_analysis_run(&a, proto->st, proto->dy, &o, err) != AD_OK) {
    free(gan);
    return 0;
  }
  ad_analysis_free(a);
  /* The base's per-frame signal (the samples add their noise to the
   * smoothed markers, monte_carlo.c). */
  AdPronationProbe pb = {cx->sigb, NULL, NULL, NAN, NULL};
  o.smooth.pronation_probe = &pb;
  if (ad_analysis_run(&a, proto->st, proto->dy_base ? proto->dy_base : proto->dy, &o, err) !=
      AD_OK) {
    free(gan);
    return 0;
  }
  ad_analysis_free(a);
  AdMat3 R = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  if (!ad_lab_axes_is_default(&o.axes) && ad_lab_axes_rotation(&R, &o.axes, NULL) != AD_OK) {
    free(gan);
    return 0;
  }
  double my = o.side == AD_SIDE_LEFT ? -1.0 : 1.0;
  int any = 0;
  for (size_t f = 0; f < n; f++) {
    cx->ppres[f] = isfinite(cx->sig0[f]) && isfinite(cx->sigb[f]);
    any |= cx->ppres[f];
    for (int k = 0; k < 9; k++) {
      const double *g = gan + 27 * f + 3 * (size_t)k;
      AdVec3 v = ad_m3_tmul_v(R, ad_v3(g[0], my * g[1], g[2]));
      double vv[3] = {v.x, v.y, v.z};
      for (int c = 0; c < 3; c++)
        cx->ga[(size_t)(3 * k + c) * n + f] = cx->ppres[f] ? vv[c] : 0.0;
    }
  }
  free(gan);
  cx->fp = probe.cutoff_hz;
  return any && cx->fp > 0.0 && cx->fp < 0.4 * proto->dy->rate_hz;
}

