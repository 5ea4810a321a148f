/* test-timeline.c — the digitiser's timeline widget on a real window:
 * states kept per marker and frame (out of range ignored), the frame ↔ x
 * mapping, a click on a strip giving its frame and marker, and the drawn
 * strips in the Okabe–Ito colours of UI.md (manual #0072B2, tracked
 * #009E73) where the states are, nothing where a frame is empty. */
#include "config.h"

#include "ad-timeline.h"
#include "ad_test.h"

#include <gtk/gtk.h>
#include <math.h>

static int got_frame = -2, got_marker = -2;

static void on_activated(AdTimeline *t, int frame, int marker, gpointer data)
{
  (void)t;
  (void)data;
  got_frame = frame;
  got_marker = marker;
}

static void spin(double seconds)
{
  gint64 end = g_get_monotonic_time() + (gint64)(seconds * 1e6);
  while (g_get_monotonic_time() < end)
    g_main_context_iteration(NULL, FALSE);
}

/* Red, green, blue (0–255) of the widget's pixel at (x, y). */
static void pixel(GtkWidget *w, int x, int y, int rgb[3])
{
  int wd = gtk_widget_get_allocated_width(w), ht = gtk_widget_get_allocated_height(w);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wd, ht);
  cairo_t *cr = cairo_create(s);
  gtk_widget_draw(w, cr);
  cairo_destroy(cr);
  cairo_surface_flush(s);
  const guint32 *row =
      (const guint32 *)(const void *)(cairo_image_surface_get_data(s) +
                                      (gsize)y * (gsize)cairo_image_surface_get_stride(s));
  guint32 p = row[x];
  rgb[0] = (int)((p >> 16) & 0xff);
  rgb[1] = (int)((p >> 8) & 0xff);
  rgb[2] = (int)(p & 0xff);
  cairo_surface_destroy(s);
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 844, 100);
  GtkWidget *tl = ad_timeline_new();
  gtk_container_add(GTK_CONTAINER(win), tl);
  const char *labels[] = {"UA1", "UA2", "UA3"};
  AdTimeline *t = AD_TIMELINE(tl);
  ad_timeline_set_markers(t, 3, labels, 100);
  g_signal_connect(tl, "frame-activated", G_CALLBACK(on_activated), NULL);
  gtk_widget_show_all(win);
  spin(0.5);

  /* States */
  for (int f = 0; f < 100; f++)
    AD_CHECK(ad_timeline_get_state(t, 1, f) == -1);
  for (int f = 10; f < 40; f++)
    ad_timeline_set_state(t, 0, f, AD_MARK_MANUAL);
  for (int f = 40; f < 90; f++)
    ad_timeline_set_state(t, 1, f, AD_MARK_TRACKED);
  ad_timeline_set_state(t, 2, 50, AD_MARK_UNCERTAIN);
  ad_timeline_set_state(t, 5, 50, AD_MARK_MANUAL);   /* no such marker: ignored */
  ad_timeline_set_state(t, 0, 100, AD_MARK_MANUAL);  /* no such frame: ignored */
  ad_timeline_set_state(t, 0, -1, AD_MARK_MANUAL);
  AD_CHECK(ad_timeline_get_state(t, 0, 10) == AD_MARK_MANUAL);
  AD_CHECK(ad_timeline_get_state(t, 0, 9) == -1);
  AD_CHECK(ad_timeline_get_state(t, 1, 89) == AD_MARK_TRACKED);
  AD_CHECK(ad_timeline_get_state(t, 2, 50) == AD_MARK_UNCERTAIN);
  AD_CHECK(ad_timeline_get_state(t, 5, 50) == -1);
  ad_timeline_set_state(t, 2, 50, -1);
  AD_CHECK(ad_timeline_get_state(t, 2, 50) == -1);

  /* frame ↔ x: every frame's centre maps back to it, in order, inside the widget. */
  int width = gtk_widget_get_allocated_width(tl);
  AD_CHECK(width >= 800);
  double last = -1;
  for (int f = 0; f < 100; f++) {
    double x = ad_timeline_frame_to_x(t, f);
    AD_CHECK_MSG(ad_timeline_x_to_frame(t, x) == f, "frame %d at x %.1f", f, x);
    AD_CHECK(x > last && x < width);
    last = x;
  }
  AD_CHECK(ad_timeline_x_to_frame(t, -50) == 0 && ad_timeline_x_to_frame(t, 5000) == 99);

  /* A click on marker 2's strip (the third, 14 px strips from y = 4) at frame 37. */
  GdkEvent *ev = gdk_event_new(GDK_BUTTON_PRESS);
  ev->button.window = g_object_ref(gtk_widget_get_window(tl));
  ev->button.button = 1;
  ev->button.x = ad_timeline_frame_to_x(t, 37);
  ev->button.y = 4 + 2 * 14 + 7;
  gtk_widget_event(tl, ev);
  gdk_event_free(ev);
  AD_CHECK_MSG(got_frame == 37 && got_marker == 2, "activated frame %d marker %d", got_frame,
               got_marker);

  /* The drawing: a manual run is blue on strip 0, a tracked run green at
   * the centre of strip 1, an empty frame neither. */
  int rgb[3];
  pixel(tl, (int)ad_timeline_frame_to_x(t, 25), 4 + 7, rgb);
  AD_CHECK_MSG(abs(rgb[0] - 0x00) <= 2 && abs(rgb[1] - 0x72) <= 2 && abs(rgb[2] - 0xB2) <= 2,
               "manual drawn as %d,%d,%d", rgb[0], rgb[1], rgb[2]);
  pixel(tl, (int)ad_timeline_frame_to_x(t, 60), 4 + 14 + 7, rgb);
  AD_CHECK_MSG(abs(rgb[0] - 0x00) <= 2 && abs(rgb[1] - 0x9E) <= 2 && abs(rgb[2] - 0x73) <= 2,
               "tracked drawn as %d,%d,%d", rgb[0], rgb[1], rgb[2]);
  pixel(tl, (int)ad_timeline_frame_to_x(t, 5), 4 + 7, rgb);
  AD_CHECK_MSG(!(rgb[2] > rgb[0] + 60) && !(rgb[1] > rgb[0] + 60), "empty drawn as %d,%d,%d",
               rgb[0], rgb[1], rgb[2]);
  /* The tracked bar is half height: its strip's top edge is not green. */
  pixel(tl, (int)ad_timeline_frame_to_x(t, 60), 4 + 14 + 2, rgb);
  AD_CHECK_MSG(!(rgb[1] > rgb[0] + 60), "tracked bar full height (%d,%d,%d)", rgb[0], rgb[1],
               rgb[2]);
  gtk_widget_destroy(win);
  return ad_test_finish();
}
