/* ad-report-results.c — §3 of the report: per trial the joint angle
 * ranges, the plots of the joint moments, the hand speed and the
 * workspace (drawn by the one plot renderer, ad-plot.h, as vectors), the
 * peak table with % of norm, the reach figures and the torque components.
 * Its tables are in ad-report-results-tables.c; the car controls (§4)
 * are in ad-report-controls.c.
 */
#include "config.h"

#include "ad-report-sections.h"

#include "ad-arm-plots.h"
#include "ad-plot.h"
#include "ad-report-format.h"
#include "ad-report-norms.h"
#include "ad-report-sensitivity.h"

#include "armdyn/metrics.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

#define PLOT_FONT "DejaVu Sans"
#define PLOT_FONT_SIZE 7.2

/* ---- figures ------------------------------------------------------------ */

/* One or two time-series panels side by side, owning their data. */
typedef struct {
  int n_panels;
  AdPlot plot[2];
  AdPlotSeries series[2][8];
  AdPlotPhase phase[2][AD_METRICS_MAX_PHASES + 1];
  AdPlotRange range[2][8];
  GPtrArray *owned; /* strings and sample buffers */
} SeriesFigure;

static void series_figure_free(gpointer data)
{
  SeriesFigure *sf = data;
  g_ptr_array_unref(sf->owned);
  g_free(sf);
}

static const char *keep(SeriesFigure *sf, gchar *s)
{
  g_ptr_array_add(sf->owned, s);
  return s;
}

static void draw_series_figure(cairo_t *cr, double x, double y, double w, double h, gpointer data)
{
  SeriesFigure *sf = data;
  double gap = 14, pw = (w - gap * (sf->n_panels - 1)) / sf->n_panels;
  for (int i = 0; i < sf->n_panels; i++) {
    cairo_save(cr);
    cairo_translate(cr, x + i * (pw + gap), y);
    ad_plot_render(cr, &sf->plot[i], pw, h);
    cairo_restore(cr);
  }
}

static SeriesFigure *series_figure_new(int n_panels)
{
  SeriesFigure *sf = g_new0(SeriesFigure, 1);
  sf->n_panels = n_panels;
  sf->owned = g_ptr_array_new_with_free_func(g_free);
  for (int i = 0; i < n_panels; i++) {
    sf->plot[i] = ad_plot_default();
    sf->plot[i].series = sf->series[i];
    sf->plot[i].font_family = PLOT_FONT;
    sf->plot[i].font_size = PLOT_FONT_SIZE;
    sf->plot[i].line_width = 1.1;
    sf->plot[i].x_label = C_("report", "Time (s)");
    sf->plot[i].empty_text = C_("report", "no data");
  }
  return sf;
}

/* Adds series s (scaled by `scale`) to panel i. */
static void add_series(SeriesFigure *sf, int i, const AdSeries *s, double scale, const char *label)
{
  AdPlot *p = &sf->plot[i];
  size_t k = p->n_series;
  if (k >= 8 || !s)
    return;
  double *y = g_new(double, s->n_samples ? s->n_samples : 1);
  for (gsize j = 0; j < s->n_samples; j++)
    y[j] = s->samples[j] * scale;
  g_ptr_array_add(sf->owned, y);
  AdPlotSeries *ps = &sf->series[i][k];
  ps->label = keep(sf, g_strdup(label));
  ps->n = s->n_samples;
  ps->t0_s = s->t0_s;
  ps->rate_hz = s->rate_hz;
  ps->y = y;
  ps->color = ad_color_for_index(k);
  ps->style = ad_line_style_for_index(k);
  p->n_series = k + 1;
}

/* The 95 % uncertainty band of the series just added to panel i (issue
 * 16), when the analysis holds "<name>_lo" and "<name>_hi"; TRUE if so. */
static gboolean add_band(SeriesFigure *sf, int i, const AdAnalysisRecord *a, const AdSeries *s,
                         double scale)
{
  AdPlot *p = &sf->plot[i];
  if (!s || p->n_series == 0)
    return FALSE;
  g_autofree gchar *nlo = g_strdup_printf("%s_lo", s->name);
  g_autofree gchar *nhi = g_strdup_printf("%s_hi", s->name);
  const AdSeries *lo = ad_report_find_series(a, nlo), *hi = ad_report_find_series(a, nhi);
  if (!lo || !hi || lo->n_samples != s->n_samples || hi->n_samples != s->n_samples)
    return FALSE;
  double *l = g_new(double, s->n_samples ? s->n_samples : 1);
  double *h = g_new(double, s->n_samples ? s->n_samples : 1);
  for (gsize j = 0; j < s->n_samples; j++) {
    l[j] = lo->samples[j] * scale;
    h[j] = hi->samples[j] * scale;
  }
  g_ptr_array_add(sf->owned, l);
  g_ptr_array_add(sf->owned, h);
  sf->series[i][p->n_series - 1].lo = l;
  sf->series[i][p->n_series - 1].hi = h;
  return TRUE;
}

