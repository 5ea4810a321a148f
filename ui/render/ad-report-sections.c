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
  return sex == AD_SEX_MALE ? C_("report", "male") : C_("report", "female");
}

static const char *side_label(AdPatientSide side)
{
  switch (side) {
  case AD_PATIENT_SIDE_LEFT:
    return C_("report", "left");
  case AD_PATIENT_SIDE_RIGHT:
    return C_("report", "right");
  case AD_PATIENT_SIDE_BOTH:
    return C_("report", "both");
  case AD_PATIENT_SIDE_NONE:
    return C_("report", "none");
  default:
    return C_("report", "not recorded");
  }
}

static void patient_section(AdFlow *f, const AdReportModel *m)
{
  const AdPatient *p = m->patient;
  const AdSession *s = m->session;
  ad_flow_text(f, AD_FLOW_H1, C_("report", "1  Patient and session"));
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
    return C_("report", "good");
  case AD_REPORT_VERDICT_ACCEPTABLE:
    return C_("report", "acceptable");
  case AD_REPORT_VERDICT_RECALIBRATE:
    return C_("report", "recalibrate");
  default:
    return C_("report", "not measured");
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

gchar *ad_report_trial_name(const AdReportTrial *r)
{
  /* The window's name of the trial (db's one function), as markup. */
  g_autofree gchar *title = ad_trial_title_at(r->trial, r->number, r->only_of_kind);
  return g_markup_escape_text(title, -1);
}

/* The 3D error is the pair's (the cameras are calibrated together, and
 * each camera's calibration stores the same value): said once, under the
 * cameras' table, as the Calibration step says it. When the newest
 * calibrations differ (calibrated apart), the larger is judged and both
 * are named. */
static void pair_error(AdFlow *f, const AdReportModel *m, GPtrArray *warnings)
{
  double worst = NAN, least = NAN;
  gboolean any = FALSE, unknown = FALSE;
  for (guint i = 0; i < m->cameras->len; i++) {
    const AdCalibration *k = ((const AdReportCamera *)m->cameras->pdata[i])->calibration;
    if (!k)
      continue;
    any = TRUE;
    if (!isfinite(k->error_3d_mm)) {
      unknown = TRUE;
      continue;
    }
    worst = isfinite(worst) ? fmax(worst, k->error_3d_mm) : k->error_3d_mm;
    least = isfinite(least) ? fmin(least, k->error_3d_mm) : k->error_3d_mm;
  }
  if (!any)
    return;
  AdReportVerdict v = ad_report_calibration_verdict(unknown ? (double)NAN : worst);
  /* Two decimals, as the Calibration step shows it: one would print 5.04 mm,
   * past the 5 mm bar, as "5.0 mm — recalibrate". */
  g_autofree gchar *worst_n = ad_report_number(worst, 2);
  g_autofree gchar *least_n = ad_report_number(least, 2);
  g_autofree gchar *verdict = v == AD_REPORT_VERDICT_GOOD || v == AD_REPORT_VERDICT_ACCEPTABLE
                                  ? g_strdup(verdict_text(v))
                                  : g_strdup_printf("<b>%s</b>", verdict_text(v));
  g_autofree gchar *line = NULL;
  if (v == AD_REPORT_VERDICT_UNKNOWN)
    line = g_strdup_printf(_("3D error of the control points, for the pair of cameras: not "
                             "recorded — %s."),
                           verdict);
  else if (g_strcmp0(worst_n, least_n) == 0)
    /* Translators: 3D error in mm, verdict */
    line = g_strdup_printf(_("3D error of the control points, for the pair of cameras: %s mm — "
                             "%s."),
                           worst_n, verdict);
  else
    /* Translators: larger 3D error in mm, verdict, smaller 3D error in mm */
    line = g_strdup_printf(_("3D error of the control points, for the pair of cameras: %s mm — "
                             "%s (the cameras' newest calibrations differ: %s mm and %s mm)."),
                           worst_n, verdict, least_n, worst_n);
  ad_flow_text(f, AD_FLOW_BODY, line);
  if (v == AD_REPORT_VERDICT_UNKNOWN)
    g_ptr_array_add(warnings,
                    g_strdup(_("The 3D error of the control points was not recorded, so the "
                               "accuracy of the positions cannot be stated. Calibrate the "
                               "cameras again to measure it.")));
  else if (v == AD_REPORT_VERDICT_RECALIBRATE)
    g_ptr_array_add(warnings,
                    /* Translators: 3D error in mm */
                    g_strdup_printf(_("The 3D error of the control points is %s mm, above the "
                                      "5 mm bar. Every position, angle and moment of this "
                                      "session is less accurate than stated: calibrate the "
                                      "cameras again and repeat the analysis."),
                                    worst_n));
}

static void cameras_table(AdFlow *f, const AdReportModel *m, GPtrArray *warnings)
{
  static const double w[] = {1.2, 1.4, 1.3, 1.5};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT, AD_FLOW_ALIGN_LEFT, AD_FLOW_ALIGN_RIGHT,
                                  AD_FLOW_ALIGN_RIGHT};
  AdFlowTable *t = ad_flow_table_new(4, w, a);
  const char *head[] = {C_("report", "Camera"), C_("report", "Image"),
                        C_("report", "Control points"), C_("report", "Reprojection RMS")};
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
    /* Translators: pixels */
    g_autofree gchar *rms = !k ? g_strdup_printf("<b>%s</b>", C_("report", "not calibrated"))
                            : isfinite(k->rms_residual_px) ? g_strdup_printf(_("%s px"), rms_n)
                                                           : g_strdup("—");
    ad_report_row(t, name, size, points, rms, NULL);
    if (!k)
      g_ptr_array_add(warnings, g_strdup_printf(_("%s is not calibrated: positions measured "
                                                  "with it cannot be trusted."),
                                                name));
  }
  ad_flow_table(f, t);
  pair_error(f, m, warnings);
}

