/* test-session-date.c — the session form's date as the window shows dates
 * (look16, 2026-12-18). The New Session form proposed today as
 * "2026-12-18" while the Italian window wrote 18/12/2026 everywhere else,
 * and only ISO could be typed (look15's tour).
 *
 * In English and (with --italian) in Italian: the form proposes today in
 * the language's format (the truth: GLib's own strftime of today with the
 * format the README gives, %Y-%m-%d or %d/%m/%Y), its empty field names
 * that format, a date typed in it or in ISO is stored as ISO, and what is
 * not a calendar day is refused inline with the format to use. The edit
 * form shows the stored date in the same format.
 *
 * The same for the patient form's birth and consent dates (look17: they
 * were typed and shown as ISO, AAAA-MM-GG, in Italian), and the store's
 * "cannot be in the future" line writes both days in that format (it wrote
 * "2999-01-01 is after today, 2026-12-18" in the Italian window).
 */
#include "config.h"

#include "ad-patient-dialog.h"
#include "ad-session-dialog.h"
#include "ad_test.h"
#include "ui-test-util.h"

#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <string.h>

static gboolean italian;

static gboolean shown_label_has(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && gtk_widget_get_visible(w) &&
         strstr(gtk_label_get_text(GTK_LABEL(w)), text) != NULL;
}

static gboolean is_check(GtkWidget *w, gconstpointer unused)
{
  (void)unused;
  return GTK_IS_CHECK_BUTTON(w);
}

static char *today_as(const char *format)
{
  g_autoptr(GDateTime) now = g_date_time_new_now_local();
  return g_date_time_format(now, format);
}

static void test_date(void)
{
  const char *shown = italian ? "%d/%m/%Y" : "%Y-%m-%d";
  const char *form = italian ? "GG/MM/AAAA" : "YYYY-MM-DD";
  GtkWidget *parent = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  AdSessionDialog *d = ad_session_dialog_new(GTK_WINDOW(parent), 1, NULL, NULL, NULL);
  GtkWidget *entry = ui_test_find_by_name(GTK_WIDGET(d), _("Session date"));
  AD_CHECK(GTK_IS_ENTRY(entry));
  if (!GTK_IS_ENTRY(entry))
    return;
  g_autofree char *today = today_as(shown);
  g_autofree char *today_iso = today_as("%Y-%m-%d");
  AD_CHECK_MSG(g_strcmp0(gtk_entry_get_text(GTK_ENTRY(entry)), today) == 0,
               "today proposed as '%s', the window writes '%s'",
               gtk_entry_get_text(GTK_ENTRY(entry)), today);
  AD_CHECK_MSG(g_strcmp0(gtk_entry_get_placeholder_text(GTK_ENTRY(entry)), form) == 0,
               "the empty field says '%s'", gtk_entry_get_placeholder_text(GTK_ENTRY(entry)));
  {
    g_autoptr(AdSession) s = ad_session_dialog_get_session(d);
    AD_CHECK_MSG(ad_session_dialog_is_valid(d) && g_strcmp0(s->date, today_iso) == 0,
                 "today stored as '%s'", s->date);
  }
  /* Typed → stored (NULL: refused, the format said under the field). */
  const struct {
    const char *typed, *en, *it;
  } cases[] = {
      {"2024-03-02", "2024-03-02", "2024-03-02"}, /* ISO, in every language */
      {" 2024-03-02 ", "2024-03-02", "2024-03-02"},
      {"02/03/2024", NULL, "2024-03-02"},
      {"2/3/2024", NULL, "2024-03-02"},
      {"29/02/2024", NULL, "2024-02-29"},
      {"29/02/2023", NULL, NULL}, /* not a leap year */
      {"31/04/2024", NULL, NULL},
      {"02/03/24", NULL, NULL},   /* the year in four digits */
      {"02.03.2024", NULL, NULL},
      {"2024-02-30", NULL, NULL},
      {"02/03/2024x", NULL, NULL},
      {"tomorrow", NULL, NULL},
  };
  for (gsize k = 0; k < G_N_ELEMENTS(cases); k++) {
    const char *want = italian ? cases[k].it : cases[k].en;
    gtk_entry_set_text(GTK_ENTRY(entry), cases[k].typed);
    g_autoptr(AdSession) s = ad_session_dialog_get_session(d);
    if (want) {
      AD_CHECK_MSG(ad_session_dialog_is_valid(d) && g_strcmp0(s->date, want) == 0,
                   "'%s' stored as '%s', not '%s'", cases[k].typed, s->date, want);
    } else {
      AD_CHECK_MSG(!ad_session_dialog_is_valid(d), "'%s' taken (as '%s')", cases[k].typed,
                   s->date);
      g_autofree char *say = g_strdup_printf(_("Write the date as %s, e.g. %s."), form, today);
      AD_CHECK_MSG(ui_test_find(GTK_WIDGET(d), shown_label_has, say) != NULL,
                   "'%s': no line says '%s'", cases[k].typed, say);
    }
  }
  /* A day after today: the store's line writes both days as the window does. */
  gtk_entry_set_text(GTK_ENTRY(entry), italian ? "01/01/2999" : "2999-01-01");
  AD_CHECK(!ad_session_dialog_is_valid(d));
  {
    g_autofree char *both = g_strdup_printf("%s %s", italian ? "01/01/2999" : "2999-01-01", today);
    const char *day = italian ? "01/01/2999" : "2999-01-01";
    AD_CHECK_MSG(ui_test_find(GTK_WIDGET(d), shown_label_has, day) &&
                     ui_test_find(GTK_WIDGET(d), shown_label_has, today),
                 "a future session date: no line names %s", both);
  }
  gtk_widget_destroy(GTK_WIDGET(d));

  /* The edit form: the stored date in the window's format, kept as is. */
  g_autoptr(AdSession) old = ad_session_new();
  old->id = 7;
  old->patient_id = 1;
  old->date = g_strdup("2024-03-02");
  d = ad_session_dialog_new_edit(GTK_WINDOW(parent), old);
  entry = ui_test_find_by_name(GTK_WIDGET(d), _("Session date"));
  const char *want = italian ? "02/03/2024" : "2024-03-02";
  const char *got = GTK_IS_ENTRY(entry) ? gtk_entry_get_text(GTK_ENTRY(entry)) : "";
  AD_CHECK_MSG(g_strcmp0(got, want) == 0, "the edit form shows '%s', not '%s'", got, want);
  g_autoptr(AdSession) s = ad_session_dialog_get_session(d);
  AD_CHECK(ad_session_dialog_is_valid(d) && g_strcmp0(s->date, "2024-03-02") == 0);
  gtk_widget_destroy(GTK_WIDGET(d));
  gtk_widget_destroy(parent);
}

