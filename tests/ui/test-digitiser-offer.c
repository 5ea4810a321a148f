/* test-digitiser-offer.c — the position the digitiser's tracking run offers
 * for review where a marker's ball merges with a neighbour's
 * (ad-digitiser-track-step.c, offer(): the marker's 3D point from the other
 * camera and its rigid cluster, ad-digitiser-rigid.c; refined on the image,
 * ad-digitiser-parts.c), against the tracker's own position (job->offers
 * FALSE: the code before issue 12's last stage), on two videos the test
 * draws of the hand's three balls seen by two pinhole cameras (DLT
 * parameters built from K [R | t], as test-digitiser-pair).
 *
 * HA1 and HA2 lie on a vertical line; HA3 turns about it (a rigid hand
 * turning about the HA1–HA2 axis, the one rotation two markers leave
 * open), and passes behind HA1 as seen by camera 1 (its ball merged with
 * HA1's, then hidden by it), always apart in camera 2; then the other way
 * round (turning the other way, behind HA1 in camera 2). HA1 and HA2 are
 * placed in every frame (digitised before), HA3 clicked in both views at
 * frame 0 and tracked alone, forward, once each way. Checked against the
 * projection of the truth (nothing from the tracker):
 *  - new: every position HA3 gets to review in that camera (the merged
 *    frames, shown as it goes on, and its stop) lies within NEW_PX of the
 *    truth, some from the cluster;
 *  - old: the worst of them (the merged blob's centre) is more than
 *    OLD_PX off in one of the cases — the test fails on the old code
 *    (measured: camera 1, 11 positions, new worst 0.41 px, old 2.09 px;
 *    camera 2: HA3 stops at frame 20 before the balls merge, 4 positions,
 *    new 0.07 px, old 0.26 px);
 *  - no tracked point of either run more than 1 px off. */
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
#include <string.h>

#define W 200
#define H 150
#define NF 40
#define NM 3 /* HA1, HA2, HA3: the hand's rigid cluster */
#define RADIUS 2.2
#define NEW_PX 0.5
#define OLD_PX 1.5

static int behind; /* the camera in which HA3 passes behind HA1: the case run */

/* Marker k's centre at frame f, m: HA1 drifting 1.5 m in front of the
 * cameras, HA2 50 mm above it, HA3 100 mm from HA1 turning about the
 * vertical through both, 30° → 79° (camera 1 looks along 68°), or, for
 * camera 2 (looking along 112°), 150° → 101°. */
static AdVec3 truth(int k, int f)
{
  AdVec3 x = {-0.03 + 0.0008 * f, 0.01 - 0.0004 * f, 1.5};
  if (k == 1)
    x.y += 0.05;
  if (k == 2) {
    double a = (behind == 0 ? 30.0 + 1.25 * f : 150.0 - 1.25 * f) * G_PI / 180.0;
    x.x += 0.1 * cos(a);
    x.z += 0.1 * sin(a);
  }
  return x;
}

/* Camera c's video: the balls drawn far to near (a nearer one hides a
 * farther one where they overlap). */
typedef struct {
  const AdDltCamera *cam;
  const double *centre; /* the camera's, m */
  int frame;            /* the frame u, v and order are of */
  double u[NM], v[NM];
  int order[NM];
} View;

static double grey(int f, int i, int j, gpointer data)
{
  View *s = data;
  if (f != s->frame) {
    s->frame = f;
    double depth[NM];
    for (int k = 0; k < NM; k++) {
      AdVec3 x = truth(k, f);
      ad_dlt_project(s->cam, x, &s->u[k], &s->v[k]);
      depth[k] = hypot(hypot(x.x - s->centre[0], x.y - s->centre[1]), x.z - s->centre[2]);
      s->order[k] = k;
    }
    for (int a = 1; a < NM; a++) /* far to near */
      for (int b = a; b > 0 && depth[s->order[b]] > depth[s->order[b - 1]]; b--) {
        int t = s->order[b];
        s->order[b] = s->order[b - 1];
        s->order[b - 1] = t;
      }
  }
  double g = 40;
  for (int n = 0; n < NM; n++) {
    double cover = ui_test_disc_cover(i, j, s->u[s->order[n]], s->v[s->order[n]], RADIUS);
    g = g * (1 - cover) + 230 * cover;
  }
  return g;
}

