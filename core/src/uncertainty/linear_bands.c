/* linear_bands.c — the first-order (linearised) variance of every series
 * under the markers source (AdUncOptions.method = AD_UNC_METHOD_LINEAR).
 *
 * Model. The kinematics smooths each of the 27 dynamic marker coordinates
 * (marker_smoothing.c) and, frame by frame, fits the model to their
 * positions, velocities and accelerations (consistent.c); so, to first
 * order, the deviation of series k at frame f is
 *   δs_k(f) = Σ_c g_{c,k}(f) · (δx_c(f), δẋ_c(f), δẍ_c(f)),
 * with (δx, δẋ, δẍ)_c the smoothed noise of coordinate c and its
 * derivatives. The coordinates' noise is independent, so
 *   Var s_k(f) = Σ_c g_{c,k}(f)ᵀ C_c(f) g_{c,k}(f),
 * C_c(f) the 3 × 3 covariance of the smoothed noise at frame f.
 *  - g: a quintic spline (the default) reproduces an added offset, ramp and
 *    parabola exactly, and GCV's choice does not move (they lie in the
 *    penalty's null space); so three central differences per coordinate,
 *    ±ε·(1, u, u²) with u = (t − t_mid) / h, h the half duration, give
 *    D_j = ∂s/∂(x, ẋ, ẍ) · (basis j's value, slope, curvature) at every
 *    frame at once, and g solves that triangular system: 27 × 3 × 2 = 162
 *    analyses.
 *  - C_c: n_draws draws of N(0, σ²) on the coordinate's present frames,
 *    smoothed at the nominal's own cut-off (ad_smooth_many_at): the sample
 *    covariance of value, slope and curvature per frame (cheap: no
 *    analysis).
 * Left out by construction: the spread of GCV's choice between samples
 * and the pronation's own smoothing over the trial (consistent.c step 4),
 * which are not local; the bias term stays Monte Carlo (monte_carlo.c).
 * Measured (bench-unc-linear, README "Uncertainty"): as calibrated as
 * Monte Carlo with the raw kinematics; not with the consistent one (the
 * pronation refit): up to 12× too wide there.
 *
 * Pipeline position: the uncertainty stage (monte_carlo.c calls it).
 */
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

/* Half-amplitude of the difference steps, m (0.2 mm: far below the noise,
 * far above the pose fit's tolerance). */
#define LIN_EPS 2e-4

/* C_c(f) for the dynamic marker m of trc (3 coordinates): cov (nf × 3 × 6:
 * xx xv xa vv va aa per frame and coordinate; NaN where not smoothed). */
static AdStatus smoothed_noise_cov(double *cov, const AdTrc *trc, size_t m, const double cut[3],
                                   const AdSmoothOptions *so, double sigma, int n_draws,
                                   AdRng *rng, AdSmoother *w)
{
  size_t n = trc->n_frames;
  double *y = malloc(sizeof(double) * (12 * n + 1));
  unsigned char *pres = malloc(2 * n + 1);
  if (!y || !pres) {
    free(y);
    free(pres);
    return AD_ERR_NOMEM;
  }
  double *s = y + 3 * n, *sd = s + 3 * n, *sdd = sd + 3 * n;
  unsigned char *valid = pres + n;
  for (size_t f = 0; f < n; f++) {
    size_t i = f * trc->n_markers + m;
    pres[f] = trc->valid[i] && isfinite(trc->xyz_m[i * 3]);
  }
  memset(cov, 0, sizeof(double) * n * 18);
  int ok = 0;
  for (int d = 0; d < n_draws; d++) {
    for (size_t q = 0; q < 3 * n; q++)
      y[q] = pres[q % n] ? sigma * ad_rng_gauss(rng) : 0.0;
    if (ad_smooth_many_at(w, so, cut, trc->rate_hz, n, 3, y, pres, s, sd, sdd, valid, NULL,
                          NULL) != AD_OK)
      continue;
    ok++;
    for (int c = 0; c < 3; c++)
      for (size_t f = 0; f < n; f++) {
        double x = s[(size_t)c * n + f], v = sd[(size_t)c * n + f], a = sdd[(size_t)c * n + f];
        double *o = cov + (f * 3 + (size_t)c) * 6;
        if (!valid[f]) {
          o[0] = NAN;
          continue;
        }
        o[0] += x * x;
        o[1] += x * v;
        o[2] += x * a;
        o[3] += v * v;
        o[4] += v * a;
        o[5] += a * a;
      }
  }
  for (size_t q = 0; q < n * 18; q++)
    cov[q] = ok >= 2 ? cov[q] / ok : (double)NAN;
  free(y);
  free(pres);
  return AD_OK;
}

