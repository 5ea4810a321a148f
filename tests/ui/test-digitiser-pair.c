/* test-digitiser-pair.c — the digitiser's tracking job with both cameras
 * stepped together (ad-digitiser-track.c, pair_frame: ad_tracker_pair_step)
 * against one after the other, on two videos the test draws of one ball
 * moving in 3D, seen by two pinhole cameras whose DLT parameters are built
 * here from K [R | t] (REFERENCE §1: u = (L1 X + L2 Y + L3 Z + L4) /
 * (L9 X + L10 Y + L11 Z + 1)).
 *
 * Three balls, the forearm's rigid cluster (FA1–FA3), are all hidden in
 * camera 1 (not drawn) for frames HIDE_FROM … HIDE_TO, always seen by
 * camera 2. Clicked in both views at frame 0 and tracked forward once:
 *  - pair: camera 1 has camera 2's positions of the same instant in every
 *    frame, so the segment's search along the epipolar lines (track.h)
 *    runs every frame and re-locks it after the re-lock frames: every
 *    marker tracked again in camera 1 from at most RELOCK frames after
 *    the gap to the end, every tracked point within 1 px of the
 *    projection of the truth (measured: from frame 35 on, 63 of 72
 *    marker-frames after the gap, worst 0.04 px);
 *  - one after the other: camera 1 gets camera 2's positions only on the
 *    frames camera 2 is stepped first (every other frame; likely why the
 *    segment is not found again, not traced): measured 0 of 72; the pair
 *    must track more.
 * Truth: the 3D path and the cameras the test made (nothing from the
 * tracker). */
#include "config.h"

#include "ad-digitiser-model.h"
#include "ad-digitiser-track.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include "armdyn/dlt.h"
#include "armdyn/media.h"

#include <glib/gstdio.h>
#include <math.h>

#define W 200
#define H 150
#define NF 56
#define HIDE_FROM 20
#define HIDE_TO 31
#define NM 3 /* FA1, FA2, FA3: the forearm's rigid cluster */
#define RADIUS 3.0
#define RELOCK 4 /* frames of the re-lock (AdTrackerOptions relock_frames' default) */

/* Marker k's centre at frame f, m: a triangle of 40–50 mm sides drifting
 * slowly 1.5 m in front of the cameras. */
static AdVec3 truth(int k, int f)
{
  static const double off[NM][3] = {{0, 0, 0}, {0.045, 0.005, 0.01}, {0.015, 0.04, -0.01}};
  AdVec3 x = {-0.05 + 0.0015 * f + off[k][0], 0.0 - 0.0008 * f + off[k][1],
              1.5 + 0.001 * f + off[k][2]};
  return x;
}

/* A camera's video: the balls, not drawn over the gap where `hide`. */
typedef struct {
  const AdDltCamera *cam;
  gboolean hide;
  int frame; /* the frame u, v are of */
  double u[NM], v[NM];
} View;

static double grey(int f, int i, int j, gpointer data)
{
  View *s = data;
  if (f != s->frame) {
    s->frame = f;
    for (int k = 0; k < NM; k++) {
      s->u[k] = s->v[k] = -100;
      if (!(s->hide && f >= HIDE_FROM && f <= HIDE_TO))
        ad_dlt_project(s->cam, truth(k, f), &s->u[k], &s->v[k]);
    }
  }
  double g = 40;
  for (int k = 0; k < NM; k++)
    g += 190 * ui_test_disc_cover(i, j, s->u[k], s->v[k], RADIUS);
  return g;
}

/* Tracks from the clicks at frame 0; camera 1's tracked frames after the
 * gap (and the worst distance of any tracked point to the truth). */
