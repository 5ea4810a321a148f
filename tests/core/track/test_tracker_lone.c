/* test_tracker_lone.c — a ball found again while its whole segment is lost
 * in both views, on its neighbour's ball, kept UNCERTAIN (tracker_lone.c),
 * both cameras tracked together (ad_tracker_pair_step).
 *
 * The scene (track_discs.h: discs of radius 2.5 px, edges blurred by
 * 0.5 px, on a flat background, Gaussian noise of σ = 1; the cameras of
 * track_pair_rig.h, 128 × 96 px, f = 600 px, 2 m away): two rigid
 * segments of three balls, U1–U3 above, A, B, C below (3 cm apart along
 * X: 9 px in camera 1), all drifting 0.1 px a frame. Over frames
 * HIDE_AT … BACK_AT − 1 the lower segment is hidden in both views and
 * moves against the upper one by B's offset to a neighbour (to C or to A);
 * from BACK_AT on camera 1 sees B alone, camera 2 none of A, B, C: the
 * virtual lab's random motion, seed 11, where FA3 was found again on FA2's
 * ball. The neighbour's prediction from the upper segment then falls on
 * B's ball. Truth: the projections of the centres; a hidden ball's
 * position is off by its distance from the ball imaged there.
 * The control: no move, B back alone in camera 1 at BACK_AT, the whole
 * segment back in both views at ALL_AT.
 * The variant: B back in camera 2 too from BACK_AT (its marker there
 * lost), so both views re-lock the neighbour on B's ball in one frame.
 * The matrix: the move towards C or A (2 runs) and the control, each with
 * two noise seeds, and the variant moved towards C or A, one seed (8
 * runs).
 * Asserted in every run: no TRACKED position in either camera more than
 * 3 px off (a wrong confident position is worse than a gap), and the upper
 * segment TRACKED within 1 px in ≥ 95 % of its positions; in the control,
 * ≥ 80 % of A's, B's and C's positions in the last TAIL frames TRACKED
 * within 1 px in both cameras (the rule lets a confirmed segment through).
 * Measured: worst TRACKED 0.02–0.03 px, upper segment 100 %, control's
 * last frames 100 %. The old code (no lone stage) re-locks the neighbour
 * on B's ball a few frames after B's return and follows it TRACKED,
 * 10.6 px (C) and 9.2 px (A) off: all 4 moved runs fail. The variant on
 * the code before the rule "not lone there too" (tracker_lone.c, test
 * (a)): the two views' lone returns confirm each other at once, TRACKED
 * 10.6 px (C) and 9.2 px (A) off in both cameras: both variant runs fail.
 * The views' order (review7, track20): every run is made again with the
 * pair built the other way round (camera 2 first, so the pair's stages
 * take the views in the other order) and every row of both cameras must
 * be the same (state, flags, position). The lone stage reads, while it
 * decides, only the frame's rows (changed in its last loop only) and the
 * other view's lone flags, which its loops change from lone to
 * "confirmed this frame" (1 → 2: both non-zero) and never the other way,
 * so neither view's decision can see the other's of the same frame.
 * Measured: all 8 runs the same. Two order-dependent mutations tried
 * (a confirmed flag cleared at once; a mate returning in the other view
 * counted as anchored) changed no row of these scenes, so the check
 * guards the order, it does not prove it for every scene.
 * Cost: 16 runs of 60 frame pairs, 2.0 s CPU (load 10); ARMDYN_TRACK_QUICK=1: 2 runs
 * (moved towards C), 9.8 s CPU under valgrind. */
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
#define N_FRAMES 60
#define HIDE_AT 16
#define BACK_AT 28
#define ALL_AT 42
#define TAIL 10

typedef struct {
  AdVlabCamera cam[2];
  AdDltCamera dlt[2];
  int to;      /* the move: B's offset to ball `to` (2: C, 0: A; -1 none, the control) */
  int both;    /* B back in camera 2 too (its marker there lost) */
} Scene;

static const AdVec3 rest[NM] = {
    {0.000, 0.030, -0.020}, {0.030, 0.000, -0.030}, {0.060, -0.030, -0.015}, /* A, B, C */
    {0.000, 0.020, 0.050},  {0.030, -0.010, 0.065}, {0.055, -0.035, 0.045},  /* U1–U3 */
};

/* Ball k's centre at frame f, m (Z up). */
static AdVec3 ball(const Scene *s, int k, int f)
{
  AdVec3 X = rest[k];
  double drift = 0.00033 * f; /* 0.1 px a frame */
  X.x += drift - 0.03, X.z += 0.5 * drift;
  if (k < 3 && s->to >= 0 && f >= HIDE_AT)
    X = ad_v3_add(X, ad_v3_sub(rest[s->to], rest[1]));
  return X;
}

/* Ball k seen by camera c at frame f. */
static int seen(const Scene *s, int c, int k, int f)
{
  if (k >= 3 || f < HIDE_AT)
    return 1;
  if (s->to < 0 && f >= ALL_AT)
    return 1;
  return f >= BACK_AT && (c == 0 || s->both) && k == 1;
}

