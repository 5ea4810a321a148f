/* ad-format.c — dates, numbers and units as the technician reads them.
 *
 * Shared by every page and dialog of the GUI so that a mass or a date
 * looks the same everywhere (and is translated in one place).
 */
#include "config.h"

#include "ad-format.h"
#include "ad-report-format.h"

#include <glib/gi18n.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* How a date is shown, and typed in the forms (the store's messages write
 * dates the same way). */
static const char *date_format(void)
{
  return ad_db_date_format();
}

char *ad_format_date(const char *iso_date)
{
  if (!iso_date || !*iso_date)
    return g_strdup("—");
  return ad_db_format_date(iso_date);
}

char *ad_date_hint(void)
{
  g_autofree char *today_iso = ad_today_iso();
  g_autofree char *today = ad_format_date(today_iso);
  g_autofree char *form = ad_date_placeholder();
  /* Translators: %s: the date's format ("GG/MM/AAAA"), then today's date in it */
  return g_strdup_printf(_("Write the date as %s, e.g. %s."), form, today);
}

char *ad_future_date_problem(const char *field, const char *iso)
{
  char today[11];
  if (!ad_db_date_is_future(iso, today))
    return NULL;
  g_autofree char *shown = ad_format_date(iso), *today_shown = ad_format_date(today);
  /* the store's message (db/src/ad-text.c), with both days as the window writes them */
  return g_strdup_printf(_("%s cannot be in the future (%s is after today, %s)."), field, shown,
                         today_shown);
}

char *ad_parse_date(const char *text)
{
  if (!text)
    return NULL;
  g_autofree char *t = g_strstrip(g_strdup(text));
  int ymd[3] = {-1, -1, -1}; /* year, month, day */
  const char *p = t;
  gboolean ok = TRUE;
  for (const char *c = date_format(); *c && ok; c++) {
    if (*c != '%') {
      ok = *p++ == *c;
      continue;
    }
    int k = c[1] == 'Y' ? 0 : c[1] == 'm' ? 1 : c[1] == 'd' ? 2 : -1;
    if (k < 0)
      break; /* a format the forms cannot read: ISO only */
    c++;
    int v = 0, n = 0;
    while (n < (k ? 2 : 4) && g_ascii_isdigit(*p))
      v = 10 * v + (*p++ - '0'), n++;
    ok = n > 0 && (k > 0 || n == 4);
    ymd[k] = v;
  }
  GDate date;
  if (!(ok && *p == '\0' && ymd[0] > 0 && ymd[1] > 0 && ymd[2] > 0 &&
        g_date_valid_dmy((GDateDay)ymd[2], (GDateMonth)ymd[1], (GDateYear)ymd[0]))) {
    if (!ad_db_parse_iso_day(t, &date)) /* ISO is read in every language */
      return NULL;
    ymd[0] = g_date_get_year(&date), ymd[1] = g_date_get_month(&date);
    ymd[2] = g_date_get_day(&date);
  }
  return g_strdup_printf("%04d-%02d-%02d", ymd[0], ymd[1], ymd[2]);
}

char *ad_date_placeholder(void)
{
  GString *s = g_string_new(NULL);
  for (const char *c = date_format(); *c; c++) {
    if (*c != '%' || !c[1]) {
      g_string_append_c(s, *c);
      continue;
    }
    c++;
    /* Translators: the parts of a date in a form's empty field, in the
     * order of the date's format: "GG/MM/AAAA" in Italian. */
    g_string_append(s, *c == 'Y'   ? C_("date field", "YYYY")
                       : *c == 'm' ? C_("date field", "MM")
                       : *c == 'd' ? C_("date field", "DD")
                                   : "");
  }
  return g_string_free(s, FALSE);
}

int ad_age_years(const char *iso_birth_date)
{
  GDate birth;
  if (!ad_db_parse_iso_day(iso_birth_date, &birth))
    return -1;
  GDate today;
  g_date_clear(&today, 1);
  g_date_set_time_t(&today, time(NULL));
  int years = g_date_get_year(&today) - g_date_get_year(&birth);
  if (g_date_get_month(&today) < g_date_get_month(&birth) ||
      (g_date_get_month(&today) == g_date_get_month(&birth) &&
       g_date_get_day(&today) < g_date_get_day(&birth)))
    years--;
  return years;
}

char *ad_format_number(double value, int decimals)
{
  return ad_report_number(value, CLAMP(decimals, 0, 3));
}

