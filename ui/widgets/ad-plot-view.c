/* ad-plot-view.c — the plot widget (see ad-plot-view.h). The widget keeps
 * the data and the toggles; drawing is ad_plot_render() or
 * ad_workspace_render() on the draw handler's cairo_t, nothing else. The
 * workspace mode's data is in ad-plot-view-workspace.c, the mouse and
 * keyboard in ad-plot-view-input.c.
 */
#include "config.h"

#include "ad-plot-view-private.h"

#include "ad-format.h"

#include <glib/gi18n.h>
#include <math.h>

G_DEFINE_FINAL_TYPE(AdPlotView, ad_plot_view, GTK_TYPE_DRAWING_AREA)

static void describe_cursor(AdPlotView *self);

enum { PROP_0, PROP_CURSOR_TIME, N_PROPS };
static GParamSpec *props[N_PROPS];
enum { SERIES_TOGGLED, N_SIGNALS };
static guint signals[N_SIGNALS];

static void series_free(gpointer p)
{
  Series *s = p;
  g_free(s->label);
  g_free(s->y);
  g_free(s->lo);
  g_free(s->hi);
  g_free(s->xyz);
  ad_plot_pyramid_free(s->pyramid);
  g_free(s);
}

/* A long series' min/max pyramid (ad-plot.h): every redraw then costs in
 * proportion to the width, not to the samples (a 10-minute trial at
 * 1000 Hz is 600 001 of them). Short series do without. */
#define PYRAMID_MIN_SAMPLES 4096

static void series_index(Series *s)
{
  ad_plot_pyramid_free(s->pyramid);
  s->pyramid = s->y && s->n >= PYRAMID_MIN_SAMPLES ? ad_plot_pyramid_new(s->y, s->lo, s->hi, s->n)
                                                  : NULL;
}

static void free_labels(GArray *a, gsize label_offset)
{
  for (guint i = 0; i < a->len; i++)
    g_free(*(char **)(void *)(a->data + (gsize)i * g_array_get_element_size(a) + label_offset));
  g_array_set_size(a, 0);
}

void ad_plot_view_clear(AdPlotView *self)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self));
  g_ptr_array_set_size(self->series, 0);
  free_labels(self->ranges, G_STRUCT_OFFSET(AdPlotRange, label));
  free_labels(self->phases, G_STRUCT_OFFSET(AdPlotPhase, label));
  free_labels(self->controls, G_STRUCT_OFFSET(AdWorkspaceControl, label));
  g_clear_pointer(&self->hull, g_free);
  self->n_hull = 0;
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

/* Builds the description from what the view holds (borrowed pointers). */
static void build_plot(AdPlotView *self)
{
  AdPlot *p = &self->plot;
  *p = ad_plot_default();
  p->title = self->title;
  p->x_label = self->x_label;
  p->y_label = self->y_label;
  p->empty_text = self->empty_text;
  p->cursor_t_s = self->cursor_t_s;
  guint n = MIN(self->series->len, AD_PLOT_MAX_SERIES);
  for (guint i = 0; i < n; i++) {
    const Series *s = g_ptr_array_index(self->series, i);
    self->plot_series[i] = (AdPlotSeries){.label = s->label, .n = s->n, .t0_s = s->t0_s,
                                          .rate_hz = s->rate_hz, .y = s->y, .lo = s->lo,
                                          .hi = s->hi, .color = s->color, .style = s->style,
                                          .hidden = !s->visible, .pyramid = s->pyramid};
  }
  p->series = self->plot_series;
  p->n_series = n;
  p->ranges = (const AdPlotRange *)(void *)self->ranges->data;
  p->n_ranges = self->ranges->len;
  p->phases = (const AdPlotPhase *)(void *)self->phases->data;
  p->n_phases = self->phases->len;
}

/* The theme's font family, and a size a little under its body text, in
 * pixels (the renderer's user units on screen). */
static void theme_font(AdPlotView *self, const char **family, double *size)
{
  *family = NULL;
  *size = 0;
  GtkStyleContext *sc = gtk_widget_get_style_context(GTK_WIDGET(self));
  PangoFontDescription *fd = NULL;
  gtk_style_context_get(sc, gtk_style_context_get_state(sc), "font", &fd, NULL);
  if (!fd)
    return;
  double px = pango_font_description_get_size(fd) / (double)PANGO_SCALE;
  if (!pango_font_description_get_size_is_absolute(fd)) {
    GdkScreen *screen = gtk_widget_get_screen(GTK_WIDGET(self));
    double dpi = screen ? gdk_screen_get_resolution(screen) : 96;
    px *= (dpi > 0 ? dpi : 96) / 72.0;
  }
  g_free(self->font_family);
  self->font_family = g_strdup(pango_font_description_get_family(fd));
  *family = self->font_family;
  *size = px > 0 ? 0.88 * px : 0;
  pango_font_description_free(fd);
}

