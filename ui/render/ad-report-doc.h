/* ad-report-doc.h — the printed report of a session (issue 14): A4
 * portrait pages drawn on any cairo_t, and the PDF file.
 *
 * Where it sits: ui/render (cairo + pango, no GTK), above the store (it
 * reads the session once, ad-report-model.h) and the plot renderer
 * (ad-plot.h). The one page drawing serves the Report screen's preview,
 * GtkPrintOperation's draw-page and `armdyn-cli report`; the PDF written
 * by the CLI and by Export PDF… is the same file byte for byte for the
 * same store, options and date printed.
 *
 * Units: points (1/72 in); a page is AD_REPORT_PAGE_WIDTH ×
 * AD_REPORT_PAGE_HEIGHT with its top-left corner at the user-space origin.
 * Text is in the language of the translation catalogue in use when the
 * document is made (gettext), laid out at 72 dpi.
 *
 * Thread-safety: a document is used by one thread at a time; documents on
 * different threads are independent.
 */
#ifndef AD_REPORT_DOC_H
#define AD_REPORT_DOC_H

#include "ad-report-model.h"

#include <cairo.h>

G_BEGIN_DECLS

#define AD_REPORT_PAGE_WIDTH 595.28  /* A4, points */
#define AD_REPORT_PAGE_HEIGHT 841.89

#define AD_REPORT_ERROR (ad_report_error_quark())
GQuark ad_report_error_quark(void);
typedef enum {
  AD_REPORT_ERROR_WRITE, /* the PDF could not be made or written (message names the file) */
} AdReportErrorCode;

typedef struct {
  const char *workshop_name;    /* the header's first line; NULL or "" for none */
  const char *workshop_address; /* under it, may hold newlines; NULL or "" */
  const char *logo_path;        /* an image file (PNG, JPEG, SVG…); NULL or "" for none */
  /* When the report is printed: the footer's date and the PDF's creation
   * date, s since 1970 UTC; < 0 for now, or SOURCE_DATE_EPOCH when it is
   * set (the reproducible-builds convention), in the CLI and the GUI alike. */
  gint64 printed_at_unix;
} AdReportOptions;

typedef struct _AdReportDoc AdReportDoc;

/* Lays out the report of `model` (the document takes it). Never fails:
 * what cannot be used (a logo file that is missing or not an image) is
 * left out and named in ad_report_doc_warnings(). */
AdReportDoc *ad_report_doc_new(AdReportModel *model, const AdReportOptions *options);
/* ad_report_model_load() then ad_report_doc_new(): NULL with the model's
 * errors (no such session, no analysis yet…). */
AdReportDoc *ad_report_doc_load(AdDb *db, gint64 session_id, const gint64 *trial_ids,
                                gsize n_trial_ids, const AdReportOptions *options,
                                GError **error);
void ad_report_doc_free(AdReportDoc *doc); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdReportDoc, ad_report_doc_free)

/* Sentences for a person about what was left out (translated, owned by
 * the document), e.g. "The logo /x/logo.png could not be read: … The report
 * is made without it." Empty when nothing was. */
const GPtrArray *ad_report_doc_warnings(const AdReportDoc *doc);

const AdReportModel *ad_report_doc_model(const AdReportDoc *doc);
guint ad_report_doc_n_pages(const AdReportDoc *doc);
/* The PDF's title: "Arm function report — NAME — DATE" (owned). */
const char *ad_report_doc_title(const AdReportDoc *doc);

/* Draws page `page` (0-based, < n_pages) in (0, 0, AD_REPORT_PAGE_WIDTH,
 * AD_REPORT_PAGE_HEIGHT) of cr's user space, white background included.
 * cr's state is saved and restored. */
void ad_report_doc_draw_page(AdReportDoc *doc, cairo_t *cr, guint page);

/* The whole report as a PDF (cairo_pdf_surface: text selectable, fonts
 * embedded as subsets, plots as vectors; title, author = the workshop,
 * creator ArmDyn, creation date = the date printed). The file is replaced
 * atomically. AD_REPORT_ERROR_WRITE naming the file. */
gboolean ad_report_doc_write_pdf(AdReportDoc *doc, const char *path, GError **error);
/* The same PDF in memory (g_bytes_unref), or NULL with error. */
GBytes *ad_report_doc_pdf_bytes(AdReportDoc *doc, GError **error);

G_END_DECLS

#endif
