/* ad-video-view-frames.c — the video view's frames (ad-video-view.h): each
 * frame read from the AdFrameSource in a GTask worker, converted and
 * reduced to the view's scale there; the newest request wins; the frames
 * after the one shown in the direction of the last step are read ahead,
 * and the frames shown recently are kept, so that a step either way (and
 * back and forth) is only a draw. A source that scales itself (a video:
 * the decoded picture is converted straight to the displayed size) gives
 * only the reduced frame when the view is zoomed out; the full-resolution
 * frame is read when zoomed in, for the loupe, or when asked for
 * (ad_video_view_ensure_full), or in the worker after the frame is shown
 * (the loupe: ad_video_view_request_full). The frames kept are managed in
 * ad-video-view-kept.c; after a zoom, the frame shown is reduced again in
 * ad-video-view-rescale.c; the copies at the view's scale are sent to the
 * display server ahead in ad-video-view-upload.c; a frame is read into a
 * surface by ad-video-view-read.c. */
#include "config.h"

#include "ad-video-view-private.h"

/* ---- frames ------------------------------------------------------------- */

typedef struct {
  AdFrameSource *source;
  long index;
  guint generation;
  double scale;            /* the view's scale when asked: < 1 also makes a scaled copy */
  gboolean ahead;          /* read ahead: kept, not shown */
  gboolean need_full;      /* the full-resolution frame even when the source scales */
  gboolean full_only;      /* the full frame of the frame shown, after its reduced copy */
  cairo_surface_t *full;   /* out: the frame, or NULL (reduced by the source only) */
  cairo_surface_t *scaled; /* out: that copy, or NULL */
} LoadJob;

static void load_job_free(gpointer p)
{
  LoadJob *j = p;
  ad_frame_source_unref(j->source);
  g_clear_pointer(&j->full, cairo_surface_destroy);
  g_clear_pointer(&j->scaled, cairo_surface_destroy);
  g_free(j);
}

static void load_thread(GTask *task, gpointer object, gpointer data, GCancellable *cancel)
{
  LoadJob *j = data;
  GError *error = NULL;
  if (j->full_only) {
    if (!(j->full = ad_video_view_read_full(j->source, j->index, &error)))
      g_task_return_error(task, error);
    else
      g_task_return_boolean(task, TRUE);
    return;
  }
  gboolean direct = j->scale < 1.0 && ad_frame_source_can_scale(j->source);
  if (direct && !(j->scaled = ad_video_view_read_reduced(j->source, j->index, j->scale, &error))) {
    g_task_return_error(task, error);
    return;
  }
  if (!direct || j->need_full) {
    if (!(j->full = ad_video_view_read_full(j->source, j->index, &error))) {
      g_task_return_error(task, error);
      return;
    }
    if (!direct && j->scale < 1.0)
      j->scaled = ad_video_view_scale_down(j->full, j->scale);
  }
  g_task_return_boolean(task, TRUE);
}

static void start_load(AdVideoView *self);
static void on_loaded(GObject *object, GAsyncResult *result, gpointer user_data);

/* Shows `full` (may be NULL: then `scaled` alone) and its copy at `scale`
 * as frame `index`; takes both and keeps them for stepping back. */
static void show_frame(AdVideoView *self, long index, cairo_surface_t *full,
                       cairo_surface_t *scaled, double scale)
{
  ad_video_view_keep(self, index, full, scaled, scale);
  if (self->frame)
    cairo_surface_destroy(self->frame);
  self->frame = full;
  g_clear_pointer(&self->scaled, cairo_surface_destroy);
  self->scaled = scaled;
  self->scaled_scale = scale;
  self->shown = index;
  g_clear_pointer(&self->error, g_free);
  gtk_widget_queue_draw(GTK_WIDGET(self));
  ad_video_view_upload_later(self);
  g_signal_emit(self, ad_video_view_signals[SIG_FRAME_SHOWN], 0, (gint64)index);
}

/* A frame not kept, to show (not ahead), at a reduced scale from a source
 * that scales itself: only its reduced copy is read first, and the full
 * frame the loupe needs comes after it (a random jump shows at once). */
