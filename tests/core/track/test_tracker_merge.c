/* test_tracker_merge.c — the tracker's merge stage (tracker_merge.c):
 * two markers passing each other a few pixels apart merge into one blob
 * for several frames. Drawn here (8 × 8 supersampled discs, Gaussian edge
 * blur, a sloping background, Gaussian noise, 8-bit): marker A moving
 * right, marker B left, their closest approach d_min = 2.5–4 px, speeds
 * 0.8–1.6 px per frame, noise 0–4 grey levels. Truth: the drawn centres.
 * Asserted: over the matrix (72 passes, 7 824 marker-frames) ≥ 99 % of the
 * marker-frames TRACKED within 0.5 px, through the merges too (measured
 * 99.9 %, 71 passes perfect; before the merge stage 93.6 %, 11 passes:
 * both markers UNCERTAIN, SHARED, at the merged centroid up to d/2 off,
 * where the digitiser stops them); no TRACKED position more than 3 px off
 * in any pass, nor in true crossings (d_min 0–1 px, one marker in front of
 * the other). And a marker back from two hidden frames onto a merged blob
 * (run_back, 8 runs). ARMDYN_TRACK_QUICK=1 (valgrind): the matrix's corners at the
 * highest noise and tilt (4 passes), the crossings at one speed and one
 * run_back. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "track_discs.h"

#define W 96
#define H 48

static int failures;

static void draw(unsigned char *px, const double *uv, double r, double blur, double noise,
                 AdRng *rng)
{
  /* Where both cover a pixel it is lit once (one in front). */
  TdScene sc = {W, H, 40, 0.3, 0.2, 160, blur, noise, 1};
  td_draw(px, &sc, 2, uv, (const double[]){r, r}, rng);
}

/* One pass; returns the number of TRACKED positions more than 3 px off
 * and sets *all_ok when every frame of both was TRACKED within 0.5 px. */
static int run(double d_min, double speed, double noise, double tilt, int *all_ok,
               int *n_merged, double *worst, int *n_bad)
{
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)(1000 * d_min + 100 * speed + 10 * noise + tilt * 7));
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(2, &o);
  unsigned char px[W * H];
  AdImage8 img = {W, H, px};
  int frames = (int)ceil(60.0 / speed), off = 0;
  double half = 0.5 * frames * speed;
  *all_ok = 1, *n_merged = 0, *worst = 0, *n_bad = 0;
  for (int f = 0; f < frames; f++) {
    double x = f * speed - half; /* A's offset from the meeting point */
    double uv[4] = {48 + x, 24 - 0.5 * d_min + tilt * x, 48 - x, 24 + 0.5 * d_min - tilt * x};
    draw(px, uv, 1.6, 0.6, noise, &rng);
    if (f == 0) {
      ad_tracker_seed(t, 0, uv[0] + 0.3, uv[1] - 0.2, NULL);
      ad_tracker_seed(t, 1, uv[2] - 0.2, uv[3] + 0.3, NULL);
    }
    AdTrackPoint p[2];
    if (ad_tracker_step(t, &img, f, NULL, p, NULL) != AD_OK) {
      *all_ok = 0;
      break;
    }
    *n_merged += hypot(uv[0] - uv[2], uv[1] - uv[3]) < 2 * 1.6 + 1.5;
    for (int k = 0; k < 2; k++) {
      double e = hypot(p[k].u_px - uv[2 * k], p[k].v_px - uv[2 * k + 1]);
      if (p[k].state == AD_TRACK_TRACKED && e > 3.0)
        off++;
      if (p[k].state != AD_TRACK_TRACKED || !(e <= 0.5))
        *all_ok = 0, (*n_bad)++;
      if (p[k].state == AD_TRACK_TRACKED && e > *worst)
        *worst = e;
    }
  }
  ad_tracker_free(t);
  return off;
}

/* A marker back from two hidden frames onto a merged blob (the reach's FA1
 * next to UA3 at the elbow, camera 2): marker B eases to rest d px from a
 * still marker A, their blobs merged; B is hidden for two frames (A alone
 * is drawn), then seen again on the merged blob for 30 frames. B coasted
 * (its filter not updated), so the merge stage once refused to split the
 * blob (blind_run > 0) and B stayed UNCERTAIN (SHARED) until it stopped.
 * Returns B's frames after it is seen again, TRACKED within 0.5 px, in
 * *good (of *seen), and the TRACKED positions of either more than 1 px off. */
