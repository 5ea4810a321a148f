/* test-report-screen.c — the Report step in the real window (issue 14):
 * the preview, page navigation, the recommendations saved with the session
 * as they are typed, Print… through GtkPrintOperation exported to a PDF
 * file (GTK_PRINT_OPERATION_ACTION_EXPORT), Export PDF… recorded in the
 * reports table, a session without analysis, a missing logo.
 *
 * The independent truth: an analysis written straight into the store with
 * peak values chosen here (so the printed numbers are known without the
 * report's code), poppler's pdfinfo / pdftotext reading the printed file,
 * and the store read back through its own API.
 */
#include "config.h"

#include "ad-application.h"
#include "ad-report-screen.h"
#include "ad-session-page.h"
#include "ad-settings.h"
#include "ad-window.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"
#include "demo_store.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static char *tmp_dir;
static const char *cli_path; /* armdyn-cli, to compare its PDF with Export PDF… */

static gboolean spin_until_level(AdWindow *win, const char *level, double max_s)
{
  gint64 end = g_get_monotonic_time() + (gint64)(max_s * G_USEC_PER_SEC);
  while (g_strcmp0(ad_window_get_level(win), level) != 0 && g_get_monotonic_time() < end)
    if (!g_main_context_iteration(NULL, FALSE))
      g_usleep(1000);
  return g_strcmp0(ad_window_get_level(win), level) == 0;
}

static gboolean label_has(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && strstr(gtk_label_get_text(GTK_LABEL(w)), text) != NULL;
}

/* A visible button labelled `label` (mnemonic as set). */
static gboolean is_button(GtkWidget *w, gconstpointer label)
{
  return GTK_IS_BUTTON(w) && gtk_widget_get_visible(w) &&
         g_strcmp0(gtk_button_get_label(GTK_BUTTON(w)), label) == 0;
}

static gboolean has_suggested(GtkWidget *w)
{
  return w && gtk_style_context_has_class(gtk_widget_get_style_context(w), "suggested-action");
}

/* stdout of a poppler tool on `pdf`, NULL when it failed. */
static char *tool(const char *name, const char *pdf)
{
  const char *argv[] = {name, pdf, g_str_equal(name, "pdftotext") ? "-" : NULL, NULL};
  char *out = NULL;
  int status = 0;
  if (!g_spawn_sync(NULL, (char **)argv, NULL, G_SPAWN_SEARCH_PATH | G_SPAWN_STDERR_TO_DEV_NULL,
                    NULL, NULL, &out, NULL, &status, NULL) ||
      !g_spawn_check_wait_status(status, NULL)) {
    g_free(out);
    return NULL;
  }
  return out;
}

static int pdf_pages(const char *info)
{
  const char *p = info ? strstr(info, "\nPages:") : NULL;
  return p ? atoi(p + 7) : -1;
}

/* Known peaks of the analysis written below, and how the report prints
 * them (one decimal for N·m, two for m/s, a true minus sign). */
static const struct {
  const char *name, *unit;
  double value, at_s;
  const char *printed;
} peaks[] = {
    {"peak elbow_flexion moment", "N.m", 12.34, 1.50, "12.3 N·m"},
    {"peak shoulder_flexion moment", "N.m", -8.76, 2.00, "−8.8 N·m"},
    {"peak T10y1", "N.m", 8.76, 2.00, "8.8 N·m"},
    {"peak hand speed", "m/s", 0.873, 1.25, "0.87 m/s"},
};

