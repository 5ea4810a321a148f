/* test_blob.c — blob detection and snap-to-blob (track.h) against images
 * whose blobs are known: the pixel convention on a block of whole pixels,
 * sub-pixel discs with noise, dark stickers, a marker on skin (also a small
 * ball on the rim of a skin patch the search circle does not hold), two markers
 * touching, a half-hidden marker, the image border, bad input. */
#include "ad_test.h"
#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "armdyn/vlab_render.h"

/* Adds Gaussian noise of sigma grey levels. */
static void add_noise(AdImage8 *img, double sigma, AdRng *rng)
{
  for (size_t i = 0; i < (size_t)img->width * (size_t)img->height; i++) {
    double x = img->pixels[i] + sigma * ad_rng_gauss(rng);
    img->pixels[i] = (unsigned char)(x < 0 ? 0 : x > 255 ? 255 : lround(x));
  }
}

static void test_pixel_convention(void)
{
  /* Columns 4 … 6 and rows 7 … 9 lit: the centre of the middle pixel,
   * (5.5, 8.5), since pixel column i spans u ∈ [i, i + 1). */
  AdImage8 *img = ad_image8_new(20, 20, 30);
  for (int j = 7; j <= 9; j++)
    for (int i = 4; i <= 6; i++)
      img->pixels[j * 20 + i] = 230;
  AdBlobOptions o = ad_blob_default_options();
  AdBlob b;
  int found = 0;
  AD_CHECK(ad_blob_snap(&b, &found, img, 6.0, 8.0, 5.0, &o, NULL) == AD_OK);
  AD_CHECK(found == 1);
  AD_CHECK_ABS(b.u_px, 5.5, 1e-9);
  AD_CHECK_ABS(b.v_px, 8.5, 1e-9);
  AD_CHECK_ABS(b.radius_px, sqrt(9.0 / 3.14159265358979), 1e-6);
  AD_CHECK_ABS(b.background, 30.0, 1e-9);
  /* The first column: a blob at columns 0 … 2 is centred at u = 1.5. */
  memset(img->pixels, 30, 400);
  for (int j = 2; j <= 4; j++)
    for (int i = 0; i <= 2; i++)
      img->pixels[j * 20 + i] = 230;
  AD_CHECK(ad_blob_snap(&b, &found, img, 2.0, 3.0, 5.0, &o, NULL) == AD_OK);
  AD_CHECK(found == 1);
  AD_CHECK_ABS(b.u_px, 1.5, 1e-9);
  AD_CHECK(b.quality <= 0.5); /* cut by the image border */
  ad_image8_free(img);
}

static void test_subpixel_discs(void)
{
  /* A matrix of radii, positions and noise: the centre within 0.1 px with
   * noise (0.03 without), the radius within 10 %. */
  AdRng rng;
  ad_rng_seed(&rng, 3);
  const double radii[] = {1.5, 3.0, 6.0, 12.0};
  const double noise[] = {0.0, 4.0};
  double worst[2] = {0, 0};
  AdBlobOptions o = ad_blob_default_options();
  for (int ri = 0; ri < 4; ri++)
    for (int ni = 0; ni < 2; ni++)
      for (int rep = 0; rep < 10; rep++) {
        AdImage8 *img = ad_image8_new(80, 60, 40);
        double u = 30 + 20 * ad_rng_uniform(&rng), v = 20 + 20 * ad_rng_uniform(&rng);
        ad_vlab_draw_disc(img, u, v, radii[ri], 240);
        add_noise(img, noise[ni], &rng);
        AdBlob b;
        int found = 0;
        AD_CHECK(ad_blob_snap(&b, &found, img, u + 2, v - 2, 6.0, &o, NULL) == AD_OK);
        AD_CHECK_MSG(found == 1, "r %g noise %g", radii[ri], noise[ni]);
        if (found) {
          worst[ni] = fmax(worst[ni], hypot(b.u_px - u, b.v_px - v));
          AD_CHECK_REL(b.radius_px, radii[ri], 0.12, 0.3);
          AD_CHECK_MSG(b.quality >= 0.8, "quality %g for r %g", b.quality, radii[ri]);
        }
        ad_image8_free(img);
      }
  printf("  worst centre error: %.3f px clean, %.3f px with noise 4\n", worst[0], worst[1]);
  AD_CHECK(worst[0] < 0.03);
  AD_CHECK(worst[1] < 0.1);
}

