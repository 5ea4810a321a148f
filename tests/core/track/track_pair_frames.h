/* track_pair_frames.h — the frame loop's pieces shared by the pair tests
 * of two three-ball segments, A, B, C and U1–U3 (test_tracker_lone.c,
 * test_tracker_hand_flip.c, test_tracker_unplaced.c): a camera's view
 * drawn (track_discs.h: discs blurred by 0.5 px, Gaussian noise of σ = 1
 * on a flat grey of 40, 180 brighter), both cameras' frame stepped
 * together, a row judged against its truth.
 * No AD_CHECK here (tests/ad_test.h counts per unit): the caller checks. */
#ifndef ARMDYN_TESTS_TRACK_PAIR_FRAMES_H
#define ARMDYN_TESTS_TRACK_PAIR_FRAMES_H

#include <math.h>
#include <stdio.h>

#include "armdyn/image.h"
#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "armdyn/vlab_cameras.h"
#include "track_discs.h"
#include "track_pair_rig.h"

#define TP_NM 6 /* balls: A, B, C, U1–U3 */

/* A run: the rig of the two segments (cluster 1: A, B, C; 0: U1–U3),
 * its two frames and the noise. */
typedef struct {
  TpRig rig;
  AdImage8 *img[2];
  AdRng rng;
} TpRun;

static void tp_run_close(TpRun *r)
{
  for (int c = 0; c < 2; c++)
    ad_image8_free(r->img[c]);
  tp_rig_close(&r->rig);
}

/* The run's rig (track_pair_rig.h: w × h px, f_px, at height 0), its
 * frames and its noise seeded with seed; 0 on failure. */
static int tp_run_open(TpRun *r, AdVlabCamera cam[2], AdDltCamera dlt[2], int w, int h,
                       double f_px, uint64_t seed)
{
  static const int cluster[TP_NM] = {1, 1, 1, 0, 0, 0};
  r->img[0] = r->img[1] = NULL;
  if (!tp_rig_open(&r->rig, cam, dlt, w, h, f_px, 0.0, TP_NM, cluster, NULL))
    return 0;
  r->img[0] = ad_image8_new(w, h, 40), r->img[1] = ad_image8_new(w, h, 40);
  ad_rng_seed(&r->rng, seed);
  if (!r->img[0] || !r->img[1])
    return tp_run_close(r), 0;
  return 1;
}

/* Camera cam's view of the TP_NM balls X into img: their projections in
 * uv, the balls with seen[k] drawn as discs of radius r_px. */
static void tp_draw(const AdVlabCamera *cam, const AdVec3 X[TP_NM], const int seen[TP_NM],
                    double r_px, AdImage8 *img, double uv[TP_NM][2], AdRng *rng)
{
  const TdScene sc = {.w = img->width, .h = img->height, .bg0 = 40, .amp = 180, .blur = 0.5,
                      .noise = 1, .front = 1};
  double d[2 * TP_NM], r[TP_NM];
  size_t n = 0;
  for (int k = 0; k < TP_NM; k++) {
    ad_vlab_project(cam, X[k], &uv[k][0], &uv[k][1]);
    if (seen[k])
      d[2 * n] = uv[k][0], d[2 * n + 1] = uv[k][1], r[n++] = r_px;
  }
  td_draw(img->pixels, &sc, n, d, r, rng);
}

/* Both cameras' frame f (img) stepped together into p[c]; 0 on failure. */
static int tp_step(TpRig *rig, AdImage8 *const img[2], long f, AdTrackPoint p[2][TP_NM])
{
  AdTrackPoint *out[2] = {p[0], p[1]};
  const AdImage8 *frame[2] = {img[0], img[1]};
  const long idx[2] = {f, f};
  return ad_tracker_pair_step(rig->pair, frame, idx, out, NULL) == AD_OK;
}

/* Camera c's row p of ball k at frame f against its truth uv: -1 for a
 * seed (not judged), else 1 when TRACKED within 1 px; a TRACKED error
 * kept in *worst (px), one > 3 px printed. */
static int tp_judge(const AdTrackPoint *p, const double uv[2], int f, int c, int k,
                    double *worst)
{
  if (p->flags & AD_TRACK_FLAG_SEED)
    return -1;
  double e = hypot(p->u_px - uv[0], p->v_px - uv[1]);
  if (p->state != AD_TRACK_TRACKED)
    return 0;
  *worst = fmax(*worst, e);
  if (e > 3.0)
    printf("  frame %d camera %d ball %s TRACKED %.2f px off (flags %#x)\n", f, c + 1,
           (const char *[]){"A", "B", "C", "U1", "U2", "U3"}[k], e, p->flags);
  return e <= 1.0;
}

#endif
