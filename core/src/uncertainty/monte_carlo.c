/* monte_carlo.c — ad_unc_run(): the noise levels and the bootstrap's base
 * (smoothed markers, or for the RTS kinematics the model's markers,
 * model_base.c), the Monte Carlo of all sources (mc_samples.c) or the
 * first order (linear_bands.c), and the per-frame bands from the samples'
 * spread and the smoothing's bias; the peak bands and the sensitivity
 * table are unc_summary.c's, the options and noise helpers unc_options.c's
 * (see uncertainty.h for the model of each source).
 *
 * Pipeline position: the uncertainty stage, after the nominal analysis.
 */
#include "armdyn/uncertainty.h"
#include "unc_internal.h"

#include "armdyn/lab_axes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
  AdStatus status = ad_unc_check_options(uopt, ctx != NULL, err);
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
  AdUncHulls *hulls = NULL;
  double *padd = NULL;
  AdRtsLevels rts_lv = {0, {0}, {0}, {0}, NULL, 0};
  AdRtsGains *rts_gn = NULL, *rts_slot[AD_UNC_RTS_SLOTS];
  int n_slots = 0, want_lv = 0;
  AdUncLevelsJob lj;
  double rts_ratio[NS];
  for (int k = 0; k < NS; k++)
    rts_ratio[k] = 1.0;
  double *cut = malloc(sizeof(double) * (dynamic_trc->n_markers * 3 + 1));
  if (!cut || !r->lo || !r->hi || !r->sd || !peaks) {
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", nf);
    goto fail;
  }
  /* The RTS levels' analysis (rts_levels.c) on a thread of its own while
   * the markers are smoothed (unc_fixed.c); joined below, and on failure. */
  want_lv = !ctx && (uopt->sources & AD_UNC_MARKERS);
  if (want_lv && uopt->rts_nominal_levels >= 3)
    rts_gn = ad_rts_gains_new();
  if (want_lv)
    ad_unc_levels_start(&lj, &rts_lv, static_trc, dynamic_trc, nf, aopt,
                        uopt->rts_nominal_levels, rts_gn, uopt->n_threads);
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
                                                 : ad_unc_static_scatter(static_trc, &aopt->protocol);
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
  /* The RTS kinematics: the base is the model's markers at the nominal's
   * pose (model_base.c); with 2D input seen by the nominal cameras. */
  int model_base = 0;
  if (aopt->path == AD_KIN_RTS && (uopt->sources & AD_UNC_MARKERS)) {
    AdTrc *mb = ad_unc_trc_clone(dynamic_trc);
    if (mb) {
      memcpy(mb->xyz_m, base->xyz_m, sizeof(double) * 3 * base->n_frames * base->n_markers);
      model_base = ad_unc_model_base(mb, nominal, NULL, dynamic_trc, aopt, r->marker_noise_m);
    }
    if (model_base) {
      ad_trc_free(base);
      base = mb;
    } else {
      ad_trc_free(mb);
    }
  }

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
  /* Not from video (ad_unc_run_2d): there the samples still search
   * (measured, the lift's worst component 86.4 → 85.1 %; linearised,
   * core-unc-coverage-2d 13 of 14 within 90–98 %, T32y2 at 98.1 %, and
   * slower: README "Uncertainty"). */
  if (want_lv && ad_unc_levels_join(&lj)) {
    proto.rts_levels = &rts_lv;
    proto.rts_gains = ad_rts_gains_frames(rts_gn) ? rts_gn : NULL;
  }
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
  /* rts_nominal_levels 3: the pilot samples' gains (rts_levels.c). */
  if (proto.rts_gains) {
    proto.sources = uopt->sources;
    n_slots = ad_unc_rts_slots(rts_slot, rts_ratio, &proto, uopt->n_threads);
    proto.rts_slots = rts_slot;
    proto.n_rts_slots = n_slots;
    /* No pilot (a trial too long for the gains' memory): whole samples,
     * as rts_nominal_levels 1. */
    if (!n_slots)
      proto.rts_gains = NULL;
  }

  /* The band: all sources together (the only run whose workspace volumes
   * are used). */
  proto.sources = uopt->sources;
  proto.want_volume = 1;
  /* its hulls made after it on all threads (unc_fixed.c; in the samples
   * when out of memory for their points) */
  hulls = ad_unc_hulls_new(nominal, hull_frames, peaks);
  proto.hulls = hulls;
  status = ad_unc_run_mc(&total, peaks, &r->n_samples, &r->n_failed, proto, uopt->n_samples,
                  uopt->n_threads);
  proto.hulls = NULL;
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
  double z = ad_unc_band_z(uopt->level), lam[NS];
  for (int k = 0; k < NS; k++)
    lam[k] = 1.0;
  double *d1 = NULL, *nv = NULL, *rb2 = NULL;
  AdUncPeakTerms pt = {NULL, NULL, &total, (double)NAN};
  if (uopt->sources & AD_UNC_MARKERS) {
    d1 = malloc(sizeof(double) * (nf * NS + 1));
    nv = malloc(sizeof(double) * (nf * NS + 1)); /* then the bias term's variance */
    rb2 = model_base ? malloc(sizeof(double) * (nf * NS + 1)) : NULL;
    /* d1, the RTS base's bias term (rb2, below) and the hulls on all
     * threads (unc_fixed.c) */
    status = d1 && nv && (rb2 || !model_base)
                 ? ad_unc_fixed_terms(d1, &pt.base_volume, rb2, hulls, &proto, base, nf)
                 : AD_ERR_NOMEM;
    if (status == AD_OK && model_base)
      for (size_t i = 0; i < nf * NS; i++)
        nv[i] = 0.0;
    else if (status == AD_OK)
      status = ad_unc_bias_noise(nv, &proto, cut, AD_UNC_NOISE_DRAWS, nf);
    if (status != AD_OK) {
      free(d1);
      free(nv);
      ad_error_set(err, status, "out of memory for the Monte Carlo samples");
      goto fail;
    }
    int n2 = uopt->n_samples / 4 < 8 ? 8 : uopt->n_samples / 4 > 50 ? 50 : uopt->n_samples / 4;
    /* The RTS base has no second level (λ stays 1): its bias term is a
     * less-smoothed analysis of the data (rts_bias.c). With the second
     * level (the model's markers at the band's samples' mean pose) beside
     * that term the random motions' band SD was 1.14 × their RMS error
     * (median; up to 1.56 ×; now 1.04 ×) for 0.4–1.2 points more on the
     * lift and the reach at 1 mm. */
    int have2 = !model_base;
    if (have2)
      status = ad_unc_bias_gain(lam, &total, d1, proto, base2, n2, uopt->n_threads, nf);
    /* (rb2, made above: the RTS base's bias term, rts_bias.c) */
    if (status != AD_OK) {
      free(d1);
      free(nv);
      free(rb2);
      ad_error_set(err, status, "out of memory for the Monte Carlo samples");
      goto fail;
    }
  }
  else
    status = ad_unc_fixed_terms(NULL, NULL, NULL, hulls, &proto, base, nf);
  if (status != AD_OK) {
    ad_error_set(err, status, "out of memory for the workspace hulls");
    goto fail;
  }
  for (size_t f = 0; f < nf; f++)
    for (int k = 0; k < NS; k++) {
      size_t i = f * NS + (size_t)k;
      double s2 = ad_unc_sums_var(&total, f, k), v = ad_unc_series_value(nominal, f, k);
      /* Linearised samples: their spread scaled to the whole analysis'
       * (the pilots' ratio, rts_levels.c); the mean's own Monte Carlo
       * variance below is the samples' as they are. */
      double s2mc = s2;
      if (n_slots && isfinite(s2))
        s2 *= rts_ratio[k];
      if (linvar && isfinite(linvar[i]) && isfinite(s2))
        s2 = linvar[i] + (other.n ? ad_unc_sums_var(&other, f, k) : 0.0);
      if ((uopt->sources & AD_UNC_MARKERS) && isfinite(s2)) {
        /* b1² less its Monte Carlo variance and the data's own noise in it
         * (bias_noise.c), then divided by λ². */
        double d = d1 && isfinite(d1[i]) ? d1[i] : 0.0;
        double b1 = total.s1[i] / total.n[f] - d;
        double bv = fmax(b1 * b1 - s2mc / total.n[f] - nv[i], 0.0) / (lam[k] * lam[k]);
        if (rb2 && isfinite(rb2[i]))
          bv += rb2[i];
        s2 += bv;
        nv[i] = bv;
      }
      double s = sqrt(s2);
      r->sd[i] = isfinite(v) ? s : (double)NAN;
      r->lo[i] = v - z * r->sd[i];
      r->hi[i] = v + z * r->sd[i];
      /* The hand speed is a magnitude: its band stops at 0 m/s. */
      if (k == AD_UNC_SERIES_HAND_SPEED && r->lo[i] < 0.0)
        r->lo[i] = 0.0;
    }
  pt.d1 = d1;
  pt.fbias = nv;
  ad_unc_peak_bands(r, nominal, peaks, n_slots ? rts_ratio : NULL, uopt, hull_frames, &pt, z);
  free(d1);
  free(nv);
  free(rb2);
  free(linvar);
  linvar = NULL;
  ad_unc_sums_free(&other);
  ad_unc_sums_free(&total);

  /* Sensitivity: each source alone (unc_summary.c). */
  status = ad_unc_sensitivity(r, proto, peaks, n_sens, n_slots ? rts_ratio : NULL, err);
  if (status == AD_OK) {
    *out = r;
    r = NULL;
  }
fail:
  if (want_lv)
    ad_unc_levels_join(&lj);
  ad_unc_sums_free(&total);
  ad_unc_sums_free(&other);
  free(linvar);
  free(peaks);
  free(cut);
  ad_trc_free(base);
  free(rts_lv.qw);
  for (int i = 0; i < n_slots; i++)
    ad_rts_gains_free(rts_slot[i]);
  ad_rts_gains_free(rts_gn);
  ad_trc_free(base2);
  free(hull_frames);
  ad_unc_hulls_free(hulls);
  free(padd);
  ad_unc_free(r);
  return status;
}
