/* test_tracker_still.c — still markers close together stay TRACKED (the
 * demo's static trial: hand and wrist markers 4–6 px apart at 640 × 480
 * were UNCERTAIN, SHARED, in the first frame after every seed, and the
 * digitiser stops a marker there). Truth: the discs drawn, which never
 * move; over a matrix of spacings, radii, noise and click errors. A
 * control: the same pattern moving at a steady speed is never confidently
 * wrong. A seed snaps only to a blob it lies on. And the rigid clusters by marker name (track_clusters.c) against
 * the protocol's anatomy. */
#include "ad_test.h"

#include "armdyn/track.h"
#include "armdyn/vlab_render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 160
#define H 120
#define N 4

/* A hand-like pattern: three markers in a triangle and a fourth below,
 * neighbours `gap` px apart (centre to centre). */
static void layout(double gap, double uv[N][2])
{
  const double base[N][2] = {{0, 0}, {1, 0.2}, {0.4, 0.95}, {1.3, 1.2}};
  for (int k = 0; k < N; k++)
    uv[k][0] = 70 + gap * base[k][0], uv[k][1] = 50 + gap * base[k][1];
}

static unsigned lcg(unsigned *s)
{
  *s = *s * 1103515245u + 12345u;
  return (*s >> 16) & 0x7fffu;
}

static void draw(AdImage8 *img, double uv[N][2], double r, int noise, unsigned *seed)
{
  memset(img->pixels, 40, (size_t)W * H);
  for (int k = 0; k < N; k++)
    ad_vlab_draw_disc(img, uv[k][0], uv[k][1], r, 230);
  for (size_t i = 0; noise > 0 && i < (size_t)W * H; i++) {
    int v = img->pixels[i] + (int)(lcg(seed) % (unsigned)(2 * noise + 1)) - noise;
    img->pixels[i] = (unsigned char)(v < 0 ? 0 : v > 255 ? 255 : v);
  }
}

/* Still: every frame after the seed TRACKED, within 0.5 px of the disc. */
static void still_case(double gap, double r, int noise, double click_err)
{
  AdImage8 *img = ad_image8_new(W, H, 40);
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(N, &o);
  double uv[N][2];
  layout(gap, uv);
  for (int k = 0; k < N; k++) /* the technician's clicks, a little off */
    ad_tracker_seed(t, (size_t)k, uv[k][0] + click_err * cos(k), uv[k][1] - click_err * sin(k),
                    NULL);
  unsigned seed = 7u;
  int not_tracked = 0, off = 0;
  for (int f = 0; f < 30; f++) {
    AdTrackPoint p[N];
    draw(img, uv, r, noise, &seed);
    AD_CHECK(ad_tracker_step(t, img, f, NULL, p, NULL) == AD_OK);
    for (int k = 0; f > 0 && k < N; k++) {
      not_tracked += p[k].state != AD_TRACK_TRACKED;
      off += p[k].state == AD_TRACK_TRACKED &&
             hypot(p[k].u_px - uv[k][0], p[k].v_px - uv[k][1]) > 0.5;
    }
  }
  AD_CHECK_MSG(not_tracked == 0 && off == 0,
               "gap %.1f px, r %.2f px, noise %d, click %.1f px: %d of %d marker-frames not "
               "TRACKED, %d off",
               gap, r, noise, click_err, not_tracked, 29 * N, off);
  ad_tracker_free(t);
  ad_image8_free(img);
}

static void test_still_close_markers(void)
{
  const double gaps[] = {4.2, 5.0, 6.5}, radii[] = {1.25, 1.6};
  const int noises[] = {0, 6};
  const double clicks[] = {0.0, 1.5};
  for (int g = 0; g < 3; g++)
    for (int r = 0; r < 2; r++) {
      if (2 * radii[r] + 0.5 >= gaps[g])
        continue; /* touching discs: crowded, another case */
      for (int n = 0; n < 2; n++)
        for (int c = 0; c < 2; c++)
          still_case(gaps[g], radii[r], noises[n], clicks[c]);
    }
}