static gint64 add_analysis(AdDb *db, gint64 session_id)
{
  g_autoptr(GPtrArray) trials = ad_trial_list(db, session_id, NULL);
  gint64 trial = 0;
  for (guint i = 0; trials && i < trials->len; i++)
    if (((AdTrial *)trials->pdata[i])->kind == AD_TRIAL_DYNAMIC)
      trial = ((AdTrial *)trials->pdata[i])->id;
  AD_CHECK(trial > 0);
  g_autoptr(AdAnalysisRecord) a = ad_analysis_record_new();
  a->trial_id = trial;
  a->parameters = g_strdup("--mass=62\n--height=1.66\n");
  a->engine_version = g_strdup("armdyn test");
  enum { N = 241 };
  double v[N];
  static const char *const names[] = {"T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2",
                                      "T32z2", "shoulder_flexion", "elbow_flexion", "hand_x",
                                      "hand_y", "hand_z", "hand_speed",
                                      "elbow_flexion_moment"};
  for (size_t k = 0; k < G_N_ELEMENTS(names); k++) {
    for (int i = 0; i < N; i++)
      v[i] = (1.0 + (double)k) * sin(2 * G_PI * i / (N - 1.0)) * 0.1;
    if (k == 0)
      v[100] = NAN; /* an excluded frame */
    ad_analysis_record_add_series(a, names[k], k < 7 || k == 13 ? "N.m" : "rad", 0, 60, v, N);
  }
  for (size_t i = 0; i < G_N_ELEMENTS(peaks); i++)
    ad_analysis_record_add_peak(a, peaks[i].name, peaks[i].unit, peaks[i].value, peaks[i].at_s);
  return ad_analysis_add(db, a, NULL);
}


/* A revealer holding a label with the text `data`. */
static gboolean label_has_text(GtkWidget *w, gconstpointer data)
{
  return GTK_IS_LABEL(w) && g_strcmp0(gtk_label_get_text(GTK_LABEL(w)), data) == 0;
}

static gboolean is_revealer_with(GtkWidget *w, gconstpointer data)
{
  return GTK_IS_REVEALER(w) && ui_test_find(w, label_has_text, data) != NULL;
}

static gboolean is_mapped_combo(GtkWidget *w, gconstpointer data)
{
  return GTK_IS_COMBO_BOX(w) && gtk_widget_get_mapped(w);
}

/* w's rectangle in the window's coordinates; FALSE when not shown. */
static gboolean window_rect(GtkWidget *w, GtkWidget *win, GdkRectangle *r)
{
  if (!w || !gtk_widget_get_mapped(w))
    return FALSE;
  GtkAllocation a;
  gtk_widget_get_allocation(w, &a);
  r->width = a.width, r->height = a.height;
  return gtk_widget_translate_coordinates(w, win, 0, 0, &r->x, &r->y);
}

static gboolean is_mapped_control(GtkWidget *w, gconstpointer data)
{
  return (GTK_IS_ENTRY(w) || GTK_IS_BUTTON(w) || GTK_IS_TREE_VIEW(w)) && gtk_widget_get_mapped(w);
}

/* The first mapped control (entry, button, list) or label text under w
 * that rn covers, NULL when none. A label's allocation can be the row's
 * whole width (the patient's name): its text's ink is what is covered. */
static GtkWidget *covered_by(GtkWidget *w, GtkWidget *win, const GdkRectangle *rn)
{
  GdkRectangle r, cut;
  if (!gtk_widget_get_mapped(w))
    return NULL;
  if (GTK_IS_LABEL(w) && *gtk_label_get_text(GTK_LABEL(w)) && window_rect(w, win, &r)) {
    PangoRectangle ink;
    int lx, ly, wx, wy;
    gtk_label_get_layout_offsets(GTK_LABEL(w), &lx, &ly);
    pango_layout_get_pixel_extents(gtk_label_get_layout(GTK_LABEL(w)), &ink, NULL);
    /* layout offsets are in the label's window's coordinates */
    gtk_widget_translate_coordinates(w, win, 0, 0, &wx, &wy);
    GtkAllocation a;
    gtk_widget_get_allocation(w, &a);
    if (!gtk_widget_get_has_window(w))
      lx -= a.x, ly -= a.y;
    GdkRectangle t = {wx + lx + ink.x, wy + ly + ink.y, ink.width, ink.height};
    if (gdk_rectangle_intersect(&t, rn, &cut))
      return w;
  } else if (is_mapped_control(w, NULL) && window_rect(w, win, &r) &&
             gdk_rectangle_intersect(&r, rn, &cut)) {
    return w;
  }
  GtkWidget *found = NULL;
  if (GTK_IS_CONTAINER(w)) {
    GList *kids = gtk_container_get_children(GTK_CONTAINER(w));
    for (GList *l = kids; l && !found; l = l->next)
      found = covered_by(l->data, win, rn);
    g_list_free(kids);
  }
  return found;
}

