/* test_blob_fit.c — ad_blob_fit_parts (core/src/track/blob_fit.c) on
 * merged markers: two or three discs 2–6 px apart, drawn here by 8 × 8
 * supersampling and a separable Gaussian blur (not the fit's erfc edge
 * model), on a sloping background with Gaussian noise, 8-bit. The truth
 * is the discs' drawn centres; each marker's known radius is what
 * ad_blob_find measures on the same marker drawn alone (what the tracker
 * knows from its clean frames); the guesses are the truth moved by up to
 * 1 px (a prediction). Asserted: every fitted centre within 0.3 px of the
 * truth (0.4 px for radius-2 discs 2 px apart under noise 6) over the matrix (separation × radius × blur × noise × direction),
 * where the merged blob's centroid (ad_blob_find) is ≥ 0.8 px off for at
 * least one of the markers; a single disc fitted as two gives a low
 * quality or a near-zero part; bad input is refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "track_discs.h"

#define W 48
#define H 48

static int failures;

static void check(int ok, const char *what)
{
  if (!ok) {
    failures++;
    printf("FAIL: %s\n", what);
  }
}

/* Draws n discs (centres uv, radius r, amplitude amp) blurred by blur px
 * on 50 + 0.8 u − 0.5 v grey levels, with noise. */
static void draw(unsigned char *px, size_t n, const double *uv, const double *r, double amp,
                 double blur, double noise, AdRng *rng)
{
  TdScene sc = {W, H, 50, 0.8, -0.5, amp, blur, noise, 0};
  td_draw(px, &sc, n, uv, r, rng);
}

/* The radius ad_blob_find gives marker k drawn alone. */
static double known_radius(const double *uv, double r, double amp, double blur, AdRng *rng)
{
  unsigned char px[W * H];
  draw(px, 1, uv, &r, amp, blur, 0.0, rng);
  AdImage8 img = {W, H, px};
  AdBlob b;
  size_t nf = 0;
  AdBlobOptions o = ad_blob_default_options();
  if (ad_blob_find(&b, 1, &nf, &img, uv[0], uv[1], 4, &o, NULL) != AD_OK || nf < 1)
    return NAN;
  return b.radius_px;
}