void ad_plot_view_render(AdPlotView *self, cairo_t *cr, double w, double h)
{
  const char *family;
  double size;
  theme_font(self, &family, &size);
  if (self->workspace) {
    AdWorkspace ws;
    ad_plot_view_build_workspace(self, &ws);
    ws.font_family = family;
    ws.font_size = size;
    ad_workspace_render(cr, &ws, w, h);
  } else {
    build_plot(self);
    self->plot.font_family = family;
    self->plot.font_size = size;
    ad_plot_render_layout(cr, &self->plot, w, h, &self->layout);
  }
}

static gboolean on_draw(GtkWidget *w, cairo_t *cr)
{
  ad_plot_view_render(AD_PLOT_VIEW(w), cr, gtk_widget_get_allocated_width(w),
                      gtk_widget_get_allocated_height(w));
  if (gtk_widget_has_visible_focus(w)) {
    GtkStyleContext *sc = gtk_widget_get_style_context(w);
    gtk_render_focus(sc, cr, 1, 1, gtk_widget_get_allocated_width(w) - 2,
                     gtk_widget_get_allocated_height(w) - 2);
  }
  return FALSE;
}

static void get_property(GObject *o, guint id, GValue *v, GParamSpec *ps)
{
  AdPlotView *self = AD_PLOT_VIEW(o);
  if (id == PROP_CURSOR_TIME)
    g_value_set_double(v, isnan(self->cursor_t_s) ? AD_NO_CURSOR : self->cursor_t_s);
  else
    G_OBJECT_WARN_INVALID_PROPERTY_ID(o, id, ps);
}

static void set_property(GObject *o, guint id, const GValue *v, GParamSpec *ps)
{
  if (id == PROP_CURSOR_TIME)
    ad_plot_view_set_cursor_time(AD_PLOT_VIEW(o), g_value_get_double(v) <= AD_NO_CURSOR ? (double)NAN : g_value_get_double(v));
  else
    G_OBJECT_WARN_INVALID_PROPERTY_ID(o, id, ps);
}

static void finalize(GObject *o)
{
  AdPlotView *self = AD_PLOT_VIEW(o);
  ad_plot_view_clear(self);
  g_ptr_array_unref(self->series);
  g_array_unref(self->ranges);
  g_array_unref(self->phases);
  g_array_unref(self->controls);
  g_free(self->title);
  g_free(self->x_label);
  g_free(self->y_label);
  g_free(self->empty_text);
  g_free(self->font_family);
  G_OBJECT_CLASS(ad_plot_view_parent_class)->finalize(o);
}

static void ad_plot_view_class_init(AdPlotViewClass *klass)
{
  GObjectClass *oc = G_OBJECT_CLASS(klass);
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  oc->finalize = finalize;
  oc->get_property = get_property;
  oc->set_property = set_property;
  wc->draw = on_draw;
  ad_plot_view_input_class_init(wc);
  props[PROP_CURSOR_TIME] = g_param_spec_double(
      "cursor-time", "Cursor time", "Time of the cursor in s (trial time), -G_MAXDOUBLE for none",
      -G_MAXDOUBLE, G_MAXDOUBLE, AD_NO_CURSOR, G_PARAM_READWRITE | G_PARAM_EXPLICIT_NOTIFY |
                                        G_PARAM_STATIC_STRINGS);
  g_object_class_install_properties(oc, N_PROPS, props);
  signals[SERIES_TOGGLED] = g_signal_new("series-toggled", G_TYPE_FROM_CLASS(klass),
                                         G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE,
                                         1, G_TYPE_UINT);
}

static void ad_plot_view_init(AdPlotView *self)
{
  self->series = g_ptr_array_new_with_free_func(series_free);
  self->ranges = g_array_new(FALSE, TRUE, sizeof(AdPlotRange));
  self->phases = g_array_new(FALSE, TRUE, sizeof(AdPlotPhase));
  self->controls = g_array_new(FALSE, TRUE, sizeof(AdWorkspaceControl));
  self->words = ad_workspace_default();
  self->cursor_t_s = NAN;
  describe_cursor(self);
  gtk_widget_set_can_focus(GTK_WIDGET(self), TRUE);
  gtk_widget_add_events(GTK_WIDGET(self), GDK_BUTTON_PRESS_MASK | GDK_BUTTON_RELEASE_MASK |
                                              GDK_BUTTON1_MOTION_MASK | GDK_KEY_PRESS_MASK);
  gtk_widget_set_size_request(GTK_WIDGET(self), 320, 240);
}

GtkWidget *ad_plot_view_new(void)
{
  return g_object_new(AD_TYPE_PLOT_VIEW, NULL);
}

void ad_plot_view_set_workspace_mode(AdPlotView *self, gboolean workspace)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self));
  self->workspace = workspace;
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

void ad_plot_view_set_labels(AdPlotView *self, const char *title, const char *x_label,
                             const char *y_label, const char *empty_text)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self));
  g_free(self->title);
  g_free(self->x_label);
  g_free(self->y_label);
  g_free(self->empty_text);
  self->title = g_strdup(title);
  self->x_label = g_strdup(x_label);
  self->y_label = g_strdup(y_label);
  self->empty_text = g_strdup(empty_text);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