static void draw(const Scene *s, int c, int f, AdImage8 *img, double uv[NM][2], AdRng *rng)
{
  AdVec3 X[NM];
  int vis[NM];
  for (int k = 0; k < NM; k++)
    X[k] = ball(s, k, f), vis[k] = seen(s, c, k, f);
  tp_draw(&s->cam[c], X, vis, R, img, uv, rng);
}

typedef struct {
  int upper, upper_good, tail, tail_good;
  double worst_tracked; /* px */
} Score;

/* The run's rows (camera, frame, ball) kept for the order check. */
typedef struct {
  AdTrackPoint p[2][N_FRAMES][NM];
} Rows;

/* swapped: the pair made with camera 2 first (ad_tracker_pair_new(t2,
 * t1)), so that its stages take the views in the other order. */
static Score run(int to, int both, int seed, int swapped, Rows *rows)
{
  Score r = {0};
  Scene s = {.to = to, .both = both};
  TpRun tr;
  int ok = tp_run_open(&tr, s.cam, s.dlt, W, H, F_PX, (uint64_t)(100 + 10 * to + 5 * both + seed));
  AD_CHECK(ok);
  if (!ok)
    return r;
  TpRig *rig = &tr.rig;
  if (swapped) {
    ad_tracker_pair_free(rig->pair);
    rig->pair = ad_tracker_pair_new(rig->t[1], rig->t[0]);
    AD_CHECK(rig->pair != NULL);
    if (!rig->pair)
      return tp_run_close(&tr), r;
  }
  AdImage8 **img = tr.img;
  for (int f = 0; f < N_FRAMES; f++) {
    double uv[2][NM][2];
    for (int c = 0; c < 2; c++) {
      draw(&s, c, f, img[c], uv[c], &tr.rng);
      for (int k = 0; f == 0 && k < NM; k++)
        AD_CHECK(ad_tracker_seed(rig->t[c], (size_t)k, uv[c][k][0], uv[c][k][1], NULL) == AD_OK);
    }
    AdTrackPoint p[2][NM];
    if (swapped) {
      AdTrackPoint *out[2] = {p[1], p[0]};
      const AdImage8 *frame[2] = {img[1], img[0]};
      AD_CHECK(ad_tracker_pair_step(rig->pair, frame, (const long[2]){f, f}, out, NULL) ==
               AD_OK);
    } else {
      AD_CHECK(tp_step(rig, img, f, p));
    }
    for (int c = 0; rows && c < 2; c++)
      for (int k = 0; k < NM; k++)
        rows->p[c][f][k] = p[c][k];
    for (int c = 0; f > 0 && c < 2; c++)
      for (int k = 0; k < NM; k++) {
        int good = tp_judge(&p[c][k], uv[c][k], f, c, k, &r.worst_tracked) == 1;
        if (k >= 3)
          r.upper++, r.upper_good += good;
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
  const int tos[] = {2, 0, -1, 2, 0}, boths[] = {0, 0, 0, 1, 1};
  for (int a = 0; a < 5; a++)
    for (int seed = 0; seed < 2; seed++) {
      if ((quick && (seed || a != 0)) || (boths[a] && seed))
        continue;
      static Rows rows[2];
      Score r = run(tos[a], boths[a], seed, 0, &rows[0]);
      /* The same run with the pair made the other way round: the same
       * rows (rule (a) and the lone stage do not depend on the views'
       * order). */
      run(tos[a], boths[a], seed, 1, &rows[1]);
      int same = 1;
      for (int c = 0; c < 2; c++)
        for (int f = 0; f < N_FRAMES; f++)
          for (int k = 0; k < NM; k++) {
            const AdTrackPoint *x = &rows[0].p[c][f][k], *y = &rows[1].p[c][f][k];
            int eq = x->state == y->state && x->flags == y->flags &&
                     (x->state == AD_TRACK_LOST ||
                      (x->u_px == y->u_px && x->v_px == y->v_px));
            if (!eq && same)
              printf("  swapped pair differs: camera %d frame %d ball %d: %s %#x (%.3f, %.3f) "
                     "against %s %#x (%.3f, %.3f)\n", c + 1, f, k,
                     ad_track_state_name(x->state), x->flags, x->u_px, x->v_px,
                     ad_track_state_name(y->state), y->flags, y->u_px, y->v_px);
            same = same && eq;
          }
      AD_CHECK(same);
      double upper = r.upper ? (double)r.upper_good / r.upper : 0.0;
      double tail = r.tail ? (double)r.tail_good / r.tail : 0.0;
      printf("%s%s, seed %d: upper segment %.1f %% TRACKED within 1 px; A, B, C in the last %d "
             "frames %.1f %%; worst TRACKED %.2f px\n",
             tos[a] == 2 ? "moved by B's offset to C" : tos[a] == 0 ? "moved by B's offset to A"
                                                               : "control (not moved)",
             boths[a] ? ", B back in camera 2 too" : "", seed, 100 * upper, TAIL, 100 * tail,
             r.worst_tracked);
      AD_CHECK(r.worst_tracked <= 3.0);
      AD_CHECK(upper >= 0.95);
      if (tos[a] < 0)
        AD_CHECK(tail >= 0.8);
    }
  return ad_test_finish();
}
