/* ad-report-sections.c — the report's sections in words and tables
 * (ad-report-sections.h): the title, patient and session, measurement
 * quality with its warnings, the comparison with earlier sessions and the
 * recommendations with the signature lines. The results of each trial and
 * the car controls are in ad-report-results.c.
 *
 * Every sentence is translatable and whole (no glued fragments); numbers
 * come from ad-report-format.c so that they print the same everywhere.
 */
#include "config.h"

#include "ad-report-sections.h"

#include "ad-report-format.h"

#include <glib/gi18n.h>
#include <pango/pangocairo.h>
#include <math.h>
#include <stdarg.h>

void ad_report_row(AdFlowTable *t, const char *first, ...)
{
  const char *cells[8] = {first};
  va_list ap;
  va_start(ap, first);
  for (int i = 1; i < 8; i++) {
    cells[i] = va_arg(ap, const char *);
    if (!cells[i])
      break;
  }
  va_end(ap);
  ad_flow_table_row(t, cells);
}

static const char *sex_label(AdSex sex)
{
  return sex == AD_SEX_MALE ? _("male") : _("female");
}

static const char *side_label(AdPatientSide side)
{
  switch (side) {
  case AD_PATIENT_SIDE_LEFT:
    return _("left");
  case AD_PATIENT_SIDE_RIGHT:
    return _("right");
  case AD_PATIENT_SIDE_BOTH:
    return _("both");
  case AD_PATIENT_SIDE_NONE:
    return _("none");
  default:
    return _("not recorded");
  }
}

static void patient_section(AdFlow *f, const AdReportModel *m)
{
  const AdPatient *p = m->patient;
  const AdSession *s = m->session;
  ad_flow_text(f, AD_FLOW_H1, _("1  Patient and session"));
  static const double w[] = {1.05, 1.95, 1.05, 1.95};
  AdFlowTable *t = ad_flow_table_new(4, w, NULL);
  g_autofree gchar *name = ad_report_escape(p->name);
  g_autofree gchar *code = ad_report_escape(p->code);
  g_autofree gchar *birth = ad_report_date(p->birth_date);
  int age = ad_report_age_years(p->birth_date, s->date);
  g_autofree gchar *birth_age =
      age >= 0 ? g_strdup_printf(
                     /* Translators: birth date, then the age on the session's date */
                     ngettext("%s (%d year old at the session)", "%s (%d years old at the session)",
                              (gulong)age),
                     birth, age)
               : g_strdup(birth);
  g_autofree gchar *mass_n = ad_report_number(p->mass_kg, 1);
  g_autofree gchar *height_n = ad_report_number(p->height_m, 2);
  /* Translators: body mass in kg */
  g_autofree gchar *mass = g_strdup_printf(_("%s kg"), mass_n);
  /* Translators: height in m */
  g_autofree gchar *height = g_strdup_printf(_("%s m"), height_n);
  g_autofree gchar *diagnosis = ad_report_escape(p->diagnosis);
  g_autofree gchar *date = ad_report_date(s->date);
  g_autofree gchar *workshop = ad_report_escape(s->workshop);
  g_autofree gchar *technician = ad_report_escape(s->technician);
  g_autofree gchar *vehicle = ad_report_escape(s->vehicle);
  g_autofree gchar *goal = ad_report_escape(s->goal);
  ad_report_row(t, _("<b>Name</b>"), name, _("<b>Record number</b>"), code, NULL);
  ad_report_row(t, _("<b>Born</b>"), birth_age, _("<b>Sex</b>"), sex_label(p->sex), NULL);
  ad_report_row(t, _("<b>Body mass</b>"), mass, _("<b>Height</b>"), height, NULL);
  ad_report_row(t, _("<b>Dominant side</b>"), side_label(p->dominant_side),
                _("<b>Affected side</b>"), side_label(p->affected_side), NULL);
  ad_report_row(t, _("<b>Diagnosis</b>"), diagnosis, _("<b>Session</b>"), date, NULL);
  ad_report_row(t, _("<b>Goal</b>"), goal, _("<b>Vehicle</b>"), vehicle, NULL);
  ad_report_row(t, _("<b>Workshop</b>"), workshop, _("<b>Technician</b>"), technician, NULL);
  ad_flow_table(f, t);
}