static void test_dark_sticker(void)
{
  AdImage8 *img = ad_image8_new(60, 60, 200);
  ad_vlab_draw_disc(img, 25.3, 31.7, 4.0, 20);
  AdBlobOptions o = ad_blob_default_options();
  AdBlob b;
  int found = 0;
  AD_CHECK(ad_blob_snap(&b, &found, img, 25, 31, 8.0, &o, NULL) == AD_OK);
  AD_CHECK(found == 0); /* not a bright blob */
  o.polarity = AD_BLOB_DARK;
  AD_CHECK(ad_blob_snap(&b, &found, img, 25, 31, 8.0, &o, NULL) == AD_OK);
  AD_CHECK(found == 1);
  AD_CHECK_ABS(b.u_px, 25.3, 0.03);
  AD_CHECK_ABS(b.v_px, 31.7, 0.03);
  AD_CHECK_ABS(b.contrast, 180.0, 2.0);
  AD_CHECK_ABS(b.background, 200.0, 1.0);
  ad_image8_free(img);
}

static void test_marker_on_skin(void)
{
  /* A marker at the edge of a large skin-grey patch that fills most of
   * the window: found, centred on the marker, not on the patch. */
  AdImage8 *img = ad_image8_new(100, 100, 40);
  for (int j = 20; j < 90; j++)
    for (int i = 10; i < 52; i++)
      img->pixels[j * 100 + i] = 150;
  ad_vlab_draw_disc(img, 50.4, 50.2, 4.0, 250);
  AdRng rng;
  ad_rng_seed(&rng, 5);
  add_noise(img, 3.0, &rng);
  AdBlobOptions o = ad_blob_default_options();
  AdBlob b[8];
  size_t n = 0;
  AD_CHECK(ad_blob_find(b, 8, &n, img, 48, 50, 15.0, &o, NULL) == AD_OK);
  AD_CHECK_MSG(n == 1, "%zu blobs", n);
  if (n >= 1) {
    AD_CHECK_ABS(b[0].u_px, 50.4, 0.35);
    AD_CHECK_ABS(b[0].v_px, 50.2, 0.2);
  }
  ad_image8_free(img);
}

static void test_marker_on_skin_edge(void)
{
  /* A small ball on the rim of a round patch of skin (the virtual lab's
   * hand at 640 × 480: balls of 1.3–1.8 px on skin), the search circle
   * (3–6 px) centred on the ball and the patch's middle outside it. At
   * the window's first threshold ball and patch are one round component;
   * measured whole, its centre lay outside the circle and the ball was
   * never returned (the old code, on most of this matrix). Asserted: the
   * ball found within 0.3 px in every case, and never a blob at the
   * patch's middle inside the circle. */
  const double patch_r[] = {9.0, 13.0}, skin[] = {105.0, 135.0}, ball_r[] = {1.3, 1.8};
  const double search[] = {3.0, 6.0};
  AdRng rng;
  ad_rng_seed(&rng, 11);
  AdBlobOptions o = ad_blob_default_options();
  int cases = 0, found_all = 0;
  double worst = 0;
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 2; b++)
      for (int c = 0; c < 2; c++)
        for (int d = 0; d < 2; d++)
          for (int rep = 0; rep < 3; rep++) {
            AdImage8 *img = ad_image8_new(100, 80, 40);
            double pu = 45 + 3 * ad_rng_uniform(&rng), pv = 38 + 3 * ad_rng_uniform(&rng);
            double ang = 2 * 3.14159265358979 * ad_rng_uniform(&rng);
            double bu = pu + (patch_r[a] - 2.0) * cos(ang), bv = pv + (patch_r[a] - 2.0) * sin(ang);
            ad_vlab_draw_disc(img, pu, pv, patch_r[a], (unsigned char)skin[b]);
            ad_vlab_draw_disc(img, bu, bv, ball_r[c], (unsigned char)(skin[b] + 110));
            add_noise(img, 2.0, &rng);
            AdBlob out[8];
            size_t n = 0;
            AD_CHECK(ad_blob_find(out, 8, &n, img, bu + 0.2, bv - 0.2, search[d], &o, NULL) ==
                     AD_OK);
            int got = 0;
            for (size_t k = 0; k < n; k++) {
              double e = hypot(out[k].u_px - bu, out[k].v_px - bv);
              if (e < 0.3)
                got = 1, worst = fmax(worst, e);
              AD_CHECK_MSG(hypot(out[k].u_px - pu, out[k].v_px - pv) > 3.0,
                           "a blob at the patch's middle (patch %g px, skin %g)", patch_r[a],
                           skin[b]);
            }
            cases++;
            found_all += got;
            AD_CHECK_MSG(got, "ball %g px on a %g px patch (skin %g), search %g px: not found "
                         "(%zu blobs)", ball_r[c], patch_r[a], skin[b], search[d], n);
            ad_image8_free(img);
          }
  printf("  ball on the patch's rim found in %d of %d cases, worst %.3f px\n", found_all, cases,
         worst);
}

