/* linear_steps.c — the first-order method's finite-difference steps
 * (linear_bands.c describes the model): ±ε·(1, u, u²) on each dynamic
 * marker coordinate with the pronation step's per-frame signal frozen
 * (g, and a_c + b_c from the offset step), the same on that signal (h),
 * each coordinate's cut-off moved by ±5 % (gf, gfs: the spread of the
 * markers' GCV choice), and the nominal's and the base's pronation signals and the refit's exact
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
  AdPronationProbe probe = {NULL, NULL, NULL, NAN};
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

/* The analysis of the samples' base (the smoothed markers) with the
 * marker coordinates smoothed at the cut-offs fc (AdSmoothOptions.
 * marker_cutoff_hz) and the pronation's per-frame signal frozen at the
 * base's: its series into sp (nf × NS), its refit into sig (n, or NULL). */
static AdStatus cut_run(LinCtx *cx, const double *fc, double *sp, double *sig,
                        AdAnalysisOptions *o)
{
  const AdUncBlock *proto = cx->proto;
  AdPronationProbe probe = {.sig_out = sig, .sig_in = cx->sigb, .cutoff_hz = NAN};
  const double *fc_was = o->smooth.marker_cutoff_hz;
  o->smooth.pronation_probe = cx->sig0 ? &probe : NULL;
  o->smooth.marker_cutoff_hz = fc;
  AdAnalysis *a = NULL;
  AdStatus st = ad_analysis_run(&a, proto->st, proto->dy_base ? proto->dy_base : proto->dy, o,
                                NULL);
  o->smooth.marker_cutoff_hz = fc_was;
  o->smooth.pronation_probe = NULL;
  if (st != AD_OK)
    return AD_ERR_DEGENERATE;
  all_series(sp, a, cx->nf);
  ad_analysis_free(a);
  return AD_OK;
}

AdStatus ad_unc_lin_cut_origin(LinCtx *cx)
{
  AdAnalysisOptions o = *cx->proto->aopt;
  o.anthro_perturb = NULL;
  return cut_run(cx, cx->fc, cx->s0, cx->sig0 ? cx->sigs0 : NULL, &o);
}

/* a (NS values) and b of r(Δ) = a Δ / (1 + b Δ) for one frame's series
 * through r1 (NS) at Δ1 and r2 at Δ2. b is the frame's (a leverage: the
 * same for every series): from the 14 moments, in N·m alike, by least
 * squares on r1 Δ2 − r2 Δ1 = b Δ1 Δ2 (r2 − r1), kept in [0, 1]; then each
 * a by least squares through the two points. a NaN where r1 or r2 is. */
static double fit_response(double *a, const double *r1, double d1, const double *r2, double d2)
{
  double sxy = 0.0, sxx = 0.0;
  for (int q = 0; q < AD_UNC_SERIES_ANGLE; q++)
    if (isfinite(r1[q]) && isfinite(r2[q])) {
      double x = d1 * d2 * (r2[q] - r1[q]), y = r1[q] * d2 - r2[q] * d1;
      sxy += x * y;
      sxx += x * x;
    }
  double b = sxx > 0.0 ? fmin(fmax(sxy / sxx, 0.0), 0.9) : 0.0;
  double p1 = d1 / (1.0 + b * d1), p2 = d2 / (1.0 + b * d2);
  for (int q = 0; q < NS; q++)
    a[q] = isfinite(r1[q]) && isfinite(r2[q]) ? (r1[q] * p1 + r2[q] * p2) / (p1 * p1 + p2 * p2)
                                              : (double)NAN;
  return b;
}

