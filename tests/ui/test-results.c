/* test-results.c — the Results screen (ui/results) on a store filled here,
 * under Xvfb (gtk_test_init): the empty state; the plots of a trial with
 * the series it stored (names as app/cli/cli-db-store.c writes them); the
 * peak table against the closed-form peaks of the series written
 * (12.5 sin(πt/2) N·m peaks at 1.00 s); the torque components when no
 * clinical moment was stored; a click on a legend entry toggles that
 * series; a click in a plot moves the shared cursor of every plot; the
 * comparison across the trials of a session and of the same trial across
 * sessions. Writes results.png (or results-it.png with --italian, which
 * checks the Italian words) as artefacts.
 */
#include "config.h"

#include "ad-application.h"
#include "ad-arm-plots.h"
#include "ad-format.h"
#include "ad-plot-view.h"
#include "ad-report-norms.h"
#include "ad-results-screen.h"
#include "ad-results-tables.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <glib/gi18n.h>
#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <locale.h>
#include <math.h>
#include <string.h>

static char *tmp_dir;
static gboolean italian;
static const char *cli_path; /* armdyn-cli, for the end-to-end case */

/* A number as the window must show it in the test's language, made here
 * independently of ad_format_number: a decimal comma in Italian (whatever
 * the C library's locale), a true minus. */
static char *shown(double v, int decimals)
{
  g_autofree char *c = g_strdup_printf("%.*f", decimals, fabs(v));
  if (italian)
    g_strdelimit(c, ".", ',');
  return g_strconcat(v < 0 ? "−" : "", c, NULL);
}

#define RATE 60.0
#define N_FRAMES 121 /* 0 … 2 s */

/* What the X server shows of the window (tree view headers included,
 * which an offscreen gtk_widget_draw leaves blank). */
static void write_png(GtkWidget *w, const char *file)
{
  GdkWindow *gw = gtk_widget_get_window(w);
  gdk_display_sync(gtk_widget_get_display(w));
  ui_test_spin_for(0.1);
  GdkPixbuf *pb = gdk_pixbuf_get_from_window(gw, 0, 0, gdk_window_get_width(gw),
                                             gdk_window_get_height(gw));
  AD_CHECK(pb != NULL);
  if (!pb)
    return;
  const char *dir = g_getenv("ARTEFACTS");
  g_autofree char *path = g_build_filename(dir ? dir : ".", file, NULL);
  AD_CHECK(gdk_pixbuf_save(pb, path, "png", NULL, NULL));
  g_object_unref(pb);
}

/* A stored analysis of trial_id: the series named as the CLI stores them.
 * amp scales the moments; with_moments FALSE stores torques only. */
static void add_analysis(AdDb *db, gint64 trial_id, double amp, gboolean with_moments)
{
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  r->trial_id = trial_id;
  /* With the moments, the sensitivity table of two results as the store
   * keeps it (ad_analysis_record_describe_bands): shares of markers,
   * calibration (not run), static trial, anthropometry. */
  r->parameters = g_strdup(with_moments ? "--test\n"
                                          "uncertainty-share-shoulder_flexion_moment=0.250 nan 0.125 0.625\n"
                                          "uncertainty-share-hand_speed=0.900 nan 0.100 0.000\n"
                                        : "--test\n");
  r->engine_version = g_strdup("test");
  double v[N_FRAMES];
  static const char *const torques[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                         "T21x2", "T32y2", "T32z2"};
  static const char *const angles[7] = {"shoulder_flexion", "shoulder_abduction",
                                        "shoulder_rotation", "elbow_flexion", "pronation",
                                        "wrist_flexion", "wrist_deviation"};
  static const char *const moments[7] = {
      "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
      "elbow_flexion_moment",    "elbow_pronation_moment",    "wrist_flexion_moment",
      "wrist_radial_dev_moment"};
  for (int j = 0; j < 7; j++) {
    for (int i = 0; i < N_FRAMES; i++) {
      double t = i / RATE;
      /* frames 20-29 not analysed: a gap */
      v[i] = i >= 20 && i < 30 ? (double)NAN : amp * (1.0 - 0.1 * j) * sin(G_PI * t / 2);
    }
    ad_analysis_record_add_series(r, torques[j], "N.m", 0, RATE, v, N_FRAMES);
    if (with_moments)
      ad_analysis_record_add_series(r, moments[j], "N.m", 0, RATE, v, N_FRAMES);
    if (with_moments && j == 3) { /* an uncertainty band of elbow flexion: −0.5 … +0.7 N·m */
      double band[N_FRAMES];
      g_autofree char *lo = g_strconcat(moments[j], "_lo", NULL);
      g_autofree char *hi = g_strconcat(moments[j], "_hi", NULL);
      for (int i = 0; i < N_FRAMES; i++)
        band[i] = v[i] - 0.5;
      ad_analysis_record_add_series(r, lo, "N.m", 0, RATE, band, N_FRAMES);
      for (int i = 0; i < N_FRAMES; i++)
        band[i] = v[i] + 0.7;
      ad_analysis_record_add_series(r, hi, "N.m", 0, RATE, band, N_FRAMES);
    }
    for (int i = 0; i < N_FRAMES; i++)
      v[i] = i >= 20 && i < 30 ? (double)NAN : 0.2 * (j + 1) * sin(G_PI * i / RATE);
    ad_analysis_record_add_series(r, angles[j], "rad", 0, RATE, v, N_FRAMES);
  }
  const char *axes[3] = {"hand_x", "hand_y", "hand_z"};
  for (int k = 0; k < 3; k++) {
    for (int i = 0; i < N_FRAMES; i++) {
      double t = i / RATE;
      v[i] = k == 0 ? 0.3 + 0.25 * sin(G_PI * t / 2) : k == 1 ? 0.05 * t : 0.1 * cos(G_PI * t);
    }
    ad_analysis_record_add_series(r, axes[k], "m", 0, RATE, v, N_FRAMES);
  }
  for (int i = 0; i < N_FRAMES; i++)
    v[i] = 0.8 * sin(G_PI * i / RATE / 2);
  ad_analysis_record_add_series(r, "hand_speed", "m/s", 0, RATE, v, N_FRAMES);
  for (int i = 0; i < N_FRAMES; i++)
    v[i] = i >= 80 && i < 85 ? 1.0 : 0.0; /* eq. 30 flagged frames 80-84 */
  ad_analysis_record_add_series(r, "near_singular", "1", 0, RATE, v, N_FRAMES);
  g_autoptr(GError) error = NULL;
  AD_CHECK_MSG(ad_analysis_add(db, r, &error) > 0, "%s", error ? error->message : "");
}

static gint64 add_trial(AdDb *db, gint64 session_id, AdTrialKind kind, const char *label)
{
  g_autoptr(GError) error = NULL;
  gint64 id = ui_test_add_trial(db, session_id, kind, label, RATE, N_FRAMES, &error);
  AD_CHECK_MSG(id > 0, "%s", error ? error->message : "");
  return id;
}

static char *cell(GtkWidget *tree_scroll, int row, int col)
{
  GtkTreeView *tv = GTK_TREE_VIEW(gtk_bin_get_child(GTK_BIN(tree_scroll)));
  GtkTreeModel *m = gtk_tree_view_get_model(tv);
  GtkTreeIter it;
  char *s = NULL;
  if (gtk_tree_model_iter_nth_child(m, &it, NULL, row))
    gtk_tree_model_get(m, &it, col, &s, -1);
  return s;
}

static GtkWidget *table_named(GtkWidget *root, const char *name)
{
  GtkWidget *tv = ui_test_find_typed(root, GTK_TYPE_TREE_VIEW, name);
  AD_CHECK_MSG(GTK_IS_TREE_VIEW(tv), "no table named %s", name);
  return tv ? gtk_widget_get_parent(tv) : NULL;
}

static gint64 add_session(AdDb *db, gint64 patient_id, const char *date)
{
  g_autoptr(GError) error = NULL;
  gint64 id = ui_test_add_session(db, patient_id, date, &error);
  AD_CHECK_MSG(id > 0, "%s", error ? error->message : "");
  return id;
}

static gboolean label_has(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && gtk_widget_get_mapped(w) &&
         strstr(gtk_label_get_text(GTK_LABEL(w)), text) != NULL;
}

/* Two cameras calibrated well (1.2 mm): with its trials (markers from a
 * file, no videos) the session is then ready to analyse. */
