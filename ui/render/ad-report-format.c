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
      NC_("report", "January"), NC_("report", "February"), NC_("report", "March"),     NC_("report", "April"),   NC_("report", "May"),      NC_("report", "June"),
      NC_("report", "July"),    NC_("report", "August"),   NC_("report", "September"), NC_("report", "October"), NC_("report", "November"), NC_("report", "December")};
  if (!iso_date || !*iso_date)
    return g_strdup("—");
  int y, m, d;
  if (!parse_date(iso_date, &y, &m, &d))
    return g_strdup(iso_date);
  /* Translators: a date in the report: day, month name, year ("10 March
   * 2025") */
  return g_strdup_printf(_("%d %s %d"), d, g_dpgettext2(NULL, "report", months[m - 1]), y);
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
    {"T10x1", NC_("report", "Shoulder rotation torque (T10x1)")},
    {"T10y1", NC_("report", "Shoulder flexion–extension torque (T10y1)")},
    {"T10z1", NC_("report", "Shoulder abduction–adduction torque (T10z1)")},
    {"T12y1", NC_("report", "Elbow flexion–extension torque (T12y1)")},
    {"T21x2", NC_("report", "Forearm pronation–supination torque (T21x2)")},
    {"T32y2", NC_("report", "Wrist flexion–extension torque (T32y2)")},
    {"T32z2", NC_("report", "Wrist radial–ulnar deviation torque (T32z2)")},
    {"hand_speed", NC_("report", "Hand speed")},
    {"hand speed", NC_("report", "Hand speed")},
    {"movement time", NC_("report", "Movement time")},
    {"time to peak hand speed", NC_("report", "Time to peak hand speed")},
    {"hand speed peaks", NC_("report", "Peaks of hand speed")},
    {"SPARC smoothness", NC_("report", "Smoothness of the movement (SPARC)")},
    {"workspace volume", NC_("report", "Volume of the workspace")},
    {"reach max", NC_("report", "Longest reach from the shoulder")},
    {"shoulder_flexion", NC_("report", "Shoulder flexion")},
    {"shoulder_abduction", NC_("report", "Shoulder abduction")},
    {"shoulder_rotation", NC_("report", "Shoulder internal rotation")},
    {"elbow_flexion", NC_("report", "Elbow flexion")},
    {"pronation", NC_("report", "Forearm pronation")},
    {"wrist_flexion", NC_("report", "Wrist flexion")},
    {"wrist_deviation", NC_("report", "Wrist radial deviation")},
    {"shoulder_flexion_moment", NC_("report", "Shoulder flexion moment")},
    {"shoulder_abduction_moment", NC_("report", "Shoulder abduction moment")},
    {"shoulder_int_rotation_moment", NC_("report", "Shoulder internal rotation moment")},
    {"elbow_flexion_moment", NC_("report", "Elbow flexion moment")},
    {"elbow_pronation_moment", NC_("report", "Forearm pronation moment")},
    {"wrist_flexion_moment", NC_("report", "Wrist flexion moment")},
    {"wrist_radial_dev_moment", NC_("report", "Wrist radial deviation moment")},
};

gchar *ad_report_peak_key(const char *name)
{
  if (g_str_has_prefix(name, "peak "))
    name += 5;
  if (g_str_has_suffix(name, " moment"))
    return g_strdup_printf("%.*s_moment", (int)(strlen(name) - 7), name);
  return g_strdup(name);
}

const char *ad_report_quantity_label(const char *name)
{
  if (!name)
    return NULL;
  g_autofree gchar *key = ad_report_peak_key(name);
  for (size_t i = 0; i < G_N_ELEMENTS(labels); i++)
    if (strcmp(labels[i].name, key) == 0)
      return g_dpgettext2(NULL, "report", labels[i].label);
  return NULL;
}

/* TRUE when a number as ad_report_number prints it is negative. */
static gboolean starts_negative(const char *s)
{
  return s && (s[0] == '-' || g_str_has_prefix(s, "\u2212"));
}

gchar *ad_report_band_text(const char *lo, const char *hi)
{
  /* A dash between signed limits reads as another minus ("−8.0–−6.5"):
   * words there. */
  if (starts_negative(lo) || starts_negative(hi))
    /* Translators: the 95 % band of a figure when a limit is negative:
     * "−7.3 N·m (−8.0 to −6.5)" */
    return g_strdup_printf(C_("report", "(%s to %s)"), lo, hi);
  /* Translators: the 95 % band of a figure, after it: "12.3 N·m (11.1–13.5)",
   * a demand / capacity's in % "(30–40)" */
  return g_strdup_printf(C_("report", "(%s–%s)"), lo, hi);
}

/* How a stored unit prints: its symbol, the scale to it, the decimals. */
static const char *peak_rule(const AdPeak *p, double *scale, int *decimals)
{
  const char *u = p->unit ? p->unit : "";
  struct {
    const char *unit, *shown;
    double scale;
    int decimals;
  } const rules[] = {{"N.m", "N·m", 1, 1}, {"m/s", "m/s", 1, 2}, {"s", "s", 1, 2},
                     {"%", "%", 1, 0},     {"m3", "cm³", 1e6, 0}, {"m", "cm", 100, 1}};
  *scale = 1.0;
  *decimals = 2;
  for (size_t i = 0; i < G_N_ELEMENTS(rules); i++)
    if (strcmp(u, rules[i].unit) == 0) {
      *scale = rules[i].scale;
      *decimals = rules[i].decimals;
      return rules[i].shown;
    }
  if (strcmp(u, "1") == 0 || !*u) {
    *decimals = p->name && g_str_has_suffix(p->name, "peaks") ? 0 : 2;
    return "";
  }
  return u;
}

gchar *ad_report_peak_value(const AdPeak *p)
{
  double scale;
  int decimals;
  const char *shown = peak_rule(p, &scale, &decimals);
  g_autofree gchar *n = ad_report_number(p->value * scale, decimals);
  return *shown ? g_strdup_printf("%s %s", n, shown) : g_strdup(n);
}

gchar *ad_report_peak_band(const AdPeak *p, const AdBand *b)
{
  if (!b || (b->unit && g_strcmp0(b->unit, p->unit) != 0))
    return NULL;
  double scale;
  int decimals;
  peak_rule(p, &scale, &decimals);
  return ad_report_band_numbers(b->lo * scale, b->hi * scale, decimals, ad_report_number);
}

gchar *ad_report_band_numbers(double lo, double hi, int decimals, AdNumberText number)
{
  gchar *l = number(lo, decimals), *h = number(hi, decimals);
  /* A band narrower than the value's last digit would print as one
   * number twice ("(−0.1 to −0.1)"): up to two more decimals for it. */
  for (int more = 1; more <= 2 && decimals + more <= 3 && strcmp(l, h) == 0 && lo < hi; more++) {
    g_free(l);
    g_free(h);
    l = number(lo, decimals + more);
    h = number(hi, decimals + more);
  }
  gchar *text = ad_report_band_text(l, h);
  g_free(l);
  g_free(h);
  return text;
}