char *ad_format_number_g(double value, int significant)
{
  if (!isfinite(value))
    return g_strdup("—");
  char buf[G_ASCII_DTOSTR_BUF_SIZE];
  char fmt[16];
  g_snprintf(fmt, sizeof fmt, "%%.%dg", CLAMP(significant, 1, 17));
  g_ascii_formatd(buf, sizeof buf, fmt, value);
  /* The separator the report and ad_format_number use. */
  const char *sep = C_("decimal separator", ".");
  GString *s = g_string_new(NULL);
  for (const char *p = buf; *p; p++) {
    if (*p == '.')
      g_string_append(s, sep);
    else if (*p == '-' && p == buf)
      g_string_append(s, "−");
    else
      g_string_append_c(s, *p);
  }
  return g_string_free(s, FALSE);
}

static gint spin_input(GtkSpinButton *spin, gdouble *new_value, gpointer user_data)
{
  double v;
  if (!ad_parse_number(gtk_entry_get_text(GTK_ENTRY(spin)), &v)) {
    /* GTK uses *new_value even after an error: keep the value. */
    *new_value = gtk_spin_button_get_value(spin);
    return GTK_INPUT_ERROR;
  }
  *new_value = v;
  return TRUE;
}

static gboolean spin_output(GtkSpinButton *spin, gpointer user_data)
{
  g_autofree char *text = ad_format_number(gtk_spin_button_get_value(spin),
                                           (int)gtk_spin_button_get_digits(spin));
  if (g_strcmp0(text, gtk_entry_get_text(GTK_ENTRY(spin))) != 0)
    gtk_entry_set_text(GTK_ENTRY(spin), text);
  return TRUE;
}

void ad_format_spin_button(GtkSpinButton *spin)
{
  /* A numeric spin button refuses any character but the C library's
   * decimal point ('.' here, LC_NUMERIC being "C"): "0,50" would vanish. */
  gtk_spin_button_set_numeric(spin, FALSE);
  g_signal_connect(spin, "input", G_CALLBACK(spin_input), NULL);
  g_signal_connect(spin, "output", G_CALLBACK(spin_output), NULL);
  gtk_spin_button_update(spin);
  spin_output(spin, NULL);
}

char *ad_format_mass(double mass_kg)
{
  g_autofree char *n = ad_format_number(mass_kg, 1);
  /* Translators: a body mass in kilograms, e.g. "72.5 kg"; %s is the
   * number, already with the decimal separator of the language. */
  return g_strdup_printf(_("%s kg"), n);
}

char *ad_format_height(double height_m)
{
  g_autofree char *n = ad_format_number(height_m, 2);
  /* Translators: a standing height in metres, e.g. "1.68 m"; %s is the
   * number, already with the decimal separator of the language. */
  return g_strdup_printf(_("%s m"), n);
}

gboolean ad_parse_number(const char *text, double *value)
{
  if (!text)
    return FALSE;
  g_autofree char *s = g_strstrip(g_strdup(text));
  if (!*s)
    return FALSE;
  /* Accept the decimal comma of most European locales. */
  for (char *p = s; *p; p++)
    if (*p == ',')
      *p = '.';
  char *end = NULL;
  double v = g_ascii_strtod(s, &end);
  if (end == s || *end != '\0' || !isfinite(v))
    return FALSE;
  *value = v;
  return TRUE;
}

char *ad_today_iso(void)
{
  g_autoptr(GDateTime) now = g_date_time_new_now_local();
  return g_date_time_format(now, "%Y-%m-%d");
}

char *ad_format_patient_summary(AdSex sex, const char *birth, int age)
{
  /* Whole sentences per sex, never a sex label glued in: languages such as
   * Italian agree "born" with it (nata / nato). */
  if (age < 0)
    return sex == AD_SEX_MALE ? g_strdup_printf(_("Male · born %s"), birth)
                              : g_strdup_printf(_("Female · born %s"), birth);
  if (sex == AD_SEX_MALE)
    /* Translators: a male patient's line under his name; %s is the birth
     * date, %d the age in years. */
    return g_strdup_printf(ngettext("Male · born %s, %d year old", "Male · born %s, %d years old",
                                    (unsigned long)age),
                           birth, age);
  /* Translators: a female patient's line under her name; %s is the birth
   * date, %d the age in years. */
  return g_strdup_printf(ngettext("Female · born %s, %d year old",
                                  "Female · born %s, %d years old", (unsigned long)age),
                         birth, age);
}

const char *ad_side_label(AdPatientSide side)
{
  switch (side) {
  case AD_PATIENT_SIDE_LEFT:
    return _("Left");
  case AD_PATIENT_SIDE_RIGHT:
    return _("Right");
  case AD_PATIENT_SIDE_BOTH:
    return _("Both");
  case AD_PATIENT_SIDE_NONE:
    return _("None");
  case AD_PATIENT_SIDE_UNSPECIFIED:
  default:
    return _("Not recorded");
  }
}