static void calibrate(AdDb *db, gint64 session_id)
{
  g_autoptr(GError) error = NULL;
  for (int i = 0; i < 2; i++) {
    g_autoptr(AdCamera) c = ad_camera_new();
    c->session_id = session_id;
    c->camera_index = i;
    gint64 cam = ad_camera_add(db, c, &error);
    AD_CHECK_MSG(cam > 0, "%s", error ? error->message : "");
    g_autoptr(AdCalibration) k = ad_calibration_new();
    k->camera_id = cam;
    k->image_frame = -1;
    k->n_params = 11;
    for (int j = 0; j < 11; j++)
      k->dlt[j] = 1.0 + j;
    k->rms_residual_px = 0.4;
    k->error_3d_mm = 1.2;
    AD_CHECK_MSG(ad_calibration_add(db, k, &error) > 0, "%s", error ? error->message : "");
  }
}

/* Every column of the peak table, the norm's source last, is shown whole
 * without scrolling sideways (acceptance L5: at 1580 px the source was
 * cut off). The results screen in this window is as wide as in a 1580 px
 * main window beside its sidebar. */
static void check_peak_columns_fit(GtkWidget *peaks)
{
  GtkTreeView *tv = GTK_TREE_VIEW(gtk_bin_get_child(GTK_BIN(peaks)));
  GtkAdjustment *h = gtk_scrolled_window_get_hadjustment(GTK_SCROLLED_WINDOW(peaks));
  AD_CHECK_MSG(gtk_adjustment_get_upper(h) <= gtk_adjustment_get_page_size(h) + 1.0,
               "the peak table scrolls sideways: %.0f px of content in %.0f px",
               gtk_adjustment_get_upper(h), gtk_adjustment_get_page_size(h));
  guint n = gtk_tree_view_get_n_columns(tv);
  GtkTreeViewColumn *last = gtk_tree_view_get_column(tv, (int)n - 1);
  int right = gtk_tree_view_column_get_x_offset(last) + gtk_tree_view_column_get_width(last);
  AD_CHECK_MSG(right <= gtk_widget_get_allocated_width(GTK_WIDGET(tv)) + 1,
               "the source column ends at %d px, the table is %d px wide", right,
               gtk_widget_get_allocated_width(GTK_WIDGET(tv)));
}

/* Column c of a table is read whole on every row: the cell's natural
 * width within the column's (the car controls' "Limiting joint" was cut
 * to "shoulder abduc…" at 1366 px, look15). */
static void check_column_whole(GtkTreeView *tv, int c)
{
  GtkTreeViewColumn *col = gtk_tree_view_get_column(tv, c);
  GtkTreeModel *m = gtk_tree_view_get_model(tv);
  GList *cells = gtk_cell_layout_get_cells(GTK_CELL_LAYOUT(col));
  GtkCellRenderer *r = cells ? cells->data : NULL;
  g_list_free(cells);
  AD_CHECK(r != NULL);
  GtkTreeIter it;
  int row = 0, worst = 0;
  for (gboolean ok = r && gtk_tree_model_get_iter_first(m, &it); ok;
       ok = gtk_tree_model_iter_next(m, &it), row++) {
    gtk_tree_view_column_cell_set_cell_data(col, m, &it, FALSE, FALSE);
    int min = 0, nat = 0;
    gtk_cell_renderer_get_preferred_width(r, GTK_WIDGET(tv), &min, &nat);
    worst = MAX(worst, nat - gtk_tree_view_column_get_width(col));
  }
  AD_CHECK_MSG(worst <= 0, "'%s' is cut: a cell needs %d px more than the column's %d px",
               gtk_tree_view_column_get_title(col), worst, gtk_tree_view_column_get_width(col));
}

/* The peak table (and the car controls' one) is as tall as its rows and
 * leaves the wheel to the page (it showed 7½ of 8 rows and scrolled
 * itself under the pointer). */
static void check_peak_rows_fit(GtkWidget *peaks)
{
  GtkAdjustment *v = gtk_scrolled_window_get_vadjustment(GTK_SCROLLED_WINDOW(peaks));
  AD_CHECK_MSG(gtk_adjustment_get_upper(v) <= gtk_adjustment_get_page_size(v) + 1.0,
               "the peak table scrolls by itself: %.0f px of rows in %.0f px",
               gtk_adjustment_get_upper(v), gtk_adjustment_get_page_size(v));
  GdkWindow *win = gtk_widget_get_window(peaks);
  AD_CHECK(win != NULL);
  if (!win)
    return;
  GdkEvent *ev = gdk_event_new(GDK_SCROLL);
  ev->scroll.window = g_object_ref(win);
  ev->scroll.direction = GDK_SCROLL_DOWN;
  ev->scroll.time = GDK_CURRENT_TIME;
  GdkSeat *seat = gdk_display_get_default_seat(gdk_window_get_display(win));
  gdk_event_set_device(ev, gdk_seat_get_pointer(seat));
  gdk_event_set_source_device(ev, gdk_seat_get_pointer(seat));
  gboolean kept = gtk_widget_event(peaks, ev);
  gdk_event_free(ev);
  AD_CHECK_MSG(!kept, "the peak table keeps the mouse wheel from the page");
}

