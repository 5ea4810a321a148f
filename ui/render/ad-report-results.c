/* ad-report-results.c — §3 and §4 of the report: per trial the joint angle
 * ranges, the plots of the joint moments, the hand speed and the
 * workspace (drawn by the one plot renderer, ad-plot.h, as vectors), the
 * peak table with % of norm; then the car controls.
 */
#include "config.h"

#include "ad-report-sections.h"

#include "ad-arm-plots.h"
#include "ad-plot.h"
#include "ad-report-format.h"
#include "ad-report-norms.h"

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
  AdPlotPhase phase[2];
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
    sf->plot[i].x_label = _("Time (s)");
    sf->plot[i].empty_text = _("no data");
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

/* A clinical moment's series if the analysis holds it. */
static const AdSeries *moment_series(const AdAnalysisRecord *a, int k)
{
  size_t n;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &n);
  return (size_t)k < n ? ad_report_find_series(a, q[k].series) : NULL;
}

static void moments_figure(AdFlow *f, const AdReportTrial *t)
{
  static const char *const torques[] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                        "T21x2", "T32y2", "T32z2"};
  const char *clinical[] = {_("Flexion"),       _("Abduction"),      _("Internal rotation"),
                            _("Elbow flexion"), _("Pronation"),      _("Wrist flexion"),
                            _("Radial deviation")};
  gboolean have_clinical = FALSE;
  for (int k = 0; k < 7; k++)
    have_clinical |= moment_series(t->analysis, k) != NULL;
  SeriesFigure *sf = series_figure_new(2);
  sf->plot[0].title = _("Shoulder");
  sf->plot[1].title = _("Elbow, forearm and wrist");
  for (int i = 0; i < 2; i++)
    sf->plot[i].y_label = _("Moment (N·m)");
  for (int k = 0; k < 7; k++) {
    const AdSeries *s = have_clinical ? moment_series(t->analysis, k)
                                      : ad_report_find_series(t->analysis, torques[k]);
    add_series(sf, k < 3 ? 0 : 1, s, 1.0, have_clinical ? clinical[k] : torques[k]);
  }
  ad_flow_text(f, AD_FLOW_H2, have_clinical ? _("Joint moments") : _("Joint torques"));
  ad_flow_figure(f, 178, draw_series_figure, sf, series_figure_free);
  if (!have_clinical)
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("The seven torque components of the arm model (eq. 27), each about its "
                   "segment's own axes: T10 at the shoulder (x along the upper arm), T12y1 the "
                   "elbow flexion axis, T21x2 along the forearm, T32 at the wrist."));
}

static void speed_figure(AdFlow *f, const AdReportTrial *t)
{
  const AdSeries *s = ad_report_find_series(t->analysis, "hand_speed");
  if (!s)
    return;
  SeriesFigure *sf = series_figure_new(1);
  sf->plot[0].y_label = _("Speed (m/s)");
  sf->plot[0].legend = false;
  add_series(sf, 0, s, 1.0, _("Hand speed"));
  double best = NAN, at = NAN;
  for (gsize i = 0; i < s->n_samples; i++)
    if (isfinite(s->samples[i]) && !(s->samples[i] <= best)) {
      best = s->samples[i];
      at = s->t0_s + (double)i / s->rate_hz;
    }
  if (isfinite(best)) {
    g_autofree gchar *v = ad_report_number(best, 2);
    /* Translators: the mark of the peak hand speed on the plot */
    sf->phase[0].label = keep(sf, g_strdup_printf(_("peak %s m/s"), v));
    sf->phase[0].t_start_s = at;
    sf->phase[0].t_end_s = NAN;
    sf->plot[0].phases = sf->phase[0].label ? sf->phase : NULL;
    sf->plot[0].n_phases = 1;
  }
  ad_flow_text(f, AD_FLOW_H2, _("Hand speed"));
  ad_flow_figure(f, 112, draw_series_figure, sf, series_figure_free);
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
  wf->path.label = _("Hand path");
  wf->path.n = n;
  wf->path.xyz_cm = wf->xyz;
  wf->path.color = AD_COLOR_BLUE;
  wf->ws.paths = &wf->path;
  wf->ws.n_paths = 1;
  wf->ws.hull_xyz_cm = wf->xyz;
  wf->ws.n_hull = n;
  wf->ws.hull_label = _("outline of the reach");
  wf->ws.plane_titles[AD_PLANE_SAGITTAL] = _("Side view (sagittal)");
  wf->ws.plane_titles[AD_PLANE_FRONTAL] = _("Front view (frontal)");
  wf->ws.plane_titles[AD_PLANE_TRANSVERSE] = _("Top view (transverse)");
  wf->ws.axis_labels[0] = _("X forward (cm)");
  wf->ws.axis_labels[1] = _("Y left (cm)");
  wf->ws.axis_labels[2] = _("Z up (cm)");
  wf->ws.font_family = PLOT_FONT;
  wf->ws.font_size = PLOT_FONT_SIZE;
  wf->ws.empty_text = _("no data");
  ad_flow_text(f, AD_FLOW_H2, _("Workspace of the hand"));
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

/* ---- tables ------------------------------------------------------------- */

static void angles_table(AdFlow *f, const AdReportTrial *t)
{
  static const char *const names[] = {"shoulder_flexion", "shoulder_abduction",
                                      "shoulder_rotation", "elbow_flexion",
                                      "pronation",         "wrist_flexion",
                                      "wrist_deviation"};
  static const double w[] = {2.4, 1, 1, 1};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT,
                                  AD_FLOW_ALIGN_RIGHT};
  AdFlowTable *tb = ad_flow_table_new(4, w, a);
  const char *head[] = {_("Joint angle"), _("Smallest (°)"), _("Largest (°)"), _("Range (°)")};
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
  ad_flow_text(f, AD_FLOW_H2, _("Joint angles reached"));
  ad_flow_table(f, tb);
}

