/* test_tracker_doubt.c — a ball that takes its neighbour's blob in one view
 * when its segment starts at once, doubted by the other view's rays
 * (tracker_doubt.c), both cameras tracked together (ad_tracker_pair_step).
 *
 * The scene (track_discs.h: discs of radius 2.5 px, edges blurred by
 * 0.5 px, on a flat background, Gaussian noise of σ = 1): a rigid
 * triangle of three balls A, B, C 2 m in front of two cameras 90° apart
 * (160 × 120 px, f = 600 px; camera 1 looks along +Y, camera 2 along −X).
 * C is 2 cm from B along X and Y and dz above it, so in camera 1 C's image
 * is 6 px right of B's and 300 dz px above it. The triangle drifts slowly
 * (0.1 px a frame) for the first JUMP_AT frames, then in one frame jumps
 * by C − B's X and Z (camera 1: B lands on C's old place, each ball moves
 * 6–7 px; camera 2: a 300 dz px step and a change of depth) and drifts on:
 * the virtual lab's sudden start (random motion, seed 9), where a ball
 * that lost its blob comes back on its neighbour's. Truth: the
 * projections of the centres.
 * The matrix: dz 5.0 and 6.7 mm (1.5 and 2 px: off each other's epipolar
 * line by less than the match's 3 px tolerance), the jump towards C or
 * away from it (then C lands on B's place) (4 runs).
 * Asserted in every run: no TRACKED position in either camera more than
 * 3 px off (a wrong confident position is worse than a gap), and ≥ 75 % of
 * all positions TRACKED within 1 px (the rule must not doubt the balls
 * that are right; measured 80.8–87.2 %, the same as the old code's).
 * The old code (no doubt stage): in camera 1 the ball that lost its blob
 * in the jump comes back on its neighbour's (still) ball, TRACKED 6.1–6.3 px off with no flag from 5
 * frames after the jump: all 4 runs fail. With dz 8.3 mm the old code passes
 * (the match's epipolar test already refuses it).
 * Cost: 4 runs of 40 frame pairs, 0.14 s CPU; ARMDYN_TRACK_QUICK=1: 1 run. */
#include "ad_test.h"

#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "armdyn/vlab_cameras.h"
#include "track_discs.h"
#include "track_pair_rig.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define W 160
#define H 120
#define NM 3
#define R 2.5
#define F_PX 600.0
#define N_FRAMES 40
#define JUMP_AT 25

typedef struct {
  AdVlabCamera cam[2];
  AdDltCamera dlt[2];
  double dz_m;  /* C's height above B */
  double sign;  /* the jump: +1 B onto C's place, −1 C onto B's */
} Scene;

/* Ball k's centre at frame f, m, ground (Z up). */
static AdVec3 ball(const Scene *s, int k, int f)
{
  AdVec3 X = k == 0 ? (AdVec3){-0.012, -0.01, 0.03}
             : k == 1 ? (AdVec3){0.0, 0.0, 0.0}
                      : (AdVec3){0.02, 0.02, s->dz_m};
  double drift = 0.00033 * f; /* 0.1 px a frame */
  X.x += drift, X.z += 0.5 * drift;
  if (f >= JUMP_AT)
    X.x += s->sign * 0.02, X.z += s->sign * s->dz_m;
  return X;
}

/* Camera k's frame f (track_discs.h: supersampled, blurred discs). */
static void draw(const Scene *s, int k, int f, AdImage8 *img, double uv[NM][2], AdRng *rng)
{
  const TdScene sc = {.w = W, .h = H, .bg0 = 40, .amp = 180, .blur = 0.5, .noise = 1, .front = 1};
  double c[2 * NM], r[NM];
  for (int b = 0; b < NM; b++) {
    ad_vlab_project(&s->cam[k], ball(s, b, f), &uv[b][0], &uv[b][1]);
    c[2 * b] = uv[b][0], c[2 * b + 1] = uv[b][1], r[b] = R;
  }
  td_draw(img->pixels, &sc, NM, c, r, rng);
}

typedef struct {
  int n, good;
  double worst_tracked; /* px */
} Score;

static Score run(double dz_m, double sign)
{
  Score r = {0};
  Scene s = {.dz_m = dz_m, .sign = sign};
  const int cluster[NM] = {0, 0, 0};
  TpRig rig;
  int ok = tp_rig_open(&rig, s.cam, s.dlt, W, H, F_PX, 0.01, NM, cluster, NULL);
  AD_CHECK(ok);
  if (!ok)
    return r;
  AdTracker *const *t = rig.t;
  AdImage8 *img[2] = {ad_image8_new(W, H, 40), ad_image8_new(W, H, 40)};
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)(1e5 * dz_m + 10 * sign + 20));
  for (int f = 0; f < N_FRAMES; f++) {
    double uv[2][NM][2];
    for (int k = 0; k < 2; k++) {
      draw(&s, k, f, img[k], uv[k], &rng);
      for (int b = 0; f == 0 && b < NM; b++)
        AD_CHECK(ad_tracker_seed(t[k], (size_t)b, uv[k][b][0], uv[k][b][1], NULL) == AD_OK);
    }
    AdTrackPoint p[2][NM];
    AdTrackPoint *out[2] = {p[0], p[1]};
    const AdImage8 *frame[2] = {img[0], img[1]};
    long idx[2] = {f, f};
    AD_CHECK(ad_tracker_pair_step(rig.pair, frame, idx, out, NULL) == AD_OK);
    for (int k = 0; f > 0 && k < 2; k++)
      for (int b = 0; b < NM; b++) {
        double e = hypot(p[k][b].u_px - uv[k][b][0], p[k][b].v_px - uv[k][b][1]);
        int tracked = p[k][b].state == AD_TRACK_TRACKED;
        if (tracked)
          r.worst_tracked = fmax(r.worst_tracked, e);
        if (tracked && e > 3.0)
          printf("  frame %d camera %d ball %c TRACKED %.2f px off (flags %#x)\n", f, k + 1,
                 'A' + b, e, p[k][b].flags);
        r.n++, r.good += tracked && e <= 1.0;
      }
  }
  for (int k = 0; k < 2; k++)
    ad_image8_free(img[k]);
  tp_rig_close(&rig);
  return r;
}

int main(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  const double dzs[] = {0.005, 0.0067}, signs[] = {1.0, -1.0};
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 2; b++) {
      if (quick && (a || b))
        continue;
      Score r = run(dzs[a], signs[b]);
      double share = r.n ? (double)r.good / r.n : 0.0;
      printf("dz %.1f mm, jump %s: %d of %d positions TRACKED within 1 px (%.1f %%); worst "
             "TRACKED %.2f px\n",
             1000 * dzs[a], signs[b] > 0 ? "B onto C" : "C onto B", r.good, r.n, 100 * share,
             r.worst_tracked);
      AD_CHECK(r.worst_tracked <= 3.0);
      AD_CHECK(share >= 0.75);
    }
  return ad_test_finish();
}
