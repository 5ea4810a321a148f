/* signal_stats.c — peak, extremes with their times, RMS and mean of one
 * signal over a range of frames, skipping invalid frames and NaN.
 *
 * Pipeline position: metrics (metrics.h), used per phase and for the
 * whole trial by trial_metrics.c.
 */
#include "armdyn/metrics.h"

#include <math.h>

void ad_signal_stats(AdSignalStats *out, const double *time_s, const double *x, size_t stride,
                     const unsigned char *valid, size_t first, size_t last)
{
  AdSignalStats s = {0, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
  double sum = 0.0, sum2 = 0.0;
  for (size_t i = first; x && i <= last; i++) {
    double v = x[i * stride];
    if ((valid && !valid[i]) || !isfinite(v))
      continue;
    if (s.n == 0 || v > s.max) {
      s.max = v;
      s.t_max_s = time_s[i];
    }
    if (s.n == 0 || v < s.min) {
      s.min = v;
      s.t_min_s = time_s[i];
    }
    sum += v;
    sum2 += v * v;
    s.n++;
  }
  if (s.n > 0) {
    s.mean = sum / (double)s.n;
    s.rms = sqrt(sum2 / (double)s.n);
    int use_max = fabs(s.max) >= fabs(s.min);
    s.peak = use_max ? s.max : s.min;
    s.t_peak_s = use_max ? s.t_max_s : s.t_min_s;
  }
  *out = s;
}
