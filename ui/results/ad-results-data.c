/* ad-results-data.c — the Results screen's data (see ad-results-data.h):
 * stored analyses → plot views and peak rows. Series names are those of
 * app/cli/cli-db-store.c, through the table of ui/render/ad-arm-plots.c.
 */
#include "config.h"

#include "ad-results-data.h"

#include "ad-format.h"
#include "ad-report-format.h"
#include "ad-report-norms.h"
#include "armdyn/metrics.h"
#include "armdyn/workspace.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

/* The renderer's planes (ad-plot.h) are the metrics' (core workspace.h),
 * in the same order, under names of their own: both headers compile
 * together here. */
_Static_assert((int)AD_WS_PLANE_SAGITTAL == (int)AD_PLANE_SAGITTAL &&
                   (int)AD_WS_PLANE_FRONTAL == (int)AD_PLANE_FRONTAL &&
                   (int)AD_WS_PLANE_TRANSVERSE == (int)AD_PLANE_TRANSVERSE &&
                   (int)AD_WS_N_PLANES == (int)AD_N_PLANES,
               "ad-plot.h and workspace.h planes differ");

void ad_results_trial_free(AdResultsTrial *t)
{
  if (!t)
    return;
  g_free(t->session_date);
  g_free(t->label);
  g_free(t->kind_key);
  ad_analysis_record_free(t->rec);
  g_free(t);
}

/* "Reach forward 2" and "reach forward 1" are the same kind of trial. */
static char *kind_key(const char *label)
{
  g_autofree char *s = g_utf8_casefold(label, -1);
  g_strchomp(s);
  gsize n = strlen(s);
  while (n > 0 && (g_ascii_isdigit(s[n - 1]) || s[n - 1] == ' ' || s[n - 1] == '#'))
    n--;
  return g_strndup(s, n ? n : strlen(s));
}

static gboolean load_session(AdDb *db, const AdSession *s, GPtrArray *out, GError **error)
{
  g_autoptr(GPtrArray) trials = ad_trial_list(db, s->id, error);
  if (!trials)
    return FALSE;
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = g_ptr_array_index(trials, i);
    if (t->kind != AD_TRIAL_DYNAMIC)
      continue;
    GPtrArray *list = ad_analysis_list(db, t->id, error);
    if (!list)
      return FALSE;
    gint64 id = list->len ? ((AdAnalysisRecord *)g_ptr_array_index(list, 0))->id : 0;
    g_ptr_array_unref(list);
    if (!id)
      continue;
    AdAnalysisRecord *rec = ad_analysis_get(db, id, error);
    if (!rec)
      return FALSE;
    AdResultsTrial *r = g_new0(AdResultsTrial, 1);
    r->trial_id = t->id;
    r->session_id = s->id;
    r->session_date = g_strdup(s->date);
    r->label = ad_trial_title(t, trials);
    /* The kind of movement is the label's (its place in the session is
     * not: "Dynamic trial 2: reach forward" is a reach forward). */
    g_autofree char *trimmed = t->label ? g_strstrip(g_strdup(t->label)) : NULL;
    g_autofree char *kind = trimmed && *trimmed ? g_strdup(trimmed)
                                                : ad_trial_kind_place(t->kind, 1, FALSE);
    r->kind_key = kind_key(kind);
    r->rec = rec;
    g_ptr_array_add(out, r);
  }
  return TRUE;
}

static gint by_date(gconstpointer a, gconstpointer b)
{
  const AdSession *x = *(AdSession *const *)a, *y = *(AdSession *const *)b;
  int c = g_strcmp0(x->date, y->date);
  return c ? c : (x->id > y->id) - (x->id < y->id);
}

GPtrArray *ad_results_load(AdDb *db, gint64 session_id, gboolean whole_patient,
                           GError **error)
{
  g_autoptr(AdSession) s = ad_session_get(db, session_id, error);
  if (!s)
    return NULL;
  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_results_trial_free);
  g_autoptr(GPtrArray) sessions = NULL;
  if (whole_patient) {
    sessions = ad_session_list(db, s->patient_id, error);
    if (!sessions) {
      g_ptr_array_unref(out);
      return NULL;
    }
    g_ptr_array_sort(sessions, by_date);
  }
  gboolean ok = TRUE;
  if (sessions)
    for (guint i = 0; ok && i < sessions->len; i++)
      ok = load_session(db, g_ptr_array_index(sessions, i), out, error);
  else
    ok = load_session(db, s, out, error);
  if (!ok) {
    g_ptr_array_unref(out);
    return NULL;
  }
  return out;
}

