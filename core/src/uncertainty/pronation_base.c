/* pronation_base.c — the pronation step's base in the uncertainty bands'
 * bootstrap. The samples add the marker noise to the smoothed markers Sy
 * (monte_carlo.c), and the consistent kinematics refits the pronation to
 * those "measured" markers per frame and smooths it over the trial
 * (consistent.c step 4, pronation.c) with its own GCV choice. So a sample's
 * pronation signal is the refit of Sy plus the noise's: its base is the
 * refit of the smoothed markers, not the pronation smoothed as the data's
 * is. Measured (bench-unc-cause, the virtual lab): the samples' pronation
 * cut-off came out 5–25 % above the data's (random 11 at 1 mm: 4.9 against
 * 4.3 Hz), the pronation torque T21x2's spread 1.12–1.16 × its true SD
 * (the other components' within 3 %), and the band over-covered. The
 * parametric bootstrap of that step takes as its base what the step makes
 * of the data — the data's refit smoothed at the data's cut-off, S_p·p(y) —
 * as the markers' base is the markers smoothed: each sample's refit is
 * moved by S_p·p(y) − p(Sy) (AdPronationProbe.sig_add, the same offset in
 * every sample); the bias estimate's second level (markers S²y) by
 * S_p²·p(y) − p(S²y).
 *
 * Pipeline position: helper of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>

/* sig (n) = the pronation refitted to t's markers, fp its cut-off; 0 when
 * the analysis fails or has no pronation step. */
static int refit(double *sig, double *fp, const AdUncBlock *proto, const AdTrc *t)
{
  AdPronationProbe probe = {sig, NULL, NULL, NAN, NULL};
  AdAnalysisOptions o = *proto->aopt;
  o.anthro_perturb = NULL;
  o.smooth.pronation_probe = &probe;
  for (size_t f = 0; f < t->n_frames; f++)
    sig[f] = NAN;
  AdAnalysis *a = NULL;
  int ok = ad_analysis_run(&a, proto->st, t, &o, NULL) == AD_OK;
  ad_analysis_free(a);
  if (fp)
    *fp = probe.cutoff_hz;
  return ok;
}

/* s = x smoothed at fc (spline of the analysis' order), where present. */
static int smooth_at(double *s, const double *x, double fc, const AdSmoothOptions *smooth,
                     double rate_hz, size_t n, AdSmoother *w, double *y, unsigned char *pres,
                     unsigned char *val)
{
  AdSmoothOptions o = *smooth;
  o.method = AD_SMOOTH_SPLINE_CUTOFF;
  o.cutoff_hz = fc;
  o.pronation_probe = NULL;
  o.marker_cutoff_hz = NULL;
  for (size_t f = 0; f < n; f++) {
    pres[f] = isfinite(x[f]);
    y[f] = pres[f] ? x[f] : 0.0;
  }
  if (ad_smooth(w, &o, rate_hz, n, y, pres, s, NULL, NULL, val, NULL, NULL) != AD_OK)
    return 0;
  for (size_t f = 0; f < n; f++)
    if (!pres[f] || !val[f])
      s[f] = NAN;
  return 1;
}

int ad_unc_pronation_base(double *add1, double *add2, const AdUncBlock *proto, const AdTrc *base,
                          const AdTrc *base2)
{
  const AdTrc *dy = proto->dy;
  size_t n = dy->n_frames;
  if (proto->aopt->path != AD_KIN_CONSISTENT || proto->aopt->smooth.method != AD_SMOOTH_SPLINE_GCV)
    return 0;
  double *buf = malloc(sizeof(double) * 5 * (n + 1));
  unsigned char *flags = malloc(2 * (n + 1));
  AdSmoother *w = ad_smoother_new(n < 4 ? 4 : n);
  int ok = buf && flags && w;
  double *sig = buf, *sp = sig + n + 1, *sp2 = sp + n + 1, *sb = sp2 + n + 1, *y = sb + n + 1;
  double fp = NAN;
  ok = ok && refit(sig, &fp, proto, dy) && fp > 0.0 && fp < 0.4 * dy->rate_hz;
  ok = ok && smooth_at(sp, sig, fp, &proto->aopt->smooth, dy->rate_hz, n, w, y, flags, flags + n);
  ok = ok && smooth_at(sp2, sp, fp, &proto->aopt->smooth, dy->rate_hz, n, w, y, flags, flags + n);
  ok = ok && refit(sb, NULL, proto, base);
  for (size_t f = 0; ok && f < n; f++)
    add1[f] = isfinite(sp[f]) && isfinite(sb[f]) ? sp[f] - sb[f] : (double)NAN;
  ok = ok && refit(sb, NULL, proto, base2);
  for (size_t f = 0; ok && f < n; f++)
    add2[f] = isfinite(sp2[f]) && isfinite(sb[f]) ? sp2[f] - sb[f] : (double)NAN;
  free(buf);
  free(flags);
  ad_smoother_free(w);
  return ok;
}
