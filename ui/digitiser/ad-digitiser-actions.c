/* ad-digitiser-actions.c — what the technician does on the Digitiser
 * screen: a click places the current marker (snapped to the blob under it)
 * and moves on; Enter accepts the predicted ring or the tracker's position
 * to review, and carries a still marker over the frames it stays put
 * (ad-digitiser-still.c, in a worker: ad-digitiser-holding.c); H carries
 * every marker placed in the frame so; O marks the marker occluded; T / Shift+T track forward /
 * backward in a worker, saving chunk by chunk; Ctrl+Z / Ctrl+Shift+Z undo
 * and redo any of these, a whole tracking run at once; the frame and
 * marker keys of UI.md. Every edit is stored before it is shown
 * (ad_dig_apply → ad_digitiser_model_apply). The tracking run's side of
 * the screen is in ad-digitiser-tracking.c. */
#include "config.h"

#include "ad-digitiser-private.h"
#include "ad-digitiser-hold.h"
#include "ad-digitiser-track.h"

#include "ad-step-screen.h"
#include "armdyn/track.h"

#include <glib/gi18n.h>
#include <math.h>

#define SNAP_SCREEN_PX 2.0 /* screen px a click may miss the ball it is meant for by */

gboolean ad_dig_apply(AdDigitiserScreen *self, const AdDigEdit *edits, gsize n)
{
  GError *error = NULL;
  if (!ad_digitiser_model_apply(self->model, edits, n, &error)) {
    /* Translators: the store refused a point; the reason follows. */
    g_autofree char *t = g_strdup_printf(_("The point was not saved: %s"), error->message);
    ad_dig_message(self, GTK_MESSAGE_ERROR, t);
    g_error_free(error);
    return FALSE;
  }
  ad_dig_refresh_timeline(self);
  ad_step_screen_store_changed(AD_STEP_SCREEN(self));
  return TRUE;
}

/* (u, v) of the current marker moved onto the centre of the clean ball it
 * was clicked on, if any and no other marker's point of this frame lies on
 * it (ad_dig_snap_blob). */
static void snap(AdDigitiserScreen *self, int c, double *u, double *v)
{
  cairo_surface_t *s = ad_video_view_get_frame_surface(self->view[c]);
  long f = ad_video_view_get_shown_frame(self->view[c]);
  if (!s)
    return;
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  AdImage8 *g = self->grey[c];
  if (!g || self->grey_frame[c] != f || g->width != w || g->height != h) {
    ad_image8_free(g);
    g = self->grey[c] = ad_image8_new(w, h, 0);
    if (!g)
      return;
    cairo_surface_flush(s);
    const guint8 *d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    for (int j = 0; j < h; j++) {
      const guint32 *row = (const guint32 *)(const void *)(d + (gsize)j * (gsize)stride);
      for (int i = 0; i < w; i++) {
        guint32 p = row[i];
        g->pixels[(gsize)j * (gsize)w + (gsize)i] = (unsigned char)(
            (77 * ((p >> 16) & 0xff) + 150 * ((p >> 8) & 0xff) + 29 * (p & 0xff) + 128) >> 8);
      }
    }
    self->grey_frame[c] = f;
  }
  double slack = CLAMP(SNAP_SCREEN_PX / ad_video_view_get_scale(self->view[c]), 1.0, 6.0);
  int n = 0;
  g_autofree double *taken = ad_dig_taken_points(self->model, c, self->marker, self->frame, &n);
  ad_dig_snap_blob(g, slack, taken, n, u, v);
}

/* After the current marker was placed in camera c: the next marker once
 * both views have it, else the same marker (to click in the other view,
 * along its epipolar line). */
static void advance(AdDigitiserScreen *self, int c)
{
  const AdDigCell *o = ad_digitiser_model_get(self->model, 1 - c, self->marker, self->frame);
  if (ad_dig_cell_has_position(o) || o->state == AD_DIG_OCCLUDED)
    ad_dig_set_marker(self, self->marker + 1);
  else
    ad_dig_refresh(self);
}