static void test_results(void)
{
  g_autofree char *path = g_build_filename(tmp_dir, "results.db", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  gint64 patient =
      ui_test_add_patient(db, "Anna Bianchi", "1971-05-20", AD_SEX_FEMALE, 64.5, 1.66, NULL);
  AD_CHECK(patient > 0);
  gint64 s_empty = add_session(db, patient, "2023-11-10");
  gint64 empty_trials[2] = {add_trial(db, s_empty, AD_TRIAL_STATIC, "static"),
                            add_trial(db, s_empty, AD_TRIAL_DYNAMIC, "reach forward 1")};
  /* not analysed */
  gint64 s1 = add_session(db, patient, "2024-03-01");
  add_trial(db, s1, AD_TRIAL_STATIC, "static");
  gint64 reach1 = add_trial(db, s1, AD_TRIAL_DYNAMIC, "reach forward 1");
  gint64 lift = add_trial(db, s1, AD_TRIAL_DYNAMIC, "lift");
  add_analysis(db, reach1, 12.5, TRUE);
  add_analysis(db, lift, 8.0, FALSE); /* torques only */
  gint64 s2 = add_session(db, patient, "2024-09-01");
  gint64 reach2 = add_trial(db, s2, AD_TRIAL_DYNAMIC, "Reach forward 2");
  add_analysis(db, reach2, 15.0, TRUE);

  GtkWidget *screen = ad_results_screen_new();
  GtkWidget *win = ui_test_window_with(screen, 1180, 960);
  AdResultsScreen *rs = AD_RESULTS_SCREEN(screen);

  /* A session without analysis: the empty state says what to do. */
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, s_empty, &error));
  ui_test_spin_for(0.2);
  GtkWidget *empty = ui_test_find_by_name(screen, _("No analysis yet"));
  AD_CHECK(empty != NULL && gtk_widget_is_visible(empty) && gtk_widget_get_mapped(empty));
  AD_CHECK(ad_results_screen_get_trial_id(rs) == 0);
  if (italian)
    AD_CHECK_MSG(g_strcmp0(_("No analysis yet"), "Nessuna analisi") == 0, "%s",
                 _("No analysis yet"));
  write_png(win, italian ? "results-empty-it.png" : "results-empty.png");
  /* Not calibrated yet: it says what is left to do, not "press Analyse". */
  const char *todo = _("Digitise the static trial and at least one dynamic trial, then analyse "
                       "them: the plots of joint angles, moments, hand speed and workspace, "
                       "and the peak values, appear here.");
  const char *ready = _("Everything is calibrated and digitised: press Analyse. The plots of "
                        "joint angles, moments, hand speed and workspace, and the peak values, "
                        "then appear here.");
  AD_CHECK(ui_test_find(screen, label_has, todo) != NULL);
  AD_CHECK(ui_test_find(screen, label_has, ready) == NULL);
  if (!italian)
    AD_CHECK(ui_test_find(screen, label_has, "press Analyse") == NULL);
  /* Calibrated, every step done but the analysis: "press Analyse"
   * (acceptance review L6), both on loading and when shown again. */
  calibrate(db, s_empty);
  /* Its trials hold points (a trial with neither videos, markers nor
   * points is not digitised). */
  g_autoptr(GPtrArray) empty_cams = ad_camera_list(db, s_empty, NULL);
  AD_CHECK(empty_cams && empty_cams->len == 2);
  for (int i = 0; empty_cams && empty_cams->len > 0 && i < 2; i++) {
    AdPoint pt = {.marker_index = 0, .frame = 0, .u_px = 320.0, .v_px = 240.0,
                  .source = AD_POINT_MANUAL};
    AD_CHECK(ad_points_set(db, empty_trials[i], ((AdCamera *)empty_cams->pdata[0])->id, &pt,
                           NULL));
  }
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, s_empty, &error));
  ui_test_spin_for(0.2);
  AD_CHECK(ui_test_find(screen, label_has, ready) != NULL);
  AD_CHECK(ui_test_find(screen, label_has, todo) == NULL);
  if (!italian)
    AD_CHECK(ui_test_find(screen, label_has, "press Analyse") != NULL);
  else
    AD_CHECK(ui_test_find(screen, label_has, "Analizza") != NULL);

  /* Session 1: its two analysed trials, the first shown. */
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, s1, &error));
  ui_test_spin_for(0.3);
  AD_CHECK(!gtk_widget_get_mapped(empty));
  AD_CHECK(ad_results_screen_get_trial_id(rs) == reach1);
  AdPlotView *angles =
      AD_PLOT_VIEW(ui_test_find_typed(screen, AD_TYPE_PLOT_VIEW, _("Joint angles plot")));
  AdPlotView *moments = AD_PLOT_VIEW(ui_test_find_by_name(screen, _("Net joint moments plot")));
  AdPlotView *speed = AD_PLOT_VIEW(ui_test_find_by_name(screen, _("Hand speed plot")));
  AdPlotView *work = AD_PLOT_VIEW(ui_test_find_by_name(screen, _("Workspace plot")));
  AD_CHECK(angles && moments && speed && work);
  if (!angles || !moments || !speed || !work)
    return;
  AD_CHECK(ad_plot_view_get_n_series(angles) == 7);
  AD_CHECK(ad_plot_view_get_n_series(moments) == 7);
  AD_CHECK(ad_plot_view_get_n_series(speed) == 1);
  AD_CHECK(ad_plot_view_get_n_series(work) == 1);
  AD_CHECK(g_strcmp0(ad_plot_view_get_series_label(moments, 3), _("Elbow flexion")) == 0);
  AD_CHECK(g_strcmp0(ad_plot_view_get_plot(moments)->title, _("Net joint moments")) == 0);
  /* Angles in degrees: elbow flexion 0.8 rad peak → 45.8°. */
  const AdPlot *ap = ad_plot_view_get_plot(angles);
  double mx = 0;
  for (size_t i = 0; i < ap->series[3].n; i++)
    if (isfinite(ap->series[3].y[i]))
      mx = fmax(mx, ap->series[3].y[i]);
  AD_CHECK_ABS(mx, 0.8 * 180 / G_PI, 1e-9);
  AD_CHECK(isnan(ap->series[3].y[25])); /* the gap stays a gap */
  /* Near-singular frames are gaps in the moments, not in the angles. */
  AD_CHECK(isfinite(ap->series[3].y[82]));
  const AdPlot *mp = ad_plot_view_get_plot(moments);
  AD_CHECK(isnan(mp->series[3].y[82]) && isnan(mp->series[0].y[80]));
  AD_CHECK(isfinite(mp->series[3].y[79]) && isfinite(mp->series[3].y[85]));
  /* The stored band "<series>_lo/_hi" is shaded around its series, with
   * the series' gaps; the other series have none. */
  AD_CHECK(mp->series[3].lo && mp->series[3].hi && !mp->series[0].lo && !mp->series[2].hi);
  if (mp->series[3].lo && mp->series[3].hi) {
    AD_CHECK_ABS(mp->series[3].lo[50], mp->series[3].y[50] - 0.5, 1e-12);
    AD_CHECK_ABS(mp->series[3].hi[50], mp->series[3].y[50] + 0.7, 1e-12);
    AD_CHECK(isnan(mp->series[3].lo[82]) && isnan(mp->series[3].hi[25]));
  }

  /* The peak table: the closed-form peaks of what was stored. */
  GtkWidget *peaks = table_named(screen, _("Peak values"));
  if (peaks) {
    check_peak_columns_fit(peaks);
    check_peak_rows_fit(peaks);
  }
  if (peaks) {
    g_autofree char *q = cell(peaks, 0, 0), *v0 = cell(peaks, 0, 1), *q3 = cell(peaks, 3, 0);
    g_autofree char *v3 = cell(peaks, 3, 1), *t3 = cell(peaks, 3, 2);
    g_autofree char *n_v0 = shown(12.5, 1), *n_v3 = shown(12.5 * 0.7, 1), *n_t = shown(1.0, 2);
    g_autofree char *want_v0 = g_strdup_printf(_("%s N·m"), n_v0);
    g_autofree char *want_v3 = g_strdup_printf(_("%s N·m"), n_v3);
    g_autofree char *want_t = g_strdup_printf(_("%s s"), n_t);
    AD_CHECK(g_strcmp0(q, C_("report", "Shoulder flexion moment")) == 0);
    AD_CHECK_MSG(g_strcmp0(v0, want_v0) == 0, "%s", v0);
    AD_CHECK(g_strcmp0(q3, C_("report", "Elbow flexion moment")) == 0);
    AD_CHECK_MSG(g_strcmp0(v3, want_v3) == 0, "%s", v3);
    AD_CHECK_MSG(g_strcmp0(t3, want_t) == 0, "%s", t3);
    g_autofree char *qs = cell(peaks, 7, 0), *vs = cell(peaks, 7, 1);
    g_autofree char *n_s = shown(0.8, 2);
    g_autofree char *want_s = g_strdup_printf(_("%s m/s"), n_s);
    AD_CHECK(g_strcmp0(qs, _("Hand speed")) == 0);
    AD_CHECK_MSG(g_strcmp0(vs, want_s) == 0, "%s", vs);
  }

  /* The sensitivity table: the stored shares in per cent, a dash for the
   * source not run, the largest share's source named as dominant. */
  GtkWidget *sens = table_named(screen, _("Sources of uncertainty"));
  if (sens) {
    g_autofree char *r0 = cell(sens, 0, 0), *m0 = cell(sens, 0, 1), *c0 = cell(sens, 0, 2);
    g_autofree char *s0 = cell(sens, 0, 3), *a0 = cell(sens, 0, 4), *d0 = cell(sens, 0, 5);
    g_autofree char *r1 = cell(sens, 1, 0), *m1 = cell(sens, 1, 1), *d1 = cell(sens, 1, 5);
    g_autofree char *extra = cell(sens, 2, 0);
    AD_CHECK_MSG(g_strcmp0(r0, g_dpgettext2(NULL, "report", "Shoulder flexion moment")) == 0,
                 "%s", r0);
    AD_CHECK_MSG(g_strcmp0(m0, "25 %") == 0 && g_strcmp0(c0, "—") == 0 &&
                     g_strcmp0(s0, "13 %") == 0 && g_strcmp0(a0, "63 %") == 0,
                 "%s %s %s %s", m0, c0, s0, a0);
    AD_CHECK_MSG(g_strcmp0(d0, _("Anthropometry")) == 0, "%s", d0);
    AD_CHECK_MSG(g_strcmp0(r1, g_dpgettext2(NULL, "report", "Hand speed")) == 0 &&
                     g_strcmp0(m1, "90 %") == 0 && g_strcmp0(d1, _("Markers")) == 0,
                 "%s %s %s", r1, m1, d1);
    AD_CHECK(extra == NULL); /* only the results stored */
    /* As tall as its rows, the wheel left to the page (it scrolled by
     * itself in 200 px: 15 rows on the demo, 2 here in a mostly empty box). */
    GtkWidget *sw = sens, *tv = gtk_bin_get_child(GTK_BIN(sens));
    GtkPolicyType hp, vp;
    gtk_scrolled_window_get_policy(GTK_SCROLLED_WINDOW(sw), &hp, &vp);
    AD_CHECK_MSG(vp == GTK_POLICY_NEVER, "the sensitivity table scrolls by itself");
    int h_rows;
    gtk_widget_get_preferred_height(tv, NULL, &h_rows);
    AD_CHECK_MSG(gtk_widget_get_allocated_height(sw) <= h_rows + 4,
                 "the sensitivity table is %d px tall for %d px of rows",
                 gtk_widget_get_allocated_height(sw), h_rows);
    check_peak_rows_fit(sw);
  }

  /* The movement phase of 0.8 sin(πt/2) m/s: above 5 % of its peak from
   * t = (2/π) asin(0.05) to 2 − that (metrics.h's threshold). */
  const AdPlot *sp = ad_plot_view_get_plot(speed);
  AD_CHECK(sp->n_phases == 1);
  if (sp->n_phases == 1) {
    double t_on = 2 / G_PI * asin(0.05);
    AD_CHECK_ABS(sp->phases[0].t_start_s, t_on, 2e-3);
    AD_CHECK_ABS(sp->phases[0].t_end_s, 2 - t_on, 2e-3);
  }
  /* No subject model stored with these analyses: no car control, and the
   * table says why instead. */
  GtkWidget *ctl = ui_test_find_typed(screen, GTK_TYPE_TREE_VIEW, _("Car controls"));
  AD_CHECK(ctl != NULL && !gtk_widget_get_mapped(ctl));

  /* A click on the legend entry of elbow flexion toggles it off and on. */
  const AdPlotLayout *l = ad_plot_view_get_layout(moments);
  /* The 7 moments, then the normative bands of those with a norm. */
  size_t n_bands = ad_plot_view_get_plot(moments)->n_ranges;
  AD_CHECK_MSG(l->n_legend == 7 + n_bands, "%zu legend entries, %zu bands", l->n_legend, n_bands);
  double ex = l->legend[3].x + 4, ey = l->legend[3].y + l->legend[3].h / 2;
  ui_test_click(GTK_WIDGET(moments), ex, ey);
  AD_CHECK(!ad_plot_view_get_series_visible(moments, 3));
  AD_CHECK(ad_plot_view_get_plot(moments)->series[3].hidden);
  AD_CHECK(ad_plot_view_get_series_visible(moments, 2));
  ui_test_click(GTK_WIDGET(moments), ex, ey);
  AD_CHECK(ad_plot_view_get_series_visible(moments, 3));
  /* By keyboard: 4 toggles the fourth series; → moves the cursor a frame. */
  gtk_widget_grab_focus(GTK_WIDGET(moments));
  GdkEvent *key = gdk_event_new(GDK_KEY_PRESS);
  key->key.window = g_object_ref(gtk_widget_get_window(GTK_WIDGET(moments)));
  key->key.keyval = GDK_KEY_4;
  gdk_event_set_device(key, gdk_seat_get_keyboard(gdk_display_get_default_seat(
                                gtk_widget_get_display(GTK_WIDGET(moments)))));
  gtk_widget_event(GTK_WIDGET(moments), key);
  AD_CHECK(!ad_plot_view_get_series_visible(moments, 3));
  gtk_widget_event(GTK_WIDGET(moments), key);
  AD_CHECK(ad_plot_view_get_series_visible(moments, 3));
  ad_plot_view_set_cursor_time(moments, 1.0);
  key->key.keyval = GDK_KEY_Right;
  gtk_widget_event(GTK_WIDGET(moments), key);
  AD_CHECK_ABS(ad_plot_view_get_cursor_time(moments), 1.0 + 1 / RATE, 1e-9);
  gdk_event_free(key);

  /* A click in a plot at 1.5 s sets the cursor of the screen and every plot. */
  double x = ad_plot_layout_x_of(l, 1.5), y = l->area_y + l->area_h / 2;
  ui_test_click(GTK_WIDGET(moments), x, y);
  double px_s = (l->t_max_s - l->t_min_s) / l->area_w;
  AD_CHECK_ABS(ad_results_screen_get_cursor_time(rs), 1.5, px_s);
  AD_CHECK_ABS(ad_plot_view_get_cursor_time(angles), 1.5, px_s);
  AD_CHECK_ABS(ad_plot_view_get_cursor_time(work), 1.5, px_s);
  /* … and the screen's cursor (the digitiser's side) moves the plots. */
  g_object_set(rs, "cursor-time", 0.5, NULL);
  AD_CHECK_ABS(ad_plot_view_get_cursor_time(speed), 0.5, 1e-12);
  ui_test_spin_for(0.2);
  write_png(win, italian ? "results-it.png" : "results.png");

  /* Lift stored no clinical moment: its torque components are shown. */
  AD_CHECK(ad_results_screen_show_trial(rs, lift));
  AD_CHECK(g_strcmp0(ad_plot_view_get_plot(moments)->title, _("Joint torques (eq. 27)")) == 0);
  AD_CHECK(ad_plot_view_get_n_series(moments) == 7);
  AD_CHECK(g_strcmp0(ad_plot_view_get_series_label(moments, 0), "T10x1") == 0);
  AD_CHECK(!ad_results_screen_show_trial(rs, reach2)); /* another session's */

  /* Compare: the trials of this session, then reach forward in every session. */
  AD_CHECK(ad_results_screen_show_trial(rs, reach1));
  ad_results_screen_show_view(rs, "compare");
  ui_test_spin_for(0.2);
  AdPlotView *cmp = AD_PLOT_VIEW(ui_test_find_by_name(screen, _("Comparison plot")));
  /* The combos are named by their mnemonic labels, without the underscore. */
  g_auto(GStrv) trials_parts = g_strsplit(_("_Trials"), "_", -1);
  g_auto(GStrv) quantity_parts = g_strsplit(_("_Quantity"), "_", -1);
  g_autofree char *trials_name = g_strjoinv("", trials_parts);
  g_autofree char *quantity_name = g_strjoinv("", quantity_parts);
  GtkWidget *scope = ui_test_find_typed(screen, GTK_TYPE_COMBO_BOX, trials_name);
  AD_CHECK(cmp && GTK_IS_COMBO_BOX(scope));
  if (cmp && scope) {
    /* elbow flexion moment: lift has none stored, so one series */
    AD_CHECK(ad_plot_view_get_n_series(cmp) == 1);
    gtk_combo_box_set_active_id(GTK_COMBO_BOX(scope), "patient");
    AD_CHECK(ad_plot_view_get_n_series(cmp) == 2); /* reach forward 1 and 2, two sessions */
    GtkWidget *ct = table_named(screen, _("Peak of each trial"));
    g_autofree char *v1 = ct ? cell(ct, 1, 2) : NULL;
    g_autofree char *n1 = shown(15.0 * 0.7, 1);
    g_autofree char *want = g_strdup_printf(_("%s N·m"), n1);
    AD_CHECK_MSG(g_strcmp0(v1, want) == 0, "%s", v1);
    GtkWidget *qc = ui_test_find_typed(screen, GTK_TYPE_COMBO_BOX, quantity_name);
    gtk_combo_box_set_active_id(GTK_COMBO_BOX(qc), "3:0"); /* hand speed */
    AD_CHECK(ad_plot_view_get_n_series(cmp) == 2);
    gtk_combo_box_set_active_id(GTK_COMBO_BOX(scope), "session");
    AD_CHECK(ad_plot_view_get_n_series(cmp) == 2); /* reach forward 1 and lift */
    ui_test_spin_for(0.2);
    write_png(win, italian ? "results-compare-it.png" : "results-compare.png");
  }

  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  AD_CHECK(ad_results_screen_get_trial_id(rs) == 0);
  gtk_widget_destroy(win);
  ad_db_close(db);
}

