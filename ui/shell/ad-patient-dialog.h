/* ad-patient-dialog.h — the New Patient / Edit Patient dialog.
 *
 * A form over every field of AdPatient. Each field is validated as it is
 * typed with the store's own rules (ad_patient_validate_field), the reason
 * is shown under the field and Save stays insensitive until the whole form
 * is valid. The dialog does not write to the store: on GTK_RESPONSE_ACCEPT
 * the caller takes ad_patient_dialog_get_patient() and saves it.
 */
#ifndef AD_PATIENT_DIALOG_H
#define AD_PATIENT_DIALOG_H

#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_PATIENT_DIALOG (ad_patient_dialog_get_type())
G_DECLARE_FINAL_TYPE(AdPatientDialog, ad_patient_dialog, AD, PATIENT_DIALOG, GtkDialog)

/* A new dialog, transient for `parent`; `patient` (copied, may be NULL)
 * pre-fills it for editing, NULL gives an empty "New Patient" form. */
AdPatientDialog *ad_patient_dialog_new(GtkWindow *parent, const AdPatient *patient);

/* The form's values as a patient (transfer full; id is the edited
 * patient's, 0 for a new one). Meaningful when the form is valid. */
AdPatient *ad_patient_dialog_get_patient(AdPatientDialog *self);

/* TRUE when every field is valid (Save is sensitive). */
gboolean ad_patient_dialog_is_valid(AdPatientDialog *self);

/* The message shown under `field` now, or NULL when there is none
 * (owned by the dialog; for tests and accessibility). */
const char *ad_patient_dialog_get_field_error(AdPatientDialog *self, AdPatientField field);

/* Shows `message` under `field` (e.g. a refusal from the store on save). */
void ad_patient_dialog_set_field_error(AdPatientDialog *self, AdPatientField field,
                                       const char *message);

G_END_DECLS

#endif
