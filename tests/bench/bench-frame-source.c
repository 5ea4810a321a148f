/* bench-frame-source — where a 1080p frame step's time goes in the video
 * view's worker (ui/widgets): reading a frame the media cache holds
 * (conversion to cairo RGB24) and reducing it to the view's scale (two
 * views side by side: about 0.56) with cairo, as the worker did, against
 * the source's own conversion straight to the view's size (what it does
 * now).
 * CPU time of the reading thread (the machine may be shared). Not a test:
 * it prints. No display needed.
 *   usage: bench-frame-source [FRAMES]   (default 60) */
#include "config.h"

#include "ad-frame-source.h"

#include "armdyn/media.h"

#include <cairo.h>
#include <glib/gstdio.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static int make_video(const char *path, long n)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = 60.0;
  o.gop = 60;
  AdVideoWriter *wr = NULL;
  AdError err;
  if (ad_video_writer_open(path, 1920, 1080, &o, &wr, &err) != AD_OK) {
    fprintf(stderr, "%s\n", err.message);
    return -1;
  }
  AdImageRGB *img = ad_image_rgb_new(1920, 1080, 0);
  for (long i = 0; i < n; i++) {
    for (size_t k = 0; k < (size_t)1920 * 1080 * 3; k++)
      img->pixels[k] = (unsigned char)(k * 7 + (size_t)i * 13);
    ad_video_writer_add_rgb(wr, img, NULL);
  }
  int rc = ad_video_writer_close(wr, &err) == AD_OK ? 0 : -1;
  ad_video_writer_free(wr);
  ad_image_rgb_free(img);
  return rc;
}

/* CPU time of this thread: the machine may be shared, and the figures are
 * about the work, not about waiting for a core. */
