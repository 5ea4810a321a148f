/* ad-digitiser-tracking.c — the Digitiser screen's side of a tracking run
 * (T / Shift+T): seeds the job from the current frame, stores and shows
 * each chunk the worker hands back (one undo step for the whole run),
 * the progress bar, cancelling, and the closing message with the counts.
 * The run itself (trackers over the frames) is ad-digitiser-track.c; the
 * other actions of the screen are in ad-digitiser-actions.c.
 */
#include "config.h"

#include "ad-digitiser-private.h"
#include "ad-digitiser-track.h"

#include <glib/gi18n.h>
#include <stdlib.h>

static gboolean on_chunk(const AdDigEdit *edits, gsize n, int reached, gpointer user)
{
  AdDigitiserScreen *self = user;
  if (!self->model)
    return FALSE;
  if (!ad_dig_apply(self, edits, n))
    return FALSE;
  for (gsize i = 0; i < n; i++)
    self->uncertain_points += edits[i].cell.state == AD_DIG_UNCERTAIN;
  int done = abs(reached - self->track_from) + 1;
  int total = self->track_direction > 0 ? self->n_frames - self->track_from : self->track_from + 1;
  gtk_progress_bar_set_fraction(self->progress, CLAMP((double)done / MAX(1, total), 0.0, 1.0));
  /* Translators: progress of a tracking run; the frame is counted from 1. */
  g_autofree char *t = g_strdup_printf(_("Tracking: saved up to frame %d"), reached + 1);
  gtk_progress_bar_set_text(self->progress, t);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->progress)), t);
  ad_dig_show_frame(self, reached);
  return TRUE;
}

static void on_track_done(GObject *source, GAsyncResult *res, gpointer user)
{
  (void)source;
  AdDigitiserScreen *self = user;
  GError *error = NULL;
  int reached = (int)g_task_propagate_int(G_TASK(res), &error);
  g_clear_object(&self->track_cancel);
  if (self->model)
    ad_digitiser_model_end_step(self->model);
  gtk_revealer_set_reveal_child(self->progress_revealer, FALSE);
  if (error && !g_error_matches(error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
    ad_dig_message(self, GTK_MESSAGE_ERROR, error->message);
  else if (self->model) {
    g_autoptr(GArray) r = ad_digitiser_model_review_frames(self->model);
    /* The same count as the header's "N points saved" (measured points
     * of both cameras in the store: clicked, tracked, accepted, hidden);
     * the positions left for review are stored too but counted apart. */
    gsize total = ad_digitiser_model_n_stored(self->model);
    int added = (int)total - (int)self->stored_before;
    g_autofree char *t = NULL;
    /* Translators: the end of a tracking run: measured points the trial now
     * has in the store (the header's count), how many this run added, the
     * positions it left for review, then the trial's frames to review. */
    if (error)
      t = g_strdup_printf(g_dngettext(GETTEXT_PACKAGE,
                                      "Tracking cancelled: %zu point saved in all "
                                      "(%d by this run), %d positions left for review; "
                                      "frames to review: %u.",
                                      "Tracking cancelled: %zu points saved in all "
                                      "(%d by this run), %d positions left for review; "
                                      "frames to review: %u.",
                                      (gulong)total),
                          (size_t)total, added, self->uncertain_points, r->len);
    else
      t = g_strdup_printf(g_dngettext(GETTEXT_PACKAGE,
                                      "Tracking finished: %zu point saved in all "
                                      "(%d by this run), %d positions left for review; "
                                      "frames to review: %u.",
                                      "Tracking finished: %zu points saved in all "
                                      "(%d by this run), %d positions left for review; "
                                      "frames to review: %u.",
                                      (gulong)total),
                          (size_t)total, added, self->uncertain_points, r->len);
    ad_dig_message(self, GTK_MESSAGE_INFO, t);
    if (reached >= 0)
      ad_dig_show_frame(self, reached);
  }
  g_clear_error(&error);
  ad_dig_refresh(self);
  g_object_unref(self);
}

void ad_dig_track(AdDigitiserScreen *self, int direction)
{
  if (!self->model || self->track_cancel)
    return;
  const char *paths[AD_DIG_N_CAMS] = {self->video_path[0], self->video_path[1]};
  AdDigTrackJob *job = ad_dig_track_job_new(self->model, paths, self->sync_offset, self->frame,
                                            direction, NULL);
  ad_dig_track_job_set_markers(job, (const char *const *)self->labels, &self->protocol);
  if (self->calibrated)
    ad_dig_track_job_set_cameras(job, self->cams);
  if (ad_dig_track_job_n_seeded(job) == 0) {
    ad_dig_track_job_free(job);
    ad_dig_message(self, GTK_MESSAGE_INFO,
                   _("No marker has a position in this frame: place them first, then track."));
    return;
  }
  ad_dig_message(self, GTK_MESSAGE_INFO, NULL);
  self->track_cancel = g_cancellable_new();
  self->track_from = self->frame;
  self->track_direction = direction;
  self->stored_before = ad_digitiser_model_n_stored(self->model);
  self->uncertain_points = 0;
  ad_digitiser_model_begin_step(self->model);
  gtk_progress_bar_set_fraction(self->progress, 0);
  gtk_progress_bar_set_text(self->progress, direction > 0 ? _("Tracking forward…")
                                                          : _("Tracking backward…"));
  gtk_revealer_set_reveal_child(self->progress_revealer, TRUE);
  ad_dig_refresh(self);
  ad_dig_track_run_async(job, on_chunk, self, self->track_cancel, on_track_done,
                         g_object_ref(self));
}

void ad_dig_cancel_tracking(AdDigitiserScreen *self, gboolean wait)
{
  if (!self->track_cancel)
    return;
  g_cancellable_cancel(self->track_cancel);
  /* The worker hands its last chunk to this thread: iterate until done. */
  while (wait && self->track_cancel)
    g_main_context_iteration(NULL, TRUE);
}
