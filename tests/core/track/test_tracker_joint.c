/* test_tracker_joint.c — a segment lost in one camera while the other
 * follows it (tracker_stereo_joint.c), or in both at once
 * (tracker_pair_joint.c), found again together on the rendered scenes
 * of track_scene.h: the arm's 9 markers, 640 × 480, both cameras tracked
 * together (ad_tracker_pair_step, track.h), each marker seeded once per
 * camera at its first (backward: last) fully visible frame, no click
 * after. In camera 1 a grey box covers the whole forearm
 * (FA1–FA3) for occ_frames frames from frame 100, so that all three
 * markers are searching there at once with no mate seen in both views:
 * the 3D re-acquisition of one marker from a mate (tracker_stereo_rigid.c)
 * has nothing to lean on, and the next segment's 2D prediction drifts.
 * Truth: the renderer's projections.
 *
 * Asserted, per motion (reach, lift), direction and occlusion length
 * (12, 30 frames):
 *   - no TRACKED position more than 3 px off, none while hidden, in either
 *     camera (never a confident wrong position);
 *   - camera 1's forearm markers tracked within 1 px in ≥ 90 % of their
 *     visible frames after the box has gone, and each of them TRACKED
 *     again after it.
 * Measured: 95.6–100 % in all 8 runs, each marker back 4–8 frames after
 * the box (23–30 for FA3 where it touches another blob then); without the
 * joint search (tracker_stereo_joint.c) 0 % in the reach (both ways) and
 * the lift backwards with the 30-frame box (the markers never come back).
 * Then the same box over the forearm in BOTH cameras for 30 frames (the
 * segment lost in both views at once, tracker_pair_joint.c), scored in
 * both cameras: ≥ 60 % and two of the three markers back. Measured: reach
 * 67.4 / 67.3 % (forwards / backwards; FA3, touching another blob, is not
 * taken up), lift 93.4 / 95.7 %; without the two views' joint search 0 %
 * in the reach both ways and in the lift backwards.
 * ≈ 25 s CPU: suite slow. ARMDYN_TRACK_QUICK=1: the reach forwards only
 * (the 30-frame boxes; valgrind). */
#include <stdlib.h>

#include "ad_test.h"
#include "armdyn/track.h"
#include "track_eval_pair.h"

#include <stdio.h>

#define OCC_FROM 100

/* Both cameras together (as te_run_pair) with camera 1's forearm scored
 * after the box: visible frames, within 1 px, frames to the first TRACKED
 * one per marker, confident > 3 px off in either camera. */
typedef struct {
  int visible, good, off3, hidden_tracked;
  long back[3];
} JScore;

