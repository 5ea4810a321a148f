/* bench-video-view — frame step latency of the video view widget
 * (ui/widgets/ad-video-view.c) at 1080p against DESIGN §6: a step to the
 * next frame ≤ 16 ms, random access ≤ 50 ms, measured from
 * ad_video_view_set_frame() to the end of the first draw that shows the
 * new frame (decode through media's frame cache in the worker, RGB24
 * conversion, main-loop hand-over, cairo scaling to a 1280×720 view with
 * overlays). Writes an H.264 1080p video (B-frames, GOP of 1 s) in a
 * scratch folder. Not a test: it prints. Run under xvfb-run.
 *   usage: bench-video-view [FRAMES [proxy SECONDS]]   (default 180 frames at 60 Hz;
 *          with proxy: random frames through the digitiser's source too,
 *          SECONDS after opening it, once its intra proxy is made) */
#include "config.h"

#include "ad-video-view.h"

#include "armdyn/media.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <stdio.h>
#include <stdlib.h>

static void paint(AdImageRGB *img, long i)
{
  int w = img->width, h = img->height;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      unsigned char *p = img->pixels + 3 * ((size_t)y * (size_t)w + (size_t)x);
      p[0] = (unsigned char)((x + 3 * i) ^ y);
      p[1] = (unsigned char)(x * y / 64 + i);
      p[2] = (unsigned char)((x - y + 2 * i) * 3);
    }
}

static int make_video(const char *path, long n)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = 60.0;
  o.max_b_frames = 2;
  o.gop = 60;
  o.quality = 23;
  AdVideoWriter *wr = NULL;
  AdError err;
  if (ad_video_writer_open(path, 1920, 1080, &o, &wr, &err) != AD_OK) {
    fprintf(stderr, "%s\n", err.message);
    return -1;
  }
  AdImageRGB *img = ad_image_rgb_new(1920, 1080, 0);
  for (long i = 0; i < n; i++) {
    paint(img, i);
    ad_video_writer_add_rgb(wr, img, NULL);
  }
  int rc = ad_video_writer_close(wr, &err) == AD_OK ? 0 : -1;
  ad_video_writer_free(wr);
  ad_image_rgb_free(img);
  return rc;
}

typedef struct {
  long want;     /* frame asked for */
  gboolean shown;/* frame-shown seen for it */
  gint64 done_us;/* end of the first draw after it was shown */
} Probe;

static void on_shown(AdVideoView *v, gint64 index, Probe *p)
{
  if (index == p->want)
    p->shown = TRUE;
}

static gboolean on_draw_after(GtkWidget *w, cairo_t *cr, Probe *p)
{
  if (p->shown && !p->done_us)
    p->done_us = g_get_monotonic_time();
  return FALSE;
}

static int served; /* steps shown at once from the frames the view had read ahead */

