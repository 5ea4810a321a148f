/* test_tracker_alone.c — one camera tracked alone (no stereo) gives no
 * confident position on a blob two markers share (tracker_alone.c, and the
 * cluster's settle in tracker_rigid.c). Drawn here (4 × 4 supersampled
 * discs, 1 grey level of noise): the hand's cluster in one view, A (HA1)
 * and C (HA2) still and bright, B (HA3) dimmer, moving towards A and
 * passing behind it (A in front), all three seeded at frame 0 and tracked
 * together with their cluster. Truth: the centres drawn.
 *  - Merging (B's path through A's centre ± 0.8 px; B 0.5–0.9 px a frame,
 *    dim or half as bright as A): asserted, no TRACKED position more than
 *    0.75 px from its marker's centre (measured: 0.19 px). The old code
 *    tracked A on the merged blob's centroid, pulled up to 1.18 px towards
 *    B (10 of the 12 runs fail); with the rule on the outcome only (not on
 *    the match, so that A's filter followed the merged blob) 5 of 12.
 *  - Apart (B passing 9 px below A): every frame of all three TRACKED
 *    within 0.3 px (the rule stops nothing that does not touch).
 *  - Two markers crossing with no cluster (test_tracker_merge.c's matrix
 *    keeps its split centres TRACKED; here one case, the split exempt).
 * ARMDYN_TRACK_QUICK=1 (valgrind): 2 merging runs, 1 apart. */
#include "ad_test.h"

#include "armdyn/rng.h"
#include "armdyn/track.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 160
#define H 120
#define NF 50
#define NM 3
#define R 3.0

static void centre(int k, int f, double speed, double dv, double *u, double *v)
{
  if (k == 0)
    *u = 70.3, *v = 60.6;
  else if (k == 2)
    *u = 72.1, *v = 45.2;
  else
    *u = 85.2 - speed * f, *v = 60.4 + dv;
}

static double cover(int i, int j, double u, double v)
{
  if (fabs(i + 0.5 - u) > R + 1 || fabs(j + 0.5 - v) > R + 1)
    return 0.0;
  int in = 0;
  for (int sy = 0; sy < 4; sy++)
    for (int sx = 0; sx < 4; sx++)
      in += hypot(i + (sx + 0.5) / 4 - u, j + (sy + 0.5) / 4 - v) <= R;
  return in / 16.0;
}

static void draw(AdImage8 *img, int f, double speed, double dv, double b_level, AdRng *rng)
{
  double c[NM][2];
  for (int k = 0; k < NM; k++)
    centre(k, f, speed, dv, &c[k][0], &c[k][1]);
  for (int j = 0; j < H; j++)
    for (int i = 0; i < W; i++) {
      double ca = cover(i, j, c[0][0], c[0][1]), cb = cover(i, j, c[1][0], c[1][1]);
      double g = 40 + 190 * ca + b_level * cb * (1 - ca) + 190 * cover(i, j, c[2][0], c[2][1]) +
                 ad_rng_gauss(rng);
      img->pixels[j * W + i] = (unsigned char)(g < 0 ? 0 : g > 255 ? 255 : lround(g));
    }
}

/* One run; out: the worst TRACKED error, and the frames of all three
 * TRACKED within 0.3 px. */
static void run(double speed, double dv, double b_level, double *worst, int *all_good)
{
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)(100 * speed + 10 * dv + b_level));
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(NM, &o);
  AD_CHECK(t != NULL);
  const int cluster[NM] = {0, 0, 0};
  AD_CHECK(ad_tracker_set_clusters(t, cluster, NULL) == AD_OK);
  AdImage8 *img = ad_image8_new(W, H, 40);
  *worst = 0;
  *all_good = 0;
  for (int f = 0; f < NF; f++) {
    draw(img, f, speed, dv, b_level, &rng);
    if (f == 0)
      for (int k = 0; k < NM; k++) {
        double u, v;
        centre(k, 0, speed, dv, &u, &v);
        AD_CHECK(ad_tracker_seed(t, (size_t)k, u, v, NULL) == AD_OK);
      }
    AdTrackPoint p[NM];
    AD_CHECK(ad_tracker_step(t, img, f, NULL, p, NULL) == AD_OK);
    int good = 1;
    for (int k = 0; k < NM; k++) {
      double u, v;
      centre(k, f, speed, dv, &u, &v);
      double e = hypot(p[k].u_px - u, p[k].v_px - v);
      if (p[k].state == AD_TRACK_TRACKED)
        *worst = fmax(*worst, e);
      good = good && p[k].state == AD_TRACK_TRACKED && e <= 0.3;
    }
    *all_good += good;
  }
  ad_image8_free(img);
  ad_tracker_free(t);
}