static JScore run(AdMotionKind motion, int backward, long occ_frames, int both)
{
  JScore js = {0, 0, 0, 0, {-1, -1, -1}};
  TsConfig c = ts_default_config();
  c.motion = motion;
  c.crossing = 0;
  c.n_frames = 200;
  c.occluded = 4; /* FA2: its segment is the forearm (markers 3–5) */
  c.occ_segment = 1;
  c.occ_both = both;
  c.occ_from = backward ? 200 - OCC_FROM - occ_frames : OCC_FROM;
  c.occ_frames = occ_frames;
  TsScene *s = ts_new(&c);
  AD_CHECK(s != NULL);
  if (!s)
    return js;
  size_t n = s->n_markers, nf = c.n_frames;
  AdDltCamera dlt[2];
  for (int k = 0; k < 2; k++)
    ad_vlab_camera_dlt(&s->cam[k], &dlt[k]);
  AdImage8 *img[2] = {ad_image8_new(s->cam[0].width_px, s->cam[0].height_px, 0),
                      ad_image8_new(s->cam[1].width_px, s->cam[1].height_px, 0)};
  AdTrackerOptions o = ad_tracker_options_for_frame(img[0]->width, img[0]->height);
  AdTracker *t[2] = {ad_tracker_new(n, &o), ad_tracker_new(n, &o)};
  AdTrackerPair *pair = ad_tracker_pair_new(t[0], t[1]);
  AD_CHECK(pair != NULL);
  for (int k = 0; k < 2; k++) {
    ad_tracker_set_stereo(t[k], &dlt[k], &dlt[1 - k], NULL);
    ad_tracker_set_clusters(t[k], s->cluster, NULL);
  }
  int seeded[2][TS_MAX_MARKERS] = {{0}}, st[2][TS_MAX_MARKERS];
  double truth[2][2 * TS_MAX_MARKERS];
  AdTrackPoint p[2][TS_MAX_MARKERS];
  long after = 0; /* frames since the box went */
  for (size_t i = 0; pair && i < nf; i++) {
    long f = backward ? (long)(nf - 1 - i) : (long)i;
    int seed_now[2][TS_MAX_MARKERS] = {{0}};
    te_pair_render_seed(s, t, f, img, truth, st, seeded, seed_now);
    const AdImage8 *frame[2] = {img[0], img[1]};
    long idx[2] = {f, f};
    AdTrackPoint *out[2] = {p[0], p[1]};
    AD_CHECK(ad_tracker_pair_step(pair, frame, idx, out, NULL) == AD_OK);
    int gone = f >= c.occ_from + c.occ_frames || f < c.occ_from;
    int past = backward ? f < c.occ_from : f >= c.occ_from + c.occ_frames;
    after += past;
    for (int k = 0; k < 2; k++)
      for (size_t m = 0; m < n; m++) {
        if (seed_now[k][m] || !seeded[k][m])
          continue;
        double e = hypot(p[k][m].u_px - truth[k][2 * m], p[k][m].v_px - truth[k][2 * m + 1]);
        int tracked = p[k][m].state == AD_TRACK_TRACKED;
        if (tracked && !(e <= 3.0)) {
          js.off3++;
          printf("  camera %d frame %ld marker %zu: tracked %.2f px off\n", k + 1, f, m, e);
        }
        js.hidden_tracked += tracked && st[k][m] == TS_HIDDEN;
        if ((k != 0 && !both) || m < 3 || m > 5 || !past || !gone)
          continue;
        if (k == 0 && tracked && js.back[m - 3] < 0)
          js.back[m - 3] = after;
        if (st[k][m] != TS_VISIBLE)
          continue;
        js.visible++;
        js.good += tracked && e <= 1.0;
      }
  }
  ad_tracker_pair_free(pair);
  ad_tracker_free(t[0]);
  ad_tracker_free(t[1]);
  ad_image8_free(img[0]);
  ad_image8_free(img[1]);
  ts_free(s);
  return js;
}

int main(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (int both = 0; both < 2; both++)
    for (int mo = 0; mo < (quick ? 1 : 2); mo++)
      for (int bw = 0; bw < (quick ? 1 : 2); bw++)
        for (int len = both || quick; len < 2; len++) {
          AdMotionKind motion = mo ? AD_MOTION_LIFT : AD_MOTION_REACH;
          long occ = len ? 30 : 12;
          JScore js = run(motion, bw, occ, both);
          printf("%s %s, forearm covered in %s for %ld frames: after it %d of %d visible "
                 "marker-frames within 1 px (%.1f %%), first tracked after %ld, %ld, %ld "
                 "frames; %d tracked > 3 px off, %d while hidden\n",
                 mo ? "lift" : "reach", bw ? "backward" : "forward",
                 both ? "both cameras" : "camera 1", occ, js.good, js.visible,
                 100.0 * js.good / (js.visible > 0 ? js.visible : 1), js.back[0], js.back[1],
                 js.back[2], js.off3, js.hidden_tracked);
          AD_CHECK(js.visible > 100);
          AD_CHECK(js.off3 == 0);
          AD_CHECK(js.hidden_tracked == 0);
          AD_CHECK(js.good >= (both ? 0.60 : 0.90) * js.visible);
          int back = 0;
          for (int k = 0; k < 3; k++)
            back += js.back[k] >= 1;
          AD_CHECK(back >= (both ? 2 : 3));
        }
  return ad_test_finish();
}