/* ms from asking for `index` to its first draw. */
static double step(GtkWidget *w, Probe *p, long index)
{
  p->want = index;
  p->shown = FALSE;
  p->done_us = 0;
  gint64 t0 = g_get_monotonic_time();
  ad_video_view_set_frame(AD_VIDEO_VIEW(w), index);
  if (ad_video_view_get_shown_frame(AD_VIDEO_VIEW(w)) == index) {
    served++;
    p->shown = TRUE; /* already there: the next draw shows it */
    gtk_widget_queue_draw(w);
  }
  while (!p->done_us && g_get_monotonic_time() - t0 < 5 * G_USEC_PER_SEC)
    if (!g_main_context_iteration(NULL, FALSE))
      g_usleep(100);
  return (double)(p->done_us - t0) / 1e3;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static void report(const char *what, double *ms, int n)
{
  qsort(ms, (size_t)n, sizeof *ms, cmp);
  printf("%-34s median %6.2f ms   p90 %6.2f ms   worst %6.2f ms   (%d; %d from the "
         "read-ahead)\n", what, ms[n / 2], ms[(9 * n) / 10], ms[n - 1], n, served);
  served = 0;
}

int main(int argc, char **argv)
{
  long n = argc > 1 ? atol(argv[1]) : 180;
  /* "proxy S": also random frames through the digitiser's source (with
   * the intra proxy), S seconds after opening it. */
  int proxy_wait_s = argc > 3 && g_strcmp0(argv[2], "proxy") == 0 ? atoi(argv[3]) : 0;
  if (!g_getenv("DISPLAY")) {
    printf("bench-video-view: no X display (run under xvfb-run)\n");
    return 0;
  }
  gtk_init(&argc, &argv);
  g_autofree char *dir = g_dir_make_tmp("armdyn-bench-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(dir, "1080p.mp4", NULL);
  if (make_video(path, n) != 0)
    return 1;
  GError *error = NULL;
  AdFrameSource *src = ad_frame_source_new_for_video(path, &error);
  if (!src) {
    fprintf(stderr, "%s\n", error->message);
    return 1;
  }
  AdFrameSource *proxy_src =
      proxy_wait_s > 0 ? ad_frame_source_new_for_video_with_proxy(path, NULL) : NULL;
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 1280, 720);
  GtkWidget *w = ad_video_view_new();
  gtk_container_add(GTK_CONTAINER(win), w);
  gtk_widget_show_all(win);
  Probe p = {-1, FALSE, 0};
  g_signal_connect(w, "frame-shown", G_CALLBACK(on_shown), &p);
  g_signal_connect_after(w, "draw", G_CALLBACK(on_draw_after), &p);
  ad_video_view_set_source(AD_VIDEO_VIEW(w), src);
  /* Overlays as the digitiser draws them: 9 markers, predictions, a line. */
  for (int k = 0; k < 9; k++) {
    ad_video_view_add_point(AD_VIDEO_VIEW(w), 400 + 120 * k, 300 + 40 * k, AD_MARK_TRACKED, "UA1",
                            k == 0);
    ad_video_view_add_point(AD_VIDEO_VIEW(w), 410 + 120 * k, 305 + 40 * k, AD_MARK_PREDICTED,
                            NULL, FALSE);
  }
  const double line[] = {0, 100, 1920, 900};
  ad_video_view_add_polyline(AD_VIDEO_VIEW(w), line, 2, AD_LINE_EPIPOLAR);
  while (ad_video_view_get_shown_frame(AD_VIDEO_VIEW(w)) != 0)
    g_main_context_iteration(NULL, TRUE);
  step(w, &p, 0);
  served = 0;
  int m = (int)n - 2;
  double *ms = g_new(double, (gsize)n);
  for (int i = 1; i <= m; i++)
    ms[i - 1] = step(w, &p, i);
  printf("video view, 1920x1080 H.264 in a 1280x720 view, %ld frames\n", n);
  report("step, back to back", ms, m);
  /* At the pace of a key held or pressed (every 100 ms): the next frame
   * was read ahead meanwhile. */
  step(w, &p, 0);
  served = 0;
  for (int i = 1; i <= 60; i++) {
    gint64 until = g_get_monotonic_time() + G_USEC_PER_SEC / 10;
    while (g_get_monotonic_time() < until)
      if (!g_main_context_iteration(NULL, FALSE))
        g_usleep(500);
    ms[i - 1] = step(w, &p, i);
  }
  report("step, one every 100 ms", ms, 60);
  /* Backward at the same pace: read ahead in the step's direction. */
  step(w, &p, 120);
  served = 0;
  for (int i = 1; i <= 60; i++) {
    gint64 until = g_get_monotonic_time() + G_USEC_PER_SEC / 10;
    while (g_get_monotonic_time() < until)
      if (!g_main_context_iteration(NULL, FALSE))
        g_usleep(500);
    ms[i - 1] = step(w, &p, 120 - i);
  }
  report("step back, one every 100 ms", ms, 60);
  /* Back and forth over the frames around one (checking a click): kept. */
  for (int i = 0; i < 60; i++)
    ms[i] = step(w, &p, 60 + (i % 3));
  report("back and forth over 3 frames", ms, 60);
  for (int i = 0; i < 40; i++)
    ms[i] = step(w, &p, (long)g_random_int_range(0, (gint32)n));
  report("random frame", ms, 40);
  if (proxy_src) {
    /* The digitiser's source: an intra proxy made in the background, then
     * a random frame is one frame to decode. */
    ad_video_view_set_source(AD_VIDEO_VIEW(w), proxy_src);
    gint64 until = g_get_monotonic_time() + (gint64)proxy_wait_s * G_USEC_PER_SEC;
    while (g_get_monotonic_time() < until)
      if (!g_main_context_iteration(NULL, FALSE))
        g_usleep(2000);
    for (int i = 0; i < 40; i++)
      ms[i] = step(w, &p, (long)g_random_int_range(0, (gint32)n));
    report("random frame, intra proxy made", ms, 40);
    ad_video_view_set_source(AD_VIDEO_VIEW(w), src);
    while (ad_video_view_get_shown_frame(AD_VIDEO_VIEW(w)) != 0)
      g_main_context_iteration(NULL, TRUE);
    ad_frame_source_unref(proxy_src);
  }
  ad_video_view_zoom_at(AD_VIDEO_VIEW(w), 4.0, 960, 540);
  served = 0;
  for (int i = 0; i < 60; i++)
    ms[i] = step(w, &p, i % 2 ? 10 : 11);
  report("step, zoomed 4x (cached frames)", ms, 60);
  g_free(ms);
  gtk_widget_destroy(win);
  ad_frame_source_unref(src);
  g_unlink(path);
  g_rmdir(dir);
  return 0;
}
