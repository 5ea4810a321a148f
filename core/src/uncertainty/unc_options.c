/* unc_options.c — the uncertainty stage's option check, the band's z for
 * its coverage level, and the static trial's own scatter (σ_s,
 * uncertainty.h).
 *
 * Pipeline position: helpers of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include <math.h>

/* z of the two-sided band of coverage level: Φ(z) = (1 + level) / 2. */
double ad_unc_band_z(double level)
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
double ad_unc_static_scatter(const AdTrc *t, const AdProtocol *p)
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

AdStatus ad_unc_check_options(const AdUncOptions *u, int two_d, AdError *err)
{
  if (u->n_samples < 2 || u->n_samples > 1000000)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "uncertainty: %d samples (2 to 1000000)",
                        u->n_samples);
  if (u->n_threads < 1 || u->n_threads > 64 || !(u->level > 0.5 && u->level < 0.9999) ||
      u->sensitivity_samples < 0 || !(u->marker_noise_m >= 0.0 && u->marker_noise_m < 0.1) ||
      !(u->static_noise_m >= 0.0 && u->static_noise_m < 0.1) || u->rts_nominal_levels < 0 ||
      u->rts_nominal_levels > 3)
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
