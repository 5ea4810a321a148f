/* tracker_confirm.c — an UNCERTAIN position confirmed by both cameras and
 * its rigid segment (track.h: ad_tracker_pair_step, AD_TRACK_FLAG_CONFIRMED).
 *
 * Where it sits: the last stage of ad_tracker_pair_step (tracker_pair.c),
 * after both cameras have stepped the frame and the two views' joint
 * search (tracker_pair_joint.c) has run. It changes the frame's outcome
 * only (state and flag), never a tracker's filter, clusters or learnt
 * distances: what the next frames see is what they saw before.
 *
 * Why: measured on the virtual lab (8 runs, no click after the seeds),
 * ≈ 570 positions within 1 px of the truth are UNCERTAIN — the blob's
 * contrast or size changed (QUALITY), the marker was just found again
 * (REACQUIRED), the blob sat at the gate's edge (JUMP) — and count as
 * misses. Each rule is right to doubt a single view; the other view and
 * the segment's rigidity are independent evidence. Marker i's UNCERTAIN
 * position x in camera k becomes TRACKED (flag CONFIRMED, its other flags
 * kept) only when all of these hold:
 *   1. its flags are at most QUALITY, REACQUIRED, JUMP and RIGID (never
 *      SHARED, SPLIT, AMBIGUOUS, EPIPOLAR, a seed, a stop);
 *   2. the other camera has i TRACKED this frame, and the two rays meet:
 *      the triangulated point X_i (ad_recon_point) reprojects within
 *      CONFIRM_RAY_PX × scale (RMS of both views) — x lies on the other
 *      camera's epipolar line;
 *   3. every cluster mate j of i TRACKED in both views (at least one) is
 *      at its learnt 3D distance: | |X_i − X_j| − d_ij | ≤ δ_ij
 *      (ad_trk_learnt_distance: max(3 %, 3 σ)); none breaks it. The
 *      ray condition fixes x across the epipolar line, the distances along
 *      it (a shift along the line moves X_i in depth);
 *   4. no other marker's position (TRACKED or UNCERTAIN; a LOST one's
 *      prediction) in camera k is within CONFIRM_APART × (r_i + r_j) of x
 *      (radii of their blobs, at least 2 px × scale each): the blob is not
 *      shared with another ball. When x's blob has marker i's own size
 *      (radius ≤ CONFIRM_OWN_SIZE × its running radius: one ball, not two
 *      merged), only a position within CONFIRM_SAME_SPOT × (r_i + r_j)
 *      counts (the other marker on this very blob; a LOST one's
 *      prediction still within CONFIRM_APART): the hand's balls sit
 *      1–1.5 × their radii apart and each is its own blob.
 * The rule reads the frame's positions as the steps left them, so a
 * position confirmed here does not confirm another.
 * Measured (8 virtual-lab runs, README "Tracking and synchronisation"):
 * 187 positions confirmed, all within 1 px of the truth (164 within
 * 0.5 px). The margins: with the nearest other marker allowed at 1.0 ×
 * the radii instead of 1.5 ×, 4 confirmed positions were 1.0–1.9 px off
 * (FA3 of the reach next to the hand); asking two mates instead of one
 * confirmed 105; the ray's 0.5 px or 1 px changed nothing.
 * The one-ball case and the LOST predictions (track12): the 8 runs 244 →
 * 237 misses; on 24 runs the rules were not developed on (other seeds,
 * the random motion, MJPEG) 10 123 → 10 055 misses and TRACKED 1–3 px off
 * 51 → 49. Without the LOST predictions (the old rule too) a ball merged
 * with a LOST neighbour was confirmed 1.9 px off (test_tracker_carry.c's
 * test_near: the neighbour had no position to count); the nearest
 * other marker at 1.0 × the radii without the size test confirmed 1.4 px
 * off on those 24 runs. */
#include <math.h>

#include "armdyn/reconstruct.h"
#include "tracker_internal.h"

#define CONFIRM_APART 1.5   /* sum of the radii: the nearest other marker */
#define CONFIRM_OWN_SIZE 1.1  /* × the running radius: a blob of one ball (tracker_look.c's bar) */
#define CONFIRM_SAME_SPOT 0.5 /* sum of the radii: another marker on the same blob */
#define CONFIRM_MIN_MATES 1

static const unsigned allowed = AD_TRACK_FLAG_QUALITY | AD_TRACK_FLAG_REACQUIRED |
                                AD_TRACK_FLAG_JUMP | AD_TRACK_FLAG_RIGID;