/* The 22 series of analysis a at every frame (nf × NS; NaN where invalid). */
static void all_series(double *out, const AdAnalysis *a, size_t nf)
{
  for (size_t f = 0; f < nf; f++)
    for (int k = 0; k < NS; k++)
      out[f * NS + (size_t)k] =
          f < a->n_frames && a->valid[f] ? ad_unc_series_value(a, f, k) : (double)NAN;
}

/* One thread's share of the markers (k ≡ t mod n_threads), its own
 * buffers and its own sum of the variance (added in thread order, so the
 * result does not depend on the timing). */
typedef struct {
  const AdUncBlock *proto;
  const double *cut;
  int n_draws, t, n_threads;
  size_t nf;
  double *var;           /* nf × NS, this thread's sum */
  int failed_marker;     /* −1, or the trc marker whose step failed */
  AdStatus status;
} LinJob;

static int lin_run(void *arg)
{
  LinJob *jb = arg;
  const AdUncBlock *proto = jb->proto;
  const AdTrc *dy = proto->dy;
  const AdAnalysisOptions *aopt = proto->aopt;
  size_t nf = jb->nf, n = dy->n_frames;
  double t0 = dy->time_s[0], t1 = dy->time_s[n - 1];
  double tm = 0.5 * (t0 + t1), h = 0.5 * (t1 - t0);
  double *var = jb->var;
  AdTrc *work = ad_unc_trc_clone(dy);
  double *cov = malloc(sizeof(double) * (n * 18 + 1));
  double *dp = malloc(sizeof(double) * (nf * NS * 3 + 1));
  double *sp = malloc(sizeof(double) * (nf * NS + 1));
  AdSmoother *w = ad_smoother_new(n);
  AdStatus status = work && cov && dp && sp && w ? AD_OK : AD_ERR_NOMEM;
  AdAnalysisOptions o = *aopt;
  o.smooth.workspace = w;
  o.anthro_perturb = NULL;
  for (int k = jb->t; status == AD_OK && k < 9; k += jb->n_threads) {
    int mi = ad_trc_find(dy, aopt->protocol.name[AD_MK_DYNAMIC + k]);
    if (mi < 0)
      continue;
    size_t m = (size_t)mi;
    double fc[3];
    int have = 1;
    for (int c = 0; c < 3; c++) {
      fc[c] = jb->cut[m * 3 + (size_t)c];
      have &= fc[c] > 0.0 && fc[c] < 0.4 * dy->rate_hz;
    }
    if (!have)
      continue;
    /* Each marker its own noise stream: the same draws on any thread. */
    AdRng rng;
    ad_rng_seed(&rng, proto->uopt->seed ^
                          (0x6c696e6561720000ull + 0x9e3779b97f4a7c15ull * (uint64_t)(k + 1)));
    status =
        smoothed_noise_cov(cov, dy, m, fc, &aopt->smooth, proto->sigma, jb->n_draws, &rng, w);
    for (int c = 0; status == AD_OK && c < 3; c++) {
      /* D_j, j = offset, ramp, parabola: central differences. */
      for (int j = 0; status == AD_OK && j < 3; j++) {
        for (int sign = -1; sign <= 1; sign += 2) {
          memcpy(work->xyz_m, dy->xyz_m, sizeof(double) * 3 * n * dy->n_markers);
          for (size_t f = 0; f < n; f++) {
            double u = (dy->time_s[f] - tm) / h, b = j == 0 ? 1.0 : j == 1 ? u : u * u;
            work->xyz_m[(f * dy->n_markers + m) * 3 + (size_t)c] += sign * LIN_EPS * b;
          }
          AdAnalysis *a = NULL;
          if (ad_analysis_run(&a, proto->st, work, &o, NULL) != AD_OK) {
            status = AD_ERR_DEGENERATE;
            jb->failed_marker = (int)m;
            break;
          }
          all_series(sp, a, nf);
          ad_analysis_free(a);
          double *d = dp + (size_t)j * nf * NS;
          for (size_t i = 0; i < nf * NS; i++)
            d[i] = sign < 0 ? -sp[i] : (d[i] + sp[i]) / (2.0 * LIN_EPS);
        }
      }
      if (status != AD_OK)
        break;
      for (size_t f = 0; f < nf && f < n; f++) {
        const double *C = cov + (f * 3 + (size_t)c) * 6;
        double u = (dy->time_s[f] - tm) / h;
        for (int q = 0; q < NS; q++) {
          size_t i = f * NS + (size_t)q;
          if (!isfinite(C[0]) || !isfinite(dp[i]) || !isfinite(dp[nf * NS + i]) ||
              !isfinite(dp[2 * nf * NS + i])) {
            if (!isfinite(dp[i]))
              var[i] = NAN;
            continue;
          }
          /* D1 = gx; D2 = gx u + gv / h; D3 = gx u² + 2 u gv / h + 2 ga / h². */
          double gx = dp[i];
          double gv = h * (dp[nf * NS + i] - gx * u);
          double ga = 0.5 * h * h * (dp[2 * nf * NS + i] - gx * u * u - 2.0 * u * gv / h);
          var[i] += gx * gx * C[0] + 2.0 * gx * gv * C[1] + 2.0 * gx * ga * C[2] +
                    gv * gv * C[3] + 2.0 * gv * ga * C[4] + ga * ga * C[5];
        }
      }
    }
  }
  ad_trc_free(work);
  free(cov);
  free(dp);
  free(sp);
  ad_smoother_free(w);
  jb->status = status;
  return 0;
}

