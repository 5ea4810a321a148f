/* ad-report-controls.c — §4 of the report: the car controls of the
 * library checked against this arm (ad-report-norms.h does the metrics):
 * a table with the margin to the workspace, the limiting joint, its
 * demand against what the patient produced and a verdict, then one
 * sentence for people per control.
 */
#include "config.h"

#include "ad-report-sections.h"

#include "ad-report-format.h"
#include "ad-report-control-band.h"
#include "ad-report-norms.h"

#include <glib/gi18n.h>
#include <math.h>

/* The demand / capacity cell: "34 % (30–40)", the band when there is one. */
static gchar *ratio_cell(const AdReportControl *c)
{
  if (!isfinite(c->ratio))
    return g_strdup("—");
  g_autofree gchar *v = c->ratio > 9.99 ? g_strdup("> 999") : ad_report_number(100.0 * c->ratio, 0);
  g_autofree gchar *band = ad_report_control_band_text(c);
  return band ? g_strdup_printf("%s %% %s", v, band) : g_strdup_printf("%s %%", v);
}

/* The verdict word of a control and a sentence for people. */
static const char *control_verdict(const AdReportControl *c)
{
  if (c->other_arm)
    return c->left ? C_("control", "left arm: not measured")
                   : C_("control", "right arm: not measured");
  if (!c->reachable && c->in_arm_range && isfinite(c->margin_mm))
    return C_("report", "not reached");
  if (!c->reachable)
    return C_("report", "out of reach");
  if (c->failed || c->limiting < 0)
    return C_("report", "within reach");
  if (ad_report_control_borderline(c))
    return C_("report", "borderline");
  return c->ratio <= 1.0 ? C_("report", "can be used") : C_("report", "too heavy");
}

static gchar *control_sentence(const AdReportControl *c)
{
  g_autofree gchar *label = g_markup_escape_text(c->label, -1);
  g_autofree gchar *margin = ad_report_number(fabs(c->margin_mm), 0);
  if (!c->reachable && c->in_arm_range && isfinite(c->margin_mm))
    /* Translators: control, distance in mm */
    return g_strdup_printf(_("<b>%s</b> was not reached in the recorded movements (%s mm "
                             "beyond the furthest the hand went), although it lies within the "
                             "range of the arm's joints: record a reach towards it before "
                             "deciding."),
                           label, margin);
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
  if (ad_report_control_borderline(c)) {
    g_autofree gchar *band = ratio_cell(c);
    /* Translators: control, moment N·m, joint moment name, ratio with its band
     * ("34 % (30–40)"), capacity N·m */
    return g_strdup_printf(_("<b>%s</b> is within reach, but it is borderline: it needs %s N·m "
                             "of %s, %s of the %s N·m the patient produced, and the band of "
                             "that ratio (95 %%) holds 100 %%. Test it in the car before "
                             "deciding."),
                           label, demand, joint, band, cap);
  }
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
  ad_flow_text(f, AD_FLOW_H1, C_("report", "4  Car controls"));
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
  static const double w[] = {2.3, 0.75, 1.4, 0.8, 0.85, 1.2};
  static const AdFlowAlign a[] = {AD_FLOW_ALIGN_LEFT,  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT,
                                  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT};
  AdFlowTable *tb = ad_flow_table_new(6, w, a);
  const char *head[] = {C_("report", "Control"),          C_("report", "Margin (mm)"), C_("report", "Limiting joint"),
                        C_("report", "Demand (N·m)"),     C_("report", "Demand / capacity"), C_("report", "Verdict")};
  ad_flow_table_header(tb, head);
  guint never_produced = 0;
  for (guint i = 0; i < controls->len; i++) {
    const AdReportControl *c = controls->pdata[i];
    g_autofree gchar *label = g_markup_escape_text(c->label, -1);
    g_autofree gchar *margin = ad_report_number(c->margin_mm, 0);
    g_autofree gchar *demand = ad_report_number(c->demand_Nm, 1);
    /* Never produced: "—", said once under the table (an "∞" beside every
     * "not reached" alarmed more than it told). */
    if (!isfinite(c->ratio) && c->limiting >= 0 && !c->failed)
      never_produced++;
    g_autofree gchar *ratio = ratio_cell(c);
    g_autofree gchar *verdict = g_strdup_printf("<b>%s</b>", control_verdict(c));
    if (c->other_arm) {
      ad_report_row(tb, label, "—", "—", "—", "—", verdict, NULL);
      continue;
    }
    ad_report_row(tb, label, margin, c->limiting >= 0 ? ad_report_moment_label(c->limiting) : "—",
                  demand, ratio, verdict, NULL);
  }
  ad_flow_table(f, tb);
  gboolean banded = FALSE;
  for (guint i = 0; i < controls->len; i++)
    banded = banded || isfinite(((const AdReportControl *)controls->pdata[i])->ratio_lo);
  if (banded)
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("Demand / capacity in brackets: its uncertainty band (95 %), from the "
                   "capacity's band in the trials and the spread of the arm's segment masses; "
                   "“borderline” where the band holds 100 %."));
  if (never_produced > 0)
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("Demand / capacity “—”: the patient did not produce a moment in that "
                   "direction in the trials, so there is no capacity to compare the demand "
                   "with."));
  /* The controls not reached are said once, by their number (the table
   * names each with its margin: listing them all again, in bold, made a
   * paragraph of 11 names on page 5 — look6's tour); the others get one
   * sentence each. */
  guint n_unreached = 0;
  for (guint i = 0; i < controls->len; i++) {
    const AdReportControl *c = controls->pdata[i];
    n_unreached += !c->reachable && c->in_arm_range && isfinite(c->margin_mm);
  }
  /* The other hand's controls (the library's "arm"): in the table, then
   * said once, by their number — this arm's reach and strength say
   * nothing of them — and left out of the count of those not reached. */
  guint n_other = 0;
  for (guint i = 0; i < controls->len; i++)
    n_other += ((const AdReportControl *)controls->pdata[i])->other_arm;
  if (n_unreached > 1) {
    g_autofree gchar *line = g_strdup_printf(
        /* Translators: "11 of 15 controls …" (always two or more; of the
         * controls measured); the table's verdict is "not reached" */
        _("%u of %u controls not reached in the recorded movements, although within the range "
          "of the arm's joints (“not reached” in the table). Record a reach towards them "
          "before deciding."),
        n_unreached, controls->len - n_other);
    g_autofree gchar *bullet = g_strdup_printf("• %s", line);
    ad_flow_text(f, AD_FLOW_BODY, bullet);
  }
  g_autofree gchar *other = ad_report_controls_other_arm(controls);
  if (other) {
    g_autofree gchar *bullet = g_strdup_printf("• %s", other);
    ad_flow_text(f, AD_FLOW_BODY, bullet);
  }
  for (guint i = 0; i < controls->len; i++) {
    const AdReportControl *c = controls->pdata[i];
    if (c->other_arm)
      continue;
    if (n_unreached > 1 && !c->reachable && c->in_arm_range && isfinite(c->margin_mm))
      continue;
    g_autofree gchar *line = control_sentence(c);
    g_autofree gchar *bullet = g_strdup_printf("• %s", line);
    ad_flow_text(f, AD_FLOW_BODY, bullet);
  }
  ad_flow_text(f, AD_FLOW_SMALL,
               _("Positions of the controls are those of the library for a typical car and seat "
                 "setting; the capacity is what the patient produced in the trials, a lower bound "
                 "of their strength."));
}
