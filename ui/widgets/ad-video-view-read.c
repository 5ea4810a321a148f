/* ad-video-view-read.c — the video view's frames read from its
 * AdFrameSource into cairo RGB24 surfaces (ad-video-view.h): at full
 * resolution, at a reduced scale by a source that scales itself, or
 * reduced from the full frame by cairo. Called in the view's workers
 * (ad-video-view-frames.c, ad-video-view-rescale.c) and, for the full
 * frame asked for on the main thread, by ad_video_view_ensure_full. */
#include "config.h"

#include "ad-video-view-private.h"

#include <glib/gi18n.h>
#include <math.h>

/* A fresh RGB24 surface, NULL with `error` when there is no memory. */
static cairo_surface_t *new_surface(int w, int h, GError **error)
{
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, MAX(w, 1), MAX(h, 1));
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", _("out of memory for the frame"));
    return NULL;
  }
  cairo_surface_flush(s);
  return s;
}

/* Frame `index` of `source` at scale (< 1) read by the source itself. */
cairo_surface_t *ad_video_view_read_reduced(AdFrameSource *source, long index, double scale,
                                           GError **error)
{
  int w = (int)ceil(ad_frame_source_get_width(source) * scale);
  int h = (int)ceil(ad_frame_source_get_height(source) * scale);
  cairo_surface_t *s = new_surface(w, h, error);
  if (s && !ad_frame_source_read_scaled(source, index, cairo_image_surface_get_data(s),
                                        cairo_image_surface_get_stride(s),
                                        cairo_image_surface_get_width(s),
                                        cairo_image_surface_get_height(s), error))
    g_clear_pointer(&s, cairo_surface_destroy);
  if (s)
    cairo_surface_mark_dirty(s);
  return s;
}

/* Frame `index` at full resolution. */
cairo_surface_t *ad_video_view_read_full(AdFrameSource *source, long index, GError **error)
{
  cairo_surface_t *s = new_surface(ad_frame_source_get_width(source),
                                   ad_frame_source_get_height(source), error);
  if (s && !ad_frame_source_read(source, index, cairo_image_surface_get_data(s),
                                 cairo_image_surface_get_stride(s), error))
    g_clear_pointer(&s, cairo_surface_destroy);
  if (s)
    cairo_surface_mark_dirty(s);
  return s;
}

/* The frame reduced to the view's scale, so that the first draw of a new
 * frame copies the pixels on the screen without scaling 2 million of them
 * on the main thread (DESIGN §6: a frame step ≤ 16 ms at 1080p). */
cairo_surface_t *ad_video_view_scale_down(cairo_surface_t *full, double scale)
{
  int w = (int)ceil(cairo_image_surface_get_width(full) * scale);
  int h = (int)ceil(cairo_image_surface_get_height(full) * scale);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, MAX(w, 1), MAX(h, 1));
  cairo_t *cr = cairo_create(s);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, full, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
  cairo_paint(cr);
  cairo_destroy(cr);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return NULL;
  }
  return s;
}
