/* ad-video-view-upload.c — the video view's frames sent to the display
 * server ahead of time (ad-video-view.h). A kept frame's copy at the
 * view's scale (read ahead, or shown) is copied, when the main loop is
 * idle after the window's next paint, into a surface of the server's
 * (gdk_window_create_similar_surface:
 * an X pixmap under X11), attached to the image surface as its user data;
 * the draw then paints from that surface, a copy inside the server,
 * instead of sending the image's pixels (1.3 MB a view at 1080p with two
 * views) in the step's paint. Same pixels: RGB24 into a 24-bit surface.
 * A backend whose similar surfaces are images (no server) gets none.
 * Used by ad-video-view-frames.c (after a frame is kept or shown) and
 * ad-video-view-draw.c. */
#include "config.h"

#include "ad-video-view-private.h"

#define UPLOAD_WAIT_MS 150 /* the uploads' start when no paint comes */

static const cairo_user_data_key_t upload_key;

cairo_surface_t *ad_video_view_uploaded(cairo_surface_t *image)
{
  return image ? cairo_surface_get_user_data(image, &upload_key) : NULL;
}

/* The server's copy of `image` (NULL when it cannot be made, or would be
 * just another image). */
static cairo_surface_t *upload(GdkWindow *window, cairo_surface_t *image)
{
  int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  cairo_surface_t *s = gdk_window_create_similar_surface(window, CAIRO_CONTENT_COLOR, w, h);
  if (!s || cairo_surface_status(s) != CAIRO_STATUS_SUCCESS ||
      cairo_surface_get_type(s) == CAIRO_SURFACE_TYPE_IMAGE) {
    cairo_surface_destroy(s);
    return NULL;
  }
  cairo_t *cr = cairo_create(s);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  cairo_set_source_surface(cr, image, 0, 0);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(s);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return NULL;
  }
  return s;
}

/* One kept copy at the view's scale without a server copy, the frame
 * shown first: uploaded; TRUE while there may be more. */
static gboolean upload_idle(gpointer data)
{
  AdVideoView *self = data;
  GdkWindow *window = gtk_widget_get_window(GTK_WIDGET(self));
  if (!window || self->upload_failed) {
    self->upload_id = 0;
    return G_SOURCE_REMOVE;
  }
  cairo_surface_t *todo = NULL;
  if (self->scaled && self->scaled_scale == self->scale && !ad_video_view_uploaded(self->scaled))
    todo = self->scaled;
  for (int k = 0; !todo && k < KEPT_SLOTS; k++)
    if (self->kept[k].index >= 0 && self->kept[k].scaled && self->kept[k].scale == self->scale &&
        !ad_video_view_uploaded(self->kept[k].scaled))
      todo = self->kept[k].scaled;
  if (!todo) {
    self->upload_id = 0;
    return G_SOURCE_REMOVE;
  }
  cairo_surface_t *s = upload(window, todo);
  if (!s) {
    self->upload_failed = TRUE; /* no server surfaces here: paint the images */
    self->upload_id = 0;
    return G_SOURCE_REMOVE;
  }
  cairo_surface_set_user_data(todo, &upload_key, s, (cairo_destroy_func_t)cairo_surface_destroy);
  self->n_uploads++;
  return G_SOURCE_CONTINUE;
}

/* The uploads start when the main loop is idle after the window's next
 * paint (or UPLOAD_WAIT_MS when none comes), so that they never delay the
 * paint of a step or a jump, nor take the X server's CPU from it. */
static void start_idle(gpointer data)
{
  AdVideoView *self = data;
  if (!self->upload_id)
    self->upload_id = g_idle_add_full(G_PRIORITY_LOW, upload_idle, self, NULL);
}

void ad_video_view_upload_later(AdVideoView *self)
{
  if (self->upload_id || self->upload_failed || ad_paint_wait_pending(&self->upload_wait))
    return;
  /* (not on the screen: nothing to paint from, so no wait starts) */
  ad_paint_wait_start(&self->upload_wait, GTK_WIDGET(self), UPLOAD_WAIT_MS, start_idle, self);
}

void ad_video_view_upload_stop(AdVideoView *self)
{
  ad_paint_wait_stop(&self->upload_wait);
  if (self->upload_id)
    g_source_remove(self->upload_id);
  self->upload_id = 0;
}