/* Unit 10 + cc: the base analysed as cut_run with coordinate cc's cut-off
 * moved by e^(±LIN_DLOGF): the response of every series and of the
 * pronation refit to that coordinate's cut-off (gf, gfs). That is what a
 * sample's own GCV choice does: it smooths the coordinate differently and
 * gives its acceleration the weight fc⁻⁵ in the fit (consistent.c step 3).
 * For one frame's fit, a weight moved by the factor 1 + Δ is a rank-one
 * change of its least squares, so the accelerations, and the series
 * linear in them, move by a Δ / (1 + b Δ) exactly (b in [0, 1] the row's
 * leverage, one per frame); that form, fitted through the two steps,
 * carries the smoothing's change too, and it saturates where a linear response would
 * not (a sample's choice reaches 3–9 × the nominal's now and then, which
 * the linear one turned into bands 1.08 × Monte Carlo's). On the base,
 * not the data: a sample varies its choice about the base plus its
 * noise. */
static AdStatus lin_cut_unit(LinCtx *cx, int cc, double *dp, double *sp, double *sig,
                             AdAnalysisOptions *o)
{
  size_t n = cx->n, nf = cx->nf;
  double fc[27], *sigm = sig + n;
  double *gf = cx->gf + (size_t)cc * nf * NS, *gfs = cx->gfs + (size_t)cc * n;
  double dw1 = expm1(-5.0 * LIN_DLOGF), dw2 = expm1(5.0 * LIN_DLOGF);
  for (int sign = 1; sign >= -1; sign -= 2) {
    memcpy(fc, cx->fc, sizeof fc);
    fc[cc] *= exp(sign * LIN_DLOGF);
    if (cut_run(cx, fc, sign > 0 ? dp : sp, cx->sig0 ? (sign > 0 ? sig : sigm) : NULL, o) !=
        AD_OK)
      return AD_ERR_DEGENERATE;
  }
  double *gfb = cx->gfb + (size_t)cc * nf;
  for (size_t i = 0; i < nf * NS; i++) {
    dp[i] -= cx->s0[i];
    sp[i] -= cx->s0[i];
  }
  for (size_t f = 0; f < nf; f++)
    gfb[f] = fit_response(gf + f * NS, dp + f * NS, dw1, sp + f * NS, dw2);
  /* The refit: the same form with its frame's b. */
  for (size_t f = 0; f < n; f++) {
    double b = f < nf ? gfb[f] : 0.0, p1 = dw1 / (1.0 + b * dw1), p2 = dw2 / (1.0 + b * dw2);
    double r1 = cx->sig0 ? sig[f] - cx->sigs0[f] : (double)NAN;
    double r2 = cx->sig0 ? sigm[f] - cx->sigs0[f] : (double)NAN;
    gfs[f] = cx->sig0 && cx->ppres[f] && isfinite(r1) && isfinite(r2)
                 ? (r1 * p1 + r2 * p2) / (p1 * p1 + p2 * p2)
                 : 0.0;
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
  /* At the cut-offs linearised about (the offset, ramp and parabola keep
   * GCV's choice anyway), when there are cut-off steps. */
  o.smooth.marker_cutoff_hz = cx->gf ? cx->fc : NULL;
  for (int k = atomic_fetch_add(&cx->next_unit, 1); status == AD_OK && k < LIN_UNITS;
       k = atomic_fetch_add(&cx->next_unit, 1)) {
    if ((k < 9 && cx->mk[k] < 0) || (k == 9 && !cx->sig0) || (k >= 10 && !cx->gf))
      continue;
    if (k < 10)
      status = lin_unit(cx, k, work, dp, dp + 3 * nf * NS, dp + 4 * nf * NS,
                        dp + 4 * nf * NS + n, &o);
    else
      status = lin_cut_unit(cx, k - 10, dp, dp + 3 * nf * NS, dp + 4 * nf * NS, &o);
    if (status == AD_ERR_DEGENERATE)
      jb->failed_marker = k < 9 ? cx->mk[k] : k >= 10 ? cx->mk[(k - 10) / 3] : -1;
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
  AdPronationProbe probe = {cx->sig0, gan, NULL, NAN};
  AdAnalysisOptions o = *proto->aopt;
  o.anthro_perturb = NULL;
  o.smooth.pronation_probe = &probe;
  o.smooth.marker_cutoff_hz = cx->gf ? cx->fc : NULL;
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
  AdPronationProbe pb = {cx->sigb, NULL, NULL, NAN};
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

