/* test-digitiser-snap.c — a click's snap (ad_dig_snap_blob,
 * ad-digitiser-geometry.h) on a grey image the test draws, against the
 * centres it drew:
 *  - a click 0.5 … 2 px off a clean ball (radius 3 and 1.5 px, the demo's
 *    static and hand balls), in 8 directions: moved onto the drawn centre
 *    (within 0.1 px);
 *  - a click 4 … 7 px from a ball, with nothing under it (a hidden marker
 *    beside a neighbour's ball): left where it was put (the old snap took
 *    the nearest clean blob within 12 px: the noisy technician of
 *    bench-digitiser had 10 of 67 clicks moved 2.5 … 7.4 px off, onto a
 *    neighbour's ball);
 *  - a click 1.5 px off a ball on which another marker's point of the
 *    frame already lies (HA1 and HA3 of the demo's dynamic trial, 1.9 px
 *    apart, one blob): left where it was put; a point of another marker
 *    9 px away does not stop the snap;
 *  - two balls 3 px apart (one blob): the first click goes onto the
 *    blob's centre, the second, with the first's point there, stays;
 *  - a ball on lit, noisy skin beside a dark wall (the wall about 30 % of
 *    the search region; the demo's SHO lies beside the arm): every click that snaps, on a 0.3 px grid over the ball,
 *    at the slacks of three zooms, gives the same point to the last bit
 *    (the detection's region, and so its threshold, followed the click:
 *    with the old snap 287 of the 851 clicks gave another point, and the
 *    demo's SHO in camera 2 two points 0.02 px apart);
 *  - a non-finite click, no image: nothing moves.
 */
#include "config.h"

#include "ad-digitiser-geometry.h"
#include "ad_test.h"

#include "armdyn/track.h"

#include <math.h>
#include <stdio.h>

#define W 200
#define H 120
#define SLACK 2.0 /* the window's 2 screen px at a view scale of 1 */

/* The share of pixel (i, j) a disc of radius r covers (4 × 4 samples). */
static double cover(int i, int j, double cu, double cv, double r)
{
  int in = 0;
  for (int s = 0; s < 16; s++)
    in += hypot(i + (s % 4 + 0.5) / 4.0 - cu, j + (s / 4 + 0.5) / 4.0 - cv) <= r;
  return in / 16.0;
}

/* An anti-aliased disc of radius r (4 × 4 samples a pixel), bright on grey. */
static void disc(AdImage8 *img, double cu, double cv, double r)
{
  for (int j = (int)(cv - r - 2); j <= (int)(cv + r + 2); j++)
    for (int i = (int)(cu - r - 2); i <= (int)(cu + r + 2); i++) {
      unsigned char *p = &img->pixels[(size_t)j * W + (size_t)i];
      int g = *p + (int)lround((230 - 40) * cover(i, j, cu, cv, r) * 16) / 16;
      *p = (unsigned char)(g > 255 ? 255 : g);
    }
}

/* Snaps (u, v) with `taken` and returns how far it ended from (tu, tv). */
static double snap_dist(const AdImage8 *img, double u, double v, const double *taken, int n,
                        double tu, double tv, gboolean *moved)
{
  *moved = ad_dig_snap_blob(img, SLACK, taken, n, &u, &v);
  return hypot(u - tu, v - tv);
}

