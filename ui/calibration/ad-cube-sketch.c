/* ad-cube-sketch.c — the cube drawing of the calibration card (see the
 * header): the cube's points projected as the card's camera sees them (its
 * DLT, dlt.h's model without the lens terms) or, without one, in a fixed
 * oblique view; the edges of its bounding box, each point's symbol in its
 * state and its id, the ids placed apart as the digitiser's labels
 * (ad-label-place.h; the top row's crowded where the camera sees the top
 * face almost edge-on); for a screen reader, a name and the next point as
 * its description. */
#include "config.h"

#include "ad-cube-sketch.h"

#include "ad-label-place.h"
#include "armdyn/dlt.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

struct _AdCubeSketch {
  GtkDrawingArea parent_instance;
  gsize n;
  char **ids;
  double *xyz;
  AdMarkState *state;
  int current;
  gboolean has_view;
  AdDltCamera view; /* the camera's DLT L1..L11 when has_view (no lens terms) */
  char *caption; /* drawn under the cube, or NULL */
};

G_DEFINE_FINAL_TYPE(AdCubeSketch, ad_cube_sketch, GTK_TYPE_DRAWING_AREA)

/* Oblique view from the front-right, above: X towards the viewer. */
static void project_oblique(const double p[3], double *x, double *y)
{
  *x = p[1] - 0.55 * p[0];
  *y = -p[2] + 0.35 * p[0] - 0.12 * p[1];
}

/* The camera's image point of p (px, v down: the screen's way), from the
 * linear DLT; FALSE when p is not in front of the camera: not on the side
 * of its principal plane where the lab origin, a corner of the cube, is
 * (R = 1 there, dlt.h). */
static gboolean project_dlt(const AdDltCamera *cam, const double p[3], double *x, double *y)
{
  const double *L = cam->L;
  if (!(L[8] * p[0] + L[9] * p[1] + L[10] * p[2] + 1.0 > 1e-9))
    return FALSE;
  return ad_dlt_project_linear(cam, ad_v3(p[0], p[1], p[2]), x, y) == 0;
}

/* The drawing's layout in a w × h widget: the n points' positions (pt,
 * n × 2) and the bounding box's 8 corners' (corners), scaled to fit with a
 * margin. The camera's view when it has one and sees every corner in
 * front of it, else the oblique one. FALSE when there is nothing to draw. */
static gboolean layout_points(AdCubeSketch *self, double w, double h, double *pt,
                              double corners[8][2])
{
  if (self->n == 0)
    return FALSE;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (gsize i = 0; i < self->n; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = MIN(lo[k], self->xyz[3 * i + k]);
      hi[k] = MAX(hi[k], self->xyz[3 * i + k]);
    }
  gboolean camera = self->has_view;
  for (int pass = 0; pass < 2; pass++) {
    gboolean ok = TRUE;
    for (int c = 0; c < 8 && ok; c++) {
      double p[3] = {c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
      if (camera)
        ok = project_dlt(&self->view, p, &corners[c][0], &corners[c][1]);
      else
        project_oblique(p, &corners[c][0], &corners[c][1]);
    }
    for (gsize i = 0; i < self->n && ok; i++) {
      if (camera)
        ok = project_dlt(&self->view, &self->xyz[3 * i], &pt[2 * i], &pt[2 * i + 1]);
      else
        project_oblique(&self->xyz[3 * i], &pt[2 * i], &pt[2 * i + 1]);
    }
    if (ok)
      break;
    camera = FALSE; /* a view that puts the cube behind the camera tells nothing */
  }
  /* Screen box of the bounding box's corners. */
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int c = 0; c < 8; c++) {
    xmin = MIN(xmin, corners[c][0]);
    xmax = MAX(xmax, corners[c][0]);
    ymin = MIN(ymin, corners[c][1]);
    ymax = MAX(ymax, corners[c][1]);
  }
  double margin = 18.0;
  double s = MIN((w - 2 * margin) / MAX(xmax - xmin, 1e-9), (h - 2 * margin) / MAX(ymax - ymin, 1e-9));
  double ox = (w - s * (xmax - xmin)) / 2 - s * xmin, oy = (h - s * (ymax - ymin)) / 2 - s * ymin;
  for (int c = 0; c < 8; c++) {
    corners[c][0] = ox + s * corners[c][0];
    corners[c][1] = oy + s * corners[c][1];
  }
  for (gsize i = 0; i < self->n; i++) {
    pt[2 * i] = ox + s * pt[2 * i];
    pt[2 * i + 1] = oy + s * pt[2 * i + 1];
  }
  return TRUE;
}

#define SYMBOL_RADIUS_PX 3.5

static PangoLayout *id_layout(AdCubeSketch *self)
{
  PangoLayout *layout = gtk_widget_create_pango_layout(GTK_WIDGET(self), NULL);
  PangoFontDescription *fd = pango_font_description_from_string("Sans 7");
  pango_layout_set_font_description(layout, fd);
  pango_font_description_free(fd);
  return layout;
}