static void run_load(AdVideoView *self, long index, gboolean ahead)
{
  LoadJob *j = g_new0(LoadJob, 1);
  j->source = ad_frame_source_ref(self->source);
  j->index = index;
  j->generation = self->generation;
  j->scale = self->scale;
  j->ahead = ahead;
  j->need_full = ad_video_view_wants_full(self) &&
                 (ahead || self->scale >= 1.0 || !ad_frame_source_can_scale(self->source));
  self->full_pending = !ahead && ad_video_view_wants_full(self) && !j->need_full;
  GTask *task = g_task_new(self, NULL, on_loaded, NULL);
  g_task_set_task_data(task, j, load_job_free);
  if (ahead)
    self->bg_loading = TRUE, self->bg_index = index;
  else
    self->loading = TRUE;
  g_task_run_in_thread(task, load_thread);
  g_object_unref(task);
}

/* After a frame is shown: read the next READ_AHEAD frames in the direction
 * of the last step, one at a time, those not kept at this scale. */
static void read_ahead(AdVideoView *self)
{
  if (self->loading || self->bg_loading || !self->source || self->shown < 0)
    return;
  long n = ad_frame_source_get_n_frames(self->source);
  for (int d = 1; d <= READ_AHEAD; d++) {
    long next = self->shown + (long)self->direction * d;
    if (next < 0 || next >= n)
      return;
    int k = ad_video_view_find_kept(self, next);
    if (k >= 0 && ad_video_view_kept_fits(self, k))
      continue;
    run_load(self, next, TRUE);
    return;
  }
}

static void run_full(AdVideoView *self);

/* After a load: the frame wanted, else the full frame the loupe waits
 * for, else the read-ahead; the last two not before the paint of a frame
 * jumped to (a read-ahead that was in flight at the jump ends here too). */
static void next_job(AdVideoView *self)
{
  if (self->source && self->wanted != self->shown)
    start_load(self);
  else if (ad_paint_wait_pending(&self->jump_wait))
    return; /* after_jump_paint comes back here */
  else if (self->full_pending && !self->frame && self->shown >= 0) {
    if (!self->bg_loading) /* else when the read-ahead running now is done */
      run_full(self);
  }
  else
    read_ahead(self);
}

/* The full frame of the frame shown (its reduced copy is up). */
static void run_full(AdVideoView *self)
{
  LoadJob *j = g_new0(LoadJob, 1);
  j->source = ad_frame_source_ref(self->source);
  j->index = self->shown;
  j->generation = self->generation;
  j->scale = self->scale;
  j->full_only = TRUE;
  GTask *task = g_task_new(self, NULL, on_loaded, NULL);
  g_task_set_task_data(task, j, load_job_free);
  self->bg_loading = TRUE, self->bg_index = -1;
  g_task_run_in_thread(task, load_thread);
  g_object_unref(task);
}

static void after_jump_paint(gpointer data)
{
  next_job(data);
}

/* A frame read and shown (a jump): what comes next (the read-ahead, the
 * loupe's full frame) waits for the window to have painted it, so that it
 * does not take the CPU from the other view's read and the paint (at most
 * JUMP_WAIT_MS, should no paint come); at once when the view is not on the
 * screen. */
static void next_job_after_paint(AdVideoView *self)
{
  if (ad_paint_wait_pending(&self->jump_wait))
    return; /* waiting already */
  if (!ad_paint_wait_start(&self->jump_wait, GTK_WIDGET(self), JUMP_WAIT_MS, after_jump_paint,
                           self))
    next_job(self);
}

static void on_loaded(GObject *object, GAsyncResult *result, gpointer user_data)
{
  AdVideoView *self = AD_VIDEO_VIEW(object);
  LoadJob *j = g_task_get_task_data(G_TASK(result));
  GError *error = NULL;
  gboolean ok = g_task_propagate_boolean(G_TASK(result), &error);
  if (j->generation != self->generation) {
    /* A frame of the previous source: the current one's load runs on. */
    g_clear_error(&error);
    return;
  }
  if (j->ahead || j->full_only)
    self->bg_loading = FALSE;
  else
    self->loading = FALSE;
  if (j->full_only) {
    self->full_pending = FALSE;
    if (ok && j->index == self->shown && !self->frame) {
      self->frame = g_steal_pointer(&j->full);
      int k = ad_video_view_find_kept(self, j->index);
      if (k >= 0 && !self->kept[k].full)
        self->kept[k].full = cairo_surface_reference(self->frame);
      gtk_widget_queue_draw(GTK_WIDGET(self));
    }
    g_clear_error(&error);
    next_job(self);
    return;
  }
  if (j->ahead) {
    if (ok) {
      ad_video_view_keep(self, j->index, j->full, j->scaled, j->scale);
      /* the job's references dropped here: the job may be freed in the
       * worker's thread, and a surface sent to the X server must die on
       * this one (ad-video-view-upload.c) */
      g_clear_pointer(&j->full, cairo_surface_destroy);
      g_clear_pointer(&j->scaled, cairo_surface_destroy);
      ad_video_view_upload_later(self);
    }
    g_clear_error(&error);
    next_job(self);
    return;
  }
  if (ok) {
    show_frame(self, j->index, g_steal_pointer(&j->full), g_steal_pointer(&j->scaled),
               j->scale);
  } else {
    g_free(self->error);
    self->error = g_strdup(error->message);
    self->shown = -1;
    /* the frame before must not stay under the message: it would pass for
     * the frame asked (a damaged frame is named, never shown as another) */
    g_clear_pointer(&self->frame, cairo_surface_destroy);
    g_clear_pointer(&self->scaled, cairo_surface_destroy);
    g_clear_error(&error);
    gtk_widget_queue_draw(GTK_WIDGET(self));
  }
  if (self->source && self->wanted != self->shown && self->wanted != j->index)
    start_load(self);
  else if (ok)
    next_job_after_paint(self);
  else
    read_ahead(self);
}

