/* ad-report-format.c — the report's own formatting (ad-report-format.h). */
#include "config.h"

#include "ad-report-format.h"

#include <glib/gi18n.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

gchar *ad_report_number(double value, int decimals)
{
  if (!isfinite(value))
    return g_strdup("—");
  char buf[64];
  /* Rounded first, so that −0.04 at one decimal prints as 0.0, not −0.0. */
  double scale = pow(10.0, decimals);
  double r = round(value * scale) / scale;
  if (r == 0.0)
    r = 0.0;
  g_ascii_formatd(buf, sizeof buf, decimals == 0 ? "%.0f" : decimals == 1 ? "%.1f"
                                  : decimals == 2 ? "%.2f" : "%.3f", fabs(r));
  /* Translators: the decimal separator of numbers in the printed report */
  const char *sep = C_("decimal separator", ".");
  GString *s = g_string_new(r < 0 ? "−" : "");
  for (const char *p = buf; *p; p++) {
    if (*p == '.')
      g_string_append(s, sep);
    else
      g_string_append_c(s, *p);
  }
  return g_string_free(s, FALSE);
}

static gboolean parse_date(const char *iso, int *y, int *m, int *d)
{
  if (!iso || strlen(iso) < 10)
    return FALSE;
  char tail;
  if (sscanf(iso, "%4d-%2d-%2d%c", y, m, d, &tail) < 3)
    return FALSE;
  return *m >= 1 && *m <= 12 && *d >= 1 && *d <= 31;
}

gchar *ad_report_date(const char *iso_date)
{
  static const char *const months[] = {
      N_("January"), N_("February"), N_("March"),     N_("April"),   N_("May"),      N_("June"),
      N_("July"),    N_("August"),   N_("September"), N_("October"), N_("November"), N_("December")};
  if (!iso_date || !*iso_date)
    return g_strdup("—");
  int y, m, d;
  if (!parse_date(iso_date, &y, &m, &d))
    return g_strdup(iso_date);
  /* Translators: a date in the report: day, month name, year ("10 March
   * 2025") */
  return g_strdup_printf(_("%d %s %d"), d, _(months[m - 1]), y);
}

int ad_report_age_years(const char *birth_iso, const char *on_iso)
{
  int by, bm, bd, y, m, d;
  if (!parse_date(birth_iso, &by, &bm, &bd) || !parse_date(on_iso, &y, &m, &d))
    return -1;
  int age = y - by - ((m < bm || (m == bm && d < bd)) ? 1 : 0);
  return age >= 0 ? age : -1;
}

gchar *ad_report_escape(const char *text)
{
  if (!text || !*text)
    return g_strdup("—");
  return g_markup_escape_text(text, -1);
}

const char *ad_report_unit(const char *unit)
{
  if (g_strcmp0(unit, "N.m") == 0)
    return "N·m";
  return unit ? unit : "";
}

typedef struct {
  const char *name;
  const char *label;
} Label;

static const Label labels[] = {
    {"T10x1", N_("Shoulder rotation torque (T10x1)")},
    {"T10y1", N_("Shoulder flexion–extension torque (T10y1)")},
    {"T10z1", N_("Shoulder abduction–adduction torque (T10z1)")},
    {"T12y1", N_("Elbow flexion–extension torque (T12y1)")},
    {"T21x2", N_("Forearm pronation–supination torque (T21x2)")},
    {"T32y2", N_("Wrist flexion–extension torque (T32y2)")},
    {"T32z2", N_("Wrist radial–ulnar deviation torque (T32z2)")},
    {"hand_speed", N_("Hand speed")},
    {"hand speed", N_("Hand speed")},
    {"shoulder_flexion", N_("Shoulder flexion")},
    {"shoulder_abduction", N_("Shoulder abduction")},
    {"shoulder_rotation", N_("Shoulder internal rotation")},
    {"elbow_flexion", N_("Elbow flexion")},
    {"pronation", N_("Forearm pronation")},
    {"wrist_flexion", N_("Wrist flexion")},
    {"wrist_deviation", N_("Wrist radial deviation")},
    {"shoulder_flexion_moment", N_("Shoulder flexion moment")},
    {"shoulder_abduction_moment", N_("Shoulder abduction moment")},
    {"shoulder_int_rotation_moment", N_("Shoulder internal rotation moment")},
    {"elbow_flexion_moment", N_("Elbow flexion moment")},
    {"elbow_pronation_moment", N_("Forearm pronation moment")},
    {"wrist_flexion_moment", N_("Wrist flexion moment")},
    {"wrist_radial_dev_moment", N_("Wrist radial deviation moment")},
};

const char *ad_report_quantity_label(const char *name)
{
  if (!name)
    return NULL;
  if (g_str_has_prefix(name, "peak "))
    name += 5;
  for (size_t i = 0; i < G_N_ELEMENTS(labels); i++)
    if (strcmp(labels[i].name, name) == 0)
      return _(labels[i].label);
  return NULL;
}