static void trial_quality_row(AdFlowTable *t, const AdReportTrial *r, GPtrArray *warnings)
{
  const AdReportPointCounts *c = &r->points;
  g_autofree gchar *name = ad_report_trial_name(r);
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
  gchar *short_static = ad_report_static_warning(r, name);
  if (short_static)
    g_ptr_array_add(warnings, short_static);
  g_autoptr(GPtrArray) lab = ad_report_lab_warnings(r->analysis, name);
  for (guint i = 0; i < lab->len; i++)
    g_ptr_array_add(warnings, g_strdup(lab->pdata[i]));
  if (r->analysis && r->frames > 0 &&
      (double)(r->excluded + r->near_singular) > AD_REPORT_BAD_FRAME_SHARE_MAX * r->frames)
    g_ptr_array_add(warnings,
                    g_strdup_printf(_("%s: %d of %d frames could not be analysed and %d are "
                                      "near-singular (the bar is 5 %% together). The plots leave "
                                      "them out; the peaks may miss the true maximum."),
                                    name, r->excluded, r->frames, r->near_singular));
}

/* Issue 10: each stretch of frames the analysis left out, with its
 * times and its cause in words (at most 8 lines, then how many more). */
static void exclusion_lines(AdFlow *f, const AdReportTrial *r, const char *name)
{
  enum { SHOWN = 8 };
  guint n = r->exclusions ? r->exclusions->len : 0;
  if (n == 0)
    return;
  GString *s = g_string_new(NULL);
  /* Translators: trial name (already escaped), then a list of excluded stretches */
  g_string_append_printf(s, _("%s — frames not analysed:"), name);
  for (guint i = 0; i < n && i < SHOWN; i++) {
    const AdStoredExclusion *e = &g_array_index(r->exclusions, AdStoredExclusion, i);
    g_autofree gchar *why = ad_stored_exclusion_describe(e);
    g_autofree gchar *esc = g_markup_escape_text(why, -1);
    g_autofree gchar *t0 = ad_report_number(e->t_first_s, 2), *t1 = ad_report_number(e->t_last_s, 2);
    /* Translators: first and last time of an excluded stretch in seconds, its cause */
    g_autofree gchar *item = g_strdup_printf(_("%s–%s s: %s"), t0, t1, esc);
    g_string_append_printf(s, "\n• %s", item);
  }
  if (n > SHOWN) {
    /* Translators: excluded stretches not listed */
    g_autofree gchar *more = g_strdup_printf(
        ngettext("and %u more stretch", "and %u more stretches", n - SHOWN), n - SHOWN);
    g_string_append_printf(s, "\n• %s", more);
  }
  ad_flow_text(f, AD_FLOW_SMALL, s->str);
  g_string_free(s, TRUE);
}

