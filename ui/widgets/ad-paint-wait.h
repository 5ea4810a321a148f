/* ad-paint-wait.h — "after the window's next paint, or after at most N ms
 * when no paint comes": the video view's read-ahead after a jump and its
 * uploads to the display server wait like this, so that neither takes the
 * CPU from the paint (ad-video-view-frames.c, ad-video-view-upload.c). */
#ifndef ARMDYN_AD_PAINT_WAIT_H
#define ARMDYN_AD_PAINT_WAIT_H

#include <gtk/gtk.h>

typedef struct {
  GdkFrameClock *clock; /* held while waiting: its handler is disconnected from it */
  gulong paint_id;      /* its after-paint handler, or 0 */
  guint timeout_id;     /* the fallback, or 0 */
  void (*done)(gpointer data);
  gpointer data;
} AdPaintWait;

/* Starts waiting for `widget`'s next paint, or `max_ms`; then (once) stops
 * and calls done(data). FALSE, and nothing started, when the widget has no
 * frame clock or is not on the screen. An earlier wait is stopped first. */
gboolean ad_paint_wait_start(AdPaintWait *w, GtkWidget *widget, guint max_ms,
                             void (*done)(gpointer data), gpointer data);

/* Whether a wait is running. */
gboolean ad_paint_wait_pending(const AdPaintWait *w);

/* Stops a running wait without calling its `done` (harmless when none). */
void ad_paint_wait_stop(AdPaintWait *w);

#endif