/* The same pattern moving from the seed on: a TRACKED position is never
 * more than 3 px off (the still rule must not take a neighbour's blob). */
static void test_moving_close_markers(void)
{
  const double speeds[] = {1.0, 2.5, 4.0};
  for (int s = 0; s < 3; s++)
    for (int g = 0; g < 2; g++) {
      double gap = g ? 6.5 : 5.0;
      AdImage8 *img = ad_image8_new(W, H, 40);
      AdTrackerOptions o = ad_tracker_default_options();
      AdTracker *t = ad_tracker_new(N, &o);
      double uv[N][2];
      layout(gap, uv);
      for (int k = 0; k < N; k++)
        ad_tracker_seed(t, (size_t)k, uv[k][0], uv[k][1], NULL);
      unsigned seed = 3u;
      int wrong = 0;
      for (int f = 0; f < 15; f++) {
        double at[N][2];
        for (int k = 0; k < N; k++)
          at[k][0] = uv[k][0] + speeds[s] * f, at[k][1] = uv[k][1] - 0.5 * speeds[s] * f;
        AdTrackPoint p[N];
        draw(img, at, 1.4, 4, &seed);
        AD_CHECK(ad_tracker_step(t, img, f, NULL, p, NULL) == AD_OK);
        for (int k = 0; k < N; k++)
          wrong += p[k].state == AD_TRACK_TRACKED &&
                   hypot(p[k].u_px - at[k][0], p[k].v_px - at[k][1]) > 3.0;
      }
      AD_CHECK_MSG(wrong == 0, "speed %.1f px/frame, gap %.1f px: %d confident > 3 px off",
                   speeds[s], gap, wrong);
      ad_tracker_free(t);
      ad_image8_free(img);
    }
}

/* Two markers `gap` px apart, still, that start (or, at a steady speed,
 * stop) at once, both moving `jump` px along the line between them in one
 * frame: the one behind lands 1.5–3.2 px from where the one ahead was
 * predicted, and each one's own blob is beyond its gate (6 px; the random
 * motion's hand, seed 4, camera 2: HA2 TRACKED on HA3's blob 9.5 px off,
 * HA3 with no blob). A TRACKED position is never more than 3 px off
 * (the stops pass on the old rules too: a control). Truth: the discs
 * drawn. Not covered (still confidently wrong): a jump within the gate
 * (5.3 px at gap 8.5 px), three in a row (the one ahead takes the middle
 * one's blob in turn). */
static void test_sudden_start(void)
{
  const double gaps[] = {8.5, 9.5}, jumps[] = {6.3, 7.0};
  const int n = getenv("ARMDYN_TRACK_QUICK") ? 1 : 2; /* valgrind: one start */
  for (int g = 0; g < n; g++)
    for (int j = 0; j < n; j++)
      for (int stop = 0; stop < n; stop++) {
        const double gap = gaps[g], jump = jumps[j], du = 0.8, dv = -0.6;
        AdImage8 *img = ad_image8_new(W, H, 40);
        AdTrackerOptions o = ad_tracker_default_options();
        AdTracker *t = ad_tracker_new(2, &o);
        double uv[N][2] = {{50, 70}, {50 + gap * du, 70 + gap * dv}, {-50, -50}, {-50, -50}};
        for (int k = 0; k < 2; k++)
          ad_tracker_seed(t, (size_t)k, uv[k][0], uv[k][1], NULL);
        unsigned seed = 5u;
        int wrong = 0;
        for (int f = 0; f < 12; f++) {
          /* start: still, then jump px/frame; stop: the reverse. */
          if (stop ? f > 0 && f <= 6 : f > 6)
            for (int k = 0; k < 2; k++)
              uv[k][0] += jump * du, uv[k][1] += jump * dv;
          AdTrackPoint p[2];
          draw(img, uv, 1.8, 4, &seed);
          AD_CHECK(ad_tracker_step(t, img, f, NULL, p, NULL) == AD_OK);
          for (int k = 0; k < 2; k++)
            wrong += p[k].state == AD_TRACK_TRACKED &&
                     hypot(p[k].u_px - uv[k][0], p[k].v_px - uv[k][1]) > 3.0;
        }
        AD_CHECK_MSG(wrong == 0, "gap %.1f px, jump %.1f px, %s: %d confident > 3 px off", gap, jump,
                     stop ? "stop" : "start", wrong);
        ad_tracker_free(t);
        ad_image8_free(img);
      }
}