static int quick(void) { return getenv("ARMDYN_TRACK_QUICK") != NULL; }

static void test_merging(void)
{
  const double speeds[] = {0.5, 0.9}, dvs[] = {-0.8, 0.0, 0.8}, levels[] = {95, 120};
  double worst_all = 0;
  for (int a = 0; a < 2; a++)
    for (int b = quick() ? 1 : 0; b < (quick() ? 2 : 3); b++)
      for (int c = quick() ? 1 : 0; c < 2; c++) {
        double worst;
        int good;
        run(speeds[a], dvs[b], levels[c], &worst, &good);
        worst_all = fmax(worst_all, worst);
        AD_CHECK_MSG(worst <= 0.75,
                     "B at %.1f px/frame, %+.1f px off A's centre, level %.0f: a TRACKED "
                     "position %.2f px off",
                     speeds[a], dvs[b], levels[c], worst);
      }
  printf("  merging: worst TRACKED position %.2f px off (%d runs)\n", worst_all, quick() ? 2 : 12);
}

static void test_apart(void)
{
  for (int a = quick() ? 1 : 0; a < 2; a++) {
    double worst;
    int good;
    run(a ? 0.9 : 0.5, 9.0, 120, &worst, &good);
    printf("  apart at %.1f px/frame: %d of %d frames all three within 0.3 px\n", a ? 0.9 : 0.5,
           good, NF);
    AD_CHECK_MSG(good == NF, "apart: %d of %d frames", good, NF);
  }
}

static void test_split_crossing(void)
{
  /* Two discs of radius 1.6 passing 3 px apart (tracker_merge.c's case),
   * no cluster: the merge stage fits them apart, both stay TRACKED. */
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(2, &o);
  AdImage8 *img = ad_image8_new(96, 48, 40);
  int tracked = 0, frames = 50;
  for (int f = 0; f < frames; f++) {
    double x = 1.2 * f - 30;
    double uv[4] = {48 + x, 22.5, 48 - x, 25.5};
    for (int j = 0; j < 48; j++)
      for (int i = 0; i < 96; i++) {
        double g = 40;
        for (int k = 0; k < 2; k++) {
          if (fabs(i + 0.5 - uv[2 * k]) > 3 || fabs(j + 0.5 - uv[2 * k + 1]) > 3)
            continue;
          int in = 0;
          for (int sy = 0; sy < 4; sy++)
            for (int sx = 0; sx < 4; sx++)
              in += hypot(i + (sx + 0.5) / 4 - uv[2 * k], j + (sy + 0.5) / 4 - uv[2 * k + 1]) <=
                    1.6;
          g = fmax(g, 40 + 160 * in / 16.0);
        }
        img->pixels[j * 96 + i] = (unsigned char)lround(g);
      }
    if (f == 0)
      ad_tracker_seed(t, 0, uv[0], uv[1], NULL), ad_tracker_seed(t, 1, uv[2], uv[3], NULL);
    AdTrackPoint p[2];
    AD_CHECK(ad_tracker_step(t, img, f, NULL, p, NULL) == AD_OK);
    for (int k = 0; k < 2; k++) {
      double e = hypot(p[k].u_px - uv[2 * k], p[k].v_px - uv[2 * k + 1]);
      tracked += p[k].state == AD_TRACK_TRACKED && e <= 0.5;
      AD_CHECK_MSG(!(p[k].state == AD_TRACK_TRACKED && e > 1.0), "frame %d: %.2f px off", f, e);
    }
  }
  printf("  crossing 3 px apart: %d of %d marker-frames TRACKED within 0.5 px\n", tracked,
         2 * frames);
  AD_CHECK(tracked >= 2 * frames - 2);
  ad_image8_free(img);
  ad_tracker_free(t);
}

int main(void)
{
  AD_TEST_RUN(test_merging);
  AD_TEST_RUN(test_apart);
  AD_TEST_RUN(test_split_crossing);
  return ad_test_finish();
}