char *ad_results_signature(AdDb *db, gint64 session_id)
{
  g_autoptr(GPtrArray) trials = ad_trial_list(db, session_id, NULL);
  if (!trials)
    return NULL;
  GString *sig = g_string_new(NULL);
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = g_ptr_array_index(trials, i);
    if (t->kind != AD_TRIAL_DYNAMIC)
      continue;
    g_autoptr(GPtrArray) list = ad_analysis_list(db, t->id, NULL);
    gint64 id = list && list->len ? ((AdAnalysisRecord *)g_ptr_array_index(list, 0))->id : 0;
    g_string_append_printf(sig, "%" G_GINT64_FORMAT ":%" G_GINT64_FORMAT ";", t->id, id);
  }
  return g_string_free(sig, FALSE);
}

const AdSeries *ad_results_series(const AdAnalysisRecord *r, const char *name)
{
  for (guint i = 0; r && i < r->series->len; i++) {
    const AdSeries *s = g_ptr_array_index(r->series, i);
    if (g_strcmp0(s->name, name) == 0)
      return s;
  }
  return NULL;
}

static double *scaled(const AdSeries *s, double k)
{
  double *v = g_new(double, s->n_samples ? s->n_samples : 1);
  for (gsize i = 0; i < s->n_samples; i++)
    v[i] = s->samples[i] * k;
  return v;
}

static gsize count_found(AdArmPlotKind k, const AdAnalysisRecord *r)
{
  gsize nq, found = 0;
  const AdArmQuantity *q = ad_arm_plot_quantities(k, &nq);
  for (gsize i = 0; i < nq; i++)
    found += ad_results_series(r, q[i].series) != NULL;
  return found;
}

static void set_labels(AdPlotView *v, AdArmPlotKind k)
{
  AdPlot p = ad_arm_plot_new(k);
  ad_plot_view_set_labels(v, p.title, p.x_label, p.y_label, p.empty_text);
}

/* The uncertainty band of a stored series `name`, when the analysis holds
 * "<name>_lo" and "<name>_hi" (same unit and sampling; the uncertainty
 * stage writes them): shaded around series idx of v, where y (the series
 * as plotted, gaps included) is finite. */
static void add_band(AdPlotView *v, guint idx, const AdAnalysisRecord *r, const char *name,
                     double scale, const double *y, gsize n)
{
  g_autofree char *lo_name = g_strconcat(name, "_lo", NULL);
  g_autofree char *hi_name = g_strconcat(name, "_hi", NULL);
  const AdSeries *lo = ad_results_series(r, lo_name), *hi = ad_results_series(r, hi_name);
  if (!lo || !hi || lo->n_samples != n || hi->n_samples != n)
    return;
  g_autofree double *a = scaled(lo, scale), *b = scaled(hi, scale);
  for (gsize j = 0; j < n; j++)
    if (!isfinite(y[j]))
      a[j] = b[j] = NAN;
  ad_plot_view_set_band(v, idx, a, b);
}