/* ---- end to end: a virtual-lab trial analysed by armdyn-cli ----------- */

static gboolean run_cli(char **argv)
{
  g_autoptr(GError) error = NULL;
  g_autofree char *out = NULL, *err = NULL;
  int status = 0;
  gboolean ok = g_spawn_sync(NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &err, &status,
                             &error) &&
                g_spawn_check_wait_status(status, NULL);
  AD_CHECK_MSG(ok, "%s %s: %s", argv[1], argv[2], error ? error->message : err);
  return ok;
}

static void scroll_to_bottom(GtkWidget *w)
{
  if (GTK_IS_SCROLLED_WINDOW(w) && gtk_widget_get_mapped(w)) {
    GtkAdjustment *a = gtk_scrolled_window_get_vadjustment(GTK_SCROLLED_WINDOW(w));
    gtk_adjustment_set_value(a, gtk_adjustment_get_upper(a));
  }
  if (GTK_IS_CONTAINER(w))
    gtk_container_foreach(GTK_CONTAINER(w), (GtkCallback)(void (*)(void))scroll_to_bottom, NULL);
}

/* Fields of one CSV line (quotes as the control library uses them). */
static GPtrArray *csv_fields(const char *line)
{
  GPtrArray *f = g_ptr_array_new_with_free_func(g_free);
  GString *cur = g_string_new(NULL);
  gboolean quoted = FALSE;
  for (const char *p = line; *p && *p != '\n' && *p != '\r'; p++) {
    if (*p == '"')
      quoted = !quoted;
    else if (*p == ',' && !quoted) {
      g_ptr_array_add(f, g_string_free(cur, FALSE));
      cur = g_string_new(NULL);
    } else
      g_string_append_c(cur, *p);
  }
  g_ptr_array_add(f, g_string_free(cur, FALSE));
  return f;
}

