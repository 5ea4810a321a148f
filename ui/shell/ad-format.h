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

G_BEGIN_DECLS

/* "12/03/1958" in the user's locale for an ISO "YYYY-MM-DD"; "—" for
 * NULL or "", the text itself when it is not a valid date. */
char *ad_format_date(const char *iso_date);

/* Whole years between the ISO birth date and today, -1 when unknown. */
int ad_age_years(const char *iso_birth_date);

char *ad_format_mass(double mass_kg);     /* "72.5 kg" */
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
