/* test-results-real.c — the Results screen's parts for real marker trials
 * (issue 10, schema v9) under Xvfb: an analysis stored with the
 * thorax-relative shoulder angles and two excluded stretches. The thorax
 * plot is shown with its 3 series in degrees and their peaks are in the
 * peak table (closed form: 0.5 sin(πt/2) rad → 28.6° at 1 s); the table of
 * frames not analysed lists both stretches with their times, frame counts,
 * segment and cause in words. An analysis without them hides the plot and
 * says that every frame was analysed. */
#include "config.h"

#include "ad-plot-view.h"
#include "ad-results-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <locale.h>
#include <math.h>

#define RATE 50.0
#define N_FRAMES 100

static gint64 analysed_trial(AdDb *db, gint64 session, const char *label, gboolean real)
{
  gint64 tid = ui_test_add_trial(db, session, AD_TRIAL_DYNAMIC, label, RATE, N_FRAMES, NULL);
  AD_CHECK(tid > 0);
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  r->trial_id = tid;
  r->parameters = g_strdup("--test\n");
  r->engine_version = g_strdup("test");
  double v[N_FRAMES];
  for (int i = 0; i < N_FRAMES; i++)
    v[i] = i >= 20 && i < 30 ? (double)NAN : sin(G_PI * i / RATE);
  ad_analysis_record_add_series(r, "elbow_flexion", "rad", 0, RATE, v, N_FRAMES);
  ad_analysis_record_add_series(r, "hand_speed", "m/s", 0, RATE, v, N_FRAMES);
  static const char *const thx[3] = {"shoulder_flexion_thorax", "shoulder_abduction_thorax",
                                     "shoulder_rotation_thorax"};
  for (int j = 0; real && j < 3; j++) {
    for (int i = 0; i < N_FRAMES; i++)
      v[i] = i >= 20 && i < 30 ? (double)NAN : 0.5 / (j + 1) * sin(G_PI * i / RATE / 2);
    ad_analysis_record_add_series(r, thx[j], "rad", 0, RATE, v, N_FRAMES);
  }
  g_autoptr(GError) error = NULL;
  gint64 id = ad_analysis_add(db, r, &error);
  AD_CHECK_MSG(id > 0, "%s", error ? error->message : "");
  if (real) {
    GArray *ex = g_array_new(FALSE, TRUE, sizeof(AdStoredExclusion));
    AdStoredExclusion a = {20, 29, 20 / RATE, 29 / RATE, "gap", "forearm", "FA2 FA4", 2, 4, NAN};
    AdStoredExclusion b = {60, 64, 60 / RATE, 64 / RATE, "fit_residual", "hand", NULL, -1, 3,
                           0.0142};
    g_array_append_val(ex, a);
    g_array_append_val(ex, b);
    AD_CHECK(ad_analysis_exclusions_add(db, id, ex, NULL));
    g_array_unref(ex); /* no clear func: the strings are literals */
  }
  return tid;
}

static char *cell(GtkWidget *tree, int row, int col)
{
  GtkTreeModel *m = gtk_tree_view_get_model(GTK_TREE_VIEW(tree));
  GtkTreeIter it;
  char *s = NULL;
  if (gtk_tree_model_iter_nth_child(m, &it, NULL, row))
    gtk_tree_model_get(m, &it, col, &s, -1);
  return s;
}

static int find_row(GtkWidget *tree, int col, const char *text)
{
  GtkTreeModel *m = gtk_tree_view_get_model(GTK_TREE_VIEW(tree));
  int n = gtk_tree_model_iter_n_children(m, NULL);
  for (int i = 0; i < n; i++) {
    g_autofree char *c = cell(tree, i, col);
    if (g_strcmp0(c, text) == 0)
      return i;
  }
  return -1;
}