AdStatus ad_unc_linear_marker_var(double *var, const AdUncBlock *proto, const double *cut,
                                  int n_draws, size_t nf, AdError *err)
{
  const AdAnalysisOptions *aopt = proto->aopt;
  if (aopt->smooth.method == AD_SMOOTH_BUTTERWORTH)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "uncertainty: the linear method needs spline smoothing of the markers");
  int nt = proto->uopt->n_threads;
  nt = nt < 1 ? 1 : nt > 9 ? 9 : nt;
  LinJob jobs[9];
  thrd_t th[9];
  int started[9] = {0};
  AdStatus status = AD_OK;
  for (int t = 0; t < nt; t++) {
    jobs[t] = (LinJob){proto, cut, n_draws, t, nt, nf, NULL, -1, AD_OK};
    jobs[t].var = t == 0 ? var : calloc(nf * NS + 1, sizeof(double));
    if (!jobs[t].var)
      status = AD_ERR_NOMEM;
  }
  for (size_t i = 0; i < nf * NS; i++)
    var[i] = 0.0;
  for (int t = 1; status == AD_OK && t < nt; t++)
    started[t] = thrd_create(&th[t], lin_run, &jobs[t]) == thrd_success;
  if (status == AD_OK)
    lin_run(&jobs[0]);
  for (int t = 1; status == AD_OK && t < nt; t++) {
    if (started[t])
      thrd_join(th[t], NULL);
    else
      lin_run(&jobs[t]);
  }
  for (int t = 0; status == AD_OK && t < nt; t++)
    if (jobs[t].status != AD_OK) {
      status = jobs[t].status;
      if (status == AD_ERR_DEGENERATE)
        ad_error_set(err, status, "uncertainty: a linearisation step of marker %s failed",
                     proto->dy->names[jobs[t].failed_marker]);
      break;
    }
  for (int t = 1; t < nt; t++) {
    for (size_t i = 0; status == AD_OK && i < nf * NS; i++)
      var[i] += jobs[t].var[i];
    free(jobs[t].var);
  }
  if (status == AD_ERR_NOMEM)
    ad_error_set(err, status, "out of memory for the linear bands");
  return status;
}
