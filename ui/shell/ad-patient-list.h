/* ad-patient-list.h — the Patients level: search, sortable list, empty state.
 *
 * Shows the patients of the open store (ad_patient_search, so the GUI
 * finds exactly what `armdyn-cli patient search` finds: name or record
 * number, case- and accent-insensitive). Sorting is the store's, by the
 * clicked column. At most AD_PATIENT_LIST_MAX_ROWS rows are listed; the
 * count line says when a search should be narrowed.
 * Signal "patient-activated" (gint64 id): a row was activated.
 */
#ifndef AD_PATIENT_LIST_H
#define AD_PATIENT_LIST_H

#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_PATIENT_LIST_MAX_ROWS 1000

#define AD_TYPE_PATIENT_LIST (ad_patient_list_get_type())
G_DECLARE_FINAL_TYPE(AdPatientList, ad_patient_list, AD, PATIENT_LIST, GtkBox)

GtkWidget *ad_patient_list_new(void);

/* The store to list (transfer none: it must outlive its use here or be
 * replaced first; NULL empties the list). Refreshes. */
void ad_patient_list_set_db(AdPatientList *self, AdDb *db);

/* Queries the store again with the current search text and sort. Returns
 * FALSE (and shows the reason in the count line) when the query failed. */
gboolean ad_patient_list_refresh(AdPatientList *self, GError **error);

/* Type-to-search: a printable key typed anywhere on the Patients level
 * starts a search. Returns GDK_EVENT_STOP when the key was taken. */
gboolean ad_patient_list_handle_key(AdPatientList *self, GdkEvent *event);

/* Puts the keyboard focus in the search entry, its text selected. */
void ad_patient_list_focus_search(AdPatientList *self);

/* Sets the search text and refreshes at once (no typing delay). */
void ad_patient_list_set_search_text(AdPatientList *self, const char *text);

/* Rows listed now and the id and name of row `i` (for tests). */
guint ad_patient_list_get_n_rows(AdPatientList *self);
gint64 ad_patient_list_get_row_id(AdPatientList *self, guint i);
/* Puts the keyboard cursor (and the focus) on the listed row of patient
 * `id`; FALSE, and nothing moved, when that patient is not listed. */
gboolean ad_patient_list_focus_patient(AdPatientList *self, gint64 id);
/* The patient id of the cursor row, or 0 when there is none. */
gint64 ad_patient_list_get_cursor_id(AdPatientList *self);
char *ad_patient_list_get_row_name(AdPatientList *self, guint i); /* g_free */

/* The sort in force and a way to change it (as a column click does). */
void ad_patient_list_set_sort(AdPatientList *self, AdPatientSort sort, gboolean descending);

/* Which page shows: "list", "empty" (no patient at all) or "no-results". */
const char *ad_patient_list_get_state(AdPatientList *self);

G_END_DECLS

#endif