static void start_load(AdVideoView *self)
{
  if (self->loading || !self->source || self->wanted < 0)
    return;
  int k = ad_video_view_find_kept(self, self->wanted);
  if (k >= 0 && (ad_video_view_kept_fits(self, k) || self->kept[k].full)) {
    /* Kept: shown at once (its copy at the view's scale when it has one). */
    gboolean same = self->kept[k].scaled && self->kept[k].scale == self->scale;
    cairo_surface_t *full = self->kept[k].full;
    show_frame(self, self->wanted, full ? cairo_surface_reference(full) : NULL,
               same ? cairo_surface_reference(self->kept[k].scaled) : NULL,
               same ? self->kept[k].scale : 0.0);
    read_ahead(self);
    return;
  }
  /* Being read ahead: shown when it comes. Else read now, beside a
   * read-ahead or a loupe's full frame still running (a jump does not
   * wait for them). */
  if (self->bg_loading && self->bg_index == self->wanted)
    return;
  run_load(self, self->wanted, FALSE);
}

void ad_video_view_set_source(AdVideoView *self, AdFrameSource *source)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  if (source)
    ad_frame_source_ref(source);
  ad_frame_source_unref(self->source);
  self->source = source;
  self->generation++;
  self->loading = self->bg_loading = FALSE; /* running loads belong to the old generation */
  self->full_pending = FALSE;
  ad_video_view_clear_ahead(self);
  g_clear_pointer(&self->frame, cairo_surface_destroy);
  g_clear_pointer(&self->scaled, cairo_surface_destroy);
  g_clear_pointer(&self->error, g_free);
  self->shown = -1;
  self->wanted = source ? 0 : -1;
  ad_video_view_fit(self);
  start_load(self);
}

AdFrameSource *ad_video_view_get_source(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), NULL);
  return self->source;
}

void ad_video_view_set_frame(AdVideoView *self, long index)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  if (!self->source)
    return;
  self->wanted = CLAMP(index, 0, ad_frame_source_get_n_frames(self->source) - 1);
  long from = self->shown >= 0 ? self->shown : 0;
  if (self->wanted != from)
    self->direction = self->wanted > from ? 1 : -1;
  if (self->wanted != self->shown)
    start_load(self);
}

long ad_video_view_get_frame(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), -1);
  return self->wanted;
}

long ad_video_view_get_shown_frame(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), -1);
  return self->shown;
}

void ad_video_view_request_full(AdVideoView *self)
{
  if (self->frame || self->shown < 0 || !self->source || self->full_pending)
    return;
  self->full_pending = TRUE;
  if (!self->loading && !self->bg_loading)
    run_full(self);
}

void ad_video_view_ensure_full(AdVideoView *self)
{
  if (self->frame || self->shown < 0 || !self->source)
    return;
  cairo_surface_t *s = ad_video_view_read_full(self->source, self->shown, NULL);
  if (!s)
    return;
  self->frame = s;
  int k = ad_video_view_find_kept(self, self->shown);
  if (k >= 0 && !self->kept[k].full)
    self->kept[k].full = cairo_surface_reference(s);
}

cairo_surface_t *ad_video_view_get_frame_surface(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), NULL);
  ad_video_view_ensure_full(self);
  return self->frame;
}

void ad_video_view_set_loupe(AdVideoView *self, gboolean on)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  self->loupe_on = on;
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