typedef struct {
  const AdDltCamera *cams;
  int n_cluster;     /* offers of HA3 in camera 1 from the cluster */
  double worst_cluster; /* px, the worst of them */
} Offers;

static void on_offer(const AdDigOffer *o, gpointer user)
{
  Offers *x = user;
  if (o->camera != behind || o->marker != 2 || strncmp(o->how, "cluster", 7) != 0)
    return;
  double u, v;
  ad_dlt_project(&x->cams[behind], truth(2, o->frame), &u, &v);
  x->n_cluster++;
  x->worst_cluster = fmax(x->worst_cluster, hypot(o->offered_uv[0] - u, o->offered_uv[1] - v));
}

/* Tracks HA3 from its clicks at frame 0 (offers on or off): the worst
 * distance of HA3's camera-1 positions to review (NaN: none), how many
 * there were and the frame of the last (its stop); the worst tracked point. */
static double track(AdDigitiserModel *m, const char *const paths[2], const AdDltCamera cams[2],
                    gboolean offers, Offers *seen, int *n_review, int *stop_frame, double *worst)
{
  const int sync[2] = {0, 0};
  static const char *const labels[NM] = {"HA1", "HA2", "HA3"};
  static const gboolean which[NM] = {FALSE, FALSE, TRUE}; /* HA3 alone */
  AdDigTrackJob *job = ad_dig_track_job_new(m, paths, sync, 0, 1, which);
  ad_dig_track_job_set_cameras(job, cams);
  ad_dig_track_job_set_markers(job, labels, NULL);
  job->pair = TRUE;
  job->offers = offers;
  job->offer_func = on_offer;
  job->offer_user = seen;
  GArray *got = NULL;
  GError *error = NULL;
  AD_CHECK_MSG(ui_test_track_run(job, &got, &error), "run: %s", error ? error->message : "?");
  g_clear_error(&error);
  double review = NAN;
  *stop_frame = -1;
  *n_review = 0;
  *worst = 0;
  for (guint i = 0; i < got->len; i++) {
    const AdDigEdit *e = &g_array_index(got, AdDigEdit, i);
    double u, v;
    ad_dlt_project(&cams[e->camera], truth(e->marker, e->frame), &u, &v);
    double d = hypot(e->cell.u_px - u, e->cell.v_px - v);
    if (g_getenv("OFFER_DEBUG"))
      printf("offers %d c%d k%d f%d state %d (%.2f, %.2f) %.2f px\n", offers, e->camera,
             e->marker, e->frame, e->cell.state, e->cell.u_px, e->cell.v_px, d);
    if (e->cell.state == AD_DIG_TRACKED)
      *worst = fmax(*worst, d);
    if (e->cell.state == AD_DIG_UNCERTAIN && e->camera == behind && e->marker == 2) {
      review = isfinite(review) ? fmax(review, d) : d;
      (*n_review)++;
      *stop_frame = e->frame; /* the last one: where HA3 stopped */
    }
  }
  g_array_unref(got);
  return review;
}

/* One case (behind: the camera HA3 passes behind HA1 in); the worst of
 * the old code's positions to review of HA3 there. */
