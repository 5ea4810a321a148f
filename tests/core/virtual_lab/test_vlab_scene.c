/* The virtual lab's colour scenes (vlab_scene.h, vlab_film.h) before any
 * compression: ball centroids measured in the rendered luma against the
 * camera's projection, still and blurred; occlusion against geometry (a
 * ball between the camera and the arm is seen, one behind the arm or off
 * the image is not); determinism by seed; the clap's onset; the truth
 * file; bad input. */
#include "ad_test.h"

#include <stdlib.h>
#include <unistd.h>

#include "armdyn/forward_kinematics.h"
#include "armdyn/vlab_film.h"
#include "armdyn/vlab_scene.h"

/* Luma-weighted centroid above the 11 × 11 box's border maximum. */
static int centroid(const AdImageRGB *img, double u, double v, double *cu, double *cv)
{
  int i0 = (int)floor(u) - 5, j0 = (int)floor(v) - 5;
  if (i0 < 0 || j0 < 0 || i0 + 10 >= img->width || j0 + 10 >= img->height)
    return 0;
  double y[11][11], edge = 0;
  for (int j = 0; j < 11; j++)
    for (int i = 0; i < 11; i++) {
      const unsigned char *p = img->pixels + 3 * ((size_t)(j0 + j) * img->width + i0 + i);
      y[j][i] = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      if (i == 0 || j == 0 || i == 10 || j == 10)
        edge = fmax(edge, y[j][i]);
    }
  double sw = 0, su = 0, sv = 0;
  for (int j = 0; j < 11; j++)
    for (int i = 0; i < 11; i++)
      if (y[j][i] > edge) {
        sw += y[j][i] - edge;
        su += (y[j][i] - edge) * (i0 + i + 0.5);
        sv += (y[j][i] - edge) * (j0 + j + 0.5);
      }
  if (!(sw > 0))
    return 0;
  *cu = su / sw;
  *cv = sv / sw;
  return 1;
}

/* ARMDYN_TRACK_QUICK=1 (the valgrind lane, where a 640 × 480 render takes
 * seconds): camera 1 undistorted and camera 2 with its lens only, and the
 * occlusion before camera 1 only — the same code paths as every pair. */
static int quick(void) { return getenv("ARMDYN_TRACK_QUICK") != NULL; }

static void test_cube_centroids(void)
{
  for (int c = 0; c < 2; c++)
    for (int distorted = 0; distorted < 2; distorted++) {
      if (quick() && distorted != c)
        continue;
      AdVlabCamera cam;
      ad_vlab_camera_default(&cam, c, AD_VLAB_VGA, distorted);
      AdVlabSceneOptions o = ad_vlab_scene_default_options();
      o.noise_sigma = 0;
      o.plain = 1; /* the workshop's edges under a ball would bias its centroid */
      AdVlabScene *sc = NULL;
      AdError err;
      AD_CHECK(ad_vlab_scene_new(&sc, &cam, &o, &err) == AD_OK);
      AdImageRGB *img = ad_image_rgb_new(640, 480, 0);
      AdVlabSceneFrame fr;
      memset(&fr, 0, sizeof fr);
      AD_CHECK(ad_vlab_scene_render(sc, img, &fr, NULL, &err) == AD_OK);
      AdVlabBallTruth t[AD_VLAB_CUBE_POINTS];
      ad_vlab_scene_cube_truth(sc, t);
      AdVec3 X[AD_VLAB_CUBE_POINTS];
      int ids[AD_VLAB_CUBE_POINTS], n_seen = 0;
      ad_vlab_cube_points(X, ids, 1.0);
      double worst = 0;
      for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++) {
        double u, v, cu, cv;
        AD_CHECK(ad_vlab_project(&cam, X[k], &u, &v) == 0);
        AD_CHECK_ABS(t[k].u_px, u, 1e-9); /* the truth is the lens projection */
        AD_CHECK_ABS(t[k].v_px, v, 1e-9);
        if (t[k].seen < AD_VLAB_VISIBLE_FRACTION)
          continue;
        n_seen++;
        AD_CHECK(centroid(img, u, v, &cu, &cv));
        worst = fmax(worst, hypot(cu - u, cv - v));
      }
      /* Thin rods hide at most a sliver: nearly every ball counts as seen. */
      AD_CHECK_MSG(n_seen >= 22, "camera %d: %d of 26 balls seen", c, n_seen);
      /* The dark rods under each ball's blurred edge pull a little. */
      AD_CHECK_MSG(worst <= 0.15, "camera %d: worst centroid error %.3f px", c, worst);
      /* The same balls alone on the plain room: the centroid is the centre. */
      AdVlabSceneOptions oe = o;
      oe.content = AD_VLAB_SCENE_EMPTY;
      AdVlabScene *se = NULL;
      AD_CHECK(ad_vlab_scene_new(&se, &cam, &oe, &err) == AD_OK);
      double r[AD_VLAB_CUBE_POINTS];
      for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++)
        r[k] = AD_VLAB_CUBE_BALL_M;
      AdVlabSceneFrame fe = {NULL, X, r, AD_VLAB_CUBE_POINTS, NULL, NULL, 1};
      AD_CHECK(ad_vlab_scene_render(se, img, &fe, t, &err) == AD_OK);
      worst = 0;
      for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++) {
        double cu, cv;
        AD_CHECK(t[k].seen > 0.999 && centroid(img, t[k].u_px, t[k].v_px, &cu, &cv));
        worst = fmax(worst, hypot(cu - t[k].u_px, cv - t[k].v_px));
      }
      AD_CHECK_MSG(worst <= 0.03, "camera %d: balls alone, worst centroid error %.3f px", c,
                   worst);
      ad_vlab_scene_free(se);
      ad_image_rgb_free(img);
      ad_vlab_scene_free(sc);
    }
}

