/* ad-report-results-tables.c — the tables of §3 of the report, per trial:
 * the joint angle ranges, and the peak table with % of norm and its
 * sources, the reach figures and the torque components.
 * The figures and the order of §3 are in ad-report-results.c.
 */
#include "config.h"

#include "ad-report-sections.h"

#include "ad-arm-plots.h"
#include "ad-report-format.h"
#include "ad-report-norms.h"

#include "armdyn/metrics.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

gsize ad_report_phases(const AdAnalysisRecord *a, double *start_s, double *end_s, gsize cap)
{
  const AdSeries *s = ad_report_find_series(a, "hand_speed");
  if (!s || s->n_samples < 2 || !(s->rate_hz > 0))
    return 0;
  double *time = g_new(double, s->n_samples);
  for (gsize i = 0; i < s->n_samples; i++)
    time[i] = s->t0_s + (double)i / s->rate_hz;
  AdPhaseMetrics *ph = g_new0(AdPhaseMetrics, AD_METRICS_MAX_PHASES);
  AdMetricsOptions mo = ad_metrics_default_options();
  gsize n = ad_metrics_phases(ph, AD_METRICS_MAX_PHASES, NULL, time, s->samples, s->n_samples, &mo);
  n = MIN(n, cap);
  for (gsize k = 0; k < n; k++)
    start_s[k] = ph[k].start_s, end_s[k] = ph[k].end_s;
  g_free(ph);
  g_free(time);
  return n;
}

/* Which movement the reach figures (movement time, time to peak, speed
 * peaks, SPARC) describe: the phase holding the peak hand speed (metrics.h,
 * "PRIMARY"), found again in the stored hand speed with the same phase
 * rule. *n gets the number of movements; returns the 1-based number of the
 * one described, 0 when unknown. */
static int described_movement(const AdReportTrial *t, size_t *n)
{
  double t0[AD_METRICS_MAX_PHASES], t1[AD_METRICS_MAX_PHASES];
  *n = ad_report_phases(t->analysis, t0, t1, AD_METRICS_MAX_PHASES);
  const AdSeries *s = ad_report_find_series(t->analysis, "hand_speed");
  if (*n == 0 || !s)
    return 0;
  size_t best = 0;
  for (gsize i = 0; i < s->n_samples; i++)
    if (isfinite(s->samples[i]) && !(s->samples[i] <= s->samples[best]))
      best = i;
  double at = s->t0_s + (double)best / s->rate_hz;
  for (size_t k = 0; k < *n; k++)
    if (t0[k] <= at && at <= t1[k])
      return (int)k + 1;
  return 0;
}

/* The reach figures that are of one movement only. */
static gboolean of_one_movement(const char *key)
{
  static const char *const keys[] = {"movement time", "time to peak hand speed",
                                     "hand speed peaks", "SPARC smoothness"};
  for (size_t i = 0; i < G_N_ELEMENTS(keys); i++)
    if (strcmp(key, keys[i]) == 0)
      return TRUE;
  return FALSE;
}

void ad_report_angles_table(AdFlow *f, const AdReportTrial *t)
{
  static const char *const names[] = {"shoulder_flexion", "shoulder_abduction",
                                      "shoulder_rotation", "elbow_flexion",
                                      "pronation",         "wrist_flexion",
                                      "wrist_deviation"};
  static const double w[] = {2.4, 1, 1, 1};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT,
                                  AD_FLOW_ALIGN_RIGHT};
  AdFlowTable *tb = ad_flow_table_new(4, w, a);
  const char *head[] = {C_("report", "Joint angle"), C_("report", "Smallest (°)"), C_("report", "Largest (°)"), C_("report", "Range (°)")};
  ad_flow_table_header(tb, head);
  for (size_t k = 0; k < G_N_ELEMENTS(names); k++) {
    const AdSeries *s = ad_report_find_series(t->analysis, names[k]);
    double lo = NAN, hi = NAN;
    for (gsize i = 0; s && i < s->n_samples; i++) {
      double v = s->samples[i] * 180.0 / G_PI;
      if (!isfinite(v))
        continue;
      lo = isfinite(lo) ? MIN(lo, v) : v;
      hi = isfinite(hi) ? MAX(hi, v) : v;
    }
    g_autofree gchar *l = ad_report_number(lo, 1), *h = ad_report_number(hi, 1);
    g_autofree gchar *r = ad_report_number(hi - lo, 1);
    ad_report_row(tb, ad_report_quantity_label(names[k]), l, h, r, NULL);
  }
  ad_flow_text(f, AD_FLOW_H2, C_("report", "Joint angles reached"));
  ad_flow_table(f, tb);
}

