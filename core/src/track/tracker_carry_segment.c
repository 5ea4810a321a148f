/* tracker_carry_segment.c — a whole segment carried where its own view has
 * lost all of its markers while the other camera follows them (track.h:
 * ad_tracker_pair_step, AD_TRACK_FLAG_CARRIED).
 *
 * Where it sits: tracker_carry.c's segment stage, for a segment none of
 * whose markers is TRACKED in both views (no fixed mate to lean on) and
 * at least two of which the other camera has TRACKED (two: see "Two
 * rays" below). Like the rest of the carry it changes the frame's outcome
 * only, never a filter.
 *
 * Why: the virtual lab's forearm in camera 1 of the reach — FA1 hidden
 * behind FA2, the two one blob of quality 0.27, FA3 a clean ball — was
 * searched for ≈ 60 frames while camera 2 tracked all three (≈ 240 of
 * the eight runs' misses had the other camera with the whole segment).
 * The three rays of the other camera alone do not fix the segment: they
 * leave one centre, nearly parallel (a 6 cm triangle 2 m away), so the
 * learnt distances fix the triangle's depth only to their tolerance
 * (3 % of 2 m: tens of pixels in this view). One blob here on one
 * marker's epipolar line does: it fixes that marker's 3D point (a wide
 * baseline), and the others follow from it as from a fixed mate.
 * So, for each carried marker a and each of its blobs here on its
 * epipolar line (tracker_stereo_joint.c's candidates: within
 * max_search_px of its prediction, of its size and contrast, no other
 * marker's), triangulated to X_a (its image within CARRY_OWN_PX × scale of
 * the marker's own UNCERTAIN position, where it has one):
 *   - X_a is taken as a fixed mate and the other carried markers placed
 *     on their rays by tracker_carry.c's rules (depth from X_a's sphere,
 *     every learnt distance among them held, each image on a blob here,
 *     one placement, or of two the one nearer the markers' predictions:
 *     within 3 × CARRY_PRED_PX × scale and the other 3 times as far — the
 *     searching markers' predictions go stale, 4.4 px off on the reach's
 *     forearm, where the other place was 23 px off and on no blob);
 *   - a marker whose depth is loose (image spread between CARRY_SPREAD_PX
 *     and twice that, × scale: the 3 % tolerance of a sphere the ray
 *     crosses at a slant) takes part in those checks but is not carried;
 *     the others are (at least one besides the anchor);
 *   - the labels must be this view's as well: for every two markers, the
 *     predictions here must fit the images better as placed than swapped
 *     by SWAP_MARGIN_PX × scale (the hand's HA1–HA2 57.6 mm and HA1–HA3
 *     58.7 mm let HA2 and HA3 sit on each other's balls: lift, camera 2,
 *     frame 207, both 9 px off before this rule).
 * Every anchor and blob that succeeds must give the same images (each
 * marker within CARRY_SPREAD_PX × scale) and none may fail the labels:
 * else nothing is carried. The anchor is carried at the image of X_a.
 * Two rays only (the other camera has two of the segment's markers, the
 * third lost there too): no distance checks the carried marker beyond its
 * own sphere, so the anchor must be the one blob on its line (one
 * candidate), and the rest is as above (its image on a blob, its spread,
 * of two places the one at the predictions, the labels, both anchors
 * agreeing where both have a ball). Measured on the virtual lab's reach,
 * camera 1, forwards: FA1 behind FA2, their balls one blob 2.7 px across
 * (quality 0.23), FA1 lost at the elbow in camera 2 as well; FA3 a clean
 * ball on its line anchors and FA2 lands on the merged blob: that run
 * 94.7 → 98.0 % within 1 px, the eight runs' misses 396 → 304, no
 * position of theirs > 1 px off.
 * Measured (the virtual lab's eight runs): misses 1 196 → 1 059, 137 more
 * positions carried, none > 1 px off (with tracker_carry.c's rule of two
 * places, 2 px and 4 px: 1 142, 54 more). */
#include <math.h>

#include "tracker_carry.h"

#define SWAP_MARGIN_PX 1.0 /* px at 640 × 480 */

typedef struct {
  const Segment *g; /* the segment: its carried markers give at's order */
  AdTracker *t;
  const AdImage8 *img;
  const AdTrackPoint *out;
  double (*at)[2];
  int n_found, clash;
} Search;

/* 1 when the markers' predictions here would fit images uv better with
 * two of the markers swapped, or within SWAP_MARGIN_PX × scale of that:
 * the labels are then not told by this view (two equal distances of the
 * hand let each of HA2 and HA3 sit on the other's ball). */
