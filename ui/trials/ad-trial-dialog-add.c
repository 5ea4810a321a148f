/* ad-trial-dialog-add.c — Add in the Add Trial dialog (ad-trial-dialog.h):
 * the two videos' SHA-256 computed in a GTask, then the cameras ensured
 * and the trial stored with each video's first frame from the offset and
 * the range; "trial-added" tells the trials screen. The cards, facts and
 * range are in ad-trial-dialog.c. */
#include "config.h"

#include "ad-trial-dialog.h"

#include "ad-trial-dialog-private.h"

#include <glib/gi18n.h>

typedef struct {
  char *path[N_CAMS];
  char *sha[N_CAMS];
} HashJob;

static void hash_job_free(gpointer p)
{
  HashJob *j = p;
  for (int c = 0; c < N_CAMS; c++) {
    g_free(j->path[c]);
    g_free(j->sha[c]);
  }
  g_free(j);
}

static void hash_thread(GTask *task, gpointer obj, gpointer data, GCancellable *c)
{
  HashJob *j = data;
  GError *error = NULL;
  for (int k = 0; k < N_CAMS; k++)
    if (!(j->sha[k] = ad_file_sha256(j->path[k], &error))) {
      g_task_return_error(task, error);
      return;
    }
  g_task_return_boolean(task, TRUE);
}

static void on_hashed(GObject *obj, GAsyncResult *res, gpointer user)
{
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(res))))
    return;
  AdTrialDialog *self = AD_TRIAL_DIALOG(obj);
  HashJob *j = g_task_get_task_data(G_TASK(res));
  GError *error = NULL;
  self->busy = FALSE;
  gboolean ok = g_task_propagate_boolean(G_TASK(res), &error);
  /* the frames may have been changed while the files were hashed */
  g_autofree char *cube = ok ? ad_trial_dialog_cube_in_range(self) : NULL;
  if (cube) {
    gtk_label_set_text(self->status_label, cube);
    ad_trial_dialog_update(self);
    return;
  }
  int d = gtk_spin_button_get_value_as_int(self->offset_spin);
  int first = gtk_spin_button_get_value_as_int(self->first_spin);
  int last = gtk_spin_button_get_value_as_int(self->last_spin);
  g_autoptr(AdTrial) t = ad_trial_new();
  t->session_id = self->session_id;
  t->kind = self->kind;
  const char *label = gtk_entry_get_text(self->label_entry);
  t->label = g_strdup(*label ? label : NULL);
  t->frame_rate_hz = self->facts[0].rate_hz;
  t->frame_count = MAX(0, last - first + 1);
  for (int c = 0; ok && c < N_CAMS; c++) {
    gint64 cam = ad_camera_ensure(self->db, self->session_id, c, j->path[c],
                                  self->facts[c].width_px, self->facts[c].height_px, &error);
    ok = cam > 0;
    /* Trial frame 0 is camera 1's `first`, camera 2's `first − d`. */
    if (ok)
      ad_trial_add_video(t, cam, j->path[c], j->sha[c], c == 0 ? first : first - d);
  }
  gint64 id = ok ? ad_trial_add(self->db, t, &error) : 0;
  if (!id) {
    gtk_label_set_text(self->status_label, error ? error->message : "");
    g_clear_error(&error);
    ad_trial_dialog_update(self);
    return;
  }
  g_signal_emit_by_name(self, "trial-added", id);
  gtk_widget_destroy(GTK_WIDGET(self));
}

void ad_trial_dialog_add(AdTrialDialog *self)
{
  g_return_if_fail(AD_IS_TRIAL_DIALOG(self));
  if (!ad_trial_dialog_can_add(self))
    return;
  HashJob *j = g_new0(HashJob, 1);
  for (int c = 0; c < N_CAMS; c++)
    j->path[c] = g_strdup(self->path[c]);
  self->busy = TRUE;
  gtk_label_set_text(self->status_label, _("Computing the videos' SHA-256…"));
  GTask *task = g_task_new(self, self->cancel, on_hashed, NULL);
  g_task_set_task_data(task, j, hash_job_free);
  g_task_run_in_thread(task, hash_thread);
  g_object_unref(task);
  ad_trial_dialog_update(self);
}

gboolean ad_trial_dialog_can_add(AdTrialDialog *self)
{
  g_autofree char *cube = ad_trial_dialog_cube_in_range(self);
  return self->have[0] && self->have[1] && !self->busy && !cube;
}