/* The car controls on the workspace view: one per row of the control
 * table, each at its library position from the (right) shoulder — x, y +
 * 180 mm (the shoulder 0.18 m right of the driver's centreline), z, read
 * here from data/controls/compact-car.csv — and with the verdict the
 * table states in words: ● reachable, ○ not reached yet, ✕ out of reach. */
static void check_workspace_controls(AdPlotView *work, GtkWidget *ctl_tv)
{
  g_autofree char *csv_path = g_build_filename(SOURCE_DATADIR, "controls", "compact-car.csv", NULL);
  g_autofree char *text = NULL;
  AD_CHECK_MSG(g_file_get_contents(csv_path, &text, NULL, NULL), "cannot read %s", csv_path);
  if (!text)
    return;
  GtkTreeModel *m = gtk_tree_view_get_model(GTK_TREE_VIEW(ctl_tv));
  int rows = gtk_tree_model_iter_n_children(m, NULL);
  guint n = ad_plot_view_get_n_controls(work);
  AD_CHECK_MSG(n == (guint)rows, "%u controls on the workspace view, %d in the table", n, rows);
  g_auto(GStrv) lines = g_strsplit(text, "\n", -1);
  int kinds[3] = {0, 0, 0};
  for (guint i = 0; i < n && (int)i < rows; i++) {
    const AdWorkspaceControl *c = ad_plot_view_get_control(work, i);
    gboolean found = FALSE;
    for (char **l = lines; *l && !found; l++) {
      if (**l == '#' || !**l)
        continue;
      g_autoptr(GPtrArray) f = csv_fields(*l);
      /* the library's label in the window's language (the catalogue has it) */
      if (f->len < 5 || g_strcmp0(_(f->pdata[1]), c->label) != 0)
        continue;
      found = TRUE;
      double want[3] = {g_ascii_strtod(f->pdata[2], NULL) / 10,
                        g_ascii_strtod(f->pdata[3], NULL) / 10 + 18,
                        g_ascii_strtod(f->pdata[4], NULL) / 10};
      for (int k = 0; k < 3; k++)
        AD_CHECK_MSG(fabs(c->xyz_cm[k] - want[k]) < 1e-9, "%s: coordinate %d at %.3f cm, want %.3f",
                     c->label, k, c->xyz_cm[k], want[k]);
    }
    AD_CHECK_MSG(found, "control %s is not in the library", c->label);
    GtkTreeIter it;
    g_autofree char *name = NULL, *reach = NULL;
    if (!gtk_tree_model_iter_nth_child(m, &it, NULL, (int)i))
      continue;
    gtk_tree_model_get(m, &it, 0, &name, 1, &reach, -1);
    AD_CHECK_MSG(g_strcmp0(name, c->label) == 0, "row %u: %s, view: %s", i, name, c->label);
    const char *sym = c->reachable ? "●" : c->in_arm_range ? "○" : "✕";
    kinds[c->reachable ? 0 : c->in_arm_range ? 1 : 2]++;
    AD_CHECK_MSG(reach && g_str_has_prefix(reach, sym), "%s: the table says '%s', the view %s",
                 c->label, reach, sym);
  }
  printf("# workspace view: %d reachable, %d not reached, %d out of reach\n", kinds[0], kinds[1],
         kinds[2]);
}

/* data/norms read here: the row of `moment` in direction dir for a man
 * (or "any"), scaled by the age curve of factors.csv (linear between its
 * points, held beyond, relative to the row's age_ref_y). FALSE: no row. */
static gboolean norm_of(const char *moment, int dir, double age, double *mean, double *sd)
{
  g_autofree char *iso_path = g_build_filename(SOURCE_DATADIR, "norms", "isometric.csv", NULL);
  g_autofree char *fac_path = g_build_filename(SOURCE_DATADIR, "norms", "factors.csv", NULL);
  g_autofree char *iso = NULL, *fac = NULL;
  if (!g_file_get_contents(iso_path, &iso, NULL, NULL) ||
      !g_file_get_contents(fac_path, &fac, NULL, NULL))
    return FALSE;
  double ca[16], cv[16];
  int nc = 0;
  g_auto(GStrv) fl = g_strsplit(fac, "\n", -1);
  for (char **l = fl; *l; l++) {
    g_autoptr(GPtrArray) f = csv_fields(*l);
    if (**l != '#' && f->len >= 5 && g_strcmp0(f->pdata[0], "age") == 0 && nc < 16)
      ca[nc] = g_ascii_strtod(f->pdata[3], NULL), cv[nc++] = g_ascii_strtod(f->pdata[4], NULL);
  }
#define CURVE(a)                                                                               \
  ((a) <= ca[0] ? cv[0]                                                                        \
   : (a) >= ca[nc - 1]                                                                         \
       ? cv[nc - 1]                                                                            \
       : cv[0] + (cv[nc - 1] - cv[0]) * ((a) - ca[0]) / (ca[nc - 1] - ca[0]))
  AD_CHECK_MSG(nc == 2, "the age curve has %d points: this check interpolates two", nc);
  g_auto(GStrv) il = g_strsplit(iso, "\n", -1);
  gboolean found = FALSE;
  for (int want_any = 0; want_any <= 1 && !found; want_any++)
    for (char **l = il; *l && !found; l++) {
      g_autoptr(GPtrArray) f = csv_fields(*l);
      if (**l == '#' || f->len < 6 || g_strcmp0(f->pdata[0], moment) != 0 ||
          g_strcmp0(f->pdata[1], dir > 0 ? "+" : "-") != 0 ||
          g_strcmp0(f->pdata[2], want_any ? "any" : "male") != 0)
        continue;
      double k = nc == 2 ? CURVE(age) / CURVE(g_ascii_strtod(f->pdata[3], NULL)) : 1;
      *mean = g_ascii_strtod(f->pdata[4], NULL) * k;
      *sd = *(char *)f->pdata[5] ? g_ascii_strtod(f->pdata[5], NULL) * k : (double)NAN;
      found = TRUE;
    }
#undef CURVE
  return found;
}

/* The moments plot's normative bands and the peak table's norm column
 * against data/norms read here, for a man of `age`: one band per moment
 * that has a norm in the direction of its peak, mean ± SD (or the mean ±
 * 1.5 % when the source gives no SD), owned by the moment's series; the
 * table states "mean ± SD N·m" or the mean with "no SD published". */
static void check_norm_bands(AdPlotView *moments, GtkWidget *peaks, double age)
{
  const AdPlot *pl = ad_plot_view_get_plot(moments);
  size_t nq;
  const AdArmQuantity *q = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nq);
  int want_bands = 0, with_sd = 0;
  for (size_t si = 0; si < pl->n_series; si++) {
    const AdPlotSeries *s = &pl->series[si];
    const AdArmQuantity *qi = NULL;
    for (size_t i = 0; i < nq; i++)
      if (g_strcmp0(ad_arm_label(&q[i]), s->label) == 0)
        qi = &q[i];
    AD_CHECK_MSG(qi != NULL, "series %s is not a moment", s->label);
    if (!qi)
      continue;
    double peak = 0;
    for (size_t i = 0; i < s->n; i++)
      if (isfinite(s->y[i]) && fabs(s->y[i]) > fabs(peak))
        peak = s->y[i];
    g_autofree char *moment = g_strndup(qi->series, strlen(qi->series) - strlen("_moment"));
    double mean = NAN, sd = NAN;
    gboolean has = peak != 0 && norm_of(moment, peak > 0 ? 1 : -1, age, &mean, &sd);
    /* no band under core's counting floor (controls.h: 0.05 N·m) */
    gboolean band = has && fabs(peak) >= 0.05;
    const AdPlotRange *r = NULL;
    for (size_t k = 0; k < pl->n_ranges; k++)
      if (pl->ranges[k].owner == (int)si + 1)
        r = &pl->ranges[k];
    AD_CHECK_MSG(band == (r != NULL), "%s: norm %d (peak %.3f), band %d", moment, has, peak,
                 r != NULL);
    /* The table's row of this moment (same order as the plot's series). */
    g_autofree char *row_norm = cell(peaks, (int)si, 4);
    if (has && !band)
      continue;
    if (!has || !r) {
      AD_CHECK_MSG(g_strcmp0(row_norm, "—") == 0, "%s: no norm, the table says %s", moment,
                   row_norm);
      continue;
    }
    want_bands++;
    double sign = peak > 0 ? 1 : -1, half = isfinite(sd) ? sd : 0.015 * mean;
    AD_CHECK_MSG(fabs(r->y_lo - (sign * mean - half)) < 1e-9 &&
                     fabs(r->y_hi - (sign * mean + half)) < 1e-9,
                 "%s: band %.4f … %.4f N·m, want %.4f ± %.4f", moment, r->y_lo, r->y_hi,
                 sign * mean, half);
    AD_CHECK(r->color == s->color);
    g_autofree char *n_mean = shown(mean, 1), *n_sd = shown(sd, 1);
    g_autofree char *want = isfinite(sd) ? g_strdup_printf(_("%s ± %s N·m"), n_mean, n_sd)
                                         : g_strdup_printf(_("%s N·m (no SD published)"), n_mean);
    AD_CHECK_MSG(g_strcmp0(row_norm, want) == 0, "%s: the table says %s, want %s", moment,
                 row_norm, want);
    with_sd += isfinite(sd);
  }
  AD_CHECK_MSG(want_bands >= 2 && with_sd >= 1, "%d normative bands (%d with an SD)", want_bands,
               with_sd);
  printf("# moments plot: %d normative bands, %d with a published SD\n", want_bands, with_sd);
}

