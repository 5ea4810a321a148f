/* tracker_reacquire_pick.c — stage 2 of re-acquisition
 * (tracker_reacquire.c): of the blobs at a searching marker's prediction,
 * the one that may be its ball this frame.
 *
 * Where it sits: ad_trk_reacquire calls ad_trk_pick_blob for each dormant
 * marker with a prediction (tracker_reacquire_predict.c); the blob picked
 * is then watched over consecutive frames before the re-lock.
 *
 * A blob is picked when exactly one lies within the gate g of the
 * prediction, and
 *   - it is round enough (quality ≥ min_quality), of the marker's running
 *     radius (within max_size_change) and contrast (within 1.5 ×; above
 *     it, up to 1.5 × the highest running contrast the marker had: motion
 *     blur dims a ball in a fast swing, and the virtual lab's hand, still
 *     again after the lift, was 2.2–2.8 × its running contrast, learnt in
 *     the blur, for 80 frames of search) — else, merged with its dormant
 *     mates' balls, its disc of a fit of theirs (fit_share);
 *   - no other blob lies within 2 g + both radii of it (not merged, not
 *     touched, nothing the marker could be instead) unless that blob is
 *     another marker's (its position or prediction within g) or, with
 *     stereo, off the marker's epipolar line (the other camera's position
 *     of the marker puts its ball on that line: the vlab's reach, camera
 *     1, HA1 vetoed for ~40 frames by FA3's ball 4.7 px away, FA3 itself
 *     searching with a prediction 7 px stale);
 *   - it is no other marker's: not the blob of any other marker's position
 *     this frame (TRACKED or UNCERTAIN), and it is at least twice as far
 *     from the prediction of any other dormant marker as from this one's
 *     (two stopped mates must not take each other's blobs);
 *   - with stereo, it lies on the other camera's epipolar line of the
 *     marker where that camera has it.
 * The gate g = clamp(2 σ, 1.5, 3) px × scale, σ the prediction's spread:
 * less than half the spacing of a segment's markers, so that an unseeded
 * or stopped mate's blob is not within it while this one's is.
 *
 * A pick is *contested* (m->pick_contest: the mate's index + 1; the
 * re-lock it leads to is doubted, tracker_reacquire.c's ad_trk_contest)
 * when it may be the ball of a dormant mate with a fresher prediction: a
 * mate j of its segment, dormant, predicted with σ_j < σ (hidden for
 * fewer frames), has it within 2 σ_j of its prediction and no blob
 * nearer that may be j's (round, of j's size and contrast, no other
 * marker's). A prediction made across a long loss is the offset learnt when
 * the marker was last seen with its mates, the segment having turned
 * since; it may land on a mate's ball, which the mate's fresher offset
 * still finds nearest. Random lab, seed 15 (camera 1 forwards; camera 2
 * saw none of the hand): HA2, hidden for 106 frames (σ = 129 px),
 * re-locked 2.7 px from its prediction on HA1's ball, the nearest to
 * HA1's 26-frame-old prediction (σ = 18 px, 6.3 px away), and was
 * followed TRACKED 3.9–11.5 px off for 42 frames; its own ball lay 9.4 px
 * from its prediction. The last frame it was seen with HA3 (frame 78) put
 * it where HA1's ball was at frame 184: the shape of that view cannot
 * tell the two apart, HA1's fresher offset can. */
#include <math.h>

#include "stereo_help.h"
#include "tracker_internal.h"

static double gate_of(const AdTracker *t, const Marker *m)
{
  return fmin(fmax(2.0 * m->qs, 1.5 * t->scale), 3.0 * t->scale);
}

/* 1 when blob o is another marker's: within g of its position this frame
 * or of its prediction (dormant). */
static int explained(const AdTracker *t, size_t i, const AdTrackPoint *out, const AdBlob *o,
                     double g)
{
  for (size_t j = 0; j < t->n; j++) {
    const Marker *mj = &t->m[j];
    if (j == i)
      continue;
    if (out[j].state != AD_TRACK_LOST && isfinite(out[j].u_px) &&
        hypot(out[j].u_px - o->u_px, out[j].v_px - o->v_px) < g)
      return 1;
    if (mj->dormant && isfinite(mj->qu) && hypot(mj->qu - o->u_px, mj->qv - o->v_px) < g)
      return 1;
  }
  return 0;
}

