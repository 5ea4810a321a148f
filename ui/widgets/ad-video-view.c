/* ad-video-view.c — one camera's frame with zoom, pan, loupe and overlays
 * (see the header for the coordinate convention and usage): the type, the
 * view transform, the overlays and the input. Frames are read in
 * ad-video-view-frames.c, painted in ad-video-view-draw.c. */
#include "config.h"

#include "ad-video-view-private.h"

#include <glib/gi18n.h>
#include <math.h>

G_DEFINE_FINAL_TYPE(AdVideoView, ad_video_view, GTK_TYPE_DRAWING_AREA)

guint ad_video_view_signals[N_SIGNALS];

/* ---- coordinates -------------------------------------------------------- */

void ad_video_view_widget_to_image(AdVideoView *self, double x, double y, double *u_px,
                                   double *v_px)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  *u_px = (x - self->ox) / self->scale;
  *v_px = (y - self->oy) / self->scale;
}

void ad_video_view_image_to_widget(AdVideoView *self, double u_px, double v_px, double *x,
                                   double *y)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  *x = self->ox + u_px * self->scale;
  *y = self->oy + v_px * self->scale;
}

double ad_video_view_fit_scale(AdVideoView *self)
{
  if (!self->source)
    return 1.0;
  double w = gtk_widget_get_allocated_width(GTK_WIDGET(self));
  double h = gtk_widget_get_allocated_height(GTK_WIDGET(self));
  double s = MIN(w / ad_frame_source_get_width(self->source),
                 h / ad_frame_source_get_height(self->source));
  return s > 0 ? s : 1.0;
}

void ad_video_view_fit(AdVideoView *self)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  self->fitted = TRUE;
  self->scale = ad_video_view_fit_scale(self);
  if (self->source) {
    self->ox = (gtk_widget_get_allocated_width(GTK_WIDGET(self)) -
                self->scale * ad_frame_source_get_width(self->source)) / 2.0;
    self->oy = (gtk_widget_get_allocated_height(GTK_WIDGET(self)) -
                self->scale * ad_frame_source_get_height(self->source)) / 2.0;
  }
  ad_video_view_rescale_later(self);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

double ad_video_view_get_scale(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), 1.0);
  return self->scale;
}

void ad_video_view_zoom_at(AdVideoView *self, double factor, double u_px, double v_px)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self) && factor > 0);
  double x, y;
  ad_video_view_image_to_widget(self, u_px, v_px, &x, &y);
  double s = CLAMP(self->scale * factor, 0.5 * ad_video_view_fit_scale(self), MAX_SCALE);
  self->scale = s;
  self->ox = x - u_px * s;
  self->oy = y - v_px * s;
  self->fitted = FALSE;
  ad_video_view_rescale_later(self);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

/* ---- overlays ----------------------------------------------------------- */

static void point_clear(gpointer p)
{
  g_free(((ViewPoint *)p)->label);
}

static void line_clear(gpointer p)
{
  g_free(((ViewLine *)p)->uv);
}

void ad_video_view_clear_overlays(AdVideoView *self)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  g_array_set_size(self->points, 0);
  g_array_set_size(self->lines, 0);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

gboolean ad_video_view_get_label_box(AdVideoView *self, guint i, double box[4])
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), FALSE);
  if (i >= self->points->len)
    return FALSE;
  const ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
  memcpy(box, p->box, sizeof p->box);
  return p->label && p->box[2] > p->box[0];
}

guint ad_video_view_add_point(AdVideoView *self, double u_px, double v_px, AdMarkState state,
                              const char *label, gboolean highlight)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), 0);
  ViewPoint p = {u_px, v_px, state, g_strdup(label), highlight, {0, 0, 0, 0}, FALSE};
  g_array_append_val(self->points, p);
  gtk_widget_queue_draw(GTK_WIDGET(self));
  return self->points->len - 1;
}

void ad_video_view_add_polyline(AdVideoView *self, const double *uv, gsize n, AdLineStyle style)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self) && (uv || n == 0));
  if (n < 2)
    return;
  ViewLine l = {g_memdup2(uv, n * 2 * sizeof *uv), n, style};
  g_array_append_val(self->lines, l);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

int ad_video_view_find_point(AdVideoView *self, double u_px, double v_px, double radius)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), -1);
  int best = -1;
  double best_d = radius;
  for (guint i = 0; i < self->points->len; i++) {
    const ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    if (p->state == AD_MARK_PREDICTED)
      continue;
    double d = hypot(p->u - u_px, p->v - v_px) * self->scale;
    if (d <= best_d) {
      best_d = d;
      best = (int)i;
    }
  }
  return best;
}

/* ---- input -------------------------------------------------------------- */

static gboolean ad_video_view_scroll(GtkWidget *widget, GdkEventScroll *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  double factor = 1.0;
  if (e->direction == GDK_SCROLL_UP)
    factor = ZOOM_STEP;
  else if (e->direction == GDK_SCROLL_DOWN)
    factor = 1.0 / ZOOM_STEP;
  else if (e->direction == GDK_SCROLL_SMOOTH)
    factor = pow(ZOOM_STEP, -e->delta_y);
  if (factor == 1.0 || !self->source)
    return FALSE;
  double u, v;
  ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
  ad_video_view_zoom_at(self, factor, u, v);
  return TRUE;
}

