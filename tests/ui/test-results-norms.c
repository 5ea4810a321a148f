/* test-results-norms.c — the moments plot's normative bands (look7,
 * 2026-12-17): a band only where the trial's peak is at least core's
 * counting floor (controls.h's min_demand_Nm, 0.05 N·m), placed by its
 * sign; each band a norm (AdPlotRange.norm: a bar in its own lane, its
 * off-scale marker signed as the axis, test-render.c checks the drawing). Before, the
 * sign of a noise-level peak (wrist radial deviation "0.0 N·m" in the
 * demo) put a whole band at −4.8 N·m. A matrix of peaks of pronation (a
 * norm with an SD both ways) and shoulder abduction (a mean alone): under
 * the floor both signs, just over it, well over it; with the window's
 * plot (ad_results_add_norm_bands) and the shared rule the report draws
 * with (ad_report_norm_band). The norm's value is read here from
 * data/norms/isometric.csv (sexes pooled for pronation, women's adductors
 * and abductors; a woman of 25, the rows' reference age), the truth the
 * bands must give.
 */
#include "config.h"

#include "ad-report-norms.h"
#include "ad-results-data.h"
#include "ad_test.h"

#include <gtk/gtk.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* mean and sd (NAN when empty) of data/norms/isometric.csv's row. */
static gboolean norm_row(const char *moment, char dir, const char *sex, double *mean, double *sd)
{
  g_autofree char *path = g_build_filename(SOURCE_DATADIR, "norms", "isometric.csv", NULL);
  g_autofree char *text = NULL;
  if (!g_file_get_contents(path, &text, NULL, NULL))
    return FALSE;
  g_autofree char *key = g_strdup_printf("%s,%c,%s,", moment, dir, sex);
  g_auto(GStrv) lines = g_strsplit(text, "\n", -1);
  for (char **l = lines; *l; l++)
    if (g_str_has_prefix(*l, key)) {
      g_auto(GStrv) f = g_strsplit(*l, ",", 7);
      if (g_strv_length(f) < 6)
        return FALSE;
      *mean = g_ascii_strtod(f[4], NULL);
      *sd = *f[5] ? g_ascii_strtod(f[5], NULL) : (double)NAN;
      return TRUE;
    }
  return FALSE;
}

/* A trial whose moment `series` peaks at `peak` (N·m) at 0.5 s, the other
 * moments flat at 0.01 N·m. */
static AdAnalysisRecord *record(const char *series, double peak)
{
  AdAnalysisRecord *r = ad_analysis_record_new();
  size_t nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
  double y[100];
  for (size_t k = 0; k < nq; k++) {
    gboolean it = strcmp(q[k].series, series) == 0;
    for (int i = 0; i < 100; i++)
      y[i] = it ? peak * exp(-0.5 * pow((i - 50) / 10.0, 2)) : 0.01;
    ad_analysis_record_add_series(r, q[k].series, "N.m", 0, 100, y, 100);
  }
  return r;
}

static void test_noise_floor(void)
{
  static const struct {
    const char *series, *moment;
  } m[2] = {{"elbow_pronation_moment", "elbow_pronation"},
            {"shoulder_abduction_moment", "shoulder_abduction"}};
  static const double peaks[] = {0.03, -0.04, 0.049, 0.06, -0.06, 0.5, -2.0};
  double floor_Nm = 0.05; /* controls.h: "less than min_demand_Nm, 0.05 N·m" */
  for (int k = 0; k < 2; k++)
    for (size_t j = 0; j < G_N_ELEMENTS(peaks); j++) {
      double peak = peaks[j], mean = NAN, sd = NAN;
      const char *sex = k == 0 ? "any" : "female";
      AD_CHECK_MSG(norm_row(m[k].moment, peak > 0 ? '+' : '-', sex, &mean, &sd),
                   "no row %s %c %s", m[k].moment, peak > 0 ? '+' : '-', sex);
      g_autoptr(AdAnalysisRecord) r = record(m[k].series, peak);
      AdPlotView *v = AD_PLOT_VIEW(g_object_ref_sink(ad_plot_view_new()));
      ad_results_fill_plot(v, AD_ARM_PLOT_MOMENTS, r);
      ad_results_add_norm_bands(v, r, AD_SEX_FEMALE, 25);
      const AdPlot *p = ad_plot_view_get_plot(v);
      gboolean want = fabs(peak) >= floor_Nm;
      AD_CHECK_MSG((p->n_ranges == 1) == want, "%s peak %.3f N·m: %zu bands, want %d",
                   m[k].moment, peak, p->n_ranges, want);
      if (p->n_ranges == 1 && want) {
        const AdPlotRange *b = &p->ranges[0];
        double sign = peak < 0 ? -1 : 1, half = isfinite(sd) ? sd : 0.015 * mean;
        AD_CHECK_MSG(fabs(b->y_lo - (sign * mean - half)) < 1e-9 &&
                         fabs(b->y_hi - (sign * mean + half)) < 1e-9,
                     "%s peak %.3f: band %.3f … %.3f, want %.3f ± %.3f", m[k].moment, peak,
                     b->y_lo, b->y_hi, sign * mean, half);
        AD_CHECK_MSG(b->norm, "%s: the band is not drawn as a norm lane", m[k].moment);
        size_t nq;
        const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
        for (size_t i = 0; i < nq; i++)
          if (strcmp(q[i].series, m[k].series) == 0)
            AD_CHECK_MSG(b->owner == (int)i + 1, "band owned by series %d, want %zu",
                         b->owner - 1, i);
      }
      /* The report's rule (ad-report-results.c draws with it). */
      g_autofree char *name = g_strdup_printf("peak %s", m[k].series);
      AdReportNorm n;
      ad_report_norm_for_peak(&n, name, peak, AD_SEX_FEMALE, 25);
      double lo = NAN, hi = NAN;
      AD_CHECK_MSG(ad_report_norm_band(&n, peak, &lo, &hi, NULL) == want,
                   "report: %s peak %.3f band %d", m[k].moment, peak, !want);
      g_object_unref(v);
    }
}

int main(int argc, char **argv)
{
  if (!g_getenv("DISPLAY")) {
    printf("SKIP: no X display (run under xvfb-run)\n");
    return 77;
  }
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_noise_floor);
  return ad_test_finish();
}
