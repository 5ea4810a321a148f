/* test-digitiser-mate.c — the digitiser's tracking run stops a marker that
 * the tracker put on another marker's stored point (ad-digitiser-track.c,
 * on_stored_mate), and only there; on a video the test draws, against the
 * centres it drew:
 *  - merged: a dim ball B 2.5 px beside a bright ball A, one blob, the two
 *    moving together 0.5 px a frame (the demo's HA3 beside HA1). A is
 *    outside the run: its cells hold stored tracker positions — the blob's
 *    centre in every frame, built here straight into the store. B, tracked
 *    alone from a click on its centre, is taken onto that blob's centre
 *    (≈ 1.9 px from B): without the stop it is stored there as tracked
 *    (the demo's 21 confident points 3.1–4.1 px off); with it, B stops at
 *    once with the position left to review, and no tracked point of B is
 *    more than 1.5 px from its drawn centre;
 *    the position left to review at that stop is B's last position moved
 *    as A's stored point moved (within 0.3 px of B; it was A's point);
 *  - clean: a clean ball C moving 0.3 px a frame, with a hidden marker D
 *    placed (stored, by hand) 1.7 px from C's centre in every frame: C is
 *    tracked over all 39 frames within 0.3 px of its drawn centre, never
 *    stopped (the stop at every point within 2 px did: C stopped at frame 2).
 */
#include "config.h"

#include "ad-digitiser-model.h"
#include "ad-digitiser-track.h"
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
#define NM 4 /* A, B (merged), C (clean), D (hidden beside C) */

static void centre(int k, int f, double *u, double *v)
{
  switch (k) {
  case 0: /* A */
    *u = 40.3 + 0.5 * f, *v = 50.6;
    break;
  case 1: /* B: 2.5 px from A */
    *u = 40.3 + 0.5 * f + 2.0, *v = 50.6 + 1.5;
    break;
  case 2: /* C */
    *u = 100.4 + 0.3 * f, *v = 80.2;
    break;
  default: /* D: hidden, 1.7 px from C */
    *u = 100.4 + 0.3 * f + 1.2, *v = 80.2 + 1.2;
  }
}

static double grey(int f, int i, int j, gpointer data)
{
  (void)data;
  double a[3][2];
  for (int k = 0; k < 3; k++)
    centre(k, f, &a[k][0], &a[k][1]);
  /* A in front of B; B dimmer (farther, turned away). */
  double ca = ui_test_disc_cover(i, j, a[0][0], a[0][1], 3.0);
  double cb = ui_test_disc_cover(i, j, a[1][0], a[1][1], 3.0);
  double cc = ui_test_disc_cover(i, j, a[2][0], a[2][1], 3.0);
  return 40 + 190 * ca + 70 * cb * (1 - ca) + 190 * cc;
}

