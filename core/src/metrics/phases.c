/* phases.c — movement phases from the hand speed (onset and offset at a
 * threshold) and the number of speed peaks of a phase.
 *
 * Pipeline position: metrics (metrics.h, whose header comment documents
 * the thresholds: max(5 % of the trial's peak speed, 0.02 m/s), runs
 * closer than 0.1 s merged, runs shorter than 0.1 s dropped; peaks of
 * prominence ≥ 5 % of the phase's peak).
 */
#include "armdyn/metrics.h"

#include <math.h>

/* Time where the speed crosses thr between frames i and j (j = i ± 1),
 * linear; the time of i when j is not a usable frame. */
static double crossing(const double *time_s, const double *speed, size_t n, size_t i, long j,
                       double thr)
{
  if (j < 0 || (size_t)j >= n || !isfinite(speed[j]))
    return time_s[i];
  double si = speed[i], sj = speed[j];
  if (si == sj)
    return time_s[i];
  double u = (thr - sj) / (si - sj);
  if (u < 0.0)
    u = 0.0;
  if (u > 1.0)
    u = 1.0;
  return time_s[j] + u * (time_s[i] - time_s[j]);
}

size_t ad_metrics_phases(AdPhaseMetrics *phase, size_t cap, double *threshold,
                         const double *time_s, const double *speed, size_t n,
                         const AdMetricsOptions *opt)
{
  double peak = NAN;
  for (size_t i = 0; i < n; i++)
    if (isfinite(speed[i]) && !(speed[i] <= peak))
      peak = speed[i];
  double thr = isfinite(peak) ? fmax(opt->onset_fraction * peak, opt->floor_m_s) : (double)NAN;
  if (threshold)
    *threshold = thr;
  if (!isfinite(peak) || !(peak > thr))
    return 0;
  size_t count = 0;
  size_t i = 0;
  while (i < n) {
    if (!(isfinite(speed[i]) && speed[i] > thr)) {
      i++;
      continue;
    }
    size_t a = i;
    while (i + 1 < n && isfinite(speed[i + 1]) && speed[i + 1] > thr)
      i++;
    size_t b = i++;
    double t0 = crossing(time_s, speed, n, a, (long)a - 1, thr);
    double t1 = crossing(time_s, speed, n, b, (long)b + 1, thr);
    if (count > 0 && t0 - phase[count - 1].end_s < opt->merge_gap_s) {
      phase[count - 1].last = b;
      phase[count - 1].end_s = t1;
      continue;
    }
    if (count > 0 && phase[count - 1].end_s - phase[count - 1].start_s < opt->min_phase_s)
      count--; /* the previous run stayed too short to be a movement */
    if (count == cap)
      break;
    phase[count].first = a;
    phase[count].last = b;
    phase[count].start_s = t0;
    phase[count].end_s = t1;
    count++;
  }
  if (count > 0 && phase[count - 1].end_s - phase[count - 1].start_s < opt->min_phase_s)
    count--;
  return count;
}

int ad_metrics_speed_peaks(const double *speed, size_t first, size_t last,
                           double prominence_fraction)
{
  double top = NAN;
  for (size_t i = first; i <= last; i++)
    if (isfinite(speed[i]) && !(speed[i] <= top))
      top = speed[i];
  if (!isfinite(top))
    return 0;
  double need = prominence_fraction * top;
  int count = 0;
  for (size_t i = first; i <= last; i++) {
    double v = speed[i];
    if (!isfinite(v))
      continue;
    /* A local maximum (a plateau counts once, at its first sample); the
     * range's ends count when they are not below their neighbour. */
    int left_ok = i == first || !isfinite(speed[i - 1]) || speed[i - 1] < v;
    size_t k = i;
    while (k < last && speed[k + 1] == v)
      k++;
    int right_ok = k == last || !isfinite(speed[k + 1]) || speed[k + 1] < v;
    if (!left_ok || !right_ok)
      continue;
    /* Prominence: the deepest dip on each side before a higher sample. */
    double lmin = v, rmin = v;
    for (size_t j = i; j-- > first;) {
      if (!isfinite(speed[j]))
        continue;
      if (speed[j] > v)
        break;
      lmin = fmin(lmin, speed[j]);
    }
    for (size_t j = k + 1; j <= last; j++) {
      if (!isfinite(speed[j]))
        continue;
      if (speed[j] > v)
        break;
      rmin = fmin(rmin, speed[j]);
    }
    /* At a range end the side beyond it is taken as the dip to zero speed
     * where the phase began or ended (thresholds bound it). */
    if (i == first)
      lmin = fmin(lmin, 0.0);
    if (k == last)
      rmin = fmin(rmin, 0.0);
    if (v - fmax(lmin, rmin) >= need && v == v)
      count++;
  }
  return count;
}
