/* ad-video-view-draw.c — painting the video view (ad-video-view.h): the
 * frame (the worker's copy at the view's scale when there is one, else the
 * full-resolution frame scaled by cairo), the overlays in their states'
 * shapes and Okabe–Ito colours, and the loupe. */
#include "config.h"

#include "ad-video-view-private.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

/* ---- marks -------------------------------------------------------------- */

void ad_mark_state_rgb(AdMarkState state, double rgb[3])
{
  static const double c[AD_N_MARKS][3] = {
      [AD_MARK_MANUAL] = {0x00 / 255.0, 0x72 / 255.0, 0xB2 / 255.0},    /* blue */
      [AD_MARK_TRACKED] = {0x00 / 255.0, 0x9E / 255.0, 0x73 / 255.0},   /* bluish green */
      [AD_MARK_PREDICTED] = {0.62, 0.62, 0.62},                         /* grey */
      [AD_MARK_UNCERTAIN] = {0xE6 / 255.0, 0x9F / 255.0, 0x00 / 255.0}, /* orange */
      [AD_MARK_OCCLUDED] = {0xD5 / 255.0, 0x5E / 255.0, 0x00 / 255.0},  /* vermilion */
      [AD_MARK_EXCLUDED] = {0.55, 0.55, 0.55},                          /* grey */
  };
  AdMarkState s = state < AD_N_MARKS ? state : AD_MARK_MANUAL;
  for (int k = 0; k < 3; k++)
    rgb[k] = c[s][k];
}

void ad_mark_state_draw(cairo_t *cr, AdMarkState state, double x, double y, double r)
{
  double rgb[3];
  ad_mark_state_rgb(state, rgb);
  cairo_save(cr);
  cairo_new_path(cr);
  switch (state) {
  case AD_MARK_PREDICTED:
    cairo_arc(cr, x, y, r + 1.0, 0, 2 * G_PI);
    cairo_set_line_width(cr, 4.0);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
    cairo_stroke_preserve(cr);
    cairo_set_line_width(cr, 2.0);
    cairo_set_source_rgb(cr, rgb[0] + 0.2, rgb[1] + 0.2, rgb[2] + 0.2);
    cairo_stroke(cr);
    break;
  case AD_MARK_UNCERTAIN:
    cairo_move_to(cr, x, y - 1.3 * r);
    cairo_line_to(cr, x + 1.3 * r, y);
    cairo_line_to(cr, x, y + 1.3 * r);
    cairo_line_to(cr, x - 1.3 * r, y);
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 1.5);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_stroke(cr);
    break;
  case AD_MARK_OCCLUDED:
  case AD_MARK_EXCLUDED:
    cairo_move_to(cr, x - r, y - r);
    cairo_line_to(cr, x + r, y + r);
    cairo_move_to(cr, x + r, y - r);
    cairo_line_to(cr, x - r, y + r);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, 4.5);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_stroke_preserve(cr);
    cairo_set_line_width(cr, 2.5);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_stroke(cr);
    break;
  case AD_MARK_MANUAL:
  case AD_MARK_TRACKED:
  default:
    cairo_arc(cr, x, y, r, 0, 2 * G_PI);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 1.5);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_stroke(cr);
    break;
  }
  cairo_restore(cr);
}

/* ---- drawing ------------------------------------------------------------ */

/* The full-resolution frame scaled by cairo. When only a part of it shows
 * (zoomed in, the loupe), that part is copied to a small surface first:
 * painting the whole 1080p surface made the X backend send all of it to
 * the server on every draw (5 ms a view for the loupe), the part is a few
 * kilobytes. Two pixels of margin keep the bilinear samples the same. */