/* On the Patients and Patient levels the notification stays top centre
 * (look10: at 1366 × 768 and 1600 × 1000 it sits in the free strip between
 * the search entry and the patient count, and right of the patient's
 * name): it must cover no control and no text there. */
/* The header bar's Export PDF… says what it does, not what Analyse does. */
static void check_export_tooltip(AdWindow *win, AdSessionPage *page, const char *when)
{
  AD_CHECK(ad_session_page_refresh_states(page, NULL));
  ui_test_spin_for(0.2); /* laid out again before anything draws it */
  GtkWidget *bar = gtk_window_get_titlebar(GTK_WINDOW(win));
  GtkWidget *b = bar ? ui_test_find(bar, is_button, "E_xport PDF…") : NULL;
  g_autofree char *tip = b ? gtk_widget_get_tooltip_text(b) : NULL;
  AD_CHECK_MSG(g_strcmp0(tip, "Write the report as a PDF file") == 0, "%s: Export PDF…'s tooltip '%s'",
               when, tip ? tip : "(none)");
}

static void check_notification_levels(AdWindow *win, GtkWidget *rev, const char *text)
{
  const char *levels[] = {"patient", "patients"};
  for (gsize k = 0; rev && k < G_N_ELEMENTS(levels); k++) {
    ad_window_go_back(win);
    ad_window_notify(win, text);
    ui_test_spin_for(0.5);
    AD_CHECK_MSG(g_strcmp0(ad_window_get_level(win), levels[k]) == 0, "level %s, want %s",
                 ad_window_get_level(win), levels[k]);
    GdkRectangle rn;
    AD_CHECK(window_rect(rev, GTK_WIDGET(win), &rn) && rn.width > 0 && rn.height > 0);
    GtkWidget *stack =
        gtk_widget_get_ancestor(GTK_WIDGET(ad_window_get_patient_list(win)), GTK_TYPE_STACK);
    GtkWidget *shown = stack ? gtk_stack_get_visible_child(GTK_STACK(stack)) : NULL;
    AD_CHECK(shown != NULL);
    GtkWidget *hit = shown ? covered_by(shown, GTK_WIDGET(win), &rn) : NULL;
    AD_CHECK_MSG(hit == NULL, "%s: the notification %d,%d %dx%d covers a %s '%s'", levels[k],
                 rn.x, rn.y, rn.width, rn.height, hit ? G_OBJECT_TYPE_NAME(hit) : "",
                 hit && GTK_IS_LABEL(hit) ? gtk_label_get_text(GTK_LABEL(hit)) : "");
  }
}

/* The "Analysis done" notification at 1366 × 768 (look9): it covered the
 * Results screen's Trial selector and the report's first page; it must
 * cover neither, on the Analysis and the Report steps. */