static const char *verdict_text(AdReportVerdict v)
{
  switch (v) {
  case AD_REPORT_VERDICT_GOOD:
    return _("good");
  case AD_REPORT_VERDICT_ACCEPTABLE:
    return _("acceptable");
  case AD_REPORT_VERDICT_RECALIBRATE:
    return _("recalibrate");
  default:
    return _("not measured");
  }
}

static gchar *percent(gint64 part, gint64 whole)
{
  if (whole <= 0)
    return g_strdup("—");
  g_autofree gchar *n = ad_report_number(100.0 * (double)part / (double)whole, 1);
  /* Translators: a percentage */
  return g_strdup_printf(_("%s %%"), n);
}

static gchar *trial_name(const AdTrial *t)
{
  g_autofree gchar *label = t->label && *t->label ? g_markup_escape_text(t->label, -1) : NULL;
  return label ? g_strdup_printf(_("Trial %lld: %s"), (long long)t->id, label)
               /* Translators: a trial without a label */
               : g_strdup_printf(_("Trial %lld"), (long long)t->id);
}

static void cameras_table(AdFlow *f, const AdReportModel *m, GPtrArray *warnings)
{
  static const double w[] = {1.1, 1.2, 1.1, 1.3, 1.1, 1.2};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT,  AD_FLOW_ALIGN_LEFT,  AD_FLOW_ALIGN_RIGHT,
                                  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT};
  AdFlowTable *t = ad_flow_table_new(6, w, a);
  const char *head[] = {_("Camera"), _("Image"), _("Control points"),
                        _("Reprojection RMS"), _("3D error"), _("Verdict")};
  ad_flow_table_header(t, head);
  for (guint i = 0; i < m->cameras->len; i++) {
    const AdReportCamera *c = m->cameras->pdata[i];
    /* Translators: camera number */
    g_autofree gchar *name = g_strdup_printf(_("Camera %d"), c->camera->camera_index + 1);
    g_autofree gchar *size = c->camera->width_px > 0
                                 ? g_strdup_printf("%d × %d px", c->camera->width_px,
                                                   c->camera->height_px)
                                 : g_strdup("—");
    const AdCalibration *k = c->calibration;
    guint used = 0;
    for (guint j = 0; k && k->points && j < k->points->len; j++)
      used += !g_array_index(k->points, AdCalibrationPoint, j).excluded;
    g_autofree gchar *points = k ? g_strdup_printf("%u", used) : g_strdup("—");
    g_autofree gchar *rms_n = ad_report_number(k ? k->rms_residual_px : (double)NAN, 2);
    g_autofree gchar *err_n = ad_report_number(k ? k->error_3d_mm : (double)NAN, 1);
    /* Translators: pixels */
    g_autofree gchar *rms = k && isfinite(k->rms_residual_px) ? g_strdup_printf(_("%s px"), rms_n)
                                                                : g_strdup("—");
    /* Translators: millimetres */
    g_autofree gchar *err = k && isfinite(k->error_3d_mm) ? g_strdup_printf(_("%s mm"), err_n)
                                                            : g_strdup("—");
    AdReportVerdict v = ad_report_calibration_verdict(k ? k->error_3d_mm : (double)NAN);
    g_autofree gchar *verdict =
        v == AD_REPORT_VERDICT_RECALIBRATE || v == AD_REPORT_VERDICT_UNKNOWN
            ? g_strdup_printf("<b>%s</b>", k ? verdict_text(v) : _("not calibrated"))
            : g_strdup(verdict_text(v));
    ad_report_row(t, name, size, points, rms, err, verdict, NULL);
    if (!k)
      g_ptr_array_add(warnings, g_strdup_printf(_("%s is not calibrated: positions measured "
                                                  "with it cannot be trusted."),
                                                name));
    else if (v == AD_REPORT_VERDICT_UNKNOWN)
      g_ptr_array_add(warnings,
                      /* Translators: camera name */
                      g_strdup_printf(_("%s: the 3D error of the control points was not "
                                        "recorded, so the accuracy of the positions cannot be "
                                        "stated. Calibrate the camera again to measure it."),
                                      name));
    else if (v == AD_REPORT_VERDICT_RECALIBRATE)
      g_ptr_array_add(warnings,
                      /* Translators: camera name, 3D error in mm */
                      g_strdup_printf(_("%s: the 3D error of the control points is %s mm, above "
                                        "the 5 mm bar. Every position, angle and moment of this "
                                        "session is less accurate than stated: calibrate the "
                                        "camera again and repeat the analysis."),
                                      name, err_n));
  }
  ad_flow_table(f, t);
}

