/* ad-video-view-rescale.c — the video view's frame shown, reduced again to
 * the view's scale in a worker once a zoom or a resize has settled
 * (RESCALE_DELAY_MS), so that drawing it zoomed out copies a small surface
 * instead of scaling the full frame on the main thread. Part of the video
 * view (ad-video-view.h); its frames are read in ad-video-view-frames.c. */
#include "config.h"

#include "ad-video-view-private.h"

typedef struct {
  cairo_surface_t *full, *out; /* full NULL: read reduced from the source */
  AdFrameSource *source;
  long index;
  double scale;
  guint generation;
} RescaleJob;

static void rescale_job_free(gpointer p)
{
  RescaleJob *j = p;
  if (j->full)
    cairo_surface_destroy(j->full);
  ad_frame_source_unref(j->source);
  if (j->out)
    cairo_surface_destroy(j->out);
  g_free(j);
}

static void rescale_thread(GTask *task, gpointer object, gpointer data, GCancellable *cancel)
{
  RescaleJob *j = data;
  j->out = j->full ? ad_video_view_scale_down(j->full, j->scale)
                   : ad_video_view_read_reduced(j->source, j->index, j->scale, NULL);
  g_task_return_boolean(task, TRUE);
}

static void on_rescaled(GObject *object, GAsyncResult *result, gpointer user_data)
{
  AdVideoView *self = AD_VIDEO_VIEW(object);
  RescaleJob *j = g_task_get_task_data(G_TASK(result));
  /* Only if nothing changed meanwhile: same source, frame and zoom. */
  if (j->generation != self->generation || !j->out || (j->full && self->frame != j->full) ||
      self->shown != j->index || self->scale != j->scale ||
      (self->scaled && self->scaled_scale == self->scale))
    return;
  g_clear_pointer(&self->scaled, cairo_surface_destroy);
  /* the job's reference too: the job may be freed in the worker's thread,
   * and the last reference of a surface sent to the X server must be
   * dropped on this one (ad-video-view-upload.c) */
  self->scaled = g_steal_pointer(&j->out);
  self->scaled_scale = j->scale;
  ad_video_view_keep(self, j->index, self->frame, self->scaled, j->scale);
  gtk_widget_queue_draw(GTK_WIDGET(self));
  ad_video_view_upload_later(self);
}

static gboolean rescale_now(gpointer data)
{
  AdVideoView *self = data;
  self->rescale_id = 0;
  if (self->shown < 0 || !self->source || self->scale >= 1.0 ||
      (self->scaled && self->scaled_scale == self->scale) ||
      (!self->frame && !ad_frame_source_can_scale(self->source)))
    return G_SOURCE_REMOVE;
  RescaleJob *j = g_new0(RescaleJob, 1);
  j->full = self->frame ? cairo_surface_reference(self->frame) : NULL;
  j->source = ad_frame_source_ref(self->source);
  j->index = self->shown;
  j->scale = self->scale;
  j->generation = self->generation;
  GTask *task = g_task_new(self, NULL, on_rescaled, NULL);
  g_task_set_task_data(task, j, rescale_job_free);
  g_task_run_in_thread(task, rescale_thread);
  g_object_unref(task);
  return G_SOURCE_REMOVE;
}

void ad_video_view_rescale_later(AdVideoView *self)
{
  if (self->rescale_id)
    g_source_remove(self->rescale_id);
  self->rescale_id = g_timeout_add(RESCALE_DELAY_MS, rescale_now, self);
}
