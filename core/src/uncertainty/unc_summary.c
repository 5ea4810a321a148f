/* unc_summary.c — what the uncertainty stage reports besides the
 * per-frame bands: the bands of each series' peaks (largest and smallest
 * value over the valid frames) and of the workspace volume from the
 * samples' records, and the sensitivity table (each source alone in a
 * smaller Monte Carlo run; its share of a series is its variance summed
 * over the frames over the sum of all sources').
 *
 * Pipeline position: the uncertainty stage, after the band's run
 * (monte_carlo.c calls it).
 */
#include "unc_internal.h"

#include <math.h>

/* NaN for the ±HUGE_VAL of an empty maximum. */
static double finite_or_nan(double v)
{
  return isfinite(v) ? v : (double)NAN;
}

/* Band of a per-sample scalar (slot `slot` of the samples' records) about
 * its nominal value: the spread (its variance × ratio), plus the
 * smoothing's bias as for the frames (uncertainty.h). */
static AdUncScalar scalar_band(const double *rec, size_t slot, const AdUncOptions *uopt,
                               double value, double ratio, double z)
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
  double spread = fmax((s2 - s1 * s1 / n) / (n - 1), 0.0), var = spread * ratio;
  if (uopt->sources & AD_UNC_MARKERS) {
    double bias = s1 / n - value;
    var += fmax(bias * bias - spread / n, 0.0);
  }
  o.lo = value - z * sqrt(var);
  o.hi = value + z * sqrt(var);
  return o;
}

void ad_unc_peak_bands(AdUncResult *r, const AdAnalysis *nominal, const double *peaks,
                       const double *ratio, const AdUncOptions *uopt,
                       const unsigned char *hull_frames, double z)
{
  size_t nf = nominal->n_frames;
  for (int k = 0; k < NS; k++) {
    double vmax = -HUGE_VAL, vmin = HUGE_VAL;
    for (size_t f = 0; f < nf; f++)
      if (nominal->valid[f]) {
        vmax = fmax(vmax, ad_unc_series_value(nominal, f, k));
        vmin = fmin(vmin, ad_unc_series_value(nominal, f, k));
      }
    double rk = ratio ? ratio[k] : 1.0;
    r->peak_max[k] = scalar_band(peaks, 2 * (size_t)k, uopt, finite_or_nan(vmax), rk, z);
    r->peak_min[k] = scalar_band(peaks, 2 * (size_t)k + 1, uopt, finite_or_nan(vmin), rk, z);
  }
  r->workspace_volume =
      scalar_band(peaks, 2 * NS, uopt, ad_unc_workspace_volume(nominal, hull_frames), 1.0, z);
}

AdStatus ad_unc_sensitivity(AdUncResult *r, AdUncBlock proto, double *peaks, int n_sens,
                            const double *ratio, AdError *err)
{
  const AdUncOptions *uopt = proto.uopt;
  const AdAnalysis *nominal = proto.nominal;
  size_t nf = nominal->n_frames;
  AdUncSums total = {NULL, NULL, NULL};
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
    AdStatus status = ad_unc_run_mc(&total, peaks, &done, &failed, proto, n_sens,
                                    uopt->n_threads);
    if (status != AD_OK) {
      ad_unc_sums_free(&total);
      return ad_error_set(err, status, "out of memory for the sensitivity samples");
    }
    for (int k = 0; k < NS; k++) {
      double acc = 0.0;
      for (size_t f = 0; f < nf; f++) {
        double v = ad_unc_sums_var(&total, f, k);
        if (isfinite(v) && nominal->valid[f])
          acc += v;
      }
      /* The markers alone run linearised on the pilots' gains: their
       * spread scaled as the band's (monte_carlo.c). */
      if (ratio && proto.sources == AD_UNC_MARKERS && proto.n_rts_slots > 0)
        acc *= ratio[k];
      var[s][k] = done >= 2 ? acc : (double)NAN;
    }
    ad_unc_sums_free(&total);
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
  return AD_OK;
}
