/* test-digitiser-still.c — the still run that Enter carries
 * (ad-digitiser-still.h), on a video the test draws, against the centres
 * it drew (not the code's own output):
 *  - a still ball with another ball 7 px beside it: carried over every following frame,
 *    forward and backward, each position within 0.3 px of the drawn
 *    centre;
 *  - a ball that moves 1 px at frame 20: carried up to frame 19, not one
 *    frame more (no position 1 px off is ever made);
 *  - a ball that another one comes to touch at frame 15 (a merged blob,
 *    its centre pulled off): up to frame 14;
 *  - a ball that is hidden from frame 25: up to frame 24;
 *  - a ball merged with another one (one blob, its centre 3.5 px off the
 *    marker: what stopped HA1 and WRR), still up to frame 19, when the
 *    other one moves 1 px off: carried at the marker's place in the blob
 *    up to frame 19;
 *  - a marker placed 3.4 px from a clean ball that is not it (hidden
 *    behind it, or merged): carried at its place beside the ball, never
 *    on the ball (what put HA3 3.4 px off in the dynamic trial's rest);
 *  - a clean ball another marker's point lies on is not the marker's
 *    own: a marker placed 1.2 px off its centre is not carried (19 frames
 *    without that point);
 *  - a frame that already holds a stored point ends the run before it,
 *    and an uncertain one is carried (replaced by the blob's centre);
 *  - H's worker (ad-digitiser-hold.h): the main loop runs while it reads
 *    (a timeout fires while it is mid-job), its edits are exactly those of
 *    the synchronous call marker by marker, and a cancelled one gives none.
 * On the code before it, Enter accepted the one frame: every one of these
 * runs was 0 frames (the tracker stopped the first ball every few frames
 * in the demo's static trial: 312 clicks on three marker-views).
 */
#include "config.h"

#include "ad-digitiser-hold.h"
#include "ad-digitiser-model.h"
#include "ad-digitiser-still.h"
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
#define NM 6
#define R_PX 3.0

/* Ball centres of marker slot k in frame f (NaN: not drawn), and the
 * balls that are no marker. */
static void ball(int k, int f, double *u, double *v)
{
  static const double at[NM][2] = {
      {40.3, 50.7}, {100.2, 30.4}, {40.6, 95.2}, {100.4, 90.3}, {130.3, 60.6}, {70.0, 20.0}};
  *u = at[k][0];
  *v = at[k][1];
  if (k == 1 && f >= 20)
    *u += 1.0; /* moves */
  if (k == 3 && f >= 25)
    *u = *v = NAN; /* hidden */
}

static void others(int f, double uv[4][2])
{
  uv[3][0] = 73.4; /* a ball 3.4 px from marker 5, which is not drawn (hidden) */
  uv[3][1] = 20.0;
  uv[2][0] = f >= 20 ? 136.8 : 135.8; /* touches ball 4 (one blob), 1 px away from frame 20 */
  uv[2][1] = 60.6;
  uv[0][0] = 47.3; /* 7 px beside ball 0, always */
  uv[0][1] = 50.7;
  uv[1][0] = f >= 15 ? 46.1 : 60.0; /* touches ball 2 from frame 15 */
  uv[1][1] = 95.2;
}

/* Anti-aliased discs (ui_test_disc_cover's 4 × 4 samples a pixel), each
 * adding up to 190 to the grey 40 (a disc at NaN is not drawn). */
static double grey(int f, int i, int j, gpointer data)
{
  (void)data;
  double uv[NM - 1][2], o[4][2];
  for (int k = 0; k < NM - 1; k++)
    ball(k, f, &uv[k][0], &uv[k][1]);
  others(f, o);
  int g = 40;
  for (int b = 0; b < NM - 1 + 4; b++) {
    const double *c = b < NM - 1 ? uv[b] : o[b - (NM - 1)];
    if (isfinite(c[0]))
      g += (230 - 40) * (int)(16 * ui_test_disc_cover(i, j, c[0], c[1], R_PX) + 0.5) / 16;
  }
  return g;
}

/* Carries slot k of camera c from `from` (anchored 0.2 px off the drawn
 * centre, as a click would be) and checks the run's frames and positions. */
static void check_run(AdDigitiserModel *m, AdFrameCache *cache, int c, int k, int from, int dir,
                      int want, const char *what)
{
  double u, v;
  ball(k, from, &u, &v);
  GArray *e = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  GError *error = NULL;
  int n = ad_dig_still_carry(m, cache, 0, c, k, from, dir, u + 0.2, v - 0.1, e, &error);
  AD_CHECK_MSG(n == want && e->len == (guint)want, "%s: %d frames carried, want %d", what, n,
               want);
  double worst = 0;
  for (guint i = 0; i < e->len; i++) {
    const AdDigEdit *x = &g_array_index(e, AdDigEdit, i);
    double tu, tv;
    ball(k, x->frame, &tu, &tv);
    AD_CHECK_MSG(x->camera == c && x->marker == k && x->frame == from + dir * (int)(i + 1) &&
                     x->cell.state == AD_DIG_TRACKED,
                 "%s: edit %u is (%d, %d, %d)", what, i, x->camera, x->marker, x->frame);
    worst = fmax(worst, hypot(x->cell.u_px - tu, x->cell.v_px - tv));
  }
  AD_CHECK_MSG(worst <= 0.3, "%s: worst carried position %.3f px from the drawn centre", what,
               worst);
  printf("%s: %d frames, worst %.3f px from the drawn centre\n", what, n, worst);
  g_array_unref(e);
}

