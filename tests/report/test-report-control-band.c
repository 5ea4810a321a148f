/* test-report-control-band.c — the report's band of a car control's
 * demand / capacity (issue 16; ui/render/ad-report-control-band.c).
 *
 * Truth by hand: the capacity is the trials' largest moment in the
 * demand's direction, and its band is the stored per-frame band at that
 * frame. Without the anthropometric source the demand has no spread, so
 * the band is ratio · exp(±z · sd / capacity) with sd = (hi − lo) / 2z:
 * for a band of ±1.96 · 0.5 N·m about 10 N·m that is ratio · exp(±0.098).
 * A decoy frame (a smaller moment with a wider band, in another trial) and
 * the other direction's peak must not be used; "borderline" when the band
 * holds 100 %.
 */
#include "ad-report-control-band.h"
#include "ad-report-format.h"
#include "ad_test.h"

#include <math.h>
#include <string.h>

enum { N = 5 };

/* A trial whose elbow flexion moment is v, banded [lo, hi], its analysis's
 * uncertainty sources `sources`. */
static AdReportTrial *trial(const double v[N], const double lo[N], const double hi[N],
                            const char *sources)
{
  AdReportTrial *t = g_new0(AdReportTrial, 1);
  t->analysis = ad_analysis_record_new();
  t->analysis->parameters = g_strdup_printf("cutoff=6\nuncertainty-samples=200\n"
                                            "uncertainty-sources=%s\n", sources);
  ad_analysis_record_add_series(t->analysis, "elbow_flexion_moment", "N.m", 0.0, 60.0, v, N);
  ad_analysis_record_add_series(t->analysis, "elbow_flexion_moment_lo", "N.m", 0.0, 60.0, lo, N);
  ad_analysis_record_add_series(t->analysis, "elbow_flexion_moment_hi", "N.m", 0.0, 60.0, hi, N);
  return t;
}

static void trial_free(gpointer p)
{
  AdReportTrial *t = p;
  ad_analysis_record_free(t->analysis);
  g_free(t);
}

/* The control's evaluation as ad_control_evaluate leaves it: the elbow
 * limits with |demand| / capacity. */
static AdControlDemand demand(double demand_Nm, double capacity_Nm)
{
  AdControlDemand d;
  memset(&d, 0, sizeof d);
  d.limiting = AD_MOM_ELBOW_FLEXION;
  d.demand_Nm[AD_MOM_ELBOW_FLEXION] = demand_Nm;
  d.capacity_Nm[AD_MOM_ELBOW_FLEXION] = capacity_Nm;
  d.capacity_ratio[AD_MOM_ELBOW_FLEXION] = fabs(demand_Nm) / capacity_Nm;
  d.limiting_ratio = d.capacity_ratio[AD_MOM_ELBOW_FLEXION];
  return d;
}

static AdReportControl band_of(const AdReportModel *m, AdControlDemand d)
{
  AdModel model;
  memset(&model, 0, sizeof model);
  AdControl ctl;
  memset(&ctl, 0, sizeof ctl);
  AdControlOptions opt = ad_control_default_options();
  AdReportControl c;
  memset(&c, 0, sizeof c);
  c.limiting = d.limiting;
  c.ratio = d.limiting_ratio;
  ad_report_control_band(&c, m, "elbow_flexion_moment", &d, &model, &ctl, &opt);
  return c;
}

static void test_band(void)
{
  const double z = 1.959963984540054, sd = 0.5;
  /* Trial 1: a decoy (8 N·m, a wide band) and the negative peak (−6 N·m). */
  const double v1[N] = {1, 8, 3, -6, 0}, lo1[N] = {0, 4, 2, -7, -1}, hi1[N] = {2, 12, 4, -5, 1};
  /* Trial 2: the capacity, 10 N·m at frame 2, ±z·0.5. */
  const double v2[N] = {2, 5, 10, NAN, 4};
  const double lo2[N] = {1, 4, 10 - z * sd, NAN, 3}, hi2[N] = {3, 6, 10 + z * sd, NAN, 5};
  AdReportModel m;
  memset(&m, 0, sizeof m);
  m.trials = g_ptr_array_new_with_free_func(trial_free);
  g_ptr_array_add(m.trials, trial(v1, lo1, hi1, "markers,static"));
  g_ptr_array_add(m.trials, trial(v2, lo2, hi2, "markers,static"));

  double s = sd / 10.0; /* relative sd of the capacity */
  AdReportControl c = band_of(&m, demand(5.0, 10.0));
  AD_CHECK_REL(c.ratio_lo, 0.5 * exp(-z * s), 1e-9, 0);
  AD_CHECK_REL(c.ratio_hi, 0.5 * exp(z * s), 1e-9, 0);
  AD_CHECK(!ad_report_control_borderline(&c));
  g_autofree gchar *text = ad_report_control_band_text(&c);
  AD_CHECK_MSG(text && strcmp(text, "(45–55)") == 0, "band text %s", text ? text : "(null)");

  /* Near 100 %: the band holds it. */
  c = band_of(&m, demand(9.8, 10.0));
  AD_CHECK_REL(c.ratio_hi, 0.98 * exp(z * s), 1e-9, 0);
  AD_CHECK(ad_report_control_borderline(&c));
  c = band_of(&m, demand(8.0, 10.0));
  AD_CHECK_MSG(!ad_report_control_borderline(&c), "0.8 with hi %g", c.ratio_hi);

  /* A negative demand: the capacity is trial 1's −6 N·m, sd (7 − 5) / 2z. */
  c = band_of(&m, demand(-3.0, 6.0));
  double sn = (2.0 / (2.0 * z)) / 6.0;
  AD_CHECK_REL(c.ratio_lo, 0.5 * exp(-z * sn), 1e-9, 0);
  AD_CHECK_REL(c.ratio_hi, 0.5 * exp(z * sn), 1e-9, 0);

  /* A ratio that was never produced, or no stored band: no band. */
  AdControlDemand never = demand(5.0, 10.0);
  never.limiting_ratio = INFINITY;
  c = band_of(&m, never);
  AD_CHECK(isnan(c.ratio_lo) && isnan(c.ratio_hi));
  AD_CHECK(ad_report_control_band_text(&c) == NULL);
  g_ptr_array_unref(m.trials);
  m.trials = g_ptr_array_new_with_free_func(trial_free);
  const double nan5[N] = {NAN, NAN, NAN, NAN, NAN};
  g_ptr_array_add(m.trials, trial(v2, nan5, nan5, ""));
  c = band_of(&m, demand(5.0, 10.0));
  AD_CHECK(isnan(c.ratio_lo) && isnan(c.ratio_hi));
  g_ptr_array_unref(m.trials);
}

