/* test-calibration-reopen.c — a skipped calibration point (hidden on that
 * camera: excluded without a click, the S key) is remembered when the
 * session is opened again (schema 10), under Xvfb on the real Calibration
 * screen with a store:
 *  - calibrated: camera 1 clicks the 1 m cube's points but skips two, camera
 *    2 clicks them all (the cube projected by two pinhole cameras worked out
 *    here); the screen solves and saves; loaded again, camera 1's card has
 *    the two points excluded and unclicked and says "24 of 24 points" (the
 *    old code offered them again: "24 of 26 points"), camera 2 "26 of 26";
 *  - a draft (too few points to calibrate): 3 clicks and one skip, loaded
 *    again, keep the skip ("3 of 25 points");
 *  - a recording of 5 frames, the cube on frame 3 of each: the frame chosen
 *    is kept before any click (the store's draft says 3; it said 0), and
 *    opening the calibrated session again writes nothing (it saved each
 *    camera's calibration again, once with camera 2's frame 0: look18).
 * The edits go through the cards' "changed" signal, as a click does, so
 * the screen's own saving (calibration or draft) is what is tested. */
#include "config.h"

#include "ad-calibration-card.h"
#include "ad-calibration-screen-private.h"
#include "ad-step-screen.h"
#include "ad_test.h"
#include "armdyn-db.h"
#include "armdyn/points_io.h"
#include "ui-test-util.h"

#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <locale.h>
#include <math.h>
#include <string.h>

static gboolean is_progress(GtkWidget *w, gconstpointer unused)
{
  return GTK_IS_LABEL(w) && g_str_has_suffix(gtk_label_get_text(GTK_LABEL(w)), " points");
}

static const char *progress(GtkWidget *card)
{
  GtkWidget *l = ui_test_find(card, is_progress, NULL);
  return l ? gtk_label_get_text(GTK_LABEL(l)) : "";
}

/* The cube's points seen by camera c: a pinhole 4 m away along z (c = 0)
 * or x (c = 1), f = 400 px, centre (320, 240). */
static void project(const AdPointTable *cube, int c, double *uv)
{
  for (size_t i = 0; i < cube->n; i++) {
    const double *p = cube->xyz + 3 * i;
    double depth = c == 0 ? 4.0 - p[2] : 4.0 - p[0], a = c == 0 ? p[0] : p[2];
    uv[2 * i] = 320.0 + 400.0 * (a - 0.5) / depth;
    uv[2 * i + 1] = 240.0 + 400.0 * (p[1] - 0.5) / depth;
  }
}

static void reload(GtkWidget *screen, AdDb *db, gint64 session)
{
  g_autoptr(GError) error = NULL;
  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  AD_CHECK_MSG(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error), "%s",
               error ? error->message : "");
  ui_test_spin_for(0.2);
}

static double grey_clip(int frame, int i, int j, gpointer data)
{
  return 40.0 + 10.0 * frame;
}

static gboolean is_cube_scale(GtkWidget *w, gconstpointer unused)
{
  return GTK_IS_SCALE(w) && gtk_widget_get_mapped(w);
}

static gboolean frames_known(gpointer card)
{
  GtkWidget *scale = ui_test_find(card, is_cube_scale, NULL);
  return scale && gtk_adjustment_get_upper(gtk_range_get_adjustment(GTK_RANGE(scale))) >= 4;
}

typedef struct {
  GtkWidget *card;
  int frame;
} FrameWait;

static gboolean frame_is(gpointer p)
{
  const FrameWait *w = p;
  return frames_known(w->card) &&
         ad_calibration_card_get_frame(AD_CALIBRATION_CARD(w->card)) == w->frame;
}

/* The latest calibration's id of each camera of the session (0: none). */
static void latest_ids(AdDb *db, gint64 session, gint64 ids[2])
{
  ids[0] = ids[1] = 0;
  g_autoptr(GPtrArray) cams = ad_camera_list(db, session, NULL);
  for (guint k = 0; cams && k < cams->len && k < 2; k++) {
    const AdCamera *cam = cams->pdata[k];
    g_autoptr(AdCalibration) cal = ad_calibration_latest(db, cam->id, NULL);
    ids[cam->camera_index & 1] = cal ? cal->id : 0;
  }
}