/* The page scrolled towards the "Car controls" heading (8 px of it under
 * the bar when the page is long enough to put it there): a line (the separator under the pinned Trial bar, look7) lies between
 * the bar and the scrolling page, the whole width, painted darker than
 * the page, so the cut heading reads as scrolled under the bar and not
 * as covered by it (look6's tour: "Car controls" half hidden right under
 * the Trial menu, nothing between them). */
static gboolean is_heading(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && g_strcmp0(gtk_label_get_text(GTK_LABEL(w)), text) == 0;
}

static gboolean is_switcher(GtkWidget *w, gconstpointer unused)
{
  return GTK_IS_STACK_SWITCHER(w);
}

static void check_bar_line(GtkWidget *win, GtkWidget *screen)
{
  GtkWidget *heading = ui_test_find(screen, is_heading, _("Car controls"));
  GtkWidget *switcher = ui_test_find(screen, is_switcher, NULL);
  AD_CHECK(heading != NULL && switcher != NULL);
  if (!heading || !switcher)
    return;
  GtkWidget *scroll = gtk_widget_get_ancestor(heading, GTK_TYPE_SCROLLED_WINDOW);
  GtkWidget *bar = gtk_widget_get_parent(switcher);
  AD_CHECK(scroll != NULL);
  if (!scroll)
    return;
  int hy = 0, sy = 0, by = 0;
  gtk_widget_translate_coordinates(heading, scroll, 0, 0, NULL, &hy);
  GtkAdjustment *v = gtk_scrolled_window_get_vadjustment(GTK_SCROLLED_WINDOW(scroll));
  gtk_adjustment_set_value(v, gtk_adjustment_get_value(v) + hy + 8);
  ui_test_spin_for(0.3);
  gtk_widget_translate_coordinates(scroll, win, 0, 0, NULL, &sy);
  gtk_widget_translate_coordinates(bar, win, 0, gtk_widget_get_allocated_height(bar), NULL, &by);
  AD_CHECK_MSG(sy > by, "the page scrolls right under the bar (bar ends at %d, page at %d)", by,
               sy);
  GdkWindow *gw = gtk_widget_get_window(win);
  gdk_display_sync(gtk_widget_get_display(win));
  ui_test_spin_for(0.1);
  int w = gdk_window_get_width(gw);
  GdkPixbuf *pb = gdk_pixbuf_get_from_window(gw, 0, 0, w, gdk_window_get_height(gw));
  AD_CHECK(pb != NULL);
  if (!pb)
    return;
  /* A row between the bar and the page darker than the page's background
   * (sampled just under the bar) over most of the screen's width. */
  int sx = 0;
  gtk_widget_translate_coordinates(screen, win, 0, 0, &sx, NULL);
  int sw = gtk_widget_get_allocated_width(screen), stride = gdk_pixbuf_get_rowstride(pb);
  int nch = gdk_pixbuf_get_n_channels(pb), best = 0;
  const guchar *px = gdk_pixbuf_get_pixels(pb);
  for (int y = by; y < sy && y < gdk_pixbuf_get_height(pb); y++) {
    int dark = 0;
    for (int x = sx + 2; x < sx + sw - 2 && x < w; x++) {
      const guchar *p = px + y * stride + x * nch, *q = px + by * stride + x * nch;
      dark += p[0] + p[1] + p[2] + 30 < q[0] + q[1] + q[2];
    }
    best = MAX(best, dark);
  }
  g_object_unref(pb);
  AD_CHECK_MSG(best > 0.9 * (sw - 4), "no line between the bar and the page: %d of %d px", best,
               sw - 4);
  write_png(win, "results-scrolled.png");
}

/* "v unit (lo–hi)" as the window prints a peak with its band ("(lo to hi)"
 * when a limit is negative). */
static char *banded_text(double v, double lo, double hi, gboolean speed)
{
  int decimals = speed ? 2 : 1;
  g_autofree char *n = shown(v, decimals), *l = shown(lo, decimals), *h = shown(hi, decimals);
  g_autofree char *value = speed ? g_strdup_printf(_("%s m/s"), n) : g_strdup_printf(_("%s N·m"), n);
  /* a negative limit: words, not a dash ("(−4.6 to −3.5)") */
  g_autofree char *band = lo < 0 || hi < 0 ? g_strdup_printf(C_("report", "(%s to %s)"), l, h)
                                           : g_strdup_printf(C_("report", "(%s–%s)"), l, h);
  return g_strconcat(value, " ", band, NULL);
}

/* The first peak row (the shoulder flexion moment) shows the band that the
 * store holds for that peak (the max's when the peak is positive, the
 * min's otherwise; read here with the store's own reader and chosen by
 * the series' largest |value|, computed here). */
static void check_stored_peak_band(AdDb *db, gint64 trial, GtkWidget *peaks)
{
  g_autoptr(GPtrArray) list = ad_analysis_list(db, trial, NULL);
  AD_CHECK(list && list->len >= 1);
  if (!list || !list->len)
    return;
  g_autoptr(AdAnalysisRecord) r =
      ad_analysis_get(db, ((AdAnalysisRecord *)list->pdata[0])->id, NULL);
  const AdSeries *s = NULL;
  for (guint i = 0; r && i < r->series->len; i++)
    if (strcmp(((AdSeries *)r->series->pdata[i])->name, "shoulder_flexion_moment") == 0)
      s = r->series->pdata[i];
  AD_CHECK(s != NULL);
  if (!s)
    return;
  double peak = 0;
  for (gsize i = 0; i < s->n_samples; i++)
    if (isfinite(s->samples[i]) && fabs(s->samples[i]) > fabs(peak))
      peak = s->samples[i];
  const AdBand *b =
      ad_analysis_record_band(r, peak >= 0 ? "max shoulder_flexion_moment" : "min shoulder_flexion_moment");
  AD_CHECK_MSG(b != NULL && b->value == peak, "no stored band of the peak %g", peak);
  if (!b)
    return;
  g_autofree char *want = banded_text(peak, b->lo, b->hi, FALSE);
  g_autofree char *q = cell(peaks, 0, 0), *v = cell(peaks, 0, 1);
  AD_CHECK(g_strcmp0(q, C_("report", "Shoulder flexion moment")) == 0);
  AD_CHECK_MSG(g_strcmp0(v, want) == 0, "peak row '%s', want '%s'", v, want);
}

/* The peak table prints each peak's stored band (schema 11) after it, in
 * its unit and decimals: a positive peak the max's band, a negative one
 * the min's, the hand speed its own; a band whose nominal is not the
 * peak shown, or none (an old store), leaves the value alone. */