/* A band not symmetric about the capacity (peak_bands.c moves a peak's
 * band for its outward bias): each end of the ratio's band takes the
 * capacity's spread on its own side. Capacity 10 N·m banded 8–10.5, no
 * anthropometry (the demand's sd 0): by hand, the ratio 0.5's lower end
 * 0.5·exp(−0.5/10) (the capacity's upper side, 0.5 N·m = z·sd), the
 * upper 0.5·exp(2/10). */
static void test_asymmetric_band(void)
{
  const double v[N] = {2, 5, 10, 4, 3}, lo[N] = {1, 4, 8, 3, 2}, hi[N] = {3, 6, 10.5, 5, 4};
  AdReportModel m;
  memset(&m, 0, sizeof m);
  m.trials = g_ptr_array_new_with_free_func(trial_free);
  g_ptr_array_add(m.trials, trial(v, lo, hi, "markers,static"));
  AdReportControl c = band_of(&m, demand(5.0, 10.0));
  AD_CHECK_REL(c.ratio_lo, 0.5 * exp(-0.05), 1e-9, 0);
  AD_CHECK_REL(c.ratio_hi, 0.5 * exp(0.2), 1e-9, 0);
  g_ptr_array_unref(m.trials);
}

/* An analysis that stored its peaks' bands (schema 11): the capacity's
 * band is its peak's ("max <moment>", "min <moment>" of the trial that
 * gave it), not the frame band there; an old analysis keeps the frame's;
 * a stored band of another figure (its nominal not the capacity) is not
 * used. Truth by hand as above, with the stored band's sd. */
static void test_stored_peak_band(void)
{
  const double z = 1.959963984540054;
  const double v1[N] = {1, 8, 3, -6, 0}, lo1[N] = {0, 4, 2, -7, -1}, hi1[N] = {2, 12, 4, -5, 1};
  const double v2[N] = {2, 5, 10, NAN, 4};
  const double lo2[N] = {1, 4, 10 - z * 0.5, NAN, 3}, hi2[N] = {3, 6, 10 + z * 0.5, NAN, 5};
  AdReportModel m;
  memset(&m, 0, sizeof m);
  m.trials = g_ptr_array_new_with_free_func(trial_free);
  AdReportTrial *t1 = trial(v1, lo1, hi1, "markers,static");
  AdReportTrial *t2 = trial(v2, lo2, hi2, "markers,static");
  /* the peaks' own bands: sd 1.0 at +10 N·m, 0.8 at −6 N·m; trial 1's
   * max (8 N·m, sd 3) is not the capacity's */
  ad_analysis_record_add_band(t2->analysis, "max elbow_flexion_moment", "N.m", 10, 10 - z,
                              10 + z);
  ad_analysis_record_add_band(t1->analysis, "min elbow_flexion_moment", "N.m", -6,
                              -6 - z * 0.8, -6 + z * 0.8);
  ad_analysis_record_add_band(t1->analysis, "max elbow_flexion_moment", "N.m", 8, 8 - 3 * z,
                              8 + 3 * z);
  g_ptr_array_add(m.trials, t1);
  g_ptr_array_add(m.trials, t2);
  AdReportControl c = band_of(&m, demand(5.0, 10.0));
  AD_CHECK_REL(c.ratio_lo, 0.5 * exp(-z * 0.1), 1e-9, 0);
  AD_CHECK_REL(c.ratio_hi, 0.5 * exp(z * 0.1), 1e-9, 0);
  g_autofree gchar *text = ad_report_control_band_text(&c);
  AD_CHECK_MSG(text && strcmp(text, "(41–61)") == 0, "band text %s", text ? text : "(null)");
  c = band_of(&m, demand(-3.0, 6.0));
  AD_CHECK_REL(c.ratio_lo, 0.5 * exp(-z * 0.8 / 6.0), 1e-9, 0);
  AD_CHECK_REL(c.ratio_hi, 0.5 * exp(z * 0.8 / 6.0), 1e-9, 0);
  /* A stored band whose nominal is another figure: the frame's band. */
  g_array_set_size(t2->analysis->bands, 0);
  ad_analysis_record_add_band(t2->analysis, "max elbow_flexion_moment", "N.m", 9.5, 9.5 - z,
                              9.5 + z);
  c = band_of(&m, demand(5.0, 10.0));
  AD_CHECK_REL(c.ratio_lo, 0.5 * exp(-z * 0.05), 1e-9, 0);
  AD_CHECK_REL(c.ratio_hi, 0.5 * exp(z * 0.05), 1e-9, 0);
  /* No frame band but the peak's: the peak's. */
  g_ptr_array_unref(m.trials);
  m.trials = g_ptr_array_new_with_free_func(trial_free);
  const double nan5[N] = {NAN, NAN, NAN, NAN, NAN};
  AdReportTrial *t3 = trial(v2, nan5, nan5, "markers");
  ad_analysis_record_add_band(t3->analysis, "max elbow_flexion_moment", "N.m", 10, 10 - z,
                              10 + z);
  g_ptr_array_add(m.trials, t3);
  c = band_of(&m, demand(5.0, 10.0));
  AD_CHECK_REL(c.ratio_hi, 0.5 * exp(z * 0.1), 1e-9, 0);
  g_ptr_array_unref(m.trials);
}