/* A ball carried along the direction to the camera from the upper arm's
 * axis: 6 cm in front it is seen whole, 7 cm behind not at all. */
static void test_occlusion(void)
{
  AdVlabSceneOptions o = ad_vlab_scene_default_options();
  o.content = AD_VLAB_SCENE_SUBJECT;
  o.noise_sigma = 0;
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, o.subject.static_angle, sizeof js.angle);
  AdFkResult fk;
  AdError err;
  AD_CHECK(ad_fk_solve(&o.subject.model, &js, &fk, &err) == AD_OK);
  AdVec3 mid = ad_v3_scale(ad_v3_add(fk.point[AD_FK_SHOULDER], fk.point[AD_FK_ELBOW]), 0.5);
  for (int c = 0; c < (quick() ? 1 : 2); c++) {
    AdVlabCamera cam;
    ad_vlab_camera_default(&cam, c, AD_VLAB_VGA, 1);
    AdVec3 to_cam = ad_v3_unit(ad_v3_sub(cam.centre_m, mid));
    AdVec3 balls[4] = {ad_v3_add(mid, ad_v3_scale(to_cam, 0.06)),
                       ad_v3_sub(mid, ad_v3_scale(to_cam, 0.07)),
                       ad_v3(0.5, 40.0, 0.5),                 /* far off the image */
                       ad_v3_add(cam.centre_m, ad_v3_sub(cam.centre_m, mid))}; /* behind */
    double r[4] = {0.01, 0.01, 0.01, 0.01};
    AdVlabScene *sc = NULL;
    AD_CHECK(ad_vlab_scene_new(&sc, &cam, &o, &err) == AD_OK);
    AdImageRGB *img = ad_image_rgb_new(640, 480, 0);
    AdVlabSceneFrame fr = {o.subject.static_angle, balls, r, 4, NULL, NULL, 1};
    AdVlabBallTruth t[4];
    AD_CHECK(ad_vlab_scene_render(sc, img, &fr, t, &err) == AD_OK);
    AD_CHECK_MSG(t[0].seen > 0.999, "camera %d: ball in front seen %.3f", c, t[0].seen);
    AD_CHECK_MSG(t[1].seen < 1e-9, "camera %d: ball behind seen %.3f", c, t[1].seen);
    AD_CHECK(t[2].seen == 0.0);
    AD_CHECK(isnan(t[3].u_px) && t[3].seen == 0.0);
    double cu, cv;
    AD_CHECK(centroid(img, t[0].u_px, t[0].v_px, &cu, &cv));
    /* The skin's shading under the ball's soft edge biases a little. */
    AD_CHECK_MSG(hypot(cu - t[0].u_px, cv - t[0].v_px) < 0.15, "on the skin: %.3f px",
                 hypot(cu - t[0].u_px, cv - t[0].v_px));
    /* The skin (further down the arm) is skin-coloured: red above green above blue, not grey. */
    double sr = 0, sg = 0, sb = 0;
    int n = 0;
    AdVec3 low = ad_v3_add(ad_v3_scale(fk.point[AD_FK_SHOULDER], 0.3),
                           ad_v3_scale(fk.point[AD_FK_ELBOW], 0.7));
    for (int j = -2; j <= 2; j++)
      for (int i = -2; i <= 2; i++) {
        double u, v;
        ad_vlab_project(&cam, low, &u, &v);
        const unsigned char *p = img->pixels + 3 * ((size_t)((int)v + j) * 640 + (int)u + i);
        sr += p[0];
        sg += p[1];
        sb += p[2];
        n++;
      }
    AD_CHECK_MSG(sr > sg * 1.1 && sg > sb * 1.05, "arm colour %.0f %.0f %.0f", sr / n, sg / n,
                 sb / n);
    ad_image_rgb_free(img);
    ad_vlab_scene_free(sc);
  }
}