static void on_clicked(AdVideoView *v, double u, double vv, guint button, GdkModifierType state,
                       AdDigitiserScreen *self)
{
  if (!self->model || self->track_cancel)
    return;
  int c = v == self->view[0] ? 0 : 1;
  self->active_camera = c;
  long want = (long)self->frame + self->sync_offset[c];
  AdFrameSource *src = ad_video_view_get_source(v);
  if (!src || want < 0 || want >= ad_frame_source_get_n_frames(src)) {
    /* This camera's video has no picture at this instant (it started later
     * or stopped earlier than the trial's frame): the view shows its nearest
     * frame, which must not be clicked on as this one. */
    /* Translators: a click on a camera view (number) whose video has no
     * picture at the trial's frame (number). */
    g_autofree char *t = g_strdup_printf(_("Camera %d has no picture at frame %d (its video "
                                           "starts later or ends earlier): nothing was placed."),
                                         c + 1, self->frame + 1);
    ad_dig_message(self, GTK_MESSAGE_INFO, t);
    self->click_refused = TRUE;
    return;
  }
  if (ad_video_view_get_shown_frame(v) != want) {
    /* The frame asked for is not on the screen yet: the picture clicked on
     * is another frame (or none), and the snap would measure a picture the
     * technician has not seen. Refused, and said (it used to be dropped
     * without a word). */
    /* Translators: a click on a view whose frame (number) is still being
     * read from the video. */
    g_autofree char *t = g_strdup_printf(_("Frame %d is still being read: nothing was placed. "
                                           "Click again once it is shown."),
                                         self->frame + 1);
    ad_dig_message(self, GTK_MESSAGE_INFO, t);
    self->click_refused = TRUE;
    return;
  }
  if (self->click_refused) { /* that message is answered */
    self->click_refused = FALSE;
    ad_dig_message(self, GTK_MESSAGE_INFO, NULL);
  }
  if (button == GDK_BUTTON_SECONDARY) { /* removes the point clicked on */
    int i = ad_video_view_find_point(v, u, vv, 10.0);
    int k = i >= 0 && (guint)i < self->point_marker[c]->len
                ? g_array_index(self->point_marker[c], int, i)
                : -1;
    if (k >= 0) {
      AdDigEdit e = {c, k, self->frame, {AD_DIG_EMPTY, NAN, NAN}};
      self->marker = k;
      if (ad_dig_apply(self, &e, 1))
        ad_dig_refresh(self);
    }
    return;
  }
  if (button != GDK_BUTTON_PRIMARY)
    return;
  /* Shift+click: exactly where clicked (a partly hidden marker whose
   * neighbour's clean ball the snap would take it onto). */
  if (!(state & GDK_SHIFT_MASK))
    snap(self, c, &u, &vv);
  AdDigEdit e = {c, self->marker, self->frame, {AD_DIG_MANUAL, u, vv}};
  if (ad_dig_apply(self, &e, 1))
    advance(self, c);
}

static gboolean on_enter_view(GtkWidget *w, GdkEvent *ev, AdDigitiserScreen *self)
{
  (void)ev;
  self->active_camera = w == GTK_WIDGET(self->view[0]) ? 0 : 1;
  return FALSE;
}

/* A hold job from the frame shown, the way the technician last moved. */
static AdDigHoldJob *hold_job(AdDigitiserScreen *self)
{
  const char *paths[AD_DIG_N_CAMS] = {self->video_path[0], self->video_path[1]};
  return ad_dig_hold_job_new(self->model, paths, self->sync_offset, self->frame,
                             self->direction);
}

/* Enter: the current marker's position to review, in each camera where it
 * has one, else its ring (prediction), becomes a point. A position to review
 * accepted is also carried over the following frames (the way the
 * technician last moved) while the blob under it stays within 0.5 px —
 * the still run of a marker at rest, reviewed once (ad-digitiser-still.h),
 * read in a worker (ad-digitiser-holding.c). One undo step. */
static void accept(AdDigitiserScreen *self)
{
  GArray *e = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  AdDigHoldJob *job = hold_job(self);
  /* A position to review in either camera: Enter accepts that, and no ring
   * in the other camera (a ring there, from the two frames before, was
   * 4–6 px off the demo's HA2 in camera 1 at frames 188–189). */
  gboolean review = FALSE;
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    review = review ||
             ad_digitiser_model_get(self->model, c, self->marker, self->frame)->state ==
                 AD_DIG_UNCERTAIN;
  for (int c = 0; c < AD_DIG_N_CAMS; c++) {
    const AdDigCell *cell = ad_digitiser_model_get(self->model, c, self->marker, self->frame);
    double u, v;
    AdDigEdit one = {c, self->marker, self->frame, {AD_DIG_EMPTY, NAN, NAN}};
    if (cell->state == AD_DIG_UNCERTAIN) {
      one.cell = (AdDigCell){AD_DIG_TRACKED, cell->u_px, cell->v_px};
      g_array_append_val(e, one);
      ad_dig_hold_job_add(job, self->model, c, self->marker, one.cell.u_px, one.cell.v_px);
    } else if (cell->state == AD_DIG_EMPTY && !review &&
               (ad_dig_predict(self->model, c, self->marker, self->frame, self->direction, &u,
                               &v) ||
                ad_dig_predict(self->model, c, self->marker, self->frame, -self->direction, &u,
                               &v))) {
      one.cell = (AdDigCell){AD_DIG_PREDICTED, u, v};
      g_array_append_val(e, one);
    }
  }
  if (e->len > 0)
    ad_dig_hold(self, job, (AdDigEdit *)(void *)e->data, e->len, TRUE);
  else
    ad_dig_hold_job_free(job);
  g_array_unref(e);
}