static void trial_quality_row(AdFlowTable *t, const AdReportTrial *r, GPtrArray *warnings)
{
  const AdReportPointCounts *c = &r->points;
  g_autofree gchar *name = trial_name(r->trial);
  g_autofree gchar *manual = percent(c->manual, c->expected);
  g_autofree gchar *tracked = percent(c->tracked + c->predicted, c->expected);
  g_autofree gchar *gaps = percent(c->occluded + c->missing, c->expected);
  g_autofree gchar *frames = r->analysis
                                 ? g_strdup_printf(_("%d of %d"), r->excluded, r->frames)
                                 : g_strdup("—");
  g_autofree gchar *singular = r->analysis
                                   ? g_strdup_printf(_("%d of %d"), r->near_singular, r->frames)
                                   : g_strdup("—");
  ad_report_row(t, name, manual, tracked, gaps, frames, singular, NULL);
  double gap_share = c->expected > 0 ? (double)(c->occluded + c->missing) / (double)c->expected : 0;
  if (gap_share > AD_REPORT_GAP_SHARE_MAX)
    g_ptr_array_add(warnings,
                    /* Translators: trial name, share of marker-frames in % */
                    g_strdup_printf(_("%s: %s of the marker positions were hidden or not "
                                      "digitised (the bar is 10 %%). The gaps were filled or "
                                      "left out by the analysis: read its results with care."),
                                    name, gaps));
  if (r->analysis && r->frames > 0 &&
      (double)(r->excluded + r->near_singular) > AD_REPORT_BAD_FRAME_SHARE_MAX * r->frames)
    g_ptr_array_add(warnings,
                    g_strdup_printf(_("%s: %d of %d frames could not be analysed and %d are "
                                      "near-singular (the bar is 5 %% together). The plots leave "
                                      "them out; the peaks may miss the true maximum."),
                                    name, r->excluded, r->frames, r->near_singular));
}

static void quality_section(AdFlow *f, const AdReportModel *m)
{
  ad_flow_text(f, AD_FLOW_H1, _("2  Measurement quality"));
  ad_flow_text(f, AD_FLOW_BODY,
               _("The cameras were calibrated with a cube of known points. The 3D error says "
                 "how far, on average, a point measured by the cameras lies from where it "
                 "really is: up to 2 mm is good, up to 5 mm acceptable; above 5 mm the cameras "
                 "must be calibrated again."));
  g_autoptr(GPtrArray) warnings = g_ptr_array_new_with_free_func(g_free);
  if (m->cameras->len > 0)
    cameras_table(f, m, warnings);
  else
    g_ptr_array_add(warnings, g_strdup(_("The session has no calibrated camera.")));
  ad_flow_text(f, AD_FLOW_BODY,
               _("Each marker was clicked by the technician or found by automatic tracking in "
                 "every frame of both videos; hidden markers leave gaps, which the analysis "
                 "fills when they are short. Frames that could not be analysed, and frames "
                 "where the arm's equations are near-singular (wrist bent close to 90°), are "
                 "left out of the plots and the peaks."));
  static const double w[] = {2.2, 1.0, 1.0, 1.0, 1.1, 1.1};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT,  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT,
                                  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT};
  AdFlowTable *t = ad_flow_table_new(6, w, a);
  const char *head[] = {_("Trial"), _("Clicked"), _("Tracked"), _("Hidden or missing"),
                        _("Frames not analysed"), _("Near-singular frames")};
  ad_flow_table_header(t, head);
  for (guint i = 0; i < m->statics->len; i++)
    trial_quality_row(t, m->statics->pdata[i], warnings);
  for (guint i = 0; i < m->trials->len; i++)
    trial_quality_row(t, m->trials->pdata[i], warnings);
  ad_flow_table(f, t);
  for (guint i = 0; i < m->trials->len; i++) {
    const AdReportTrial *r = m->trials->pdata[i];
    g_autofree gchar *name = trial_name(r->trial);
    g_autofree gchar *smoothing = g_markup_escape_text(r->smoothing, -1);
    /* Translators: trial name, the smoothing in words */
    g_autofree gchar *line = g_strdup_printf(_("%s — smoothing: %s."), name, smoothing);
    ad_flow_text(f, AD_FLOW_SMALL, line);
  }
  if (warnings->len == 0) {
    ad_flow_text(f, AD_FLOW_NOTE,
                 _("<b>Quality within the bars.</b> Calibration, digitising and analysis are "
                   "all within the quality bars: the results below can be used as measured."));
    return;
  }
  GString *s = g_string_new(NULL);
  g_string_append_printf(s, "<b>%s</b>", _("Warning: the quality is below the bars. Do not "
                                           "rely on the results concerned without checking."));
  for (guint i = 0; i < warnings->len; i++)
    g_string_append_printf(s, "\n• %s", (const char *)warnings->pdata[i]);
  ad_flow_text(f, AD_FLOW_WARNING, s->str);
  g_string_free(s, TRUE);
}

