/* linear_bands.c — the first-order (linearised) variance of every series
 * under the markers source (AdUncOptions.method = AD_UNC_METHOD_LINEAR).
 *
 * Model. The raw noise e_c of the 27 dynamic marker coordinates reaches a
 * series by two paths (consistent.c):
 *  - the smoothed markers (marker_smoothing.c) and the frame-by-frame fit
 *    and projections of their positions, velocities and accelerations:
 *      g_c(f) · (X_c, Ẋ_c, Ẍ_c)(f),  X_c = S_c e_c (the marker smoother at
 *    the nominal's cut-off);
 *  - the pronation refit (consistent.c step 4, pronation.c): per frame,
 *      r(f) = Σ_c a_c(f) e_c(f) + b_c(f) X_c(f)
 *    (a: the refit's gain on the measured marker, b: through the pose
 *    fitted to the smoothed ones), smoothed over the whole trial,
 *    P = S_p r, which reaches the series as h(f) · (P, Ṗ, P̈)(f).
 * So δs_k(f) = Σ_c g_{c,k}(f)·(X,Ẋ,Ẍ)_c(f) + h_k(f)·(P,Ṗ,P̈)(f), linear in e.
 *  - g and h: a quintic spline (the default) reproduces an added offset,
 *    ramp and parabola exactly, and GCV's choice does not move (they lie
 *    in the penalty's null space); so three central differences per
 *    coordinate, ±ε·(1, u, u²) with u = (t − t_mid) / t_half, give
 *    D_j = ∂s/∂(x, ẋ, ẍ) · (basis j's value, slope, curvature) at every
 *    frame at once, and g solves that triangular system. For g the
 *    pronation's per-frame signal is frozen at the nominal's
 *    (AdPronationProbe.sig_in); for h the same basis is added to that
 *    signal: 27 × 6 + 6 = 168 analyses. The offset's step also gives
 *    a_c + b_c (the probe's sig_out); a_c is the probe's gain_out (in the
 *    analysis frame, turned here into the TRC's).
 *  - Var: the mean of δs² over n_draws draws of e ~ N(0, σ²) on the
 *    present frames, each draw smoothed at the nominal's cut-offs
 *    (ad_smooth_many_at; S_p at the pronation's) — no analysis, and exact
 *    in S and S_p (the first order's S Σ Sᵀ, with the cross terms between
 *    the two paths).
 * Left out by construction: the spread of GCV's choice between samples;
 * the bias term stays Monte Carlo (monte_carlo.c). Without the pronation
 * step (other kinematics paths) h = 0 and a = b = 0.
 * Measured (bench-unc-linear, README "Uncertainty").
 *
 * This file: the draws and the entry point; the steps and the nominal's
 * pronation signals are linear_steps.c's (linear_internal.h).
 *
 * Pipeline position: the uncertainty stage (monte_carlo.c calls it).
 */
#include "linear_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