/* 3. One recording of 5 frames per camera, the cube chosen on frame 3. */
static void test_recording(GtkWidget *screen, GtkWidget *card[2], AdDb *db, gint64 s3,
                           const AdPointTable *cube, const char *tmp)
{
  reload(screen, db, s3);
  size_t n = cube->n;
  double *uv = g_new(double, 2 * n);
  gboolean *ex = g_new0(gboolean, n);
  for (int c = 0; c < 2; c++) {
    g_autofree char *name = g_strdup_printf("recording-%d.avi", c + 1);
    g_autofree char *clip = g_build_filename(tmp, name, NULL);
    AD_CHECK(ui_test_write_video(clip, 64, 48, 5, grey_clip, NULL));
    AD_CHECK(ad_calibration_card_choose_video(AD_CALIBRATION_CARD(card[c]), clip));
    ui_test_spin_until(frames_known, card[c], 10.0);
    AD_CHECK_MSG(frames_known(card[c]), "camera %d: the recording's 5 frames not shown", c + 1);
    GtkWidget *scale = ui_test_find(card[c], is_cube_scale, NULL);
    if (scale)
      gtk_range_set_value(GTK_RANGE(scale), 3); /* as the slider is dragged */
    ui_test_spin_for(0.2);
    g_autoptr(AdCalibrationDraft) d = ad_calibration_draft_get(db, s3, c, NULL);
    AD_CHECK_MSG(d && d->image_frame == 3, "camera %d: cube frame 3 chosen, the store's draft "
                 "says %d", c + 1, d ? d->image_frame : -1);
  }
  /* Clicks (this test's cube seen by its two pinholes, as above): calibrated. */
  for (int c = 1; c >= 0; c--) {
    project(cube, c, uv);
    ad_calibration_card_set_clicks(AD_CALIBRATION_CARD(card[c]), uv, ex);
    g_signal_emit_by_name(card[c], "changed");
  }
  ui_test_spin_for(0.2);
  gint64 before[2], after[2];
  latest_ids(db, s3, before);
  AD_CHECK_MSG(before[0] > 0 && before[1] > 0, "the recording's session not calibrated");
  /* opened again in a new screen, as in a new window: the videos opened anew */
  GtkWidget *again = ad_calibration_screen_new();
  GtkWidget *win = ui_test_window_with(again, 1400, 960);
  g_autoptr(GError) error = NULL;
  AD_CHECK_MSG(ad_step_screen_load(AD_STEP_SCREEN(again), db, s3, &error), "%s",
               error ? error->message : "");
  /* still opening: a save now (the other card changed) must store frame 3 */
  for (int c = 0; c < 2; c++) {
    int f = ad_calibration_card_get_frame(
        AD_CALIBRATION_CARD(ad_calibration_screen_get_card(AD_CALIBRATION_SCREEN(again), c)));
    AD_CHECK_MSG(f == 3, "camera %d, its video still opening, gives frame %d, not 3", c + 1, f);
  }
  for (int c = 0; c < 2; c++) {
    FrameWait fw = {ad_calibration_screen_get_card(AD_CALIBRATION_SCREEN(again), c), 3};
    ui_test_spin_until(frame_is, &fw, 10.0);
    AD_CHECK_MSG(frame_is(&fw), "camera %d reopened on frame %d, not 3", c + 1,
                 ad_calibration_card_get_frame(AD_CALIBRATION_CARD(fw.card)));
  }
  ui_test_spin_for(0.3);
  latest_ids(db, s3, after);
  ad_step_screen_unload(AD_STEP_SCREEN(again));
  gtk_widget_destroy(win);
  for (int c = 0; c < 2; c++)
    AD_CHECK_MSG(after[c] == before[c], "camera %d: opening the session saved calibration %"
                 G_GINT64_FORMAT " over %" G_GINT64_FORMAT, c + 1, after[c], before[c]);
  g_autoptr(GPtrArray) cams = ad_camera_list(db, s3, NULL);
  for (guint k = 0; cams && k < cams->len; k++) {
    const AdCamera *cam = cams->pdata[k];
    g_autoptr(AdCalibration) cal = ad_calibration_latest(db, cam->id, NULL);
    AD_CHECK_MSG(cal && cal->image_frame == 3, "camera %d's calibration stored on frame %d",
                 cam->camera_index + 1, cal ? cal->image_frame : -1);
  }
  g_free(uv);
  g_free(ex);
}

