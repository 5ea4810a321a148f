/* The virtual lab's cameras, noise and rendered frames: checked against
 * geometry that does not use their code (the look-at target projects to
 * the principal point, the cameras are 90° apart, the lens inverse), the
 * statistics of the noise, and blob centroids measured in the image. */
#include "ad_test.h"
#include "armdyn/image.h"
#include "armdyn/rng.h"
#include "armdyn/vlab_cameras.h"
#include "armdyn/vlab_render.h"

#include <unistd.h>

static void test_rng(void)
{
  AdRng a, b;
  ad_rng_seed(&a, 42);
  ad_rng_seed(&b, 42);
  int same = 1;
  for (int i = 0; i < 100; i++)
    same &= ad_rng_next(&a) == ad_rng_next(&b);
  AD_CHECK(same);
  ad_rng_seed(&b, 43);
  AD_CHECK(ad_rng_next(&a) != ad_rng_next(&b));
  double s = 0, s2 = 0, s4 = 0, umin = 1, umax = 0;
  const int n = 200000;
  for (int i = 0; i < n; i++) {
    double g = ad_rng_gauss(&a);
    s += g;
    s2 += g * g;
    s4 += g * g * g * g;
    double u = ad_rng_uniform(&a);
    umin = fmin(umin, u);
    umax = fmax(umax, u);
  }
  AD_CHECK_ABS(s / n, 0.0, 0.01);        /* 4.5 σ of the mean */
  AD_CHECK_ABS(s2 / n, 1.0, 0.015);
  AD_CHECK_ABS(s4 / n, 3.0, 0.1);        /* a normal's kurtosis */
  AD_CHECK(umin >= 0.0 && umax < 1.0 && umin < 1e-4 && umax > 1 - 1e-4);
}

static void test_cameras(void)
{
  AdVec3 X[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(X, ids, 1.0);
  for (int res = 0; res < 2; res++)
    for (int distorted = 0; distorted < 2; distorted++) {
      AdVlabCamera cam[2];
      for (int c = 0; c < 2; c++) {
        ad_vlab_camera_default(&cam[c], c, (AdVlabResolution)res, distorted);
        /* The target (cube centre) is on the optical axis. */
        double u, v;
        AD_CHECK(ad_vlab_project(&cam[c], ad_v3(0.5, 0.5, 0.5), &u, &v) == 0);
        AD_CHECK_ABS(u, cam[c].cx_px, 1e-9);
        AD_CHECK_ABS(v, cam[c].cy_px, 1e-9);
        /* R is a rotation. */
        AdMat3 I = ad_m3_mul(cam[c].R_cam_ground, ad_m3_transpose(cam[c].R_cam_ground));
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++)
            AD_CHECK_ABS(I.m[i][j], i == j, 1e-12);
        /* The whole cube is in the image with a margin of 5 % of its size. */
        double uv[2 * AD_VLAB_CUBE_POINTS];
        AD_CHECK(ad_vlab_observe(&cam[c], X, AD_VLAB_CUBE_POINTS, 0, NULL, uv) == AD_VLAB_CUBE_POINTS);
        for (int i = 0; i < AD_VLAB_CUBE_POINTS; i++) {
          AD_CHECK(uv[2 * i] > 0.05 * cam[c].width_px && uv[2 * i] < 0.95 * cam[c].width_px);
          AD_CHECK(uv[2 * i + 1] > 0.05 * cam[c].height_px && uv[2 * i + 1] < 0.95 * cam[c].height_px);
          /* Image up is ground up: a higher point is higher in the image
           * (smaller v) than the point below it. */
          if (X[i].z < 0.9) {
            for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++)
              if (X[k].x == X[i].x && X[k].y == X[i].y && X[k].z > X[i].z)
                AD_CHECK(uv[2 * k + 1] < uv[2 * i + 1]);
          }
        }
        /* The lens inverse: undistorting the distorted pixel gives the
         * pinhole pixel of the same camera without lens. */
        AdVlabCamera pin = cam[c];
        pin.k1 = pin.k2 = pin.k3 = pin.p1 = pin.p2 = 0;
        AdDltCamera dlt;
        AD_CHECK(ad_vlab_camera_dlt(&cam[c], &dlt) == AD_OK);
        for (int i = 0; i < AD_VLAB_CUBE_POINTS; i++) {
          double ud, vd, ui, vi, up, vp, ul, vl;
          AD_CHECK(ad_vlab_project(&cam[c], X[i], &ud, &vd) == 0);
          AD_CHECK(ad_vlab_undistort(&cam[c], ud, vd, &ui, &vi) == 0);
          AD_CHECK(ad_vlab_project(&pin, X[i], &up, &vp) == 0);
          AD_CHECK_ABS(ui, up, 1e-8);
          AD_CHECK_ABS(vi, vp, 1e-8);
          /* The true DLT parameters project like the pinhole. */
          AD_CHECK(ad_dlt_project_linear(&dlt, X[i], &ul, &vl) == 0);
          AD_CHECK_ABS(ul, up, 1e-8);
          AD_CHECK_ABS(vl, vp, 1e-8);
          if (distorted && i == 0)
            AD_CHECK(hypot(ud - up, vd - vp) > 0.5); /* the lens does something */
        }
      }
      /* 90° between the two cameras' horizontal viewing directions. */
      AdVec3 z0 = ad_v3(cam[0].R_cam_ground.m[2][0], cam[0].R_cam_ground.m[2][1], 0);
      AdVec3 z1 = ad_v3(cam[1].R_cam_ground.m[2][0], cam[1].R_cam_ground.m[2][1], 0);
      AD_CHECK_ABS(ad_v3_dot(ad_v3_unit(z0), ad_v3_unit(z1)), 0.0, 1e-12);
    }
  AdVlabCamera bad;
  AD_CHECK(ad_vlab_camera_look_at(&bad, 640, 480, 800, 800, ad_v3(0, 0, 5), ad_v3(0, 0, 0),
                                  ad_v3(0, 0, 1)) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_vlab_camera_look_at(&bad, 0, 480, 800, 800, ad_v3(5, 0, 0), ad_v3(0, 0, 0),
                                  ad_v3(0, 0, 1)) == AD_ERR_BAD_INPUT);
}