static void check_notification_place(AdWindow *win, AdSessionPage *page)
{
  gtk_window_resize(GTK_WINDOW(win), 1366, 768);
  const char *text = "Analysis done — 1 trial";
  ad_window_notify(win, text);
  GtkWidget *rev = ui_test_find(GTK_WIDGET(win), is_revealer_with, text);
  AD_CHECK(rev != NULL);
  const AdSessionStep steps[] = {AD_STEP_ANALYSIS, AD_STEP_REPORT};
  for (gsize k = 0; rev && k < G_N_ELEMENTS(steps); k++) {
    ad_session_page_show_step(page, steps[k]);
    ui_test_spin_for(0.6);
    GtkWidget *step = ad_session_page_get_step_widget(page, steps[k]);
    GtkWidget *what = steps[k] == AD_STEP_ANALYSIS
                          ? ui_test_find(step, is_mapped_combo, NULL)
                          : ui_test_find_by_name(step, "Report preview");
    GdkRectangle rn, rw, cut;
    int ww = gtk_widget_get_allocated_width(GTK_WIDGET(win));
    AD_CHECK_MSG(ww <= 1366 + 24, "window %d px wide", ww); /* its frame included */
    AD_CHECK(window_rect(rev, GTK_WIDGET(win), &rn) && rn.width > 0 && rn.height > 0);
    AD_CHECK_MSG(window_rect(what, GTK_WIDGET(win), &rw), "step %d: no %s", (int)steps[k],
                 steps[k] == AD_STEP_ANALYSIS ? "Trial selector" : "report preview");
    AD_CHECK_MSG(!gdk_rectangle_intersect(&rn, &rw, &cut),
                 "step %d: the notification %d,%d %dx%d covers %d,%d %dx%d", (int)steps[k],
                 rn.x, rn.y, rn.width, rn.height, rw.x, rw.y, rw.width, rw.height);
  }
  check_notification_levels(win, rev, text);
}

