/* test_tracker_pair.c — both cameras tracked together from their own
 * images (ad_tracker_pair_step, track.h) on the rendered scenes of
 * track_scene.h: the arm's 9 markers, 640 × 480, an occluder sliding over
 * FA2 in camera 1 for 16 frames (so that the forearm's cluster loses it
 * there, and camera 1's figure alone is ≈ 80 % in the reach), 240 frames,
 * each marker seeded once
 * per camera at its first (backward: last) fully visible frame, no click
 * after. Truth: the renderer's projections.
 *
 * Asserted, per direction (forwards, backwards) and per motion (reach,
 * lift):
 *   - no TRACKED position more than 3 px off, none while hidden, in
 *     either camera (never a confident wrong position);
 *   - neither camera worse than tracked alone (0.5 point of slack);
 *   - camera 1 ≥ 98 % within 1 px with no click (the DESIGN goal; the
 *     lift forwards ≥ 85 %) and ≥ 5 points above camera 1 alone, which
 *     stays below 95 %: the markers lost behind the occluder or in a fast
 *     swing come back through camera 2's rays and their cluster's learnt 3D
 *     distances.
 * Bad use: a pair of one tracker with itself, or of trackers of different
 * marker counts, is refused (NULL). ARMDYN_TRACK_QUICK=1: the reach
 * forwards only (valgrind). */
#include <stdlib.h>

#include "ad_test.h"
#include "track_eval_pair.h"

static void run(AdMotionKind motion, int backward)
{
  TsConfig c = ts_default_config();
  c.motion = motion;
  c.crossing = 0;
  c.n_frames = 240;
  TsScene *s = ts_new(&c);
  AD_CHECK(s != NULL);
  if (!s)
    return;
  AdDltCamera dlt[2];
  for (int k = 0; k < 2; k++)
    ad_vlab_camera_dlt(&s->cam[k], &dlt[k]);
  AdImage8 *img[2] = {ad_image8_new(s->cam[0].width_px, s->cam[0].height_px, 0),
                      ad_image8_new(s->cam[1].width_px, s->cam[1].height_px, 0)};
  AdTrackerOptions o = ad_tracker_options_for_frame(img[0]->width, img[0]->height);
  TeScore alone[2], pair[2];
  for (int k = 0; k < 2; k++)
    alone[k] = te_run(s, k, backward, &o, NULL, 0, img[k]);
  te_run_pair(pair, s, backward, &o, dlt, img);
  const char *name = motion == AD_MOTION_LIFT ? "lift" : "reach";
  for (int k = 0; k < 2; k++) {
    printf("%s %s camera %d: together %.2f %% within 1 px, alone %.2f %%\n", name,
           backward ? "backward" : "forward", k + 1, 100 * te_share(&pair[k]),
           100 * te_share(&alone[k]));
    te_print("  together", &pair[k]);
    AD_CHECK(pair[k].visible > 500);
    AD_CHECK(pair[k].confident_off == 0);
    AD_CHECK(pair[k].hidden_tracked == 0);
    AD_CHECK(te_share(&pair[k]) >= te_share(&alone[k]) - 0.005);
  }
  /* Measured: reach 79.8 → 100 %, 93.0 → 100 % (forwards, backwards),
   * lift 74.5 → 88.2 %, 84.5 → 100 %. Camera 1 alone backwards in the
   * reach was 79.5 % until the merge stage split a marker that had coasted
   * (tracker_merge.c). */
  int lift_fwd = motion == AD_MOTION_LIFT && !backward;
  AD_CHECK(te_share(&alone[0]) < 0.95);
  AD_CHECK(te_share(&pair[0]) >= te_share(&alone[0]) + 0.05);
  AD_CHECK(te_share(&pair[0]) >= (lift_fwd ? 0.85 : 0.98));
  ad_image8_free(img[0]);
  ad_image8_free(img[1]);
  ts_free(s);
}

int main(void)
{
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *a = ad_tracker_new(3, &o), *b = ad_tracker_new(4, &o);
  AD_CHECK(ad_tracker_pair_new(a, a) == NULL);
  AD_CHECK(ad_tracker_pair_new(a, b) == NULL);
  AD_CHECK(ad_tracker_pair_new(a, NULL) == NULL);
  ad_tracker_free(a);
  ad_tracker_free(b);
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (int m = 0; m < (quick ? 1 : 2); m++)
    for (int backward = 0; backward < (quick ? 1 : 2); backward++)
      run(m == 0 ? AD_MOTION_REACH : AD_MOTION_LIFT, backward);
  return ad_test_finish();
}