int main(void)
{
  g_autofree char *dir = g_dir_make_tmp("test-dig-mate-XXXXXX", NULL);
  g_autofree char *video = g_build_filename(dir, "mate.avi", NULL);
  g_autofree char *store = g_build_filename(dir, "mate.db", NULL);
  AD_CHECK(ui_test_write_video(video, W, H, NF, grey, NULL));
  static const int marker_index[NM] = {0, 1, 2, 3};
  AdDb *db = NULL;
  AdDigitiserModel *m = ui_test_make_model(store, NF, NM, marker_index, &db);
  AD_CHECK(m != NULL);

  /* The store: A's tracker positions (the merged blob's centre, found as
   * a tracker finds it) and D's hand-placed points, frames 1 … 39 of
   * camera 0; the clicks on B and C at frame 0. */
  AdFrameCacheOptions co = ad_frame_cache_default_options();
  AdFrameCache *cache = NULL;
  AdError err;
  AD_CHECK(ad_frame_cache_open(video, &co, &cache, &err) == AD_OK);
  AdImage8 *img = ad_image8_new(W, H, 0);
  AdBlobOptions bo = ad_blob_default_options();
  GArray *pre = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  double worst_b_blob = 1e9; /* premise: the merged blob's centre is far from B */
  for (int f = 1; f < NF; f++) {
    double u, v, bu, bv;
    centre(0, f, &u, &v);
    centre(1, f, &bu, &bv);
    AdBlob b;
    int found = 0;
    AD_CHECK(ad_frame_cache_get_grey(cache, f, img, &err) == AD_OK &&
             ad_blob_snap(&b, &found, img, u, v, 4.0, &bo, NULL) == AD_OK && found);
    worst_b_blob = fmin(worst_b_blob, hypot(b.u_px - bu, b.v_px - bv));
    AdDigEdit a = {0, 0, f, {AD_DIG_TRACKED, b.u_px, b.v_px}};
    centre(3, f, &u, &v);
    AdDigEdit d = {0, 3, f, {AD_DIG_MANUAL, u, v}};
    g_array_append_val(pre, a);
    g_array_append_val(pre, d);
  }
  AD_CHECK_MSG(worst_b_blob > 1.5, "premise: the merged blob's centre only %.2f px from B",
               worst_b_blob);
  double u, v;
  centre(1, 0, &u, &v);
  AdDigEdit click_b = {0, 1, 0, {AD_DIG_MANUAL, u, v}};
  centre(2, 0, &u, &v);
  AdDigEdit click_c = {0, 2, 0, {AD_DIG_MANUAL, u, v}};
  g_array_append_val(pre, click_b);
  g_array_append_val(pre, click_c);
  AD_CHECK(ad_digitiser_model_apply(m, (AdDigEdit *)(void *)pre->data, pre->len, NULL));
  g_array_unref(pre);
  ad_image8_free(img);
  ad_frame_cache_free(cache);

  /* T from frame 0, camera 0 only (camera 1 has no point: not tracked). */
  const char *paths[2] = {video, video};
  const int sync[2] = {0, 0};
  AdDigTrackJob *job = ad_dig_track_job_new(m, paths, sync, 0, 1, NULL);
  AD_CHECK(ad_dig_track_job_n_seeded(job) == 2);
  GArray *got = NULL;
  GError *error = NULL;
  AD_CHECK_MSG(ui_test_track_run(job, &got, &error), "run: %s", error ? error->message : "?");

  int b_tracked = 0, b_off = 0, b_review = 0, c_tracked = 0, c_review = 0;
  double b_worst = 0, c_worst = 0;
  for (guint i = 0; i < got->len; i++) {
    const AdDigEdit *e = &g_array_index(got, AdDigEdit, i);
    double tu, tv;
    centre(e->marker, e->frame, &tu, &tv);
    double d = hypot(e->cell.u_px - tu, e->cell.v_px - tv);
    AD_CHECK_MSG(e->camera == 0 && (e->marker == 1 || e->marker == 2),
                 "an edit of camera %d slot %d", e->camera, e->marker);
    if (e->marker == 1 && e->cell.state == AD_DIG_TRACKED) {
      b_tracked++;
      b_off += d > 1.5;
      b_worst = fmax(b_worst, d);
    }
    b_review += e->marker == 1 && e->cell.state == AD_DIG_UNCERTAIN;
    if (e->marker == 2 && e->cell.state == AD_DIG_TRACKED) {
      c_tracked++;
      c_worst = fmax(c_worst, d);
    }
    c_review += e->marker == 2 && e->cell.state == AD_DIG_UNCERTAIN;
  }
  printf("merged: B %d tracked (%d more than 1.5 px off, worst %.2f px), %d to review; "
         "the merged blob's centre >= %.2f px from B\n",
         b_tracked, b_off, b_worst, b_review, worst_b_blob);
  printf("clean: C %d tracked (worst %.3f px from the drawn centre), %d to review\n", c_tracked,
         c_worst, c_review);
  AD_CHECK_MSG(b_off == 0, "merged: %d tracked points of B more than 1.5 px off (worst %.2f px)",
               b_off, b_worst);
  AD_CHECK_MSG(b_review >= 1, "merged: B was not stopped for review");
  AD_CHECK_MSG(c_tracked == NF - 1 && c_review == 0 && c_worst <= 0.3,
               "clean: C tracked over %d of %d frames, %d to review, worst %.3f px", c_tracked,
               NF - 1, c_review, c_worst);
  g_array_unref(got);

  /* B alone again from a click on its centre at frame 5: the position left
   * to review at the stop is B's click moved as A's stored point moved (B
   * riding the blob it is merged with), not A's point. */
  centre(1, 5, &u, &v);
  AdDigEdit click5 = {0, 1, 5, {AD_DIG_MANUAL, u, v}};
  AD_CHECK(ad_digitiser_model_apply(m, &click5, 1, NULL));
  gboolean only_b[NM] = {FALSE, TRUE, FALSE, FALSE};
  job = ad_dig_track_job_new(m, paths, sync, 5, 1, only_b);
  AD_CHECK(ui_test_track_run(job, &got, NULL));
  int n_review = 0;
  double review_off = NAN;
  for (guint i = 0; i < got->len; i++) {
    const AdDigEdit *e = &g_array_index(got, AdDigEdit, i);
    AD_CHECK_MSG(e->marker == 1 && e->cell.state != AD_DIG_TRACKED,
                 "B from frame 5: a tracked point at frame %d", e->frame);
    if (e->marker == 1 && e->cell.state == AD_DIG_UNCERTAIN) {
      double tu, tv;
      centre(1, e->frame, &tu, &tv);
      review_off = hypot(e->cell.u_px - tu, e->cell.v_px - tv);
      n_review++;
      AD_CHECK_MSG(e->frame == 6, "B from frame 5 stopped at frame %d", e->frame);
    }
  }
  AD_CHECK_MSG(n_review == 1 && review_off <= 0.3,
               "B from frame 5: %d positions to review, %.2f px from B's drawn centre", n_review,
               review_off);
  printf("B from a click at frame 5: stopped at frame 6, the position to review %.3f px from B\n",
         review_off);
  g_array_unref(got);
  ad_digitiser_model_free(m);
  ad_db_close(db);
  ui_test_remove_tree(dir);
  return ad_test_finish();
}
