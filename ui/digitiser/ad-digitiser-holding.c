/* ad-digitiser-holding.c — the Digitiser screen's side of a hold (H, and
 * Enter's still run): the worker reads the frames (ad-digitiser-hold.c)
 * while the window keeps drawing; a progress bar, Escape cancels (nothing
 * carried), and the edits are applied on this thread, stored at once, as
 * one undo step with the Enter's accepted point. The run shares the
 * tracking's "busy" state (track_cancel): the other edits wait for it.
 */
#include "config.h"

#include "ad-digitiser-hold.h"
#include "ad-digitiser-private.h"

#include <glib/gi18n.h>

typedef struct {
  AdDigitiserScreen *self; /* a reference */
  AdDigitiserModel *model; /* the trial the job was made for */
  AdDigHoldJob *job;       /* owned by the task: its progress only */
  guint timer;
} Hold;

static gboolean on_progress(gpointer data)
{
  Hold *h = data;
  gtk_progress_bar_set_fraction(h->self->progress, ad_dig_hold_job_progress(h->job));
  return G_SOURCE_CONTINUE;
}

static void on_hold_done(GObject *source, GAsyncResult *res, gpointer data)
{
  (void)source;
  Hold *h = data;
  AdDigitiserScreen *self = h->self;
  GError *error = NULL;
  g_autofree char *warning = NULL;
  GArray *edits = ad_dig_hold_run_finish(res, &warning, &error);
  g_source_remove(h->timer);
  g_clear_object(&self->track_cancel);
  gtk_revealer_set_reveal_child(self->progress_revealer, FALSE);
  if (self->model && self->model == h->model) {
    if (edits && edits->len > 0)
      ad_dig_apply(self, (AdDigEdit *)(void *)edits->data, edits->len);
    ad_digitiser_model_end_step(self->model);
  }
  if (error && g_error_matches(error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
    ad_dig_message(self, GTK_MESSAGE_INFO, _("Hold cancelled: no point was carried."));
  else if (error)
    ad_dig_message(self, GTK_MESSAGE_ERROR, error->message);
  else if (warning)
    ad_dig_message(self, GTK_MESSAGE_WARNING, warning);
  if (edits)
    g_array_unref(edits);
  g_clear_error(&error);
  ad_dig_refresh(self);
  g_object_unref(self);
  g_free(h);
}

void ad_dig_hold(AdDigitiserScreen *self, AdDigHoldJob *job, const AdDigEdit *first, gsize n,
                 gboolean next_marker)
{
  if (!self->model || self->track_cancel) {
    ad_dig_hold_job_free(job);
    return;
  }
  if (ad_dig_hold_job_n_markers(job) == 0) {
    /* Nothing to read: the accepted point alone, at once. */
    ad_dig_hold_job_free(job);
    if (n > 0 && ad_dig_apply(self, first, n) && next_marker)
      ad_dig_set_marker(self, self->marker + 1);
    return;
  }
  ad_digitiser_model_begin_step(self->model);
  if (n > 0 && !ad_dig_apply(self, first, n)) {
    ad_digitiser_model_end_step(self->model);
    ad_dig_hold_job_free(job);
    return;
  }
  ad_dig_message(self, GTK_MESSAGE_INFO, NULL);
  self->track_cancel = g_cancellable_new();
  if (n > 0 && next_marker)
    ad_dig_set_marker(self, self->marker + 1);
  Hold *h = g_new0(Hold, 1);
  h->self = g_object_ref(self);
  h->model = self->model;
  h->job = job;
  gtk_progress_bar_set_fraction(self->progress, 0);
  /* Translators: progress of H (Hold Still): the still markers carried over the frames. */
  gtk_progress_bar_set_text(self->progress, _("Holding the still markers…"));
  gtk_revealer_set_reveal_child(self->progress_revealer, TRUE);
  ad_dig_refresh(self);
  h->timer = g_timeout_add(100, on_progress, h);
  ad_dig_hold_run_async(job, self->track_cancel, on_hold_done, h);
}