static int track(AdDigitiserModel *m, const char *const paths[2], const AdDltCamera cams[2],
                 gboolean pair, double *worst)
{
  const int sync[2] = {0, 0};
  static const char *const labels[NM] = {"FA1", "FA2", "FA3"};
  AdDigTrackJob *job = ad_dig_track_job_new(m, paths, sync, 0, 1, NULL);
  ad_dig_track_job_set_cameras(job, cams);
  ad_dig_track_job_set_markers(job, labels, NULL);
  job->pair = pair;
  GArray *got = NULL;
  GError *error = NULL;
  AD_CHECK_MSG(ui_test_track_run(job, &got, &error), "run: %s", error ? error->message : "?");
  g_clear_error(&error);
  int after = 0;
  *worst = 0;
  for (guint i = 0; i < got->len; i++) {
    const AdDigEdit *e = &g_array_index(got, AdDigEdit, i);
    if (g_getenv("PAIR_DEBUG"))
      printf("pair %d c%d f%d state %d (%.2f, %.2f)\n", pair, e->camera, e->frame, e->cell.state,
             e->cell.u_px, e->cell.v_px);
    if (e->cell.state != AD_DIG_TRACKED)
      continue;
    double u, v;
    ad_dlt_project(&cams[e->camera], truth(e->marker, e->frame), &u, &v);
    *worst = fmax(*worst, hypot(e->cell.u_px - u, e->cell.v_px - v));
    after += e->camera == 0 && e->frame > HIDE_TO;
  }
  g_array_unref(got);
  return after;
}

int main(void)
{
  g_autofree char *dir = g_dir_make_tmp("test-dig-pair-XXXXXX", NULL);
  g_autofree char *video0 = g_build_filename(dir, "cam1.avi", NULL);
  g_autofree char *video1 = g_build_filename(dir, "cam2.avi", NULL);
  g_autofree char *store = g_build_filename(dir, "pair.db", NULL);
  AdDltCamera cams[2];
  ui_test_pinhole_camera(&cams[0], -0.3, 0.2, W, H);
  ui_test_pinhole_camera(&cams[1], 0.3, -0.2, W, H);
  for (int f = 0; f < NF; f += NF - 1) /* premise: the ball inside both images */
    for (int c = 0; c < 2; c++) {
      double u, v;
      AD_CHECK(ad_dlt_project(&cams[c], truth(0, f), &u, &v) == 0);
      AD_CHECK_MSG(u > 10 && u < W - 10 && v > 10 && v < H - 10,
                   "premise: camera %d frame %d at (%.1f, %.1f)", c + 1, f, u, v);
    }
  View view[2] = {{&cams[0], TRUE, -1, {0}, {0}}, {&cams[1], FALSE, -1, {0}, {0}}};
  AD_CHECK(ui_test_write_video(video0, W, H, NF, grey, &view[0]));
  AD_CHECK(ui_test_write_video(video1, W, H, NF, grey, &view[1]));
  static const int marker_index[NM] = {0, 1, 2};
  AdDb *db = NULL;
  AdDigitiserModel *m = ui_test_make_model(store, NF, NM, marker_index, &db);
  AD_CHECK(m != NULL);
  AdDigEdit click[2 * NM];
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < NM; k++) {
      double u, v;
      ad_dlt_project(&cams[c], truth(k, 0), &u, &v);
      click[c * NM + k] = (AdDigEdit){c, k, 0, {AD_DIG_MANUAL, u, v}};
    }
  AD_CHECK(ad_digitiser_model_apply(m, click, 2 * NM, NULL));
  const char *paths[2] = {video0, video1};
  double worst_pair = 0, worst_seq = 0;
  int seq = track(m, paths, cams, FALSE, &worst_seq);
  int pair = track(m, paths, cams, TRUE, &worst_pair);
  printf("camera 1, marker-frames after the gap tracked: pair %d of %d (worst %.2f px), one after the "
         "other %d (worst %.2f px)\n",
         pair, NM * (NF - 1 - HIDE_TO), worst_pair, seq, worst_seq);
  AD_CHECK_MSG(pair >= NM * (NF - 1 - HIDE_TO - RELOCK),
               "pair: camera 1 tracked %d of the %d marker-frames after the gap", pair,
               NM * (NF - 1 - HIDE_TO));
  AD_CHECK_MSG(worst_pair <= 1.0, "pair: a tracked point %.2f px from the truth", worst_pair);
  AD_CHECK_MSG(pair > seq, "pair %d, one after the other %d: no gain", pair, seq);
  ad_digitiser_model_free(m);
  ad_db_close(db);
  ui_test_remove_tree(dir);
  return ad_test_finish();
}