double ad_trk_ray_rms(const AdTracker *t, const AdTrackPoint *here, const AdTrackPoint *there,
                      AdVec3 *X)
{
  AdDltCamera cams[2] = {t->self, t->other};
  AdReconOptions ro = ad_recon_default_options();
  double uv[4] = {here->u_px, here->v_px, there->u_px, there->v_px}, res = NAN;
  int nv = 0;
  if (ad_recon_point(X, &res, &nv, cams, 2, uv, &ro) != AD_OK || nv != 2 ||
      !ad_v3_isfinite(*X) || !isfinite(res))
    return INFINITY;
  return res;
}

int ad_trk_meet(const AdTracker *t, const AdTrackPoint *here, const AdTrackPoint *there,
                double max_px, AdVec3 *X)
{
  return ad_trk_ray_rms(t, here, there, X) <= max_px;
}

static double blob_radius(const AdTracker *t, const AdTrackPoint *p)
{
  return fmax(isfinite(p->radius_px) ? p->radius_px : 0.0, 2.0 * t->scale);
}

/* Condition 4: no other marker's position near marker i's in this view;
 * only on the same spot when i's blob has i's own size (one ball). */
static int apart(const AdTracker *t, size_t i, const AdTrackPoint *out)
{
  double ri = blob_radius(t, &out[i]), own = t->m[i].radius_avg;
  int one_ball = own > 0 && out[i].radius_px <= CONFIRM_OWN_SIZE * own;
  double near = one_ball ? CONFIRM_SAME_SPOT : CONFIRM_APART;
  for (size_t j = 0; j < t->n; j++) {
    int lost = out[j].state == AD_TRACK_LOST;
    double uj = lost ? out[j].predicted_u_px : out[j].u_px;
    double vj = lost ? out[j].predicted_v_px : out[j].v_px;
    if (j == i || !isfinite(uj) || !isfinite(vj))
      continue;
    double d = hypot(uj - out[i].u_px, vj - out[i].v_px);
    if (d < (lost ? CONFIRM_APART : near) * (ri + blob_radius(t, &out[j])))
      return 0;
  }
  return 1;
}

/* Conditions 1–4 for marker i of camera k (t its tracker, out its frame,
 * other the other camera's frame). */
static int confirmed(const AdTracker *t, size_t i, const AdTrackPoint *out,
                     const AdTrackPoint *other)
{
  const AdTrackPoint *p = &out[i];
  if (p->state != AD_TRACK_UNCERTAIN || (p->flags & ~allowed) || !isfinite(p->u_px) ||
      other[i].state != AD_TRACK_TRACKED || !t->stereo || !t->mate)
    return 0;
  AdVec3 Xi;
  if (!ad_trk_meet(t, p, &other[i], CONFIRM_RAY_PX * t->scale, &Xi) || !apart(t, i, out))
    return 0;
  int held = 0;
  for (int a = 0; a < AD_TRK_MAX_ANCHORS; a++) {
    int j = t->mate[i * AD_TRK_MAX_ANCHORS + a];
    if (j < 0 || out[j].state != AD_TRACK_TRACKED || other[j].state != AD_TRACK_TRACKED)
      continue;
    AdVec3 Xj;
    double mean, tol;
    if (!ad_trk_learnt_distance(t, i, (size_t)j, &mean, &tol))
      return 0;
    if (!ad_trk_meet(t, &out[j], &other[j], CONFIRM_RAY_PX * t->scale, &Xj) ||
        fabs(ad_v3_norm(ad_v3_sub(Xi, Xj)) - mean) > tol)
      return 0;
    held++;
  }
  return held >= CONFIRM_MIN_MATES;
}

void ad_trk_confirm(AdTracker *const t[2], AdTrackPoint *const out[2], unsigned char *scratch)
{
  if (!t[0]->stereo || !t[1]->stereo)
    return;
  size_t n = t[0]->n;
  /* Decided on the steps' states first, then applied. */
  unsigned char *mark[2] = {scratch, scratch + n};
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++)
      mark[k][i] = (unsigned char)confirmed(t[k], i, out[k], out[1 - k]);
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++)
      if (mark[k][i]) {
        out[k][i].state = AD_TRACK_TRACKED;
        out[k][i].flags |= AD_TRACK_FLAG_CONFIRMED;
      }
}