static void quality_section(AdFlow *f, const AdReportModel *m)
{
  ad_flow_text(f, AD_FLOW_H1, C_("report", "2  Measurement quality"));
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
  const char *head[] = {C_("report", "Trial"), C_("report", "Clicked"), C_("report", "Tracked"), C_("report", "Hidden or missing"),
                        C_("report", "Frames not analysed"), C_("report", "Near-singular frames")};
  ad_flow_table_header(t, head);
  for (guint i = 0; i < m->statics->len; i++)
    trial_quality_row(t, m->statics->pdata[i], warnings);
  for (guint i = 0; i < m->trials->len; i++)
    trial_quality_row(t, m->trials->pdata[i], warnings);
  ad_flow_table(f, t);
  for (guint i = 0; i < m->trials->len; i++) {
    const AdReportTrial *r = m->trials->pdata[i];
    g_autofree gchar *name = ad_report_trial_name(r);
    g_autofree gchar *smoothing = g_markup_escape_text(r->smoothing, -1);
    /* Translators: trial name, the smoothing in words */
    g_autofree gchar *line = g_strdup_printf(_("%s — smoothing: %s."), name, smoothing);
    ad_flow_text(f, AD_FLOW_SMALL, line);
    if (r->shoulder) {
      /* The model behind the numbers, whatever the options asked. */
      g_autofree gchar *sh = g_markup_escape_text(r->shoulder, -1);
      /* Translators: trial name, the shoulder model in words */
      g_autofree gchar *sl = g_strdup_printf(_("%s — %s."), name, sh);
      ad_flow_text(f, AD_FLOW_SMALL, sl);
    }
    if (r->options && *r->options) {
      /* The exact options, to run the same analysis again (the footer
       * says them in words). */
      g_autofree gchar *opts = g_markup_escape_text(r->options, -1);
      /* Translators: the command-line options of `armdyn-cli analyse`, kept
       * as typed (not translated), e.g. "--sex female --side right" */
      g_autofree gchar *how = g_strdup_printf(_("Analysis options (armdyn-cli analyse): %s"),
                                              opts);
      ad_flow_text(f, AD_FLOW_SMALL, how);
    }
    exclusion_lines(f, r, name);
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

/* The text is one block (its lines as typed), kept with the signature
 * (ad_flow_keep_with_next: its last two lines go over with it); the
 * heading keeps a text of up to 6 lines whole with the signature, and the
 * start of a longer one. A fixed 110 pt asked before the last paragraph
 * moved the heading too: the Italian report's page 6 held only a two-line
 * recommendation and the signature, with a sixth of page 5 free (look15,
 * look16). */
void ad_report_recommendations(AdFlow *f, const char *rec, const char *technician)
{
  ad_flow_text(f, AD_FLOW_H1, C_("report", "6  Recommendations"));
  g_autofree gchar *trimmed = g_strstrip(g_strdup(rec ? rec : ""));
  if (!*trimmed) {
    ad_flow_text(f, AD_FLOW_BODY, _("<i>No recommendations were written for this session.</i>"));
  } else {
    g_autofree gchar *e = g_markup_escape_text(trimmed, -1);
    ad_flow_text(f, AD_FLOW_BODY, e);
    ad_flow_keep_with_next(f);
  }
  ad_flow_space(f, 8);
  g_autofree gchar *tech = technician && *technician
                               ? g_strdup_printf(_("Technician: %s — signature"), technician)
                               : g_strdup(C_("report", "Technician's signature"));
  gchar **labels = g_new0(gchar *, 3);
  labels[0] = g_steal_pointer(&tech);
  labels[1] = g_strdup(C_("report", "Date"));
  ad_flow_figure(f, 52, draw_signature, labels, (GDestroyNotify)g_strfreev);
}

void ad_report_sections_build(AdFlow *f, const AdReportModel *m, const char *printed_iso)
{
  (void)printed_iso;
  ad_flow_text(f, AD_FLOW_TITLE, C_("report", "Arm function report"));
  ad_flow_text(f, AD_FLOW_BODY,
               _("What the patient's arm could do in the movements recorded at this session: "
                 "the joint angles it reached, the moments its joints produced, how fast the "
                 "hand moved and how far it reached, and whether the car's controls are within "
                 "its reach and strength. Measured from two video cameras by inverse dynamics "
                 "of the arm (shoulder, elbow, wrist)."));
  patient_section(f, m);
  quality_section(f, m);
  ad_flow_text(f, AD_FLOW_H1, C_("report", "3  Results"));
  for (guint i = 0; i < m->trials->len; i++)
    ad_report_results_trial(f, m, m->trials->pdata[i], i + 1);
  ad_report_results_controls(f, m);
  ad_report_comparison(f, m);
  ad_report_recommendations(f, m->session->recommendations, m->session->technician);
}