static void test_reopen(const AdPointTable *cube, const char *tmp)
{
  g_autofree char *path = g_build_filename(tmp, "c.db", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 patient = ui_test_add_patient(db, "Cube Skip", "1970-01-01", AD_SEX_MALE, 70, 1.75, NULL);
  gint64 s1 = ui_test_add_session(db, patient, "2026-12-16", NULL);
  gint64 s2 = ui_test_add_session(db, patient, "2026-12-17", NULL);
  gint64 s3 = ui_test_add_session(db, patient, "2026-12-18", NULL);
  GtkWidget *screen = ad_calibration_screen_new();
  GtkWidget *win = ui_test_window_with(screen, 1400, 960);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, s1, &error));
  ui_test_spin_for(0.2);
  AdCalibrationScreen *cs = AD_CALIBRATION_SCREEN(screen);
  GtkWidget *card[2] = {ad_calibration_screen_get_card(cs, 0),
                        ad_calibration_screen_get_card(cs, 1)};
  size_t n = cube->n;
  double *uv = g_new(double, 2 * n);
  gboolean *ex = g_new0(gboolean, n);
  const int skip[2] = {3, 7};
  /* 1. Calibrated: camera 2 first, then camera 1 with its skips (the
   *    change that solves and saves). */
  project(cube, 1, uv);
  ad_calibration_card_set_clicks(AD_CALIBRATION_CARD(card[1]), uv, ex);
  g_signal_emit_by_name(card[1], "changed");
  project(cube, 0, uv);
  for (int k = 0; k < 2; k++) {
    uv[2 * skip[k]] = uv[2 * skip[k] + 1] = NAN;
    ex[skip[k]] = TRUE;
  }
  ad_calibration_card_set_clicks(AD_CALIBRATION_CARD(card[0]), uv, ex);
  g_signal_emit_by_name(card[0], "changed");
  ui_test_spin_for(0.2);
  g_autoptr(GPtrArray) cams = ad_camera_list(db, s1, NULL);
  AD_CHECK_MSG(cams && cams->len == 2, "the screen did not save a calibration of 2 cameras");
  reload(screen, db, s1);
  const gboolean *e0 = ad_calibration_card_get_excluded(AD_CALIBRATION_CARD(card[0]));
  const double *q0 = ad_calibration_card_get_clicks(AD_CALIBRATION_CARD(card[0]));
  for (int k = 0; k < 2; k++)
    AD_CHECK_MSG(e0[skip[k]] && isnan(q0[2 * skip[k]]),
                 "reopened: point %s of camera 1 is not shown skipped", cube->ids[skip[k]]);
  g_autofree char *want0 = g_strdup_printf(_("%zu of %zu points"), n - 2, n - 2);
  g_autofree char *want1 = g_strdup_printf(_("%zu of %zu points"), n, n);
  AD_CHECK_MSG(strcmp(progress(card[0]), want0) == 0, "camera 1 reopened: '%s', want '%s'",
               progress(card[0]), want0);
  AD_CHECK_MSG(strcmp(progress(card[1]), want1) == 0, "camera 2 reopened: '%s', want '%s'",
               progress(card[1]), want1);
  printf("calibrated, reopened: camera 1 '%s', camera 2 '%s'\n", progress(card[0]),
         progress(card[1]));
  /* 2. A draft: 3 clicks and a skip on camera 1 of the second session. */
  reload(screen, db, s2);
  for (size_t i = 0; i < 2 * n; i++)
    uv[i] = NAN;
  memset(ex, 0, n * sizeof *ex);
  double full[2 * 64];
  project(cube, 0, full);
  for (int i = 0; i < 3; i++) {
    uv[2 * i] = full[2 * i];
    uv[2 * i + 1] = full[2 * i + 1];
  }
  ex[3] = TRUE;
  ad_calibration_card_set_clicks(AD_CALIBRATION_CARD(card[0]), uv, ex);
  g_signal_emit_by_name(card[0], "changed");
  ui_test_spin_for(0.2);
  reload(screen, db, s2);
  e0 = ad_calibration_card_get_excluded(AD_CALIBRATION_CARD(card[0]));
  AD_CHECK_MSG(e0[3], "reopened draft: point %s is not shown skipped", cube->ids[3]);
  g_autofree char *want2 = g_strdup_printf(_("%zu of %zu points"), (size_t)3, n - 1);
  AD_CHECK_MSG(strcmp(progress(card[0]), want2) == 0, "draft reopened: '%s', want '%s'",
               progress(card[0]), want2);
  g_free(uv);
  g_free(ex);
  test_recording(screen, card, db, s3, cube, tmp);
  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  gtk_widget_destroy(win);
  ad_db_close(db);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  setlocale(LC_ALL, "");
  gtk_test_init(&argc, &argv, NULL);
  AdPointTable *cube = NULL;
  AdError err;
  if (ad_cube_read(SOURCE_DATADIR "/cubes/cube-1m.csv", &cube, &err) != AD_OK) {
    printf("SKIP: %s\n", err.message);
    return 77;
  }
  AD_CHECK(cube->n >= 8 && cube->n <= 64);
  g_autofree char *tmp = g_dir_make_tmp("armdyn-calreopen-XXXXXX", NULL);
  test_reopen(cube, tmp);
  ui_test_remove_tree(tmp);
  ad_point_table_free(cube);
  return ad_test_finish();
}
