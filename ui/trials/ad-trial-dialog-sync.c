/* ad-trial-dialog-sync.c — how Add Trial's videos and offset come in
 * besides the file choosers (see ad-trial-dialog.h): the offset found
 * from the sound (in a GTask, sync.h through ad-trial-videos.c), or by
 * marking one event in both views (ad-sync-event-dialog.h), and video
 * files dropped on a camera's card. */
#include "config.h"

#include "ad-trial-dialog-private.h"

#include "ad-sync-event-dialog.h"

#include <glib/gi18n.h>

/* ---- where the videos are ---------------------------------------------- */

char *ad_trial_dialog_videos_folder(AdDb *db, gint64 session_id)
{
  g_autofree char *file = NULL;
  g_autoptr(GPtrArray) trials = db ? ad_trial_list(db, session_id, NULL) : NULL;
  for (guint i = trials ? trials->len : 0; i-- > 0 && !file;) {
    const AdTrial *t = trials->pdata[i];
    if (t->videos && t->videos->len > 0)
      file = g_strdup(g_array_index(t->videos, AdTrialVideo, 0).video_path);
  }
  if (trials)
    g_ptr_array_set_free_func(trials, (GDestroyNotify)ad_trial_free);
  g_autoptr(GPtrArray) cams = db && !file ? ad_camera_list(db, session_id, NULL) : NULL;
  for (guint i = 0; cams && i < cams->len && !file; i++) {
    g_autoptr(AdCalibration) k =
        ad_calibration_latest(db, ((const AdCamera *)cams->pdata[i])->id, NULL);
    if (k && k->image_path)
      file = g_strdup(k->image_path);
  }
  if (cams)
    g_ptr_array_set_free_func(cams, (GDestroyNotify)ad_camera_free);
  char *dir = file ? g_path_get_dirname(file) : NULL;
  if (dir && !g_file_test(dir, G_FILE_TEST_IS_DIR))
    g_clear_pointer(&dir, g_free);
  const char *videos = g_get_user_special_dir(G_USER_DIRECTORY_VIDEOS);
  if (!dir && videos && g_file_test(videos, G_FILE_TEST_IS_DIR))
    dir = g_strdup(videos);
  return dir;
}

/* ---- sync from the sound ------------------------------------------------ */

typedef struct {
  char *a, *b;
  double rate;
  long offset;
  double confidence;
} SyncJob;

static void sync_job_free(gpointer p)
{
  SyncJob *j = p;
  g_free(j->a);
  g_free(j->b);
  g_free(j);
}

static void sync_thread(GTask *task, gpointer obj, gpointer data, GCancellable *c)
{
  SyncJob *j = data;
  GError *error = NULL;
  if (ad_video_sync_from_audio(j->a, j->b, j->rate, &j->offset, &j->confidence, &error))
    g_task_return_boolean(task, TRUE);
  else
    g_task_return_error(task, error);
}

static void on_synced(GObject *obj, GAsyncResult *res, gpointer user)
{
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(res))))
    return;
  AdTrialDialog *self = AD_TRIAL_DIALOG(obj);
  SyncJob *j = g_task_get_task_data(G_TASK(res));
  GError *error = NULL;
  self->busy = FALSE;
  if (!g_task_propagate_boolean(G_TASK(res), &error)) {
    ad_trial_dialog_update(self);
    gtk_label_set_text(self->sync_label, error->message); /* after the "not yet" line */
    g_clear_error(&error);
    return;
  } else {
    self->offset_set = TRUE; /* also when the offset found is the 0 shown */
    gtk_spin_button_set_value(self->offset_spin, (double)j->offset);
    /* Translators: the offset found in frames and how sure it is, 0 to 100 % */
    g_autofree char *text = g_strdup_printf(
        j->confidence >= 0.3 ? _("Found from the sound: %ld frames (confidence %.0f %%)")
                             : _("Found from the sound: %ld frames, but the confidence is low "
                                 "(%.0f %%): check it on a clear event in both videos"),
        j->offset, 100.0 * j->confidence);
    gtk_label_set_text(self->sync_label, text);
  }
  ad_trial_dialog_update(self);
}