static void draw_full(AdVideoView *self, cairo_t *cr, double scale, double ox, double oy)
{
  int fw = cairo_image_surface_get_width(self->frame);
  int fh = cairo_image_surface_get_height(self->frame);
  double x1, y1, x2, y2;
  cairo_clip_extents(cr, &x1, &y1, &x2, &y2);
  int i0 = MAX(0, (int)floor((x1 - ox) / scale) - 2);
  int j0 = MAX(0, (int)floor((y1 - oy) / scale) - 2);
  int i1 = MIN(fw, (int)ceil((x2 - ox) / scale) + 2);
  int j1 = MIN(fh, (int)ceil((y2 - oy) / scale) + 2);
  if (i1 <= i0 || j1 <= j0)
    return;
  cairo_surface_t *src = self->frame;
  int sx = 0, sy = 0, sw = fw, sh = fh;
  if ((gint64)(i1 - i0) * (j1 - j0) * 4 < (gint64)fw * fh) {
    cairo_surface_t *part = cairo_image_surface_create(CAIRO_FORMAT_RGB24, i1 - i0, j1 - j0);
    if (cairo_surface_status(part) == CAIRO_STATUS_SUCCESS) {
      cairo_surface_flush(part);
      cairo_surface_flush(self->frame);
      int ps = cairo_image_surface_get_stride(part);
      int fs = cairo_image_surface_get_stride(self->frame);
      const guint8 *from = cairo_image_surface_get_data(self->frame);
      guint8 *to = cairo_image_surface_get_data(part);
      for (int j = j0; j < j1; j++)
        memcpy(to + (gsize)(j - j0) * (gsize)ps, from + (gsize)j * (gsize)fs + (gsize)i0 * 4,
               (gsize)(i1 - i0) * 4);
      cairo_surface_mark_dirty(part);
      src = part, sx = i0, sy = j0, sw = i1 - i0, sh = j1 - j0;
    } else {
      cairo_surface_destroy(part);
    }
  }
  cairo_save(cr);
  cairo_translate(cr, ox, oy);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, src, sx, sy);
  cairo_pattern_set_filter(cairo_get_source(cr),
                           scale >= 2.0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_BILINEAR);
  cairo_rectangle(cr, sx, sy, sw, sh);
  cairo_fill(cr);
  cairo_restore(cr);
  if (src != self->frame)
    cairo_surface_destroy(src);
}

/* The frame and the overlays with the transform (scale, ox, oy). */
static void draw_scene(AdVideoView *self, cairo_t *cr, double scale, double ox, double oy,
                       gboolean labels)
{
  if (self->scaled && scale == self->scale && scale == self->scaled_scale) {
    /* The worker's copy at this very scale: a plain copy (from the
     * server's copy of it when it was sent ahead: ad-video-view-upload.c). */
    cairo_surface_t *up = ad_video_view_uploaded(self->scaled);
    cairo_save(cr);
    cairo_set_source_surface(cr, up ? up : self->scaled, round(ox), round(oy));
    cairo_paint(cr);
    cairo_restore(cr);
  } else {
    /* Another scale (a zoom, the loupe): the full frame, read now if only
     * its reduced copy was. */
    ad_video_view_ensure_full(self);
    if (self->frame)
      draw_full(self, cr, scale, ox, oy);
  }
  for (guint i = 0; i < self->lines->len; i++) {
    const ViewLine *l = &g_array_index(self->lines, ViewLine, i);
    cairo_save(cr);
    cairo_new_path(cr);
    for (gsize k = 0; k < l->n; k++)
      cairo_line_to(cr, ox + l->uv[2 * k] * scale, oy + l->uv[2 * k + 1] * scale);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_width(cr, 3.5);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.5);
    cairo_stroke_preserve(cr);
    cairo_set_line_width(cr, 1.5);
    if (l->style == AD_LINE_EPIPOLAR) {
      static const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_source_rgb(cr, 0x56 / 255.0, 0xB4 / 255.0, 0xE9 / 255.0);
    } else if (l->style == AD_LINE_GUIDE) {
      cairo_set_source_rgb(cr, 0xF0 / 255.0, 0xE4 / 255.0, 0x42 / 255.0);
    } else {
      cairo_set_source_rgb(cr, 0x00 / 255.0, 0x72 / 255.0, 0xB2 / 255.0);
    }
    cairo_stroke(cr);
    cairo_restore(cr);
  }
  if (labels)
    ad_video_view_place_labels(self, scale, ox, oy);
  for (guint i = 0; i < self->points->len; i++) {
    const ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    double x = ox + p->u * scale, y = oy + p->v * scale;
    if (p->highlight) {
      cairo_save(cr);
      cairo_arc(cr, x, y, 2.4 * POINT_RADIUS_PX, 0, 2 * G_PI);
      cairo_set_line_width(cr, 4.5);
      cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
      cairo_stroke_preserve(cr);
      cairo_set_line_width(cr, 2.5);
      cairo_set_source_rgb(cr, 0xF0 / 255.0, 0xE4 / 255.0, 0x42 / 255.0);
      cairo_stroke(cr);
      cairo_restore(cr);
    }
    ad_mark_state_draw(cr, p->state, x, y, POINT_RADIUS_PX);
  }
  if (labels)
    ad_video_view_draw_labels(self, cr, scale, ox, oy);
}

