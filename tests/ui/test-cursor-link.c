/* test-cursor-link.c — the Results screen's time cursor and the
 * digitiser's frame move together (ui/shell/ad-cursor-link.c), end to end
 * in the session page as the window builds it, under Xvfb: a store filled
 * here with two dynamic trials that have videos (written here) and a
 * stored analysis, one at 60 Hz and one at 50 Hz.
 *
 *  1. Opening a trial in the digitiser (frame 0) puts the cursor at 0 s.
 *  2. A real click in the moments plot moves the cursor; the digitiser
 *     then shows frame round(t × rate) of the time the click read; the
 *     cursor is not snapped back to the frame's time.
 *  3. The cursor set to a matrix of times (a frame, just under and over
 *     half a frame, past the end) gives round(t × rate), clamped.
 *  4. → and Shift+→ in the digitiser (the technician's keys on the window)
 *     and its setter move the cursor to frame / rate, in every plot.
 *  5. Different trials on the two screens: neither moves the other; the
 *     Results screen turning to the digitiser's trial takes its frame.
 *  6. The same at 50 Hz (trial b, analysed after the page was loaded:
 *     the Results screen reads the store again when the page does).
 * The expected frames are computed here from the rule (frame = round(t ×
 * rate), t0 = 0) and the rates written, not read from the code.
 */
#include "config.h"

#include "ad-application.h"
#include "ad-digitiser-screen.h"
#include "ad-plot-view.h"
#include "ad-results-screen.h"
#include "ad-session-page.h"
#include "ad-trial-step.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include "armdyn/media.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <math.h>

static char *tmp_dir;

/* A grey 64 × 48 clip of n frames at rate_hz (every frame differs). */
static gboolean write_clip(const char *path, double rate_hz, int n)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = rate_hz;
  o.codec = AD_VIDEO_CODEC_MPEG4;
  AdVideoWriter *w = NULL;
  AdError err;
  if (ad_video_writer_open(path, 64, 48, &o, &w, &err) != AD_OK) {
    fprintf(stderr, "%s\n", err.message);
    return FALSE;
  }
  AdImageRGB *img = ad_image_rgb_new(64, 48, 60);
  gboolean ok = TRUE;
  for (int f = 0; ok && f < n; f++) {
    img->pixels[3 * (f % (64 * 48))] = 255;
    ok = ad_video_writer_add_rgb(w, img, &err) == AD_OK;
  }
  ok = ok && ad_video_writer_close(w, &err) == AD_OK;
  if (!ok)
    fprintf(stderr, "%s: %s\n", path, err.message);
  ad_video_writer_free(w);
  ad_image_rgb_free(img);
  return ok;
}

/* The series the Results screen plots, sampled at rate_hz. */
static void add_analysis(AdDb *db, gint64 trial_id, double rate_hz, int n)
{
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  r->trial_id = trial_id;
  r->parameters = g_strdup("--test\n");
  r->engine_version = g_strdup("test");
  double *v = g_new(double, n);
  static const char *const moments[7] = {
      "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
      "elbow_flexion_moment",    "elbow_pronation_moment",    "wrist_flexion_moment",
      "wrist_radial_dev_moment"};
  for (int j = 0; j < 7; j++) {
    for (int i = 0; i < n; i++)
      v[i] = (5.0 - j) * sin(G_PI * i / rate_hz / 2);
    ad_analysis_record_add_series(r, moments[j], "N.m", 0, rate_hz, v, (gsize)n);
  }
  for (int i = 0; i < n; i++)
    v[i] = 0.8 * sin(G_PI * i / (n - 1.0));
  ad_analysis_record_add_series(r, "hand_speed", "m/s", 0, rate_hz, v, (gsize)n);
  const char *axes[3] = {"hand_x", "hand_y", "hand_z"};
  for (int k = 0; k < 3; k++) {
    for (int i = 0; i < n; i++)
      v[i] = 0.1 * (k + 1) * sin(G_PI * i / (n - 1.0) + k);
    ad_analysis_record_add_series(r, axes[k], "m", 0, rate_hz, v, (gsize)n);
  }
  g_free(v);
  g_autoptr(GError) error = NULL;
  AD_CHECK_MSG(ad_analysis_add(db, r, &error) > 0, "%s", error ? error->message : "");
}

static gint64 add_trial(AdDb *db, gint64 session, const gint64 cam[2], AdTrialKind kind,
                        const char *label, double rate_hz, int n)
{
  g_autoptr(AdTrial) t = ad_trial_new();
  t->session_id = session;
  t->kind = kind;
  t->label = g_strdup(label);
  t->frame_rate_hz = rate_hz;
  t->frame_count = n;
  for (int c = 0; c < 2; c++) {
    g_autofree char *name = g_strdup_printf("%s-cam%d.avi", label, c + 1);
    g_autofree char *path = g_build_filename(tmp_dir, name, NULL);
    AD_CHECK(write_clip(path, rate_hz, n));
    ad_trial_add_video(t, cam[c], path, NULL, 0);
  }
  g_autoptr(GError) error = NULL;
  gint64 id = ad_trial_add(db, t, &error);
  AD_CHECK_MSG(id > 0, "%s", error ? error->message : "");
  return id;
}

