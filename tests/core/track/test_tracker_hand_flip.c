/* test_tracker_hand_flip.c — two labels of a three-ball segment swapped in
 * both views, caught by the segment's handedness turning over
 * (tracker_pair_hand.c: ad_trk_hand_flip), both cameras tracked together
 * (ad_tracker_pair_step).
 *
 * The scene (track_discs.h: discs of radius 2.5 px, edges blurred by
 * 0.5 px, on a flat background, Gaussian noise of σ = 1; the cameras of
 * track_pair_rig.h, 128 × 96 px, f = 600 px, 2 m away): a rigid segment
 * U1–U3 above (the neighbour whose centroid is one of the references) and
 * below it A, B, C, an isosceles triangle (B and C 2 cm either side of the
 * base's middle along (1, 1, 0)/√2, A 2.5 cm above it: |AB| = |AC|, so a
 * swap of B and C keeps every distance), its normal (1, −1, 0)/√2 seen at
 * 45° by both cameras (|h| ≈ 0.7 against each camera's centre). Both
 * segments drift 0.1 px a frame; in the rotating runs the lower one also
 * turns 0.4° a frame about the vertical through A (14° in all).
 * Over frames HIDE_AT … SWAP_AT − 1 A, B and C are hidden in both views;
 * at SWAP_AT, back, both cameras are seeded again with B's and C's labels
 * swapped (each on the other's ball, so the two views agree and the rays
 * meet; after the gap the cluster's 2D offsets restart from the seeds):
 * the tracker then follows the swapped labels with nothing in 2D or in
 * the distances to tell, as on the random lab's seed 13 (HA2 and HA3
 * swapped in both views, doc/tracking.md). The control is seeded again
 * on the right balls. Truth: the projections of the centres.
 * The matrix: swapped or control × drifting or rotating × two noise seeds
 * (8 runs).
 * Asserted in every run: no TRACKED position (not a seed) more than 3 px
 * off, the upper segment TRACKED within 1 px in ≥ 95 % of its positions,
 * A in ≥ 90 % after SWAP_AT (only the two swapped balls are doubted); in
 * the control, B and C in ≥ 95 % of the frames they are seen (the rule
 * does not fire on a segment that turns).
 * Measured: worst TRACKED 0.02–0.06 px, upper segment and A 100 %, the
 * control's B and C 100 %. With ad_trk_hand_flip a no-op B and C are
 * followed TRACKED swapped, 8.6 px (drifting) and 10.3 px (turning) off:
 * the 4 swapped runs fail.
 * Cost: 8 runs of 36 frame pairs, 1.0 s CPU; ARMDYN_TRACK_QUICK=1: 1 run
 * (swapped, turning) of SWAP_AT + 8 frames, 3.6 s CPU under valgrind. */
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
#define QUICK_FRAMES (SWAP_AT + 8) /* ARMDYN_TRACK_QUICK=1 */

static int n_frames = N_FRAMES;
#define HIDE_AT 12
#define SWAP_AT 20
#define TURN_RAD 0.00698 /* 0.4° a frame, in the rotating runs */

typedef struct {
  AdVlabCamera cam[2];
  AdDltCamera dlt[2];
  int swap, turn;
} Scene;

static const AdVec3 rest[NM] = {
    {0.000, 0.000, -0.005}, {-0.01414, -0.01414, -0.030}, {0.01414, 0.01414, -0.030}, /* A, B, C */
    {0.000, 0.020, 0.050},  {0.030, -0.010, 0.065},       {0.055, -0.035, 0.045},     /* U1–U3 */
};

/* Ball k's centre at frame f, m (Z up). */
static AdVec3 ball(const Scene *s, int k, int f)
{
  AdVec3 X = rest[k];
  if (k < 3 && s->turn) { /* about the vertical through A */
    double a = TURN_RAD * f, dx = X.x - rest[0].x, dy = X.y - rest[0].y;
    X.x = rest[0].x + cos(a) * dx - sin(a) * dy;
    X.y = rest[0].y + sin(a) * dx + cos(a) * dy;
  }
  double drift = 0.00033 * f; /* 0.1 px a frame */
  X.x += drift - 0.02, X.z += 0.5 * drift;
  return X;
}

static void draw(const Scene *s, int c, int f, AdImage8 *img, double uv[NM][2], AdRng *rng)
{
  AdVec3 X[NM];
  int vis[NM];
  for (int k = 0; k < NM; k++)
    X[k] = ball(s, k, f), vis[k] = k >= 3 || f < HIDE_AT || f >= SWAP_AT;
  tp_draw(&s->cam[c], X, vis, R, img, uv, rng);
}

typedef struct {
  int upper, upper_good, a, a_good, bc, bc_good;
  double worst_tracked; /* px */
} Score;

static Score run(int swap, int turn, int seed)
{
  Score r = {0};
  Scene s = {.swap = swap, .turn = turn};
  TpRun tr;
  int ok = tp_run_open(&tr, s.cam, s.dlt, W, H, F_PX, (uint64_t)(300 + 10 * swap + 20 * turn + seed));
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
        AD_CHECK(ad_tracker_seed(rig->t[c], (size_t)k, uv[c][k][0], uv[c][k][1], NULL) == AD_OK);
      for (int k = 0; f == SWAP_AT && k < 3; k++) {
        int at = swap && k ? 3 - k : k; /* B on C's ball, C on B's */
        AD_CHECK(ad_tracker_seed(rig->t[c], (size_t)k, uv[c][at][0], uv[c][at][1], NULL) == AD_OK);
      }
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
        else if (k == 0 && f > SWAP_AT)
          r.a++, r.a_good += good;
        else if (k > 0 && (f < HIDE_AT || f > SWAP_AT))
          r.bc++, r.bc_good += good;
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
  for (int swap = 1; swap >= 0; swap--)
    for (int turn = 1; turn >= 0; turn--)
      for (int seed = 0; seed < 2; seed++) {
        if (quick && (!swap || !turn || seed))
          continue;
        Score r = run(swap, turn, seed);
        double upper = r.upper ? (double)r.upper_good / r.upper : 0.0;
        double a = r.a ? (double)r.a_good / r.a : 0.0;
        double bc = r.bc ? (double)r.bc_good / r.bc : 0.0;
        printf("%s, %s, seed %d: upper segment %.1f %%, A after the seed %.1f %%, B and C "
               "%.1f %% TRACKED within 1 px; worst TRACKED %.2f px\n",
               swap ? "B and C swapped" : "control", turn ? "turning" : "drifting", seed,
               100 * upper, 100 * a, 100 * bc, r.worst_tracked);
        AD_CHECK(r.worst_tracked <= 3.0);
        AD_CHECK(upper >= 0.95);
        AD_CHECK(a >= 0.9);
        if (!swap)
          AD_CHECK(bc >= 0.95);
      }
  return ad_test_finish();
}