static void peaks_table(AdFlow *f, const AdReportModel *m, const AdReportTrial *t)
{
  static const double w[] = {2.6, 0.95, 0.7, 0.8, 1.6};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT,
                                  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT};
  static const double wt[] = {3.3, 1.0, 0.8, 2.05};
  AdFlowTable *tb = ad_flow_table_new(5, w, a);
  AdFlowTable *tt = ad_flow_table_new(4, wt, a);
  const char *head[] = {_("Peak"), _("Value"), _("At (s)"), _("% of norm"), _("Norm and source")};
  const char *head_t[] = {_("Torque component"), _("Peak"), _("At (s)"), ""};
  ad_flow_table_header(tb, head);
  ad_flow_table_header(tt, head_t);
  int age = ad_report_age_years(m->patient->birth_date, m->session->date);
  guint n_torques = 0;
  g_autoptr(GPtrArray) sources = g_ptr_array_new_with_free_func(g_free);
  /* Rows in the order of the arm (moments by joint, then speed), then any
   * other peak the analysis holds, each once. */
  size_t nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
  GArray *order = g_array_new(FALSE, FALSE, sizeof(guint));
  for (size_t k = 0; k <= nq; k++) {
    g_autofree gchar *want = g_strdup_printf("peak %s", k < nq ? q[k].series : "hand speed");
    for (guint i = 0; i < t->analysis->peaks->len; i++)
      if (g_strcmp0(g_array_index(t->analysis->peaks, AdPeak, i).name, want) == 0)
        g_array_append_val(order, i);
  }
  for (guint i = 0; i < t->analysis->peaks->len; i++) {
    gboolean seen = FALSE;
    for (guint j = 0; j < order->len && !seen; j++)
      seen = g_array_index(order, guint, j) == i;
    if (!seen)
      g_array_append_val(order, i);
  }
  for (guint r = 0; r < order->len; r++) {
    const AdPeak *p = &g_array_index(t->analysis->peaks, AdPeak, g_array_index(order, guint, r));
    const char *label = ad_report_quantity_label(p->name);
    g_autofree gchar *name = g_markup_escape_text(label ? label : p->name, -1);
    int dec = g_strcmp0(p->unit, "m/s") == 0 ? 2 : 1;
    g_autofree gchar *vn = ad_report_number(p->value, dec);
    g_autofree gchar *value = g_strdup_printf("<b>%s</b> %s", vn, ad_report_unit(p->unit));
    g_autofree gchar *at = ad_report_number(p->at_s, 2);
    if (g_str_has_prefix(p->name, "peak T") && strlen(p->name) == 10) {
      ad_report_row(tt, name, value, at, "", NULL);
      n_torques++;
      continue;
    }
    AdReportNorm norm;
    ad_report_norm_for_peak(&norm, p->name, p->value, m->patient->sex, age);
    g_autofree gchar *pct_n = ad_report_number(norm.percent, 0);
    g_autofree gchar *pct = norm.found ? g_strdup_printf("<b>%s %%</b>", pct_n) : g_strdup("—");
    g_autofree gchar *mean = ad_report_number(norm.mean_Nm, 1);
    guint ref = 0;
    for (guint k = 0; norm.found && k < sources->len && !ref; k++)
      if (strcmp(sources->pdata[k], norm.source) == 0)
        ref = k + 1;
    if (norm.found && !ref) {
      g_ptr_array_add(sources, g_strdup(norm.source));
      ref = sources->len;
    }
    /* Translators: the norm in N·m, then the number of its source below the table */
    g_autofree gchar *source = norm.found ? g_strdup_printf(_("%s N·m [%u]"), mean, ref)
                                          : g_strdup_printf("<i>%s</i>", norm.reason);
    ad_report_row(tb, name, value, at, pct, source, NULL);
  }
  g_array_unref(order);
  ad_flow_text(f, AD_FLOW_H2, _("Peak values"));
  ad_flow_table(f, tb);
  ad_flow_text(f, AD_FLOW_SMALL,
               _("% of norm: the peak against the mean maximal isometric strength of people of "
                 "the patient's sex and age (the source is named). A peak in a movement is not "
                 "a maximal effort, so it is a lower bound of the patient's strength."));
  for (guint k = 0; k < sources->len; k++) {
    g_autofree gchar *src = g_markup_escape_text(sources->pdata[k], -1);
    g_autofree gchar *note = g_strdup_printf("[%u] %s", k + 1, src);
    ad_flow_text(f, AD_FLOW_SMALL, note);
  }
  if (n_torques > 0) {
    ad_flow_table(f, tt);
  } else {
    ad_flow_table_free(tt);
  }
}

