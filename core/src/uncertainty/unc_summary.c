/* unc_summary.c — the sensitivity table of the uncertainty stage (each
 * source alone in a smaller Monte Carlo run; its share of a series is its
 * variance summed over the frames over the sum of all sources'; the peak
 * and workspace-volume bands are peak_bands.c's).
 *
 * Pipeline position: the uncertainty stage, after the band's run
 * (monte_carlo.c calls it).
 */
#include "unc_internal.h"

#include <math.h>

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