/* H (hold): every marker placed in the frame shown (clicked, tracked or
 * accepted), in both cameras, carried over its still run — a static
 * trial's markers clicked once on its first frame and held with one key;
 * on a static trial a clicked one also where it is hidden (on another
 * marker's ball, or off every ball where the arm hides it): the posture
 * is held (in a dynamic trial HA3 moved 1-2 px inside HA1's still ball,
 * so there it is not).
 * One undo step; read in a worker. */
static void hold_still(AdDigitiserScreen *self)
{
  AdDigHoldJob *job = hold_job(self);
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    for (int k = 0; k < self->n_markers; k++) {
      const AdDigCell *cell = ad_digitiser_model_get(self->model, c, k, self->frame);
      if (cell->state == AD_DIG_MANUAL && self->kind == AD_TRIAL_STATIC)
        ad_dig_hold_job_add_by_hand(job, self->model, c, k, cell->u_px, cell->v_px);
      else if (cell->state == AD_DIG_MANUAL || cell->state == AD_DIG_TRACKED ||
               cell->state == AD_DIG_PREDICTED)
        ad_dig_hold_job_add(job, self->model, c, k, cell->u_px, cell->v_px);
    }
  ad_dig_hold(self, job, NULL, 0, FALSE);
}

/* H and the Hold Still button: only on a trial, not while tracking. */
static void on_hold(AdDigitiserScreen *self)
{
  if (self->model && !self->track_cancel)
    hold_still(self);
}

void ad_dig_mark_occluded(AdDigitiserScreen *self)
{
  if (!self->model || self->track_cancel)
    return;
  AdDigEdit e = {self->active_camera, self->marker, self->frame, {AD_DIG_OCCLUDED, NAN, NAN}};
  if (ad_dig_apply(self, &e, 1))
    ad_dig_set_marker(self, self->marker + 1);
}

void ad_dig_undo(AdDigitiserScreen *self, gboolean redo)
{
  if (!self->model || self->track_cancel)
    return;
  GError *error = NULL;
  int frame = self->frame;
  gboolean ok = redo ? ad_digitiser_model_redo(self->model, &frame, &error)
                     : ad_digitiser_model_undo(self->model, &frame, &error);
  if (error) {
    ad_dig_message(self, GTK_MESSAGE_ERROR, error->message);
    g_error_free(error);
    return;
  }
  if (!ok)
    return;
  ad_dig_refresh_timeline(self);
  ad_step_screen_store_changed(AD_STEP_SCREEN(self));
  ad_dig_show_frame(self, frame);
}

void ad_dig_next_review(AdDigitiserScreen *self, int direction)
{
  if (!self->model)
    return;
  g_autoptr(GArray) r = ad_digitiser_model_review_frames(self->model);
  if (r->len == 0)
    return;
  int target = -1;
  for (guint i = 0; i < r->len; i++) {
    int f = g_array_index(r, int, direction > 0 ? i : r->len - 1 - i);
    if ((direction > 0 && f > self->frame) || (direction < 0 && f < self->frame)) {
      target = f;
      break;
    }
  }
  if (target < 0) /* round again */
    target = g_array_index(r, int, direction > 0 ? 0 : r->len - 1);
  /* The first marker to review in that frame becomes the current one. */
  for (int k = 0; k < self->n_markers; k++)
    for (int c = 0; c < AD_DIG_N_CAMS; c++)
      if (ad_digitiser_model_get(self->model, c, k, target)->state == AD_DIG_UNCERTAIN) {
        self->marker = k;
        k = self->n_markers;
        break;
      }
  ad_dig_show_frame(self, target);
  /* U reviews forward, Shift+U backward, also when it went round again to
   * the first (last) frame: Enter then carries the accepted point's still
   * run the way the review goes, not back over the frames just done. */
  int way = direction > 0 ? 1 : -1;
  if (self->direction != way) {
    self->direction = way;
    ad_dig_refresh(self); /* the ring predicted the way the review goes */
  }
}

static void on_cancel_clicked(AdDigitiserScreen *self)
{
  ad_dig_cancel_tracking(self, FALSE);
}

/* ------------------------------------------------------------------- keys */

static void maximise(AdDigitiserScreen *self, int c)
{
  self->maximised = self->maximised == c ? -1 : c;
  for (int k = 0; k < AD_DIG_N_CAMS; k++)
    gtk_widget_set_visible(self->view_box[k], self->maximised < 0 || self->maximised == k);
}