void ad_report_results_trial(AdFlow *f, const AdReportModel *m, const AdReportTrial *t, guint n)
{
  g_autofree gchar *label = t->trial->label && *t->trial->label
                                ? g_markup_escape_text(t->trial->label, -1)
                                : g_strdup_printf(_("Trial %lld"), (long long)t->trial->id);
  g_autofree gchar *title = g_strdup_printf("3.%u  %s", n, label);
  ad_flow_need(f, 200);
  ad_flow_text(f, AD_FLOW_H2, title);
  g_autofree gchar *rate = ad_report_number(t->trial->frame_rate_hz, 0);
  double dur = t->trial->frame_rate_hz > 0 ? t->frames / t->trial->frame_rate_hz : (double)NAN;
  g_autofree gchar *secs = ad_report_number(dur, 1);
  g_autofree gchar *when = ad_report_date(t->analysis->created_at);
  g_autofree gchar *engine = g_markup_escape_text(t->analysis->engine_version, -1);
  g_autofree gchar *line = g_strdup_printf(
      /* Translators: trial id, frames, rate in Hz, duration in s, analysis
       * date, engine version */
      _("Trial %lld: %d frames at %s Hz (%s s), analysed on %s by %s."),
      (long long)t->trial->id, t->frames, rate, secs, when, engine);
  ad_flow_text(f, AD_FLOW_BODY, line);
  angles_table(f, t);
  moments_figure(f, t);
  speed_figure(f, t);
  workspace_figure(f, t);
  peaks_table(f, m, t);
}

/* The verdict word of a control and a sentence for people. */
static const char *control_verdict(const AdReportControl *c)
{
  if (!c->reachable)
    return _("out of reach");
  if (c->failed || c->limiting < 0)
    return _("within reach");
  return c->ratio <= 1.0 ? _("can be used") : _("too heavy");
}