/* A clinical moment's series if the analysis holds it. */
static const AdSeries *moment_series(const AdAnalysisRecord *a, int k)
{
  size_t n;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &n);
  return (size_t)k < n ? ad_report_find_series(a, q[k].series) : NULL;
}

/* The normative band (mean ± SD, in the direction of the trial's peak:
 * ad_report_norm_band) of clinical moment k, added to panel i as a norm
 * lane (ad-plot.h); FALSE when there is none. */
static gboolean add_norm_band(SeriesFigure *sf, int i, const AdReportModel *m,
                              const AdReportTrial *t, int k, const AdSeries *s, const char *label)
{
  double peak = 0;
  for (gsize j = 0; s && j < s->n_samples; j++)
    if (isfinite(s->samples[j]) && fabs(s->samples[j]) > fabs(peak))
      peak = s->samples[j];
  size_t nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
  g_autofree gchar *name = g_strdup_printf("peak %s", q[k].series);
  AdReportNorm norm;
  ad_report_norm_for_peak(&norm, name, peak,  m->patient->sex,
                          ad_report_age_years(m->patient->birth_date, m->session->date));
  AdPlot *p = &sf->plot[i];
  AdPlotRange *r = &sf->range[i][p->n_ranges];
  if (p->n_ranges >= 8 || !ad_report_norm_band(&norm, peak, &r->y_lo, &r->y_hi, NULL))
    return FALSE;
  r->norm = true;
  r->label = keep(sf, ad_report_norm_legend(label));
  r->color = sf->series[i][p->n_series - 1].color;
  p->ranges = sf->range[i];
  p->n_ranges++;
  return TRUE;
}

/* The sources are those stored with the bands (ad-analysis-bands.c):
 * a digitised session's also hold the videos' pixel noise and calibration. */
static const char *uncertainty_note(const AdAnalysisRecord *a)
{
  if (a && a->parameters && strstr(a->parameters, "uncertainty-sources=markers,calibration"))
    return _("Shaded around a line: its uncertainty band (95 %), from the digitisation noise of "
             "the videos, the cameras' calibration, the static trial and the spread of "
             "published body-segment tables (Monte Carlo).");
  return _("Shaded around a line: its uncertainty band (95 %), from the marker noise, the static "
           "trial and the spread of published body-segment tables (Monte Carlo).");
}

/* Returns whether the uncertainty bands' note was printed under it. */
static gboolean moments_figure(AdFlow *f, const AdReportModel *m, const AdReportTrial *t)
{
  static const char *const torques[] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                        "T21x2", "T32y2", "T32z2"};
  /* The moments' names of the Results screen's legend (ad-arm-plots.c):
   * one name per quantity in the window and the report. */
  size_t nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
  const char *clinical[7];
  for (size_t k = 0; k < 7; k++)
    clinical[k] = k < nq ? ad_arm_label(&q[k]) : torques[k];
  gboolean have_clinical = FALSE;
  for (int k = 0; k < 7; k++)
    have_clinical |= moment_series(t->analysis, k) != NULL;
  SeriesFigure *sf = series_figure_new(2);
  sf->plot[0].title = C_("report", "Shoulder");
  sf->plot[1].title = C_("report", "Elbow, forearm and wrist");
  for (int i = 0; i < 2; i++)
    sf->plot[i].y_label = C_("report", "Moment (N·m)");
  gboolean bands = FALSE, unc = FALSE;
  for (int k = 0; k < 7; k++) {
    const AdSeries *s = have_clinical ? moment_series(t->analysis, k)
                                      : ad_report_find_series(t->analysis, torques[k]);
    add_series(sf, k < 3 ? 0 : 1, s, 1.0, have_clinical ? clinical[k] : torques[k]);
    unc |= add_band(sf, k < 3 ? 0 : 1, t->analysis, s, 1.0);
    if (have_clinical && s)
      bands |= add_norm_band(sf, k < 3 ? 0 : 1, m, t, k, s, clinical[k]);
  }
  ad_flow_text(f, AD_FLOW_H2,
               have_clinical ? C_("report", "Net joint moments") : C_("report", "Joint torques"));
  ad_flow_figure(f, 190, draw_series_figure, sf, series_figure_free);
  if (bands)
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("Bars right of a plot: the normative maximal isometric moment (mean ± SD, "
                   "or the mean alone where the source gives no SD; the line marks the mean) of "
                   "people of the patient's sex and age, one bar per moment in its colour, in "
                   "the direction of the trial's peak, where a norm exists and the peak is at "
                   "least 0.05 N·m (see the peak table for its source). A norm beyond the axis "
                   "is marked by an arrow with its value."));
  if (unc)
    ad_flow_text(f, AD_FLOW_SMALL, uncertainty_note(t->analysis));
  if (!have_clinical)
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("The seven torque components of the arm model (eq. 27), each about its "
                   "segment's own axes: T10 at the shoulder (x along the upper arm), T12y1 the "
                   "elbow flexion axis, T21x2 along the forearm, T32 at the wrist."));
  return unc;
}