static void test_peak_band(void)
{
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  double v[N_FRAMES], w[N_FRAMES], h[N_FRAMES], e[N_FRAMES];
  for (int i = 0; i < N_FRAMES; i++) {
    double s = sin(G_PI * i / RATE / 2); /* 1 at 1 s */
    v[i] = 12.5 * s;
    w[i] = -4.0 * s;
    h[i] = 0.8 * s;
    e[i] = 3.0 * s;
  }
  ad_analysis_record_add_series(r, "shoulder_flexion_moment", "N.m", 0, RATE, v, N_FRAMES);
  ad_analysis_record_add_series(r, "elbow_flexion_moment", "N.m", 0, RATE, w, N_FRAMES);
  ad_analysis_record_add_series(r, "wrist_flexion_moment", "N.m", 0, RATE, e, N_FRAMES);
  ad_analysis_record_add_series(r, "hand_speed", "m/s", 0, RATE, h, N_FRAMES);
  ad_analysis_record_add_band(r, "max shoulder_flexion_moment", "N.m", 12.5, 11.06, 13.94);
  ad_analysis_record_add_band(r, "min shoulder_flexion_moment", "N.m", -1.0, -2.0, 0.0);
  ad_analysis_record_add_band(r, "max elbow_flexion_moment", "N.m", 0.5, 0.0, 1.0);
  ad_analysis_record_add_band(r, "min elbow_flexion_moment", "N.m", -4.0, -4.62, -3.46);
  ad_analysis_record_add_band(r, "max hand_speed", "m/s", 0.8, 0.7449, 0.8631);
  ad_analysis_record_add_band(r, "max wrist_flexion_moment", "N.m", 3.1, 2.5, 3.7);
  AdResultsTables t;
  ad_results_tables_init(&t);
  ad_results_tables_fill(&t, r, AD_SEX_FEMALE, 50);
  g_autofree char *n3 = shown(3.0, 1);
  const struct {
    const char *quantity;
    char *want;
  } rows[] = {
      {C_("report", "Shoulder flexion moment"), banded_text(12.5, 11.06, 13.94, FALSE)},
      {C_("report", "Elbow flexion moment"), banded_text(-4.0, -4.62, -3.46, FALSE)},
      {_("Hand speed"), banded_text(0.8, 0.7449, 0.8631, TRUE)},
      {C_("report", "Wrist flexion moment"), g_strdup_printf(_("%s N·m"), n3)},
  };
  GtkTreeModel *m = GTK_TREE_MODEL(t.peaks);
  for (size_t k = 0; k < G_N_ELEMENTS(rows); k++) {
    gboolean found = FALSE;
    GtkTreeIter it;
    for (gboolean ok = gtk_tree_model_get_iter_first(m, &it); ok;
         ok = gtk_tree_model_iter_next(m, &it)) {
      g_autofree char *q = NULL, *val = NULL;
      gtk_tree_model_get(m, &it, 0, &q, 1, &val, -1);
      if (g_strcmp0(q, rows[k].quantity) != 0)
        continue;
      found = TRUE;
      AD_CHECK_MSG(g_strcmp0(val, rows[k].want) == 0, "%s shown as '%s', want '%s'",
                   rows[k].quantity, val, rows[k].want);
    }
    AD_CHECK_MSG(found, "no %s row", rows[k].quantity);
    g_free(rows[k].want);
  }
  ad_results_tables_free(&t);
}

/* The CLI stores a real analysis (its subject model in the parameters):
 * the screen then shows the car controls with their demand, the % of
 * norm of the moments that have a norm, and the workspace from the
 * shoulder. */
static void test_results_from_cli(void)
{
  g_autofree char *path = g_build_filename(tmp_dir, "lab.db", NULL);
  g_autofree char *lab = g_build_filename(tmp_dir, "lab", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  if (!db)
    return;
  gint64 patient =
      ui_test_add_patient(db, "Marco Rossi", "1980-02-11", AD_SEX_MALE, 65, 1.74, NULL);
  AD_CHECK(patient > 0);
  gint64 s = add_session(db, patient, "2024-05-02");
  add_trial(db, s, AD_TRIAL_STATIC, "static");
  gint64 reach = add_trial(db, s, AD_TRIAL_DYNAMIC, "reach forward 1");
  ad_db_close(db);
  g_autofree char *dyn = g_build_filename(lab, "truth_dyn.trc", NULL);
  g_autofree char *st = g_build_filename(lab, "truth_static.trc", NULL);
  g_autofree char *csv = g_build_filename(lab, "T.csv", NULL);
  g_autofree char *tid = g_strdup_printf("%" G_GINT64_FORMAT, reach);
  char *synth[] = {(char *)cli_path, "synth", "--motion", "reach", "--noise", "0",
                   "--out", lab, NULL};
  /* with bands (8 samples: the stored peak bands, issue 16) */
  char *analyse[] = {(char *)cli_path, "--db", path, "analyse", "--markers", dyn, "--static", st,
                     "--mass", "65", "--height", "1.74", "--out", csv, "--trial", tid,
                     "--uncertainty", "8", NULL};
  if (!run_cli(synth) || !run_cli(analyse))
    return;
  db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  if (!db)
    return;
  GtkWidget *screen = ad_results_screen_new();
  /* The room beside the session sidebar on a 1366 px laptop screen. */
  GtkWidget *win = ui_test_window_with(screen, 1030, 960);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, s, &error));
  ui_test_spin_for(0.3);
  AD_CHECK(ad_results_screen_get_trial_id(AD_RESULTS_SCREEN(screen)) == reach);
  GtkWidget *ctl_tv = ui_test_find_typed(screen, GTK_TYPE_TREE_VIEW, _("Car controls"));
  AD_CHECK(ctl_tv != NULL);
  if (ctl_tv) {
    GtkTreeModel *m = gtk_tree_view_get_model(GTK_TREE_VIEW(ctl_tv));
    int rows = gtk_tree_model_iter_n_children(m, NULL);
    AD_CHECK_MSG(rows >= 3, "%d car controls", rows);
    AD_CHECK(gtk_widget_get_mapped(ctl_tv));
    check_peak_rows_fit(gtk_widget_get_parent(ctl_tv)); /* the controls' table too */
    for (int c = 1; c < (int)gtk_tree_view_get_n_columns(GTK_TREE_VIEW(ctl_tv)); c++)
      check_column_whole(GTK_TREE_VIEW(ctl_tv), c);
  }
  /* Some moments have a published norm (REFERENCE §6: wrist, forearm). */
  GtkWidget *peaks = table_named(screen, _("Peak values"));
  int with_norm = 0;
  for (int r = 0; peaks && r < 7; r++) {
    g_autofree char *pct = cell(peaks, r, 3);
    with_norm += pct && g_str_has_suffix(pct, "%");
  }
  AD_CHECK_MSG(with_norm >= 2, "%d moments with a %% of norm", with_norm);
  if (peaks)
    check_stored_peak_band(db, reach, peaks);
  if (peaks)
    check_peak_columns_fit(peaks);
  AdPlotView *mom =
      AD_PLOT_VIEW(ui_test_find_typed(screen, AD_TYPE_PLOT_VIEW, _("Net joint moments plot")));
  AD_CHECK(mom != NULL);
  if (mom && peaks)
    check_norm_bands(mom, peaks, 44); /* born 1980-02-11, session 2024-05-02 */
  AdPlotView *work =
      AD_PLOT_VIEW(ui_test_find_typed(screen, AD_TYPE_PLOT_VIEW, _("Workspace plot")));
  AD_CHECK(work != NULL);
  if (work && ctl_tv)
    check_workspace_controls(work, ctl_tv);
  check_bar_line(win, screen);
  scroll_to_bottom(screen);
  ui_test_spin_for(0.3);
  write_png(win, italian ? "results-controls-it.png" : "results-controls.png");
  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  gtk_widget_destroy(win);
  ad_db_close(db);
}

/* A negative peak in the peak table is written with a true minus, as the
 * plots' ticks and the report write it (it showed "-0.5 N·m"). */
