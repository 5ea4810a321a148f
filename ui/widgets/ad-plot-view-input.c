/* ad-plot-view-input.c — the plot widget's mouse and keyboard (see
 * ad-plot-view.h): a click on a legend entry toggles its series, a click or
 * a drag in the plot area moves the time cursor there, ←/→ step it by one
 * sample (Shift: ten), 1…9 toggle the first nine series. Everything goes
 * through the widget's own setters, so the property and signal are the
 * same as from code. */
#include "config.h"

#include "ad-plot-view-private.h"

#include <math.h>

static gboolean in_area(const AdPlotLayout *l, double x, double y)
{
  return x >= l->area_x && x <= l->area_x + l->area_w && y >= l->area_y &&
         y <= l->area_y + l->area_h;
}

static gboolean on_button_press(GtkWidget *w, GdkEventButton *ev)
{
  AdPlotView *self = AD_PLOT_VIEW(w);
  if (ev->button != GDK_BUTTON_PRIMARY || ev->type != GDK_BUTTON_PRESS)
    return FALSE;
  gtk_widget_grab_focus(w);
  if (self->workspace)
    return FALSE;
  int hit = ad_plot_layout_legend_hit(&self->layout, ev->x, ev->y);
  if (hit >= 0) {
    ad_plot_view_set_series_visible(self, (guint)hit,
                                    !ad_plot_view_get_series_visible(self, (guint)hit));
    return TRUE;
  }
  if (in_area(&self->layout, ev->x, ev->y)) {
    self->dragging = TRUE;
    ad_plot_view_set_cursor_time(self, ad_plot_layout_time_at(&self->layout, ev->x));
    return TRUE;
  }
  return FALSE;
}

static gboolean on_motion(GtkWidget *w, GdkEventMotion *ev)
{
  AdPlotView *self = AD_PLOT_VIEW(w);
  if (!self->dragging || !(ev->state & GDK_BUTTON1_MASK))
    return FALSE;
  ad_plot_view_set_cursor_time(self, ad_plot_layout_time_at(&self->layout, ev->x));
  return TRUE;
}

static gboolean on_button_release(GtkWidget *w, GdkEventButton *ev)
{
  AD_PLOT_VIEW(w)->dragging = FALSE;
  return FALSE;
}

/* ←/→ move the cursor by one sample of the first series, Shift by ten;
 * 1…9 toggle the first nine series (the legend's clicks, by keyboard). */
static gboolean on_key_press(GtkWidget *w, GdkEventKey *ev)
{
  AdPlotView *self = AD_PLOT_VIEW(w);
  if (ev->keyval >= GDK_KEY_1 && ev->keyval <= GDK_KEY_9 && !self->workspace) {
    guint i = ev->keyval - GDK_KEY_1;
    if (i < self->series->len)
      ad_plot_view_set_series_visible(self, i, !ad_plot_view_get_series_visible(self, i));
    return i < self->series->len;
  }
  int dir = ev->keyval == GDK_KEY_Left ? -1 : ev->keyval == GDK_KEY_Right ? 1 : 0;
  if (!dir || self->series->len == 0)
    return FALSE;
  const Series *s = g_ptr_array_index(self->series, 0);
  double dt = (ev->state & GDK_SHIFT_MASK ? 10.0 : 1.0) / (s->rate_hz > 0 ? s->rate_hz : 1);
  double t = isfinite(self->cursor_t_s) ? self->cursor_t_s + dir * dt : s->t0_s;
  double t_end = s->t0_s + (double)(s->n ? s->n - 1 : 0) / (s->rate_hz > 0 ? s->rate_hz : 1);
  ad_plot_view_set_cursor_time(self, CLAMP(t, s->t0_s, t_end));
  return TRUE;
}

void ad_plot_view_input_class_init(GtkWidgetClass *wc)
{
  wc->button_press_event = on_button_press;
  wc->button_release_event = on_button_release;
  wc->motion_notify_event = on_motion;
  wc->key_press_event = on_key_press;
}