static void test_touching_markers(void)
{
  /* Two markers 8.6 px apart (radius 4, touching): two blobs, each near
   * its centre; find sorts the best first and snap picks the nearest. */
  AdImage8 *img = ad_image8_new(60, 60, 40);
  ad_vlab_draw_disc(img, 25.0, 30.0, 4.0, 250);
  ad_vlab_draw_disc(img, 33.6, 30.4, 4.0, 220);
  AdBlobOptions o = ad_blob_default_options();
  AdBlob b[4];
  size_t n = 0;
  AD_CHECK(ad_blob_find(b, 4, &n, img, 29, 30, 12.0, &o, NULL) == AD_OK);
  AD_CHECK_MSG(n == 2, "%zu blobs", n);
  if (n == 2) {
    const AdBlob *l = b[0].u_px < b[1].u_px ? &b[0] : &b[1], *r = l == &b[0] ? &b[1] : &b[0];
    AD_CHECK_ABS(l->u_px, 25.0, 0.5);
    AD_CHECK_ABS(r->u_px, 33.6, 0.5);
    AD_CHECK(b[0].quality >= b[1].quality);
  }
  AdBlob s;
  int found = 0;
  AD_CHECK(ad_blob_snap(&s, &found, img, 34, 31, 12.0, &o, NULL) == AD_OK);
  AD_CHECK(found && fabs(s.u_px - 33.6) < 0.5);
  ad_image8_free(img);
}

static void test_half_hidden(void)
{
  /* A marker half covered by a dark edge: its quality falls below 0.5
   * (the tracker's default min_quality) while a whole one is ≥ 0.8. */
  AdImage8 *img = ad_image8_new(60, 60, 40);
  ad_vlab_draw_disc(img, 30.0, 30.0, 5.0, 250);
  for (int j = 0; j < 60; j++)
    for (int i = 30; i < 60; i++)
      img->pixels[j * 60 + i] = 40;
  AdBlobOptions o = ad_blob_default_options();
  AdBlob b;
  int found = 0;
  AD_CHECK(ad_blob_snap(&b, &found, img, 28, 30, 8.0, &o, NULL) == AD_OK);
  AD_CHECK(found == 1);
  if (found) {
    AD_CHECK_MSG(b.quality < 0.5, "quality %g", b.quality);
    AD_CHECK(b.circularity < 0.75);
  }
  ad_image8_free(img);
}

static void test_limits_and_bad_input(void)
{
  AdImage8 *img = ad_image8_new(50, 50, 40);
  ad_vlab_draw_disc(img, 25, 25, 0.5, 250); /* too small: one noisy pixel's worth */
  ad_vlab_draw_disc(img, 10, 10, 30.0, 250); /* too large */
  AdBlobOptions o = ad_blob_default_options();
  size_t n = 99;
  AD_CHECK(ad_blob_find(NULL, 0, &n, img, 25, 25, 10, &o, NULL) == AD_OK);
  AD_CHECK(n == 0);
  AdError err;
  AD_CHECK(ad_blob_find(NULL, 0, &n, img, NAN, 25, 10, &o, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "position") != NULL);
  AD_CHECK(ad_blob_find(NULL, 0, &n, img, 25, 25, 0, &o, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_blob_find(NULL, 0, &n, img, 25, 25, 1e9, &o, &err) == AD_ERR_BAD_INPUT);
  o.min_radius_px = 5, o.max_radius_px = 2;
  AD_CHECK(ad_blob_find(NULL, 0, &n, img, 25, 25, 10, &o, &err) == AD_ERR_BAD_INPUT);
  AdImage8 empty = {0, 0, NULL};
  o = ad_blob_default_options();
  AD_CHECK(ad_blob_find(NULL, 0, &n, &empty, 1, 1, 10, &o, &err) == AD_ERR_BAD_INPUT);
  /* A search far outside the image is fine, and finds nothing. */
  AD_CHECK(ad_blob_find(NULL, 0, &n, img, -200, 25, 10, &o, &err) == AD_OK && n == 0);
  ad_image8_free(img);
}

int main(void)
{
  AD_TEST_RUN(test_pixel_convention);
  AD_TEST_RUN(test_subpixel_discs);
  AD_TEST_RUN(test_dark_sticker);
  AD_TEST_RUN(test_marker_on_skin);
  AD_TEST_RUN(test_marker_on_skin_edge);
  AD_TEST_RUN(test_touching_markers);
  AD_TEST_RUN(test_half_hidden);
  AD_TEST_RUN(test_limits_and_bad_input);
  return ad_test_finish();
}
