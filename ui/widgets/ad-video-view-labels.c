/* ad-video-view-labels.c — the markers' labels on the video view
 * (ad-video-view.h): where each goes so that none covers another or a
 * marker (ad-label-place.c), a line to a label that stands off, the
 * labels drawn. Called by ad-video-view-draw.c while it paints the
 * overlays. */
#include "config.h"

#include "ad-label-place.h"
#include "ad-video-view-private.h"

#include <math.h>
#include <string.h>

static PangoLayout *label_layout(AdVideoView *self, const char *text)
{
  PangoLayout *layout = gtk_widget_create_pango_layout(GTK_WIDGET(self), text);
  PangoFontDescription *fd = pango_font_description_from_string("Sans Bold 9");
  pango_layout_set_font_description(layout, fd);
  pango_font_description_free(fd);
  return layout;
}

/* The labels' places (ad-label-place.h): markers a few pixels apart
 * (UA1–UA3) had their labels stacked unreadably; a label with no free
 * place is left out (the list beside the views names every marker), the
 * current (highlighted) marker's always drawn. */
void ad_video_view_place_labels(AdVideoView *self, double scale, double ox, double oy)
{
  double vw = gtk_widget_get_allocated_width(GTK_WIDGET(self));
  double vh = gtk_widget_get_allocated_height(GTK_WIDGET(self));
  guint n = self->points->len;
  g_autofree AdLabelSpot *spots = g_new0(AdLabelSpot, MAX(n, 1));
  for (guint i = 0; i < n; i++) {
    const ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    spots[i].x = ox + p->u * scale;
    spots[i].y = oy + p->v * scale;
    spots[i].highlight = p->highlight;
    if (p->label) {
      PangoLayout *layout = label_layout(self, p->label);
      int lw, lh;
      pango_layout_get_pixel_size(layout, &lw, &lh);
      g_object_unref(layout);
      spots[i].w = lw, spots[i].h = lh;
    }
  }
  ad_label_place(spots, n, POINT_RADIUS_PX, vw, vh, 3, FALSE);
  for (guint i = 0; i < n; i++) {
    ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    memcpy(p->box, spots[i].box, sizeof p->box);
    p->leader = spots[i].leader;
  }
}

/* The line from marker (x, y) to its label standing off. */
static void draw_leader(cairo_t *cr, double x, double y, const double box[4])
{
  double tx = CLAMP(x, box[0], box[2]), ty = CLAMP(y, box[1], box[3]);
  double dx = tx - x, dy = ty - y, d = hypot(dx, dy);
  if (d < 1.5 * POINT_RADIUS_PX)
    return;
  double sx = x + dx / d * 1.2 * POINT_RADIUS_PX, sy = y + dy / d * 1.2 * POINT_RADIUS_PX;
  cairo_save(cr);
  cairo_move_to(cr, sx, sy);
  cairo_line_to(cr, tx, ty);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, 3.0);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
  cairo_stroke_preserve(cr);
  cairo_set_line_width(cr, 1.2);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_stroke(cr);
  cairo_restore(cr);
}

static void draw_label(AdVideoView *self, cairo_t *cr, double x, double y, const char *text)
{
  PangoLayout *layout = label_layout(self, text);
  cairo_move_to(cr, x, y);
  pango_cairo_layout_path(cr, layout);
  cairo_set_line_width(cr, 3.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.75);
  cairo_stroke_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  g_object_unref(layout);
}

void ad_video_view_draw_labels(AdVideoView *self, cairo_t *cr, double scale, double ox, double oy)
{
  /* Over every marker (a leader line may cross one). */
  for (guint i = 0; i < self->points->len; i++) {
    const ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    if (!p->label || !(p->box[2] > p->box[0]))
      continue;
    if (p->leader)
      draw_leader(cr, ox + p->u * scale, oy + p->v * scale, p->box);
    draw_label(self, cr, p->box[0], p->box[1], p->label);
  }
}