/* The bands' note once per trial: under the moments when it is there
 * (the same sentence under the hand speed, a few lines on, repeated it). */
static void speed_figure(AdFlow *f, const AdReportTrial *t, gboolean noted)
{
  const AdSeries *s = ad_report_find_series(t->analysis, "hand_speed");
  if (!s)
    return;
  SeriesFigure *sf = series_figure_new(1);
  sf->plot[0].y_label = C_("report", "Speed (m/s)");
  sf->plot[0].legend = false;
  add_series(sf, 0, s, 1.0, C_("report", "Hand speed"));
  gboolean unc = add_band(sf, 0, t->analysis, s, 1.0);
  double best = NAN, at = NAN;
  for (gsize i = 0; i < s->n_samples; i++)
    if (isfinite(s->samples[i]) && !(s->samples[i] <= best)) {
      best = s->samples[i];
      at = s->t0_s + (double)i / s->rate_hz;
    }
  /* The movements, shaded and numbered as on the Results screen (the
   * same detection, ad_report_phases, and the same renderer); the one
   * holding the peak says it in its label (a mark of its own at the peak
   * ran into that label). Without movements the peak alone is marked. */
  AdPlotPhase *ph = sf->phase[0];
  double t0[AD_METRICS_MAX_PHASES], t1[AD_METRICS_MAX_PHASES];
  gsize np = ad_report_phases(t->analysis, t0, t1, AD_METRICS_MAX_PHASES);
  g_autofree gchar *v = isfinite(best) ? ad_report_number(best, 2) : NULL;
  gboolean told = FALSE;
  for (gsize k = 0; k < np; k++) {
    gboolean here = v && !told && t0[k] <= at && at <= t1[k];
    ph[k].label = keep(sf, here
                               /* Translators: a movement found from the hand speed (counted
                                * from 1) and the peak hand speed in it, m/s */
                               ? g_strdup_printf(_("Movement %d, peak %s m/s"), (int)k + 1, v)
                               /* TRANSLATORS: a movement phase found from the hand speed; %d counts from 1 */
                               : g_strdup_printf(_("Movement %d"), (int)k + 1));
    ph[k].t_start_s = t0[k];
    ph[k].t_end_s = t1[k];
    told |= here;
  }
  if (v && !told) {
    /* Translators: the mark of the peak hand speed on the plot */
    ph[np].label = keep(sf, g_strdup_printf(_("peak %s m/s"), v));
    ph[np].t_start_s = at;
    ph[np].t_end_s = NAN;
    np++;
  }
  sf->plot[0].phases = np ? ph : NULL;
  sf->plot[0].n_phases = np;
  ad_flow_text(f, AD_FLOW_H2, C_("report", "Hand speed"));
  ad_flow_figure(f, 112, draw_series_figure, sf, series_figure_free);
  if (unc && !noted)
    ad_flow_text(f, AD_FLOW_SMALL, uncertainty_note(t->analysis));
}

typedef struct {
  AdWorkspace ws;
  AdWorkspacePath path;
  double *xyz;
} WorkspaceFigure;

static void workspace_figure_free(gpointer data)
{
  WorkspaceFigure *wf = data;
  g_free(wf->xyz);
  g_free(wf);
}

static void draw_workspace(cairo_t *cr, double x, double y, double w, double h, gpointer data)
{
  WorkspaceFigure *wf = data;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  ad_workspace_render(cr, &wf->ws, w, h);
  cairo_restore(cr);
}

