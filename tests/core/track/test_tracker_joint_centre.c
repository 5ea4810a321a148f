/* test_tracker_joint_centre.c — a segment lost in both views while its
 * joint turns is found again on the spheres about the joint centre
 * (tracker_joint_centre.c, tracker_pair_joint.c; ad_tracker_pair_step).
 *
 * Scene: the two default virtual-lab cameras (640 × 480, no distortion),
 * drawn discs of 12 mm balls (ad_vlab_draw_disc) on a flat grey, optional
 * noise. A still parent segment of three balls below a ball joint J (the
 * cube's centre); a child of three balls 100–306 mm above J, turning
 * about J on two axes at once by ±0.6 rad (so its balls cover enough of
 * their spheres for the fit), J off the plane of its balls (the
 * handedness against J is learnt). Frames 0–69 both are seen (the joint
 * is learnt), frames 70–94 the child is hidden in both views while it
 * keeps turning (by 0.9 or 1.3 rad more about z, half that about x), then
 * it is seen again for 40 frames. Truth: the projections of the balls
 * drawn.
 *
 * Asserted per case (turn while hidden × noise 0, 3 grey levels): in
 * each camera, the child's balls TRACKED within 1 px in ≥ 60 % of the
 * frames after it comes back; never TRACKED while hidden; no TRACKED
 * position more than 3 px off in the whole run. Measured (track15): 65 %
 * (1.3 rad) and 77 % (0.9 rad) in both cameras; with the joint's spheres
 * left out (the sphere search of ad_trk_pair_joint and the sphere in
 * ad_trk_stereo_predict) 0 % and 53 %: all 8 share checks fail.
 * ARMDYN_TRACK_QUICK=1: one case (valgrind). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ad_test.h"
#include "armdyn/track.h"
#include "armdyn/vlab_cameras.h"
#include "armdyn/vlab_render.h"

#define NM 6
#define N_FRAMES 135
#define HIDE_FROM 70
#define HIDE_TO 95 /* first frame seen again */
#define BALL_M 0.012

typedef struct {
  double good, after, hidden_tracked, off3;
} Score;

static unsigned lcg(unsigned *s)
{
  *s = *s * 1103515245u + 12345u;
  return (*s >> 16) & 0x7fffu;
}

/* The balls at frame f (lab, m): the child turned about J by a(f) about
 * z and b(f) about x; while hidden, `hidden_turn` rad more in total. */
static void pose(long f, AdVec3 J, double hidden_turn, AdVec3 X[NM])
{
  static const double parent[3][3] = {{0.03, 0.02, -0.30}, {-0.04, -0.03, -0.19},
                                      {0.02, 0.04, -0.08}};
  static const double child[3][3] = {{0.06, 0.0, 0.08}, {0.0, 0.07, 0.20},
                                     {-0.05, -0.03, 0.30}};
  double t = (double)f;
  /* Phase 1: ±0.6 rad on both axes; the hidden stretch adds its turn
   * at a steady rate, then the motion goes on from there. */
  double extra = f < HIDE_FROM ? 0.0
                 : f < HIDE_TO ? hidden_turn * (t - HIDE_FROM) / (HIDE_TO - HIDE_FROM)
                               : hidden_turn;
  double a = 0.6 * sin(0.09 * t) + extra, b = 0.6 * sin(0.055 * t + 0.7) + 0.5 * extra;
  for (int k = 0; k < 3; k++) {
    X[k] = ad_v3(J.x + parent[k][0], J.y + parent[k][1], J.z + parent[k][2]);
    double x = child[k][0], y = child[k][1], z = child[k][2];
    double y1 = y * cos(b) - z * sin(b), z1 = y * sin(b) + z * cos(b);
    double x2 = x * cos(a) - y1 * sin(a), y2 = x * sin(a) + y1 * cos(a);
    X[3 + k] = ad_v3(J.x + x2, J.y + y2, J.z + z1);
  }
}