static gboolean ad_video_view_button_press(GtkWidget *widget, GdkEventButton *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  if (e->type != GDK_BUTTON_PRESS)
    return FALSE;
  gtk_widget_grab_focus(widget);
  self->press_x = e->x;
  self->press_y = e->y;
  self->pan_ox = self->ox;
  self->pan_oy = self->oy;
  self->press_button = e->button;
  self->press_state = e->state & gtk_accelerator_get_default_mod_mask();
  if (e->button == GDK_BUTTON_MIDDLE || (e->button == GDK_BUTTON_PRIMARY && self->space_down)) {
    self->drag = DRAG_PAN;
    gtk_widget_queue_draw(widget);
    return TRUE;
  }
  if (e->button != GDK_BUTTON_PRIMARY && e->button != GDK_BUTTON_SECONDARY)
    return FALSE;
  double u, v;
  ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
  gboolean taken = FALSE;
  if (e->button == GDK_BUTTON_PRIMARY)
    g_signal_emit(self, ad_video_view_signals[SIG_PRESSED], 0, u, v, e->button, self->press_state, &taken);
  self->drag = taken ? DRAG_POINT : DRAG_CLICK;
  return TRUE;
}

static gboolean ad_video_view_motion(GtkWidget *widget, GdkEventMotion *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  self->px = e->x;
  self->py = e->y;
  self->pointer_in = TRUE;
  if (self->drag == DRAG_CLICK &&
      hypot(e->x - self->press_x, e->y - self->press_y) > CLICK_SLOP_PX)
    self->drag = DRAG_PAN; /* dragging the picture moves it */
  if (self->drag == DRAG_PAN) {
    self->ox = self->pan_ox + e->x - self->press_x;
    self->oy = self->pan_oy + e->y - self->press_y;
    self->fitted = FALSE;
  } else if (self->drag == DRAG_POINT) {
    double u, v;
    ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
    g_signal_emit(self, ad_video_view_signals[SIG_DRAGGED], 0, u, v);
  }
  gtk_widget_queue_draw(widget);
  return FALSE;
}

static gboolean ad_video_view_button_release(GtkWidget *widget, GdkEventButton *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  if (e->button != self->press_button)
    return FALSE;
  double u, v;
  ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
  DragMode was = self->drag;
  self->drag = DRAG_NONE;
  if (was == DRAG_POINT)
    g_signal_emit(self, ad_video_view_signals[SIG_RELEASED], 0, u, v);
  else if (was == DRAG_CLICK && self->source)
    g_signal_emit(self, ad_video_view_signals[SIG_CLICKED], 0, u, v, e->button, self->press_state);
  gtk_widget_queue_draw(widget);
  return was != DRAG_NONE;
}

static gboolean ad_video_view_crossing(GtkWidget *widget, GdkEventCrossing *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  self->pointer_in = e->type == GDK_ENTER_NOTIFY;
  self->px = e->x;
  self->py = e->y;
  gtk_widget_queue_draw(widget);
  return FALSE;
}

static gboolean ad_video_view_key_press(GtkWidget *widget, GdkEventKey *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  GdkModifierType mods = e->state & gtk_accelerator_get_default_mod_mask();
  if (e->keyval == GDK_KEY_space && !mods) {
    self->space_down = TRUE;
    return TRUE;
  }
  if (mods == GDK_CONTROL_MASK && (e->keyval == GDK_KEY_0 || e->keyval == GDK_KEY_KP_0)) {
    ad_video_view_fit(self);
    return TRUE;
  }
  if (self->source && (e->keyval == GDK_KEY_plus || e->keyval == GDK_KEY_equal ||
                       e->keyval == GDK_KEY_minus || e->keyval == GDK_KEY_KP_Add ||
                       e->keyval == GDK_KEY_KP_Subtract)) {
    gboolean in = e->keyval == GDK_KEY_plus || e->keyval == GDK_KEY_equal ||
                  e->keyval == GDK_KEY_KP_Add;
    double u, v;
    ad_video_view_widget_to_image(self, gtk_widget_get_allocated_width(widget) / 2.0,
                                  gtk_widget_get_allocated_height(widget) / 2.0, &u, &v);
    ad_video_view_zoom_at(self, in ? ZOOM_STEP : 1.0 / ZOOM_STEP, u, v);
    return TRUE;
  }
  return GTK_WIDGET_CLASS(ad_video_view_parent_class)->key_press_event(widget, e);
}

static gboolean ad_video_view_key_release(GtkWidget *widget, GdkEventKey *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  if (e->keyval == GDK_KEY_space) {
    self->space_down = FALSE;
    return TRUE;
  }
  return GTK_WIDGET_CLASS(ad_video_view_parent_class)->key_release_event(widget, e);
}