typedef struct {
  GtkWidget *win;
  AdSessionPage *page;
  AdResultsScreen *results;
  AdDigitiserScreen *dig;
  GtkWidget *trial_step;
  AdPlotView *moments;
} Ui;

static void show_results(Ui *u)
{
  ad_session_page_show_step(u->page, AD_STEP_ANALYSIS);
  ui_test_spin_for(0.3);
}

static void show_digitiser(Ui *u)
{
  ad_session_page_show_step(u->page, AD_STEP_DYNAMIC_TRIALS);
  gtk_stack_set_visible_child(GTK_STACK(u->trial_step), GTK_WIDGET(u->dig));
  ui_test_spin_for(0.3);
}

/* Cursor times against the frames the rule gives, at `rate`. */
static void check_times(Ui *u, double rate, int n_frames)
{
  const double frac[] = {0.0, 0.49, 0.51};
  for (int f0 = 3; f0 < n_frames; f0 += n_frames / 3)
    for (size_t k = 0; k < G_N_ELEMENTS(frac); k++) {
      double t = (f0 + frac[k]) / rate;
      g_object_set(u->results, "cursor-time", t, NULL);
      int want = f0 + (frac[k] > 0.5 ? 1 : 0);
      int got = ad_digitiser_screen_get_frame(u->dig);
      AD_CHECK_MSG(got == want, "%.0f Hz: cursor %.5f s → frame %d, want %d", rate, t, got, want);
      AD_CHECK_MSG(ad_results_screen_get_cursor_time(u->results) == t,
                   "the cursor stays at %.5f s (is %.5f)", t,
                   ad_results_screen_get_cursor_time(u->results));
    }
  /* Past the end: the last frame. */
  ad_results_screen_set_cursor_time(u->results, (n_frames + 20) / rate);
  AD_CHECK_MSG(ad_digitiser_screen_get_frame(u->dig) == n_frames - 1, "past the end: frame %d",
               ad_digitiser_screen_get_frame(u->dig));
}

static void check_frame_to_cursor(Ui *u, double rate, int frame)
{
  double t = ad_results_screen_get_cursor_time(u->results);
  AD_CHECK_MSG(fabs(t - frame / rate) < 1e-12, "%.0f Hz: frame %d → cursor %.6f s, want %.6f",
               rate, frame, t, frame / rate);
  AD_CHECK_MSG(fabs(ad_plot_view_get_cursor_time(u->moments) - frame / rate) < 1e-12,
               "the moments plot's cursor follows (%.6f s)",
               ad_plot_view_get_cursor_time(u->moments));
}

