/* ad-date-field.c — a form's date entry (see the header). How dates are
 * written and read is ad-format.c's; the store's ISO reader is db's
 * (ad_db_parse_iso_day). */
#include "config.h"

#include "ad-date-field.h"

#include "ad-format.h"

#include <glib/gi18n.h>

char *ad_date_field_value(GtkEntry *entry)
{
  const char *text = gtk_entry_get_text(entry);
  char *iso = ad_parse_date(text);
  return iso ? iso : g_strdup(text);
}

char *ad_date_field_problem(GtkEntry *entry, const char *field)
{
  const char *text = gtk_entry_get_text(entry);
  if (!*text)
    return NULL;
  g_autofree char *iso = ad_parse_date(text);
  /* the store's messages would write YYYY-MM-DD, in every language */
  return iso ? ad_future_date_problem(field, iso) : ad_date_hint();
}

void ad_date_field_show_in_calendar(GtkEntry *entry, GtkCalendar *calendar, guint year)
{
  g_autofree char *iso = ad_parse_date(gtk_entry_get_text(entry));
  GDate day;
  if (iso && ad_db_parse_iso_day(iso, &day)) {
    gtk_calendar_select_month(calendar, (guint)g_date_get_month(&day) - 1,
                              (guint)g_date_get_year(&day));
    gtk_calendar_select_day(calendar, (guint)g_date_get_day(&day));
  } else {
    gtk_calendar_select_month(calendar, 0, year);
    gtk_calendar_select_day(calendar, 1);
  }
}

void ad_date_field_set_from_calendar(GtkEntry *entry, GtkCalendar *calendar)
{
  guint y, m, d;
  gtk_calendar_get_date(calendar, &y, &m, &d);
  g_autofree char *iso = g_strdup_printf("%04u-%02u-%02u", y, m + 1, d);
  g_autofree char *shown = ad_format_date(iso);
  gtk_entry_set_text(entry, shown);
}

void ad_date_field_propose_today(GtkEntry *entry)
{
  if (*gtk_entry_get_text(entry))
    return;
  g_autofree char *today_iso = ad_today_iso();
  g_autofree char *today = ad_format_date(today_iso);
  gtk_entry_set_text(entry, today);
}