/* A segment that starts at once (tracker_shift.c): a hand-like triangle of
 * three balls (one rigid cluster, 6–10 px apart) rests for 10 frames, then
 * moves `speed` px a frame in one direction, turning 0.5° a frame — the
 * virtual lab's random motion, whose hand went from rest to 6.6 px a frame
 * and was lost for good in both views. Also with the third ball hidden
 * throughout (not drawn, not seeded): two balls followed. Truth: the discs
 * drawn. Asserted: each ball followed TRACKED within 1 px in ≥ 8 of the 12
 * moving frames (the first one or three are UNCERTAIN: the jump, then the
 * re-acquisition), none TRACKED > 3 px off. */
static void test_cluster_start(void)
{
  const double speeds[] = {6.5, 7.5}, dirs[] = {-2.3, 0.4}; /* rad */
  const int n = getenv("ARMDYN_TRACK_QUICK") ? 1 : 2;
  const double shape[3][2] = {{0, 0}, {5.8, -7.8}, {4.5, 1.6}};
  for (int s = 0; s < n; s++)
    for (int d = 0; d < n; d++)
      for (int noise = 0; noise <= 3; noise += 3)
        for (int nb = 2; nb <= 3; nb++) {
          AdImage8 *img = ad_image8_new(W, H, 40);
          AdTrackerOptions o = ad_tracker_default_options();
          AdTracker *t = ad_tracker_new(3, &o);
          const int cl[3] = {0, 0, 0};
          AD_CHECK(ad_tracker_set_clusters(t, cl, NULL) == AD_OK);
          double cu = 80 - 30 * cos(dirs[d]), cv = 60 - 30 * sin(dirs[d]), a = 0;
          double uv[N][2] = {{0, 0}, {0, 0}, {-50, -50}, {-50, -50}};
          unsigned seed = 11u + (unsigned)noise;
          int good[3] = {0, 0, 0}, wrong = 0;
          for (int f = 0; f < 22; f++) {
            if (f >= 10)
              cu += speeds[s] * cos(dirs[d]), cv += speeds[s] * sin(dirs[d]), a += 0.0087;
            for (int k = 0; k < nb; k++) {
              uv[k][0] = cu + shape[k][0] * cos(a) - shape[k][1] * sin(a);
              uv[k][1] = cv + shape[k][0] * sin(a) + shape[k][1] * cos(a);
            }
            if (f == 0)
              for (int k = 0; k < nb; k++)
                ad_tracker_seed(t, (size_t)k, uv[k][0], uv[k][1], NULL);
            AdTrackPoint p[3];
            draw(img, uv, 1.4, noise, &seed);
            AD_CHECK(ad_tracker_step(t, img, f, NULL, p, NULL) == AD_OK);
            for (int k = 0; k < nb; k++) {
              double e = hypot(p[k].u_px - uv[k][0], p[k].v_px - uv[k][1]);
              int tr = p[k].state == AD_TRACK_TRACKED;
              wrong += tr && e > 3.0;
              good[k] += f >= 10 && tr && e <= 1.0;
            }
          }
          for (int k = 0; k < nb; k++)
            AD_CHECK_MSG(good[k] >= 8,
                         "speed %.1f, direction %.1f, noise %d, %d balls: ball %d tracked in %d of 12",
                         speeds[s], dirs[d], noise, nb, k, good[k]);
          AD_CHECK_MSG(wrong == 0, "speed %.1f, direction %.1f, noise %d, %d balls: %d confident > 3 px off",
                       speeds[s], dirs[d], noise, nb, wrong);
          ad_tracker_free(t);
          ad_image8_free(img);
        }
}