static int swapped(const Search *q, double uv[][2])
{
  const AdTrackPoint *out = q->out;
  for (int a = 0; a < q->g->n_cr; a++)
    for (int b = a + 1; b < q->g->n_cr; b++) {
      const AdTrackPoint *pa = &out[q->g->cr[a].i], *pb = &out[q->g->cr[b].i];
      double keep = hypot(uv[a][0] - pa->predicted_u_px, uv[a][1] - pa->predicted_v_px) +
                    hypot(uv[b][0] - pb->predicted_u_px, uv[b][1] - pb->predicted_v_px);
      double swap = hypot(uv[a][0] - pb->predicted_u_px, uv[a][1] - pb->predicted_v_px) +
                    hypot(uv[b][0] - pa->predicted_u_px, uv[b][1] - pa->predicted_v_px);
      if (isfinite(keep) && isfinite(swap) && !(keep + SWAP_MARGIN_PX * q->t->scale < swap))
        return 1;
    }
  return 0;
}

/* Placement h's images in g's order, compared with those found before. */
static void record(Search *q, const Segment *h, double fuv[][2])
{
  double full[CARRY_MAX][2], uv[CARRY_MAX][2]; /* every marker's image; those carried (NaN: not) */
  for (int b = 0; b < q->g->n_cr; b++) {
    size_t i = q->g->cr[b].i;
    int use = 1;
    for (int f = 0; f < h->n_fixed; f++)
      if (h->fixed[f] == i)
        full[b][0] = fuv[f][0], full[b][1] = fuv[f][1];
    for (int k = 0; k < h->n_cr; k++)
      if (h->cr[k].i == i) {
        const Carried *c = &h->cr[k];
        full[b][0] = c->uv[c->pick][0], full[b][1] = c->uv[c->pick][1];
        use = c->usable[c->pick];
      }
    uv[b][0] = use ? full[b][0] : (double)NAN, uv[b][1] = use ? full[b][1] : (double)NAN;
  }
  if (swapped(q, full)) {
    q->clash = 1;
    return;
  }
  for (int b = 0; b < q->g->n_cr; b++) {
    if (q->n_found > 0 && isfinite(q->at[b][0]) && isfinite(uv[b][0]) &&
        hypot(uv[b][0] - q->at[b][0], uv[b][1] - q->at[b][1]) > CARRY_SPREAD_PX * q->t->scale)
      q->clash = 1; /* two poses */
    if (q->n_found == 0 || !isfinite(q->at[b][0]))
      q->at[b][0] = uv[b][0], q->at[b][1] = uv[b][1];
  }
  q->n_found++;
}

int ad_trk_carry_anchored(const Segment *g, AdTracker *t, const AdImage8 *img,
                          const AdTrackPoint *out, const AdTrackPoint *other, double at[][2])
{
  int two = g->n_cr == 2;
  if (g->n_cr < 2)
    return 0;
  double s = t->scale;
  Search q = {.g = g, .t = t, .img = img, .out = out, .at = at};
  for (int a = 0; a < g->n_cr && !q.clash; a++) {
    size_t ia = g->cr[a].i;
    double ouv[2] = {other[ia].u_px, other[ia].v_px};
    AdTrkLineCand lc;
    int nlc = ad_trk_line_candidates(t, ia, img, ouv, out, &lc);
    if (two && nlc != 1)
      continue; /* two rays: the anchor's ball the one blob on its line */
    for (int c = 0; c < nlc; c++) {
      double fuv[CARRY_MAX_FIXED][2];
      if (ad_dlt_project(&t->self, lc.X[c], &fuv[0][0], &fuv[0][1]) != 0 ||
          !isfinite(fuv[0][0]) || !isfinite(fuv[0][1]))
        continue;
      const AdTrackPoint *p = &out[ia];
      if (p->state == AD_TRACK_UNCERTAIN && isfinite(p->u_px) &&
          hypot(fuv[0][0] - p->u_px, fuv[0][1] - p->v_px) > CARRY_OWN_PX * s)
        continue;
      Segment h = {.t = t, .n_fixed = 1, .two_rays = two};
      h.fixed[0] = ia, h.Xf[0] = lc.X[c];
      for (int b = 0; b < g->n_cr; b++)
        if (b != a)
          h.cr[h.n_cr++] = g->cr[b];
      if (ad_trk_carry_place(&h, t, img, out, 1))
        record(&q, &h, fuv);
    }
  }
  return q.n_found > 0 && !q.clash;
}
