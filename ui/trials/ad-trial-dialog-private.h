/* ad-trial-dialog-private.h — the Add Trial dialog's state, shared by
 * ad-trial-dialog.c (cards, facts), ad-trial-dialog-range.c (the frames:
 * range, cube, preview), ad-trial-dialog-add.c (Add: the
 * SHA-256 and the trial stored) and ad-trial-dialog-sync.c
 * (the offset from the sound or from one event marked in both views, and
 * files dropped on the cards). Not for other code: use ad-trial-dialog.h. */
#ifndef AD_TRIAL_DIALOG_PRIVATE_H
#define AD_TRIAL_DIALOG_PRIVATE_H

#include "ad-trial-dialog.h"

#include "ad-trial-videos.h"
#include "ad-video-view.h"

G_BEGIN_DECLS

#define N_CAMS 2

struct _AdTrialDialog {
  GtkDialog parent_instance;
  AdDb *db;
  gint64 session_id;
  AdTrialKind kind;
  char *path[N_CAMS];
  AdVideoFacts facts[N_CAMS];
  gboolean have[N_CAMS];
  gboolean refused[N_CAMS]; /* read, but refused: see video_refusal */
  int cube_frame[N_CAMS];   /* this video is also this camera's cube video (one recording of
                               the cube and the trials): the cube's frame, which the trial's
                               frames must leave out; -1 otherwise */
  GtkEntry *label_entry;
  GtkFileChooserButton *chooser[N_CAMS];
  GtkLabel *facts_label[N_CAMS];
  GtkSpinButton *offset_spin, *first_spin, *last_spin;
  GtkLabel *sync_label, *status_label;
  GtkWidget *sync_button, *event_button, *add_button;
  GCancellable *cancel;
  gboolean busy;
  gboolean offset_set;    /* the offset was found, marked or typed (0 is only the start) */
  int range_lo, range_hi; /* the frames offered last (-1: none yet) */
  gboolean cube_warned;   /* the status line says the frames include the cube */
  /* the preview on which First and Last are chosen (ad-trial-dialog-range.c) */
  AdVideoView *preview[N_CAMS];
  long preview_n[N_CAMS]; /* frames of the video each view shows (0: none yet) */
  GtkAdjustment *preview_frame; /* camera 1's frame shown */
  GtkWidget *preview_scale, *preview_spin, *set_first_button, *set_last_button;
  GtkLabel *preview_note; /* camera 2's frame of the same instant */
};

/* ad-trial-dialog-range.c: sensitivity of the buttons, the frame range and
 * the preview's marks. */
void ad_trial_dialog_update(AdTrialDialog *self);
/* ad-trial-dialog-range.c: the preview, First and Last in `grid` from row
 * `row` (columns 0–2); returns the next free row. */
int ad_trial_dialog_range_attach(AdTrialDialog *self, GtkGrid *grid, int row);
/* ad-trial-dialog-range.c: opens camera `camera`'s video (self->path) in
 * its preview, in a worker. */
void ad_trial_dialog_preview_open(AdTrialDialog *self, int camera);
/* ad-trial-dialog-range.c: why the frames chosen cannot be this trial's — they
 * include the cube's frame of a video that is also a cube video — or NULL
 * (g_free). */
char *ad_trial_dialog_cube_in_range(AdTrialDialog *self);
/* ad-trial-dialog-sync.c: the folder the video choosers open in — that of
 * the session's latest trial video, else of a camera's cube video, else
 * the user's Videos folder — or NULL (g_free). */
char *ad_trial_dialog_videos_folder(AdDb *db, gint64 session_id);
/* ad-trial-dialog-sync.c: with both videos read (`ready`) and no offset
 * set yet, says so and makes Find from the Sound the suggested action. */
void ad_trial_dialog_show_sync_state(AdTrialDialog *self, gboolean ready);
/* ad-trial-dialog-sync.c: "drag-data-received" of a camera's card (its
 * index in the "ad-camera" data). */
void ad_trial_dialog_on_drag_data(GtkWidget *w, GdkDragContext *ctx, int x, int y,
                                  GtkSelectionData *data, guint info, guint time,
                                  AdTrialDialog *self);

G_END_DECLS

#endif