/* Marker i's disc in a blob merged with its dormant mates (touching
 * blobs, or one blob too big or too faint for one marker): the discs of
 * the dormant markers of its cluster predicted near it fitted together
 * (ad_blob_fit_parts, started at their predictions), kept only when the
 * fit is good (≥ 0.85), each disc has its marker's contrast (0.5 … 2 ×)
 * and lies within g of its prediction, the discs are ≥ 0.6 px × scale
 * apart and their spacing within 1.5 px × scale of the predicted one,
 * and no other marker's position is near. */
static int fit_share(const AdTracker *t, size_t i, const AdImage8 *img, const AdTrackPoint *out,
                     double g, AdBlob *b)
{
  const Marker *m = &t->m[i];
  double s = t->scale, near = 2.0 * g + 2.0 * (m->radius_avg + t->o.blob.max_radius_px * 0.0);
  near = fmax(near, 2.0 * g + 4.0 * s);
  AdBlobPart part[3];
  size_t group[3], n = 0;
  for (size_t j = 0; j < t->n; j++) {
    const Marker *mj = &t->m[j];
    if (j != i && out[j].state != AD_TRACK_LOST && isfinite(out[j].u_px) &&
        hypot(out[j].u_px - m->qu, out[j].v_px - m->qv) < near)
      return 0;
    if (!mj->dormant || mj->cluster != m->cluster || !isfinite(mj->qu) ||
        hypot(mj->qu - m->qu, mj->qv - m->qv) >= near)
      continue;
    if (n == 3 || !(mj->radius_avg > 0) || !(mj->contrast_avg > 0))
      return 0;
    group[n] = j;
    part[n] = (AdBlobPart){mj->qu, mj->qv, mj->radius_avg, 0.0};
    n++;
  }
  double q = 0.0;
  if (n < 1 || ad_blob_fit_parts(part, n, &q, img, t->o.blob.polarity, NULL) != AD_OK ||
      q < 0.85)
    return 0;
  size_t own = 0;
  for (size_t k = 0; k < n; k++) {
    const Marker *mk = &t->m[group[k]];
    double ratio = part[k].amplitude / mk->contrast_avg;
    if (ratio < 0.5 || ratio > 2.0 || hypot(part[k].u_px - mk->qu, part[k].v_px - mk->qv) > g)
      return 0;
    for (size_t l = k + 1; l < n; l++) {
      const Marker *ml = &t->m[group[l]];
      double d = hypot(part[k].u_px - part[l].u_px, part[k].v_px - part[l].v_px);
      if (d < 0.6 * s || fabs(d - hypot(mk->qu - ml->qu, mk->qv - ml->qv)) > 1.5 * s)
        return 0;
    }
    if (group[k] == i)
      own = k;
  }
  b->u_px = part[own].u_px, b->v_px = part[own].v_px;
  b->radius_px = m->radius_avg, b->quality = q, b->contrast = part[own].amplitude;
  return 1;
}

/* Blob b is round and of marker m's size and contrast (the list above). */
static int looks_like(const AdTracker *t, const Marker *m, const AdBlob *b)
{
  return b->quality >= t->o.min_quality &&
         !(m->radius_avg > 0 && (b->radius_px > t->o.max_size_change * m->radius_avg ||
                                 b->radius_px * t->o.max_size_change < m->radius_avg)) &&
         !(m->contrast_avg > 0 && (b->contrast > 1.5 * fmax(m->contrast_avg, m->contrast_peak) ||
                                   1.5 * b->contrast < m->contrast_avg));
}

/* Blob b (marker i's pick) is the nearest blob to the prediction of a
 * dormant mate predicted more tightly, within 2 σ of it (detected again
 * around that prediction: t->det is overwritten): that mate's index + 1,
 * else 0. */
