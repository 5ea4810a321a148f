/* ad-report-output.c — the Report screen's Print… and Export PDF…
 * (ad-report-screen.h), the scroll wheel on the preview, and what the
 * preview says when there is no report to show: GtkPrintOperation whose begin-print sets the
 * number of pages and whose draw-page draws the page with the report
 * renderer on the print context's cairo (in points, A4, full page), and
 * the PDF file of the renderer, recorded in the store's reports table;
 * Export PDF… opens in the last export's folder (kept across runs in the
 * last-export-folder setting, this run's without the schema), else the
 * session's latest report's, else in Documents.
 */
#include "config.h"

#include "ad-report-screen-private.h"

#include "ad-settings.h"

#include <glib/gi18n.h>

/* Why the preview is empty: for a session not analysed yet, what to do in
 * the window (the renderer's own message names the session's id, which is
 * for the command line); any other failure as the renderer said it. */
gchar *ad_report_screen_no_report_message(AdReportScreen *self, const GError *err)
{
  gboolean analysed = FALSE;
  g_autoptr(GPtrArray) trials = ad_trial_list(self->db, self->session_id, NULL);
  for (guint i = 0; trials && i < trials->len && !analysed; i++) {
    const AdTrial *t = trials->pdata[i];
    g_autoptr(GPtrArray) a = t->kind == AD_TRIAL_DYNAMIC ? ad_analysis_list(self->db, t->id, NULL)
                                                         : NULL;
    analysed = a && a->len > 0;
  }
  if (trials && !analysed)
    return g_strdup(_("No analysis yet: press Analyse (in the header bar of the other steps). "
                      "The pages of the report then appear here."));
  return g_strdup(err->message);
}

gboolean ad_report_screen_on_scroll(GtkWidget *w, GdkEventScroll *ev, AdReportScreen *self)
{
  if (self->zoom != AD_REPORT_ZOOM_PAGE)
    return FALSE; /* the scroller's: the zoomed page scrolls */
  double dx, dy;
  int step = ev->direction == GDK_SCROLL_DOWN ? 1 : ev->direction == GDK_SCROLL_UP ? -1 : 0;
  /* Smooth scrolling: a page per wheel notch, not per pixel of a touchpad. */
  if (ev->direction == GDK_SCROLL_SMOOTH && gdk_event_get_scroll_deltas((GdkEvent *)ev, &dx, &dy))
    step = dy >= 1.0 ? 1 : dy <= -1.0 ? -1 : 0;
  if (step > 0)
    ad_report_screen_set_page(self, self->page + 1);
  else if (step < 0 && self->page > 0)
    ad_report_screen_set_page(self, self->page - 1);
  return TRUE;
}

static void on_begin_print(GtkPrintOperation *op, GtkPrintContext *ctx, AdReportScreen *self)
{
  gtk_print_operation_set_n_pages(op, (int)ad_report_screen_get_n_pages(self));
}

static void on_draw_page(GtkPrintOperation *op, GtkPrintContext *ctx, int page,
                         AdReportScreen *self)
{
  if (!self->doc)
    return;
  cairo_t *cr = gtk_print_context_get_cairo_context(ctx);
  /* Points (set_unit); a paper smaller than A4 gets the page scaled down. */
  double s = MIN(gtk_print_context_get_width(ctx) / AD_REPORT_PAGE_WIDTH,
                 gtk_print_context_get_height(ctx) / AD_REPORT_PAGE_HEIGHT);
  if (s < 1.0)
    cairo_scale(cr, s, s);
  ad_report_doc_draw_page(self->doc, cr, (guint)page);
}

GtkPrintOperationResult ad_report_screen_print(AdReportScreen *self, GtkPrintOperationAction action,
                                               const char *export_path, GError **error)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), GTK_PRINT_OPERATION_RESULT_ERROR);
  if (!self->doc) {
    g_set_error_literal(error, AD_REPORT_ERROR, AD_REPORT_ERROR_WRITE,
                        self->message ? self->message : _("There is no report to print."));
    return GTK_PRINT_OPERATION_RESULT_ERROR;
  }
  g_autoptr(GtkPrintOperation) op = gtk_print_operation_new();
  g_autoptr(GtkPageSetup) setup = gtk_page_setup_new();
  GtkPaperSize *a4 = gtk_paper_size_new(GTK_PAPER_NAME_A4);
  gtk_page_setup_set_paper_size(setup, a4);
  gtk_paper_size_free(a4);
  gtk_page_setup_set_orientation(setup, GTK_PAGE_ORIENTATION_PORTRAIT);
  gtk_print_operation_set_default_page_setup(op, setup);
  gtk_print_operation_set_unit(op, GTK_UNIT_POINTS);
  gtk_print_operation_set_use_full_page(op, TRUE);
  gtk_print_operation_set_job_name(op, ad_report_doc_title(self->doc));
  g_signal_connect(op, "begin-print", G_CALLBACK(on_begin_print), self);
  g_signal_connect(op, "draw-page", G_CALLBACK(on_draw_page), self);
  if (export_path)
    gtk_print_operation_set_export_filename(op, export_path);
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  return gtk_print_operation_run(op, action, GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL, error);
}

/* The folder of the last report exported in this run (NULL until one),
 * for when the settings' schema is not installed. */
static gchar *last_export_folder;