static void test_report_screen(void)
{
  g_autofree char *path = g_build_filename(tmp_dir, "report.db", NULL);
  AD_CHECK(ad_test_demo_store(path, NULL)); /* the build's template, copied */
  g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_DEFAULT, NULL);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  AD_CHECK(add_analysis(db, 1) > 0);

  AdApplication *app = ad_application_new();
  g_application_set_flags(G_APPLICATION(app), G_APPLICATION_NON_UNIQUE);
  AD_CHECK(g_application_register(G_APPLICATION(app), NULL, NULL));
  AdWindow *win = ad_window_new(app);
  gtk_window_set_default_size(GTK_WINDOW(win), 1200, 900);
  gtk_widget_show(GTK_WIDGET(win));
  g_autoptr(GFile) file = g_file_new_for_path(path);
  ad_window_open_file(win, file);
  AD_CHECK(spin_until_level(win, "patients", 10.0));
  AD_CHECK(ad_window_show_session(win, 1));
  AdSessionPage *page = ad_window_get_session_page(win);
  ad_session_page_show_step(page, AD_STEP_REPORT);
  AdReportScreen *screen =
      AD_REPORT_SCREEN(ui_test_find_typed(GTK_WIDGET(win), AD_TYPE_REPORT_SCREEN, NULL));
  AD_CHECK(screen != NULL);
  if (!screen)
    return;
  ui_test_spin_for(0.3);
  /* The header bar's primary action on the Report step is Export PDF…. */
  AD_CHECK(g_action_group_get_action_enabled(G_ACTION_GROUP(win), "export-report"));
  GtkWidget *bar = gtk_window_get_titlebar(GTK_WINDOW(win));
  AD_CHECK(bar && ui_test_find(bar, is_button, "E_xport PDF…") != NULL);
  AD_CHECK(bar && has_suggested(ui_test_find(bar, is_button, "E_xport PDF…")));
  ad_session_page_show_step(page, AD_STEP_CALIBRATION);
  AD_CHECK(bar && ui_test_find(bar, is_button, "E_xport PDF…") == NULL);
  /* The session is analysed: Analyse is still there (to analyse again)
   * but no longer the suggested action (it stayed blue). */
  AD_CHECK(ad_session_page_get_step_state(page, AD_STEP_ANALYSIS) == AD_STEP_STATE_DONE);
  GtkWidget *analyse = bar ? ui_test_find(bar, is_button, "_Analyse") : NULL;
  AD_CHECK_MSG(analyse && !has_suggested(analyse), "Analyse %s",
               analyse ? "suggested after the analysis" : "not found");
  ad_session_page_show_step(page, AD_STEP_REPORT);
  AD_CHECK(bar && ui_test_find(bar, is_button, "E_xport PDF…") != NULL);
  AD_CHECK(bar && has_suggested(ui_test_find(bar, is_button, "E_xport PDF…")));
  ui_test_spin_for(0.3);
  check_export_tooltip(win, page, "on the Report step");
  guint n0 = ad_report_screen_get_n_pages(screen);
  AD_CHECK_MSG(n0 >= 3, "%u pages", n0);
  AD_CHECK(ad_report_screen_get_message(screen) == NULL);

  /* The preview draws a page: not just the background. */
  int w = gtk_widget_get_allocated_width(GTK_WIDGET(win));
  int h = gtk_widget_get_allocated_height(GTK_WIDGET(win));
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t *cr = cairo_create(s);
  gtk_widget_draw(GTK_WIDGET(win), cr);
  cairo_destroy(cr);
  const char *dir = g_getenv("ARTEFACTS");
  g_autofree char *png = g_build_filename(dir ? dir : ".", "window-report.png", NULL);
  AD_CHECK(cairo_surface_write_to_png(s, png) == CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  const unsigned char *px = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s), white = 0, dark = 0;
  for (int y = 0; y < h; y += 2)
    for (int x = 0; x < w; x += 2) {
      guint32 p = *(const guint32 *)(const void *)(px + y * stride + 4 * x);
      int sum = (int)((p >> 16) & 255) + (int)((p >> 8) & 255) + (int)(p & 255);
      white += sum == 765;
      dark += sum < 200;
    }
  cairo_surface_destroy(s);
  AD_CHECK_MSG(white > w * h / 40 && dark > 200, "white %d, dark %d samples", white, dark);

  /* Navigation clamps. */
  ad_report_screen_set_page(screen, 1);
  AD_CHECK(ad_report_screen_get_page(screen) == 1);
  ad_report_screen_set_page(screen, 999);
  AD_CHECK(ad_report_screen_get_page(screen) == n0 - 1);
  /* The scroll wheel on the preview turns the pages (up at the first and
   * down at the last page stay). */
  {
    GtkWidget *pv = ui_test_find_by_name(GTK_WIDGET(screen), "Report preview");
    AD_CHECK(pv != NULL);
    const GdkScrollDirection dirs[] = {GDK_SCROLL_DOWN, GDK_SCROLL_UP, GDK_SCROLL_UP,
                                       GDK_SCROLL_DOWN, GDK_SCROLL_DOWN};
    const guint want[] = {n0 - 1, n0 - 2, n0 - 3, n0 - 2, n0 - 1};
    for (gsize k = 0; pv && k < G_N_ELEMENTS(dirs); k++) {
      GdkEvent *ev = gdk_event_new(GDK_SCROLL);
      ev->scroll.window = g_object_ref(gtk_widget_get_window(pv));
      ev->scroll.direction = dirs[k];
      gboolean handled = gtk_widget_event(pv, ev);
      gdk_event_free(ev);
      AD_CHECK_MSG(handled && ad_report_screen_get_page(screen) == want[k],
                   "scroll %zu: page %u, want %u", k, ad_report_screen_get_page(screen), want[k]);
    }
    ad_report_screen_set_page(screen, 0);
    GdkEvent *ev = gdk_event_new(GDK_SCROLL);
    ev->scroll.window = g_object_ref(gtk_widget_get_window(pv));
    ev->scroll.direction = GDK_SCROLL_UP;
    gtk_widget_event(pv, ev);
    gdk_event_free(ev);
    AD_CHECK(ad_report_screen_get_page(screen) == 0);
  }

  /* Recommendations typed are saved with the session, and a long text
   * breaks across pages. */
  GtkWidget *tv = ui_test_find_typed(GTK_WIDGET(screen), GTK_TYPE_TEXT_VIEW, NULL);
  AD_CHECK(GTK_IS_TEXT_VIEW(tv));
  GString *rec = g_string_new(NULL);
  for (int i = 1; i <= 60; i++)
    g_string_append_printf(rec, "Paragraph %d: fit a steering knob on the left side of the "
                                "wheel and a push-pull hand control for the brake.\n", i);
  gtk_text_buffer_set_text(gtk_text_view_get_buffer(GTK_TEXT_VIEW(tv)), rec->str, -1);
  ui_test_spin_for(1.5);
  {
    g_autoptr(AdSession) sess = ad_session_get(db, 1, NULL);
    AD_CHECK(sess && g_strcmp0(sess->recommendations, rec->str) == 0);
  }
  AD_CHECK(ui_test_find(GTK_WIDGET(screen), label_has, "All changes saved") != NULL);
  guint n1 = ad_report_screen_get_n_pages(screen);
  AD_CHECK_MSG(n1 >= n0 + 1, "%u pages with the long text, %u without", n1, n0);

  /* Print… through GtkPrintOperation, exported to a file. */
  g_autofree char *printed = g_build_filename(tmp_dir, "printed.pdf", NULL);
  g_autoptr(GError) err = NULL;
  GtkPrintOperationResult r =
      ad_report_screen_print(screen, GTK_PRINT_OPERATION_ACTION_EXPORT, printed, &err);
  AD_CHECK_MSG(r == GTK_PRINT_OPERATION_RESULT_APPLY, "%s", err ? err->message : "");
  g_autofree char *info = tool("pdfinfo", printed);
  g_autofree char *keep = g_build_filename(dir ? dir : ".", "report-printed.pdf", NULL);
  g_autofree char *copy_cmd = g_strdup_printf("cp '%s' '%s'", printed, keep);
  AD_CHECK(system(copy_cmd) == 0);
  AD_CHECK(info != NULL);
  AD_CHECK_MSG(pdf_pages(info) == (int)n1, "%d pages printed, %u shown", pdf_pages(info), n1);
  AD_CHECK(info && strstr(info, "841.89 pts (A4)"));
  g_autofree char *text = tool("pdftotext", printed);
  AD_CHECK(text && strstr(text, "Demo Giulia Ferrari"));
  AD_CHECK(text && strstr(text, "Paragraph 1:") && strstr(text, "Paragraph 60:"));
  for (size_t i = 0; i < G_N_ELEMENTS(peaks); i++)
    AD_CHECK_MSG(text && strstr(text, peaks[i].printed), "'%s' not printed", peaks[i].printed);
  g_autofree char *last = g_strdup_printf("Page %u of %u", n1, n1);
  AD_CHECK(text && strstr(text, last));

  /* Export PDF… opens in the folder an earlier run exported to (the
   * last-export-folder setting, look20; it was this run's only)… */
  g_autoptr(GSettings) settings = g_settings_new(APP_ID);
  g_autofree char *earlier = g_build_filename(tmp_dir, "earlier run", NULL);
  g_mkdir(earlier, 0700);
  {
    g_settings_set_string(settings, AD_SETTINGS_LAST_EXPORT_FOLDER, earlier);
    g_autofree char *folder = ad_report_screen_export_folder(screen);
    AD_CHECK_MSG(g_strcmp0(folder, earlier) == 0, "export opens in %s, want the earlier run's %s",
                 folder, earlier);
    /* …not when that folder is gone: */
    g_rmdir(earlier);
  }
  /* …then in the user's Documents (home without one) before any export,
   * not in the program's working folder… */
  {
    const char *docs = g_get_user_special_dir(G_USER_DIRECTORY_DOCUMENTS);
    const char *want = docs && g_file_test(docs, G_FILE_TEST_IS_DIR) ? docs : g_get_home_dir();
    g_autofree char *folder = ad_report_screen_export_folder(screen);
    AD_CHECK_MSG(g_strcmp0(folder, want) == 0, "export opens in %s, want %s", folder, want);
  }
  /* Export PDF…: the file is recorded with its SHA-256. */
  g_autofree char *exported = g_build_filename(tmp_dir, "exported.pdf", NULL);
  g_clear_error(&err);
  AD_CHECK_MSG(ad_report_screen_export_pdf(screen, exported, &err), "%s",
               err ? err->message : "");
  /* …and then in the folder of the last export, kept for the next run. */
  {
    g_autofree char *folder = ad_report_screen_export_folder(screen);
    AD_CHECK_MSG(g_strcmp0(folder, tmp_dir) == 0, "export opens in %s, want %s", folder, tmp_dir);
    g_autoptr(GSettings) next_run = g_settings_new(APP_ID);
    g_autofree char *kept = g_settings_get_string(next_run, AD_SETTINGS_LAST_EXPORT_FOLDER);
    AD_CHECK_MSG(g_strcmp0(kept, tmp_dir) == 0, "last-export-folder is '%s', want %s", kept,
                 tmp_dir);
  }
  /* The report made changes the steps' states: the button keeps its words. */
  ui_test_spin_for(0.2);
  check_export_tooltip(win, page, "after Export PDF…");
  g_autoptr(GPtrArray) reports = ad_report_list(db, 1, NULL);
  AD_CHECK(reports && reports->len >= 1);
  if (reports && reports->len >= 1) {
    const AdReport *rep = reports->pdata[0];
    g_autofree char *sha = ad_file_sha256(exported, NULL);
    AD_CHECK(g_strcmp0(rep->file_path, exported) == 0);
    AD_CHECK(g_strcmp0(rep->file_sha256, sha) == 0);
  }
  /* The same PDF as armdyn-cli report, byte for byte, for the same date
   * printed (SOURCE_DATE_EPOCH) and header. */
  if (cli_path) {
    g_setenv("SOURCE_DATE_EPOCH", "1767225600", TRUE);
    g_autofree char *gui_pdf = g_build_filename(tmp_dir, "gui.pdf", NULL);
    g_autofree char *cli_pdf = g_build_filename(tmp_dir, "cli.pdf", NULL);
    ad_report_screen_set_page(screen, 0);
    AD_CHECK(ad_window_show_session(win, 1)); /* rebuilt with the fixed date */
    g_clear_error(&err);
    AD_CHECK(ad_report_screen_export_pdf(screen, gui_pdf, &err));
    const char *argv_cli[] = {cli_path, "--db", path, "report", "--session", "1", "--out",
                              cli_pdf, NULL};
    int status = -1;
    AD_CHECK(g_spawn_sync(NULL, (char **)argv_cli, NULL, G_SPAWN_STDOUT_TO_DEV_NULL, NULL, NULL,
                          NULL, NULL, &status, NULL) &&
             g_spawn_check_wait_status(status, NULL));
    g_autofree char *a = NULL, *b = NULL;
    gsize na = 0, nb = 0;
    AD_CHECK(g_file_get_contents(gui_pdf, &a, &na, NULL) &&
             g_file_get_contents(cli_pdf, &b, &nb, NULL));
    AD_CHECK_MSG(na == nb && na > 0 && memcmp(a, b, na) == 0,
                 "Export PDF… (%zu bytes) differs from armdyn-cli report (%zu bytes)", (size_t)na,
                 (size_t)nb);
    g_unsetenv("SOURCE_DATE_EPOCH");
  }
  g_autofree char *einfo = tool("pdfinfo", exported);
  AD_CHECK(pdf_pages(einfo) == (int)n1);
  AD_CHECK(ad_session_page_get_step_state(page, AD_STEP_REPORT) == AD_STEP_STATE_DONE);

  /* A missing logo is named on the screen; the report is still made. */
  g_autofree char *logo = g_build_filename(tmp_dir, "missing-logo.png", NULL);
  g_settings_set_string(settings, AD_SETTINGS_WORKSHOP_LOGO, logo);
  AD_CHECK(ad_window_show_session(win, 1));
  ui_test_spin_for(0.2);
  AD_CHECK(ad_report_screen_get_n_pages(screen) == n1);
  AD_CHECK_MSG(ui_test_find(GTK_WIDGET(screen), label_has, logo) != NULL,
               "the logo %s is not named", logo);
  g_settings_set_string(settings, AD_SETTINGS_WORKSHOP_LOGO, "");

  /* A session without analysis: no pages, a message that says why. */
  AD_CHECK(ad_window_show_session(win, 2));
  ui_test_spin_for(0.2);
  AD_CHECK(ad_report_screen_get_n_pages(screen) == 0);
  ad_session_page_show_step(page, AD_STEP_REPORT);
  AD_CHECK(!g_action_group_get_action_enabled(G_ACTION_GROUP(win), "export-report"));
  const char *msg = ad_report_screen_get_message(screen);
  /* What to do in the window, not the command line's "Session 2 has…". */
  AD_CHECK_MSG(msg && g_str_has_prefix(msg, "No analysis yet: press Analyse") &&
                   !strstr(msg, "Session 2"),
               "%s", msg ? msg : "(none)");
  g_clear_error(&err);
  AD_CHECK(ad_report_screen_print(screen, GTK_PRINT_OPERATION_ACTION_EXPORT, printed, &err) ==
           GTK_PRINT_OPERATION_RESULT_ERROR);

  /* A new analysis made while the session is shown: the Report step shows
   * it when it is shown again, never the old report. */
  AD_CHECK(ad_window_show_session(win, 1));
  ad_session_page_show_step(page, AD_STEP_REPORT);
  ui_test_spin_for(0.2);
  {
    g_autoptr(AdAnalysisRecord) b = ad_analysis_record_new();
    g_autoptr(GPtrArray) tl = ad_trial_list(db, 1, NULL);
    for (guint i = 0; tl && i < tl->len; i++)
      if (((AdTrial *)tl->pdata[i])->kind == AD_TRIAL_DYNAMIC)
        b->trial_id = ((AdTrial *)tl->pdata[i])->id;
    b->parameters = g_strdup("--mass=62\n");
    b->engine_version = g_strdup("armdyn test 2");
    double sp[3] = {0.1, 0.9123, 0.2};
    ad_analysis_record_add_series(b, "hand_speed", "m/s", 0, 60, sp, 3);
    ad_analysis_record_add_peak(b, "peak hand speed", "m/s", 0.9123, 1.0 / 60);
    AD_CHECK(ad_analysis_add(db, b, NULL) > 0);
  }
  ad_session_page_show_step(page, AD_STEP_CALIBRATION);
  ui_test_spin_for(0.2);
  ad_session_page_show_step(page, AD_STEP_REPORT);
  ui_test_spin_for(0.3);
  g_autofree char *again = g_build_filename(tmp_dir, "again.pdf", NULL);
  g_clear_error(&err);
  AD_CHECK(ad_report_screen_export_pdf(screen, again, &err));
  g_autofree char *again_text = tool("pdftotext", again);
  AD_CHECK_MSG(again_text && strstr(again_text, "0.91 m/s") && strstr(again_text, "armdyn test 2"),
               "the report was not read again after the new analysis");
  g_string_free(rec, TRUE);
  check_notification_place(win, page);
  gtk_widget_destroy(GTK_WIDGET(win));
  ui_test_spin_for(0.1);
  g_object_unref(app);
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  cli_path = argc > 1 ? argv[1] : NULL;
  tmp_dir = g_dir_make_tmp("armdyn-report-XXXXXX", NULL);
  g_setenv("XDG_DATA_HOME", tmp_dir, TRUE);
  g_setenv("XDG_CONFIG_HOME", tmp_dir, TRUE);
  AD_TEST_RUN(test_report_screen);
  return ad_test_finish();
}