static void test_noise(void)
{
  AdVlabCamera cam;
  ad_vlab_camera_default(&cam, 0, AD_VLAB_VGA, 1);
  AdRng rng;
  ad_rng_seed(&rng, 11);
  const int n = 20000;
  double s2u = 0, s2v = 0, suv = 0;
  for (int i = 0; i < n; i++) {
    AdVec3 P = ad_v3(ad_rng_uniform(&rng), ad_rng_uniform(&rng), ad_rng_uniform(&rng));
    double uv[2], u, v;
    AD_CHECK(ad_vlab_observe(&cam, &P, 1, 0.7, &rng, uv) == 1);
    AD_CHECK(ad_vlab_project(&cam, P, &u, &v) == 0);
    s2u += (uv[0] - u) * (uv[0] - u);
    s2v += (uv[1] - v) * (uv[1] - v);
    suv += (uv[0] - u) * (uv[1] - v);
  }
  AD_CHECK_REL(sqrt(s2u / n), 0.7, 0.02, 0);
  AD_CHECK_REL(sqrt(s2v / n), 0.7, 0.02, 0);
  AD_CHECK_ABS(suv / n, 0.0, 0.02);
  /* Behind the camera, or outside the image: not seen. */
  double uv[4];
  AdVec3 far[2] = {ad_v3(20, -20, 1), ad_v3(0.5, 0.5, 30)};
  AD_CHECK(ad_vlab_observe(&cam, far, 2, 0.5, &rng, uv) == 0);
  AD_CHECK(isnan(uv[0]) && isnan(uv[3]));
}

/* Intensity centroid of the blob near (u, v), background removed. */
static void centroid(const AdImage8 *img, double u, double v, int half, double *cu, double *cv)
{
  double s = 0, su = 0, sv = 0;
  for (int j = (int)v - half; j <= (int)v + half; j++)
    for (int i = (int)u - half; i <= (int)u + half; i++) {
      double w = img->pixels[j * img->width + i] - (double)AD_VLAB_BACKGROUND;
      s += w;
      su += w * (i + 0.5);
      sv += w * (j + 0.5);
    }
  *cu = su / s;
  *cv = sv / s;
}