static double run_case(void)
{
  int apart = 1 - behind;
  g_autofree char *dir = g_dir_make_tmp("test-dig-offer-XXXXXX", NULL);
  g_autofree char *video0 = g_build_filename(dir, "cam1.avi", NULL);
  g_autofree char *video1 = g_build_filename(dir, "cam2.avi", NULL);
  g_autofree char *store = g_build_filename(dir, "offer.db", NULL);
  AdDltCamera cams[2];
  const double centre[2][3] = {{-0.6, 0, 0}, {0.6, 0, 0}};
  ui_test_pinhole_camera(&cams[0], centre[0][0], 0.4, W, H);
  ui_test_pinhole_camera(&cams[1], centre[1][0], -0.4, W, H);
  /* Premises: every ball inside both images; HA3 apart from HA1 in the
   * other camera in every frame and in this one at frame 0, merged with it
   * (closer than two radii) in this one somewhere. */
  int merged = 0;
  for (int f = 0; f < NF; f++) {
    double d[2];
    for (int c = 0; c < 2; c++) {
      double u[NM], v[NM];
      for (int k = 0; k < NM; k++) {
        AD_CHECK(ad_dlt_project(&cams[c], truth(k, f), &u[k], &v[k]) == 0);
        AD_CHECK_MSG(u[k] > 10 && u[k] < W - 10 && v[k] > 10 && v[k] < H - 10,
                     "premise: camera %d frame %d marker %d at (%.1f, %.1f)", c + 1, f, k, u[k],
                     v[k]);
      }
      d[c] = hypot(u[2] - u[0], v[2] - v[0]);
    }
    AD_CHECK_MSG(d[apart] > 2 * RADIUS + 1.5, "premise: camera %d frame %d HA3 %.1f px from HA1",
                 apart + 1, f, d[apart]);
    merged += d[behind] < 2 * RADIUS;
    if (f == 0)
      AD_CHECK_MSG(d[behind] > 2 * RADIUS + 1.5, "premise: camera %d frame 0 HA3 %.1f px from HA1",
                   behind + 1, d[behind]);
  }
  AD_CHECK_MSG(merged > 0, "premise: HA3 never merged with HA1 in camera %d", behind + 1);
  View view[2] = {{&cams[0], centre[0], -1, {0}, {0}, {0}},
                  {&cams[1], centre[1], -1, {0}, {0}, {0}}};
  AD_CHECK(ui_test_write_video(video0, W, H, NF, grey, &view[0]));
  AD_CHECK(ui_test_write_video(video1, W, H, NF, grey, &view[1]));
  static const int marker_index[NM] = {6, 7, 8};
  AdDb *db = NULL;
  AdDigitiserModel *m = ui_test_make_model(store, NF, NM, marker_index, &db);
  AD_CHECK(m != NULL);
  /* HA1 and HA2 placed in every frame of both views (digitised before),
   * HA3 clicked at frame 0 in both. */
  GArray *placed = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < NM; k++)
      for (int f = 0; f < (k == 2 ? 1 : NF); f++) {
        double u, v;
        ad_dlt_project(&cams[c], truth(k, f), &u, &v);
        AdDigEdit e = {c, k, f, {AD_DIG_MANUAL, u, v}};
        g_array_append_val(placed, e);
      }
  AD_CHECK(ad_digitiser_model_apply(m, (const AdDigEdit *)(void *)placed->data, placed->len, NULL));
  g_array_unref(placed);
  const char *paths[2] = {video0, video1};
  Offers seen_old = {cams, 0, 0}, seen_new = {cams, 0, 0};
  int f_old, f_new, n_old, n_new;
  double worst_old, worst_new;
  double old = track(m, paths, cams, FALSE, &seen_old, &n_old, &f_old, &worst_old);
  double new = track(m, paths, cams, TRUE, &seen_new, &n_new, &f_new, &worst_new);
  printf("HA3 in camera %d (merged with HA1 in %d frames), positions to review: old %d, worst "
         "%.2f px (stop at frame %d); new %d, worst %.2f px (stop at frame %d), %d from the "
         "cluster (worst %.2f px); worst tracked point %.2f / %.2f px\n",
         behind + 1, merged, n_old, old, f_old, n_new, new, f_new, seen_new.n_cluster,
         seen_new.worst_cluster, worst_old, worst_new);
  AD_CHECK_MSG(n_new > 0 && isfinite(new) && new <= NEW_PX,
               "new: %d positions to review of HA3, worst %.2f px off", n_new, new);
  AD_CHECK_MSG(seen_new.n_cluster > 0 && seen_new.worst_cluster <= NEW_PX,
               "new: %d offers from the cluster, worst %.2f px", seen_new.n_cluster,
               seen_new.worst_cluster);
  AD_CHECK_MSG(seen_old.n_cluster == 0, "old: %d offers from the cluster", seen_old.n_cluster);
  AD_CHECK_MSG(worst_old <= 1.0 && worst_new <= 1.0, "a tracked point %.2f / %.2f px off",
               worst_old, worst_new);
  ad_digitiser_model_free(m);
  ad_db_close(db);
  ui_test_remove_tree(dir);
  return isfinite(old) ? old : 0;
}

int main(void)
{
  double old = 0;
  for (behind = 0; behind < 2; behind++)
    old = fmax(old, run_case());
  /* Camera 2's case stops HA3 before the balls merge (a good offer
   * either way); camera 1's keeps it on the merged blob. */
  AD_CHECK_MSG(old > OLD_PX, "old: HA3's positions to review at worst %.2f px off", old);
  return ad_test_finish();
}