/* A ball moving 6 px per frame, smeared by half a frame's exposure: its
 * centroid is still its centre. Same seed, same frame; another, not. */
static void test_blur_and_seed(void)
{
  AdVlabCamera cam;
  ad_vlab_camera_default(&cam, 0, AD_VLAB_VGA, 0);
  AdVlabSceneOptions o = ad_vlab_scene_default_options();
  o.content = AD_VLAB_SCENE_EMPTY;
  o.noise_sigma = 0;
  o.shutter = 0.5;
  AdVec3 X = ad_v3(0.5, 0.5, 1.6), step = ad_v3(0.0, 0.03, 0.01);
  AdVec3 prev = ad_v3_sub(X, step), next = ad_v3_add(X, step);
  double r = 0.012;
  AdError err;
  AdVlabScene *sc = NULL;
  AD_CHECK(ad_vlab_scene_new(&sc, &cam, &o, &err) == AD_OK);
  AdImageRGB *a = ad_image_rgb_new(640, 480, 0), *b = ad_image_rgb_new(640, 480, 0);
  AdVlabSceneFrame fr = {NULL, &X, &r, 1, &prev, &next, 1};
  AdVlabBallTruth t;
  AD_CHECK(ad_vlab_scene_render(sc, a, &fr, &t, &err) == AD_OK);
  double cu, cv, pu, pv, nu, nv;
  ad_vlab_project(&cam, prev, &pu, &pv);
  ad_vlab_project(&cam, next, &nu, &nv);
  AD_CHECK(hypot(nu - pu, nv - pv) > 8.0); /* it does move */
  AD_CHECK(centroid(a, t.u_px, t.v_px, &cu, &cv));
  AD_CHECK_MSG(hypot(cu - t.u_px, cv - t.v_px) < 0.1, "blurred: %.3f px",
               hypot(cu - t.u_px, cv - t.v_px));
  ad_vlab_scene_free(sc);
  /* Determinism and the seed, with noise. */
  o.noise_sigma = 2;
  AdVlabScene *s1 = NULL, *s2 = NULL;
  AD_CHECK(ad_vlab_scene_new(&s1, &cam, &o, &err) == AD_OK);
  AD_CHECK(ad_vlab_scene_new(&s2, &cam, &o, &err) == AD_OK);
  AD_CHECK(ad_vlab_scene_render(s1, a, &fr, NULL, &err) == AD_OK);
  AD_CHECK(ad_vlab_scene_render(s2, b, &fr, NULL, &err) == AD_OK);
  AD_CHECK(memcmp(a->pixels, b->pixels, 640 * 480 * 3) == 0);
  fr.noise_seed = 2;
  AD_CHECK(ad_vlab_scene_render(s2, b, &fr, NULL, &err) == AD_OK);
  long differ = 0;
  double sum2 = 0;
  for (size_t k = 0; k < 640 * 480 * 3; k++) {
    int d = (int)a->pixels[k] - (int)b->pixels[k];
    differ += d != 0;
    sum2 += d * d;
  }
  /* Two independent noise draws of sd 2 differ by sd 2 √2. */
  AD_CHECK(differ > 640 * 480);
  AD_CHECK_ABS(sqrt(sum2 / (640 * 480 * 3)), 2.0 * sqrt(2.0), 0.4);
  ad_vlab_scene_free(s1);
  ad_vlab_scene_free(s2);
  ad_image_rgb_free(a);
  ad_image_rgb_free(b);
}

