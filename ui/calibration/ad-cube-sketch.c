/* ad-cube-sketch.c — the cube drawing of the calibration card (see the
 * header): an oblique projection of the cube's points, the edges of its
 * bounding box, each point's symbol in its state and its id; for a screen
 * reader, a name and the next point as its description. */
#include "config.h"

#include "ad-cube-sketch.h"

#include <glib/gi18n.h>
#include <math.h>

struct _AdCubeSketch {
  GtkDrawingArea parent_instance;
  gsize n;
  char **ids;
  double *xyz;
  AdMarkState *state;
  int current;
};

G_DEFINE_FINAL_TYPE(AdCubeSketch, ad_cube_sketch, GTK_TYPE_DRAWING_AREA)

/* Oblique view from the front-right, above: X towards the viewer. */
static void project(const double p[3], double *x, double *y)
{
  *x = p[1] - 0.55 * p[0];
  *y = -p[2] + 0.35 * p[0] - 0.12 * p[1];
}

static gboolean ad_cube_sketch_draw(GtkWidget *widget, cairo_t *cr)
{
  AdCubeSketch *self = AD_CUBE_SKETCH(widget);
  double w = gtk_widget_get_allocated_width(widget), h = gtk_widget_get_allocated_height(widget);
  if (self->n == 0)
    return FALSE;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (gsize i = 0; i < self->n; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = MIN(lo[k], self->xyz[3 * i + k]);
      hi[k] = MAX(hi[k], self->xyz[3 * i + k]);
    }
  /* Screen box of the bounding box's corners. */
  double corners[8][2], xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int c = 0; c < 8; c++) {
    double p[3] = {c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
    project(p, &corners[c][0], &corners[c][1]);
    xmin = MIN(xmin, corners[c][0]);
    xmax = MAX(xmax, corners[c][0]);
    ymin = MIN(ymin, corners[c][1]);
    ymax = MAX(ymax, corners[c][1]);
  }
  double margin = 18.0;
  double s = MIN((w - 2 * margin) / MAX(xmax - xmin, 1e-9), (h - 2 * margin) / MAX(ymax - ymin, 1e-9));
  double ox = (w - s * (xmax - xmin)) / 2 - s * xmin, oy = (h - s * (ymax - ymin)) / 2 - s * ymin;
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
      cairo_move_to(cr, ox + s * corners[a][0], oy + s * corners[a][1]);
      cairo_line_to(cr, ox + s * corners[b][0], oy + s * corners[b][1]);
    }
  cairo_stroke(cr);
  PangoLayout *layout = gtk_widget_create_pango_layout(widget, NULL);
  PangoFontDescription *fd = pango_font_description_from_string("Sans 7");
  pango_layout_set_font_description(layout, fd);
  pango_font_description_free(fd);
  for (gsize i = 0; i < self->n; i++) {
    double x, y;
    project(&self->xyz[3 * i], &x, &y);
    x = ox + s * x;
    y = oy + s * y;
    AdMarkState st = self->state ? self->state[i] : AD_MARK_PREDICTED;
    if ((int)i == self->current) {
      cairo_arc(cr, x, y, 8.0, 0, 2 * G_PI);
      cairo_set_source_rgb(cr, 0xF0 / 255.0, 0xE4 / 255.0, 0x42 / 255.0);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    }
    ad_mark_state_draw(cr, st, x, y, 3.5);
    pango_layout_set_text(layout, self->ids[i], -1);
    cairo_move_to(cr, x + 5, y - 12);
    cairo_set_source_rgba(cr, fg.red, fg.green, fg.blue, (int)i == self->current ? 1.0 : 0.7);
    pango_cairo_show_layout(cr, layout);
  }
  g_object_unref(layout);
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
