/* ad-analysis-bands.c — an analysis' uncertainty bands (core
 * uncertainty.h) in its stored record: the series "<name>_lo" and
 * "<name>_hi" beside each series "<name>" that ad_analysis_record_from_run
 * stores, in the same SI unit, and the bands of its scalars (schema 11):
 * "max <name>", "min <name>" of each of those series and "workspace
 * volume", for the results screen and the report; and which band a stored
 * peak has.
 *
 * Pipeline position: the store, after `analyse --uncertainty`.
 */
#include "ad-db-private.h"
#include "ad-trial-analyse.h"

#include <math.h>
#include <string.h>

/* The record's names of the uncertainty stage's 22 series, in its order
 * (the names of ad-trial-analyse.c; the test cli-analyse-uncertainty
 * checks that each has its band). */
static const char *const names[AD_UNC_N_SERIES] = {
    "T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2",
    "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
    "elbow_flexion_moment", "elbow_pronation_moment", "wrist_flexion_moment",
    "wrist_radial_dev_moment",
    "shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow_flexion", "pronation",
    "wrist_flexion", "wrist_deviation",
    "hand_speed"};

static const char *unit(int k)
{
  return k < AD_UNC_SERIES_ANGLE ? "N.m" : k < AD_UNC_SERIES_HAND_SPEED ? "rad" : "m/s";
}

void ad_analysis_record_add_bands(AdAnalysisRecord *r, const AdAnalysis *a,
                                  const AdUncResult *u)
{
  size_t n = a->n_frames;
  double t0 = n ? a->time_s[0] : 0.0;
  double rate = a->rate_hz > 0 ? a->rate_hz : 1.0;
  double *lo = g_new(double, n ? n : 1), *hi = g_new(double, n ? n : 1);
  for (int k = 0; k < AD_UNC_N_SERIES; k++) {
    for (size_t f = 0; f < n; f++) {
      size_t i = f * AD_UNC_N_SERIES + (size_t)k;
      int ok = f < u->n_frames && a->valid[f];
      lo[f] = ok ? u->lo[i] : (double)NAN;
      hi[f] = ok ? u->hi[i] : (double)NAN;
    }
    g_autofree gchar *nlo = g_strdup_printf("%s_lo", names[k]);
    g_autofree gchar *nhi = g_strdup_printf("%s_hi", names[k]);
    ad_analysis_record_add_series(r, nlo, unit(k), t0, rate, lo, n);
    ad_analysis_record_add_series(r, nhi, unit(k), t0, rate, hi, n);
  }
  g_free(lo);
  g_free(hi);
  /* The scalars' bands: where the Monte Carlo gave one (NaN otherwise). */
  for (int k = 0; k < AD_UNC_N_SERIES; k++)
    for (int e = 0; e < 2; e++) {
      const AdUncScalar *b = e == 0 ? &u->peak_max[k] : &u->peak_min[k];
      if (!isfinite(b->value) || !isfinite(b->lo) || !isfinite(b->hi) || b->lo > b->hi)
        continue;
      g_autofree gchar *name = g_strdup_printf("%s %s", e == 0 ? "max" : "min", names[k]);
      ad_analysis_record_add_band(r, name, unit(k), b->value, b->lo, b->hi);
    }
  const AdUncScalar *w = &u->workspace_volume;
  if (isfinite(w->value) && isfinite(w->lo) && isfinite(w->hi) && w->lo <= w->hi)
    ad_analysis_record_add_band(r, "workspace volume", "m3", w->value, w->lo, w->hi);
}

/* Whether a band's nominal is the figure shown (the same frames read). */
static const AdBand *if_same(const AdBand *b, double value)
{
  return b && fabs(b->value - value) <= 1e-6 * MAX(1.0, fabs(value)) ? b : NULL;
}

const AdBand *ad_analysis_record_extreme_band(const AdAnalysisRecord *a, const char *series,
                                              int sign, double value)
{
  if (!a || !series || !isfinite(value))
    return NULL;
  g_autofree gchar *name = g_strdup_printf("%s %s", sign >= 0 ? "max" : "min", series);
  return if_same(ad_analysis_record_band(a, name), value);
}

const AdBand *ad_analysis_record_peak_band(const AdAnalysisRecord *a, const AdPeak *p)
{
  if (!a || !p || !p->name)
    return NULL;
  if (strcmp(p->name, "workspace volume") == 0)
    return if_same(ad_analysis_record_band(a, p->name), p->value);
  if (strcmp(p->name, "peak hand speed") == 0)
    return ad_analysis_record_extreme_band(a, "hand_speed", p->value >= 0 ? 1 : -1, p->value);
  if (g_str_has_prefix(p->name, "peak "))
    return ad_analysis_record_extreme_band(a, p->name + 5, p->value >= 0 ? 1 : -1, p->value);
  return NULL;
}

void ad_analysis_record_describe_bands(AdAnalysisRecord *r, const AdUncResult *u)
{
  GString *p = g_string_new(r->parameters ? r->parameters : "");
  if (p->len && p->str[p->len - 1] != '\n')
    g_string_append_c(p, '\n');
  g_string_append_printf(p, "uncertainty-samples=%d\nuncertainty-sources=", u->n_samples);
  gboolean first = TRUE;
  for (int s = 0; s < AD_UNC_N_SOURCES; s++)
    if (u->sources & (1u << s)) {
      g_string_append_printf(p, "%s%s", first ? "" : ",", ad_unc_source_name(s));
      first = FALSE;
    }
  g_string_append_c(p, '\n');
  if (u->n_cams == 0) /* 3D input; video input's marker noise is in pixels */
    ad_db_append_c(p, "uncertainty-marker-noise-mm=%.3g\n", u->marker_noise_m * 1e3);
  if (u->n_cams > 0) {
    g_string_append(p, "uncertainty-pixel-noise-px=");
    for (size_t c = 0; c < u->n_cams; c++)
      ad_db_append_c(p, "%s%.3g", c ? " " : "", u->sigma_px[c]);
    g_string_append(p, "\nuncertainty-calibration-residual-px=");
    for (size_t c = 0; c < u->n_cams; c++)
      ad_db_append_c(p, "%s%.3g", c ? " " : "", u->calib_sigma_px[c]);
    g_string_append_c(p, '\n');
  }
  /* The sensitivity table: each source's share of the series' variance
   * (in source order, "nan" when that source was not run). */
  for (int k = 0; k < AD_UNC_N_SERIES; k++) {
    g_string_append_printf(p, "uncertainty-share-%s=", names[k]);
    for (int s = 0; s < AD_UNC_N_SOURCES; s++)
      ad_db_append_c(p, "%s%.3f", s ? " " : "", u->share[s][k]);
    g_string_append_c(p, '\n');
  }
  g_free(r->parameters);
  r->parameters = g_string_free(p, FALSE);
}