/* The stored "% of norm" row of a moment's peak, NAN when none. */
static double stored_percent(const AdAnalysisRecord *a, const char *peak_name)
{
  g_autofree gchar *want = g_strdup_printf("%s, %% of norm", peak_name);
  for (guint i = 0; i < a->peaks->len; i++) {
    const AdPeak *p = &g_array_index(a->peaks, AdPeak, i);
    if (g_strcmp0(p->name, want) == 0)
      return p->value;
  }
  return NAN;
}

/* The reach figures in the order a reader follows them: the movement
 * (its time, when it was fastest, how many speed peaks, how smooth), then
 * the space (the longest reach, the volume). They came in the store's
 * order (SPARC first, the reach between two times). */
static const char *const reach_order[] = {"movement time",    "time to peak hand speed",
                                          "hand speed peaks", "SPARC smoothness",
                                          "reach max",        "workspace volume"};

/* Peaks in the order of the arm: moments by joint, then the hand speed,
 * then the reach figures (reach_order), then every other peak of the
 * analysis, each once. */
static GArray *peak_order(const AdAnalysisRecord *a)
{
  size_t nq, nr = G_N_ELEMENTS(reach_order);
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
  GArray *order = g_array_new(FALSE, FALSE, sizeof(guint));
  gboolean *used = g_new0(gboolean, a->peaks->len + 1);
  for (size_t k = 0; k <= nq + nr; k++) {
    const char *want = k < nq ? q[k].series : k == nq ? "hand speed" : reach_order[k - nq - 1];
    for (guint i = 0; i < a->peaks->len; i++) {
      g_autofree gchar *key = ad_report_peak_key(g_array_index(a->peaks, AdPeak, i).name);
      if (!used[i] && strcmp(key, want) == 0)
        g_array_append_val(order, i), used[i] = TRUE;
    }
  }
  for (guint i = 0; i < a->peaks->len; i++)
    if (!used[i])
      g_array_append_val(order, i);
  g_free(used);
  return order;
}