static double now_ms(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static void report(const char *what, double *ms, int n)
{
  qsort(ms, (size_t)n, sizeof *ms, cmp);
  printf("  %-52s median %6.2f ms   p90 %6.2f ms\n", what, ms[n / 2], ms[(9 * n) / 10]);
}

static cairo_surface_t *cairo_reduce(cairo_surface_t *full, double scale)
{
  int w = (int)(1920 * scale + 0.999), h = (int)(1080 * scale + 0.999);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t *cr = cairo_create(s);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, full, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
  cairo_paint(cr);
  cairo_destroy(cr);
  return s;
}

int main(int argc, char **argv)
{
  long n = argc > 1 ? atol(argv[1]) : 60;
  g_autofree char *dir = g_dir_make_tmp("armdyn-bench-fs-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(dir, "1080p.mp4", NULL);
  if (make_video(path, n) != 0)
    return 1;
  GError *error = NULL;
  AdFrameSource *src = ad_frame_source_new_for_video(path, &error);
  if (!src) {
    fprintf(stderr, "%s\n", error->message);
    return 1;
  }
  cairo_surface_t *full = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1920, 1080);
  int m = (int)n - 1;
  double *a = g_new(double, (gsize)n), *b = g_new(double, (gsize)n), *c = g_new(double, (gsize)n);
  double *d = g_new(double, (gsize)n), *x = g_new(double, (gsize)n), *y = g_new(double, (gsize)n);
  cairo_surface_t *half = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1080, 608);
  cairo_surface_t *third = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 576, 324);
  /* Decoded by the cache's read-ahead first: what the view's worker costs
   * on a step when the cache kept up. */
  for (long i = 0; i < m; i++) {
    ad_frame_source_read(src, i, cairo_image_surface_get_data(full),
                         cairo_image_surface_get_stride(full), NULL);
    g_usleep(100000); /* the cache's worker decodes ahead meanwhile */
    double t0 = now_ms();
    ad_frame_source_read(src, i + 1, cairo_image_surface_get_data(full),
                         cairo_image_surface_get_stride(full), NULL);
    cairo_surface_mark_dirty(full);
    double t1 = now_ms();
    cairo_surface_t *s = cairo_reduce(full, 0.5625);
    double t2 = now_ms();
    cairo_surface_destroy(s);
    s = cairo_reduce(full, 0.3);
    double t3 = now_ms();
    cairo_surface_destroy(s);
    /* what the view's worker does now: the source converts and scales in one pass */
    ad_frame_source_read_scaled(src, i + 1, cairo_image_surface_get_data(half),
                                cairo_image_surface_get_stride(half), 1080, 608, NULL);
    double t4 = now_ms();
    ad_frame_source_read_scaled(src, i + 1, cairo_image_surface_get_data(third),
                                cairo_image_surface_get_stride(third), 576, 324, NULL);
    double t5 = now_ms();
    x[i] = t4 - t3;
    y[i] = t5 - t4;
    a[i] = t1 - t0;
    b[i] = t2 - t1;
    c[i] = t3 - t2;
  }
  /* Frames far from the last one read: decoded from their key frame in
   * this thread (the view's worker on a random jump). */
  int r = 0;
  for (long i = 5; i < m; i += 11, r++) {
    long f = (i * 37) % m;
    g_usleep(50000);
    double t0 = now_ms();
    ad_frame_source_read(src, f, cairo_image_surface_get_data(full),
                         cairo_image_surface_get_stride(full), NULL);
    d[r] = now_ms() - t0;
  }
  /* The same random frames straight from media caches without and with
   * the intra proxy (complete: wait_idle), wall time of the read. */
  double *e = g_new(double, (gsize)n), *g = g_new(double, (gsize)n);
  for (int with = 0; with < 2; with++) {
    AdFrameCacheOptions o = ad_frame_cache_default_options();
    o.proxy_dir = with ? dir : NULL;
    AdFrameCache *fc = NULL;
    AdError err;
    if (ad_frame_cache_open(path, &o, &fc, &err) != AD_OK) {
      fprintf(stderr, "%s\n", err.message);
      return 1;
    }
    ad_frame_cache_wait_idle(fc);
    AdImageRGB *img = ad_image_rgb_new(1920, 1080, 0);
    int q = 0;
    for (long i = 5; i < m; i += 11, q++) {
      long f = (i * 37) % m;
      if (ad_frame_cache_has(fc, f))
        f = (f + m / 2) % m;
      double t0 = (double)g_get_monotonic_time() / 1e3;
      ad_frame_cache_get_rgb(fc, f, img, NULL);
      (with ? g : e)[q] = (double)g_get_monotonic_time() / 1e3 - t0;
      ad_frame_cache_wait_idle(fc);
    }
    if (with && !ad_frame_cache_has_proxy(fc))
      printf("  (the proxy was not made)\n");
    ad_image_rgb_free(img);
    ad_frame_cache_free(fc);
    if (with)
      r = q;
  }
  printf("frame source, 1920x1080 H.264, %d frames read ahead by the media cache "
         "(CPU time of the reading thread)\n", m);
  report("read, full resolution RGB24 (convert)", a, m);
  report("reduce that to 0.5625 with cairo (bilinear)", b, m);
  report("reduce that to 0.3 with cairo (bilinear)", c, m);
  report("read at 0.5625 (convert + scale in one pass)", x, m);
  report("read at 0.3 (convert + scale in one pass)", y, m);
  report("random frame (decoded from its key frame here)", d, r);
  report("random frame, media cache, wall time", e, r);
  report("random frame, media cache with its intra proxy, wall", g, r);
  g_free(e);
  g_free(g);
  cairo_surface_destroy(full);
  ad_frame_source_unref(src);
  g_free(a);
  g_free(b);
  g_free(c);
  g_free(d);
  g_free(x);
  g_free(y);
  cairo_surface_destroy(half);
  cairo_surface_destroy(third);
  g_autofree char *p = g_build_filename(dir, "1080p.mp4", NULL);
  g_unlink(p);
  g_rmdir(dir);
  return 0;
}