gboolean ad_dig_on_key(GtkWidget *w, GdkEventKey *ev, AdDigitiserScreen *self)
{
  (void)w;
  if (!self->model || !gtk_widget_is_drawable(GTK_WIDGET(self)))
    return FALSE;
  GtkWidget *focus = gtk_window_get_focus(GTK_WINDOW(self->toplevel));
  if (focus && (GTK_IS_ENTRY(focus) || GTK_IS_TEXT_VIEW(focus) || GTK_IS_COMBO_BOX(focus)))
    return FALSE;
  GdkModifierType mods = ev->state & gtk_accelerator_get_default_mod_mask();
  gboolean shift = (mods & GDK_SHIFT_MASK) != 0, ctrl = (mods & GDK_CONTROL_MASK) != 0;
  if (mods & GDK_MOD1_MASK)
    return FALSE; /* Alt+← is Back */
  guint key = gdk_keyval_to_lower(ev->keyval);
  if (ctrl) {
    if (key == GDK_KEY_z) {
      ad_dig_undo(self, shift);
      return TRUE;
    }
    if (key == GDK_KEY_1 || key == GDK_KEY_2) {
      maximise(self, key == GDK_KEY_1 ? 0 : 1);
      return TRUE;
    }
    return FALSE;
  }
  switch (key) {
  case GDK_KEY_Left:
  case GDK_KEY_Right: {
    int step = (shift ? 10 : 1) * (key == GDK_KEY_Left ? -1 : 1);
    ad_dig_show_frame(self, self->frame + step);
    return TRUE;
  }
  case GDK_KEY_Home:
    ad_dig_show_frame(self, 0);
    return TRUE;
  case GDK_KEY_End:
    ad_dig_show_frame(self, self->n_frames - 1);
    return TRUE;
  case GDK_KEY_Tab:
  case GDK_KEY_ISO_Left_Tab:
    ad_dig_set_marker(self, self->marker + (shift || key == GDK_KEY_ISO_Left_Tab ? -1 : 1));
    return TRUE;
  case GDK_KEY_Return:
  case GDK_KEY_KP_Enter:
    if (!self->track_cancel)
      accept(self);
    return TRUE;
  case GDK_KEY_h:
    on_hold(self);
    return TRUE;
  case GDK_KEY_t:
    ad_dig_track(self, shift ? -1 : 1);
    return TRUE;
  case GDK_KEY_o:
    ad_dig_mark_occluded(self);
    return TRUE;
  case GDK_KEY_u:
    ad_dig_next_review(self, shift ? -1 : 1);
    return TRUE;
  case GDK_KEY_p:
    gtk_toggle_button_set_active(self->play, !gtk_toggle_button_get_active(self->play));
    return TRUE;
  case GDK_KEY_Escape:
    if (self->track_cancel) {
      ad_dig_cancel_tracking(self, FALSE);
      return TRUE;
    }
    return FALSE;
  default:
    return FALSE;
  }
}

static void on_track_fwd(AdDigitiserScreen *self)
{
  ad_dig_track(self, 1);
}

static void on_track_back(AdDigitiserScreen *self)
{
  ad_dig_track(self, -1);
}

static void on_undo(AdDigitiserScreen *self)
{
  ad_dig_undo(self, FALSE);
}

static void on_redo(AdDigitiserScreen *self)
{
  ad_dig_undo(self, TRUE);
}

static void on_review(AdDigitiserScreen *self)
{
  ad_dig_next_review(self, 1);
}

void ad_dig_actions_connect(AdDigitiserScreen *self)
{
  for (int c = 0; c < AD_DIG_N_CAMS; c++) {
    g_signal_connect(self->view[c], "image-clicked", G_CALLBACK(on_clicked), self);
    g_signal_connect(self->view[c], "enter-notify-event", G_CALLBACK(on_enter_view), self);
  }
  g_signal_connect_swapped(self->track_fwd_button, "clicked", G_CALLBACK(on_track_fwd), self);
  g_signal_connect_swapped(self->track_back_button, "clicked", G_CALLBACK(on_track_back), self);
  g_signal_connect_swapped(self->undo_button, "clicked", G_CALLBACK(on_undo), self);
  g_signal_connect_swapped(self->redo_button, "clicked", G_CALLBACK(on_redo), self);
  g_signal_connect_swapped(self->hold_button, "clicked", G_CALLBACK(on_hold), self);
  g_signal_connect_swapped(self->occluded_button, "clicked", G_CALLBACK(ad_dig_mark_occluded),
                           self);
  g_signal_connect_swapped(self->review_button, "clicked", G_CALLBACK(on_review), self);
  g_signal_connect_swapped(self->cancel_button, "clicked", G_CALLBACK(on_cancel_clicked), self);
}