/* The ids' boxes (spots, n) for the points at pt in a w × h drawing, the
 * next point's first; every id has one, where it covers least when no
 * place is free. */
static void place_ids(AdCubeSketch *self, const double *pt, double w, double h,
                      AdLabelSpot *spots)
{
  PangoLayout *layout = id_layout(self);
  for (gsize i = 0; i < self->n; i++) {
    int lw, lh;
    pango_layout_set_text(layout, self->ids[i], -1);
    pango_layout_get_pixel_size(layout, &lw, &lh);
    spots[i] = (AdLabelSpot){.x = pt[2 * i], .y = pt[2 * i + 1], .w = lw, .h = lh,
                             .highlight = (int)i == self->current};
  }
  g_object_unref(layout);
  /* every id drawn (the technician clicks the points in their order),
   * none further out than 13 symbol radii (45 px; 64 px along a diagonal) */
  ad_label_place(spots, (guint)self->n, SYMBOL_RADIUS_PX, w, h, 5, TRUE);
}

/* The caption wrapped to the widget's width w, centred (NULL: none), and
 * its height in px. */
static PangoLayout *caption_layout(AdCubeSketch *self, double w, int *height)
{
  *height = 0;
  if (!self->caption || !*self->caption)
    return NULL;
  PangoLayout *l = id_layout(self); /* the ids' font */
  pango_layout_set_text(l, self->caption, -1);
  pango_layout_set_width(l, (int)(MAX(w - 4, 1) * PANGO_SCALE));
  pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
  pango_layout_set_alignment(l, PANGO_ALIGN_CENTER);
  pango_layout_get_pixel_size(l, NULL, height);
  return l;
}

static gboolean ad_cube_sketch_draw(GtkWidget *widget, cairo_t *cr)
{
  AdCubeSketch *self = AD_CUBE_SKETCH(widget);
  double w = gtk_widget_get_allocated_width(widget), h = gtk_widget_get_allocated_height(widget);
  double corners[8][2];
  g_autofree double *pt = g_new(double, 2 * self->n + 2);
  int cap_h;
  PangoLayout *cap = caption_layout(self, w, &cap_h);
  if (!layout_points(self, w, h - cap_h, pt, corners)) {
    g_clear_object(&cap);
    return FALSE;
  }
  GtkStyleContext *ctx = gtk_widget_get_style_context(widget);
  GdkRGBA fg;
  gtk_style_context_get_color(ctx, gtk_style_context_get_state(ctx), &fg);
  cairo_set_source_rgba(cr, fg.red, fg.green, fg.blue, 0.35);
  cairo_set_line_width(cr, 1.2);
  for (int a = 0; a < 8; a++)
    for (int b = a + 1; b < 8; b++) {
      int d = a ^ b;
      if (d != 1 && d != 2 && d != 4)
        continue; /* an edge joins corners that differ in one axis */
      cairo_move_to(cr, corners[a][0], corners[a][1]);
      cairo_line_to(cr, corners[b][0], corners[b][1]);
    }
  cairo_stroke(cr);
  g_autofree AdLabelSpot *spots = g_new0(AdLabelSpot, self->n + 1);
  place_ids(self, pt, w, h - cap_h, spots);
  PangoLayout *layout = id_layout(self);
  for (gsize i = 0; i < self->n; i++) {
    double x = pt[2 * i], y = pt[2 * i + 1];
    AdMarkState st = self->state ? self->state[i] : AD_MARK_PREDICTED;
    if ((int)i == self->current) {
      cairo_arc(cr, x, y, 8.0, 0, 2 * G_PI);
      cairo_set_source_rgb(cr, 0xF0 / 255.0, 0xE4 / 255.0, 0x42 / 255.0);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    }
    ad_mark_state_draw(cr, st, x, y, SYMBOL_RADIUS_PX);
  }
  for (gsize i = 0; i < self->n; i++) {
    const AdLabelSpot *sp = &spots[i];
    if (!(sp->box[2] > sp->box[0]))
      continue;
    double alpha = (int)i == self->current ? 1.0 : 0.7;
    cairo_set_source_rgba(cr, fg.red, fg.green, fg.blue, 0.6 * alpha);
    if (sp->leader) { /* dotted, not to be taken for an edge of the cube */
      const double dots[2] = {1.0, 2.0};
      cairo_set_dash(cr, dots, 2, 0);
      cairo_set_line_width(cr, 1.0);
      cairo_move_to(cr, sp->x, sp->y);
      cairo_line_to(cr, CLAMP(sp->x, sp->box[0], sp->box[2]),
                    CLAMP(sp->y, sp->box[1], sp->box[3]));
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
    }
    pango_layout_set_text(layout, self->ids[i], -1);
    cairo_move_to(cr, sp->box[0], sp->box[1]);
    cairo_set_source_rgba(cr, fg.red, fg.green, fg.blue, alpha);
    pango_cairo_show_layout(cr, layout);
  }
  g_object_unref(layout);
  if (cap) {
    cairo_move_to(cr, 2, h - cap_h);
    cairo_set_source_rgba(cr, fg.red, fg.green, fg.blue, 0.7);
    pango_cairo_show_layout(cr, cap);
    g_object_unref(cap);
  }
  return FALSE;
}

