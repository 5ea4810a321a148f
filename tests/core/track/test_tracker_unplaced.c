/* test_tracker_unplaced.c — a ball TRACKED in one view with no position in
 * the other, on the ball of a cluster mate that the other view TRACKS and
 * this one has not placed: the mate's ball, made UNCERTAIN
 * (tracker_doubt.c), both cameras tracked together (ad_tracker_pair_step).
 *
 * The scene (track_discs.h: discs of radius 2.5 px, edges blurred by
 * 0.5 px, on a flat background, Gaussian noise of σ = 1; the cameras of
 * track_pair_rig.h, 128 × 96 px, f = 600 px, 2 m away): two rigid
 * segments of three balls, A, B, C below and U1–U3 above, drifting 0.1 px
 * a frame. C is hidden in camera 2 throughout, and in camera 1 over
 * HIDE_AT … SEED_AT − 1 with B. At SEED_AT camera 1 is seeded again with
 * C on B's ball (B is not seeded there again: dropped): as on the random
 * lab's seed 13, where UA3 sat on UA2's ball in camera 1 while camera 2
 * TRACKED UA2 and had no UA3 (78 rows 4.8–13.5 px off, doc/tracking.md).
 * The control: C seen again in camera 1 from SEED_AT and seeded on its
 * own ball there. Truth: the projections of the centres.
 * The matrix: wrong or control × two noise seeds (4 runs).
 * Asserted in every run: no TRACKED position (not a seed) more than 3 px
 * off, the upper segment TRACKED within 1 px in ≥ 95 % of its positions,
 * B in camera 2 after SEED_AT in ≥ 95 % (the same ball, rightly labelled
 * there: the segment's distances to A say so); in the control, C in
 * camera 1 after SEED_AT in ≥ 95 % (its own ball is not doubted).
 * Measured: worst TRACKED 0.02–0.03 px, the upper segment, B in camera 2
 * and the control's C 100 %. Without the rule (tracker_doubt.c, no
 * position in the other camera) C is followed TRACKED on B's ball,
 * 10.2 px off: the 2 wrong runs fail.
 * Cost: 4 runs of 36 frame pairs, 0.5 s CPU; ARMDYN_TRACK_QUICK=1: 1 run
 * (wrong) of SEED_AT + 8 frames, 3.0 s CPU under valgrind. */
#include "ad_test.h"

#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "armdyn/vlab_cameras.h"
#include "track_pair_frames.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define W 128
#define H 96
#define NM 6
#define R 2.5
#define F_PX 600.0
#define N_FRAMES 36
#define QUICK_FRAMES (SEED_AT + 8) /* ARMDYN_TRACK_QUICK=1 */

static int n_frames = N_FRAMES;
#define HIDE_AT 12
#define SEED_AT 20

typedef struct {
  AdVlabCamera cam[2];
  AdDltCamera dlt[2];
  int wrong; /* C seeded on B's ball (0: the control, on its own) */
} Scene;

static const AdVec3 rest[NM] = {
    {0.000, 0.030, -0.020}, {0.030, 0.000, -0.030}, {0.060, -0.030, -0.015}, /* A, B, C */
    {0.000, 0.020, 0.050},  {0.030, -0.010, 0.065}, {0.055, -0.035, 0.045},  /* U1–U3 */
};

/* Ball k's centre at frame f, m (Z up). */
static AdVec3 ball(int k, int f)
{
  AdVec3 X = rest[k];
  double drift = 0.00033 * f; /* 0.1 px a frame */
  X.x += drift - 0.03, X.z += 0.5 * drift;
  return X;
}

/* Ball k seen by camera c at frame f. */
static int seen(const Scene *s, int c, int k, int f)
{
  if (k == 2 && (c == 1 || (s->wrong && f >= HIDE_AT)))
    return 0;
  return !(c == 0 && (k == 1 || k == 2) && f >= HIDE_AT && f < SEED_AT);
}

static void draw(const Scene *s, int c, int f, AdImage8 *img, double uv[NM][2], AdRng *rng)
{
  AdVec3 X[NM];
  int vis[NM];
  for (int k = 0; k < NM; k++)
    X[k] = ball(k, f), vis[k] = seen(s, c, k, f);
  tp_draw(&s->cam[c], X, vis, R, img, uv, rng);
}

typedef struct {
  int upper, upper_good, c, c_good, b2, b2_good;
  double worst_tracked; /* px */
} Score;

static Score run(int wrong, int seed)
{
  Score r = {0};
  Scene s = {.wrong = wrong};
  TpRun tr;
  int ok = tp_run_open(&tr, s.cam, s.dlt, W, H, F_PX, (uint64_t)(500 + 10 * wrong + seed));
  AD_CHECK(ok);
  if (!ok)
    return r;
  TpRig *rig = &tr.rig;
  AdImage8 **img = tr.img;
  for (int f = 0; f < n_frames; f++) {
    double uv[2][NM][2];
    for (int c = 0; c < 2; c++) {
      draw(&s, c, f, img[c], uv[c], &tr.rng);
      for (int k = 0; f == 0 && k < NM; k++)
        if (seen(&s, c, k, f))
          AD_CHECK(ad_tracker_seed(rig->t[c], (size_t)k, uv[c][k][0], uv[c][k][1], NULL) == AD_OK);
    }
    if (f == SEED_AT) { /* camera 1: C seeded again (on B's ball when wrong), B dropped */
      int at = wrong ? 1 : 2;
      ad_tracker_drop(rig->t[0], 1);
      AD_CHECK(ad_tracker_seed(rig->t[0], 2, uv[0][at][0], uv[0][at][1], NULL) == AD_OK);
    }
    AdTrackPoint p[2][NM];
    AD_CHECK(tp_step(rig, img, f, p));
    for (int c = 0; f > 0 && c < 2; c++)
      for (int k = 0; k < NM; k++) {
        int judged = tp_judge(&p[c][k], uv[c][k], f, c, k, &r.worst_tracked), good = judged == 1;
        if (judged < 0)
          continue;
        if (k >= 3)
          r.upper++, r.upper_good += good;
        else if (k == 2 && c == 0 && f > SEED_AT)
          r.c++, r.c_good += good;
        else if (k == 1 && c == 1 && f > SEED_AT)
          r.b2++, r.b2_good += good;
      }
  }
  tp_run_close(&tr);
  return r;
}

int main(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  if (quick)
    n_frames = QUICK_FRAMES;
  for (int wrong = 1; wrong >= 0; wrong--)
    for (int seed = 0; seed < 2; seed++) {
      if (quick && (!wrong || seed))
        continue;
      Score r = run(wrong, seed);
      double upper = r.upper ? (double)r.upper_good / r.upper : 0.0;
      double cc = r.c ? (double)r.c_good / r.c : 0.0;
      double b2 = r.b2 ? (double)r.b2_good / r.b2 : 0.0;
      printf("%s, seed %d: upper segment %.1f %%, after the seed C in camera 1 %.1f %%, B in "
             "camera 2 %.1f %% TRACKED within 1 px; worst TRACKED %.2f px\n",
             wrong ? "C seeded on B's ball" : "control", seed, 100 * upper, 100 * cc, 100 * b2,
             r.worst_tracked);
      AD_CHECK(r.worst_tracked <= 3.0);
      AD_CHECK(upper >= 0.95);
      AD_CHECK(b2 >= 0.95);
      if (!wrong)
        AD_CHECK(cc >= 0.95);
    }
  return ad_test_finish();
}
