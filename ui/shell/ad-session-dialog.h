/* ad-session-dialog.h — the New Session and Edit Session dialog.
 *
 * Validates as it is typed with the store's rules (ad_session_validate_field)
 * and does not write: on GTK_RESPONSE_ACCEPT the caller takes
 * ad_session_dialog_get_session() and adds it.
 */
#ifndef AD_SESSION_DIALOG_H
#define AD_SESSION_DIALOG_H

#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_SESSION_DIALOG (ad_session_dialog_get_type())
G_DECLARE_FINAL_TYPE(AdSessionDialog, ad_session_dialog, AD, SESSION_DIALOG, GtkDialog)

/* A form for a new session of `patient_id`, dated today, the workshop
 * (`workshop`: the preferences', else the patient's latest session's; may
 * be NULL), the technician of the last session created (`technician`, may
 * be NULL: the field stays empty) and the patient's car (`vehicle`: the
 * latest session's, may be NULL). The prefilled technician is selected
 * when the field takes the focus, so that typing replaces it. */
AdSessionDialog *ad_session_dialog_new(GtkWindow *parent, gint64 patient_id,
                                       const char *workshop, const char *technician,
                                       const char *vehicle);

/* A form holding `session` (copied) to edit; the patient cannot change.
 * get_session() then returns the edited copy with the same id and every
 * field the form does not show (recommendations) as it was. */
AdSessionDialog *ad_session_dialog_new_edit(GtkWindow *parent, const AdSession *session);

/* The form as a session (transfer full). */
AdSession *ad_session_dialog_get_session(AdSessionDialog *self);

gboolean ad_session_dialog_is_valid(AdSessionDialog *self);

G_END_DECLS

#endif
