/* ad-report-format.h — numbers, dates and names as the report prints them.
 *
 * The report is printed in the application's language whatever the
 * process' locale (the CLI keeps LC_NUMERIC at "C" for its files), so the
 * decimal separator and the month names come from the translation
 * catalogue, not from the C library: the same report on every machine.
 * Returned strings are newly allocated (g_free).
 */
#ifndef AD_REPORT_FORMAT_H
#define AD_REPORT_FORMAT_H

#include "armdyn-db.h"

G_BEGIN_DECLS

/* `value` with `decimals` digits after the translated decimal separator;
 * negative numbers with a true minus sign (U+2212); "—" for NAN. */
gchar *ad_report_number(double value, int decimals);

/* "10 March 2025" (the translation's order and month names) for an ISO
 * "YYYY-MM-DD" (a longer ISO time is cut to its date); "—" for NULL or "";
 * the text itself when it is not a date. */
gchar *ad_report_date(const char *iso_date);

/* Whole years between two ISO dates, -1 when either is not a date. */
int ad_report_age_years(const char *birth_iso, const char *on_iso);

/* The text escaped for pango markup; "—" for NULL or empty. */
gchar *ad_report_escape(const char *text);

/* A store unit as printed: "N.m" → "N·m"; others unchanged. Static. */
const char *ad_report_unit(const char *unit);

/* A stored peak's value as the report prints it, with its unit: N·m with
 * one decimal, m/s with two, s with two, % whole, m³ as whole cm³, m as
 * cm with one decimal, counts ("… peaks", unit "1") whole, other
 * dimensionless values with two decimals. */
gchar *ad_report_peak_value(const AdPeak *p);
/* Its 95 % band b (its unit the peak's) in the same unit and decimals,
 * "(11.1–13.5)", printed after the value ("12.3 N·m (11.1–13.5)"), with
 * up to two more decimals where the value's would print both limits as one
 * number ("−0.1 N·m (−0.12 to −0.09)"); NULL
 * when b is NULL or of another unit. */
gchar *ad_report_peak_band(const AdPeak *p, const AdBand *b);
/* A 95 % band printed after its figure, "(lo–hi)", from the two numbers
 * as printed ("(lo to hi)" when a limit is negative: "(−8.0 to −6.5)"):
 * the one form of every band of the report and the window. */
gchar *ad_report_band_text(const char *lo, const char *hi);
/* A number printed at that many decimals (ad_report_number, the window's
 * ad_format_number). */
typedef gchar *(*AdNumberText)(double value, int decimals);
/* The band form of lo and hi printed by `number` at the value's decimals,
 * with up to two more where those would print both limits as one number
 * (at most 3): the rule of ad_report_peak_band, for the window too. */
gchar *ad_report_band_numbers(double lo, double hi, int decimals, AdNumberText number);

/* The store's name of a peak without "peak " and with a metrics' "X
 * moment" as "X_moment" (the series' name). g_free. */
gchar *ad_report_peak_key(const char *name);

/* People's names of the store's series and peaks ("T12y1", "peak T12y1",
 * "hand_speed", "shoulder_flexion"…), translated; NULL when unknown.
 * Static strings. */
const char *ad_report_quantity_label(const char *name);

G_END_DECLS

#endif
