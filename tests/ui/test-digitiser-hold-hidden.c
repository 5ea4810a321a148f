/* test-digitiser-hold-hidden.c — H (hold) on a static trial carries a
 * marker the technician placed by hand where it is hidden (on another
 * marker's ball, or beside one), over the frames the posture is held, on
 * the Digitiser screen with a video the test draws, against the positions
 * it drew (not the code's own output).
 *
 * Camera 1's video: ball A still over frames 1–30, then 1.5 px to the right
 * (the scene moved); balls B and C still over all 40 frames. Stored at frame 1:
 * marker 0 clicked on A, marker 1 placed by hand 1.1 px off A's centre (on
 * A's ball: hidden behind it), marker 2 clicked on B, marker 3 a tracker's
 * point 1 px off B's centre, marker 4 placed by hand 6 px beside A
 * (off every ball: the demo's ELM, WRU and MC5, hidden by the arm in
 * camera 2, are 3.9–6.2 px from ELL's, WRR's and HA2's balls), and
 * marker 5 by hand between A and C, marker 6 by hand on a faint sliver
 * (quality 0.16, as MC5's) drawn over frames 1–10 only, 7.9 px from ball
 * E (still). H from
 * frame 1: markers 0, 1 and 4 are carried over frames 2–30, each at its
 * place (within 0.3 px of the drawn ball + the placed offset), none of
 * frames 31–40 (A moved); markers 2, 5 (C stays) and 6 (E stays) over
 * every frame, 5 and 6 at their place within 0.3 px; marker 3 (the
 * tracker's) on none. Camera 2 (nothing stored) gets nothing. Ctrl+Z
 * undoes the whole hold in one step. The same H on a dynamic trial holds
 * neither marker 1 nor 4. On the code before, H did not carry a point on
 * another marker's clean ball nor one off every ball: markers 0, 1, 2, 4, 5
 * got no frame, marker 6 frames 2-10 (so the demo's static trial was
 * analysed on its first frame alone).
 */
#include "config.h"

#include "ad-digitiser-private.h"
#include "ad-step-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include "armdyn/media.h"
#include "armdyn/track.h"

#include <glib/gstdio.h>
#include <math.h>

#define W 160
#define H 120
#define NF 40
#define MOVED 30 /* A moves 1.5 px from this frame (0-based) */
static const double A[2] = {60.3, 50.6}, B[2] = {110.4, 70.2};
static const double HIDDEN_OFF[2] = {0.9, -0.6}; /* marker 1 on A's ball */
static const double TRACKED_OFF[2] = {0.8, 0.6}; /* marker 3 on B's ball */
static const double BESIDE_OFF[2] = {-5.0, 3.4};  /* marker 4: 6.05 px beside A */
static const double C[2] = {78.3, 50.6};           /* a ball that stays, 18 px from A */
static const double BETWEEN[2] = {69.3, 50.6};     /* marker 5: 9 px from A and from C */
static const double D[2] = {30.4, 90.3};            /* a faint sliver, frames 1-10 only */
static const double E[2] = {38.3, 90.6};            /* a ball that stays, 7.9 px from D */
#define FAINT_TO 10

/* Ball A's centre in frame f. */
static double a_u(int f)
{
  return A[0] + (f >= MOVED ? 1.5 : 0.0);
}

static double grey(int f, int i, int j, gpointer data)
{
  (void)data;
  double cover = fmin(1.0, ui_test_disc_cover(i, j, a_u(f), A[1], 3.0) +
                               ui_test_disc_cover(i, j, B[0], B[1], 3.0) +
                               ui_test_disc_cover(i, j, C[0], C[1], 3.0) +
                               ui_test_disc_cover(i, j, E[0], E[1], 3.0)) +
                 (f < FAINT_TO ? 0.2 * fmin(1.0, ui_test_disc_cover(i, j, D[0] - 1.0, D[1], 1.2) +
                                                    ui_test_disc_cover(i, j, D[0] + 1.0, D[1], 1.2))
                               : 0.0);
  return 40 + 190 * cover;
}

static gboolean job_done(gpointer data)
{
  return ((AdDigitiserScreen *)data)->track_cancel == NULL;
}

/* Marker k of camera c over frames [a, b]: how many carried (tracked),
 * the worst distance to (u(f) + du, v + dv); *other: frames in [a, b]
 * neither carried nor empty. */