/* A seed on a disc (radius r, click up to r + 1 px off) snaps to its
 * centre; a seed 3.5 px or more beyond the disc's edge (a neighbour, or a
 * merged pair's centre) is taken as given. Truth: the disc drawn. */
static void test_seed_snap(void)
{
  const double radii[] = {1.3, 2.0}, offs[] = {0.0, 0.8, 1.6, 2.6, 4.5, 6.0};
  for (int r = 0; r < 2; r++)
    for (int k = 0; k < 6; k++) {
      AdImage8 *img = ad_image8_new(W, H, 40);
      ad_vlab_draw_disc(img, 80.3, 60.6, radii[r], 230);
      AdTrackerOptions o = ad_tracker_default_options();
      AdTracker *t = ad_tracker_new(1, &o);
      double su = 80.3 + offs[k] * 0.6, sv = 60.6 - offs[k] * 0.8;
      ad_tracker_seed(t, 0, su, sv, NULL);
      AdTrackPoint p;
      AD_CHECK(ad_tracker_step(t, img, 0, NULL, &p, NULL) == AD_OK);
      double off = offs[k] - radii[r];
      if (off <= 0.5) /* on the disc or just beside it: snapped */
        AD_CHECK_MSG(hypot(p.u_px - 80.3, p.v_px - 60.6) < 0.1, "r %.1f, click %.1f px off: (%g, %g)",
                     radii[r], offs[k], p.u_px, p.v_px);
      else if (off >= 2.5) /* well beyond it: kept */
        AD_CHECK_MSG(p.u_px == su && p.v_px == sv, "r %.1f, click %.1f px off: (%g, %g)", radii[r],
                     offs[k], p.u_px, p.v_px);
      ad_tracker_free(t);
      ad_image8_free(img);
    }
}

/* Clusters by name: the default protocol's segments (DESIGN §4) and the
 * bones the static landmarks lie on. */
static void test_clusters_for_names(void)
{
  AdProtocol p = ad_protocol_default();
  const char *names[] = {"UA1", "UA2", "UA3", "FA1", "FA2", "FA3", "HA1", "HA2", "HA3",
                         "SHO", "ELL", "ELM", "WRR", "WRU", "MC2", "MC5", "XYZ", ""};
  const int want[] = {0, 0, 0, 1, 1, 1, 2, 2, 2, -1, 0, 0, 1, 1, 2, 2, -1, -1};
  int got[18];
  AD_CHECK(ad_track_clusters_for_names(&p, names, 18, got) == 15);
  for (int i = 0; i < 18; i++)
    AD_CHECK_MSG(got[i] == want[i], "%s: cluster %d, expected %d", names[i], got[i], want[i]);
  /* A protocol's own names and its extra markers (arm_4 …). */
  snprintf(p.name[AD_MK_DYNAMIC + 4], sizeof p.name[0], "forearm-b");
  p.n_extra[2] = 1;
  snprintf(p.extra[2][0], sizeof p.extra[2][0], "hand-4");
  const char *own[] = {"forearm-b", "FA2", "hand-4"};
  AD_CHECK(ad_track_clusters_for_names(&p, own, 3, got) == 2);
  AD_CHECK(got[0] == 1 && got[1] == -1 && got[2] == 2);
}

int main(void)
{
  AD_TEST_RUN(test_still_close_markers);
  AD_TEST_RUN(test_moving_close_markers);
  AD_TEST_RUN(test_sudden_start);
  AD_TEST_RUN(test_cluster_start);
  AD_TEST_RUN(test_seed_snap);
  AD_TEST_RUN(test_clusters_for_names);
  return ad_test_finish();
}
