/* test_tracker_look.c — a ball that moves in front of a brighter or darker
 * surface is the same ball (tracker_look.c). The virtual lab's lift,
 * camera 2: the hand's balls (peak ≈ 250) came to rest in front of the
 * skin-grey forearm, their contrast fell from ≈ 155 to ≈ 90, and the
 * tracker made every frame UNCERTAIN (QUALITY: contrast changed) and lost
 * the hand.
 *
 * Scene (truth: the discs drawn): a 160 × 40 image, half of it a dark
 * ground and half a lighter surface (a 2 px ramp between), one ball drawn
 * over it as an opaque disc (ad_vlab_draw_disc: each pixel blended towards
 * the ball's level by the fraction it covers), Gaussian noise σ = 3. The
 * ball eases from one side to the other and rests there. Matrix: bright
 * balls (250 on 50 → 160) and dark stickers (15 on 205 → 110), radius 1.3
 * and 2.5 px, 1.5 and 3.5 px a frame at the fastest, onto the surface and
 * off it (both contrast falls and rises), tracked forwards and backwards.
 *
 * Asserted: in the frames where the ball's background ring lies wholly on
 * the far side (≥ r + 4 px from the edge), ≥ 95 % TRACKED within 0.5 px
 * (the old code: 0–13 %, as it made them UNCERTAIN and stopped); no
 * TRACKED position more than 1 px off in any frame (the worst, 0.85 px, is
 * a ball right on the edge, as with the old code). A control: a ball
 * passing a still spot as bright as itself, touching or overlapping it, is
 * never TRACKED more than 1 px off. 0.4 s CPU; ARMDYN_TRACK_QUICK=1 (valgrind):
 * 6 + 8 runs, 2.5 s under valgrind. */
#include "ad_test.h"

#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "armdyn/vlab_render.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define W 160
#define H 40
#define EDGE_U 80.0 /* the surfaces' boundary, px */
#define FRAMES 70
#define MOVE 50 /* frames of motion, then still */
#define PI 3.14159265358979323846

typedef struct {
  int dark;          /* dark stickers on a light ground */
  double r, speed;   /* px, px a frame at the fastest */
  int onto;          /* 1: from the ground onto the surface; 0: off it */
  int backward;      /* tracked from the last frame */
} Case;

/* The ball's centre at frame f: a cosine ease over MOVE frames (peak speed
 * `speed`), from 80 ∓ L to 80 ± L, then still. */
static double ball_u(const Case *c, int f)
{
  double L = c->speed * MOVE / PI; /* half the travel: peak speed = π L / MOVE */
  double s = f >= MOVE ? 1.0 : 0.5 - 0.5 * cos(PI * f / MOVE);
  double u0 = EDGE_U - L, u1 = EDGE_U + L;
  return c->onto ? u0 + s * (u1 - u0) : u1 - s * (u1 - u0);
}

#define NOISE_N 8192
static double noise[NOISE_N]; /* σ = 3 grey levels, drawn once */

static void render(AdImage8 *img, const Case *c, double u, double v, const double *spot,
                   AdRng *rng)
{
  double ground = c->dark ? 205 : 50, surface = c->dark ? 110 : 160;
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      double a = fmin(fmax((x + 0.5 - (EDGE_U - 1.0)) / 2.0, 0.0), 1.0);
      img->pixels[y * W + x] = (unsigned char)lround(ground + a * (surface - ground));
    }
  if (spot)
    ad_vlab_draw_disc(img, spot[0], spot[1], spot[2], (unsigned char)spot[3]);
  ad_vlab_draw_disc(img, u, v, c->r, c->dark ? 15 : 250);
  size_t at = (size_t)(ad_rng_next(rng) % NOISE_N);
  for (int i = 0; i < W * H; i++) {
    double p = img->pixels[i] + noise[(at + (size_t)i) % NOISE_N];
    img->pixels[i] = (unsigned char)(p < 0 ? 0 : p > 255 ? 255 : lround(p));
  }
}

/* ARMDYN_TRACK_QUICK=1 (valgrind): a few runs of each matrix. */
static int quick(void) { return getenv("ARMDYN_TRACK_QUICK") != NULL; }

typedef struct {
  int far, good, off; /* frames on the far side; of those TRACKED within 0.5 px; any TRACKED > 1 px */
  double worst;
} Score;