static void ad_video_view_size_allocate(GtkWidget *widget, GtkAllocation *a)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  GTK_WIDGET_CLASS(ad_video_view_parent_class)->size_allocate(widget, a);
  if (self->fitted)
    ad_video_view_fit(self);
}

static void ad_video_view_dispose(GObject *object)
{
  AdVideoView *self = AD_VIDEO_VIEW(object);
  self->generation++;
  if (self->rescale_id) {
    g_source_remove(self->rescale_id);
    self->rescale_id = 0;
  }
  ad_video_view_upload_stop(self);
  ad_paint_wait_stop(&self->jump_wait);
  g_clear_pointer(&self->source, ad_frame_source_unref);
  g_clear_pointer(&self->frame, cairo_surface_destroy);
  g_clear_pointer(&self->scaled, cairo_surface_destroy);
  ad_video_view_clear_ahead(self);
  G_OBJECT_CLASS(ad_video_view_parent_class)->dispose(object);
}

static void ad_video_view_finalize(GObject *object)
{
  AdVideoView *self = AD_VIDEO_VIEW(object);
  g_free(self->error);
  g_array_unref(self->points);
  g_array_unref(self->lines);
  G_OBJECT_CLASS(ad_video_view_parent_class)->finalize(object);
}

static void ad_video_view_class_init(AdVideoViewClass *klass)
{
  GObjectClass *oc = G_OBJECT_CLASS(klass);
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  oc->dispose = ad_video_view_dispose;
  oc->finalize = ad_video_view_finalize;
  wc->draw = ad_video_view_draw_cb;
  wc->scroll_event = ad_video_view_scroll;
  wc->button_press_event = ad_video_view_button_press;
  wc->button_release_event = ad_video_view_button_release;
  wc->motion_notify_event = ad_video_view_motion;
  wc->enter_notify_event = ad_video_view_crossing;
  wc->leave_notify_event = ad_video_view_crossing;
  wc->key_press_event = ad_video_view_key_press;
  wc->key_release_event = ad_video_view_key_release;
  wc->size_allocate = ad_video_view_size_allocate;
  /* (u_px, v_px, button, modifiers): a click that did not drag. */
  ad_video_view_signals[SIG_CLICKED] =
      g_signal_new("image-clicked", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL, NULL,
                   NULL, G_TYPE_NONE, 4, G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_UINT,
                   GDK_TYPE_MODIFIER_TYPE);
  /* (u_px, v_px, button, modifiers) → TRUE to drag what is there. */
  ad_video_view_signals[SIG_PRESSED] = g_signal_new("image-pressed", G_TYPE_FROM_CLASS(klass),
                                      G_SIGNAL_RUN_LAST, 0, g_signal_accumulator_true_handled,
                                      NULL, NULL, G_TYPE_BOOLEAN, 4, G_TYPE_DOUBLE,
                                      G_TYPE_DOUBLE, G_TYPE_UINT, GDK_TYPE_MODIFIER_TYPE);
  ad_video_view_signals[SIG_DRAGGED] = g_signal_new("image-dragged", G_TYPE_FROM_CLASS(klass),
                                      G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE, 2,
                                      G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  ad_video_view_signals[SIG_RELEASED] = g_signal_new("image-released", G_TYPE_FROM_CLASS(klass),
                                       G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE, 2,
                                       G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  /* (frame index): the frame asked for is on the screen. */
  ad_video_view_signals[SIG_FRAME_SHOWN] = g_signal_new("frame-shown", G_TYPE_FROM_CLASS(klass),
                                          G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE,
                                          1, G_TYPE_INT64);
  gtk_widget_class_set_css_name(wc, "ad-video-view");
}

static void ad_video_view_init(AdVideoView *self)
{
  self->shown = self->wanted = -1;
  for (int k = 0; k < KEPT_SLOTS; k++)
    self->kept[k].index = -1;
  self->direction = 1;
  self->scale = 1.0;
  self->fitted = TRUE;
  self->loupe_on = TRUE;
  self->points = g_array_new(FALSE, FALSE, sizeof(ViewPoint));
  g_array_set_clear_func(self->points, point_clear);
  self->lines = g_array_new(FALSE, FALSE, sizeof(ViewLine));
  g_array_set_clear_func(self->lines, line_clear);
  gtk_widget_set_can_focus(GTK_WIDGET(self), TRUE);
  gtk_widget_add_events(GTK_WIDGET(self), GDK_BUTTON_PRESS_MASK | GDK_BUTTON_RELEASE_MASK |
                                              GDK_POINTER_MOTION_MASK | GDK_SCROLL_MASK |
                                              GDK_ENTER_NOTIFY_MASK | GDK_LEAVE_NOTIFY_MASK |
                                              GDK_KEY_PRESS_MASK | GDK_KEY_RELEASE_MASK);
  gtk_widget_set_size_request(GTK_WIDGET(self), 160, 120);
}

GtkWidget *ad_video_view_new(void)
{
  return g_object_new(AD_TYPE_VIDEO_VIEW, NULL);
}