static int contested(AdTracker *t, size_t i, const AdImage8 *img, const AdBlob *b)
{
  const Marker *m = &t->m[i];
  for (size_t j = 0; j < t->n; j++) {
    const Marker *mj = &t->m[j];
    if (j == i || !mj->dormant || mj->cluster != m->cluster || !isfinite(mj->qu) ||
        !(mj->qs < m->qs))
      continue;
    double dj = hypot(b->u_px - mj->qu, b->v_px - mj->qv);
    if (dj > fmin(2.0 * mj->qs, t->o.max_search_px))
      continue;
    size_t nd = ad_blob_detect(t->det, MAX_DET, img, mj->qu, mj->qv, dj, &t->o.blob,
                               &t->scratch);
    int nearer = 0; /* another blob (not b found again) nearer to it that may be its ball */
    for (size_t k = 0; k < nd && k < MAX_DET; k++) {
      const AdBlob *o = &t->det[k];
      nearer = nearer || (hypot(o->u_px - b->u_px, o->v_px - b->v_px) > b->radius_px &&
                          hypot(o->u_px - mj->qu, o->v_px - mj->qv) < dj &&
                          looks_like(t, mj, o) && ad_trk_blob_owner(t, o->u_px, o->v_px) < 0);
    }
    if (!nearer)
      return (int)j + 1;
  }
  return 0;
}

int ad_trk_pick_blob(AdTracker *t, size_t i, const AdImage8 *img, const double *ouv,
                     const AdTrackPoint *out, AdBlob *pick)
{
  Marker *m = &t->m[i];
  m->pick_contest = 0;
  double g = gate_of(t, m), s = t->scale;
  double r_m = m->radius_avg > 0 ? m->radius_avg : 2.0 * s;
  double radius = fmin(3.0 * g + 3.0 * r_m, t->o.max_search_px);
  if (m->qu < -radius || m->qv < -radius || m->qu > img->width + radius ||
      m->qv > img->height + radius)
    return -1;
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, m->qu, m->qv, radius, &t->o.blob,
                             &t->scratch);
  int k = -1;
  for (size_t j = 0; j < nd && j < MAX_DET; j++)
    if (hypot(t->det[j].u_px - m->qu, t->det[j].v_px - m->qv) <= g) {
      if (k >= 0)
        return -1;
      k = (int)j;
    }
  if (k < 0)
    return -1;
  const AdBlob *b = &t->det[k];
  /* With stereo and the other camera's position of the marker, its ball
   * lies on that position's epipolar line: a blob off it is not one this
   * marker could be instead. */
  double line[3];
  int epi = t->stereo && ouv && isfinite(ouv[0]) && isfinite(ouv[1]) &&
            ad_dlt_epipolar_line(line, &t->other, &t->self, ouv[0], ouv[1]) == AD_OK;
  int merged = 0;
  for (size_t j = 0; j < nd && j < MAX_DET; j++) {
    const AdBlob *o = &t->det[j];
    if ((int)j == k)
      continue;
    if (hypot(o->u_px - b->u_px, o->v_px - b->v_px) < b->radius_px + o->radius_px + s)
      merged = 1; /* touching: merged, or its centroid pulled */
    else if (hypot(o->u_px - m->qu, o->v_px - m->qv) < 2.0 * g + o->radius_px &&
             !explained(t, i, out, o, g) &&
             !(epi && ad_epipolar_distance(line, &t->self, o->u_px, o->v_px) >
                          t->o.epipolar_tolerance_px))
      return -1; /* a blob this marker could be instead */
  }
  if (!looks_like(t, m, b))
    merged = 1;
  if (merged) {
    AdBlob f = *b;
    if (!fit_share(t, i, img, out, g, &f))
      return -1;
    *pick = f;
    return k;
  }
  if (t->owner[ad_trk_blob_id(t, b->u_px, b->v_px)] >= 0)
    return -1;
  double d = hypot(b->u_px - m->qu, b->v_px - m->qv);
  for (size_t j = 0; j < t->n; j++) {
    if (j == i)
      continue;
    const Marker *mj = &t->m[j];
    if (out[j].state != AD_TRACK_LOST && isfinite(out[j].u_px) &&
        hypot(out[j].u_px - b->u_px, out[j].v_px - b->v_px) < b->radius_px + g)
      return -1;
    if (mj->dormant && isfinite(mj->qu) && hypot(mj->qu - b->u_px, mj->qv - b->v_px) < 2.0 * d)
      return -1;
  }
  if (t->stereo && ouv && isfinite(ouv[0]) && isfinite(ouv[1])) {
    if (!epi || ad_epipolar_distance(line, &t->self, b->u_px, b->v_px) > t->o.epipolar_tolerance_px)
      return -1;
  }
  *pick = *b;
  m->pick_contest = contested(t, i, img, pick);
  return k;
}
