/* ad-report-control-band.c — the 95 % band of a car control's demand /
 * capacity in the report (issue 16), through the core's ad_control_band
 * (control_band.c).
 *
 * The capacity is the largest moment the stored trials show in the
 * demand's direction; its band is the band of that true peak as
 * the trial's analysis stored it ("max <moment>" or "min <moment>",
 * schema 11: ad_analysis_record_extreme_band). An analysis stored before
 * (no such band) gives the per-frame band ("<moment>_lo", "<moment>_hi")
 * at the frame that gave the capacity, which is not the peak's (on the
 * demo the peak's is 0.85–1.64 × as wide, median 1.07: README). The demand's
 * spread comes from the anthropometric draws when that trial's
 * analysis propagated anthropometry ("uncertainty-sources=" line), with
 * the default level, seed and spread, so a report is reproducible.
 */
#include "config.h"

#include "ad-report-control-band.h"

#include "ad-report-format.h"

#include "armdyn/uncertainty.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

/* The sources of the trial's uncertainty run (0 when none was stored). */
static unsigned stored_sources(const AdAnalysisRecord *a)
{
  g_autofree gchar *list = ad_report_parameter(a ? a->parameters : NULL, "uncertainty-sources");
  unsigned bits = 0;
  return list && ad_unc_sources_parse(list, &bits, NULL) == AD_OK ? bits : 0u;
}

typedef struct {
  double value, lo, hi; /* the moment (signed) at the capacity's frame, and its band */
  unsigned sources;
} CapacityFrame;

/* The frame of the trials whose moment k is the largest in direction
 * sign (+1 or −1), with the band of that peak (the stored peak band, else
 * the frame's); FALSE when none. */
static gboolean capacity_frame(CapacityFrame *out, const AdReportModel *m, const char *series,
                               int sign)
{
  g_autofree gchar *nlo = g_strdup_printf("%s_lo", series);
  g_autofree gchar *nhi = g_strdup_printf("%s_hi", series);
  double best = -HUGE_VAL;
  const AdAnalysisRecord *peak_of = NULL;
  for (guint i = 0; i < m->trials->len; i++) {
    const AdAnalysisRecord *a = ((const AdReportTrial *)m->trials->pdata[i])->analysis;
    const AdSeries *s = ad_report_find_series(a, series);
    const AdSeries *lo = ad_report_find_series(a, nlo), *hi = ad_report_find_series(a, nhi);
    if (!s)
      continue;
    for (gsize f = 0; f < s->n_samples; f++) {
      double v = s->samples[f];
      if (!isfinite(v) || sign * v <= best)
        continue;
      best = sign * v;
      gboolean banded = lo && hi && f < lo->n_samples && f < hi->n_samples &&
                        isfinite(lo->samples[f]) && isfinite(hi->samples[f]);
      /* The capacity is this frame's whatever its band: without one
       * here, the report shows no band rather than another frame's. */
      *out = (CapacityFrame){v, banded ? lo->samples[f] : (double)NAN,
                             banded ? hi->samples[f] : (double)NAN, stored_sources(a)};
      peak_of = a;
    }
  }
  /* The peak's own band when its analysis stored it. */
  const AdBand *b = ad_analysis_record_extreme_band(peak_of, series, sign, out->value);
  if (b) {
    out->lo = b->lo;
    out->hi = b->hi;
  }
  return best > -HUGE_VAL;
}

void ad_report_control_band(AdReportControl *c, const AdReportModel *m, const char *series,
                            const AdControlDemand *d, const AdModel *model, const AdControl *ctl,
                            const AdControlOptions *opt)
{
  c->ratio_lo = c->ratio_hi = NAN;
  int k = d->limiting;
  if (k < 0 || !isfinite(d->limiting_ratio))
    return;
  int sign = d->demand_Nm[k] >= 0 ? 1 : -1;
  CapacityFrame cf = {NAN, NAN, NAN, 0u};
  if (!capacity_frame(&cf, m, series, sign) || !isfinite(cf.lo) || !isfinite(cf.hi))
    return;
  AdUncResult r;
  memset(&r, 0, sizeof r);
  for (int s = 0; s < AD_UNC_N_SERIES; s++)
    r.peak_max[s] = r.peak_min[s] = (AdUncScalar){NAN, NAN, NAN};
  r.sources = cf.sources;
  AdUncScalar band = {cf.value, cf.lo, cf.hi};
  if (sign > 0)
    r.peak_max[AD_UNC_SERIES_MOMENT + k] = band;
  else
    r.peak_min[AD_UNC_SERIES_MOMENT + k] = band;
  AdUncOptions uopt = ad_unc_default_options();
  AdControlBand b;
  if (ad_control_band(&b, d, model, ctl, opt, &r, &uopt, AD_CONTROL_BAND_DRAWS, NULL) != AD_OK)
    return;
  c->ratio_lo = b.limiting.lo;
  c->ratio_hi = b.limiting.hi;
}

gboolean ad_report_control_borderline(const AdReportControl *c)
{
  return isfinite(c->ratio) && isfinite(c->ratio_lo) && !isnan(c->ratio_hi) &&
         c->ratio_lo <= 1.0 && c->ratio_hi > 1.0;
}

/* A percentage of the band, "> 999" above 9.99, "∞" unbounded. */
static gchar *percent_text(double r)
{
  if (isinf(r))
    return g_strdup("∞");
  return r > 9.99 ? g_strdup("> 999") : ad_report_number(100.0 * r, 0);
}

gchar *ad_report_control_band_text(const AdReportControl *c)
{
  if (!isfinite(c->ratio) || !isfinite(c->ratio_lo) || isnan(c->ratio_hi))
    return NULL;
  g_autofree gchar *lo = percent_text(c->ratio_lo);
  g_autofree gchar *hi = percent_text(c->ratio_hi);
  return ad_report_band_text(lo, hi);
}
