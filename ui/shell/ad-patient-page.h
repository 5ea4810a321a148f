/* ad-patient-page.h — the Patient level: details and sessions.
 * Signal "session-activated" (gint64 session id): a session row was opened.
 * Signal "session-delete-requested" (gint64 session id): its delete button
 * was pressed (the window asks for confirmation and deletes).
 */
#ifndef AD_PATIENT_PAGE_H
#define AD_PATIENT_PAGE_H

#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_PATIENT_PAGE (ad_patient_page_get_type())
G_DECLARE_FINAL_TYPE(AdPatientPage, ad_patient_page, AD, PATIENT_PAGE, GtkScrolledWindow)

GtkWidget *ad_patient_page_new(void);

/* Loads patient `id` and its sessions from `db` (transfer none) and shows
 * them. FALSE with the store's error when the patient cannot be read. */
gboolean ad_patient_page_load(AdPatientPage *self, AdDb *db, gint64 id, GError **error);

/* The patient shown (owned by the page, NULL before a load). */
const AdPatient *ad_patient_page_get_patient(AdPatientPage *self);

/* Number of sessions listed. */
guint ad_patient_page_get_n_sessions(AdPatientPage *self);

G_END_DECLS

#endif