static void workspace_figure(AdFlow *f, const AdReportTrial *t)
{
  const AdSeries *axis[3] = {ad_report_find_series(t->analysis, "hand_x"),
                             ad_report_find_series(t->analysis, "hand_y"),
                             ad_report_find_series(t->analysis, "hand_z")};
  if (!axis[0] || !axis[1] || !axis[2])
    return;
  gsize n = MIN(axis[0]->n_samples, MIN(axis[1]->n_samples, axis[2]->n_samples));
  double shoulder[3] = {0, 0, 0};
  gboolean relative = ad_report_shoulder_lab(t->analysis, shoulder);
  WorkspaceFigure *wf = g_new0(WorkspaceFigure, 1);
  wf->xyz = g_new(double, 3 * n + 1);
  for (gsize i = 0; i < n; i++)
    for (int k = 0; k < 3; k++)
      wf->xyz[3 * i + (gsize)k] = 100.0 * (axis[k]->samples[i] - shoulder[k]);
  wf->ws = ad_workspace_default();
  wf->path.label = C_("report", "Hand path");
  wf->path.n = n;
  wf->path.xyz_cm = wf->xyz;
  wf->path.color = AD_COLOR_BLUE;
  wf->ws.paths = &wf->path;
  wf->ws.n_paths = 1;
  wf->ws.hull_xyz_cm = wf->xyz;
  wf->ws.n_hull = n;
  wf->ws.hull_label = C_("report", "outline of the reach");
  wf->ws.plane_titles[AD_WS_PLANE_SAGITTAL] = C_("report", "Side view (sagittal)");
  wf->ws.plane_titles[AD_WS_PLANE_FRONTAL] = C_("report", "Front view (frontal)");
  wf->ws.plane_titles[AD_WS_PLANE_TRANSVERSE] = C_("report", "Top view (transverse)");
  wf->ws.axis_labels[0] = C_("report", "X forward (cm)");
  wf->ws.axis_labels[1] = C_("report", "Y left (cm)");
  wf->ws.axis_labels[2] = C_("report", "Z up (cm)");
  wf->ws.font_family = PLOT_FONT;
  wf->ws.font_size = PLOT_FONT_SIZE;
  wf->ws.empty_text = C_("report", "no data");
  ad_flow_text(f, AD_FLOW_H2, C_("report", "Workspace of the hand"));
  ad_flow_figure(f, 168, draw_workspace, wf, workspace_figure_free);
  ad_flow_text(f, AD_FLOW_SMALL,
               relative ? _("The hand's path seen from the side, the front and above, in "
                            "centimetres from the centre of the shoulder (+), X forward, Y to "
                            "the patient's left, Z up; the grey area is the outline of the "
                            "space the hand reached.")
                        : _("The hand's path seen from the side, the front and above, in "
                            "centimetres in the frame of the calibration cube (X forward, Y to "
                            "the left, Z up)."));
}

void ad_report_results_trial(AdFlow *f, const AdReportModel *m, const AdReportTrial *t, guint n)
{
  /* Its kind and place alone (the name is the title; an unnamed trial's
   * title is its kind and place too, never the store's id). */
  g_autofree gchar *kind = ad_trial_kind_place(t->trial->kind, t->number, t->only_of_kind);
  g_autofree gchar *place = g_markup_escape_text(kind, -1);
  g_autofree gchar *full = ad_trial_title_at(t->trial, t->number, t->only_of_kind);
  g_autofree gchar *label = g_markup_escape_text(t->trial->label ? t->trial->label : "", -1);
  g_autofree gchar *title =
      g_strdup_printf("3.%u  %s", n, g_strcmp0(full, kind) == 0 ? place : label);
  ad_flow_need(f, 200);
  ad_flow_text(f, AD_FLOW_H2, title);
  g_autofree gchar *rate = ad_report_number(t->trial->frame_rate_hz, 0);
  double dur = t->trial->frame_rate_hz > 0 ? t->frames / t->trial->frame_rate_hz : (double)NAN;
  g_autofree gchar *secs = ad_report_number(dur, 1);
  g_autofree gchar *when = ad_report_date(t->analysis->created_at);
  g_autofree gchar *engine = g_markup_escape_text(t->analysis->engine_version, -1);
  g_autofree gchar *line = g_strdup_printf(
      /* Translators: the trial's kind and place ("Dynamic trial 2"), frames,
       * rate in Hz, duration in s, analysis date, engine version */
      _("%s: %d frames at %s Hz (%s s), analysed on %s by %s."),
      place, t->frames, rate, secs, when, engine);
  ad_flow_text(f, AD_FLOW_BODY, line);
  ad_report_angles_table(f, t);
  gboolean noted = moments_figure(f, m, t);
  speed_figure(f, t, noted);
  workspace_figure(f, t);
  ad_report_peaks_table(f, m, t);
  ad_report_sensitivity_table(f, t->analysis);
}
