/* tracker_alone.c — one camera tracked alone (no stereo): a marker on a
 * blob that touches another marker's is not a confident position.
 *
 * Where it sits: ad_tracker_step calls ad_trk_alone_match after the rigid
 * clusters (tracker_rigid.c), on the matches, and ad_trk_alone last, on
 * the frame's outcome (after re-acquisition, tracker_reacquire.c), for a
 * tracker without stereo only: the CLI's `track` with one video, and the
 * digitiser's tracking run of a camera not calibrated yet (ui/digitiser
 * steps the same trackers, so both follow this rule; the digitiser stops
 * a marker at such a SHARED frame).
 *
 * Rule. A TRACKED position (a clean match before the outcome) becomes
 * UNCERTAIN, SHARED, when it lies within r + max(r, r₂) (the two balls'
 * radii, each at least 1 px) of another marker's point of the same frame:
 * its position (TRACKED or UNCERTAIN) or seed, else — still followed, or
 * searched for — its prediction. Two balls that close are one blob:
 * without the other camera's epipolar line nothing tells which marker took
 * which ball, and the one left over may go on alone on the other's ball.
 * Measured with the digitiser's demo store (bench-digitiser, BENCH_MONO=1,
 * camera 1): at frame 2 HA3 and HA1 both took HA1's ball; HA1 came out
 * SHARED and stopped, HA3 was settled on it by its cluster and followed it
 * alone, 3.0–13.5 px off for 46 frames (the cluster's settle no longer
 * takes a blob another marker is SHARED on, tracker_rigid.c). On the
 * match, so that the filter is not updated from the merged blob (the
 * test's ball passing behind another: its mate tracked on the merged
 * centroid up to 0.97 px off otherwise); on the outcome as well, for
 * positions found again after it (the demo without this pass: HA3 re-found
 * 2.9–4.1 px off at frames 32–33, 49 stored points > 3 px off). Exception: two markers whose
 * centres the merge stage fitted apart in one blob (both SPLIT,
 * tracker_merge.c) — that fit is what tells the balls apart.
 *
 * Each pass decides on the frame as it is, then applies (no chaining). */
#include <math.h>

#include "tracker_internal.h"

/* Marker j's point of this frame in out and its radius (≥ 1 px): its
 * position (TRACKED or UNCERTAIN), else — still followed, or searched for
 * — its prediction. 0 when none. */
static int point_of(const AdTracker *t, size_t j, const AdTrackPoint *out, double *u, double *v,
                    double *r)
{
  const AdTrackPoint *p = &out[j];
  double rr;
  if (p->state != AD_TRACK_LOST) {
    *u = p->u_px, *v = p->v_px, rr = p->radius_px;
  } else if (t->m[j].active || t->m[j].dormant) {
    *u = p->predicted_u_px, *v = p->predicted_v_px, rr = t->m[j].radius_avg;
  } else {
    return 0;
  }
  *r = isfinite(rr) && rr > 1.0 ? rr : 1.0;
  return isfinite(*u) && isfinite(*v);
}

/* Marker j's match of this frame before the outcome and its radius
 * (≥ 1 px): its blob (clean or not) or its seed, else — still followed or
 * searched for — its prediction (the last frame's for a searching one). */
static int match_of(const AdTracker *t, size_t j, const AdTrackPoint *out, double *u, double *v,
                    double *r)
{
  const Marker *m = &t->m[j];
  double rr = m->radius_avg;
  if (m->active && m->seeded_now) {
    *u = out[j].u_px, *v = out[j].v_px, rr = out[j].radius_px;
  } else if (m->active && m->assigned >= 0) {
    const AdBlob *b = &m->cand[m->assigned].blob;
    *u = b->u_px, *v = b->v_px, rr = b->radius_px;
  } else if (m->active) {
    *u = m->cu, *v = m->cv;
  } else if (m->dormant) {
    *u = m->qu, *v = m->qv;
  } else {
    return 0;
  }
  *r = isfinite(rr) && rr > 1.0 ? rr : 1.0;
  return isfinite(*u) && isfinite(*v);
}

void ad_trk_alone_match(AdTracker *t, const AdTrackPoint *out)
{
  if (t->stereo)
    return;
  const unsigned bad = AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_QUALITY | AD_TRACK_FLAG_SHARED |
                       AD_TRACK_FLAG_JUMP;
  int *near = t->rigid_clean; /* scratch: free once the clusters' stage is done */
  for (size_t i = 0; i < t->n; i++) {
    const Marker *m = &t->m[i];
    near[i] = 0;
    double u, v, r;
    if (!m->active || m->seeded_now || m->assigned < 0 || (m->flags & bad) ||
        !match_of(t, i, out, &u, &v, &r))
      continue;
    for (size_t j = 0; j < t->n && !near[i]; j++) {
      double uj, vj, rj;
      if (j == i || !match_of(t, j, out, &uj, &vj, &rj) ||
          ((m->flags & AD_TRACK_FLAG_SPLIT) && (t->m[j].flags & AD_TRACK_FLAG_SPLIT)))
        continue;
      near[i] = hypot(u - uj, v - vj) < r + fmax(r, rj);
    }
  }
  for (size_t i = 0; i < t->n; i++)
    if (near[i])
      t->m[i].flags |= AD_TRACK_FLAG_SHARED;
}

void ad_trk_alone(AdTracker *t, AdTrackPoint *out)
{
  if (t->stereo)
    return;
  int *near = t->rigid_clean; /* scratch: free once the clusters' stage is done */
  for (size_t i = 0; i < t->n; i++) {
    const AdTrackPoint *p = &out[i];
    near[i] = 0;
    double u, v, r;
    if (p->state != AD_TRACK_TRACKED || (p->flags & AD_TRACK_FLAG_SEED) ||
        !point_of(t, i, out, &u, &v, &r))
      continue;
    for (size_t j = 0; j < t->n && !near[i]; j++) {
      double uj, vj, rj;
      if (j == i || !point_of(t, j, out, &uj, &vj, &rj) ||
          ((p->flags & AD_TRACK_FLAG_SPLIT) && (out[j].flags & AD_TRACK_FLAG_SPLIT)))
        continue;
      near[i] = hypot(u - uj, v - vj) < r + fmax(r, rj);
    }
  }
  for (size_t i = 0; i < t->n; i++)
    if (near[i]) {
      out[i].state = AD_TRACK_UNCERTAIN;
      out[i].flags |= AD_TRACK_FLAG_SHARED;
    }
}
