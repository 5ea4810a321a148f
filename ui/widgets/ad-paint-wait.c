/* ad-paint-wait.c — waiting for a widget's next paint, with a fallback
 * timeout (ad-paint-wait.h). The frame clock is held with its handler, so
 * that the handler is removed from the clock it was connected to, even
 * when the widget has moved to another window or lost its own meanwhile. */
#include "config.h"

#include "ad-paint-wait.h"

void ad_paint_wait_stop(AdPaintWait *w)
{
  /* (a disposed clock has dropped its handlers already) */
  if (w->paint_id && w->clock && g_signal_handler_is_connected(w->clock, w->paint_id))
    g_signal_handler_disconnect(w->clock, w->paint_id);
  w->paint_id = 0;
  g_clear_object(&w->clock);
  if (w->timeout_id)
    g_source_remove(w->timeout_id);
  w->timeout_id = 0;
}

gboolean ad_paint_wait_pending(const AdPaintWait *w)
{
  return w->timeout_id != 0;
}

static void finish(AdPaintWait *w)
{
  ad_paint_wait_stop(w);
  if (w->done)
    w->done(w->data);
}

static void on_after_paint(GdkFrameClock *clock, gpointer data)
{
  finish(data);
}

static gboolean on_timeout(gpointer data)
{
  AdPaintWait *w = data;
  w->timeout_id = 0; /* this source ends here */
  finish(w);
  return G_SOURCE_REMOVE;
}

gboolean ad_paint_wait_start(AdPaintWait *w, GtkWidget *widget, guint max_ms,
                             void (*done)(gpointer data), gpointer data)
{
  ad_paint_wait_stop(w);
  GdkFrameClock *clock = gtk_widget_get_frame_clock(widget);
  if (!clock || !gtk_widget_get_mapped(widget))
    return FALSE;
  w->done = done, w->data = data;
  w->clock = g_object_ref(clock);
  w->paint_id = g_signal_connect(clock, "after-paint", G_CALLBACK(on_after_paint), w);
  w->timeout_id = g_timeout_add(max_ms, on_timeout, w);
  return TRUE;
}