static int carried(AdDigitiserModel *m, int c, int k, int a, int b, gboolean on_a, double du,
                   double dv, double *worst, int *other)
{
  int n = 0;
  *worst = 0;
  *other = 0;
  for (int f = a; f <= b; f++) {
    const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
    double u = (on_a ? a_u(f) : B[0]) + du, v = (on_a ? A[1] : B[1]) + dv;
    if (cell->state == AD_DIG_TRACKED) {
      n++;
      *worst = fmax(*worst, hypot(cell->u_px - u, cell->v_px - v));
    } else if (cell->state != AD_DIG_EMPTY)
      (*other)++;
  }
  return n;
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  UiTestStaticTrial t;
  gboolean opened = ui_test_static_trial_open(&t, "hidden", W, H, NF, grey, NULL);
  AD_CHECK(opened && t.ds->n_markers >= 7);
  if (!opened || t.ds->n_markers < 7)
    return 1;
  AdDigitiserScreen *ds = t.ds;
  GtkWidget *win = t.win;
  {
    /* The sliver is a blob, and a faint one (what MC5 lay on). */
    AdFrameCacheOptions co = ad_frame_cache_default_options();
    AdFrameCache *fc = NULL;
    AdError err;
    AD_CHECK(ad_frame_cache_open(t.videos[0], &co, &fc, &err) == AD_OK);
    AdImage8 *img = fc ? ad_image8_new(W, H, 0) : NULL;
    AdBlob fb = {0};
    int found = 0;
    AdBlobOptions bo = ad_blob_default_options();
    if (img && ad_frame_cache_get_grey(fc, 0, img, &err) == AD_OK)
      ad_blob_snap(&fb, &found, img, D[0], D[1], 3.0, &bo, NULL);
    printf("the sliver: found %d, at %.2f px from D, radius %.2f, quality %.2f\n", found,
           hypot(fb.u_px - D[0], fb.v_px - D[1]), fb.radius_px, fb.quality);
    AD_CHECK_MSG(found && hypot(fb.u_px - D[0], fb.v_px - D[1]) < 1.0 && fb.quality < 0.5,
                 "the faint sliver: found %d, quality %.2f", found, fb.quality);
    ad_image8_free(img);
    ad_frame_cache_free(fc);
  }

  AdDigEdit seed[7] = {
      {0, 0, 0, {AD_DIG_MANUAL, A[0], A[1]}},
      {0, 1, 0, {AD_DIG_MANUAL, A[0] + HIDDEN_OFF[0], A[1] + HIDDEN_OFF[1]}},
      {0, 2, 0, {AD_DIG_MANUAL, B[0], B[1]}},
      {0, 3, 0, {AD_DIG_TRACKED, B[0] + TRACKED_OFF[0], B[1] + TRACKED_OFF[1]}},
      {0, 4, 0, {AD_DIG_MANUAL, A[0] + BESIDE_OFF[0], A[1] + BESIDE_OFF[1]}},
      {0, 5, 0, {AD_DIG_MANUAL, BETWEEN[0], BETWEEN[1]}},
      {0, 6, 0, {AD_DIG_MANUAL, D[0], D[1]}}};
  AD_CHECK(ad_digitiser_model_apply(ds->model, seed, 7, NULL));
  ad_digitiser_screen_set_frame(ds, 0);
  ui_test_press_key(win, GDK_KEY_h, 0);
  ui_test_spin_until(job_done, ds, 20);

  double worst;
  int other;
  int n0 = carried(ds->model, 0, 0, 1, MOVED - 1, TRUE, 0, 0, &worst, &other);
  AD_CHECK_MSG(n0 == MOVED - 1 && worst <= 0.3 && other == 0,
               "marker 0 on ball A: %d of frames 2-%d carried (want %d), worst %.3f px", n0,
               MOVED, MOVED - 1, worst);
  int n1 = carried(ds->model, 0, 1, 1, MOVED - 1, TRUE, HIDDEN_OFF[0], HIDDEN_OFF[1], &worst,
                   &other);
  AD_CHECK_MSG(n1 == MOVED - 1 && worst <= 0.3 && other == 0,
               "marker 1 placed by hand on A's ball: %d of frames 2-%d carried (want %d), "
               "worst %.3f px",
               n1, MOVED, MOVED - 1, worst);
  printf("hidden marker placed by hand: %d frames held (want %d), worst %.3f px\n", n1,
         MOVED - 1, worst);
  int n4 = carried(ds->model, 0, 4, 1, MOVED - 1, TRUE, BESIDE_OFF[0], BESIDE_OFF[1], &worst,
                   &other);
  AD_CHECK_MSG(n4 == MOVED - 1 && worst <= 0.3 && other == 0,
               "marker 4 placed by hand 6 px beside A: %d of frames 2-%d carried (want %d), "
               "worst %.3f px",
               n4, MOVED, MOVED - 1, worst);
  printf("hidden marker placed by hand 6 px beside a ball: %d frames held (want %d), worst %.3f "
         "px\n",
         n4, MOVED - 1, worst);
  /* Marker 5, between A and C: held while either stays (C does). */
  int n5 = 0;
  double worst5 = 0;
  for (int f = 1; f < NF; f++) {
    const AdDigCell *cell = ad_digitiser_model_get(ds->model, 0, 5, f);
    if (cell->state == AD_DIG_TRACKED) {
      n5++;
      worst5 = fmax(worst5, hypot(cell->u_px - BETWEEN[0], cell->v_px - BETWEEN[1]));
    }
  }
  AD_CHECK_MSG(n5 == NF - 1 && worst5 <= 0.3,
               "marker 5 between A and a still ball C: %d of frames 2-%d held (want %d), worst "
               "%.3f px",
               n5, NF, NF - 1, worst5);
  /* Marker 6, on the faint sliver that goes at frame 11: held by E. */
  int n6 = 0;
  double worst6 = 0;
  for (int f = 1; f < NF; f++) {
    const AdDigCell *cell = ad_digitiser_model_get(ds->model, 0, 6, f);
    if (cell->state == AD_DIG_TRACKED) {
      n6++;
      worst6 = fmax(worst6, hypot(cell->u_px - D[0], cell->v_px - D[1]));
    }
  }
  AD_CHECK_MSG(n6 == NF - 1 && worst6 <= 0.3,
               "marker 6 on a faint sliver gone at frame %d: %d of frames 2-%d held (want %d), "
               "worst %.3f px",
               FAINT_TO + 1, n6, NF, NF - 1, worst6);
  static const int ON_A[3] = {0, 1, 4};
  for (int i = 0; i < 3; i++) {
    int k = ON_A[i];
    int after = carried(ds->model, 0, k, MOVED, NF - 1, TRUE, 0, 0, &worst, &other);
    AD_CHECK_MSG(after == 0 && other == 0,
                 "marker %d carried into %d of frames %d-%d, after ball A moved", k, after,
                 MOVED + 1, NF);
  }
  int n2 = carried(ds->model, 0, 2, 1, NF - 1, FALSE, 0, 0, &worst, &other);
  AD_CHECK_MSG(n2 == NF - 1 && worst <= 0.3,
               "marker 2 on ball B: %d of frames 2-%d carried (want %d), worst %.3f px", n2, NF,
               NF - 1, worst);
  int n3 = carried(ds->model, 0, 3, 1, NF - 1, FALSE, TRACKED_OFF[0], TRACKED_OFF[1], &worst,
                   &other);
  AD_CHECK_MSG(n3 == 0 && other == 0,
               "the tracker's point on B's ball (marker 3): %d frames carried (want 0)", n3);
  int in2 = 0;
  for (int k = 0; k < 7; k++)
    in2 += carried(ds->model, 1, k, 0, NF - 1, TRUE, 0, 0, &worst, &other) + other;
  AD_CHECK_MSG(in2 == 0, "camera 2 (nothing stored): %d cells filled", in2);

  /* One undo step: every carried frame goes, the frame-1 points stay. */
  ui_test_press_key(win, GDK_KEY_z, GDK_CONTROL_MASK);
  int left = 0;
  for (int k = 0; k < 7; k++)
    left += carried(ds->model, 0, k, 1, NF - 1, TRUE, 0, 0, &worst, &other) + other;
  AD_CHECK_MSG(left == 0, "Ctrl+Z after H: %d carried cells left", left);
  for (int k = 0; k < 7; k++)
    AD_CHECK_MSG(ad_digitiser_model_get(ds->model, 0, k, 0)->state == seed[k].cell.state,
                 "Ctrl+Z after H also undid marker %d's point at frame 1", k);

  /* In a dynamic trial a point by hand on another marker's ball is not
   * held (HA3 moved 1-2 px inside HA1's still ball in the demo). */
  ds->kind = AD_TRIAL_DYNAMIC;
  ui_test_press_key(win, GDK_KEY_h, 0);
  ui_test_spin_until(job_done, ds, 20);
  int dyn = carried(ds->model, 0, 1, 1, NF - 1, TRUE, HIDDEN_OFF[0], HIDDEN_OFF[1], &worst,
                    &other);
  AD_CHECK_MSG(dyn == 0 && other == 0,
               "dynamic trial: marker 1 on A's ball held over %d frames (want 0)", dyn);
  dyn = carried(ds->model, 0, 4, 1, NF - 1, TRUE, BESIDE_OFF[0], BESIDE_OFF[1], &worst, &other);
  AD_CHECK_MSG(dyn == 0 && other == 0,
               "dynamic trial: marker 4 beside A held over %d frames (want 0)", dyn);

  ui_test_static_trial_close(&t);
  return ad_test_finish();
}
