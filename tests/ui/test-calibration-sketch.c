/* test-calibration-sketch.c — each calibration card's cube sketch shows the
 * cube as its own camera sees it (look11: one drawing for both cameras, and
 * camera 2 films the cube from another side, so a technician clicking
 * camera 2's picture "in the order the sketch shows" went wrong).
 *
 * The truth is the virtual lab's cameras (vlab_cameras.h), projected
 * here: for every pair of control points farther apart in the camera's
 * picture than a tenth of the cube's extent, left/right and up/down in the
 * sketch must be as in the picture. Three views:
 *  - before calibration, each card its camera placed as in the demo (the
 *    virtual lab's cameras: camera 1 front-right, camera 2 behind and to
 *    the right), and the caption says so;
 *  - a calibrated camera elsewhere (on the patient's left, higher up): its
 *    DLT solved from the lab's projections of the cube, given to the card,
 *    and the caption says the view is the camera's own;
 *  - through the Calibration screen: a session whose two cameras' clicks
 *    (a draft) are the lab's projections of cameras standing on the
 *    patient's left, where no camera usually stands: once the screen has
 *    solved them, each card draws its camera's view.
 * In each view every id is drawn, inside the sketch, within 65 px of its
 * point, over no other id and no other point's symbol (boxes from the
 * sketch, symbols where it draws the points).
 */
#include "config.h"

#include "ad-calibration-card.h"
#include "ad-calibration-screen.h"
#include "ad-step-screen.h"
#include "ad-cube-sketch.h"
#include "ad_test.h"
#include "ui-test-util.h"

#include "armdyn/dlt.h"
#include "armdyn/vlab_cameras.h"

#include <gtk/gtk.h>
#include <math.h>
#include <string.h>

#define N AD_VLAB_CUBE_POINTS

/* The sketch's caption (its tooltip too) says `text`. */
static gboolean caption_says(GtkWidget *card, const char *text)
{
  GtkWidget *sk = ui_test_find_typed(card, AD_TYPE_CUBE_SKETCH, NULL);
  g_autofree char *tip = sk ? gtk_widget_get_tooltip_text(sk) : NULL;
  return tip && strstr(tip, text) != NULL;
}

/* Pairs whose order in the sketch differs from the picture's. */
static int misordered(const char *what, GtkWidget *card, const AdVlabCamera *cam,
                      const AdVec3 *X)
{
  AdCubeSketch *sk = AD_CUBE_SKETCH(ui_test_find_typed(card, AD_TYPE_CUBE_SKETCH, NULL));
  double uv[2 * N], xy[2 * N], lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int i = 0; i < N; i++) {
    AD_CHECK(ad_vlab_project(cam, X[i], &uv[2 * i], &uv[2 * i + 1]) == 0);
    AD_CHECK_MSG(sk && ad_cube_sketch_get_point(sk, (gsize)i, &xy[2 * i], &xy[2 * i + 1]),
                 "%s: point %d not drawn", what, i + 1);
    for (int k = 0; k < 2; k++) {
      lo[k] = fmin(lo[k], uv[2 * i + k]);
      hi[k] = fmax(hi[k], uv[2 * i + k]);
    }
  }
  int bad = 0, pairs = 0;
  for (int i = 0; i < N; i++)
    for (int j = i + 1; j < N; j++)
      for (int k = 0; k < 2; k++) {
        double d = uv[2 * i + k] - uv[2 * j + k];
        if (fabs(d) < 0.1 * (hi[k] - lo[k]))
          continue;
        pairs++;
        bad += (d > 0) != (xy[2 * i + k] - xy[2 * j + k] > 0);
      }
  printf("%s: %d of %d ordered pairs as in the picture\n", what, pairs - bad, pairs);
  return bad;
}

static gboolean boxes_meet(const double a[4], const double b[4])
{
  return MIN(a[2], b[2]) > MAX(a[0], b[0]) && MIN(a[3], b[3]) > MAX(a[1], b[1]);
}

/* Ids drawn over one another or over another point's symbol, or not
 * drawn at all, in the card's sketch (the top row's ids crowded where the
 * camera sees the top face almost edge-on). */
