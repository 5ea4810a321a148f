/* ad-trial-dialog.h — the Add Trial dialog (DESIGN §1 steps 4–5): one
 * video per camera (file chooser filtered to videos, or dropped on the
 * camera's card), what each holds, the frame offset of camera 2 found
 * from the sound, by marking one event in both views
 * (ad-sync-event-dialog.h) or typed, the frames to use (typed, or chosen
 * on a preview of both videos: Set as First, Set as Last); Add hashes the
 * files (SHA-256) in a worker and stores the trial with its videos, making
 * the session's cameras with the video size as needed. */
#ifndef AD_TRIAL_DIALOG_H
#define AD_TRIAL_DIALOG_H

#include "ad-video-view.h"
#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_TRIAL_DIALOG (ad_trial_dialog_get_type())
G_DECLARE_FINAL_TYPE(AdTrialDialog, ad_trial_dialog, AD, TRIAL_DIALOG, GtkDialog)

/* A dialog adding a `kind` trial to session `session_id` of `db` (transfer
 * none, open while the dialog is). Emits "trial-added" (gint64 id). */
GtkWidget *ad_trial_dialog_new(GtkWindow *parent, AdDb *db, gint64 session_id, AdTrialKind kind);

/* As choosing the files (tests): camera 0 or 1. */
void ad_trial_dialog_set_video(AdTrialDialog *self, int camera, const char *path);
/* Starts "Find from the Sound" (tests). */
void ad_trial_dialog_sync_from_sound(AdTrialDialog *self);
/* Opens "Mark an Event…" (ad-sync-event-dialog.h) on the two videos; its
 * "Use This Offset" sets the offset. NULL until both videos are read. */
GtkWidget *ad_trial_dialog_mark_event(AdTrialDialog *self);
/* As dropping files (text/uri-list) on camera `camera`'s card: one file
 * goes to that camera, two to camera 1 and camera 2 in order. Returns the
 * number of local files taken. */
int ad_trial_dialog_drop_uris(AdTrialDialog *self, int camera, const char *const *uris);
/* The values shown (tests): offset of camera 2, first and last frame. */
void ad_trial_dialog_get_values(AdTrialDialog *self, int *offset, int *first, int *last);
/* Camera `camera`'s preview (transfer none; tests read the frame shown):
 * camera 1's frame chosen with the slider, camera 2's of the same instant. */
AdVideoView *ad_trial_dialog_get_preview(AdTrialDialog *self, int camera);
/* TRUE once Add is possible (both videos read). */
gboolean ad_trial_dialog_can_add(AdTrialDialog *self);
/* Presses Add (tests). */
void ad_trial_dialog_add(AdTrialDialog *self);

G_END_DECLS

#endif