/* The patient form's dates, typed and shown as the window shows dates. */
static void test_patient_dates(void)
{
  const char *form = italian ? "GG/MM/AAAA" : "YYYY-MM-DD";
  const char *shown = italian ? "%d/%m/%Y" : "%Y-%m-%d";
  g_autofree char *today = today_as(shown);
  g_autofree char *today_iso = today_as("%Y-%m-%d");
  GtkWidget *parent = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  AdPatientDialog *d = ad_patient_dialog_new(GTK_WINDOW(parent), NULL);
  GtkWidget *birth = ui_test_find_by_name(GTK_WIDGET(d), _("Birth date"));
  GtkWidget *consent = ui_test_find_by_name(GTK_WIDGET(d), _("Consent date"));
  GtkWidget *check = ui_test_find(GTK_WIDGET(d), is_check, NULL);
  AD_CHECK(GTK_IS_ENTRY(birth) && GTK_IS_ENTRY(consent) && GTK_IS_TOGGLE_BUTTON(check));
  if (!GTK_IS_ENTRY(birth) || !GTK_IS_ENTRY(consent) || !GTK_IS_TOGGLE_BUTTON(check))
    return;
  for (int k = 0; k < 2; k++) {
    GtkEntry *e = GTK_ENTRY(k ? consent : birth);
    AD_CHECK_MSG(g_strcmp0(gtk_entry_get_placeholder_text(e), form) == 0,
                 "the empty %s field says '%s'", k ? "consent" : "birth",
                 gtk_entry_get_placeholder_text(e));
  }
  /* consent ticked: today proposed in the window's format, stored ISO */
  gtk_toggle_button_set_active(GTK_TOGGLE_BUTTON(check), TRUE);
  AD_CHECK_MSG(g_strcmp0(gtk_entry_get_text(GTK_ENTRY(consent)), today) == 0,
               "consent proposed as '%s', the window writes '%s'",
               gtk_entry_get_text(GTK_ENTRY(consent)), today);
  const struct {
    const char *typed, *en, *it;
  } cases[] = {
      {"1960-03-02", "1960-03-02", "1960-03-02"}, {"02/03/1960", NULL, "1960-03-02"},
      {"2/3/1960", NULL, "1960-03-02"},           {"31/04/1960", NULL, NULL},
      {"1960-02-30", NULL, NULL},                 {"02/03/60", NULL, NULL},
  };
  g_autofree char *say = g_strdup_printf(_("Write the date as %s, e.g. %s."), form, today);
  for (int k = 0; k < 2; k++)
    for (gsize i = 0; i < G_N_ELEMENTS(cases); i++) {
      const char *want = italian ? cases[i].it : cases[i].en;
      gtk_entry_set_text(GTK_ENTRY(k ? consent : birth), cases[i].typed);
      g_autoptr(AdPatient) p = ad_patient_dialog_get_patient(d);
      const char *got = k ? p->consent_date : p->birth_date;
      const char *line = ad_patient_dialog_get_field_error(
          d, k ? AD_PATIENT_FIELD_CONSENT : AD_PATIENT_FIELD_BIRTH_DATE);
      if (want)
        AD_CHECK_MSG(g_strcmp0(got, want) == 0 && !line, "%s '%s' stored as '%s' (%s), not '%s'",
                     k ? "consent" : "birth", cases[i].typed, got, line ? line : "no error",
                     want);
      else
        AD_CHECK_MSG(g_strcmp0(line, say) == 0, "%s '%s': the line says '%s', not '%s'",
                     k ? "consent" : "birth", cases[i].typed, line ? line : "nothing", say);
      gtk_entry_set_text(GTK_ENTRY(k ? consent : birth), today_iso);
    }
  /* a birth after today: the store's line in the window's format */
  const char *future = italian ? "01/01/2999" : "2999-01-01";
  gtk_entry_set_text(GTK_ENTRY(birth), future);
  const char *line = ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_BIRTH_DATE);
  AD_CHECK_MSG(line && strstr(line, future) && strstr(line, today),
               "a future birth date: the line '%s' does not name %s and %s", line ? line : "",
               future, today);
  gtk_widget_destroy(GTK_WIDGET(d));
  /* the edit form: the stored dates in the window's format, kept as they are */
  g_autoptr(AdPatient) old = ad_patient_new();
  old->id = 3;
  old->name = g_strdup("Anna Rossi");
  old->birth_date = g_strdup("1958-03-12");
  old->sex = AD_SEX_FEMALE;
  old->mass_kg = 60;
  old->height_m = 1.6;
  old->consent = TRUE;
  old->consent_date = g_strdup("2024-01-31");
  d = ad_patient_dialog_new(GTK_WINDOW(parent), old);
  birth = ui_test_find_by_name(GTK_WIDGET(d), _("Birth date"));
  consent = ui_test_find_by_name(GTK_WIDGET(d), _("Consent date"));
  const char *b_want = italian ? "12/03/1958" : "1958-03-12";
  const char *c_want = italian ? "31/01/2024" : "2024-01-31";
  AD_CHECK_MSG(GTK_IS_ENTRY(birth) && g_strcmp0(gtk_entry_get_text(GTK_ENTRY(birth)), b_want) == 0,
               "the edit form's birth date '%s', not '%s'",
               GTK_IS_ENTRY(birth) ? gtk_entry_get_text(GTK_ENTRY(birth)) : "", b_want);
  AD_CHECK_MSG(GTK_IS_ENTRY(consent) &&
                   g_strcmp0(gtk_entry_get_text(GTK_ENTRY(consent)), c_want) == 0,
               "the edit form's consent date '%s', not '%s'",
               GTK_IS_ENTRY(consent) ? gtk_entry_get_text(GTK_ENTRY(consent)) : "", c_want);
  g_autoptr(AdPatient) p = ad_patient_dialog_get_patient(d);
  AD_CHECK(ad_patient_dialog_is_valid(d) && g_strcmp0(p->birth_date, "1958-03-12") == 0 &&
           g_strcmp0(p->consent_date, "2024-01-31") == 0);
  gtk_widget_destroy(GTK_WIDGET(d));
  gtk_widget_destroy(parent);
}

int main(int argc, char **argv)
{
  italian = argc > 1 && g_str_equal(argv[1], "--italian");
  if (!ui_test_have_display() || (italian && !ui_test_italian()))
    return 77; /* skipped: no display, or no Italian catalogue built */
  ui_test_gtk_init(argv[0]);
  AD_TEST_RUN(test_date);
  AD_TEST_RUN(test_patient_dates);
  return ad_test_finish();
}
