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
  GtkWidget *preview;     /* GtkDrawingArea */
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

/* The scroll wheel on the preview turns the pages (down: next). */
gboolean ad_report_screen_on_scroll(GtkWidget *w, GdkEventScroll *ev, AdReportScreen *self);

/* What the preview says when the report could not be made (err: why). */
gchar *ad_report_screen_no_report_message(AdReportScreen *self, const GError *err);

G_END_DECLS

#endif