typedef struct {
  GMainLoop *loop;
  GAsyncResult *res;
  AdDigHoldJob *job; /* the task's: alive until res is dropped */
  int ticks;         /* timeouts dispatched while the worker was mid-job */
} Wait;

static gboolean on_tick(gpointer data)
{
  Wait *w = data;
  if (!w->res && ad_dig_hold_job_progress(w->job) < 1.0)
    w->ticks++;
  return G_SOURCE_CONTINUE;
}

static void on_done(GObject *source, GAsyncResult *res, gpointer data)
{
  (void)source;
  Wait *w = data;
  w->res = g_object_ref(res);
  g_main_loop_quit(w->loop);
}

/* The hold of every marker of camera 0 at frame `from` and slot 0 of
 * camera 1, in a worker, against the synchronous carries. */
static void check_hold(AdDigitiserModel *m, AdFrameCache *cache, const char *video, int from,
                       int dir)
{
  const char *paths[2] = {video, video};
  const int sync[2] = {0, 0};
  AdDigHoldJob *job = ad_dig_hold_job_new(m, paths, sync, from, dir);
  GArray *want = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < (c == 0 ? NM : 1); k++) {
      double u, v;
      ball(k, from, &u, &v);
      if (!isfinite(u))
        continue;
      ad_dig_hold_job_add(job, m, c, k, u + 0.2, v - 0.1);
      AD_CHECK(ad_dig_still_carry(m, cache, 0, c, k, from, dir, u + 0.2, v - 0.1, want, NULL) >=
               0);
    }
  Wait w = {g_main_loop_new(NULL, FALSE), NULL, job, 0};
  guint tick = g_timeout_add_full(G_PRIORITY_HIGH, 1, on_tick, &w, NULL);
  gint64 t0 = g_get_monotonic_time();
  ad_dig_hold_run_async(job, NULL, on_done, &w);
  double call_ms = (double)(g_get_monotonic_time() - t0) / 1000.0;
  g_main_loop_run(w.loop);
  double run_ms = (double)(g_get_monotonic_time() - t0) / 1000.0;
  g_source_remove(tick);
  GError *error = NULL;
  GArray *got = ad_dig_hold_run_finish(w.res, NULL, &error);
  AD_CHECK_MSG(got != NULL, "hold from %d: %s", from, error ? error->message : "?");
  AD_CHECK_MSG(w.ticks >= 1, "hold from %d: the main loop did not run while it read (%d ticks)",
               from, w.ticks);
  AD_CHECK_MSG(got && got->len == want->len && want->len > 0,
               "hold from %d: %u edits, the synchronous carries %u", from, got ? got->len : 0,
               want->len);
  guint same = 0;
  for (guint i = 0; got && i < MIN(got->len, want->len); i++) {
    const AdDigEdit *a = &g_array_index(got, AdDigEdit, i), *b = &g_array_index(want, AdDigEdit, i);
    same += a->camera == b->camera && a->marker == b->marker && a->frame == b->frame &&
            a->cell.state == b->cell.state && a->cell.u_px == b->cell.u_px &&
            a->cell.v_px == b->cell.v_px;
  }
  AD_CHECK_MSG(same == want->len, "hold from %d: %u of %u edits equal the synchronous ones",
               from, same, want->len);
  printf("hold from frame %d (%+d): %u edits, equal to the synchronous; call returned in %.2f ms, "
         "done in %.1f ms, %d timeouts meanwhile\n",
         from, dir, got ? got->len : 0, call_ms, run_ms, w.ticks);
  if (got)
    g_array_unref(got);
  g_array_unref(want);
  g_object_unref(w.res);
  g_main_loop_unref(w.loop);

  /* Cancelled before it starts: no edits, G_IO_ERROR_CANCELLED. */
  job = ad_dig_hold_job_new(m, paths, sync, from, dir);
  double u, v;
  ball(0, from, &u, &v);
  ad_dig_hold_job_add(job, m, 0, 0, u, v);
  GCancellable *cancel = g_cancellable_new();
  g_cancellable_cancel(cancel);
  got = ad_dig_hold_run_sync(job, cancel, NULL, &error);
  AD_CHECK_MSG(!got && g_error_matches(error, G_IO_ERROR, G_IO_ERROR_CANCELLED),
               "a cancelled hold gave edits");
  g_clear_error(&error);
  g_object_unref(cancel);
  ad_dig_hold_job_free(job);
}

