/* ad-report-preview.c — the Report screen's page preview and its zoom
 * (part of AdReportScreen, ad-report-screen-private.h): the whole page in
 * the space there is; the page's width filling the preview, scrolled up
 * and down; or 100 %, the printed size at the screen's resolution,
 * scrolled both ways. At 1366 px the whole page is about 450 px wide and
 * its 9 pt text cannot be read (look11); fit width or 100 % can.
 *
 * The page is drawn by the report renderer only (ad_report_doc_draw_page),
 * scaled; the zoom changes the scale and the drawing area's size inside a
 * GtkScrolledWindow, nothing in the page.
 */
#include "config.h"

#include "ad-report-screen-private.h"

#include <glib/gi18n.h>
#include <math.h>
#include <stdlib.h>

#define PAD_PX 16.0 /* around the sheet */

static const char *const zoom_ids[] = {"page", "width", "actual"};

/* The page's scale (px per pt) in a preview W px wide, H px high. */
static double zoom_scale(const AdReportScreen *self, double W, double H)
{
  switch (self->zoom) {
  case AD_REPORT_ZOOM_WIDTH:
    return (W - 2 * PAD_PX) / AD_REPORT_PAGE_WIDTH;
  case AD_REPORT_ZOOM_ACTUAL: {
    /* Points are 1/72 in; the screen says how many px an inch is. */
    GdkScreen *screen = gtk_widget_get_screen(self->preview);
    double dpi = screen ? gdk_screen_get_resolution(screen) : -1.0;
    return (dpi > 0 ? dpi : 96.0) / 72.0;
  }
  case AD_REPORT_ZOOM_PAGE:
  default:
    return MIN((W - 2 * PAD_PX) / AD_REPORT_PAGE_WIDTH, (H - 2 * PAD_PX) / AD_REPORT_PAGE_HEIGHT);
  }
}

gboolean ad_report_preview_draw(GtkWidget *w, cairo_t *cr, AdReportScreen *self)
{
  double W = gtk_widget_get_allocated_width(w), H = gtk_widget_get_allocated_height(w);
  GtkStyleContext *sc = gtk_widget_get_style_context(w);
  gtk_render_background(sc, cr, 0, 0, W, H);
  if (!self->doc) {
    PangoLayout *l = gtk_widget_create_pango_layout(w, self->message ? self->message : "");
    pango_layout_set_width(l, (int)((W - 48) * PANGO_SCALE));
    pango_layout_set_alignment(l, PANGO_ALIGN_CENTER);
    pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
    int th;
    pango_layout_get_pixel_size(l, NULL, &th);
    gtk_render_layout(sc, cr, 24, (H - th) / 2, l);
    g_object_unref(l);
    return FALSE;
  }
  double s = zoom_scale(self, W, H);
  if (s <= 0)
    return FALSE;
  double pw = AD_REPORT_PAGE_WIDTH * s, ph = AD_REPORT_PAGE_HEIGHT * s;
  /* Centred where it fits; from the top-left margin where it does not. */
  double x = MAX(PAD_PX, (W - pw) / 2), y = MAX(PAD_PX, (H - ph) / 2);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.18); /* the sheet's shadow */
  cairo_rectangle(cr, x + 2, y + 3, pw, ph);
  cairo_fill(cr);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, s, s);
  cairo_rectangle(cr, 0, 0, AD_REPORT_PAGE_WIDTH, AD_REPORT_PAGE_HEIGHT);
  cairo_clip(cr);
  ad_report_doc_draw_page(self->doc, cr, self->page);
  cairo_restore(cr);
  return FALSE;
}

/* The drawing area's size for the zoom: the viewport's (whole page), the
 * page's height at the viewport's width (fit width), the page's (100 %). */
static gboolean resize(gpointer data)
{
  AdReportScreen *self = data;
  self->resize_source = 0;
  int want_w = 300, want_h = 400; /* the smallest preview (whole page) */
  if (self->doc && self->zoom != AD_REPORT_ZOOM_PAGE) {
    double W = gtk_widget_get_allocated_width(self->scroller);
    double s = zoom_scale(self, W, 0);
    want_h = (int)ceil(AD_REPORT_PAGE_HEIGHT * s + 2 * PAD_PX);
    if (self->zoom == AD_REPORT_ZOOM_ACTUAL)
      want_w = (int)ceil(AD_REPORT_PAGE_WIDTH * s + 2 * PAD_PX);
  }
  int w, h;
  gtk_widget_get_size_request(self->preview, &w, &h);
  if (w != want_w || abs(h - want_h) > 1)
    gtk_widget_set_size_request(self->preview, want_w, want_h);
  gtk_widget_queue_draw(self->preview);
  return G_SOURCE_REMOVE;
}

