/* ad-video-view-labels.c — the markers' labels on the video view
 * (ad-video-view.h): where each goes so that none covers another or a
 * marker, a line to a label that stands off, the labels drawn. Called by
 * ad-video-view-draw.c while it paints the overlays. */
#include "config.h"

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

static double overlap(const double a[4], const double b[4])
{
  double w = MIN(a[2], b[2]) - MAX(a[0], b[0]), h = MIN(a[3], b[3]) - MAX(a[1], b[1]);
  return w > 0 && h > 0 ? w * h : 0;
}

/* The labels' places: beside its marker where it covers no other label or
 * marker (upper right, lower right, upper left, lower left, right, left,
 * above, below: the first free one); failing that, further out in the same
 * eight directions, twice (drawn with a line to its marker); failing
 * that, none — only the current (highlighted) marker's label, placed
 * first, is always drawn (where it covers least). Markers a few pixels
 * apart (UA1–UA3) had their labels stacked unreadably; the static trial's
 * 16 markers at the default zoom covered each other's labels (look6's
 * tour): the list beside the views names every marker. */
#define LABEL_RINGS 3

static void label_candidate(int ring, int k, double x, double y, double w, double h,
                            double b[4])
{
  const double r = POINT_RADIUS_PX;
  if (ring == 0) {
    const double cand[8][2] = {{x + 1.6 * r, y - 3.4 * r},     {x + 1.6 * r, y + 1.0 * r},
                               {x - 1.6 * r - w, y - 3.4 * r}, {x - 1.6 * r - w, y + 1.0 * r},
                               {x + 1.8 * r, y - h / 2},       {x - 1.8 * r - w, y - h / 2},
                               {x - w / 2, y - 1.4 * r - h},   {x - w / 2, y + 1.4 * r}};
    b[0] = cand[k][0], b[1] = cand[k][1];
  } else {
    /* sideways first: the labels standing off make columns beside the
     * markers, their lines short and level */
    static const int dir[8][2] = {{1, 0},  {-1, 0}, {1, -1}, {-1, -1},
                                  {1, 1},  {-1, 1}, {0, -1}, {0, 1}};
    double d = (ring == 1 ? 4.0 : 7.0) * r;
    double ax = x + dir[k][0] * d, ay = y + dir[k][1] * d;
    b[0] = dir[k][0] > 0 ? ax : dir[k][0] < 0 ? ax - w : ax - w / 2;
    b[1] = dir[k][1] > 0 ? ay : dir[k][1] < 0 ? ay - h : ay - h / 2;
  }
  b[2] = b[0] + w, b[3] = b[1] + h;
}

/* A leader line from (x, y) to box b as points every 3 px from the
 * marker's edge (n ≤ cap written to xy); the line ends where box b is
 * nearest. */
static int leader_points(double x, double y, const double b[4], double *xy, int cap)
{
  double tx = CLAMP(x, b[0], b[2]), ty = CLAMP(y, b[1], b[3]);
  double d = hypot(tx - x, ty - y), start = 1.6 * POINT_RADIUS_PX;
  int n = 0;
  for (double t = start; t < d - 1 && n < cap; t += 3, n++)
    xy[2 * n] = x + (tx - x) * t / d, xy[2 * n + 1] = y + (ty - y) * t / d;
  return n;
}

#define LEADER_CAP 64

void ad_video_view_place_labels(AdVideoView *self, double scale, double ox, double oy)
{
  const double r = POINT_RADIUS_PX;
  double vw = gtk_widget_get_allocated_width(GTK_WIDGET(self));
  double vh = gtk_widget_get_allocated_height(GTK_WIDGET(self));
  guint n = self->points->len;
  typedef struct {
    double b[4];
  } Box;
  GArray *taken = g_array_sized_new(FALSE, FALSE, sizeof(Box), 2 * n);
  for (guint i = 0; i < n; i++) {
    ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    double x = ox + p->u * scale, y = oy + p->v * scale;
    Box b = {{x - 1.2 * r, y - 1.2 * r, x + 1.2 * r, y + 1.2 * r}};
    g_array_append_val(taken, b);
    memset(p->box, 0, sizeof p->box);
    p->leader = FALSE;
  }
  /* The highlighted marker first: its label gets the first free place. */
  for (int pass = 0; pass < 2; pass++)
    for (guint i = 0; i < n; i++) {
      ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
      if (!p->label || (pass == 0) != (p->highlight != FALSE))
        continue;
      PangoLayout *layout = label_layout(self, p->label);
      int lw, lh;
      pango_layout_get_pixel_size(layout, &lw, &lh);
      g_object_unref(layout);
      double x = ox + p->u * scale, y = oy + p->v * scale, best = INFINITY, bb[4] = {0};
      int best_ring = 0;
      for (int ring = 0; ring < LABEL_RINGS && best > 0; ring++)
        for (int k = 0; k < 8 && best > 0; k++) {
          double b[4], cover = 0;
          label_candidate(ring, k, x, y, lw, lh, b);
          for (guint j = 0; j < taken->len; j++)
            if (j != i)
              cover += overlap(b, g_array_index(taken, Box, j).b);
          /* a leader line may pass between markers, not through a label
           * or another leader line (the boxes after the markers') */
          double line[2 * LEADER_CAP];
          int nl = ring ? leader_points(x, y, b, line, LEADER_CAP) : 0;
          for (int q = 0; q < nl; q++)
            for (guint j = n; j < taken->len; j++) {
              const double *t = g_array_index(taken, Box, j).b;
              cover += line[2 * q] > t[0] && line[2 * q] < t[2] && line[2 * q + 1] > t[1] &&
                               line[2 * q + 1] < t[3]
                           ? 9.0
                           : 0.0;
            }
          /* off the view: as bad as covering its whole area */
          if (b[0] < 0 || b[1] < 0 || b[2] > vw || b[3] > vh)
            cover += (double)lw * lh;
          if (cover < best - 1e-9)
            best = cover, best_ring = ring, memcpy(bb, b, sizeof b);
        }
      if (best > 0 && !p->highlight)
        continue; /* no free place: no label (the marker list names it) */
      memcpy(p->box, bb, sizeof bb);
      p->leader = best_ring > 0;
      Box placed;
      memcpy(placed.b, p->box, sizeof placed.b);
      g_array_append_val(taken, placed);
      double line[2 * LEADER_CAP];
      int nl = p->leader ? leader_points(x, y, p->box, line, LEADER_CAP) : 0;
      for (int q = 0; q < nl; q++) { /* its line: 3 px squares later labels keep off */
        Box dot = {{line[2 * q] - 1.5, line[2 * q + 1] - 1.5, line[2 * q] + 1.5,
                    line[2 * q + 1] + 1.5}};
        g_array_append_val(taken, dot);
      }
    }
  g_array_unref(taken);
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
