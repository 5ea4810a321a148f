/* test_tracker_confirm.c — an UNCERTAIN position made TRACKED by both
 * cameras and its segment (tracker_confirm.c, AD_TRACK_FLAG_CONFIRMED) on
 * the rendered scenes of track_scene.h, both cameras tracked together
 * (ad_tracker_pair_step), each marker seeded once per camera, no click
 * after. Truth: the renderer's projections.
 *
 * The matrix: reach and lift, forwards and backwards, and two scenes:
 *   - "dim": FA2 drawn at dim_level of its contrast in camera 1 for 14
 *     frames (a ball turning its less reflective side, a shadow): its blob
 *     is where the marker is, but its contrast changed, so camera 1 alone
 *     says UNCERTAIN (QUALITY) while camera 2 follows it (the dim frames:
 *     14 from frame 30 of the run on, FA2 fully visible in both views).
 *     Measured: on the old code (no confirmation) FA2 is TRACKED within
 *     1 px in 0–3 of the 14 dim frames of camera 1, now in 8–11 (8
 *     CONFIRMED); asserted: ≥ 50 % of them, ≥ 40 % CONFIRMED (the old
 *     code fails 8 checks);
 *   - "dim, other hidden": the same, with FA2 not drawn in camera 2 at the
 *     same frames: no independent evidence, so nothing is confirmed
 *     there (asserted: 0 CONFIRMED in those frames).
 *   - levels 0.45 and 0.6 (alternately).
 * In every run: no CONFIRMED position more than 1 px off the truth and
 * no TRACKED one more than 3 px off (never a confident wrong position).
 * Cost: 8 pair runs of 110 frames at 640 × 480, 8 s CPU (slow suite);
 * ARMDYN_TRACK_QUICK=1: the reach forwards, dim, only (valgrind). */
#include <stdlib.h>

#include "ad_test.h"
#include "track_eval_pair.h"

#define DIM_MARKER 4 /* FA2 */
#define DIM_FROM 30 /* the dim frames start at this frame of the run or later */
#define DIM_FRAMES 14

typedef struct {
  int dim_frames;    /* camera 1's dim frames with FA2 fully visible there */
  int dim_good;      /* of those, TRACKED within 1 px */
  int dim_confirmed; /* of those, CONFIRMED */
  int confirmed;     /* CONFIRMED positions, both cameras, the whole run */
  int confirmed_off; /* of those, > 1 px off */
  int tracked_off;   /* TRACKED > 3 px off */
} Score;