/* A peak with its band as the report's tables print it (and the control
 * table's band form): the value's unit and decimals for both limits. */
static gchar *banded(const AdPeak *p, const AdBand *b)
{
  g_autofree gchar *v = ad_report_peak_value(p);
  g_autofree gchar *band = ad_report_peak_band(p, b);
  return band ? g_strdup_printf("%s %s", v, band) : g_strdup(v);
}

static void test_peak_text(void)
{
  AdPeak p = {"peak elbow_flexion_moment", "N.m", 12.34, 1.0};
  AdBand b = {"max elbow_flexion_moment", "N.m", 12.34, 11.06, 13.52};
  g_autofree gchar *t1 = banded(&p, &b);
  AD_CHECK_MSG(strcmp(t1, "12.3 N·m (11.1–13.5)") == 0, "%s", t1);
  g_autofree gchar *t0 = banded(&p, NULL);
  AD_CHECK_MSG(strcmp(t0, "12.3 N·m") == 0, "%s", t0);
  AdBand other = {"max hand_speed", "m/s", 12.34, 11.0, 13.0};
  AD_CHECK(ad_report_peak_band(&p, &other) == NULL); /* another unit: not this peak's */
  AdPeak n = {"peak T10x1", "N.m", -7.26, 0.5};
  AdBand nb = {"min T10x1", "N.m", -7.26, -8.04, -6.46};
  g_autofree gchar *t2 = banded(&n, &nb);
  AD_CHECK_MSG(strcmp(t2, "−7.3 N·m (−8.0 to −6.5)") == 0, "%s", t2);
  /* A band within the value's last digit: more decimals for the band. */
  AdPeak sm = {"peak T10x1", "N.m", -0.104, 0.5};
  AdBand smb = {"min T10x1", "N.m", -0.104, -0.1234, -0.0871};
  g_autofree gchar *t5 = banded(&sm, &smb);
  AD_CHECK_MSG(strcmp(t5, "−0.1 N·m (−0.12 to −0.09)") == 0, "%s", t5);
  AdBand zb = {"min T10x1", "N.m", -0.104, -0.104, -0.104}; /* no spread: as printed */
  g_autofree gchar *t6 = banded(&sm, &zb);
  AD_CHECK_MSG(strcmp(t6, "−0.1 N·m (−0.1 to −0.1)") == 0, "%s", t6);
  AdPeak w = {"workspace volume", "m3", 0.0021344, NAN};
  AdBand wb = {"workspace volume", "m3", 0.0021344, 0.00190004, 0.0023496};
  g_autofree gchar *t3 = banded(&w, &wb);
  AD_CHECK_MSG(strcmp(t3, "2134 cm³ (1900–2350)") == 0, "%s", t3);
  AdPeak s = {"peak hand speed", "m/s", 0.804, 1.0};
  AdBand sb = {"max hand_speed", "m/s", 0.804, 0.7449, 0.8631};
  g_autofree gchar *t4 = banded(&s, &sb);
  AD_CHECK_MSG(strcmp(t4, "0.80 m/s (0.74–0.86)") == 0, "%s", t4);
}

int main(int argc, char **argv)
{
  AD_TEST_RUN(test_band);
  AD_TEST_RUN(test_asymmetric_band);
  AD_TEST_RUN(test_stored_peak_band);
  AD_TEST_RUN(test_peak_text);
  return ad_test_finish();
}