void ad_report_peaks_table(AdFlow *f, const AdReportModel *m, const AdReportTrial *t)
{
  /* the value's column holds "−12.3 N·m (−13.5–−11.1)" (issue 16) */
  static const double w[] = {2.46, 1.43, 0.48, 0.58, 1.7};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT,
                                  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT};
  static const double wt[] = {3.4, 1.6, 1.0, 1.15};
  static const double wr[] = {3.0, 1.5, 2.65};
  AdFlowTable *tb = ad_flow_table_new(5, w, a);
  AdFlowTable *tt = ad_flow_table_new(4, wt, a);
  AdFlowTable *tr = ad_flow_table_new(3, wr, a);
  const char *head[] = {C_("report", "Peak"), C_("report", "Value"), C_("report", "At (s)"),
                        /* xgettext:no-c-format */
                        _("% of norm"), C_("report", "Norm and source")};
  const char *head_t[] = {C_("report", "Torque component"), C_("report", "Peak"),
                          C_("report", "At (s)"), ""};
  int age = ad_report_age_years(m->patient->birth_date, m->session->date);
  guint n_torques = 0, n_reach = 0;
  gboolean floored = FALSE;
  size_t n_moves = 0;
  int moved = described_movement(t, &n_moves);
  /* The third column says which movement a figure is of, when there are
   * several; it had no heading. */
  const char *head_r[] = {C_("report", "Reach and workspace"), C_("report", "Value"),
                          n_moves > 1 && moved > 0
                              /* Translators: the heading of the column saying which of the
                               * trial's movements a reach figure is of ("1 of 2 (the fastest)") */
                              ? C_("report", "Movement")
                              : ""};
  ad_flow_table_header(tb, head);
  ad_flow_table_header(tt, head_t);
  ad_flow_table_header(tr, head_r);
  g_autoptr(GPtrArray) sources = g_ptr_array_new_with_free_func(g_free);
  GArray *order = peak_order(t->analysis);
  for (guint r = 0; r < order->len; r++) {
    const AdPeak *p = &g_array_index(t->analysis->peaks, AdPeak, g_array_index(order, guint, r));
    if (g_str_has_suffix(p->name, "% of norm"))
      continue; /* shown beside its moment */
    const char *label = ad_report_quantity_label(p->name);
    g_autofree gchar *name = g_markup_escape_text(label ? label : p->name, -1);
    g_autofree gchar *vn = ad_report_peak_value(p);
    /* its 95 % band after it when the analysis stored one (issue 16) */
    g_autofree gchar *band = ad_report_peak_band(p, ad_analysis_record_peak_band(t->analysis, p));
    g_autofree gchar *value = band ? g_strdup_printf("<b>%s</b> %s", vn, band)
                                   : g_strdup_printf("<b>%s</b>", vn);
    g_autofree gchar *at = ad_report_number(p->at_s, 2);
    g_autofree gchar *key = ad_report_peak_key(p->name);
    if (key[0] == 'T' && strlen(key) == 5) {
      ad_report_row(tt, name, value, at, "", NULL);
      n_torques++;
      continue;
    }
    if (!g_str_has_prefix(p->name, "peak ")) {
      /* Say which movement a figure of one movement is of, when there are
       * several (it read as if of the whole trial). */
      g_autofree gchar *which = n_moves > 1 && moved > 0 && of_one_movement(key)
                                    /* Translators: under the heading "Movement": movement
                                     * k of the trial's n, the fastest */
                                    ? g_strdup_printf(_("%d of %zu (the fastest)"), moved,
                                                      n_moves)
                                    : g_strdup("");
      ad_report_row(tr, name, value, which, NULL);
      n_reach++;
      continue;
    }
    AdReportNorm norm;
    ad_report_norm_for_peak(&norm, p->name, p->value, m->patient->sex, age);
    double pct = norm.below_floor ? (double)NAN : stored_percent(t->analysis, p->name);
    if (!isfinite(pct))
      pct = norm.percent;
    g_autofree gchar *pct_n = ad_report_number(pct, 0);
    g_autofree gchar *pct_s = isfinite(pct) ? g_strdup_printf("<b>%s %%</b>", pct_n)
                                            : g_strdup("—");
    g_autofree gchar *mean = ad_report_number(norm.mean_Nm, 1);
    guint ref = 0;
    for (guint k = 0; norm.found && k < sources->len && !ref; k++)
      if (strcmp(sources->pdata[k], norm.source) == 0)
        ref = k + 1;
    if (norm.found && !ref && !norm.below_floor) {
      g_ptr_array_add(sources, g_strdup(norm.source));
      ref = sources->len;
    }
    /* Translators: the norm in N·m, then the number of its source below the table */
    g_autofree gchar *source = norm.below_floor ? g_markup_printf_escaped("<i>%s</i>",
                                                                          ad_report_floor_text())
                               : norm.found ? g_strdup_printf(_("%s N·m [%u]"), mean, ref)
                                            : g_strdup_printf("<i>%s</i>", norm.reason);
    ad_report_row(tb, name, value, at, pct_s, source, NULL);
    floored |= norm.below_floor;
  }
  g_array_unref(order);
  ad_flow_text(f, AD_FLOW_H2, C_("report", "Peak values"));
  ad_flow_table(f, tb);
  ad_flow_text(f, AD_FLOW_SMALL,
               /* xgettext:no-c-format */
               _("% of norm: the peak against the mean maximal isometric strength of people of "
                 "the patient's sex and age (the source is named). A peak in a movement is not "
                 "a maximal effort, so it is a lower bound of the patient's strength."));
  if (floored)
    ad_flow_text(f, AD_FLOW_SMALL,
                 /* Translators: explains ad_report_floor_text(), "below the measurable
                  * floor", in the peak table */
                 /* xgettext:no-c-format */
                 _("Below the measurable floor: a peak under 0.05 N·m, the level of the "
                   "noise, has no % of norm (its sign does not even give the direction)."));
  for (guint k = 0; k < sources->len; k++) {
    g_autofree gchar *said = ad_report_data_text(sources->pdata[k]);
    g_autofree gchar *src = g_markup_escape_text(said, -1);
    g_autofree gchar *note = g_strdup_printf("[%u] %s", k + 1, src);
    ad_flow_text(f, AD_FLOW_SMALL, note);
  }
  if (n_reach > 0)
    ad_flow_table(f, tr);
  else
    ad_flow_table_free(tr);
  if (n_torques > 0) {
    ad_flow_table(f, tt);
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("Torque components: eq. 30's torques along each segment's own axes, with "
                   "those axes' signs. A component can have the opposite sign of the same "
                   "joint's moment in Peak values, which is signed by the movement it drives "
                   "(flexion, abduction, internal rotation, pronation, radial deviation "
                   "positive)."));
  } else
    ad_flow_table_free(tt);
}