AdArmPlotKind ad_results_fill_plot(AdPlotView *v, AdArmPlotKind k, const AdAnalysisRecord *r)
{
  ad_plot_view_clear(v);
  if (k == AD_ARM_PLOT_MOMENTS && count_found(k, r) == 0 &&
      count_found(AD_ARM_PLOT_TORQUES, r) > 0)
    k = AD_ARM_PLOT_TORQUES;
  gsize nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(k, &nq);
  if (k == AD_ARM_PLOT_WORKSPACE) {
    AdWorkspace ws = ad_arm_workspace_new();
    ws.show_shoulder = FALSE; /* the store keeps lab coordinates */
    ad_plot_view_set_workspace_mode(v, TRUE);
    ad_plot_view_set_workspace_words(v, &ws);
    ad_plot_view_set_labels(v, ws.title, NULL, NULL, ws.empty_text);
    const AdSeries *c[3];
    for (int i = 0; i < 3; i++)
      if (!(c[i] = ad_results_series(r, q[i].series)))
        return k;
    gsize n = MIN(c[0]->n_samples, MIN(c[1]->n_samples, c[2]->n_samples));
    double *xyz = g_new(double, 3 * (n ? n : 1));
    for (gsize j = 0; j < n; j++)
      for (int i = 0; i < 3; i++)
        xyz[3 * j + (gsize)i] = c[i]->samples[j] * q[i].series_scale;
    /* From the shoulder when the analysis holds its subject model. */
    double sh[3];
    if (ad_report_shoulder_lab(r, sh)) {
      for (gsize j = 0; j < n; j++)
        for (int i = 0; i < 3; i++)
          xyz[3 * j + (gsize)i] -= sh[i] * q[i].series_scale;
      ws.show_shoulder = TRUE;
      ad_plot_view_set_workspace_words(v, &ws);
    }
    ad_plot_view_add_path(v, _("Hand path"), c[0]->t0_s, c[0]->rate_hz, xyz, n, AD_COLOR_BLUE,
                          AD_LINE_SOLID);
    ad_plot_view_set_hull(v, xyz, n);
    g_free(xyz);
    return k;
  }
  ad_plot_view_set_workspace_mode(v, FALSE);
  set_labels(v, k);
  double t0[AD_METRICS_MAX_PHASES], t1[AD_METRICS_MAX_PHASES];
  gsize np = ad_report_phases(r, t0, t1, AD_METRICS_MAX_PHASES);
  for (gsize i = 0; i < np; i++) {
    /* TRANSLATORS: a movement phase found from the hand speed; %d counts from 1 */
    g_autofree char *label = g_strdup_printf(_("Movement %d"), (int)i + 1);
    ad_plot_view_add_phase(v, label, t0[i], t1[i]);
  }
  for (gsize i = 0; i < nq; i++) {
    const AdSeries *s = ad_results_series(r, q[i].series);
    if (!s)
      continue;
    g_autofree double *y = scaled(s, q[i].series_scale);
    /* Frames that eq. 30 flagged near-singular are not plotted as torques
     * (DESIGN §3): they are gaps, like excluded frames. */
    const AdSeries *ns = ad_results_series(r, "near_singular");
    if (ns && (k == AD_ARM_PLOT_MOMENTS || k == AD_ARM_PLOT_TORQUES))
      for (gsize j = 0; j < s->n_samples && j < ns->n_samples; j++)
        if (ns->samples[j] >= 0.5)
          y[j] = NAN;
    AdColor color;
    AdLineStyle style;
    ad_arm_plot_style(i, &color, &style);
    guint idx = ad_plot_view_add_series(v, ad_arm_label(&q[i]), s->t0_s, s->rate_hz, y,
                                        s->n_samples, color, style);
    add_band(v, idx, r, q[i].series, q[i].series_scale, y, s->n_samples);
  }
  return k;
}

void ad_results_add_controls(AdPlotView *v, const AdAnalysisRecord *r, GPtrArray *controls)
{
  double sh[3];
  /* The controls' positions are from the shoulder: only on a view that is. */
  if (!controls || !ad_report_shoulder_lab(r, sh))
    return;
  for (guint i = 0; i < controls->len; i++) {
    const AdReportControl *c = g_ptr_array_index(controls, i);
    if (c->other_arm) /* the other hand's: not where this arm was measured */
      continue;
    ad_plot_view_add_control(v, c->label, c->target_cm, c->reachable,
                             c->in_arm_range && isfinite(c->margin_mm));
  }
}

void ad_results_add_norm_bands(AdPlotView *v, const AdAnalysisRecord *r, AdSex sex,
                               int age_years)
{
  gsize nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
  guint k = 0; /* the view's index of quantity i: ad_results_fill_plot skips missing series */
  for (gsize i = 0; i < nq; i++) {
    if (!ad_results_series(r, q[i].series))
      continue;
    guint series = k++;
    double peak = 0, at = 0, lo, hi;
    if (!ad_results_series_peak(r, q[i].series, q[i].series_scale, &peak, &at))
      continue;
    g_autofree char *name = g_strdup_printf("peak %s", q[i].series);
    AdReportNorm norm;
    ad_report_norm_for_peak(&norm, name, peak, sex, age_years);
    if (!ad_report_norm_band(&norm, peak, &lo, &hi, NULL))
      continue;
    g_autofree char *label = ad_report_norm_legend(ad_arm_label(&q[i]));
    ad_plot_view_add_series_range(v, series, label, lo, hi);
  }
}