static gchar *control_sentence(const AdReportControl *c)
{
  g_autofree gchar *label = g_markup_escape_text(c->label, -1);
  g_autofree gchar *margin = ad_report_number(fabs(c->margin_mm), 0);
  if (!c->reachable)
    return isfinite(c->margin_mm)
               /* Translators: control, distance in mm */
               ? g_strdup_printf(_("<b>%s</b> is out of reach: %s mm beyond the furthest the hand "
                                   "went. Bring the control closer, move the seat, or choose an "
                                   "aid that comes to the hand."),
                                 label, margin)
               : g_strdup_printf(_("<b>%s</b> could not be checked for reach: the hand path has "
                                   "too few points."),
                                 label);
  if (c->failed || c->limiting < 0)
    return g_strdup_printf(_("<b>%s</b> is within reach (%s mm inside the workspace); its "
                             "demand could not be worked out."),
                           label, margin);
  g_autofree gchar *demand = ad_report_number(c->demand_Nm, 1);
  g_autofree gchar *cap = ad_report_number(c->capacity_Nm, 1);
  const char *joint = ad_report_moment_label(c->limiting);
  if (!isfinite(c->ratio))
    return g_strdup_printf(_("<b>%s</b> is within reach, but it needs %s N·m of %s, a moment "
                             "the patient did not produce in the trials: test it in the car "
                             "before deciding."),
                           label, demand, joint);
  g_autofree gchar *pct = ad_report_number(100.0 * c->ratio, 0);
  if (c->ratio <= 1.0)
    /* Translators: control, moment N·m, joint moment name, percent, capacity N·m */
    return g_strdup_printf(_("<b>%s</b> can be used: it is within reach and needs %s N·m of %s, "
                             "%s %% of the %s N·m the patient produced."),
                           label, demand, joint, pct, cap);
  return g_strdup_printf(_("<b>%s</b> is within reach but too heavy: it needs %s N·m of %s, "
                           "%s %% of the %s N·m the patient produced. Consider a lighter control "
                           "or an aid."),
                         label, demand, joint, pct, cap);
}

void ad_report_results_controls(AdFlow *f, const AdReportModel *m)
{
  ad_flow_text(f, AD_FLOW_H1, _("4  Car controls"));
  g_autofree gchar *library = NULL;
  const char *why = NULL;
  g_autoptr(GPtrArray) controls = ad_report_controls_evaluate(m, &library, &why);
  if (!controls) {
    /* Translators: %s says why */
    g_autofree gchar *s = g_strdup_printf(_("The car controls could not be checked: %s."), why);
    ad_flow_text(f, AD_FLOW_NOTE, s);
    return;
  }
  g_autofree gchar *lib = g_markup_escape_text(library, -1);
  g_autofree gchar *intro = g_strdup_printf(
      /* Translators: %s is the file of the control library */
      _("Each control of the library %s is checked against this arm: is it inside the space the "
        "hand reached (margin in mm, negative outside), and what joint moment is needed to hold "
        "the hand there and work it, against the largest moment the patient produced in that "
        "direction (demand / capacity; above 100 %% the control is too heavy)."),
      lib);
  ad_flow_text(f, AD_FLOW_BODY, intro);
  static const double w[] = {2.3, 0.8, 1.4, 0.9, 0.9, 1.0};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT,  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT,
                                  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT};
  AdFlowTable *tb = ad_flow_table_new(6, w, a);
  const char *head[] = {_("Control"),          _("Margin (mm)"), _("Limiting joint"),
                        _("Demand (N·m)"),     _("Demand / capacity"), _("Verdict")};
  ad_flow_table_header(tb, head);
  for (guint i = 0; i < controls->len; i++) {
    const AdReportControl *c = controls->pdata[i];
    g_autofree gchar *label = g_markup_escape_text(c->label, -1);
    g_autofree gchar *margin = ad_report_number(c->margin_mm, 0);
    g_autofree gchar *demand = ad_report_number(c->demand_Nm, 1);
    g_autofree gchar *pct_n = ad_report_number(100.0 * c->ratio, 0);
    g_autofree gchar *ratio = isfinite(c->ratio) && c->ratio > 9.99 ? g_strdup("> 999 %")
                              : isfinite(c->ratio) ? g_strdup_printf("%s %%", pct_n)
                              : c->limiting >= 0 ? g_strdup("∞")
                                                 : g_strdup("—");
    g_autofree gchar *verdict = g_strdup_printf("<b>%s</b>", control_verdict(c));
    ad_report_row(tb, label, margin, c->limiting >= 0 ? ad_report_moment_label(c->limiting) : "—",
                  demand, ratio, verdict, NULL);
  }
  ad_flow_table(f, tb);
  for (guint i = 0; i < controls->len; i++) {
    g_autofree gchar *line = control_sentence(controls->pdata[i]);
    g_autofree gchar *bullet = g_strdup_printf("• %s", line);
    ad_flow_text(f, AD_FLOW_BODY, bullet);
  }
  ad_flow_text(f, AD_FLOW_SMALL,
               _("Positions of the controls are those of the library for a typical car and seat "
                 "setting; the capacity is what the patient produced in the trials, a lower bound "
                 "of their strength."));
}
