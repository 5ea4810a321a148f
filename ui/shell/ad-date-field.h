/* ad-date-field.h — a form's date entry (the patient's birth and consent
 * dates, the session's date): read as the window writes dates or as ISO,
 * checked, and filled from a calendar or with today. The patient and the
 * session dialogs share these, so both say the same about a date.
 */
#ifndef AD_DATE_FIELD_H
#define AD_DATE_FIELD_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

/* The entry's day as ISO "YYYY-MM-DD" when it reads as a date (the
 * window's format or ISO), else the text as typed, for the store's check
 * to refuse. g_free the result. */
char *ad_date_field_value(GtkEntry *entry);

/* What is wrong with the entry's date, or NULL: the hint that names the
 * format when the text does not read as a date, "<field> cannot be in
 * the future (…)" in the window's format when it is after today. An empty
 * entry has no problem here (whether it is required is the store's rule).
 * g_free the result. */
char *ad_date_field_problem(GtkEntry *entry, const char *field);

/* Puts the calendar on the entry's day, or on 1 January of `year` when it
 * has none. */
void ad_date_field_show_in_calendar(GtkEntry *entry, GtkCalendar *calendar, guint year);

/* Writes the calendar's day into the entry, in the window's format. */
void ad_date_field_set_from_calendar(GtkEntry *entry, GtkCalendar *calendar);

/* Writes today into an empty entry, in the window's format. */
void ad_date_field_propose_today(GtkEntry *entry);

G_END_DECLS

#endif