int main(void)
{
  AdImage8 *img = ad_image8_new(W, H, 40);
  static const double ball[4][3] = {
      {40.3, 40.7, 3.0}, {100.2, 30.4, 1.5}, {60.6, 90.2, 3.0}, {150.4, 80.3, 1.5}};
  for (int b = 0; b < 4; b++)
    disc(img, ball[b][0], ball[b][1], ball[b][2]);
  disc(img, 120.0, 95.0, 3.0); /* two balls 3 px apart: one blob */
  disc(img, 123.0, 95.0, 3.0);

  /* Clicks off a clean ball, alone: onto its centre. */
  int n_ok = 0, n = 0;
  double worst = 0;
  for (int b = 0; b < 2; b++)
    for (double off = 0.5; off <= 2.0 + 1e-9; off += 0.5)
      for (int a = 0; a < 8; a++) {
        double u = ball[b][0] + off * cos(a * G_PI / 4), v = ball[b][1] + off * sin(a * G_PI / 4);
        gboolean moved;
        double d = snap_dist(img, u, v, NULL, 0, ball[b][0], ball[b][1], &moved);
        worst = fmax(worst, d);
        n_ok += moved && d <= 0.1;
        n++;
      }
  AD_CHECK_MSG(n_ok == n, "clicks 0.5-2 px off a ball: %d of %d snapped within 0.1 px (worst %.2f)",
               n_ok, n, worst);
  printf("clicks 0.5-2 px off a clean ball: %d of %d onto the drawn centre, worst %.3f px\n", n_ok,
         n, worst);

  /* Nothing under the click, a ball 4-7 px away: the click stays. */
  int stayed = 0;
  n = 0;
  for (double off = 4.0; off <= 7.0 + 1e-9; off += 1.0)
    for (int a = 0; a < 8; a++) {
      double u0 = ball[0][0] + (off + ball[0][2]) * cos(a * G_PI / 4);
      double v0 = ball[0][1] + (off + ball[0][2]) * sin(a * G_PI / 4);
      double u1 = ball[1][0] + (off + ball[1][2]) * cos(a * G_PI / 4);
      double v1 = ball[1][1] + (off + ball[1][2]) * sin(a * G_PI / 4);
      gboolean m0, m1;
      stayed += snap_dist(img, u0, v0, NULL, 0, u0, v0, &m0) == 0 && !m0;
      stayed += snap_dist(img, u1, v1, NULL, 0, u1, v1, &m1) == 0 && !m1;
      n += 2;
    }
  AD_CHECK_MSG(stayed == n, "clicks 4-7 px beyond a ball's edge: %d of %d left where they were",
               stayed, n);
  printf("clicks 4-7 px beyond a ball's edge: %d of %d left in place\n", stayed, n);

  /* A ball another marker's point lies on: the click stays. */
  for (int b = 2; b < 4; b++) {
    double taken[4] = {ball[b][0] + 0.3, ball[b][1] - 0.2, 10.0, 10.0};
    double u = ball[b][0] + 1.5, v = ball[b][1] - 0.4;
    gboolean moved;
    double d = snap_dist(img, u, v, taken, 2, u, v, &moved);
    AD_CHECK_MSG(!moved && d == 0, "ball %d, another marker's point on it: the click moved %.2f px",
                 b, d);
    double far[2] = {ball[b][0] + 9.0, ball[b][1]};
    d = snap_dist(img, u, v, far, 1, ball[b][0], ball[b][1], &moved);
    AD_CHECK_MSG(moved && d <= 0.1, "ball %d, another marker's point 9 px away: %.2f px off", b,
                 d);
  }

  /* Two balls in one blob: the first click onto the blob, the second stays. */
  AdBlob blob;
  int found = 0;
  AdBlobOptions bo = ad_blob_default_options();
  AD_CHECK(ad_blob_snap(&blob, &found, img, 121.5, 95.0, 3.0, &bo, NULL) == AD_OK && found);
  AD_CHECK_MSG(found && fabs(blob.u_px - 121.5) < 0.3,
               "the premise: one blob centred between the balls (%.2f)", blob.u_px);
  double first[2] = {120.2, 95.3};
  gboolean moved;
  double u = first[0], v = first[1];
  AD_CHECK(ad_dig_snap_blob(img, SLACK, NULL, 0, &u, &v) && fabs(u - blob.u_px) < 1e-9);
  double second_u = 123.4, second_v = 94.6;
  double d = snap_dist(img, second_u, second_v, (double[]){u, v}, 1, second_u, second_v, &moved);
  AD_CHECK_MSG(!moved && d == 0, "the second marker of a merged blob moved %.2f px", d);

  /* A ball on noisy skin beside a dark wall: the same point wherever it is
   * clicked, whatever the zoom. */
  AdImage8 *skin = ad_image8_new(W, H, 0);
  guint32 seed = 12345;
  for (int j = 0; j < H; j++)
    for (int i = 0; i < W; i++) {
      seed = seed * 1664525u + 1013904223u;
      /* dark wall left, lit skin right: the wall about 30 % of the search region */
      double g = (i < 80 ? 45 : 115 + 0.8 * (i - 80)) + 0.3 * j +
                 (double)(seed >> 24) / 255.0 * 14.0 - 7.0;
      skin->pixels[(size_t)j * W + (size_t)i] = (unsigned char)CLAMP(g, 0, 255);
    }
  const double sball[3] = {100.37, 60.58, 2.2};
  for (int j = 50; j < 72; j++)
    for (int i = 90; i < 112; i++) {
      unsigned char *p = &skin->pixels[(size_t)j * W + (size_t)i];
      double g = *p + 120 * cover(i, j, sball[0], sball[1], sball[2]);
      *p = (unsigned char)(g > 255 ? 255 : g);
    }
  static const double slacks[3] = {1.0, 2.0, 4.0}; /* zoom 2, 1, 0.5 */
  int n_snapped = 0, n_clicks = 0, n_other = 0;
  double su = NAN, sv = NAN;
  for (int si = 0; si < 3; si++)
    for (int a = -8; a <= 8; a++)
      for (int b = -8; b <= 8; b++) {
        double x = sball[0] + 0.3 * a, y = sball[1] + 0.3 * b;
        if (hypot(x - sball[0], y - sball[1]) > sball[2] + slacks[si] - 0.2)
          continue;
        n_clicks++;
        if (!ad_dig_snap_blob(skin, slacks[si], NULL, 0, &x, &y))
          continue;
        n_snapped++;
        if (isnan(su))
          su = x, sv = y;
        n_other += x != su || y != sv;
      }
  AD_CHECK_MSG(n_snapped == n_clicks, "ball on skin: %d of %d clicks snapped", n_snapped,
               n_clicks);
  AD_CHECK_MSG(n_other == 0, "ball on skin: %d of %d snapped clicks gave another point than "
               "(%.6f, %.6f)", n_other, n_snapped, su, sv);
  AD_CHECK_MSG(hypot(su - sball[0], sv - sball[1]) <= 0.25,
               "ball on skin: snapped %.3f px from the drawn centre",
               hypot(su - sball[0], sv - sball[1]));
  printf("ball on skin: %d of %d clicks snapped, %d onto another point, %.3f px from the drawn "
         "centre\n", n_snapped, n_clicks, n_other, hypot(su - sball[0], sv - sball[1]));
  ad_image8_free(skin);

  /* Bad input. */
  u = NAN, v = 40.7;
  AD_CHECK(!ad_dig_snap_blob(img, SLACK, NULL, 0, &u, &v) && isnan(u));
  u = 40.3;
  AD_CHECK(!ad_dig_snap_blob(NULL, SLACK, NULL, 0, &u, &v) && u == 40.3);
  ad_image8_free(img);
  return ad_test_finish();
}
