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
 * Pipeline position: the uncertainty stage (monte_carlo.c calls it).
 */
#include "unc_internal.h"

#include "armdyn/lab_axes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

/* Half-amplitude of the difference steps, m or rad (0.2 mm: far below the
 * noise, far above the pose fit's tolerance). */
#define LIN_EPS 2e-4
/* Draws per partial sum (the sums are added in draw order: the result does
 * not depend on the thread count). */
#define LIN_BLOCK 25

typedef struct {
  const AdUncBlock *proto;
  size_t n, nf;          /* trial frames, series frames */
  int mk[9];             /* TRC index of dynamic marker k, −1 when not linearised */
  double fc[27];         /* the nominal's cut-offs, kinematics order */
  double *g;             /* 27 × nf × 3 × NS: gx, gv, ga per coordinate (solve_g) */
  double *hp;            /* nf × 3 × NS: the same for the smoothed pronation */
  double *ga, *gb;       /* 27 × n: a_c, b_c (rad/m, TRC frame) */
  unsigned char *bad;    /* nf × NS: a step's analysis had no value */
  double *sig0;          /* n: the nominal's per-frame pronation; NULL: none */
  double *sigb;          /* n: the same refitted to the smoothed markers (the samples' base) */
  unsigned char *ppres;  /* n: its present frames */
  double fp;             /* Hz: its cut-off */
  int n_draws, n_blocks;
  double *part;          /* n_blocks × nf × NS × 2 partial sums of δs and δs² */
} LinCtx;

typedef struct {
  LinCtx *cx;
  int t, n_threads;
  int failed_marker; /* −1, or the TRC marker whose step failed */
  AdStatus status;
} LinJob;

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

static int lin_steps(void *arg)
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
      r[f] = cx->ppres[f] ? cx->sigb[f] + r[f] : 0.0;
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

/* The nominal's pronation signal, its cut-off and the refit's gains a_c
 * turned into the TRC frame (the analysis frame is the TRC's turned by the
 * lab axes, moved to the static origin and, for a left arm, mirrored in y:
 * a_TRC = Rᵀ M a_analysis). 0 when the kinematics has no such step. */
static int nominal_pronation(LinCtx *cx, AdError *err)
{
  const AdUncBlock *proto = cx->proto;
  size_t n = cx->n;
  double *gan = malloc(sizeof(double) * (27 * n + 1));
  AdPronationProbe probe = {cx->sig0, gan, NULL, NAN};
  AdAnalysisOptions o = *proto->aopt;
  o.anthro_perturb = NULL;
  o.smooth.pronation_probe = &probe;
  for (size_t f = 0; f < n; f++)
    cx->sig0[f] = NAN;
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
  if (status == AD_OK && !nominal_pronation(&cx, NULL)) {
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
    status = run_threads(jobs, nt, lin_steps);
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