void ad_cube_sketch_set_cube(AdCubeSketch *self, gsize n, const char *const *ids,
                             const double *xyz)
{
  g_return_if_fail(AD_IS_CUBE_SKETCH(self));
  g_strfreev(self->ids);
  g_free(self->xyz);
  g_free(self->state);
  self->n = n;
  self->ids = g_new0(char *, n + 1);
  for (gsize i = 0; i < n; i++)
    self->ids[i] = g_strdup(ids[i]);
  self->xyz = g_memdup2(xyz, n * 3 * sizeof *xyz);
  self->state = NULL;
  self->current = -1;
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

void ad_cube_sketch_set_view(AdCubeSketch *self, const double *L, const char *caption)
{
  g_return_if_fail(AD_IS_CUBE_SKETCH(self));
  self->has_view = L != NULL;
  if (L) {
    self->view = (AdDltCamera){0};
    memcpy(self->view.L, L, sizeof self->view.L);
  }
  g_free(self->caption);
  self->caption = g_strdup(caption);
  gtk_widget_set_tooltip_text(GTK_WIDGET(self), caption);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

/* The points' places (n × 2, g_free) in the widget as allocated, and the
 * drawing's size above the caption; NULL when there is nothing drawn. */
static double *allocated_points(AdCubeSketch *self, double *width, double *height)
{
  GtkWidget *w = GTK_WIDGET(self);
  double corners[8][2];
  *width = gtk_widget_get_allocated_width(w);
  int cap_h;
  g_autoptr(PangoLayout) cap = caption_layout(self, *width, &cap_h);
  *height = gtk_widget_get_allocated_height(w) - cap_h;
  double *pt = g_new(double, 2 * self->n + 2);
  if (!layout_points(self, *width, *height, pt, corners))
    g_clear_pointer(&pt, g_free);
  return pt;
}

gboolean ad_cube_sketch_get_point(AdCubeSketch *self, gsize i, double *x, double *y)
{
  g_return_val_if_fail(AD_IS_CUBE_SKETCH(self), FALSE);
  double width, height;
  g_autofree double *pt = i < self->n ? allocated_points(self, &width, &height) : NULL;
  if (!pt)
    return FALSE;
  *x = pt[2 * i];
  *y = pt[2 * i + 1];
  return TRUE;
}

gboolean ad_cube_sketch_get_label_box(AdCubeSketch *self, gsize i, double box[4])
{
  g_return_val_if_fail(AD_IS_CUBE_SKETCH(self), FALSE);
  double width, height;
  g_autofree double *pt = i < self->n ? allocated_points(self, &width, &height) : NULL;
  if (!pt)
    return FALSE;
  g_autofree AdLabelSpot *spots = g_new0(AdLabelSpot, self->n + 1);
  place_ids(self, pt, width, height, spots);
  memcpy(box, spots[i].box, 4 * sizeof *box);
  return box[2] > box[0];
}

void ad_cube_sketch_set_states(AdCubeSketch *self, const AdMarkState *state, int current)
{
  g_return_if_fail(AD_IS_CUBE_SKETCH(self));
  g_free(self->state);
  self->state = self->n ? g_memdup2(state, self->n * sizeof *state) : NULL;
  self->current = current;
  AtkObject *acc = gtk_widget_get_accessible(GTK_WIDGET(self));
  if (acc) {
    /* Translators: accessible description of the cube sketch; %s is a point's id */
    g_autofree char *next = current >= 0 && (gsize)current < self->n
                                ? g_strdup_printf(_("Next: point %s"), self->ids[current])
                                : NULL;
    atk_object_set_description(acc, next ? next : "");
  }
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

static void ad_cube_sketch_finalize(GObject *object)
{
  AdCubeSketch *self = AD_CUBE_SKETCH(object);
  g_strfreev(self->ids);
  g_free(self->xyz);
  g_free(self->state);
  g_free(self->caption);
  G_OBJECT_CLASS(ad_cube_sketch_parent_class)->finalize(object);
}

static void ad_cube_sketch_class_init(AdCubeSketchClass *klass)
{
  G_OBJECT_CLASS(klass)->finalize = ad_cube_sketch_finalize;
  GTK_WIDGET_CLASS(klass)->draw = ad_cube_sketch_draw;
}

static void ad_cube_sketch_init(AdCubeSketch *self)
{
  self->current = -1;
  gtk_widget_set_size_request(GTK_WIDGET(self), 200, 150);
  AtkObject *acc = gtk_widget_get_accessible(GTK_WIDGET(self));
  if (acc)
    atk_object_set_name(acc, _("Sketch of the calibration cube"));
}

GtkWidget *ad_cube_sketch_new(void)
{
  return g_object_new(AD_TYPE_CUBE_SKETCH, NULL);
}