static void test_negative_peak(void)
{
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  double v[N_FRAMES];
  for (int i = 0; i < N_FRAMES; i++)
    v[i] = -4.0 * sin(G_PI * i / RATE / 2); /* peak −4.0 N·m at 1 s */
  ad_analysis_record_add_series(r, "shoulder_flexion_moment", "N.m", 0, RATE, v, N_FRAMES);
  double wf[N_FRAMES];
  for (int i = 0; i < N_FRAMES; i++)
    wf[i] = 3.0 * sin(G_PI * i / RATE / 2); /* a wrist flexion peak: its norm has a source */
  ad_analysis_record_add_series(r, "wrist_flexion_moment", "N.m", 0, RATE, wf, N_FRAMES);
  AdResultsTables t;
  ad_results_tables_init(&t);
  ad_results_tables_fill(&t, r, AD_SEX_FEMALE, 50);
  GtkTreeModel *m = GTK_TREE_MODEL(t.peaks);
  GtkTreeIter it;
  gboolean found = FALSE;
  for (gboolean ok = gtk_tree_model_get_iter_first(m, &it); ok;
       ok = gtk_tree_model_iter_next(m, &it)) {
    g_autofree char *q = NULL, *val = NULL;
    gtk_tree_model_get(m, &it, 0, &q, 1, &val, -1);
    if (g_strcmp0(q, C_("report", "Shoulder flexion moment")) != 0)
      continue;
    found = TRUE;
    g_autofree char *n_neg = shown(-4.0, 1);
    g_autofree char *want_neg = g_strdup_printf(_("%s N·m"), n_neg);
    AD_CHECK_MSG(g_strcmp0(val, want_neg) == 0, "negative peak shown as '%s', want '%s'", val,
                 want_neg);
  }
  AD_CHECK_MSG(found, "no Shoulder flexion row");
  /* The norm's source (data/norms, English) in the window's language. */
  found = FALSE;
  for (gboolean ok = gtk_tree_model_get_iter_first(m, &it); ok;
       ok = gtk_tree_model_iter_next(m, &it)) {
    g_autofree char *q = NULL, *src = NULL;
    gtk_tree_model_get(m, &it, 0, &q, 5, &src, -1);
    if (g_strcmp0(q, C_("report", "Wrist flexion moment")) != 0)
      continue;
    found = TRUE;
    const char *want = italian ? "età del campione presa come riferimento"
                               : "age of the sample taken as the reference";
    AD_CHECK_MSG(src && strstr(src, want) && (!italian || !strstr(src, "age of the sample")),
                 "wrist flexion's norm source '%s'", src);
  }
  AD_CHECK_MSG(found, "no Wrist flexion row");
  /* The controls' margins too, and a margin that rounds to 0 has no sign
   * to lose (it showed "-47 mm"). */
  const double margins[] = {-47.2, 12.4, -0.3, 0.2}, rounded[] = {-47, 12, 0, 0};
  g_autoptr(GPtrArray) controls = g_ptr_array_new();
  AdReportControl cs[G_N_ELEMENTS(margins)];
  for (gsize k = 0; k < G_N_ELEMENTS(margins); k++) {
    cs[k] = (AdReportControl){.label = (gchar *)"Control", .in_arm_range = TRUE,
                              .margin_mm = margins[k], .limiting = -1, .ratio = NAN};
    g_ptr_array_add(controls, &cs[k]);
  }
  ad_results_tables_fill_controls(&t, controls, NULL);
  m = GTK_TREE_MODEL(t.controls);
  gsize row = 0;
  for (gboolean ok = gtk_tree_model_get_iter_first(m, &it); ok && row < G_N_ELEMENTS(margins);
       ok = gtk_tree_model_iter_next(m, &it), row++) {
    g_autofree char *margin = NULL;
    gtk_tree_model_get(m, &it, 2, &margin, -1);
    /* "+47 mm" by the catalogue's format, its sign then a true minus */
    g_autofree char *plus = g_strdup_printf(_("%+.0f mm"), fabs(rounded[row]));
    g_autofree char *want_m =
        rounded[row] < 0 ? g_strconcat("−", plus + 1, NULL) : g_strdup(plus);
    AD_CHECK_MSG(g_strcmp0(margin, want_m) == 0, "margin %.1f mm shown as '%s', want '%s'",
                 margins[row], margin, want_m);
  }
  AD_CHECK_MSG(row == G_N_ELEMENTS(margins), "%zu control rows for %zu controls", row,
               G_N_ELEMENTS(margins));
  /* The stacks with their one-line "none" page shown are as tall as that
   * line, not as the table they hold otherwise. */
  GtkStack *stacks[] = {t.exclusion_stack, t.control_stack};
  for (gsize k = 0; k < G_N_ELEMENTS(stacks); k++)
    gtk_widget_show_all(GTK_WIDGET(stacks[k]));
  ad_results_tables_fill_exclusions(&t, NULL, r);
  ad_results_tables_fill_controls(&t, NULL, "none");
  for (gsize k = 0; k < G_N_ELEMENTS(stacks); k++) {
    GtkWidget *shown = gtk_stack_get_visible_child(stacks[k]);
    int h_stack, h_line;
    gtk_widget_get_preferred_height(GTK_WIDGET(stacks[k]), NULL, &h_stack);
    gtk_widget_get_preferred_height(shown, NULL, &h_line);
    AD_CHECK_MSG(shown && GTK_IS_LABEL(shown) && h_stack <= h_line + 2,
                 "stack %zu: %d px tall, its shown line %d px", k, h_stack, h_line);
  }
  /* The excluded stretches' table is as tall as its rows (it scrolled in
   * 80 px and kept the mouse wheel from the page, 6 stretches on the demo
   * walkthrough): no vertical scrolling of its own. */
  {
    GtkWidget *tbl = gtk_stack_get_child_by_name(t.exclusion_stack, "table");
    GtkPolicyType hp, vp;
    AD_CHECK(GTK_IS_SCROLLED_WINDOW(tbl));
    if (GTK_IS_SCROLLED_WINDOW(tbl)) {
      gtk_scrolled_window_get_policy(GTK_SCROLLED_WINDOW(tbl), &hp, &vp);
      AD_CHECK_MSG(vp == GTK_POLICY_NEVER, "the excluded frames' table scrolls by itself");
    }
  }
  GtkWidget *ws[] = {t.peak_widget, t.control_widget, t.compare_widget, t.exclusion_widget};
  for (gsize k = 0; k < G_N_ELEMENTS(ws); k++) {
    g_object_ref_sink(ws[k]);
    gtk_widget_destroy(ws[k]);
    g_object_unref(ws[k]);
  }
  ad_results_tables_free(&t);
}

/* A spin button given ad_format_spin_button shows its value in the
 * language's notation ("0,50" in Italian whatever LC_NUMERIC) and reads a
 * typed value with either separator; nonsense leaves the value. */
static void test_spin_separator(void)
{
  GtkSpinButton *spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0.0, 50.0, 0.1));
  g_object_ref_sink(spin);
  gtk_spin_button_set_numeric(spin, TRUE); /* as the Preferences' .ui may have it */
  gtk_spin_button_set_digits(spin, 2);
  ad_format_spin_button(spin);
  gtk_spin_button_set_value(spin, 0.5);
  const char *want = italian ? "0,50" : "0.50";
  AD_CHECK_MSG(strcmp(gtk_entry_get_text(GTK_ENTRY(spin)), want) == 0, "shows '%s', want '%s'",
               gtk_entry_get_text(GTK_ENTRY(spin)), want);
  const char *typed[] = {"1,25", "2.75", " 3,5 "};
  const double value[] = {1.25, 2.75, 3.5};
  for (int i = 0; i < 3; i++) {
    gtk_entry_set_text(GTK_ENTRY(spin), typed[i]);
    gtk_spin_button_update(spin);
    AD_CHECK_MSG(fabs(gtk_spin_button_get_value(spin) - value[i]) < 1e-12, "'%s' read as %g",
                 typed[i], gtk_spin_button_get_value(spin));
  }
  gtk_entry_set_text(GTK_ENTRY(spin), "abc");
  gtk_spin_button_update(spin);
  AD_CHECK(fabs(gtk_spin_button_get_value(spin) - 3.5) < 1e-12);
  g_object_unref(spin);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--italian") == 0)
      italian = TRUE;
    else if (strcmp(argv[i], "--cli") == 0 && i + 1 < argc)
      cli_path = argv[++i];
  if (italian) {
    if (!ui_test_italian())
      return 77;
  }
  tmp_dir = g_dir_make_tmp("armdyn-results-XXXXXX", NULL);
  g_autofree char *data_home = g_build_filename(tmp_dir, "data", NULL);
  g_setenv("XDG_DATA_HOME", data_home, TRUE);
  ui_test_gtk_init(argv[0]);
  ad_application_load_style();
  AD_TEST_RUN(test_results);
  AD_TEST_RUN(test_negative_peak);
  AD_TEST_RUN(test_peak_band);
  AD_TEST_RUN(test_spin_separator);
  if (cli_path)
    AD_TEST_RUN(test_results_from_cli);
  ui_test_remove_tree(tmp_dir);
  g_free(tmp_dir);
  return ad_test_finish();
}