/* Draw d of the linearised model into ds (nf × NS). */
static AdStatus lin_draw(LinCtx *cx, int d, double *ds, double *buf, unsigned char *pres,
                         AdSmoother *w)
{
  const AdUncBlock *proto = cx->proto;
  const AdTrc *dy = proto->dy;
  size_t n = cx->n, nf = cx->nf;
  const AdSmoothOptions *so = &proto->aopt->smooth;
  double *y = buf, *s = y + 3 * n, *sd = s + 3 * n, *sdd = sd + 3 * n, *r = sdd + 3 * n;
  unsigned char *valid = pres + n;
  AdRng rng;
  ad_rng_seed(&rng, proto->uopt->seed ^ (0x6c696e6561720000ull +
                                         0x9e3779b97f4a7c15ull * (uint64_t)(d + 1)));
  memset(ds, 0, sizeof(double) * nf * NS);
  memset(r, 0, sizeof(double) * n);
  for (int k = 0; k < 9; k++) {
    if (cx->mk[k] < 0)
      continue;
    size_t m = (size_t)cx->mk[k];
    for (size_t f = 0; f < n; f++) {
      size_t i = f * dy->n_markers + m;
      pres[f] = dy->valid[i] && isfinite(dy->xyz_m[i * 3]);
    }
    for (size_t q = 0; q < 3 * n; q++)
      y[q] = pres[q % n] ? proto->sigma * ad_rng_gauss(&rng) : 0.0;
    if (ad_smooth_many_at(w, so, cx->fc + 3 * k, dy->rate_hz, n, 3, y, pres, s, sd, sdd, valid,
                          NULL, NULL) != AD_OK)
      return AD_ERR_DEGENERATE;
    for (int c = 0; c < 3; c++) {
      size_t cc = (size_t)(3 * k + c);
      const double *xs = s + (size_t)c * n, *vs = sd + (size_t)c * n, *as = sdd + (size_t)c * n;
      const double *yc = y + (size_t)c * n, *ga = cx->ga + cc * n, *gb = cx->gb + cc * n;
      for (size_t f = 0; f < n; f++)
        r[f] += ga[f] * yc[f] + (valid[f] ? gb[f] * xs[f] : 0.0);
      const double *g = cx->g + cc * nf * NS * 3;
      for (size_t f = 0; f < nf && f < n; f++) {
        if (!valid[f])
          continue;
        double x = xs[f], v = vs[f], a = as[f];
        const double *gx = g + f * NS * 3, *gv = gx + NS, *gacc = gv + NS;
        double *o = ds + f * NS;
        for (int q = 0; q < NS; q++)
          o[q] += gx[q] * x + gv[q] * v + gacc[q] * a;
      }
    }
  }
  if (cx->sig0) {
    /* As a sample's pronation step: its own GCV choice on the base's
     * signal plus this draw's (the spread of that choice is large where
     * the forearm hardly turns: 0.2–1.3 Hz between samples of a lift). */
    for (size_t f = 0; f < n; f++)
      r[f] = cx->ppres[f] ? cx->sigb[f] + r[f] +
                                (cx->proto->pron_add && isfinite(cx->proto->pron_add[f])
                                     ? cx->proto->pron_add[f]
                                     : 0.0)
                          : 0.0;
    if (ad_smooth(w, so, dy->rate_hz, n, r, cx->ppres, s, sd, sdd, valid, NULL, NULL) != AD_OK)
      return AD_ERR_DEGENERATE;
    for (size_t f = 0; f < nf && f < n; f++) {
      if (!valid[f])
        continue;
      const double *hx = cx->hp + f * NS * 3, *hv = hx + NS, *ha = hv + NS;
      double *o = ds + f * NS;
      for (int q = 0; q < NS; q++)
        o[q] += hx[q] * s[f] + hv[q] * sd[f] + ha[q] * sdd[f];
    }
  }
  return AD_OK;
}

static int lin_draws(void *arg)
{
  LinJob *jb = arg;
  LinCtx *cx = jb->cx;
  size_t n = cx->n, nf = cx->nf;
  double *buf = malloc(sizeof(double) * (13 * n + nf * NS + 1));
  unsigned char *pres = malloc(2 * n + 1);
  AdSmoother *w = ad_smoother_new(n);
  AdStatus status = buf && pres && w ? AD_OK : AD_ERR_NOMEM;
  double *ds = buf + 13 * n;
  for (int b = jb->t; status == AD_OK && b < cx->n_blocks; b += jb->n_threads) {
    double *part = cx->part + (size_t)b * nf * NS * 2;
    for (int d = b * LIN_BLOCK; status == AD_OK && d < (b + 1) * LIN_BLOCK && d < cx->n_draws;
         d++) {
      status = lin_draw(cx, d, ds, buf, pres, w);
      for (size_t i = 0; status == AD_OK && i < nf * NS; i++) {
        part[2 * i] += ds[i];
        part[2 * i + 1] += ds[i] * ds[i];
      }
    }
  }
  free(buf);
  free(pres);
  ad_smoother_free(w);
  jb->status = status;
  return 0;
}

/* fn on n_threads threads (job t on thread t, the first on this one). */
static AdStatus run_threads(LinJob *jobs, int nt, thrd_start_t fn)
{
  thrd_t th[9];
  int started[9] = {0};
  for (int t = 1; t < nt; t++)
    started[t] = thrd_create(&th[t], fn, &jobs[t]) == thrd_success;
  fn(&jobs[0]);
  for (int t = 1; t < nt; t++) {
    if (started[t])
      thrd_join(th[t], NULL);
    else
      fn(&jobs[t]);
  }
  for (int t = 0; t < nt; t++)
    if (jobs[t].status != AD_OK)
      return jobs[t].status;
  return AD_OK;
}