static void test_cursor_link(void)
{
  g_autofree char *path = g_build_filename(tmp_dir, "link.db", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  if (!db)
    return;
  gint64 patient =
      ui_test_add_patient(db, "Lina Bruni", "1975-06-01", AD_SEX_FEMALE, 60, 1.65, NULL);
  AD_CHECK(patient > 0);
  gint64 session = ui_test_add_session(db, patient, "2026-01-15", &error);
  AD_CHECK(session > 0);
  gint64 cam[2];
  for (int c = 0; c < 2; c++) {
    g_autoptr(AdCamera) k = ad_camera_new();
    k->session_id = session;
    k->camera_index = c;
    k->width_px = 64;
    k->height_px = 48;
    cam[c] = ad_camera_add(db, k, &error);
    AD_CHECK_MSG(cam[c] > 0, "%s", error ? error->message : "");
  }
  const int n60 = 121, n50 = 101;
  add_trial(db, session, cam, AD_TRIAL_STATIC, "static", 60, 10);
  gint64 a = add_trial(db, session, cam, AD_TRIAL_DYNAMIC, "reach 1", 60, n60);
  gint64 b = add_trial(db, session, cam, AD_TRIAL_DYNAMIC, "reach 2", 50, n50);
  add_analysis(db, a, 60, n60);

  Ui u = {0};
  u.win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(u.win), 1400, 900);
  u.page = AD_SESSION_PAGE(ad_session_page_new());
  gtk_container_add(GTK_CONTAINER(u.win), GTK_WIDGET(u.page));
  gtk_widget_show_all(u.win);
  AD_CHECK_MSG(ad_session_page_load(u.page, db, session, &error), "%s",
               error ? error->message : "");
  u.results = AD_RESULTS_SCREEN(ad_session_page_get_step_widget(u.page, AD_STEP_ANALYSIS));
  u.trial_step = ad_session_page_get_step_widget(u.page, AD_STEP_DYNAMIC_TRIALS);
  u.dig = AD_DIGITISER_SCREEN(ad_trial_step_get_digitiser(AD_TRIAL_STEP(u.trial_step)));
  u.moments = AD_PLOT_VIEW(ui_test_find_typed(GTK_WIDGET(u.results), AD_TYPE_PLOT_VIEW,
                                      "Net joint moments plot"));
  AD_CHECK(u.moments != NULL);
  if (!u.moments)
    goto out;
  AD_CHECK(ad_results_screen_show_trial(u.results, a));
  /* Trial b analysed after the page was loaded (the window's Analyse, or
   * the CLI): once the page reads the store again, the Results screen
   * has it, and stays on the trial it showed. */
  AD_CHECK(!ad_results_screen_show_trial(u.results, b));
  add_analysis(db, b, 50, n50);
  AD_CHECK_MSG(ad_session_page_refresh_states(u.page, &error), "%s", error ? error->message : "");
  AD_CHECK(ad_results_screen_get_trial_id(u.results) == a);
  AD_CHECK(ad_results_screen_show_trial(u.results, b) && ad_results_screen_show_trial(u.results, a));
  ad_results_screen_set_cursor_time(u.results, 1.0);

  /* 1. Opening trial a in the digitiser: frame 0, the cursor at 0 s. */
  show_digitiser(&u);
  AD_CHECK_MSG(ad_digitiser_screen_open_trial(u.dig, a, &error), "%s",
               error ? error->message : "");
  AD_CHECK(ad_digitiser_screen_get_trial_id(u.dig) == a);
  AD_CHECK(ad_digitiser_screen_get_frame(u.dig) == 0);
  check_frame_to_cursor(&u, 60, 0);

  /* 2. A click in the moments plot. */
  show_results(&u);
  const AdPlotLayout *l = ad_plot_view_get_layout(u.moments);
  AD_CHECK(l->area_w > 100);
  double x = ad_plot_layout_x_of(l, 1.234);
  ui_test_click(GTK_WIDGET(u.moments), x, l->area_y + l->area_h / 2);
  double t_click = ad_plot_layout_time_at(l, x);
  double t = ad_results_screen_get_cursor_time(u.results);
  AD_CHECK_MSG(fabs(t - t_click) < 1e-12 && fabs(t - 1.234) < 0.02,
               "click at 1.234 s: cursor %.5f s (the plot read %.5f s)", t, t_click);
  AD_CHECK_MSG(ad_digitiser_screen_get_frame(u.dig) == (int)lround(t_click * 60),
               "click at %.5f s → frame %d, want %ld", t_click, ad_digitiser_screen_get_frame(u.dig),
               lround(t_click * 60));

  /* 3. A matrix of cursor times. */
  check_times(&u, 60, n60);

  /* 4. The digitiser's keys and setter move the cursor. */
  show_digitiser(&u);
  ad_digitiser_screen_set_frame(u.dig, 40);
  check_frame_to_cursor(&u, 60, 40);
  ui_test_press_key(u.win, GDK_KEY_Right, 0);
  AD_CHECK_MSG(ad_digitiser_screen_get_frame(u.dig) == 41, "→: frame %d",
               ad_digitiser_screen_get_frame(u.dig));
  check_frame_to_cursor(&u, 60, 41);
  ui_test_press_key(u.win, GDK_KEY_Right, GDK_SHIFT_MASK);
  AD_CHECK_MSG(ad_digitiser_screen_get_frame(u.dig) == 51, "Shift+→: frame %d",
               ad_digitiser_screen_get_frame(u.dig));
  check_frame_to_cursor(&u, 60, 51);

  /* 5. Different trials: no effect either way. */
  AD_CHECK(ad_results_screen_show_trial(u.results, b));
  ad_results_screen_set_cursor_time(u.results, 1.0);
  AD_CHECK_MSG(ad_digitiser_screen_get_frame(u.dig) == 51, "other trial: frame moved to %d",
               ad_digitiser_screen_get_frame(u.dig));
  ad_digitiser_screen_set_frame(u.dig, 70);
  AD_CHECK_MSG(ad_results_screen_get_cursor_time(u.results) == 1.0,
               "other trial: cursor moved to %.5f", ad_results_screen_get_cursor_time(u.results));
  /* …and back on the digitiser's trial the cursor takes its frame. */
  AD_CHECK(ad_results_screen_show_trial(u.results, a));
  check_frame_to_cursor(&u, 60, 70);

  /* 6. Trial b at 50 Hz on both. */
  AD_CHECK(ad_results_screen_show_trial(u.results, b));
  AD_CHECK_MSG(ad_digitiser_screen_open_trial(u.dig, b, &error), "%s",
               error ? error->message : "");
  check_frame_to_cursor(&u, 50, 0);
  check_times(&u, 50, n50);
  ad_digitiser_screen_set_frame(u.dig, 75);
  check_frame_to_cursor(&u, 50, 75);

out:
  ad_session_page_unload(u.page);
  gtk_widget_destroy(u.win);
  ad_db_close(db);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  tmp_dir = g_dir_make_tmp("armdyn-cursor-link-XXXXXX", NULL);
  g_autofree char *data_home = g_build_filename(tmp_dir, "data", NULL);
  g_setenv("XDG_DATA_HOME", data_home, TRUE);
  gtk_test_init(&argc, &argv, NULL);
  ad_application_load_style();
  AD_TEST_RUN(test_cursor_link);
  ui_test_remove_tree(tmp_dir);
  g_free(tmp_dir);
  return ad_test_finish();
}
