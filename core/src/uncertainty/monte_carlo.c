/* monte_carlo.c — ad_unc_run(): the noise levels, the Monte Carlo of all
 * sources (mc_samples.c), per-frame bands and peak bands from the
 * samples' spread, and the sensitivity table (see uncertainty.h for the
 * model of each source).
 *
 * Pipeline position: the uncertainty stage, after the nominal analysis.
 */
#include "armdyn/uncertainty.h"
#include "unc_internal.h"

#include "armdyn/lab_axes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* z of the two-sided band of coverage level: Φ(z) = (1 + level) / 2. */
static double band_z(double level)
{
  double lo = 0.0, hi = 10.0, p = 0.5 * (1.0 + level);
  for (int it = 0; it < 100; it++) {
    double mid = 0.5 * (lo + hi);
    if (0.5 * erfc(-mid / sqrt(2.0)) < p)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* σ_s: pooled scatter of the static trial's protocol markers about their
 * means; 0 when it has fewer than 3 frames. */
static double static_scatter(const AdTrc *t, const AdProtocol *p)
{
  double ss = 0.0, dof = 0.0;
  for (int r = 0; r < AD_MK_N_ROLES; r++) {
    int m = ad_trc_find(t, p->name[r]);
    if (m < 0)
      continue;
    for (int c = 0; c < 3; c++) {
      double sum = 0.0, sum2 = 0.0;
      int k = 0;
      for (size_t f = 0; f < t->n_frames; f++) {
        size_t i = f * t->n_markers + (size_t)m;
        double v = t->xyz_m[i * 3 + (size_t)c];
        if (t->valid[i] && isfinite(v)) {
          sum += v;
          sum2 += v * v;
          k++;
        }
      }
      if (k >= 3) {
        double mean = sum / k;
        ss += fmax(sum2 - k * mean * mean, 0.0);
        dof += k - 1;
      }
    }
  }
  return dof >= 2.0 ? sqrt(ss / dof) : 0.0;
}

/* NaN for the ±HUGE_VAL of an empty maximum. */
static double finite_or_nan(double v)
{
  return isfinite(v) ? v : (double)NAN;
}

/* Band of a per-sample scalar (slot `slot` of the samples' records) about
 * its nominal value: the spread, plus the smoothing's bias as for the
 * frames (uncertainty.h). */
static AdUncScalar scalar_band(const double *rec, size_t slot, const AdUncOptions *uopt,
                               double value, double z)
{
  double s1 = 0.0, s2 = 0.0;
  int n = 0;
  for (int i = 0; i < uopt->n_samples; i++) {
    double p = rec[(size_t)i * AD_UNC_STRIDE + slot];
    if (isfinite(p)) {
      s1 += p;
      s2 += p * p;
      n++;
    }
  }
  AdUncScalar o = {value, (double)NAN, (double)NAN};
  if (n < 2 || !isfinite(value))
    return o;
  double var = fmax((s2 - s1 * s1 / n) / (n - 1), 0.0);
  if (uopt->sources & AD_UNC_MARKERS) {
    double bias = s1 / n - value;
    var += fmax(bias * bias - var / n, 0.0);
  }
  o.lo = value - z * sqrt(var);
  o.hi = value + z * sqrt(var);
  return o;
}

static AdStatus check_options(const AdUncOptions *u, int two_d, AdError *err)
{
  if (u->n_samples < 2 || u->n_samples > 1000000)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "uncertainty: %d samples (2 to 1000000)",
                        u->n_samples);
  if (u->n_threads < 1 || u->n_threads > 64 || !(u->level > 0.5 && u->level < 0.9999) ||
      u->sensitivity_samples < 0 || !(u->marker_noise_m >= 0.0 && u->marker_noise_m < 0.1) ||
      !(u->static_noise_m >= 0.0 && u->static_noise_m < 0.1))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "uncertainty: bad options");
  if ((u->sources & AD_UNC_CALIBRATION) && !two_d)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "uncertainty: the calibration source needs the 2D observations and "
                        "the calibration; 3D marker input has neither");
  if ((u->sources & (AD_UNC_MARKERS | AD_UNC_STATIC | AD_UNC_ANTHROPOMETRY |
                     AD_UNC_CALIBRATION)) == 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "uncertainty: no source to propagate");
  if (u->method != AD_UNC_METHOD_MC && u->method != AD_UNC_METHOD_LINEAR &&
      u->method != AD_UNC_METHOD_AUTO)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "uncertainty: unknown method %d", (int)u->method);
  if (u->method == AD_UNC_METHOD_LINEAR && two_d)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "uncertainty: the linear method is for 3D marker input only");
  return AD_OK;
}