AdStatus ad_unc_linear_marker_var(double *var, const AdUncBlock *proto, const double *cut,
                                  int n_draws, size_t nf, AdError *err)
{
  const AdAnalysisOptions *aopt = proto->aopt;
  if (aopt->smooth.method == AD_SMOOTH_BUTTERWORTH)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "uncertainty: the linear method needs spline smoothing of the markers");
  const AdTrc *dy = proto->dy;
  size_t n = dy->n_frames;
  LinCtx cx;
  memset(&cx, 0, sizeof cx);
  cx.proto = proto;
  cx.n = n;
  cx.nf = nf;
  cx.n_draws = n_draws < 2 ? 2 : n_draws;
  cx.n_blocks = (cx.n_draws + LIN_BLOCK - 1) / LIN_BLOCK;
  for (int k = 0; k < 9; k++) {
    int mi = ad_trc_find(dy, aopt->protocol.name[AD_MK_DYNAMIC + k]);
    int have = mi >= 0;
    for (int c = 0; have && c < 3; c++) {
      cx.fc[3 * k + c] = cut[(size_t)mi * 3 + (size_t)c];
      have = cx.fc[3 * k + c] > 0.0 && cx.fc[3 * k + c] < 0.4 * dy->rate_hz;
    }
    cx.mk[k] = have ? mi : -1;
  }
  cx.g = calloc(27 * nf * NS * 3 + 1, sizeof(double));
  cx.hp = calloc(nf * NS * 3 + 1, sizeof(double));
  cx.ga = calloc(54 * n + 1, sizeof(double));
  cx.gb = cx.ga ? cx.ga + 27 * n : NULL;
  cx.bad = calloc(nf * NS + 1, 1);
  cx.sig0 = malloc(sizeof(double) * (n + 1));
  cx.ppres = calloc(n + 1, 1);
  cx.part = calloc((size_t)cx.n_blocks * nf * NS * 2 + 1, sizeof(double));
  cx.sigb = malloc(sizeof(double) * (n + 1));
  AdStatus status =
      cx.g && cx.hp && cx.ga && cx.bad && cx.sig0 && cx.sigb && cx.ppres && cx.part ? AD_OK
                                                                                    : AD_ERR_NOMEM;
  if (status == AD_OK && !ad_unc_lin_nominal_pronation(&cx, NULL)) {
    free(cx.sig0);
    cx.sig0 = NULL;
    memset(cx.ga, 0, sizeof(double) * 27 * n);
  }
  int nt = proto->uopt->n_threads;
  nt = nt < 1 ? 1 : nt > 9 ? 9 : nt;
  LinJob jobs[9];
  for (int t = 0; t < nt; t++)
    jobs[t] = (LinJob){&cx, t, nt, -1, AD_OK};
  if (status == AD_OK) {
    status = run_threads(jobs, nt, ad_unc_lin_steps);
    if (status == AD_ERR_DEGENERATE)
      for (int t = 0; t < nt; t++)
        if (jobs[t].status == AD_ERR_DEGENERATE) {
          if (jobs[t].failed_marker >= 0)
            ad_error_set(err, status, "uncertainty: a linearisation step of marker %s failed",
                         dy->names[jobs[t].failed_marker]);
          else
            ad_error_set(err, status,
                         "uncertainty: a linearisation step of the pronation failed");
          break;
        }
  }
  /* A series without a value in some step has none here. */
  for (size_t i = 0; status == AD_OK && i < nf * NS; i++)
    for (int c = 0; c < 28; c++) {
      double *g = c < 27 ? cx.g + (size_t)c * nf * NS * 3 : cx.hp;
      g += (i / NS) * 3 * NS + i % NS;
      if (isnan(g[0])) {
        cx.bad[i] = 1;
        g[0] = g[NS] = g[2 * NS] = 0.0;
      }
    }
  if (status == AD_OK) {
    status = run_threads(jobs, nt, lin_draws);
    if (status == AD_ERR_DEGENERATE)
      ad_error_set(err, status, "uncertainty: smoothing the linear method's noise draws failed");
  }
  for (size_t i = 0; status == AD_OK && i < nf * NS; i++) {
    double s1 = 0.0, s2 = 0.0;
    for (int b = 0; b < cx.n_blocks; b++) {
      s1 += cx.part[((size_t)b * nf * NS + i) * 2];
      s2 += cx.part[((size_t)b * nf * NS + i) * 2 + 1];
    }
    double m = s1 / cx.n_draws;
    var[i] = cx.bad[i] ? (double)NAN : fmax(s2 / cx.n_draws - m * m, 0.0) * cx.n_draws /
                                           (cx.n_draws - 1);
  }
  if (status == AD_ERR_NOMEM)
    ad_error_set(err, status, "out of memory for the linear bands");
  free(cx.g);
  free(cx.hp);
  free(cx.ga);
  free(cx.bad);
  free(cx.sig0);
  free(cx.sigb);
  free(cx.ppres);
  free(cx.part);
  return status;
}