static void test_real_results(void)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-results-real-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(tmp, "r.db", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 patient = ui_test_add_patient(db, "Real Trial", "1970-01-01", AD_SEX_MALE, 70, 1.75, NULL);
  gint64 session = ui_test_add_session(db, patient, "2026-12-16", NULL);
  gint64 real = analysed_trial(db, session, "reach with thorax", TRUE);
  gint64 plain = analysed_trial(db, session, "reach", FALSE);
  GtkWidget *screen = ad_results_screen_new();
  GtkWidget *win = ui_test_window_with(screen, 1180, 960);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error));
  AD_CHECK(ad_results_screen_show_trial(AD_RESULTS_SCREEN(screen), real));
  ui_test_spin_for(0.3);
  AdPlotView *thorax = AD_PLOT_VIEW(
      ui_test_find_by_name(screen, _("Shoulder angles relative to the thorax plot")));
  AD_CHECK(thorax && gtk_widget_get_visible(GTK_WIDGET(thorax)));
  if (thorax) {
    AD_CHECK(ad_plot_view_get_n_series(thorax) == 3);
    AD_CHECK(g_strcmp0(ad_plot_view_get_series_label(thorax, 0), _("Shoulder flexion (thorax)")) ==
             0);
    const AdPlot *p = ad_plot_view_get_plot(thorax);
    AD_CHECK(isnan(p->series[0].y[25]));
    AD_CHECK_ABS(p->series[0].y[50], 0.5 * 180 / G_PI, 1e-9);
    AD_CHECK_ABS(p->series[1].y[75], 0.25 * sin(G_PI * 75 / RATE / 2) * 180 / G_PI, 1e-9);
  }
  GtkWidget *peaks = ui_test_find_typed(screen, GTK_TYPE_TREE_VIEW, _("Peak values"));
  int row = peaks ? find_row(peaks, 0, _("Shoulder flexion (thorax)")) : -1;
  AD_CHECK_MSG(row >= 0, "no thorax peak row");
  if (row >= 0) {
    g_autofree char *v = cell(peaks, row, 1), *at = cell(peaks, row, 2);
    g_autofree char *want_v = g_strdup_printf(_("%.1f°"), 0.5 * 180 / G_PI);
    g_autofree char *want_t = g_strdup_printf(_("%.2f s"), 1.0);
    AD_CHECK_MSG(g_strcmp0(v, want_v) == 0 && g_strcmp0(at, want_t) == 0, "%s at %s", v, at);
  }
  GtkWidget *ex = ui_test_find_typed(screen, GTK_TYPE_TREE_VIEW, _("Frames not analysed"));
  AD_CHECK(ex && gtk_widget_get_mapped(ex));
  if (ex) {
    GtkTreeModel *m = gtk_tree_view_get_model(GTK_TREE_VIEW(ex));
    AD_CHECK(gtk_tree_model_iter_n_children(m, NULL) == 2);
    g_autofree char *from = cell(ex, 0, 0), *to = cell(ex, 0, 1), *n = cell(ex, 0, 2);
    g_autofree char *seg = cell(ex, 0, 3), *why = cell(ex, 0, 4), *why2 = cell(ex, 1, 4);
    g_autofree char *want_from = g_strdup_printf(_("%.2f s"), 0.4);
    g_autofree char *want_to = g_strdup_printf(_("%.2f s"), 0.58);
    AD_CHECK_MSG(g_strcmp0(from, want_from) == 0 && g_strcmp0(to, want_to) == 0 &&
                 g_strcmp0(n, "10") == 0 && g_strcmp0(seg, _("forearm")) == 0,
                 "%s %s %s %s", from, to, n, seg);
    g_autofree char *want = g_strdup_printf(
        _("%s: %s missing (%d of %d markers seen) for longer than a gap is filled"),
        _("forearm"), "FA2 FA4", 2, 4);
    AD_CHECK_MSG(g_strcmp0(why, want) == 0, "%s", why);
    g_autofree char *want2 = g_strdup_printf(
        _("%s: the markers do not fit rigidly (RMS residual %.1f mm, limit %.0f mm)"), _("hand"),
        14.2, 10.0);
    AD_CHECK_MSG(g_strcmp0(why2, want2) == 0, "%s", why2);
  }
  /* the plain analysis: no thorax plot, every frame analysed */
  AD_CHECK(ad_results_screen_show_trial(AD_RESULTS_SCREEN(screen), plain));
  ui_test_spin_for(0.3);
  AD_CHECK(thorax && !gtk_widget_get_visible(GTK_WIDGET(thorax)));
  AD_CHECK(ex && !gtk_widget_get_mapped(ex));
  AD_CHECK(peaks && find_row(peaks, 0, _("Shoulder flexion (thorax)")) < 0);
  gtk_widget_destroy(win);
  ad_db_close(db);
  ui_test_remove_tree(tmp);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  setlocale(LC_ALL, "");
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_real_results);
  return ad_test_finish();
}