/* The folder of the last report exported (transfer full; NULL for none). */
static gchar *last_folder(void)
{
  g_autoptr(GSettings) s = ad_report_screen_settings();
  g_autofree gchar *kept = s ? g_settings_get_string(s, AD_SETTINGS_LAST_EXPORT_FOLDER) : NULL;
  if (kept && *kept)
    return g_steal_pointer(&kept);
  return g_strdup(last_export_folder);
}

static void keep_folder(const char *path)
{
  g_free(last_export_folder);
  last_export_folder = g_path_get_dirname(path);
  if (!g_path_is_absolute(last_export_folder)) {
    g_autofree gchar *cwd = g_get_current_dir();
    g_autofree gchar *abs = g_build_filename(cwd, last_export_folder, NULL);
    g_free(last_export_folder);
    last_export_folder = g_canonicalize_filename(abs, NULL);
  }
  g_autoptr(GSettings) s = ad_report_screen_settings();
  if (s)
    g_settings_set_string(s, AD_SETTINGS_LAST_EXPORT_FOLDER, last_export_folder);
}

gchar *ad_report_screen_export_folder(AdReportScreen *self)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), NULL);
  g_autofree gchar *last = last_folder();
  if (last && g_file_test(last, G_FILE_TEST_IS_DIR))
    return g_steal_pointer(&last);
  g_autoptr(GPtrArray) reports =
      self->db ? ad_report_list(self->db, self->session_id, NULL) : NULL;
  if (reports && reports->len > 0) {
    const AdReport *r = reports->pdata[0]; /* the latest: the list is newest first */
    g_autofree gchar *dir = r->file_path ? g_path_get_dirname(r->file_path) : NULL;
    if (dir && g_path_is_absolute(dir) && g_file_test(dir, G_FILE_TEST_IS_DIR))
      return g_steal_pointer(&dir);
  }
  const char *docs = g_get_user_special_dir(G_USER_DIRECTORY_DOCUMENTS);
  if (docs && g_file_test(docs, G_FILE_TEST_IS_DIR))
    return g_strdup(docs);
  return g_strdup(g_get_home_dir());
}

gboolean ad_report_screen_export_pdf(AdReportScreen *self, const char *path, GError **error)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), FALSE);
  if (!self->doc) {
    g_set_error_literal(error, AD_REPORT_ERROR, AD_REPORT_ERROR_WRITE,
                        self->message ? self->message : _("There is no report to export."));
    return FALSE;
  }
  if (!ad_report_doc_write_pdf(self->doc, path, error) ||
      !ad_report_add(self->db, self->session_id, path, error))
    return FALSE;
  keep_folder(path);
  g_autofree gchar *base = g_path_get_basename(path);
  /* Translators: %s is the file name of the exported report */
  g_autofree gchar *done = g_strdup_printf(_("Report exported to %s"), base);
  gtk_label_set_text(self->saved_label, done);
  ad_step_screen_store_changed(AD_STEP_SCREEN(self));
  return TRUE;
}

static void show_error(AdReportScreen *self, const char *title, const GError *err)
{
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  GtkWidget *d = gtk_message_dialog_new(GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL,
                                        GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT,
                                        GTK_MESSAGE_ERROR, GTK_BUTTONS_CLOSE, "%s", title);
  gtk_message_dialog_format_secondary_text(GTK_MESSAGE_DIALOG(d), "%s", err->message);
  g_signal_connect(d, "response", G_CALLBACK(gtk_widget_destroy), NULL);
  gtk_widget_show(d);
}

void ad_report_screen_on_print(AdReportScreen *self)
{
  g_autoptr(GError) err = NULL;
  if (ad_report_screen_print(self, GTK_PRINT_OPERATION_ACTION_PRINT_DIALOG, NULL, &err) ==
      GTK_PRINT_OPERATION_RESULT_ERROR)
    show_error(self, _("Cannot Print the Report"), err);
}

void ad_report_screen_export_dialog(AdReportScreen *self)
{
  g_return_if_fail(AD_IS_REPORT_SCREEN(self));
  if (!self->doc)
    return;
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  g_autoptr(GtkFileChooserNative) fc = gtk_file_chooser_native_new(
      _("Export the Report"), GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL,
      GTK_FILE_CHOOSER_ACTION_SAVE, _("_Export"), _("_Cancel"));
  GtkFileChooser *ch = GTK_FILE_CHOOSER(fc);
  gtk_file_chooser_set_do_overwrite_confirmation(ch, TRUE);
  const AdReportModel *m = ad_report_doc_model(self->doc);
  /* Translators: the suggested file name of an exported report: patient, date */
  g_autofree gchar *name = g_strdup_printf(_("Report %s %s.pdf"), m->patient->name,
                                           m->session->date);
  g_autofree gchar *folder = ad_report_screen_export_folder(self);
  gtk_file_chooser_set_current_folder(ch, folder);
  gtk_file_chooser_set_current_name(ch, name);
  GtkFileFilter *pdf = gtk_file_filter_new();
  gtk_file_filter_set_name(pdf, _("PDF documents"));
  gtk_file_filter_add_pattern(pdf, "*.pdf");
  gtk_file_chooser_add_filter(ch, pdf);
  if (gtk_native_dialog_run(GTK_NATIVE_DIALOG(fc)) != GTK_RESPONSE_ACCEPT)
    return;
  g_autofree gchar *path = gtk_file_chooser_get_filename(ch);
  g_autoptr(GError) err = NULL;
  if (path && !ad_report_screen_export_pdf(self, path, &err))
    show_error(self, _("Cannot Export the Report"), err);
}

