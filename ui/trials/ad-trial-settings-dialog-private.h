/* ad-trial-settings-dialog-private.h — what the files of
 * AdTrialSettingsDialog share (not installed): ad-trial-settings-dialog.c
 * (reading, checking, saving) and ad-trial-settings-build.c (its widgets).
 */
#ifndef AD_TRIAL_SETTINGS_DIALOG_PRIVATE_H
#define AD_TRIAL_SETTINGS_DIALOG_PRIVATE_H

#include "ad-trial-settings-dialog.h"

struct _AdTrialSettingsDialog {
  GtkDialog parent_instance;
  AdDb *db;
  gint64 trial_id;
  gchar *load_path, *load_sha256;
  GtkComboBoxText *shoulder_combo, *up_combo, *forward_combo;
  GtkComboBoxText *centre_combo, *neutral_combo; /* schema v9 */
  GtkSpinButton *mass_spin, *from_spin, *to_spin;
  GtkFileChooserButton *load_chooser;
  GtkLabel *load_label, *message_label;
  GtkToggleButton *window_check;
  GtkWidget *clear_button, *save_button;
  gboolean validation_shown; /* the message is update()'s, not a file's or the store's */
};

/* Makes the dialog's buttons and fields (ad-trial-settings-build.c). */
void ad_trial_settings_dialog_build(AdTrialSettingsDialog *self);

/* The signal handlers the fields are wired to (ad-trial-settings-dialog.c):
 * update checks what the fields say and sets Save's sensitivity and the
 * message; the others take or clear the hand-load file and save on Save. */
void ad_trial_settings_dialog_update(AdTrialSettingsDialog *self);
void ad_trial_settings_dialog_on_load_set(GtkFileChooserButton *b, AdTrialSettingsDialog *self);
void ad_trial_settings_dialog_on_clear(AdTrialSettingsDialog *self);
void ad_trial_settings_dialog_on_response(AdTrialSettingsDialog *self, int response);

#endif /* AD_TRIAL_SETTINGS_DIALOG_PRIVATE_H */