static void test_render(void)
{
  AdImage8 *img = ad_image8_new(200, 100, AD_VLAB_BACKGROUND);
  AD_CHECK(img != NULL);
  if (!img)
    return;
  const double pos[3][3] = {{50.3, 40.71, 3.0}, {120.0, 60.5, 2.2}, {160.77, 30.123, 5.5}};
  for (int k = 0; k < 3; k++)
    ad_vlab_draw_disc(img, pos[k][0], pos[k][1], pos[k][2], AD_VLAB_MARKER);
  for (int k = 0; k < 3; k++) {
    double cu, cv;
    centroid(img, pos[k][0], pos[k][1], (int)pos[k][2] + 3, &cu, &cv);
    AD_CHECK_ABS(cu, pos[k][0], 0.05);
    AD_CHECK_ABS(cv, pos[k][1], 0.05);
    /* the centre is saturated, 1 px outside the radius is background */
    AD_CHECK(img->pixels[(int)pos[k][1] * 200 + (int)pos[k][0]] == AD_VLAB_MARKER);
    AD_CHECK(img->pixels[(int)pos[k][1] * 200 + (int)(pos[k][0] + pos[k][2] + 1.5)] == AD_VLAB_BACKGROUND);
  }
  /* A disc's total added intensity is its area × contrast. */
  double sum = 0;
  for (int j = 45; j < 76; j++)
    for (int i = 105; i < 136; i++)
      sum += img->pixels[j * 200 + i] - (double)AD_VLAB_BACKGROUND;
  AD_CHECK_REL(sum, 3.14159265 * 2.2 * 2.2 * (AD_VLAB_MARKER - AD_VLAB_BACKGROUND), 0.03, 0);

  /* Far outside the image, nothing is drawn; a disc larger than the
   * image covers all of it (no int overflow on the way). */
  AdImage8 *small = ad_image8_new(8, 6, AD_VLAB_BACKGROUND);
  AD_CHECK(small != NULL);
  if (small) {
    ad_vlab_draw_disc(small, 1e12, 3, 2, AD_VLAB_MARKER);
    ad_vlab_draw_disc(small, 4, -1e15, 2, AD_VLAB_MARKER);
    int touched = 0;
    for (int i = 0; i < 48; i++)
      touched += small->pixels[i] != AD_VLAB_BACKGROUND;
    AD_CHECK(touched == 0);
    ad_vlab_draw_disc(small, 4, 3, 1e12, AD_VLAB_MARKER);
    int full = 0;
    for (int i = 0; i < 48; i++)
      full += small->pixels[i] == AD_VLAB_MARKER;
    AD_CHECK_MSG(full == 48, "%d of 48 pixels covered", full);
    ad_image8_free(small);
  }

  char path[] = "/tmp/armdyn-pgm-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  AdError err;
  AD_CHECK(ad_pgm_write(path, img, &err) == AD_OK);
  AdImage8 *back = NULL;
  AD_CHECK_MSG(ad_pgm_read(path, &back, &err) == AD_OK, "%s", err.message);
  if (back) {
    AD_CHECK(back->width == 200 && back->height == 100);
    AD_CHECK(memcmp(back->pixels, img->pixels, 200 * 100) == 0);
    ad_image8_free(back);
  }
  FILE *f = fopen(path, "wb");
  fputs("P5\n200 100\n255\nshort", f);
  fclose(f);
  AD_CHECK(ad_pgm_read(path, &back, &err) == AD_ERR_PARSE && strstr(err.message, "truncated"));
  f = fopen(path, "wb");
  fputs("P2\n1 1\n255\n0\n", f);
  fclose(f);
  AD_CHECK(ad_pgm_read(path, &back, &err) == AD_ERR_PARSE && strstr(err.message, "not a binary PGM"));
  /* A size no image of ours has is a bad header, not a memory shortage. */
  f = fopen(path, "wb");
  fputs("P5\n100000 2\n255\n", f);
  fclose(f);
  AD_CHECK_MSG(ad_pgm_read(path, &back, &err) == AD_ERR_PARSE && strstr(err.message, "bad PGM header"),
               "%s", err.message);
  remove(path);
  ad_image8_free(img);

  /* The cube as camera 0 sees it: every control point is a bright blob
   * whose centroid is its projection; the corners of the frame are dark. */
  AdVlabCamera cam;
  ad_vlab_camera_default(&cam, 0, AD_VLAB_VGA, 1);
  img = ad_image8_new(cam.width_px, cam.height_px, AD_VLAB_BACKGROUND);
  ad_vlab_render_cube(img, &cam, 1.0, 0.012);
  AdVec3 X[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(X, ids, 1.0);
  int bright = 0;
  for (int i = 0; i < AD_VLAB_CUBE_POINTS; i++) {
    double u, v;
    ad_vlab_project(&cam, X[i], &u, &v);
    bright += img->pixels[(int)v * img->width + (int)u] >= 200;
  }
  AD_CHECK(bright == AD_VLAB_CUBE_POINTS);
  AD_CHECK(img->pixels[0] == AD_VLAB_BACKGROUND && img->pixels[cam.width_px * cam.height_px - 1] == AD_VLAB_BACKGROUND);
  AdVec3 markers[2] = {ad_v3(0.4, 0.4, 0.8), ad_v3(NAN, 0, 0)};
  AD_CHECK(ad_vlab_render_markers(img, &cam, markers, 2, 0.01) == 1);
  ad_image8_free(img);
}

int main(void)
{
  AD_TEST_RUN(test_rng);
  AD_TEST_RUN(test_cameras);
  AD_TEST_RUN(test_noise);
  AD_TEST_RUN(test_render);
  return ad_test_finish();
}