void ad_trial_dialog_show_sync_state(AdTrialDialog *self, gboolean ready)
{
  /* Both videos read and nothing has set the offset yet: say so, and make
   * the way to find it the button to press (an offset left at 0 by
   * mistake gives wrong 3D points; the demo's camera 2 starts 7 frames late). */
  gboolean unsynced = ready && !self->offset_set;
  gboolean by_sound = self->facts[0].has_audio && self->facts[1].has_audio;
  GtkStyleContext *sync_style = gtk_widget_get_style_context(self->sync_button);
  if (unsynced && by_sound)
    gtk_style_context_add_class(sync_style, "suggested-action");
  else
    gtk_style_context_remove_class(sync_style, "suggested-action");
  if (unsynced)
    gtk_label_set_text(self->sync_label,
                       by_sound ? _("Not synchronised yet: press Find from the Sound (both "
                                    "videos have sound), or Mark an Event… in both videos.")
                                : _("Not synchronised yet: Mark an Event… in both videos, or "
                                    "type camera 2's offset."));
}

void ad_trial_dialog_sync_from_sound(AdTrialDialog *self)
{
  g_return_if_fail(AD_IS_TRIAL_DIALOG(self));
  if (!self->have[0] || !self->have[1] || self->busy)
    return;
  SyncJob *j = g_new0(SyncJob, 1);
  j->a = g_strdup(self->path[0]);
  j->b = g_strdup(self->path[1]);
  j->rate = self->facts[0].rate_hz;
  self->busy = TRUE;
  gtk_label_set_text(self->sync_label, _("Listening to both sound tracks…"));
  GTask *task = g_task_new(self, self->cancel, on_synced, NULL);
  g_task_set_task_data(task, j, sync_job_free);
  g_task_run_in_thread(task, sync_thread);
  g_object_unref(task);
  ad_trial_dialog_update(self);
}

/* ---- sync by marking one event in both views ------------------------ */

static void on_event_response(GtkDialog *d, int response, AdTrialDialog *self)
{
  if (response == GTK_RESPONSE_ACCEPT) {
    int off = ad_sync_event_dialog_get_offset(AD_SYNC_EVENT_DIALOG(d));
    self->offset_set = TRUE; /* also when the event gives the 0 shown */
    gtk_spin_button_set_value(self->offset_spin, off);
    ad_trial_dialog_update(self);
    /* Translators: the offset in frames taken from the event marked */
    g_autofree char *text = g_strdup_printf(
        _("Offset %d frames, from the event marked in both views."), off);
    gtk_label_set_text(self->sync_label, text);
  }
  gtk_widget_destroy(GTK_WIDGET(d));
}

GtkWidget *ad_trial_dialog_mark_event(AdTrialDialog *self)
{
  g_return_val_if_fail(AD_IS_TRIAL_DIALOG(self), NULL);
  if (!(self->have[0] && self->have[1]))
    return NULL;
  GtkWidget *d = ad_sync_event_dialog_new(GTK_WINDOW(self), self->path[0], self->path[1],
                                          gtk_spin_button_get_value_as_int(self->first_spin),
                                          gtk_spin_button_get_value_as_int(self->offset_spin));
  g_signal_connect_object(d, "response", G_CALLBACK(on_event_response), self, 0);
  gtk_window_set_default_size(GTK_WINDOW(d), 980, 560);
  gtk_widget_show(d);
  return d;
}

/* ---- drag and drop ---------------------------------------------------- */

int ad_trial_dialog_drop_uris(AdTrialDialog *self, int camera, const char *const *uris)
{
  g_return_val_if_fail(AD_IS_TRIAL_DIALOG(self) && camera >= 0 && camera < N_CAMS, 0);
  /* One file: the camera it was dropped on; two: camera 1 and camera 2
   * in the order dropped. Only local files. */
  g_autoptr(GPtrArray) files = g_ptr_array_new_with_free_func(g_free);
  for (int i = 0; uris && uris[i] && files->len < N_CAMS; i++) {
    char *f = g_filename_from_uri(uris[i], NULL, NULL);
    if (f)
      g_ptr_array_add(files, f);
  }
  if (files->len == 1)
    ad_trial_dialog_set_video(self, camera, files->pdata[0]);
  else
    for (guint c = 0; c < files->len; c++)
      ad_trial_dialog_set_video(self, (int)c, files->pdata[c]);
  if (files->len == 0)
    gtk_label_set_text(self->status_label, _("Only video files on this computer can be dropped."));
  return (int)files->len;
}

void ad_trial_dialog_on_drag_data(GtkWidget *w, GdkDragContext *ctx, int x, int y,
                                  GtkSelectionData *data, guint info, guint time,
                                  AdTrialDialog *self)
{
  g_auto(GStrv) uris = gtk_selection_data_get_uris(data);
  int c = GPOINTER_TO_INT(g_object_get_data(G_OBJECT(w), "ad-camera"));
  int n = uris ? ad_trial_dialog_drop_uris(self, c, (const char *const *)uris) : 0;
  gtk_drag_finish(ctx, n > 0, FALSE, time);
}