static Score run(AdMotionKind motion, int backward, double level, int other_hidden)
{
  Score r = {0};
  TsConfig c = ts_default_config();
  c.motion = motion;
  c.n_frames = 110;
  c.crossing = 0;
  c.occluded = -1;
  c.dim_other_level = other_hidden ? 0.0 : 1.0;
  c.dim_marker = DIM_MARKER, c.dim_camera = 0, c.dim_level = level;
  c.dim_from = DIM_FROM, c.dim_frames = DIM_FRAMES;
  TsScene *s = ts_new(&c);
  AD_CHECK(s != NULL);
  if (!s)
    return r;
  /* The dim frames: the first DIM_FRAMES from DIM_FROM in this run's
   * direction where FA2 is fully visible in both views. */
  double tr[2 * TS_MAX_MARKERS];
  int sv[TS_MAX_MARKERS], run_len = 0;
  for (long i = DIM_FROM; i < (long)c.n_frames && run_len < DIM_FRAMES; i++) {
    long f = backward ? (long)c.n_frames - 1 - i : i;
    int ok = 1;
    for (int k = 0; k < 2; k++) {
      ts_render(s, k, f, NULL, tr, sv);
      ok &= sv[DIM_MARKER] == TS_VISIBLE;
    }
    run_len = ok ? run_len + 1 : 0;
    if (run_len == DIM_FRAMES)
      s->c.dim_from = backward ? f : f - DIM_FRAMES + 1;
  }
  AD_CHECK(run_len == DIM_FRAMES);
  long dim_from = s->c.dim_from;
  AdDltCamera dlt[2];
  for (int k = 0; k < 2; k++)
    ad_vlab_camera_dlt(&s->cam[k], &dlt[k]);
  AdImage8 *img[2] = {ad_image8_new(s->cam[0].width_px, s->cam[0].height_px, 0),
                      ad_image8_new(s->cam[1].width_px, s->cam[1].height_px, 0)};
  AdTrackerOptions o = ad_tracker_options_for_frame(img[0]->width, img[0]->height);
  size_t n = s->n_markers, nf = s->c.n_frames;
  AdTracker *t[2] = {ad_tracker_new(n, &o), ad_tracker_new(n, &o)};
  AdTrackerPair *pair = t[0] && t[1] ? ad_tracker_pair_new(t[0], t[1]) : NULL;
  AD_CHECK(pair != NULL);
  for (int k = 0; pair && k < 2; k++) {
    ad_tracker_set_stereo(t[k], &dlt[k], &dlt[1 - k], NULL);
    ad_tracker_set_clusters(t[k], s->cluster, NULL);
  }
  int seeded[2][TS_MAX_MARKERS] = {{0}}, st[2][TS_MAX_MARKERS];
  double truth[2][2 * TS_MAX_MARKERS];
  AdTrackPoint p[2][TS_MAX_MARKERS];
  for (size_t i = 0; pair && i < nf; i++) {
    long f = backward ? (long)(nf - 1 - i) : (long)i;
    int seed_now[2][TS_MAX_MARKERS] = {{0}};
    te_pair_render_seed(s, t, f, img, truth, st, seeded, seed_now);
    const AdImage8 *frame[2] = {img[0], img[1]};
    long idx[2] = {f, f};
    AdTrackPoint *out[2] = {p[0], p[1]};
    AD_CHECK(ad_tracker_pair_step(pair, frame, idx, out, NULL) == AD_OK);
    int dim = f >= dim_from && f < dim_from + DIM_FRAMES;
    for (int k = 0; k < 2; k++)
      for (size_t m = 0; m < n; m++) {
        if (seed_now[k][m] || !seeded[k][m])
          continue;
        const AdTrackPoint *q = &p[k][m];
        double e = hypot(q->u_px - truth[k][2 * m], q->v_px - truth[k][2 * m + 1]);
        int conf = (q->flags & AD_TRACK_FLAG_CONFIRMED) != 0;
        AD_CHECK(!conf || q->state == AD_TRACK_TRACKED);
        r.confirmed += conf;
        r.confirmed_off += conf && !(e <= 1.0);
        r.tracked_off += q->state == AD_TRACK_TRACKED && !(e <= 3.0);
        if (k == 0 && m == DIM_MARKER && dim && st[0][m] == TS_VISIBLE) {
          r.dim_frames++;
          r.dim_good += q->state == AD_TRACK_TRACKED && e <= 1.0;
          r.dim_confirmed += conf;
        }
      }
  }
  ad_tracker_pair_free(pair);
  ad_tracker_free(t[0]);
  ad_tracker_free(t[1]);
  ad_image8_free(img[0]);
  ad_image8_free(img[1]);
  ts_free(s);
  printf("%s %s, FA2 at %.2f of its contrast in camera 1%s: %d of %d dim frames TRACKED within "
         "1 px (%d confirmed) from frame %ld; %d confirmed in the run, %d > 1 px off; %d tracked > 3 px off\n",
         motion == AD_MOTION_LIFT ? "lift" : "reach", backward ? "backward" : "forward", level,
         other_hidden ? ", hidden in camera 2" : "", r.dim_good, r.dim_frames, r.dim_confirmed,
         dim_from, r.confirmed, r.confirmed_off, r.tracked_off);
  return r;
}

int main(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (int mo = 0; mo < (quick ? 1 : 2); mo++)
    for (int backward = 0; backward < (quick ? 1 : 2); backward++)
      for (int hidden = 0; hidden < (quick ? 1 : 2); hidden++) {
        AdMotionKind motion = mo == 0 ? AD_MOTION_REACH : AD_MOTION_LIFT;
        double level = (mo + backward) % 2 ? 0.6 : 0.45;
        Score r = run(motion, backward, level, hidden);
        AD_CHECK(r.confirmed_off == 0);
        AD_CHECK(r.tracked_off == 0);
        AD_CHECK(r.dim_frames >= DIM_FRAMES - 2);
        if (hidden) {
          AD_CHECK(r.dim_confirmed == 0);
        } else {
          AD_CHECK(r.dim_good >= 0.5 * r.dim_frames);
          AD_CHECK(r.dim_confirmed >= 0.4 * r.dim_frames);
        }
      }
  return ad_test_finish();
}
