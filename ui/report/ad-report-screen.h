/* ad-report-screen.h — the Report step of a session (issue 14, UI.md
 * "Results and report"): a preview of the printed pages drawn by the
 * report renderer (ui/render/ad-report-doc.h), the technician's
 * recommendations saved with the session as they are typed, Print…
 * (GtkPrintOperation: the same page drawing on the printer's cairo) and
 * Export PDF… (the same file as `armdyn-cli report`, recorded in the
 * store's reports table).
 *
 * An AdStepScreen (ui/shell/ad-step-screen.h): the session page hands it
 * the session with load() and takes the store back with unload().
 */
#ifndef AD_REPORT_SCREEN_H
#define AD_REPORT_SCREEN_H

#include "ad-step-screen.h"

G_BEGIN_DECLS

#define AD_TYPE_REPORT_SCREEN (ad_report_screen_get_type())
G_DECLARE_FINAL_TYPE(AdReportScreen, ad_report_screen, AD, REPORT_SCREEN, GtkBox)

GtkWidget *ad_report_screen_new(void);

/* Pages of the report shown, 0 when there is none (no analysis yet). */
guint ad_report_screen_get_n_pages(AdReportScreen *self);
/* The page previewed (0-based); set clamps. */
guint ad_report_screen_get_page(AdReportScreen *self);
void ad_report_screen_set_page(AdReportScreen *self, guint page);
/* The preview's zoom (look11: at 1366 px the whole page is too small to
 * read): the whole page in view (the default), the page's width filling
 * the preview (scrolled up and down), or its printed size at the screen's
 * resolution (scrolled both ways). + and − on the preview step it. */
typedef enum {
  AD_REPORT_ZOOM_PAGE = 0,
  AD_REPORT_ZOOM_WIDTH,
  AD_REPORT_ZOOM_ACTUAL
} AdReportZoom;
void ad_report_screen_set_zoom(AdReportScreen *self, AdReportZoom zoom);
AdReportZoom ad_report_screen_get_zoom(AdReportScreen *self);
/* The text under the preview when there is no report (translated). */
const char *ad_report_screen_get_message(AdReportScreen *self);

/* Saves the recommendations typed so far at once (they are otherwise
 * saved shortly after the typing stops). FALSE with error when the store
 * refused them. */
gboolean ad_report_screen_save_now(AdReportScreen *self, GError **error);

/* Writes the report as PDF to `path` and records it in the reports table
 * (what Export PDF… does after its file chooser). */
gboolean ad_report_screen_export_pdf(AdReportScreen *self, const char *path, GError **error);

/* Export PDF…: a file chooser, then ad_report_screen_export_pdf() (errors
 * in a dialog). The window's primary action on the Report step. */
void ad_report_screen_export_dialog(AdReportScreen *self);
/* The folder that dialog opens in (transfer full): the folder of the last
 * report exported in this run, else of the session's latest recorded
 * report, when it exists; else the user's Documents, else home. */
gchar *ad_report_screen_export_folder(AdReportScreen *self);

/* Runs the print operation with `action` (GTK_PRINT_OPERATION_ACTION_
 * PRINT_DIALOG for Print…; _EXPORT with `export_path` to print to a PDF
 * file without a dialog). */
GtkPrintOperationResult ad_report_screen_print(AdReportScreen *self, GtkPrintOperationAction action,
                                               const char *export_path, GError **error);

G_END_DECLS

#endif