/* The value of peak `name` of an analysis, NAN when absent. */
static double peak_of(const AdAnalysisRecord *a, const char *name, const char **unit)
{
  for (guint i = 0; i < a->peaks->len; i++) {
    const AdPeak *p = &g_array_index(a->peaks, AdPeak, i);
    if (g_strcmp0(p->name, name) == 0) {
      if (unit)
        *unit = p->unit;
      return p->value;
    }
  }
  return NAN;
}

static void comparison_section(AdFlow *f, const AdReportModel *m)
{
  ad_flow_text(f, AD_FLOW_H1, _("5  Comparison with earlier sessions"));
  gboolean any = FALSE;
  for (guint i = 0; i < m->trials->len; i++) {
    const AdReportTrial *r = m->trials->pdata[i];
    g_autoptr(GPtrArray) before = g_ptr_array_new();
    for (guint k = 0; k < m->earlier->len; k++) {
      const AdReportEarlier *e = m->earlier->pdata[k];
      if (r->trial->label && g_utf8_collate(e->trial_label, r->trial->label) == 0)
        g_ptr_array_add(before, (gpointer)e);
    }
    if (before->len == 0)
      continue;
    any = TRUE;
    guint nb = MIN(before->len, 4u); /* the latest four earlier sessions */
    guint skip = before->len - nb;
    int nc = (int)nb + 3;
    double w[8];
    AdFlowAlign a[8];
    const char *head[8];
    g_autoptr(GPtrArray) owned = g_ptr_array_new_with_free_func(g_free);
    w[0] = 2.6, a[0] = AD_FLOW_ALIGN_LEFT, head[0] = _("Peak");
    for (guint k = 0; k < nb; k++) {
      const AdReportEarlier *e = before->pdata[skip + k];
      w[k + 1] = 1.0, a[k + 1] = AD_FLOW_ALIGN_RIGHT;
      gchar *d = ad_report_date(e->session_date);
      g_ptr_array_add(owned, d);
      head[k + 1] = d;
    }
    w[nb + 1] = 1.0, a[nb + 1] = AD_FLOW_ALIGN_RIGHT, head[nb + 1] = _("This session");
    w[nb + 2] = 0.9, a[nb + 2] = AD_FLOW_ALIGN_RIGHT, head[nb + 2] = _("Change");
    g_autofree gchar *title = trial_name(r->trial);
    ad_flow_text(f, AD_FLOW_H2, title);
    AdFlowTable *t = ad_flow_table_new(nc, w, a);
    ad_flow_table_header(t, head);
    for (guint p = 0; p < r->analysis->peaks->len; p++) {
      const AdPeak *pk = &g_array_index(r->analysis->peaks, AdPeak, p);
      const char *label = ad_report_quantity_label(pk->name);
      g_autofree gchar *name = label ? g_markup_escape_text(label, -1)
                                     : g_markup_escape_text(pk->name, -1);
      const char *cells[8];
      g_autoptr(GPtrArray) vals = g_ptr_array_new_with_free_func(g_free);
      int dec = g_strcmp0(pk->unit, "m/s") == 0 ? 2 : 1;
      cells[0] = name;
      double first = NAN;
      for (guint k = 0; k < nb; k++) {
        const AdReportEarlier *e = before->pdata[skip + k];
        double v = peak_of(e->analysis, pk->name, NULL);
        if (!isfinite(first))
          first = v;
        gchar *cell = ad_report_number(v, dec);
        g_ptr_array_add(vals, cell);
        cells[k + 1] = cell;
      }
      g_autofree gchar *now_n = ad_report_number(pk->value, dec);
      g_autofree gchar *now = g_strdup_printf("<b>%s %s</b>", now_n, ad_report_unit(pk->unit));
      cells[nb + 1] = now;
      g_autofree gchar *change = NULL;
      if (isfinite(first) && fabs(first) > 1e-9) {
        double pct = 100.0 * (fabs(pk->value) - fabs(first)) / fabs(first);
        g_autofree gchar *n = ad_report_number(pct, 0);
        change = g_strdup_printf(pct > 0 ? "+%s %%" : "%s %%", n);
      } else {
        change = g_strdup("—");
      }
      cells[nb + 2] = change;
      ad_flow_table_row(t, cells);
    }
    ad_flow_table(f, t);
  }
  if (any)
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("Change: the size of this session's peak against the first session listed, "
                   "in per cent; trials are compared when they carry the same name."));
  else
    ad_flow_text(f, AD_FLOW_BODY,
                 _("There is no earlier session of this patient with a trial of the same kind "
                   "to compare with."));
}