int main(void)
{
  g_autofree char *dir = g_dir_make_tmp("test-dig-still-XXXXXX", NULL);
  g_autofree char *video = g_build_filename(dir, "still.avi", NULL);
  g_autofree char *store = g_build_filename(dir, "still.db", NULL);
  AD_CHECK(ui_test_write_video(video, W, H, NF, grey, NULL));
  static const int marker_index[NM] = {0, 1, 2, 3, 4, 5};
  AdDb *db = NULL;
  AdDigitiserModel *m = ui_test_make_model(store, NF, NM, marker_index, &db);
  AD_CHECK(m != NULL);
  AdFrameCacheOptions co = ad_frame_cache_default_options();
  AdFrameCache *cache = NULL;
  AdError err;
  AD_CHECK(ad_frame_cache_open(video, &co, &cache, &err) == AD_OK);

  /* The premise: ball 4 and its neighbour are one blob, centred between
   * them (a tracker cannot place the marker on it). */
  AdImage8 *img = ad_image8_new(W, H, 0);
  AdBlob b;
  int found = 0;
  AdBlobOptions bo = ad_blob_default_options();
  AD_CHECK(ad_frame_cache_get_grey(cache, 0, img, &err) == AD_OK &&
           ad_blob_snap(&b, &found, img, 130.3, 60.6, 6.0, &bo, NULL) == AD_OK && found);
  AD_CHECK_MSG(found && b.u_px > 132.3 && b.u_px < 134.8,
               "merged blob at %.2f, radius %.2f", b.u_px, b.radius_px);
  ad_image8_free(img);

  check_run(m, cache, 0, 0, 0, 1, NF - 1, "still, a ball 7 px beside it, forward");
  check_run(m, cache, 0, 0, NF - 1, -1, NF - 1, "still, a ball 7 px beside it, backward");
  check_run(m, cache, 0, 1, 0, 1, 19, "moves 1 px at frame 20");
  check_run(m, cache, 0, 1, NF - 1, -1, NF - 21, "moves 1 px at frame 20, backward");
  check_run(m, cache, 0, 2, 0, 1, 14, "touched by a ball at frame 15");
  check_run(m, cache, 0, 3, 0, 1, 24, "hidden from frame 25");
  check_run(m, cache, 0, 4, 0, 1, 19, "one blob with a ball that moves off at frame 20");
  check_run(m, cache, 0, 4, NF - 1, -1, NF - 21, "one blob with a ball, backward");
  check_run(m, cache, 0, 5, 0, 1, NF - 1, "hidden, placed 3.4 px from another ball");

  /* A stored point at frame 30 of camera 1's slot 0 ends its run before
   * it; an uncertain cell at frame 10 is carried. */
  AdDigEdit pre[2] = {{1, 0, 30, {AD_DIG_MANUAL, 40.3, 50.7}},
                      {1, 0, 10, {AD_DIG_UNCERTAIN, 47.3, 50.7}}};
  AD_CHECK(ad_digitiser_model_apply(m, pre, 2, NULL));
  check_run(m, cache, 1, 0, 0, 1, 29, "stored point at frame 30");
  check_run(m, cache, 1, 0, 39, -1, 8, "stored point at frame 30, backward");

  check_hold(m, cache, video, 0, 1);
  check_hold(m, cache, video, NF - 1, -1);
  GArray *e;

  /* A clean ball another marker's point lies on at `from` (camera 1: slot
   * 5's point on ball 1) is not the marker's own: a marker placed 1.2 px
   * off its centre is hidden by it, and nothing in the image says whether
   * it stays — it is not carried (a click 1-2 px off HA3, hidden beside
   * HA1 in the demo's dynamic trial, was carried on HA1's centre, 3.2-4.2
   * px off, and then beside it while HA3 moved 1-2 px inside HA1's ball).
   * Without the other marker's point it is carried (on the ball). */
  double u1, v1;
  ball(1, 0, &u1, &v1);
  e = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  int alone = ad_dig_still_carry(m, cache, 0, 1, 1, 0, 1, u1 + 1.2, v1, e, NULL);
  g_array_set_size(e, 0);
  AdDigEdit mate = {1, 5, 0, {AD_DIG_TRACKED, u1 + 0.1, v1 - 0.1}};
  AD_CHECK(ad_digitiser_model_apply(m, &mate, 1, NULL));
  int n1 = ad_dig_still_carry(m, cache, 0, 1, 1, 0, 1, u1 + 1.2, v1, e, NULL);
  AD_CHECK_MSG(alone == 19 && n1 == 0 && e->len == 0,
               "beside another marker's clean ball: %d frames carried (alone: %d, want 0 and 19)",
               n1, alone);
  printf("on another marker's clean ball: %d frames carried (the same click alone: %d)\n", n1,
         alone);
  g_array_unref(e);

  /* Bad input: no cache or a non-finite anchor carries nothing. */
  e = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  AD_CHECK(ad_dig_still_carry(m, NULL, 0, 0, 0, 0, 1, 40.3, 50.7, e, NULL) == 0);
  AD_CHECK(ad_dig_still_carry(m, cache, 0, 0, 0, 0, 1, NAN, 50.7, e, NULL) == 0 && e->len == 0);
  g_array_unref(e);

  ad_frame_cache_free(cache);
  ad_digitiser_model_free(m);
  ad_db_close(db);
  g_unlink(video);
  g_unlink(store);
  g_rmdir(dir);
  return ad_test_finish();
}