static int crowded(const char *what, GtkWidget *card)
{
  AdCubeSketch *sk = AD_CUBE_SKETCH(ui_test_find_typed(card, AD_TYPE_CUBE_SKETCH, NULL));
  double box[N][4], xy[2 * N];
  int bad = 0, shown = 0;
  double far_most = 0;
  gboolean has[N];
  for (int i = 0; i < N; i++) {
    has[i] = sk && ad_cube_sketch_get_label_box(sk, (gsize)i, box[i]);
    shown += has[i];
    if (!sk || !ad_cube_sketch_get_point(sk, (gsize)i, &xy[2 * i], &xy[2 * i + 1]))
      return N;
  }
  double w = gtk_widget_get_allocated_width(GTK_WIDGET(sk));
  double h = gtk_widget_get_allocated_height(GTK_WIDGET(sk));
  for (int i = 0; i < N; i++) {
    if (!has[i])
      continue;
    bad += box[i][0] < 0 || box[i][1] < 0 || box[i][2] > w || box[i][3] > h;
    /* near its point: within 65 px (the furthest place tried, 13 symbol
     * radii out along a diagonal, is 64.3 px off) */
    double far = hypot(CLAMP(xy[2 * i], box[i][0], box[i][2]) - xy[2 * i],
                       CLAMP(xy[2 * i + 1], box[i][1], box[i][3]) - xy[2 * i + 1]);
    far_most = fmax(far_most, far);
    if (far > 65.0) {
      printf("  %s: id %d %.0f px from its point\n", what, i + 1, far);
      bad++;
    }
    for (int j = 0; j < N; j++) {
      /* another point's symbol (3.5 px), or another id's box */
      double sym[4] = {xy[2 * j] - 3.5, xy[2 * j + 1] - 3.5, xy[2 * j] + 3.5,
                       xy[2 * j + 1] + 3.5};
      if (j != i && boxes_meet(box[i], sym)) {
        printf("  %s: id %d over point %d\n", what, i + 1, j + 1);
        bad++;
      }
      if (j > i && has[j] && boxes_meet(box[i], box[j])) {
        printf("  %s: ids %d and %d meet\n", what, i + 1, j + 1);
        bad++;
      }
    }
  }
  printf("%s: %d of %d ids drawn, %d faults, the furthest %.0f px from its point\n", what, shown,
         N, bad, far_most);
  return bad + (N - shown);
}

/* A card's sketch drawn as `cam` sees the cube, with `caption` under it
 * and every id placed apart. */
static void check_view(const char *what, GtkWidget *card, const AdVlabCamera *cam,
                       const AdVec3 *X, const char *caption)
{
  int bad = misordered(what, card, cam, X);
  AD_CHECK_MSG(bad == 0, "%s: %d pairs of points the other way round", what, bad);
  AD_CHECK_MSG(caption_says(card, caption), "%s: no caption '%s'", what, caption);
  bad = crowded(what, card);
  AD_CHECK_MSG(bad == 0, "%s: %d ids over another or missing", what, bad);
}

/* Camera c on the patient's left (the default cameras mirrored, higher). */
static void left_camera(AdVlabCamera *cam, int c)
{
  double az = (c == 0 ? 30.0 : 120.0) * G_PI / 180.0;
  AD_CHECK(ad_vlab_camera_look_at(cam, 640, 480, 800.0, 796.0,
                                  ad_v3(0.5 + 4.0 * cos(az), 0.5 + 4.0 * sin(az), 1.6),
                                  ad_v3(0.5, 0.5, 0.5), ad_v3(0, 0, 1)) == AD_OK);
}

