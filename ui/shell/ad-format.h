/* ad-format.h — how values are shown and read in the GUI.
 *
 * The store keeps SI values and ISO dates; people see dates in their
 * locale and numbers with their unit. Every number and its unit are one
 * translatable format string. Returned strings are newly allocated (g_free).
 */
#ifndef AD_FORMAT_H
#define AD_FORMAT_H

#include "armdyn-db.h"

#include <glib.h>
#include <gtk/gtk.h>

G_BEGIN_DECLS

/* "12/03/1958" in the user's locale for an ISO "YYYY-MM-DD"; "—" for
 * NULL or "", the text itself when it is not a valid date. */
char *ad_format_date(const char *iso_date);

/* A date typed in a form, in the format ad_format_date shows ("18/12/2026"
 * in Italian) or as ISO: its ISO "YYYY-MM-DD", or NULL when it is neither
 * a real calendar day. */
char *ad_parse_date(const char *text);
/* "<field> cannot be in the future (…)" with both days in the window's
 * format when the ISO day `iso` is after today, else NULL. The store's
 * check says the same in ISO (the command line's form); the forms show
 * this one first. g_free the result. */
char *ad_future_date_problem(const char *field, const char *iso);

/* That format spelled for an empty field: "YYYY-MM-DD", "GG/MM/AAAA". */
char *ad_date_placeholder(void);

/* What to write in a date field that does not read as a date: "Write the
 * date as GG/MM/AAAA, e.g. 18/12/2026." (the store's own message would ask
 * for YYYY-MM-DD in every language). */
char *ad_date_hint(void);

/* Whole years between the ISO birth date and today, -1 when unknown. */
int ad_age_years(const char *iso_birth_date);

/* A number as the window shows it: `decimals` (0..3) digits after the
 * language's decimal separator — the translation's, as the report prints
 * it (ad_report_number): "0,52" in Italian whatever the C library's
 * locale, whose LC_NUMERIC stays "C" for the files (app/gui/main.c) —, a
 * true minus (U+2212) for negatives, "—" for NaN. The one helper for every
 * decimal number the window shows. */
char *ad_format_number(double value, int decimals);

/* The same with up to `significant` significant digits and no trailing
 * zeros ("%g": 72.5, not 72.500000), e.g. to fill an entry with what was
 * typed. */
char *ad_format_number_g(double value, int significant);

/* Makes a spin button show its value with ad_format_number (its digits)
 * and read what is typed with ad_parse_number (either separator). */
void ad_format_spin_button(GtkSpinButton *spin);

char *ad_format_mass(double mass_kg);     /* "72.5 kg" (72,5 kg in Italian) */
char *ad_format_height(double height_m);  /* "1.68 m" */

/* A number typed by a person: "72.5" or "72,5", spaces around allowed.
 * Returns FALSE for anything that is not a finite number. */
gboolean ad_parse_number(const char *text, double *value);

/* Today's local date as "YYYY-MM-DD". */
char *ad_today_iso(void);

/* The line under a patient's name: sex, birth date (already formatted,
 * e.g. by ad_format_date) and the age in years, or without the age when
 * `age` < 0. A whole translated sentence per sex. Free with g_free. */
char *ad_format_patient_summary(AdSex sex, const char *birth, int age);

/* Translated names (static strings, not to be freed). */
const char *ad_side_label(AdPatientSide side);

G_END_DECLS

#endif
