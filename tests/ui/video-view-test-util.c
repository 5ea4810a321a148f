/* video-view-test-util.c — the helpers the video view's C tests share
 * (see video-view-test-util.h). Test code only. */
#include "config.h"

#include "video-view-test-util.h"

/* The pointer to the screen's far corner: a view under the pointer draws
 * its loupe there, and an earlier test in the same X server may have left
 * the pointer where this window opens (video-view and video-upload failed
 * after e2e-digitiser, whose last click was at 172, 183). */
static void park_pointer(void)
{
  GdkDisplay *d = gdk_display_get_default();
  GdkSeat *seat = d ? gdk_display_get_default_seat(d) : NULL;
  GdkDevice *pointer = seat ? gdk_seat_get_pointer(seat) : NULL;
  GdkMonitor *m = d ? gdk_display_get_monitor(d, 0) : NULL;
  if (!pointer || !m)
    return;
  GdkRectangle r;
  gdk_monitor_get_geometry(m, &r);
  gdk_device_warp(pointer, gdk_display_get_default_screen(d), r.x + r.width - 1,
                  r.y + r.height - 1);
  gdk_display_sync(d);
}

GtkWidget *vv_test_window(int width, int height, GtkWidget **view)
{
  park_pointer();
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  *view = ad_video_view_new();
  gtk_container_add(GTK_CONTAINER(win), *view);
  gtk_window_set_default_size(GTK_WINDOW(win), width, height);
  gtk_widget_show_all(win);
  return win;
}

void vv_test_fill(guint8 *rgb24, int stride, int w, int h, long k,
                  guint32 (*pattern)(long k, int i, int j))
{
  for (int j = 0; j < h; j++) {
    guint32 *row = (guint32 *)(void *)(rgb24 + (gsize)j * (gsize)stride);
    for (int i = 0; i < w; i++)
      row[i] = 0xff000000u | pattern(k, i, j);
  }
}

gboolean vv_test_wait_frame(AdVideoView *v, long k, double max_s)
{
  gint64 end = g_get_monotonic_time() + (gint64)(max_s * G_USEC_PER_SEC);
  while (ad_video_view_get_shown_frame(v) != k && g_get_monotonic_time() < end)
    if (!g_main_context_iteration(NULL, FALSE))
      g_usleep(500);
  return ad_video_view_get_shown_frame(v) == k;
}

guint32 vv_test_pixel(cairo_surface_t *s, int x, int y)
{
  cairo_surface_flush(s);
  const guint8 *d = cairo_image_surface_get_data(s);
  int st = cairo_image_surface_get_stride(s);
  return ((const guint32 *)(const void *)(d + (gsize)y * (gsize)st))[x] & 0xffffff;
}
