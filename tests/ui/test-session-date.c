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
 */
#include "config.h"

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

int main(int argc, char **argv)
{
  italian = argc > 1 && g_str_equal(argv[1], "--italian");
  if (!ui_test_have_display() || (italian && !ui_test_italian()))
    return 77; /* skipped: no display, or no Italian catalogue built */
  ui_test_gtk_init(argv[0]);
  AD_TEST_RUN(test_date);
  return ad_test_finish();
}
