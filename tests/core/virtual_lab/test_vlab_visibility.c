/* Which markers the two default cameras see (vlab_trial.h, vlab_scene.h):
 * in the dynamic trials (lift, reach) every dynamic marker is fully seen
 * (the truth files' `visible`, ≥ 95 % of its disc) in BOTH cameras in most
 * frames, and in the static trial's frame the nine dynamic markers and the
 * lateral static markers (SHO, ELL, WRR, MC2) are fully seen in both.
 * Matrix: lenses without and with distortion; the lift and the reach.
 *
 * Floors: dynamic, every marker in ≥ 60 % of the frames in both cameras
 * (measured at the time of writing, 2 s at 60 Hz, every 4th frame: least
 * FA1 0.77 in the reach, UA2 0.63 in the lift with distortion, the hand's
 * 0.93–1.00; before the hand cluster moved to the back of the hand, HA2
 * and HA3 were seen by both cameras in 5 % of the lift). Not asserted, for
 * it is not so: the medial ELM, WRU, MC5 of the static trial (arm hanging)
 * show camera 2 3–47 % of their disc — see the README. */
#include "ad_test.h"

#include <stdlib.h>

#include "armdyn/motions.h"
#include "armdyn/vlab_film.h"
#include "armdyn/vlab_scene.h"

#define N_FRAMES 120 /* 2 s at 60 Hz */
#define STEP 4       /* every 4th frame of the dynamic trials */

/* Renders the balls pts[n] of roles role0 … role0 + n − 1 posed at angle
 * through both cameras; seen[c][k] receives their seen fractions. */
static void render_pair(AdVlabScene *sc[2], AdImageRGB *img, const double *angle,
                        const AdVec3 *pts, int role0, int n, double seen[2][AD_MK_N_ROLES])
{
  double r[AD_MK_N_ROLES];
  for (int k = 0; k < n; k++)
    r[k] = ad_vlab_marker_radius(role0 + k);
  AdVlabSceneFrame fr = {angle, pts, r, (size_t)n, NULL, NULL, 1};
  for (int c = 0; c < 2; c++) {
    AdVlabBallTruth t[AD_MK_N_ROLES];
    AdError err;
    AD_CHECK(ad_vlab_scene_render(sc[c], img, &fr, t, &err) == AD_OK);
    for (int k = 0; k < n; k++)
      seen[c][k] = t[k].seen;
  }
}

static void test_visibility(int distorted)
{
  AdVlabSceneOptions o = ad_vlab_scene_default_options();
  o.content = AD_VLAB_SCENE_SUBJECT;
  o.plain = 1; /* the workshop hides no marker; the plain room is faster */
  o.noise_sigma = 0;
  ad_vlab_subject_default(&o.subject, ad_v3(0.3, 0.5, 0.9));
  AdVlabScene *sc[2] = {NULL, NULL};
  AdError err;
  for (int c = 0; c < 2; c++) {
    AdVlabCamera cam;
    ad_vlab_camera_default(&cam, c, AD_VLAB_VGA, distorted);
    AD_CHECK(ad_vlab_scene_new(&sc[c], &cam, &o, &err) == AD_OK);
  }
  AdImageRGB *img = ad_image_rgb_new(640, 480, 0);
  AD_CHECK(img != NULL);

  /* The static trial's posture. */
  AdVec3 m16[AD_MK_N_ROLES];
  AD_CHECK(ad_vlab_markers(m16, &o.subject, o.subject.static_angle, &err) == AD_OK);
  double seen[2][AD_MK_N_ROLES];
  render_pair(sc, img, o.subject.static_angle, m16, 0, AD_MK_N_ROLES, seen);
  AdProtocol names = ad_protocol_default();
  for (int k = 0; k < AD_MK_N_ROLES; k++) {
    int lateral = k == AD_MK_SHOULDER || k == AD_MK_ELBOW_LAT || k == AD_MK_WRIST_RAD ||
                  k == AD_MK_HAND_RAD;
    if (lateral || k >= AD_MK_DYNAMIC)
      AD_CHECK_MSG(fmin(seen[0][k], seen[1][k]) >= AD_VLAB_VISIBLE_FRACTION,
                   "distortion %d, static %s: %.0f %% and %.0f %% of its disc seen", distorted,
                   names.name[k], 100 * seen[0][k], 100 * seen[1][k]);
    printf("static %s %.2f/%.2f%s", names.name[k], seen[0][k], seen[1][k],
           k == AD_MK_N_ROLES - 1 ? "\n" : ", ");
  }

  /* The dynamic trials. */
  for (int m = 0; m < 2; m++) {
    AdMotion motion;
    double dur = (double)N_FRAMES / 60.0;
    AdStatus st = m == 0 ? ad_motion_lift(&motion, o.subject.model.alpha, dur, &err)
                         : ad_motion_reach(&motion, &o.subject.model,
                                           ad_v3_add(o.subject.model.shoulder_centre,
                                                     ad_v3(0.40, 0.05, -0.12)),
                                           dur, &err);
    AD_CHECK(st == AD_OK);
    AdVlabTrial *t = NULL;
    AD_CHECK(ad_vlab_trial_new(&t, &o.subject, &motion, 60.0, N_FRAMES, 1, &err) == AD_OK);
    if (!t)
      continue;
    int both[9] = {0}, n = 0;
    for (size_t f = 0; f < N_FRAMES; f += STEP, n++) {
      render_pair(sc, img, t->angle + f * AD_N_JOINT_ANGLES, t->markers + f * 9, AD_MK_DYNAMIC,
                  9, seen);
      for (int k = 0; k < 9; k++)
        both[k] += seen[0][k] >= AD_VLAB_VISIBLE_FRACTION && seen[1][k] >= AD_VLAB_VISIBLE_FRACTION;
    }
    for (int k = 0; k < 9; k++) {
      double share = (double)both[k] / n;
      AD_CHECK_MSG(share >= 0.60, "distortion %d, %s: %s seen by both cameras in %.2f of the frames",
                   distorted, m == 0 ? "lift" : "reach", names.name[AD_MK_DYNAMIC + k], share);
      printf("%s %s %.2f%s", m == 0 ? "lift" : "reach", names.name[AD_MK_DYNAMIC + k], share,
             k == 8 ? "\n" : ", ");
    }
    ad_vlab_trial_free(t);
  }
  ad_image_rgb_free(img);
  for (int c = 0; c < 2; c++)
    ad_vlab_scene_free(sc[c]);
}

static void test_undistorted(void)
{
  test_visibility(0);
}

static void test_distorted(void)
{
  test_visibility(1);
}

int main(void)
{
  AD_TEST_RUN(test_undistorted);
  AD_TEST_RUN(test_distorted);
  return ad_test_finish();
}