static void run_case(double hidden_turn, int noise, Score sc[2])
{
  AdVlabCamera cam[2];
  AdDltCamera dlt[2];
  for (int k = 0; k < 2; k++) {
    ad_vlab_camera_default(&cam[k], k, AD_VLAB_VGA, 0);
    ad_vlab_camera_dlt(&cam[k], &dlt[k]);
  }
  AdVec3 cube[AD_VLAB_CUBE_POINTS], J = {0, 0, 0};
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(cube, ids, 1.0);
  for (int p = 0; p < AD_VLAB_CUBE_POINTS; p++)
    J = ad_v3_add(J, ad_v3_scale(cube[p], 1.0 / AD_VLAB_CUBE_POINTS));
  AdImage8 *img[2] = {ad_image8_new(cam[0].width_px, cam[0].height_px, 60),
                      ad_image8_new(cam[1].width_px, cam[1].height_px, 60)};
  AdTrackerOptions o = ad_tracker_options_for_frame(img[0]->width, img[0]->height);
  AdTracker *t[2] = {ad_tracker_new(NM, &o), ad_tracker_new(NM, &o)};
  AdTrackerPair *pair = t[0] && t[1] ? ad_tracker_pair_new(t[0], t[1]) : NULL;
  AD_CHECK(pair != NULL && img[0] && img[1]);
  if (!pair || !img[0] || !img[1])
    goto done;
  const int cluster[NM] = {0, 0, 0, 1, 1, 1};
  for (int k = 0; k < 2; k++) {
    ad_tracker_set_stereo(t[k], &dlt[k], &dlt[1 - k], NULL);
    ad_tracker_set_clusters(t[k], cluster, NULL);
  }
  memset(sc, 0, 2 * sizeof *sc);
  unsigned seed = 11u;
  AdTrackPoint p[2][NM];
  for (long f = 0; f < N_FRAMES; f++) {
    AdVec3 X[NM];
    pose(f, J, hidden_turn, X);
    int hidden = f >= HIDE_FROM && f < HIDE_TO;
    double uv[2][NM][2];
    for (int k = 0; k < 2; k++) {
      memset(img[k]->pixels, 60, (size_t)img[k]->width * (size_t)img[k]->height);
      for (int m = 0; m < NM; m++) {
        ad_vlab_project(&cam[k], X[m], &uv[k][m][0], &uv[k][m][1]);
        double r = BALL_M * cam[k].fx_px / ad_vlab_depth(&cam[k], X[m]);
        if (!(hidden && m >= 3))
          ad_vlab_draw_disc(img[k], uv[k][m][0], uv[k][m][1], r, 230);
        if (f == 0)
          ad_tracker_seed(t[k], (size_t)m, uv[k][m][0] + 0.6, uv[k][m][1] - 0.3, NULL);
      }
      size_t npx = (size_t)img[k]->width * (size_t)img[k]->height;
      for (size_t i = 0; noise > 0 && i < npx; i++) {
        int v = img[k]->pixels[i] + (int)(lcg(&seed) % (unsigned)(2 * noise + 1)) - noise;
        img[k]->pixels[i] = (unsigned char)(v < 0 ? 0 : v > 255 ? 255 : v);
      }
    }
    const AdImage8 *frame[2] = {img[0], img[1]};
    long idx[2] = {f, f};
    AdTrackPoint *out[2] = {p[0], p[1]};
    AD_CHECK(ad_tracker_pair_step(pair, frame, idx, out, NULL) == AD_OK);
    for (int k = 0; k < 2 && f > 0; k++)
      for (int m = 0; m < NM; m++) {
        int tracked = p[k][m].state == AD_TRACK_TRACKED;
        double e = hypot(p[k][m].u_px - uv[k][m][0], p[k][m].v_px - uv[k][m][1]);
        sc[k].off3 += tracked && !(hidden && m >= 3) && !(e <= 3.0);
        sc[k].hidden_tracked += tracked && hidden && m >= 3;
        if (m >= 3 && f >= HIDE_TO) {
          sc[k].after++;
          sc[k].good += tracked && e <= 1.0;
        }
      }
  }
done:
  ad_tracker_pair_free(pair);
  ad_tracker_free(t[0]);
  ad_tracker_free(t[1]);
  ad_image8_free(img[0]);
  ad_image8_free(img[1]);
}

int main(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  const double turns[] = {1.3, 0.9};
  const int noises[] = {0, 3};
  for (int a = 0; a < (quick ? 1 : 2); a++)
    for (int b = 0; b < (quick ? 1 : 2); b++) {
      Score sc[2];
      run_case(turns[a], noises[b], sc);
      for (int k = 0; k < 2; k++) {
        double share = sc[k].after > 0 ? sc[k].good / sc[k].after : 0.0;
        printf("turn %.1f rad while hidden, noise %d, camera %d: child found again %.1f %% "
               "within 1 px, tracked while hidden %.0f, tracked > 3 px %.0f\n",
               turns[a], noises[b], k + 1, 100.0 * share, sc[k].hidden_tracked, sc[k].off3);
        AD_CHECK(share >= 0.6);
        AD_CHECK(sc[k].hidden_tracked == 0);
        AD_CHECK(sc[k].off3 == 0);
      }
    }
  return ad_test_finish();
}
