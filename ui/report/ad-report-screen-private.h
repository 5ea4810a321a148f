/* ad-report-screen-private.h — the Report screen's instance, shared by
 * its widget code (ad-report-screen.c) and its print and export
 * (ad-report-output.c). Private to ui/report.
 */
#ifndef AD_REPORT_SCREEN_PRIVATE_H
#define AD_REPORT_SCREEN_PRIVATE_H

#include "ad-report-screen.h"

#include "ad-report-doc.h"

G_BEGIN_DECLS

struct _AdReportScreen {
  GtkBox parent_instance;
  GtkWidget *preview;     /* GtkDrawingArea, in scroller */
  GtkWidget *scroller;    /* GtkScrolledWindow: the zoomed page scrolls */
  GtkComboBoxText *zoom_combo;
  AdReportZoom zoom;
  guint resize_source;    /* the preview's size for a new width (fit width) */
  GtkWidget *prev_button, *next_button;
  GtkLabel *page_label;
  GtkTextView *text;
  GtkLabel *saved_label;
  GtkLabel *notes_label;  /* warnings (logo) and the last export */
  GtkWidget *print_button, *export_button;
  AdDb *db;               /* transfer none, between load() and unload() */
  gint64 session_id;
  AdReportDoc *doc;       /* NULL when there is no report (message says why) */
  gchar *message;
  guint page;
  guint save_source;
  gboolean loading;       /* the buffer is being filled from the store */
};

/* The Print… button (the print dialog, errors shown). */
void ad_report_screen_on_print(AdReportScreen *self);

/* The scroll wheel on the preview turns the pages (down: next) when the
 * whole page is shown; zoomed, it scrolls the page. */
gboolean ad_report_screen_on_scroll(GtkWidget *w, GdkEventScroll *ev, AdReportScreen *self);

/* ad-report-preview.c: the preview's drawing, its zoom and scroller. */
gboolean ad_report_preview_draw(GtkWidget *w, cairo_t *cr, AdReportScreen *self);
/* The scroller with the preview in it; the zoom's combo is made too
 * (self->zoom_combo, for the caller to place). */
GtkWidget *ad_report_preview_build(AdReportScreen *self);
/* Scrolls back to the page's top-left corner (a new page). */
void ad_report_preview_top(AdReportScreen *self);
void ad_report_preview_dispose(AdReportScreen *self);

/* The program's settings (transfer full), NULL when the schema is not
 * installed (run from the build tree without GSETTINGS_SCHEMA_DIR). */
GSettings *ad_report_screen_settings(void);

/* What the preview says when the report could not be made (err: why). */
gchar *ad_report_screen_no_report_message(AdReportScreen *self, const GError *err);

G_END_DECLS

#endif
