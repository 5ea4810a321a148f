/* test_tracker_contest.c — a ball found again from a stale prediction on
 * the ball that a mate's fresher prediction finds nearest: a guess between
 * the two, kept UNCERTAIN (tracker_reacquire_pick.c, contested;
 * tracker_reacquire.c, ad_trk_contest), both cameras tracked together
 * (ad_tracker_pair_step), one view alone having the segment.
 *
 * The scene (track_pair_frames.h: discs of radius 2.5 px, edges blurred by
 * 0.5 px, Gaussian noise of σ = 1; the cameras of track_pair_rig.h,
 * 128 × 96 px, f = 600 px, 2 m away): two rigid segments of three balls,
 * A, B, C below and U1–U3 above. Camera 2 never sees A, B, C (they are
 * not seeded there): one view alone, as on the random lab's seed 15,
 * where camera 2 had none of the hand. In camera 1, A is hidden from
 * A_OFF on, while the segment is still; from TURN_AT to TURN_END it turns
 * about C in the image plane by the angle from CB to CA (60°, |CA| = |CB|
 * = 3.5 cm, 10.5 px), so that B ends where A was; B is hidden over B_OFF
 * … BACK_AT − 1, a third of the way through the turn. From BACK_AT both
 * are seen again: A's prediction (its offset from C when last seen,
 * 40 frames old) falls on B's ball, B's (its offset 18 frames old, with
 * its turn extrapolated over 6 frames) 4.4 px from it, outside its gate,
 * A's own ball 10.5 px away. As HA2 on HA1's ball, 3.9–11.5 px off for 42
 * frames (doc/tracking.md).
 * The control: the same without the turn (each prediction on its own
 * ball). Truth: the projections of the centres.
 * The matrix: turned or control × two noise seeds (4 runs).
 * Asserted in every run: no TRACKED position (not a seed) in either camera
 * more than 3 px off, the upper segment TRACKED within 1 px in ≥ 95 % of
 * its positions, C in ≥ 95 %; in the control, A's and B's positions in the
 * last TAIL frames TRACKED within 1 px in ≥ 80 % (their re-locks are not
 * contested: B's own ball is nearer its prediction).
 * Measured: worst TRACKED 0.02–0.03 px; upper segment and C 100 %, the
 * control's A and B 100 %. The old code (no contest) re-locks A on B's
 * ball at BACK_AT + 3 and follows it TRACKED 10.5 px off: both turned runs
 * fail.
 * Cost: 4 runs of 70 frame pairs, 0.5 s CPU; ARMDYN_TRACK_QUICK=1: 1 run
 * (turned), 6.0 s CPU under valgrind. */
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
#define NM TP_NM
#define R 2.5
#define F_PX 600.0
#define N_FRAMES 70
#define A_OFF 10
#define TURN_AT 20
#define TURN_END 50
#define B_OFF 30
#define BACK_AT 50
#define TAIL 12
#define ARM 0.035 /* m, |CA| = |CB| */
#define PI 3.14159265358979323846

typedef struct {
  AdVlabCamera cam[2];
  AdDltCamera dlt[2];
  int turn; /* 1: the segment turns by 60° (B ends where A was); 0: the control */
} Scene;

static const AdVec3 upper[3] = {
    {-0.030, 0.020, 0.070}, {0.000, -0.010, 0.085}, {0.025, -0.035, 0.065}};
static const AdVec3 pivot = {0.0, 0.0, -0.020}; /* C */

/* The segment's turn about C at frame f, rad. */
static double turn(const Scene *s, int f)
{
  if (!s->turn || f <= TURN_AT)
    return 0.0;
  double k = f >= TURN_END ? 1.0 : (double)(f - TURN_AT) / (TURN_END - TURN_AT);
  return k * PI / 3.0;
}

/* Ball k's centre at frame f, m (Z up): A at 60°, B at 0° about C in the
 * X–Z plane (camera 1's image plane), turned by turn(). */
static AdVec3 ball(const Scene *s, int k, int f)
{
  if (k >= 3)
    return upper[k - 3];
  if (k == 2)
    return pivot;
  double a = (k == 0 ? PI / 3.0 : 0.0) + turn(s, f);
  return (AdVec3){pivot.x + ARM * cos(a), pivot.y, pivot.z + ARM * sin(a)};
}

/* Ball k seen by camera c at frame f. */
static int seen(int c, int k, int f)
{
  if (k >= 3)
    return 1;
  if (c == 1)
    return 0;
  if (k == 0)
    return f < A_OFF || f >= BACK_AT;
  if (k == 1)
    return f < B_OFF || f >= BACK_AT;
  return 1;
}

typedef struct {
  int upper, upper_good, c, c_good, tail, tail_good;
  double worst_tracked; /* px */
} Score;

static Score run(int turned, int seed)
{
  Score r = {0};
  Scene s = {.turn = turned};
  TpRun tr;
  int ok = tp_run_open(&tr, s.cam, s.dlt, W, H, F_PX, (uint64_t)(300 + 10 * turned + seed));
  AD_CHECK(ok);
  if (!ok)
    return r;
  TpRig *rig = &tr.rig;
  for (int f = 0; f < N_FRAMES; f++) {
    double uv[2][NM][2];
    for (int c = 0; c < 2; c++) {
      AdVec3 X[NM];
      int vis[NM];
      for (int k = 0; k < NM; k++)
        X[k] = ball(&s, k, f), vis[k] = seen(c, k, f);
      tp_draw(&s.cam[c], X, vis, R, tr.img[c], uv[c], &tr.rng);
      for (int k = 0; f == 0 && k < NM; k++)
        if (vis[k])
          AD_CHECK(ad_tracker_seed(rig->t[c], (size_t)k, uv[c][k][0], uv[c][k][1], NULL) ==
                   AD_OK);
    }
    AdTrackPoint p[2][NM];
    AD_CHECK(tp_step(rig, tr.img, f, p));
    for (int c = 0; f > 0 && c < 2; c++)
      for (int k = 0; k < NM; k++) {
        if (c == 1 && k < 3)
          continue; /* not seeded there */
        int good = tp_judge(&p[c][k], uv[c][k], f, c, k, &r.worst_tracked) == 1;
        if (k >= 3)
          r.upper++, r.upper_good += good;
        else if (k == 2)
          r.c++, r.c_good += good;
        else if (f >= N_FRAMES - TAIL)
          r.tail++, r.tail_good += good;
      }
  }
  tp_run_close(&tr);
  return r;
}

int main(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (int turned = 1; turned >= 0; turned--)
    for (int seed = 0; seed < 2; seed++) {
      if (quick && (seed || !turned))
        continue;
      Score r = run(turned, seed);
      double up = r.upper ? (double)r.upper_good / r.upper : 0.0;
      double c = r.c ? (double)r.c_good / r.c : 0.0;
      double tail = r.tail ? (double)r.tail_good / r.tail : 0.0;
      printf("%s, seed %d: upper segment %.1f %% TRACKED within 1 px, C %.1f %%; A, B in the "
             "last %d frames %.1f %%; worst TRACKED %.2f px\n",
             turned ? "turned (B ends where A was)" : "control (not turned)", seed, 100 * up,
             100 * c, TAIL, 100 * tail, r.worst_tracked);
      AD_CHECK(r.worst_tracked <= 3.0);
      AD_CHECK(up >= 0.95);
      AD_CHECK(c >= 0.95);
      if (!turned)
        AD_CHECK(tail >= 0.8);
    }
  return ad_test_finish();
}
