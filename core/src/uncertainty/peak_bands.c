/* peak_bands.c — the bands of each series' peaks (largest and smallest
 * value over the valid frames) and of the workspace volume, from the band
 * run's per-sample records (issue 16: 95 % bands for every metric).
 *
 * A peak or a hull volume is not a frame's value: the largest of a noisy
 * series lies beyond the true largest (it picks the frame whose noise is
 * most outward), and a hull of a noisy path is larger than the true one
 * (the lift's and the reaches' workspaces are nearly flat, 14–270 cm³:
 * 1 mm of marker noise adds 20–170 % to them). Before, each band was
 * centred on the nominal with the samples' spread and their mean shift
 * in quadrature, and held the true peak in 85 % of cases (78 % on the
 * worst condition) and the true volume in 56 % (README "Uncertainty").
 * Now each band is moved by the bias the samples show:
 *   - the smoothing's part, the frame's own mean shift at the nominal's
 *     peak frame f*: b1 = mean(x*(f*)) − A(base)(f*) (gain 1, as the
 *     per-frame bands of the RTS base; its square stays in the band's
 *     variance, fbias, as there);
 *   - the selection's part, the peaks' mean shift beyond it: s =
 *     mean(P*) − P(base) − b1, P(base) the bootstrap world's truth (the
 *     peak of the analysis of the base). The base carries the data's own
 *     smoothed noise (its frames are the nominal's estimate), so a
 *     sample's path has that noise plus its own, √2 times the nominal's;
 *     a selection bias that grows with the noise's SD is then √2 − 1
 *     times the nominal's in the samples: the nominal's is s / (√2 − 1).
 * Band: centre = nominal − b1 − s / (√2 − 1), variance = the samples'
 * spread (× ratio for linearised samples) + fbias(f*) + the centre's own
 * Monte Carlo variance (spread / n / (√2 − 1)²) + (s / (√2 − 1) / 2)²:
 * the selection's correction leans on that √2 model (a hull's excess is
 * not exactly linear in the noise: the 3 mm volumes stay about 1 band SD
 * too large with the gain alone, and the sideways reach's torque peaks
 * inside 87.9 % against 91.3 % with the half), so half of it is counted
 * as its uncertainty. The volume has no frame part (b1, fbias 0). Without
 * the markers source the bands are
 * the samples' spread about the nominal. The nominal (`value`, the CLI's
 * `max`, `min`) is unchanged; the band is no longer symmetric about it,
 * but always holds it (widened to it when the correction moves past).
 *
 * Pipeline position: the uncertainty stage, after the per-frame bands
 * (monte_carlo.c calls it).
 */
#include "unc_internal.h"

#include <math.h>

/* Band of a per-sample scalar (slot `slot` of the samples' records) about
 * its nominal value: truth the bootstrap world's (A(base)'s; NaN unknown),
 * fb the per-frame bias variance at the nominal's peak frame and fshift
 * the frame's mean shift there (0 for the volume), volume 1 for the
 * workspace volume. */
static AdUncScalar scalar_band(const double *rec, size_t slot, const AdUncOptions *uopt,
                               double value, double truth, double fb, double fshift,
                               double ratio, int volume, double z)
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
  double centre = value;
  if (uopt->sources & AD_UNC_MARKERS) {
    double g = 1.0 / (sqrt(2.0) - 1.0), fs = isfinite(fshift) ? fshift : 0.0;
    double sel = s1 / n - (isfinite(truth) ? truth : value) - fs;
    centre = value - fs - g * sel;
    var += (isfinite(fb) ? fb : 0.0) + g * g * spread / n;
    var += 0.25 * g * g * sel * sel;
  }
  /* The band holds the nominal (which a report prints inside it): it
   * reaches at least to the nominal when the correction moves it past. */
  o.lo = fmin(centre - z * sqrt(var), value);
  o.hi = fmax(centre + z * sqrt(var), value);
  return o;
}

/* The frame's mean shift of the samples from the base at frame f, series
 * k: b1 = mean(x* − nominal) − (A(base) − nominal); NaN unknown. */
static double frame_shift(const AdUncPeakTerms *pt, size_t f, int k)
{
  if (!pt->sums || !pt->d1 || pt->sums->n[f] < 1)
    return NAN;
  size_t i = f * NS + (size_t)k;
  return pt->sums->s1[i] / pt->sums->n[f] - pt->d1[i];
}

void ad_unc_peak_bands(AdUncResult *r, const AdAnalysis *nominal, const double *peaks,
                       const double *ratio, const AdUncOptions *uopt,
                       const unsigned char *hull_frames, const AdUncPeakTerms *pt, double z)
{
  size_t nf = nominal->n_frames;
  for (int k = 0; k < NS; k++) {
    /* the nominal's and the base's (nominal + d1) largest and smallest */
    double vmax = -HUGE_VAL, vmin = HUGE_VAL, bmax = -HUGE_VAL, bmin = HUGE_VAL;
    size_t fmx = 0, fmn = 0;
    for (size_t f = 0; f < nf; f++) {
      if (!nominal->valid[f])
        continue;
      double v = ad_unc_series_value(nominal, f, k);
      if (v > vmax) {
        vmax = v;
        fmx = f;
      }
      if (v < vmin) {
        vmin = v;
        fmn = f;
      }
      double d = pt->d1 ? pt->d1[f * NS + (size_t)k] : (double)NAN;
      if (isfinite(d)) {
        bmax = fmax(bmax, v + d);
        bmin = fmin(bmin, v + d);
      }
    }
    double rk = ratio ? ratio[k] : 1.0;
    int has = isfinite(vmax);
    /* (fbias holds the bias term only where the frame's band is finite) */
    size_t ix = fmx * NS + (size_t)k, in = fmn * NS + (size_t)k;
    double fbx = pt->fbias && has && isfinite(r->sd[ix]) ? pt->fbias[ix] : 0.0;
    double fbn = pt->fbias && has && isfinite(r->sd[in]) ? pt->fbias[in] : 0.0;
    r->peak_max[k] = scalar_band(peaks, 2 * (size_t)k, uopt, has ? vmax : (double)NAN,
                                 isfinite(bmax) ? bmax : (double)NAN, fbx,
                                 has ? frame_shift(pt, fmx, k) : (double)NAN, rk, 0, z);
    r->peak_min[k] = scalar_band(peaks, 2 * (size_t)k + 1, uopt, has ? vmin : (double)NAN,
                                 isfinite(bmin) ? bmin : (double)NAN, fbn,
                                 has ? frame_shift(pt, fmn, k) : (double)NAN, rk, 0, z);
  }
  r->workspace_volume =
      scalar_band(peaks, 2 * NS, uopt, ad_unc_workspace_volume(nominal, hull_frames),
                  pt->base_volume, 0.0, 0.0, 1.0, 1, z);
  /* Magnitudes: their bands stop at 0 (as the hand speed's frames'). */
  AdUncScalar *mag[3] = {&r->workspace_volume, &r->peak_max[AD_UNC_SERIES_HAND_SPEED],
                         &r->peak_min[AD_UNC_SERIES_HAND_SPEED]};
  for (int i = 0; i < 3; i++)
    if (mag[i]->lo < 0.0)
      mag[i]->lo = 0.0;
}
