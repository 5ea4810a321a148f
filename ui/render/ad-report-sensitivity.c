/* ad-report-sensitivity.c — the uncertainty's sensitivity table (see the
 * header): parsed from the analysis' parameters, printed as a table of
 * percentages with the dominant source named.
 *
 * Pipeline position: ui/render, the report's per-trial results (after
 * the peak table) and the Results screen's table.
 */
#include "config.h"

#include "ad-report-sensitivity.h"

#include "ad-report-format.h"
#include "ad-report-sections.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

const char *ad_sensitivity_source_label(int s)
{
  static const char *const labels[AD_SENSITIVITY_N_SOURCES] = {
      N_("Markers"), N_("Calibration"), N_("Static trial"), N_("Anthropometry")};
  return s >= 0 && s < AD_SENSITIVITY_N_SOURCES ? _(labels[s]) : "";
}

const char *const *ad_sensitivity_series(size_t *n)
{
  static const char *const names[] = {
      "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
      "elbow_flexion_moment",    "elbow_pronation_moment",    "wrist_flexion_moment",
      "wrist_radial_dev_moment", "shoulder_flexion",          "shoulder_abduction",
      "shoulder_rotation",       "elbow_flexion",             "pronation",
      "wrist_flexion",           "wrist_deviation",           "hand_speed"};
  *n = G_N_ELEMENTS(names);
  return names;
}

gboolean ad_sensitivity_get(const AdAnalysisRecord *a, const char *name,
                            double share[AD_SENSITIVITY_N_SOURCES])
{
  for (int s = 0; s < AD_SENSITIVITY_N_SOURCES; s++)
    share[s] = NAN;
  if (!a || !a->parameters)
    return FALSE;
  g_autofree gchar *key = g_strdup_printf("uncertainty-share-%s", name);
  g_autofree gchar *value = ad_report_parameter(a->parameters, key);
  if (!value)
    return FALSE;
  const char *line = value;
  gboolean any = FALSE;
  for (int s = 0; s < AD_SENSITIVITY_N_SOURCES; s++) {
    char *end = NULL;
    double v = g_ascii_strtod(line, &end);
    if (end == line)
      return FALSE;
    share[s] = isfinite(v) ? v : (double)NAN;
    any |= isfinite(v);
    line = end;
  }
  return any;
}

int ad_sensitivity_dominant(const double share[AD_SENSITIVITY_N_SOURCES])
{
  int best = -1;
  for (int s = 0; s < AD_SENSITIVITY_N_SOURCES; s++)
    if (isfinite(share[s]) && (best < 0 || share[s] > share[best]))
      best = s;
  return best;
}

void ad_report_sensitivity_table(AdFlow *f, const AdAnalysisRecord *a)
{
  size_t n = 0;
  const char *const *names = ad_sensitivity_series(&n);
  static const double w[] = {2.9, 1.05, 1.25, 0.95, 1.45, 1.25};
  static const AdFlowAlign al[] = {AD_FLOW_ALIGN_LEFT,  AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT,
                                   AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_RIGHT, AD_FLOW_ALIGN_LEFT};
  AdFlowTable *tb = ad_flow_table_new(6, w, al);
  const char *head[6] = {C_("report", "Result"), ad_sensitivity_source_label(0),
                         ad_sensitivity_source_label(1), ad_sensitivity_source_label(2),
                         ad_sensitivity_source_label(3), C_("report", "Dominant")};
  ad_flow_table_header(tb, head);
  int rows = 0;
  for (size_t k = 0; k < n; k++) {
    double sh[AD_SENSITIVITY_N_SOURCES];
    if (!ad_sensitivity_get(a, names[k], sh))
      continue;
    gchar *cell[AD_SENSITIVITY_N_SOURCES];
    for (int s = 0; s < AD_SENSITIVITY_N_SOURCES; s++) {
      g_autofree gchar *num = ad_report_number(100.0 * sh[s], 0);
      /* Translators: a share of a result's variance, in per cent */
      cell[s] = isfinite(sh[s]) ? g_strdup_printf(_("%s %%"), num) : g_strdup("—");
    }
    const char *label = ad_report_quantity_label(names[k]);
    ad_report_row(tb, label ? label : names[k], cell[0], cell[1], cell[2], cell[3],
                  ad_sensitivity_source_label(ad_sensitivity_dominant(sh)), NULL);
    for (int s = 0; s < AD_SENSITIVITY_N_SOURCES; s++)
      g_free(cell[s]);
    rows++;
  }
  if (rows == 0) {
    ad_flow_table_free(tb);
    return;
  }
  ad_flow_text(f, AD_FLOW_H2, C_("report", "What the uncertainty comes from"));
  ad_flow_table(f, tb);
  ad_flow_text(f, AD_FLOW_SMALL,
               _("Each input's share of the variance of a result over the trial, from a Monte "
                 "Carlo of that input alone; the dominant input is the one to improve first "
                 "(markers: digitisation or marker noise; calibration: the cameras' DLT fit; "
                 "static trial: the joint centres and axes; anthropometry: the spread of "
                 "published body-segment tables). A dash: that input was not propagated."));
}