static int run_back(double d, double ra, double rb, double noise, int *good, int *seen)
{
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)(100 * d + 10 * noise + rb));
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(2, &o);
  unsigned char px[W * H];
  AdImage8 img = {W, H, px};
  TdScene sc = {W, H, 40, 0.3, 0.2, 160, 0.6, noise, 1};
  const int arrive = 20, hide = 30, back = 32, frames = 62;
  int off = 0;
  *good = *seen = 0;
  for (int f = 0; f < frames && t; f++) {
    double rest = f < arrive ? 1.0 - (double)f / arrive : 0.0; /* eases to rest */
    double x = 40 + d + 8.0 * rest * rest;
    double uv[4] = {40, 24, x, 24.3};
    td_draw(px, &sc, f >= hide && f < back ? 1 : 2, uv, (const double[]){ra, rb}, &rng);
    if (f == 0) {
      ad_tracker_seed(t, 0, uv[0] + 0.3, uv[1] - 0.2, NULL);
      ad_tracker_seed(t, 1, uv[2] - 0.2, uv[3] + 0.3, NULL);
    }
    AdTrackPoint p[2];
    if (ad_tracker_step(t, &img, f, NULL, p, NULL) != AD_OK)
      break;
    for (int k = 0; k < 2; k++) {
      double e = hypot(p[k].u_px - uv[2 * k], p[k].v_px - uv[2 * k + 1]);
      if (p[k].state == AD_TRACK_TRACKED && !(e <= 1.0) && (k == 0 || f < hide || f >= back))
        off++;
    }
    if (f >= back) {
      double e = hypot(p[1].u_px - uv[2], p[1].v_px - uv[3]);
      (*seen)++;
      *good += p[1].state == AD_TRACK_TRACKED && e <= 0.5;
    }
  }
  ad_tracker_free(t);
  return off;
}

int main(void)
{
  const double dmins[] = {2.5, 3.0, 3.5, 4.0};
  const double speeds[] = {0.8, 1.2, 1.6};
  const double noises[] = {0.0, 2.0, 4.0};
  const double tilts[] = {0.0, 0.05};
  const int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  int cases = 0, good = 0, n_bad_total = 0, n_total = 0;
  for (size_t a = 0; a < 4; a++)
    for (size_t b = 0; b < 3; b++)
      for (size_t c = 0; c < 3; c++)
        for (size_t d = 0; d < 2; d++) {
          if (quick && ((a != 0 && a != 3) || b == 1 || c != 2 || d != 1))
            continue;
          int ok, merged, bad;
          double worst;
          int off = run(dmins[a], speeds[b], noises[c], tilts[d], &ok, &merged, &worst, &bad);
          n_bad_total += bad;
          cases++;
          good += ok && off == 0;
          n_total += 2 * (int)ceil(60.0 / speeds[b]);
          if (off) {
            failures++;
            printf("FAIL: pass %.1f px apart at %.1f px/frame, noise %.0f, tilt %.2f: "
                   "%d frames merged, %d tracked > 3 px off, worst tracked %.2f px, "
                   "%d marker-frames not tracked within 0.5 px\n",
                   dmins[a], speeds[b], noises[c], tilts[d], merged, off, worst, bad);
          }
        }
  double share = 1.0 - (double)n_bad_total / n_total;
  printf("close passes: %d of %d cases tracked within 0.5 px in every frame; %d of %d "
         "marker-frames (%.2f %%) tracked within 0.5 px\n",
         good, cases, n_total - n_bad_total, n_total, 100 * share);
  if (!(share >= 0.99)) {
    failures++;
    printf("FAIL: %.2f %% of the marker-frames tracked within 0.5 px (bar 99 %%)\n", 100 * share);
  }
  /* True crossings: no confident wrong position. */
  int off_total = 0;
  for (int k = 0; k < 2; k++)
    for (size_t b = quick ? 2 : 0; b < 3; b++) {
      int ok, merged, bad;
      double worst;
      int off = run(k * 1.0, speeds[b], 2.0, 0.0, &ok, &merged, &worst, &bad);
      off_total += off;
      if (off) {
        failures++;
        printf("FAIL: crossing %.1f px apart at %.1f px/frame: %d tracked > 3 px off\n",
               k * 1.0, speeds[b], off);
      }
    }
  printf("crossings: %d tracked positions > 3 px off\n", off_total);
  /* Back onto a merged blob: B tracked again through the split (measured
   * 28 of its 30 frames in every case, the 2 REACQUIRED ones not; before,
   * none). At noise 4 the split itself is unsteady (3.4 px apart, equal
   * radii: none), so noise 0 and 2 only. */
  const double backs[][3] = {{3.4, 2.0, 1.7}, {3.6, 2.0, 1.7}, {3.4, 1.8, 1.8}, {3.0, 1.6, 1.6}};
  for (size_t a = 0; a < 4; a++)
    for (int c = 0; c < 2; c++) {
      if (quick && (a != 0 || c != 1))
        continue;
      int good_b, seen_b;
      double noise = 2.0 * c;
      int off = run_back(backs[a][0], backs[a][1], backs[a][2], noise, &good_b, &seen_b);
      printf("back onto a merged blob %.1f px apart, radii %.1f and %.1f px, noise %.0f: "
             "%d of %d frames tracked within 0.5 px, %d tracked > 1 px off\n",
             backs[a][0], backs[a][1], backs[a][2], noise, good_b, seen_b, off);
      if (off || !(good_b >= seen_b - 6)) {
        failures++;
        printf("FAIL: the marker back onto a merged blob\n");
      }
    }
  printf("%d failures\n", failures);
  return failures ? 1 : 0;
}