/* Tracks one ball over the case's frames (spot: a still disc u, v, r, level, or NULL). */
static Score run(const Case *c, const double *spot)
{
  Score sc = {0, 0, 0, 0.0};
  AdTrackerOptions o = ad_tracker_default_options();
  o.blob.polarity = c->dark ? AD_BLOB_DARK : AD_BLOB_BRIGHT;
  AdTracker *t = ad_tracker_new(1, &o);
  AdImage8 *img = ad_image8_new(W, H, 0);
  AD_CHECK(t && img);
  if (!t || !img) {
    ad_tracker_free(t);
    ad_image8_free(img);
    return sc;
  }
  AdRng rng;
  ad_rng_seed(&rng, 11u + (unsigned)(10 * c->r) + (unsigned)c->backward);
  const double v = 20.3;
  for (int k = 0; k < FRAMES; k++) {
    int f = c->backward ? FRAMES - 1 - k : k;
    double u = ball_u(c, f);
    render(img, c, u, v, spot, &rng);
    if (k == 0)
      ad_tracker_seed(t, 0, u + 0.4, v - 0.3, NULL);
    AdTrackPoint p;
    AD_CHECK(ad_tracker_step(t, img, f, NULL, &p, NULL) == AD_OK);
    if (k == 0)
      continue;
    double e = hypot(p.u_px - u, p.v_px - v);
    int tracked = p.state == AD_TRACK_TRACKED;
    if (tracked && !(e <= 1.0))
      sc.off++;
    if (tracked)
      sc.worst = fmax(sc.worst, e);
    /* the far side: the side the ball is not seeded on */
    int seeded_on_surface = c->onto == c->backward;
    double d = seeded_on_surface ? EDGE_U - u : u - EDGE_U;
    if (d >= c->r + 4.0) {
      sc.far++;
      sc.good += tracked && e <= 0.5;
    }
    if (getenv("TRACK_TEST_VERBOSE"))
      printf("    frame %d: u %.2f state %d flags %#x err %.2f\n", f, u, p.state, p.flags, e);
  }
  ad_tracker_free(t);
  ad_image8_free(img);
  return sc;
}

static void test_other_surface(void)
{
  const double radii[] = {1.3, 2.5}, speeds[] = {1.5, 3.5};
  double worst_share = 1.0, worst_px = 0.0;
  int runs = 0;
  for (int dark = 0; dark < 2; dark++)
    for (int ri = 0; ri < 2; ri++)
      for (int si = 0; si < 2; si++)
        for (int onto = 0; onto < 2; onto++)
          for (int backward = 0; backward < 2; backward++) {
            if (quick() && (dark + ri + si + onto + backward) % 4 != 1)
              continue;
            runs++;
            Case c = {dark, radii[ri], speeds[si], onto, backward};
            Score sc = run(&c, NULL);
            double share = sc.far ? (double)sc.good / sc.far : 0.0;
            worst_share = fmin(worst_share, share);
            worst_px = fmax(worst_px, sc.worst);
            char label[96];
            snprintf(label, sizeof label, "%s r %.1f, %.1f px/frame, %s, %s",
                     dark ? "dark" : "bright", c.r, c.speed, onto ? "onto" : "off",
                     backward ? "backward" : "forward");
            if (getenv("TRACK_TEST_VERBOSE"))
              printf("  %s: %.1f %% of %d\n", label, 100 * share, sc.far);
            AD_CHECK_MSG(sc.far >= 10, "%s: %d far frames", label, sc.far);
            AD_CHECK_MSG(share >= 0.95, "%s: %.1f %% tracked within 0.5 px on the far side",
                         label, 100 * share);
            AD_CHECK_MSG(sc.off == 0, "%s: %d tracked > 1 px off (worst %.2f px)", label,
                         sc.off, sc.worst);
          }
  printf("  other surface, %d runs: worst %.1f %% tracked within 0.5 px on the far side, "
         "worst tracked %.2f px off\n",
         runs, 100 * worst_share, worst_px);
}

/* A ball passing a still spot as bright as itself, touching or overlapping
 * it (a clutter disc): the spot lies in the ball's background ring and the
 * merged blob keeps the ball's peak, as a surface behind it would. None
 * TRACKED more than 1 px off. (The tracker's own 1080p scene,
 * core-track-tracker, is where the size bar of tracker_look.c is needed:
 * without it a ball merged with a clutter disc was TRACKED 6 px off.) */
static void test_spot_beside(void)
{
  double worst_px = 0.0;
  int runs = 0;
  for (int ri = 0; ri < 2; ri++)
    for (int ki = 1; ki <= 2; ki++)
      for (int gi = 0; gi < 2; gi++)
        for (int backward = 0; backward < 2; backward++)
          for (int side = -1; side <= 1; side += 2) {
            if (quick() && (ri + ki + backward + side) != 2)
              continue;
            double r = ri ? 2.5 : 1.3, gap = gi ? 0.5 : -1.0;
            Case c = {0, r, 2.0, 1, backward};
            /* on the ground, beside the path: its edge `gap` px from the ball's */
            double spot[4] = {EDGE_U - 20.0, 20.3 + side * ((1 + ki) * r + gap), ki * r, 250};
            Score sc = run(&c, spot);
            worst_px = fmax(worst_px, sc.worst);
            runs++;
            AD_CHECK_MSG(sc.off == 0, "spot beside, r %.1f, radius %d r, gap %.1f, side %d, %s: "
                         "%d tracked > 1 px off (worst %.2f px)", r, ki, gap, side,
                         backward ? "backward" : "forward", sc.off, sc.worst);
          }
  printf("  spot beside the path, %d runs: worst tracked %.2f px off\n", runs, worst_px);
}

int main(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 5u);
  for (int i = 0; i < NOISE_N; i++)
    noise[i] = 3.0 * ad_rng_gauss(&rng);
  AD_TEST_RUN(test_other_surface);
  AD_TEST_RUN(test_spot_beside);
  return ad_test_finish();
}
