/* test-digitiser-mono.c — the digitiser's tracking run with one camera
 * alone (no stereo) does not store a confident point on another marker's
 * ball (the tracker's one-camera rule, core/src/track/tracker_alone.c, which
 * makes such a point SHARED; it was mono_near_mate here); on a video the test
 * draws, against the centres it drew:
 *  - three balls of the same size in one camera, the hand's cluster (HA1
 *    = A, HA2 = C, HA3 = B): A and C still and bright, B dimmer and
 *    moving towards A 0.6 px a frame, passing behind it (A in front). All
 *    three clicked at frame 0 and tracked together, camera 0 only. Where B
 *    meets A there is one blob: the old code stopped B there but stored A
 *    on the merged blob's centre, up to 1.06 px from A's (49 of 49 frames
 *    tracked). Asserted: no tracked point more than 0.75 px from its drawn
 *    centre, A and B both stopped for review where they touch (frames
 *    10–25), A not tracked over every frame;
 *  - the same run, B passing 9 px below A (never merging): both tracked
 *    over every frame within 0.3 px, nothing to review (the stop is only
 *    where the balls touch).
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
#define NF 50
#define NM 3 /* A (HA1), B (HA3), C (HA2): the hand's cluster */
#define R 3.0
#define MERGE_PX 0.75 /* px: the worst tracked point while B merges */

static void centre(int k, int f, double dv, double *u, double *v)
{
  if (k == 0)
    *u = 70.3, *v = 60.6;
  else if (k == 2)
    *u = 72.1, *v = 45.2;
  else
    *u = 85.2 - 0.6 * f, *v = 60.4 + dv;
}

static double grey(int f, int i, int j, gpointer data)
{
  double a[NM][2];
  for (int k = 0; k < NM; k++)
    centre(k, f, *(const double *)data, &a[k][0], &a[k][1]);
  /* A in front of B; B dimmer (farther). */
  double ca = ui_test_disc_cover(i, j, a[0][0], a[0][1], R);
  double cb = ui_test_disc_cover(i, j, a[1][0], a[1][1], R);
  double cc = ui_test_disc_cover(i, j, a[2][0], a[2][1], R);
  return 40 + 190 * ca + 120 * cb * (1 - ca) + 190 * cc;
}

/* One run: B passing dv px below A. Out: tracked points more than 1.5 px
 * off (any marker), the worst distance, B's tracked count, A's and B's
 * positions to review (and the first one's frame), A's tracked count. */
static void run(const char *dir, double dv, int *n_off, double *worst, int *b_tracked,
                int *review, int *a_tracked, int *first_review)
{
  g_autofree char *video = g_strdup_printf("%s/mono-%g.avi", dir, dv);
  g_autofree char *store = g_strdup_printf("%s/mono-%g.db", dir, dv);
  AD_CHECK(ui_test_write_video(video, W, H, NF, grey, &dv));
  static const int marker_index[NM] = {6, 8, 7};
  AdDb *db = NULL;
  AdDigitiserModel *m = ui_test_make_model(store, NF, NM, marker_index, &db);
  AD_CHECK(m != NULL);
  AdDigEdit clicks[NM];
  for (int k = 0; k < NM; k++) {
    double u, v;
    centre(k, 0, dv, &u, &v);
    clicks[k] = (AdDigEdit){0, k, 0, {AD_DIG_MANUAL, u, v}};
  }
  AD_CHECK(ad_digitiser_model_apply(m, clicks, NM, NULL));
  /* T from frame 0, camera 0 only, no cameras set: no stereo. */
  const char *paths[2] = {video, video};
  const int sync[2] = {0, 0};
  AdDigTrackJob *job = ad_dig_track_job_new(m, paths, sync, 0, 1, NULL);
  AD_CHECK(ad_dig_track_job_n_seeded(job) == NM);
  static const char *const labels[NM] = {"HA1", "HA3", "HA2"};
  ad_dig_track_job_set_markers(job, labels, NULL);
  GArray *got = NULL;
  GError *error = NULL;
  AD_CHECK_MSG(ui_test_track_run(job, &got, &error), "run: %s", error ? error->message : "?");
  *n_off = *b_tracked = *review = *a_tracked = 0;
  *worst = 0;
  *first_review = -1;
  for (guint i = 0; i < got->len; i++) {
    const AdDigEdit *e = &g_array_index(got, AdDigEdit, i);
    AD_CHECK_MSG(e->camera == 0, "an edit of camera %d", e->camera);
    double tu, tv;
    centre(e->marker, e->frame, dv, &tu, &tv);
    double d = hypot(e->cell.u_px - tu, e->cell.v_px - tv);
    if (e->cell.state == AD_DIG_TRACKED) {
      *n_off += d > 1.5;
      *worst = fmax(*worst, d);
      *b_tracked += e->marker == 1;
      *a_tracked += e->marker == 0;
    } else if (e->cell.state == AD_DIG_UNCERTAIN && e->marker < 2) {
      (*review)++; /* A or B */
      if (*first_review < 0 || e->frame < *first_review)
        *first_review = e->frame;
    }
  }
  g_array_unref(got);
  g_clear_error(&error);
  ad_digitiser_model_free(m);
  ad_db_close(db);
}

int main(void)
{
  g_autofree char *dir = g_dir_make_tmp("test-dig-mono-XXXXXX", NULL);
  int n_off, b_tracked, review, a_tracked, first;
  double worst;
  run(dir, 0.0, &n_off, &worst, &b_tracked, &review, &a_tracked, &first);
  printf("merging: %d tracked points more than 1.5 px off (worst %.2f px); A %d tracked, "
         "B %d tracked, %d to review (first at frame %d)\n",
         n_off, worst, a_tracked, b_tracked, review, first);
  AD_CHECK_MSG(n_off == 0 && worst <= MERGE_PX,
               "merging: %d tracked points more than 1.5 px off, worst %.2f px (> %.2f)", n_off,
               worst, MERGE_PX);
  /* B's edge meets A's at 2R apart: frame (85.2 - 70.3 - 2R) / 0.6 ≈ 15;
   * both stop there (the old code stopped B only and stored A on the
   * merged blob, 1.06 px off). */
  AD_CHECK_MSG(review >= 2 && first >= 10 && first <= 25 && a_tracked < NF - 1,
               "merging: %d to review, first at frame %d, A tracked %d of %d frames", review,
               first, a_tracked, NF - 1);
  run(dir, 9.0, &n_off, &worst, &b_tracked, &review, &a_tracked, &first);
  printf("apart: %d tracked points more than 1.5 px off (worst %.2f px); A %d tracked, "
         "B %d tracked, %d to review\n",
         n_off, worst, a_tracked, b_tracked, review);
  AD_CHECK_MSG(n_off == 0 && worst <= 0.3 && a_tracked == NF - 1 && b_tracked == NF - 1 &&
                   review == 0,
               "apart: %d off (worst %.2f px), A %d / B %d of %d tracked, %d to review", n_off,
               worst, a_tracked, b_tracked, NF - 1, review);
  ui_test_remove_tree(dir);
  return ad_test_finish();
}
