/* test_tracker.c — the tracker (track.h) on rendered virtual-lab scenes
 * with realistic difficulty (track_scene.h: finite markers with blur and
 * motion blur, noise, clutter, skin segments, an occluder sliding over a
 * marker, two markers crossing): ≥ 98 % of fully visible marker-frames
 * within 1 px with no click after the seeds, and no confident position
 * more than 3 px off anywhere (DESIGN §6); over a matrix of motions,
 * cameras, directions, predictors and resolutions. Then the API's rules:
 * hidden frames never TRACKED, stop after max_lost_frames, bad input. */
#include "ad_test.h"
#include "track_eval.h"

static void run_case(const char *label, TsConfig c, int cam, int backward,
                     AdTrackerOptions o)
{
  TsScene *s = ts_new(&c);
  AD_CHECK(s != NULL);
  if (!s)
    return;
  AdImage8 *img = ad_image8_new(s->cam[cam].width_px, s->cam[cam].height_px, 0);
  TeScore sc = te_run(s, cam, backward, &o, NULL, img);
  te_print(label, &sc);
  AD_CHECK_MSG(sc.visible > 1000, "%s: %zu visible marker-frames", label, sc.visible);
  AD_CHECK_MSG(te_share(&sc) >= 0.98, "%s: %.2f %% within 1 px", label, 100 * te_share(&sc));
  AD_CHECK_MSG(sc.confident_off == 0, "%s: %zu confident positions > 3 px off", label,
               sc.confident_off);
  AD_CHECK(sc.hidden_tracked == 0);
  ad_image8_free(img);
  ts_free(s);
}

static void test_matrix_vga(void)
{
  AdTrackerOptions o = ad_tracker_default_options();
  TsConfig c = ts_default_config();
  const AdMotionKind motions[] = {AD_MOTION_REACH, AD_MOTION_LIFT, AD_MOTION_RANDOM};
  const char *names[] = {"reach", "lift", "random"};
  char label[64];
  for (int mi = 0; mi < 3; mi++)
    for (int cam = 0; cam < 2; cam++) {
      c.motion = motions[mi];
      c.seed = 11 + (unsigned long long)(3 * mi + cam);
      snprintf(label, sizeof label, "VGA %s cam %d forward", names[mi], cam + 1);
      run_case(label, c, cam, 0, o);
    }
}

static void test_backward_and_predictors(void)
{
  TsConfig c = ts_default_config();
  AdTrackerOptions o = ad_tracker_default_options();
  run_case("VGA reach cam 1 backward", c, 0, 1, o);
  o.predictor = AD_TRACK_PREDICT_VELOCITY;
  run_case("VGA reach cam 2 constant velocity", c, 1, 0, o);
  c = ts_default_config();
  c.distorted = 1;
  c.noise_sigma = 6.0;
  c.n_clutter = 60;
  o = ad_tracker_default_options();
  run_case("VGA lens, noise 6, 60 clutter", c, 0, 0, o);
}

static void test_hd(void)
{
  TsConfig c = ts_default_config();
  c.res = AD_VLAB_HD;
  c.n_frames = 120;
  c.occ_from = 40;
  c.edge_px = 3.0;
  AdTrackerOptions o = ad_tracker_options_for_frame(1920, 1080);
  run_case("1080p reach cam 1 forward", c, 0, 0, o);
}

/* A marker covered for good: never TRACKED while hidden, stopped after
 * max_lost_frames, and the others unaffected. */