static void test_clap(void)
{
  const double rate = 48000, clap = 0.3;
  size_t n = 48000;
  float *x = malloc(sizeof(float) * n);
  ad_vlab_clap_audio(x, n, rate, clap, 3);
  double before = 0;
  long onset = -1;
  for (size_t k = 0; k < n; k++) {
    if (k < (size_t)(clap * rate))
      before = fmax(before, fabs(x[k]));
    else if (onset < 0 && fabs(x[k]) > 0.1)
      onset = (long)k;
  }
  AD_CHECK_MSG(before < 0.05, "room noise peaks at %.3f before the clap", before);
  AD_CHECK_MSG(onset >= 0 && onset - clap * rate < 0.003 * rate, "onset %ld samples", onset);
  free(x);
}

static void test_truth_file_and_bad_input(void)
{
  AdVlabBallTruth t[4] = {{10.5, 20.25, 1.0}, {30, 40, 0.5}, {NAN, NAN, 0}, {1, 2, 0.96}};
  const char *names[2] = {"UA1", "UA2"};
  char path[] = "/tmp/armdyn-vlab-truth-XXXXXX";
  int fd = mkstemp(path);
  AD_CHECK(fd >= 0);
  close(fd);
  AdError err;
  AD_CHECK(ad_vlab_truth_write_csv(path, t, 2, 2, names, &err) == AD_OK);
  FILE *f = fopen(path, "r");
  char buf[512] = "";
  size_t got = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  buf[got] = 0;
  if (f)
    fclose(f);
  AD_CHECK_MSG(strcmp(buf, "frame,marker,u,v,visible\n0,UA1,10.5000,20.2500,1\n"
                           "0,UA2,30.0000,40.0000,0\n1,UA1,,,0\n1,UA2,1.0000,2.0000,1\n") == 0,
               "%s", buf);
  unlink(path);
  AD_CHECK(ad_vlab_truth_write_csv("/nonexistent/dir/t.csv", t, 2, 2, names, &err) == AD_ERR_IO);
  AD_CHECK(strstr(err.message, "/nonexistent/dir/t.csv") != NULL);

  AdVlabCamera cam;
  ad_vlab_camera_default(&cam, 0, AD_VLAB_VGA, 0);
  AdVlabSceneOptions o = ad_vlab_scene_default_options();
  AdVlabScene *sc = NULL;
  o.noise_sigma = 100;
  AD_CHECK(ad_vlab_scene_new(&sc, &cam, &o, &err) == AD_ERR_BAD_INPUT && !sc);
  o = ad_vlab_scene_default_options();
  o.content = AD_VLAB_SCENE_SUBJECT;
  AD_CHECK(ad_vlab_scene_new(&sc, &cam, &o, &err) == AD_OK);
  AdImageRGB *small = ad_image_rgb_new(320, 240, 0), *img = ad_image_rgb_new(640, 480, 0);
  AdVlabSceneFrame fr;
  memset(&fr, 0, sizeof fr);
  AD_CHECK(ad_vlab_scene_render(sc, small, &fr, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_vlab_scene_render(sc, img, &fr, NULL, &err) == AD_ERR_BAD_INPUT); /* no angles */
  ad_image_rgb_free(small);
  ad_image_rgb_free(img);
  ad_vlab_scene_free(sc);
  /* A timeline where camera 2's clap would come before its first frame. */
  AdVlabFilmOptions fo = ad_vlab_film_default_options();
  fo.clap_frame = 3;
  AdVlabCamera cams[2] = {cam, cam};
  AD_CHECK(ad_vlab_film(AD_VLAB_TAKE_CUBE, NULL, cams, &fo, NULL, NULL, NULL, &err) ==
           AD_ERR_BAD_INPUT);
  fo = ad_vlab_film_default_options();
  AD_CHECK(ad_vlab_film(AD_VLAB_TAKE_STATIC, NULL, cams, &fo, NULL, NULL, NULL, &err) ==
           AD_ERR_BAD_INPUT);
}

int main(void)
{
  AD_TEST_RUN(test_cube_centroids);
  AD_TEST_RUN(test_occlusion);
  AD_TEST_RUN(test_blur_and_seed);
  AD_TEST_RUN(test_clap);
  AD_TEST_RUN(test_truth_file_and_bad_input);
  return ad_test_finish();
}