void ad_results_fill_compare(AdPlotView *v, AdArmPlotKind k, const AdArmQuantity *q,
                             GPtrArray *trials)
{
  ad_plot_view_clear(v);
  ad_plot_view_set_workspace_mode(v, FALSE);
  AdPlot p = ad_arm_plot_new(k);
  ad_plot_view_set_labels(v, ad_arm_label(q), p.x_label, p.y_label, p.empty_text);
  for (guint i = 0; trials && i < trials->len; i++) {
    const AdResultsTrial *t = g_ptr_array_index(trials, i);
    const AdSeries *s = ad_results_series(t->rec, q->series);
    if (!s)
      continue;
    g_autofree double *y = scaled(s, q->series_scale);
    g_autofree char *date = ad_format_date(t->session_date);
    /* TRANSLATORS: legend of a trial in a comparison: session date · trial label */
    g_autofree char *label = g_strdup_printf(_("%s · %s"), date, t->label);
    ad_plot_view_add_series(v, label, s->t0_s, s->rate_hz, y, s->n_samples,
                            ad_color_for_index(i), ad_line_style_for_index(i));
  }
}

void ad_results_peak_clear(AdResultsPeak *p)
{
  g_free(p->quantity);
  g_free(p->norm_source);
}

gboolean ad_results_series_peak(const AdAnalysisRecord *r, const char *name, double scale,
                                double *value, double *at_s)
{
  const AdSeries *s = ad_results_series(r, name);
  gboolean any = FALSE;
  for (gsize i = 0; s && i < s->n_samples; i++) {
    double v = s->samples[i] * scale;
    if (isfinite(v) && (!any || fabs(v) > fabs(*value))) {
      *value = v;
      *at_s = s->t0_s + (double)i / s->rate_hz;
      any = TRUE;
    }
  }
  return any;
}

/* p's band from the record (ad_analysis_record_extreme_band), in p's
 * display unit (the series times scale). */
static void peak_band(AdResultsPeak *p, const AdAnalysisRecord *r, double scale)
{
  double v = scale != 0.0 ? p->value / scale : (double)NAN;
  const AdBand *b = ad_analysis_record_extreme_band(r, p->series, v >= 0 ? 1 : -1, v);
  p->lo = b ? MIN(b->lo * scale, b->hi * scale) : (double)NAN;
  p->hi = b ? MAX(b->lo * scale, b->hi * scale) : (double)NAN;
}

GArray *ad_results_peaks(const AdAnalysisRecord *r)
{
  GArray *out = g_array_new(FALSE, TRUE, sizeof(AdResultsPeak));
  g_array_set_clear_func(out, (GDestroyNotify)ad_results_peak_clear);
  AdArmPlotKind k = count_found(AD_ARM_PLOT_MOMENTS, r) ? AD_ARM_PLOT_MOMENTS
                                                          : AD_ARM_PLOT_TORQUES;
  AdArmPlotKind kinds[2] = {k, AD_ARM_PLOT_SPEED};
  for (int j = 0; j < 2; j++) {
    gsize nq;
    const AdArmQuantity *q = ad_arm_plot_quantities(kinds[j], &nq);
    for (gsize i = 0; i < nq; i++) {
      AdResultsPeak p = {.percent_of_norm = NAN};
      if (!ad_results_series_peak(r, q[i].series, q[i].series_scale, &p.value, &p.at_s))
        continue;
      p.series = q[i].series;
      /* The report's peak table's names ("Shoulder flexion moment"), one
       * name per quantity on the screen and on paper. */
      const char *named = ad_report_quantity_label(q[i].series);
      p.quantity = g_strdup(named ? named : ad_arm_label(&q[i]));
      p.unit = kinds[j] == AD_ARM_PLOT_SPEED ? "m/s" : "N·m";
      peak_band(&p, r, q[i].series_scale);
      g_array_append_val(out, p);
    }
  }
  /* issue 10: the thorax-relative shoulder angles' peaks, when stored */
  gsize nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_THORAX, &nq);
  for (gsize i = 0; i < nq; i++) {
    AdResultsPeak p = {.percent_of_norm = NAN};
    if (!ad_results_series_peak(r, q[i].series, q[i].series_scale, &p.value, &p.at_s))
      continue;
    p.series = q[i].series;
    p.quantity = g_strdup(ad_arm_label(&q[i]));
    p.unit = "°";
    peak_band(&p, r, q[i].series_scale);
    g_array_append_val(out, p);
  }
  return out;
}
