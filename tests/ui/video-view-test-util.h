/* video-view-test-util.h — what the C tests of the video view widget
 * (tests/ui/test-video-view.c, test-video-upload.c) share: a window
 * holding one view, a synthetic frame filled from a test's pixel formula,
 * waiting until a frame is shown, and reading one pixel of an image
 * surface. Test code only, linked into those tests; it makes no checks of
 * its own. */
#ifndef ARMDYN_VIDEO_VIEW_TEST_UTIL_H
#define ARMDYN_VIDEO_VIEW_TEST_UTIL_H

#include "ad-video-view.h"

#include <gtk/gtk.h>

/* A shown top-level window of default size `width` × `height` holding a
 * new video view, returned in `view`. */
GtkWidget *vv_test_window(int width, int height, GtkWidget **view);

/* Fills a w × h RGB24 frame with pattern(k, i, j) at pixel (i, j). */
void vv_test_fill(guint8 *rgb24, int stride, int w, int h, long k,
                  guint32 (*pattern)(long k, int i, int j));

/* Runs the main loop until `v` shows frame `k` or `max_s` seconds have
 * passed; whether it shows it. */
gboolean vv_test_wait_frame(AdVideoView *v, long k, double max_s);

/* Pixel (x, y) of image surface `s` as 0xRRGGBB (flushed first). */
guint32 vv_test_pixel(cairo_surface_t *s, int x, int y);

#endif