/* Not during the allocation itself: a new size request then is GTK's
 * "resize during size allocation". */
static void on_scroller_allocated(GtkWidget *w, GdkRectangle *a, AdReportScreen *self)
{
  if (self->zoom == AD_REPORT_ZOOM_WIDTH && !self->resize_source)
    self->resize_source = g_idle_add(resize, self);
}

void ad_report_screen_set_zoom(AdReportScreen *self, AdReportZoom zoom)
{
  g_return_if_fail(AD_IS_REPORT_SCREEN(self));
  zoom = CLAMP(zoom, AD_REPORT_ZOOM_PAGE, AD_REPORT_ZOOM_ACTUAL);
  self->zoom = zoom;
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(self->scroller),
                                 zoom == AD_REPORT_ZOOM_ACTUAL ? GTK_POLICY_AUTOMATIC
                                                               : GTK_POLICY_NEVER,
                                 zoom == AD_REPORT_ZOOM_PAGE ? GTK_POLICY_NEVER
                                                             : GTK_POLICY_AUTOMATIC);
  if (g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->zoom_combo)),
                zoom_ids[zoom]) != 0)
    gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->zoom_combo), zoom_ids[zoom]);
  g_clear_handle_id(&self->resize_source, g_source_remove);
  resize(self);
}

AdReportZoom ad_report_screen_get_zoom(AdReportScreen *self)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), AD_REPORT_ZOOM_PAGE);
  return self->zoom;
}

void ad_report_preview_top(AdReportScreen *self)
{
  GtkScrolledWindow *sw = GTK_SCROLLED_WINDOW(self->scroller);
  gtk_adjustment_set_value(gtk_scrolled_window_get_vadjustment(sw), 0);
  gtk_adjustment_set_value(gtk_scrolled_window_get_hadjustment(sw), 0);
  if (self->zoom != AD_REPORT_ZOOM_PAGE)
    resize(self); /* a report without pages has no page size */
}

static void on_zoom_chosen(GtkComboBox *combo, AdReportScreen *self)
{
  const char *id = gtk_combo_box_get_active_id(combo);
  for (int z = AD_REPORT_ZOOM_PAGE; z <= AD_REPORT_ZOOM_ACTUAL; z++)
    if (g_strcmp0(id, zoom_ids[z]) == 0 && (AdReportZoom)z != self->zoom)
      ad_report_screen_set_zoom(self, (AdReportZoom)z);
}

GtkWidget *ad_report_preview_build(AdReportScreen *self)
{
  self->scroller = gtk_scrolled_window_new(NULL, NULL);
  gtk_widget_set_vexpand(self->scroller, TRUE);
  gtk_widget_set_hexpand(self->scroller, TRUE);
  gtk_container_add(GTK_CONTAINER(self->scroller), self->preview);
  g_signal_connect(self->scroller, "size-allocate", G_CALLBACK(on_scroller_allocated), self);
  self->zoom_combo = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  /* Translators: the report preview's zoom: the whole page in view */
  gtk_combo_box_text_append(self->zoom_combo, zoom_ids[AD_REPORT_ZOOM_PAGE], _("Whole page"));
  /* Translators: the report preview's zoom: the page as wide as the preview */
  gtk_combo_box_text_append(self->zoom_combo, zoom_ids[AD_REPORT_ZOOM_WIDTH], _("Fit width"));
  /* Translators: the report preview's zoom: the printed size */
  gtk_combo_box_text_append(self->zoom_combo, zoom_ids[AD_REPORT_ZOOM_ACTUAL], _("100 %"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->zoom_combo)),
                      _("Zoom of the report preview"));
  gtk_widget_set_tooltip_text(GTK_WIDGET(self->zoom_combo),
                              _("Zoom of the preview (+ and − on the page)"));
  g_signal_connect(self->zoom_combo, "changed", G_CALLBACK(on_zoom_chosen), self);
  ad_report_screen_set_zoom(self, AD_REPORT_ZOOM_PAGE);
  return self->scroller;
}

void ad_report_preview_dispose(AdReportScreen *self)
{
  g_clear_handle_id(&self->resize_source, g_source_remove);
}