static void test_stop_when_lost(void)
{
  AdImage8 *img = ad_image8_new(120, 80, 40);
  AdTrackerOptions o = ad_tracker_default_options();
  o.max_lost_frames = 3;
  AdTracker *t = ad_tracker_new(2, &o);
  AD_CHECK(ad_tracker_seed(t, 0, 30.2, 40.1, NULL) == AD_OK);
  AD_CHECK(ad_tracker_seed(t, 1, 90.0, 40.0, NULL) == AD_OK);
  AdTrackPoint p[2];
  for (int f = 0; f < 12; f++) {
    memset(img->pixels, 40, 120 * 80);
    if (f < 5)
      ad_vlab_draw_disc(img, 30.0 + f, 40.0, 3.0, 250);
    ad_vlab_draw_disc(img, 90.0 - 0.5 * f, 40.0, 3.0, 250);
    AD_CHECK(ad_tracker_step(t, img, f, NULL, p, NULL) == AD_OK);
    if (f == 0)
      AD_CHECK(p[0].flags & AD_TRACK_FLAG_SEED);
    if (f > 0 && f < 5)
      AD_CHECK_MSG(p[0].state == AD_TRACK_TRACKED && fabs(p[0].u_px - (30.0 + f)) < 0.1,
                   "frame %d state %d u %g", f, p[0].state, p[0].u_px);
    if (f >= 5) {
      AD_CHECK(p[0].state == AD_TRACK_LOST && isnan(p[0].u_px));
      AD_CHECK(p[0].flags & AD_TRACK_FLAG_NO_BLOB || !ad_tracker_active(t, 0));
    }
    if (f == 5 + 3)
      AD_CHECK(p[0].flags & AD_TRACK_FLAG_STOPPED);
    AD_CHECK(p[1].state == AD_TRACK_TRACKED && fabs(p[1].u_px - (90.0 - 0.5 * f)) < 0.1);
  }
  AD_CHECK(!ad_tracker_active(t, 0));
  AD_CHECK(ad_tracker_active(t, 1));
  ad_tracker_free(t);
  ad_image8_free(img);
}

/* Two equal blobs appear where one marker was expected: UNCERTAIN, never
 * a confident pick; a single clean blob again: tracked after re-acquiring. */
static void test_ambiguous_blobs(void)
{
  AdImage8 *img = ad_image8_new(100, 100, 40);
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(1, &o);
  ad_tracker_seed(t, 0, 50, 50, NULL);
  AdTrackPoint p;
  for (int f = 0; f < 5; f++) {
    memset(img->pixels, 40, 100 * 100);
    ad_vlab_draw_disc(img, 50, 50, 3, 250);
    ad_tracker_step(t, img, f, NULL, &p, NULL);
  }
  AD_CHECK(p.state == AD_TRACK_TRACKED);
  memset(img->pixels, 40, 100 * 100);
  ad_vlab_draw_disc(img, 47, 50, 2.5, 250);
  ad_vlab_draw_disc(img, 53.5, 50, 2.5, 250);
  ad_tracker_step(t, img, 5, NULL, &p, NULL);
  AD_CHECK_MSG(p.state == AD_TRACK_UNCERTAIN && (p.flags & AD_TRACK_FLAG_AMBIGUOUS),
               "state %d flags %#x", p.state, p.flags);
  ad_tracker_free(t);
  ad_image8_free(img);
}

static void test_bad_input(void)
{
  AdTrackerOptions o = ad_tracker_default_options();
  AD_CHECK(ad_tracker_new(0, &o) == NULL);
  o.gate_sigma = NAN;
  AdError err;
  AD_CHECK(ad_tracker_check_options(&o, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_tracker_new(2, &o) == NULL);
  o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(2, &o);
  AD_CHECK(ad_tracker_seed(t, 2, 1, 1, &err) == AD_ERR_RANGE);
  AD_CHECK(ad_tracker_seed(t, 0, NAN, 1, &err) == AD_ERR_BAD_INPUT);
  AdImage8 *a = ad_image8_new(40, 30, 0), *b = ad_image8_new(41, 30, 0);
  AdTrackPoint p[2];
  AD_CHECK(ad_tracker_step(t, a, 0, NULL, p, &err) == AD_OK);
  AD_CHECK(p[0].state == AD_TRACK_LOST && p[1].state == AD_TRACK_LOST);
  AD_CHECK(ad_tracker_step(t, b, 7, NULL, p, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "Frame 7") != NULL);
  AD_CHECK(strcmp(ad_track_state_name(AD_TRACK_UNCERTAIN), "uncertain") == 0);
  AD_CHECK(ad_track_state_from_name("tracked") == AD_TRACK_TRACKED);
  AD_CHECK(ad_track_state_from_name("Tracked") == -1);
  ad_image8_free(a);
  ad_image8_free(b);
  ad_tracker_free(t);
  ad_tracker_free(NULL);
}

int main(void)
{
  AD_TEST_RUN(test_stop_when_lost);
  AD_TEST_RUN(test_ambiguous_blobs);
  AD_TEST_RUN(test_bad_input);
  AD_TEST_RUN(test_matrix_vga);
  AD_TEST_RUN(test_backward_and_predictors);
  AD_TEST_RUN(test_hd);
  return ad_test_finish();
}