/* The loupe is drawn into a small image of its own and then painted in
 * one operation: drawn straight on the window, its round clip made the X
 * backend read the pixels under it back from the server on every draw. */
static void draw_loupe(AdVideoView *self, cairo_t *wcr, double w, double h)
{
  double u, v;
  ad_video_view_widget_to_image(self, self->px, self->py, &u, &v);
  double cx = self->px + LOUPE_OFFSET_PX, cy = self->py - LOUPE_OFFSET_PX;
  if (cx + LOUPE_RADIUS_PX > w)
    cx = self->px - LOUPE_OFFSET_PX;
  if (cy - LOUPE_RADIUS_PX < 0)
    cy = self->py + LOUPE_OFFSET_PX;
  double s = CLAMP(4.0 * self->scale, 4.0, MAX_SCALE);
  int side = (int)(2 * LOUPE_RADIUS_PX) + 8;
  double x0 = floor(cx - LOUPE_RADIUS_PX) - 4, y0 = floor(cy - LOUPE_RADIUS_PX) - 4;
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, side, side);
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    return;
  }
  cairo_t *cr = cairo_create(img);
  cairo_translate(cr, -x0, -y0);
  cairo_save(cr);
  cairo_arc(cr, cx, cy, LOUPE_RADIUS_PX, 0, 2 * G_PI);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.35);
  cairo_set_line_width(cr, 6.0);
  cairo_stroke_preserve(cr);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_fill_preserve(cr);
  cairo_clip(cr);
  draw_scene(self, cr, s, cx - u * s, cy - v * s, FALSE);
  /* Cross-hair on the pixel under the cursor. */
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_move_to(cr, cx - LOUPE_RADIUS_PX, cy);
  cairo_line_to(cr, cx - 6, cy);
  cairo_move_to(cr, cx + 6, cy);
  cairo_line_to(cr, cx + LOUPE_RADIUS_PX, cy);
  cairo_move_to(cr, cx, cy - LOUPE_RADIUS_PX);
  cairo_line_to(cr, cx, cy - 6);
  cairo_move_to(cr, cx, cy + 6);
  cairo_line_to(cr, cx, cy + LOUPE_RADIUS_PX);
  cairo_stroke(cr);
  cairo_reset_clip(cr);
  cairo_arc(cr, cx, cy, LOUPE_RADIUS_PX, 0, 2 * G_PI);
  cairo_set_line_width(cr, 2.0);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_stroke(cr);
  cairo_restore(cr);
  cairo_destroy(cr);
  cairo_set_source_surface(wcr, img, x0, y0);
  cairo_paint(wcr);
  cairo_surface_destroy(img);
}

gboolean ad_video_view_draw_cb(GtkWidget *widget, cairo_t *cr)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  double w = gtk_widget_get_allocated_width(widget), h = gtk_widget_get_allocated_height(widget);
  cairo_set_source_rgb(cr, 0.17, 0.17, 0.18);
  cairo_paint(cr);
  draw_scene(self, cr, self->scale, self->ox, self->oy, TRUE);
  const char *msg = self->error ? self->error
                    : !self->source ? _("No video")
                    : !self->frame && !self->scaled ? _("Reading the frame…")
                                    : NULL;
  if (msg) {
    PangoLayout *layout = gtk_widget_create_pango_layout(widget, msg);
    int box_w = (int)(w * 0.8); /* the lines are centred within this width */
    pango_layout_set_width(layout, box_w * PANGO_SCALE);
    pango_layout_set_alignment(layout, PANGO_ALIGN_CENTER);
    int lw, lh;
    pango_layout_get_pixel_size(layout, &lw, &lh);
    cairo_move_to(cr, (w - box_w) / 2.0, (h - lh) / 2.0);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    pango_cairo_show_layout(cr, layout);
    g_object_unref(layout);
  }
  if (self->loupe_on && self->pointer_in && self->drag != DRAG_PAN)
    ad_video_view_request_full(self); /* the loupe shows image pixels: read in the worker */
  if (self->loupe_on && self->pointer_in && self->frame && self->drag != DRAG_PAN)
    draw_loupe(self, cr, w, h);
  return FALSE;
}