AdStatus ad_unc_run(AdUncResult **out, const AdAnalysis *nominal, const AdTrc *static_trc,
                    const AdTrc *dynamic_trc, const AdAnalysisOptions *aopt,
                    const AdUncOptions *uopt, AdError *err)
{
  return ad_unc_run_impl(out, nominal, static_trc, dynamic_trc, aopt, uopt, NULL, err);
}

AdStatus ad_unc_run_impl(AdUncResult **out, const AdAnalysis *nominal, const AdTrc *static_trc,
                         const AdTrc *dynamic_trc, const AdAnalysisOptions *aopt,
                         const AdUncOptions *uopt, AdUnc2DCtx *ctx, AdError *err)
{
  AD_ASSERT(out && nominal && static_trc && dynamic_trc && aopt && uopt);
  *out = NULL;
  AdStatus status = check_options(uopt, ctx != NULL, err);
  if (status != AD_OK)
    return status;
  /* The linear method (linear_bands.c): its Monte Carlo run, for the
   * smoothing's bias, the peaks and the other sources, is a small one. */
  if (uopt->method == AD_UNC_METHOD_LINEAR && aopt->path != AD_KIN_CONSISTENT &&
      aopt->path != AD_KIN_RAW)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "uncertainty: the linear method needs the consistent or the raw "
                        "kinematics");
  /* The first order's steps and draws are indexed by the trial's frames:
   * not with a time window (the analysis' frames a part of them). */
  size_t first = 0;
  int windowed =
      ad_trc_window(dynamic_trc, aopt->from_s, aopt->to_s, &first) < dynamic_trc->n_frames;
  if (uopt->method == AD_UNC_METHOD_LINEAR && windowed)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "uncertainty: the linear method does not take a time window; use "
                        "Monte Carlo");
  AdUncOptions uo_linear = *uopt;
  int linear = uopt->method == AD_UNC_METHOD_LINEAR;
  if (uopt->method == AD_UNC_METHOD_AUTO)
    linear = !ctx && !windowed && (uopt->sources & AD_UNC_MARKERS) &&
             aopt->smooth.method != AD_SMOOTH_BUTTERWORTH &&
             (aopt->path == AD_KIN_CONSISTENT || aopt->path == AD_KIN_RAW) &&
             uopt->n_samples >= AD_UNC_LINEAR_FROM;
  if (linear && uo_linear.n_samples > AD_UNC_LINEAR_MC)
    uo_linear.n_samples = AD_UNC_LINEAR_MC;
  uopt = &uo_linear;
  size_t nf = nominal->n_frames;
  AdUncResult *r = calloc(1, sizeof *r);
  if (!r)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  r->n_frames = nf;
  r->sources = uopt->sources;
  r->method = linear && (uopt->sources & AD_UNC_MARKERS) ? AD_UNC_METHOD_LINEAR : AD_UNC_METHOD_MC;
  r->lo = malloc(sizeof(double) * (nf * NS + 1));
  r->hi = malloc(sizeof(double) * (nf * NS + 1));
  r->sd = malloc(sizeof(double) * (nf * NS + 1));
  int n_sens = uopt->sensitivity_samples;
  int n_peaks = uopt->n_samples > n_sens ? uopt->n_samples : n_sens;
  double *peaks = malloc(sizeof(double) * ((size_t)n_peaks * AD_UNC_STRIDE + 1));
  AdUncSums total = {NULL, NULL, NULL}, other = {NULL, NULL, NULL};
  double *linvar = NULL;
  AdTrc *base = NULL, *base2 = NULL;
  unsigned char *hull_frames = NULL;
  double *padd = NULL;
  double *cut = malloc(sizeof(double) * (dynamic_trc->n_markers * 3 + 1));
  if (!cut || !r->lo || !r->hi || !r->sd || !peaks) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", nf);
    goto fail;
  }
  /* The noise levels, and the smoothed markers that the marker noise is
   * added to (a parametric bootstrap: each sample then carries the noise
   * of the data once, not twice, so its smoothing is chosen as the data's). */
  double sigma_est = 0.0;
  base = ad_unc_trc_clone(dynamic_trc);
  if (!base) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", nf);
    goto fail;
  }
  memcpy(base->xyz_m, dynamic_trc->xyz_m,
         sizeof(double) * 3 * dynamic_trc->n_frames * dynamic_trc->n_markers);
  base2 = ad_unc_trc_clone(dynamic_trc);
  if (!base2) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", nf);
    goto fail;
  }
  memcpy(base2->xyz_m, dynamic_trc->xyz_m,
         sizeof(double) * 3 * dynamic_trc->n_frames * dynamic_trc->n_markers);
  status = ad_unc_smooth_markers(&sigma_est, base, base2, cut, dynamic_trc, &aopt->protocol,
                                 &aopt->smooth, err);
  if (status != AD_OK)
    goto fail;
  r->marker_noise_m = uopt->marker_noise_m;
  if (r->marker_noise_m == 0.0) {
    r->marker_noise_m = sigma_est;
    r->marker_noise_estimated = 1;
  }
  r->static_noise_m = uopt->static_noise_m > 0.0 ? uopt->static_noise_m
                                                 : static_scatter(static_trc, &aopt->protocol);
  if (r->static_noise_m == 0.0)
    r->static_noise_m = r->marker_noise_m;
  double rs = 0.0;
  int nr = 0;
  for (size_t i = 0; i < nf * 3; i++)
    if (nominal->valid[i / 3] && isfinite(nominal->kin->residual_m[i])) {
      rs += nominal->kin->residual_m[i] * nominal->kin->residual_m[i];
      nr++;
    }
  r->fit_residual_m = nr > 0 ? sqrt(rs / nr) : (double)NAN;
  if (ctx) {
    /* 2D: the pixel noise levels, and the smoothed markers seen by the
     * nominal cameras as the base the pixel noise is added to. */
    r->n_cams = ctx->in->n_cams;
    for (size_t c = 0; c < ctx->in->n_cams; c++) {
      r->sigma_px[c] = ctx->sigma_px[c];
      r->calib_sigma_px[c] = ctx->sigma_cal[c];
    }
    ctx->base_dyn_uv = ad_unc_project_base(ctx, base);
    if (!ctx->base_dyn_uv) {
      status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", nf);
      goto fail;
    }
  }

  AdUncBlock proto;
  memset(&proto, 0, sizeof proto);
  proto.nominal = nominal;
  proto.st = static_trc;
  proto.dy = dynamic_trc;
  proto.dy_base = base;
  proto.two_d = ctx;
  /* Only hand positions near the nominal hull's surface can span a
   * sample's hull: 3 cm is about ten times the hand's spread at 3 mm of
   * marker noise (the whole path is used when that fails). */
  hull_frames = ad_unc_hull_frames(nominal, 0.03);
  proto.hull_frames = hull_frames;
  double marker_cut[27];
  if (uopt->fixed_smoothing && ad_unc_marker_cutoffs(marker_cut, cut, dynamic_trc, &aopt->protocol))
    proto.marker_cut = marker_cut;
  proto.aopt = aopt;
  proto.uopt = uopt;
  /* The pronation step's base (pronation_base.c), for 3D marker input
   * (from video, ad_unc_run_2d, measured and left out: README "Uncertainty"). */
  padd = malloc(sizeof(double) * (2 * dynamic_trc->n_frames + 1));
  if (!padd) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", nf);
    goto fail;
  }
  if (!ctx && (uopt->sources & AD_UNC_MARKERS) &&
      ad_unc_pronation_base(padd, padd + dynamic_trc->n_frames, &proto, base, base2)) {
    proto.pron_add = padd;
    proto.pron_add2 = padd + dynamic_trc->n_frames;
  }
  proto.sigma = r->marker_noise_m;
  proto.sigma_s = r->static_noise_m;

  /* The band: all sources together (the only run whose workspace volumes
   * are used). */
  proto.sources = uopt->sources;
  proto.want_volume = 1;
  status = ad_unc_run_mc(&total, peaks, &r->n_samples, &r->n_failed, proto, uopt->n_samples,
                  uopt->n_threads);
  if (status != AD_OK) {
    ad_error_set(err, status, "out of memory for the Monte Carlo samples");
    goto fail;
  }
  if (r->n_samples < 2) {
    status = ad_error_set(err, AD_ERR_DEGENERATE,
                          "uncertainty: only %d of %d perturbed analyses succeeded",
                          r->n_samples, uopt->n_samples);
    goto fail;
  }
  /* The smoothing's bias, which a spread cannot show: the samples, made
   * from the smoothed markers, are smoothed once more; their mean shift
   * from the analysis of that noise-free base (the bootstrap world's
   * truth) is the bias of smoothing a signal as curved as the base,
   * divided by the smoother's gain λ (smoothing_bias.c) for the curvature
   * the base has already lost. Its square, less its own Monte Carlo
   * variance and less the variance that the data's noise puts into it
   * (bias_noise.c: without that the bands were ≈ 1.3× too wide where the
   * true bias is small), is added to the spread's (so the band's
   * half-width is z times the root mean square error). Measured on the virtual lab
   * (tests/core/uncertainty): see README "Uncertainty". */
  proto.want_volume = 0;
  if (linear && (uopt->sources & AD_UNC_MARKERS)) {
    /* First order for the markers; the other sources alone by Monte Carlo. */
    linvar = malloc(sizeof(double) * (nf * NS + 1));
    status = linvar ? ad_unc_linear_marker_var(linvar, &proto, cut, AD_UNC_LINEAR_DRAWS, nf, err)
                    : ad_error_set(err, AD_ERR_NOMEM, "out of memory for the linear bands");
    if (status != AD_OK)
      goto fail;
    if (uopt->sources & ~(unsigned)AD_UNC_MARKERS) {
      int done = 0, failed = 0;
      double *opeaks = malloc(sizeof(double) * ((size_t)uopt->n_samples * AD_UNC_STRIDE + 1));
      if (!opeaks) {
        status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for the Monte Carlo samples");
        goto fail;
      }
      proto.sources = uopt->sources & ~(unsigned)AD_UNC_MARKERS;
      proto.stream = 0x6f746865ull << 24;
      status = ad_unc_run_mc(&other, opeaks, &done, &failed, proto, uopt->n_samples,
                             uopt->n_threads);
      free(opeaks);
      proto.sources = uopt->sources;
      proto.stream = 0;
      if (status != AD_OK) {
        ad_error_set(err, status, "out of memory for the Monte Carlo samples");
        goto fail;
      }
    }
  }
  double z = band_z(uopt->level), lam[NS];
  for (int k = 0; k < NS; k++)
    lam[k] = 1.0;
  double *d1 = NULL, *nv = NULL;
  if (uopt->sources & AD_UNC_MARKERS) {
    d1 = malloc(sizeof(double) * (nf * NS + 1));
    nv = malloc(sizeof(double) * (nf * NS + 1));
    status = d1 && nv ? ad_unc_base_shift(d1, &proto, base, nf) : AD_ERR_NOMEM;
    if (status == AD_OK)
      status = ad_unc_bias_noise(nv, &proto, cut, AD_UNC_NOISE_DRAWS, nf);
    if (status != AD_OK) {
      free(d1);
      free(nv);
      ad_error_set(err, status, "out of memory for the Monte Carlo samples");
      goto fail;
    }
    int n2 = uopt->n_samples / 4 < 8 ? 8 : uopt->n_samples / 4 > 50 ? 50 : uopt->n_samples / 4;
    status = ad_unc_bias_gain(lam, &total, d1, proto, base2, n2, uopt->n_threads, nf);
    if (status != AD_OK) {
      free(d1);
      free(nv);
      ad_error_set(err, status, "out of memory for the Monte Carlo samples");
      goto fail;
    }
  }
  for (size_t f = 0; f < nf; f++)
    for (int k = 0; k < NS; k++) {
      size_t i = f * NS + (size_t)k;
      double s2 = ad_unc_sums_var(&total, f, k), v = ad_unc_series_value(nominal, f, k);
      double s2mc = s2;
      if (linvar && isfinite(linvar[i]) && isfinite(s2))
        s2 = linvar[i] + (other.n ? ad_unc_sums_var(&other, f, k) : 0.0);
      if ((uopt->sources & AD_UNC_MARKERS) && isfinite(s2)) {
        /* b1² less its Monte Carlo variance and the data's own noise in it
         * (bias_noise.c), then divided by λ². */
        double d = d1 && isfinite(d1[i]) ? d1[i] : 0.0;
        double b1 = total.s1[i] / total.n[f] - d;
        s2 += fmax(b1 * b1 - s2mc / total.n[f] - nv[i], 0.0) / (lam[k] * lam[k]);
      }
      double s = sqrt(s2);
      r->sd[i] = isfinite(v) ? s : (double)NAN;
      r->lo[i] = v - z * r->sd[i];
      r->hi[i] = v + z * r->sd[i];
      /* The hand speed is a magnitude: its band stops at 0 m/s. */
      if (k == AD_UNC_SERIES_HAND_SPEED && r->lo[i] < 0.0)
        r->lo[i] = 0.0;
    }
  free(d1);
  free(nv);
  free(linvar);
  linvar = NULL;
  ad_unc_sums_free(&other);
  other.s1 = other.s2 = NULL;
  other.n = NULL;
  for (int k = 0; k < NS; k++) {
    double vmax = -HUGE_VAL, vmin = HUGE_VAL;
    for (size_t f = 0; f < nf; f++)
      if (nominal->valid[f]) {
        vmax = fmax(vmax, ad_unc_series_value(nominal, f, k));
        vmin = fmin(vmin, ad_unc_series_value(nominal, f, k));
      }
    r->peak_max[k] = scalar_band(peaks, 2 * (size_t)k, uopt, finite_or_nan(vmax), z);
    r->peak_min[k] = scalar_band(peaks, 2 * (size_t)k + 1, uopt, finite_or_nan(vmin), z);
  }
  r->workspace_volume =
      scalar_band(peaks, 2 * NS, uopt, ad_unc_workspace_volume(nominal, hull_frames), z);
  ad_unc_sums_free(&total);
  total.s1 = total.s2 = NULL;
  total.n = NULL;

  /* Sensitivity: each source alone; shares of the summed variance. */
  double var[AD_UNC_N_SOURCES][NS];
  for (int s = 0; s < AD_UNC_N_SOURCES; s++)
    for (int k = 0; k < NS; k++) {
      var[s][k] = NAN;
      r->share[s][k] = NAN;
    }
  for (int s = 0; n_sens >= 2 && s < AD_UNC_N_SOURCES; s++) {
    if (!(uopt->sources & (1u << s)))
      continue;
    proto.sources = 1u << s;
    proto.stream = 0x5bd1e995ull * (uint64_t)(s + 1) << 20;
    int done = 0, failed = 0;
    status = ad_unc_run_mc(&total, peaks, &done, &failed, proto, n_sens, uopt->n_threads);
    if (status != AD_OK) {
      ad_error_set(err, status, "out of memory for the sensitivity samples");
      goto fail;
    }
    for (int k = 0; k < NS; k++) {
      double acc = 0.0;
      for (size_t f = 0; f < nf; f++) {
        double v = ad_unc_sums_var(&total, f, k);
        if (isfinite(v) && nominal->valid[f])
          acc += v;
      }
      var[s][k] = done >= 2 ? acc : (double)NAN;
    }
    ad_unc_sums_free(&total);
    total.s1 = total.s2 = NULL;
    total.n = NULL;
  }
  for (int k = 0; k < NS; k++) {
    double sum = 0.0;
    for (int s = 0; s < AD_UNC_N_SOURCES; s++)
      if (isfinite(var[s][k]))
        sum += var[s][k];
    r->dominant[k] = -1;
    for (int s = 0; s < AD_UNC_N_SOURCES; s++) {
      if (!isfinite(var[s][k]))
        continue;
      r->share[s][k] = sum > 0.0 ? var[s][k] / sum : 0.0;
      if (r->dominant[k] < 0 || r->share[s][k] > r->share[r->dominant[k]][k])
        r->dominant[k] = s;
    }
  }
  free(peaks);
  free(cut);
  ad_trc_free(base);
  ad_trc_free(base2);
  free(hull_frames);
  free(padd);
  *out = r;
  return AD_OK;
fail:
  ad_unc_sums_free(&total);
  ad_unc_sums_free(&other);
  free(linvar);
  free(peaks);
  free(cut);
  ad_trc_free(base);
  ad_trc_free(base2);
  free(hull_frames);
  free(padd);
  ad_unc_free(r);
  return status;
}