static void draw_signature(cairo_t *cr, double x, double y, double w, double h, gpointer data)
{
  const char *const *labels = data;
  double col = (w - 30) / 2;
  for (int i = 0; i < 2; i++) {
    double cx = x + i * (col + 30);
    ad_flow_set_ink(cr);
    cairo_set_line_width(cr, 0.7);
    cairo_move_to(cr, cx, y + h - 14);
    cairo_line_to(cr, cx + col, y + h - 14);
    cairo_stroke(cr);
    PangoLayout *l = pango_cairo_create_layout(cr);
    pango_cairo_context_set_resolution(pango_layout_get_context(l), 72.0);
    pango_layout_context_changed(l);
    PangoFontDescription *fd = pango_font_description_from_string("DejaVu Sans 7.6");
    pango_layout_set_font_description(l, fd);
    pango_font_description_free(fd);
    pango_layout_set_text(l, labels[i], -1);
    ad_flow_set_muted(cr);
    cairo_move_to(cr, cx, y + h - 11);
    pango_cairo_show_layout(cr, l);
    g_object_unref(l);
  }
}

static void recommendations_section(AdFlow *f, const AdReportModel *m)
{
  ad_flow_text(f, AD_FLOW_H1, _("6  Recommendations"));
  const char *rec = m->session->recommendations;
  g_autofree gchar *trimmed = g_strstrip(g_strdup(rec ? rec : ""));
  if (!*trimmed) {
    ad_flow_text(f, AD_FLOW_BODY, _("<i>No recommendations were written for this session.</i>"));
  } else {
    g_auto(GStrv) paras = g_strsplit(rec, "\n", -1);
    for (char **p = paras; *p; p++) {
      g_autofree gchar *e = g_markup_escape_text(*p, -1);
      ad_flow_text(f, AD_FLOW_BODY, **p ? e : " ");
    }
  }
  ad_flow_space(f, 8);
  g_autofree gchar *tech = m->session->technician && *m->session->technician
                               ? g_strdup_printf(_("Technician: %s — signature"),
                                                 m->session->technician)
                               : g_strdup(_("Technician's signature"));
  gchar **labels = g_new0(gchar *, 3);
  labels[0] = g_steal_pointer(&tech);
  labels[1] = g_strdup(_("Date"));
  ad_flow_figure(f, 52, draw_signature, labels, (GDestroyNotify)g_strfreev);
}

void ad_report_sections_build(AdFlow *f, const AdReportModel *m, const char *printed_iso)
{
  (void)printed_iso;
  ad_flow_text(f, AD_FLOW_TITLE, _("Arm function report"));
  ad_flow_text(f, AD_FLOW_BODY,
               _("What the patient's arm could do in the movements recorded at this session: "
                 "the joint angles it reached, the moments its joints produced, how fast the "
                 "hand moved and how far it reached, and whether the car's controls are within "
                 "its reach and strength. Measured from two video cameras by inverse dynamics "
                 "of the arm (shoulder, elbow, wrist)."));
  patient_section(f, m);
  quality_section(f, m);
  ad_flow_text(f, AD_FLOW_H1, _("3  Results"));
  for (guint i = 0; i < m->trials->len; i++)
    ad_report_results_trial(f, m, m->trials->pdata[i], i + 1);
  ad_report_results_controls(f, m);
  comparison_section(f, m);
  recommendations_section(f, m);
}