Series *ad_plot_view_series_new(const char *label, double t0_s, double rate_hz, gsize n,
                          AdColor color, AdLineStyle style)
{
  Series *s = g_new0(Series, 1);
  s->label = g_strdup(label);
  s->t0_s = t0_s;
  s->rate_hz = rate_hz > 0 ? rate_hz : 1;
  s->n = n;
  s->color = color;
  s->style = style;
  s->visible = TRUE;
  return s;
}

guint ad_plot_view_add_series(AdPlotView *self, const char *label, double t0_s, double rate_hz,
                              const double *y, gsize n, AdColor color, AdLineStyle style)
{
  g_return_val_if_fail(AD_IS_PLOT_VIEW(self), 0);
  Series *s = ad_plot_view_series_new(label, t0_s, rate_hz, n, color, style);
  s->y = g_memdup2(y, n * sizeof *y);
  series_index(s);
  g_ptr_array_add(self->series, s);
  gtk_widget_queue_draw(GTK_WIDGET(self));
  return self->series->len - 1;
}

void ad_plot_view_set_band(AdPlotView *self, guint i, const double *lo, const double *hi)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self) && i < self->series->len);
  Series *s = g_ptr_array_index(self->series, i);
  g_free(s->lo);
  g_free(s->hi);
  s->lo = g_memdup2(lo, s->n * sizeof *lo);
  s->hi = g_memdup2(hi, s->n * sizeof *hi);
  series_index(s);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

void ad_plot_view_add_range(AdPlotView *self, const char *label, double y_lo, double y_hi,
                            AdColor color)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self));
  AdPlotRange r = {g_strdup(label), y_lo, y_hi, color, 0, FALSE};
  g_array_append_val(self->ranges, r);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

void ad_plot_view_add_series_range(AdPlotView *self, guint i, const char *label, double y_lo,
                                   double y_hi)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self) && i < self->series->len);
  const Series *s = g_ptr_array_index(self->series, i);
  AdPlotRange r = {g_strdup(label), y_lo, y_hi, s->color, (int)i + 1, TRUE};
  g_array_append_val(self->ranges, r);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

void ad_plot_view_add_phase(AdPlotView *self, const char *label, double t_start_s,
                            double t_end_s)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self));
  AdPlotPhase ph = {g_strdup(label), t_start_s, t_end_s};
  g_array_append_val(self->phases, ph);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

guint ad_plot_view_get_n_series(AdPlotView *self)
{
  g_return_val_if_fail(AD_IS_PLOT_VIEW(self), 0);
  return self->series->len;
}

const char *ad_plot_view_get_series_label(AdPlotView *self, guint i)
{
  g_return_val_if_fail(AD_IS_PLOT_VIEW(self) && i < self->series->len, NULL);
  return ((Series *)g_ptr_array_index(self->series, i))->label;
}

gboolean ad_plot_view_get_series_visible(AdPlotView *self, guint i)
{
  g_return_val_if_fail(AD_IS_PLOT_VIEW(self) && i < self->series->len, FALSE);
  return ((Series *)g_ptr_array_index(self->series, i))->visible;
}

void ad_plot_view_set_series_visible(AdPlotView *self, guint i, gboolean visible)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self) && i < self->series->len);
  Series *s = g_ptr_array_index(self->series, i);
  if (s->visible == !!visible)
    return;
  s->visible = !!visible;
  gtk_widget_queue_draw(GTK_WIDGET(self));
  g_signal_emit(self, signals[SERIES_TOGGLED], 0, i);
}

/* The cursor in words for a screen reader (and the end-to-end tests). */
static void describe_cursor(AdPlotView *self)
{
  g_autofree char *t = ad_format_number(self->cursor_t_s, 3);
  g_autofree char *d =
      isfinite(self->cursor_t_s)
          /* Translators: accessible description of a plot: where its time
           * cursor is, seconds (the number with the decimal separator) */
          ? g_strdup_printf(_("Time cursor at %s s"), t)
          : g_strdup(_("No time cursor"));
  atk_object_set_description(gtk_widget_get_accessible(GTK_WIDGET(self)), d);
}

double ad_plot_view_get_cursor_time(AdPlotView *self)
{
  g_return_val_if_fail(AD_IS_PLOT_VIEW(self), NAN);
  return self->cursor_t_s;
}

void ad_plot_view_set_cursor_time(AdPlotView *self, double t_s)
{
  g_return_if_fail(AD_IS_PLOT_VIEW(self));
  if (self->cursor_t_s == t_s || (isnan(self->cursor_t_s) && isnan(t_s)))
    return;
  self->cursor_t_s = t_s;
  describe_cursor(self);
  gtk_widget_queue_draw(GTK_WIDGET(self));
  g_object_notify_by_pspec(G_OBJECT(self), props[PROP_CURSOR_TIME]);
}

const AdPlot *ad_plot_view_get_plot(AdPlotView *self)
{
  g_return_val_if_fail(AD_IS_PLOT_VIEW(self), NULL);
  build_plot(self);
  return &self->plot;
}

const AdPlotLayout *ad_plot_view_get_layout(AdPlotView *self)
{
  g_return_val_if_fail(AD_IS_PLOT_VIEW(self), NULL);
  return &self->layout;
}