static void test_screen(const AdVec3 *X)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-sketch-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(tmp, "s.db", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 patient = ui_test_add_patient(db, "Sketch Test", "1970-01-01", AD_SEX_MALE, 70, 1.75,
                                       NULL);
  gint64 session = ui_test_add_session(db, patient, "2026-12-01", NULL);
  AdVlabCamera cam[2];
  for (int c = 0; c < 2; c++) {
    left_camera(&cam[c], c);
    double uv[2 * N];
    AD_CHECK(ad_vlab_observe(&cam[c], X, N, 0.0, NULL, uv) == N);
    AD_CHECK_MSG(ad_calibration_draft_save(db, session, c, NULL, -1, N, uv, NULL, &error),
                 "draft: %s", error ? error->message : "");
  }
  GtkWidget *screen = ad_calibration_screen_new();
  GtkWidget *win = ui_test_window_with(screen, 1100, 860);
  AD_CHECK_MSG(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error), "load: %s",
               error ? error->message : "");
  ui_test_spin_for(0.3);
  for (int c = 0; c < 2; c++) {
    GtkWidget *card = ad_calibration_screen_get_card(AD_CALIBRATION_SCREEN(screen), c);
    g_autofree char *what = g_strdup_printf("screen, camera %d on the left", c + 1);
    int bad = misordered(what, card, &cam[c], X);
    AD_CHECK_MSG(bad == 0, "%s: %d pairs of points the other way round", what, bad);
    g_autofree char *own = g_strdup_printf("As camera %d sees it", c + 1);
    AD_CHECK_MSG(caption_says(card, own), "%s: no caption '%s'", what, own);
    bad = crowded(what, card);
    AD_CHECK_MSG(bad == 0, "%s: %d ids over another or missing", what, bad);
  }
  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  gtk_widget_destroy(win);
  ad_db_close(db);
  ui_test_remove_tree(tmp);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  ui_test_gtk_init(argv[0]);
  (void)argc;
  AdVec3 X[N];
  int ids[N];
  ad_vlab_cube_points(X, ids, 1.0);
  char *id_text[N];
  double xyz[3 * N];
  for (int i = 0; i < N; i++) {
    id_text[i] = g_strdup_printf("%d", ids[i]);
    xyz[3 * i] = X[i].x;
    xyz[3 * i + 1] = X[i].y;
    xyz[3 * i + 2] = X[i].z;
  }
  for (int c = 0; c < 2; c++) {
    GtkWidget *card = ad_calibration_card_new(c);
    GtkWidget *win = ui_test_window_with(card, 640, 760);
    ad_calibration_card_set_cube(AD_CALIBRATION_CARD(card), N, (const char *const *)id_text, xyz);
    ui_test_spin_for(0.2);
    AdVlabCamera cam;
    ad_vlab_camera_default(&cam, c, AD_VLAB_VGA, 0);
    g_autofree char *what = g_strdup_printf("camera %d, before calibration", c + 1);
    g_autofree char *usual = g_strdup_printf("Camera %d placed as in the demo", c + 1);
    check_view(what, card, &cam, X, usual);

    /* Calibrated where the lab puts no camera: its DLT from the lab's
     * projections of the cube (exact, no noise). */
    AdVlabCamera other;
    AD_CHECK(ad_vlab_camera_look_at(&other, 640, 480, 700.0, 700.0,
                                    ad_v3(0.5 + 1.5 * c, 4.0, 2.6), ad_v3(0.5, 0.5, 0.5),
                                    ad_v3(0, 0, 1)) == AD_OK);
    double uv[2 * N];
    AD_CHECK(ad_vlab_observe(&other, X, N, 0.0, NULL, uv) == N);
    AdDltOptions opt = ad_dlt_default_options();
    AdDltCamera dlt;
    AdDltReport rep;
    AdError err;
    double res[N];
    AD_CHECK(ad_dlt_calibrate(&dlt, &rep, res, X, uv, N, &opt, &err) == AD_OK);
    /* Its own clicks first, the other camera having none: from 7 points
     * (the cube's 8 corners here) the card's live DLT is the view. */
    g_autofree char *own = g_strdup_printf("As camera %d sees it", c + 1);
    {
      double corners_uv[2 * N];
      int n_corners = 0;
      for (int i = 0; i < N; i++) {
        gboolean corner = TRUE;
        for (int k = 0; k < 3; k++)
          corner = corner && (xyz[3 * i + k] == 0.0 || xyz[3 * i + k] == 1.0);
        corners_uv[2 * i] = corner ? uv[2 * i] : (double)NAN;
        corners_uv[2 * i + 1] = corner ? uv[2 * i + 1] : (double)NAN;
        n_corners += corner;
      }
      AD_CHECK(n_corners == 8);
      gboolean none_excluded[N];
      memset(none_excluded, 0, sizeof none_excluded);
      ad_calibration_card_set_clicks(AD_CALIBRATION_CARD(card), corners_uv, none_excluded);
      ui_test_spin_for(0.1);
      g_free(what);
      what = g_strdup_printf("camera %d, 8 of its own clicks on the left", c + 1);
      check_view(what, card, &other, X, own);
    }
    ad_calibration_card_set_view(AD_CALIBRATION_CARD(card), dlt.L);
    ui_test_spin_for(0.1);
    g_free(what);
    what = g_strdup_printf("camera %d, calibrated on the left", c + 1);
    check_view(what, card, &other, X, own);
    gtk_widget_destroy(win);
  }
  test_screen(X);
  for (int i = 0; i < N; i++)
    g_free(id_text[i]);
  return ad_test_finish();
}