int main(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 20261216);
  const double seps[] = {2.0, 2.5, 3.0, 4.0, 5.0, 6.0};
  const double radii[] = {1.3, 1.6, 2.0};
  const double blurs[] = {0.5, 0.8};
  const double noises[] = {0.0, 3.0, 6.0};
  int cases = 0, pulled = 0;
  double worst = 0;
  for (size_t is = 0; is < sizeof seps / sizeof *seps; is++)
    for (size_t ir = 0; ir < sizeof radii / sizeof *radii; ir++)
      for (size_t ib = 0; ib < 2; ib++)
        for (size_t in = 0; in < 3; in++)
          for (int rep = 0; rep < 3; rep++) {
            double a = 2 * 3.14159265358979 * ad_rng_uniform(&rng);
            double cu = 24 + ad_rng_uniform(&rng), cv = 24 + ad_rng_uniform(&rng);
            double d = seps[is];
            double uv[4] = {cu - 0.5 * d * cos(a), cv - 0.5 * d * sin(a),
                            cu + 0.5 * d * cos(a), cv + 0.5 * d * sin(a)};
            /* The second marker a little smaller, as the hand's balls in depth. */
            double r[2] = {radii[ir], 0.9 * radii[ir]};
            double amp = 150;
            AdBlobPart parts[2];
            for (int k = 0; k < 2; k++) {
              parts[k].radius_px = known_radius(uv + 2 * k, r[k], amp, blurs[ib], &rng);
              parts[k].u_px = uv[2 * k] + ad_rng_uniform(&rng) * 2 - 1;
              parts[k].v_px = uv[2 * k + 1] + ad_rng_uniform(&rng) * 2 - 1;
            }
            unsigned char px[W * H];
            draw(px, 2, uv, r, amp, blurs[ib], noises[in], &rng);
            AdImage8 img = {W, H, px};
            AdBlob b;
            size_t nf = 0;
            AdBlobOptions o = ad_blob_default_options();
            if (ad_blob_find(&b, 1, &nf, &img, cu, cv, 3, &o, NULL) == AD_OK && nf >= 1) {
              double e0 = hypot(b.u_px - uv[0], b.v_px - uv[1]);
              double e1 = hypot(b.u_px - uv[2], b.v_px - uv[3]);
              pulled += fmax(e0, e1) >= 0.8;
            } else {
              pulled++;
            }
            double q = 0;
            AdStatus st = ad_blob_fit_parts(parts, 2, &q, &img, AD_BLOB_BRIGHT, NULL);
            double e = 0;
            for (int k = 0; k < 2; k++)
              e = fmax(e, hypot(parts[k].u_px - uv[2 * k], parts[k].v_px - uv[2 * k + 1]));
            worst = fmax(worst, e);
            cases++;
            /* 0.3 px; 0.4 px where the discs overlap most (2 px apart,
             * radius 2) under the strongest noise (measured 0.33 there). */
            double tol = d < 2.5 && radii[ir] >= 2.0 && noises[in] > 3 ? 0.4 : 0.3;
            if (st != AD_OK || !(e <= tol) || q < 0.8) {
              char msg[200];
              snprintf(msg, sizeof msg,
                       "pair %.1f px apart, r %.1f, blur %.1f, noise %.0f: error %.2f px, "
                       "quality %.2f, status %d",
                       d, radii[ir], blurs[ib], noises[in], e, q, (int)st);
              check(0, msg);
            }
          }
  printf("pairs: %d cases, worst centre error %.3f px; merged centroid >= 0.8 px off in %d\n",
         cases, worst, pulled);
  check(pulled == cases, "the merged blob's centroid is off for every pair");

  /* Three markers in a triangle 3–6 px apart (the hand). */
  double worst3 = 0;
  for (int rep = 0; rep < 24; rep++) {
    double s = 3 + 3 * ad_rng_uniform(&rng), a = 6.283 * ad_rng_uniform(&rng);
    double uv[6], r[3] = {1.6, 1.4, 1.5};
    for (int k = 0; k < 3; k++)
      uv[2 * k] = 24 + s / sqrt(3) * cos(a + 2.0944 * k),
      uv[2 * k + 1] = 24 + s / sqrt(3) * sin(a + 2.0944 * k);
    AdBlobPart parts[3];
    for (int k = 0; k < 3; k++) {
      parts[k].radius_px = known_radius(uv + 2 * k, r[k], 140, 0.6, &rng);
      parts[k].u_px = uv[2 * k] + ad_rng_uniform(&rng) - 0.5;
      parts[k].v_px = uv[2 * k + 1] + ad_rng_uniform(&rng) - 0.5;
    }
    unsigned char px[W * H];
    draw(px, 3, uv, r, 140, 0.6, 3.0, &rng);
    AdImage8 img = {W, H, px};
    double q = 0;
    AdStatus st = ad_blob_fit_parts(parts, 3, &q, &img, AD_BLOB_BRIGHT, NULL);
    double e = 0;
    for (int k = 0; k < 3; k++)
      e = fmax(e, hypot(parts[k].u_px - uv[2 * k], parts[k].v_px - uv[2 * k + 1]));
    worst3 = fmax(worst3, e);
    if (st != AD_OK || !(e <= 0.3) || q < 0.8) {
      char msg[160];
      snprintf(msg, sizeof msg, "triangle %.1f px: error %.2f px, quality %.2f", s, e, q);
      check(0, msg);
    }
  }
  printf("triangles: worst centre error %.3f px\n", worst3);

  /* One disc fitted as two: not two good markers. */
  int lone_bad = 0;
  for (int rep = 0; rep < 12; rep++) {
    double uv[2] = {24.3, 23.7}, r = 1.6;
    unsigned char px[W * H];
    draw(px, 1, uv, &r, 150, 0.6, 3.0, &rng);
    AdImage8 img = {W, H, px};
    double rk = known_radius(uv, r, 150, 0.6, &rng);
    AdBlobPart parts[2] = {{uv[0] - 1.5, uv[1], rk, 0}, {uv[0] + 1.5, uv[1] + 0.5, rk, 0}};
    double q = 0;
    AdStatus st = ad_blob_fit_parts(parts, 2, &q, &img, AD_BLOB_BRIGHT, NULL);
    double amin = fmin(parts[0].amplitude, parts[1].amplitude);
    double amax = fmax(parts[0].amplitude, parts[1].amplitude);
    double sep = hypot(parts[0].u_px - parts[1].u_px, parts[0].v_px - parts[1].v_px);
    lone_bad += st != AD_OK || q < 0.8 || amin < 0.5 * amax || sep < 1.0;
  }
  check(lone_bad == 12, "a lone disc does not fit as two separate markers of equal contrast");

  /* Bad input. */
  unsigned char px[W * H] = {0};
  AdImage8 img = {W, H, px};
  AdBlobPart bad[2] = {{NAN, 1, 1.5, 0}, {3, 3, 1.5, 0}};
  check(ad_blob_fit_parts(bad, 2, NULL, &img, AD_BLOB_BRIGHT, NULL) == AD_ERR_BAD_INPUT,
        "a NaN guess is refused");
  AdBlobPart far[1] = {{-50, -50, 1.5, 0}};
  check(ad_blob_fit_parts(far, 1, NULL, &img, AD_BLOB_BRIGHT, NULL) == AD_ERR_BAD_INPUT,
        "a blob outside the image is refused");
  check(ad_blob_fit_parts(bad, 4, NULL, &img, AD_BLOB_BRIGHT, NULL) == AD_ERR_BAD_INPUT,
        "four parts are refused");
  printf("%d failures\n", failures);
  return failures ? 1 : 0;
}
