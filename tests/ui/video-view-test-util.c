/* video-view-test-util.c — the helpers the video view's C tests share
 * (see video-view-test-util.h). Test code only. */
#include "config.h"

#include "video-view-test-util.h"

GtkWidget *vv_test_window(int width, int height, GtkWidget **view)
{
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
