/* tracker_doubt.c — a TRACKED position whose blob is more likely a cluster
 * mate's ball, by the other camera's rays (track.h: ad_tracker_pair_step,
 * AD_TRACK_FLAG_SHARED).
 *
 * Where it sits: the last stage of ad_tracker_pair_step (tracker_pair.c),
 * after the confirmation (tracker_confirm.c) and the carry
 * (tracker_carry.c). Like them it changes the frame's outcome only (state
 * and flags), never a tracker's filter, clusters or learnt distances.
 *
 * Why: on a virtual-lab run generated after the rules were tuned (random
 * motion, seed 9) 8 TRACKED positions of the hand were 5–7 px off, each on
 * a neighbour's ball. Camera 1: HA2, found again while HA1 and HA3 were
 * lost, stayed on HA3's ball, which was still (5 frames). Camera 2,
 * backwards: the hand started at once, HA3's prediction fell nearer HA2's
 * ball than its own and HA2 found nothing (1 frame). Camera 2: HA2 and HA3
 * carried swapped, their two balls on one epipolar line (1 frame). In
 * each case the other camera saw the balls right: the blob's ray met the
 * other view's position of the mate better than the marker's own.
 * For marker i TRACKED at x in camera k (not a seed), with a position y_i
 * in the other camera (TRACKED or UNCERTAIN), r_i the two rays' RMS of
 * (x, y_i) and r_j that of (x, y_j) for each cluster mate j with a
 * position y_j there:
 *   - placed by its own blob here: i is doubted when r_i > CONFIRM_RAY_PX
 *     × scale (the rays do not meet) and some mate j not TRACKED here has
 *     r_j < r_i (the blob fits j's ray better: j's ball, j unplaced);
 *   - CARRIED (x is the image of a point on y_i's ray, r_i ≈ 0) with a
 *     mate j CARRIED too at x_j: both are doubted when the swapped
 *     pairing fits the rays nearly as well, r(x, y_j) + r(x_j, y_i) <
 *     r_i + r(x_j, y_j) + 2 CONFIRM_RAY_PX × scale (the two balls lie on
 *     one epipolar line: only the depth from the learnt distances chose
 *     which is which), and x_i and x_j lie more than DOUBT_SWAP_PX × scale
 *     apart (two balls merged into one blob are carried by design);
 *   - with no position in the other camera: i is doubted when its blob's
 *     ray meets, within CONFIRM_RAY_PX × scale, that of a mate j TRACKED
 *     there and not placed here, and the segment's learnt distances from
 *     that point X to the mates seen in both views fit j's and not i's
 *     (distances_say_j: j's ball; with no such evidence, or the other
 *     way round, j's label in the other view may be the wrong one, and
 *     nothing is doubted here: that is the other view's call). Random
 *     lab, seed 13 (generated after the rules above): UA3 on UA2's ball
 *     in camera 1, 4.8–13.5 px off, while camera 2 TRACKED UA2 and had
 *     no UA3.
 * A doubted position becomes UNCERTAIN with flag SHARED (CARRIED cleared).
 * Measured on 44 virtual-lab runs (doc/tracking.md): TRACKED > 3 px off
 * 8 → 0 on seed 9, 0 → 0 on the other 40; 9 positions within 1 px of the
 * truth doubted in all (development worst and median unchanged). */
#include <math.h>
#include <string.h>

#include "tracker_internal.h"

#define DOUBT_SWAP_PX 3.0 /* px at 640 × 480: a swap moves each ball by their distance; within
                            this bar it stays within a confident position's bound (DESIGN §6) */

static int placed(const AdTrackPoint *p)
{
  return p->state != AD_TRACK_LOST && isfinite(p->u_px) && isfinite(p->v_px);
}

/* The segment's learnt distances put the point X at mate j's place, not
 * at marker i's: X within the tolerance of every learnt d_jk (k a mate
 * seen in both views, not j; at least one), and not within that of every
 * learnt d_ik (or none is learnt). */
static int distances_say_j(const AdTracker *t, size_t i, size_t j, AdVec3 X)
{
  int n_i = 0, n_j = 0, fits_i = 1, fits_j = 1;
  for (int a = 0; a < AD_TRK_MAX_ANCHORS; a++) {
    int k = t->mate[i * AD_TRK_MAX_ANCHORS + a];
    double dm, tol;
    if (k < 0 || (size_t)k == j || !t->m[k].X_ok)
      continue;
    double d = ad_v3_norm(ad_v3_sub(X, t->m[k].X_now));
    if (ad_trk_learnt_distance(t, i, (size_t)k, &dm, &tol))
      n_i++, fits_i = fits_i && fabs(d - dm) <= tol;
    if (ad_trk_learnt_distance(t, j, (size_t)k, &dm, &tol))
      n_j++, fits_j = fits_j && fabs(d - dm) <= tol;
  }
  return n_j > 0 && fits_j && !(n_i > 0 && fits_i);
}

/* Marker i of camera k (t its tracker, out its frame, other the other's). */
static int doubted(const AdTracker *t, size_t i, const AdTrackPoint *out,
                   const AdTrackPoint *other)
{
  const AdTrackPoint *p = &out[i];
  if (p->state != AD_TRACK_TRACKED || (p->flags & AD_TRACK_FLAG_SEED) || !placed(p) ||
      !t->stereo || !t->mate)
    return 0;
  double ray = CONFIRM_RAY_PX * t->scale;
  /* No position in the other view: its blob here meets the ray of a mate
   * TRACKED there and not placed here, and the segment's distances say
   * the ball is that mate's. */
  if (!placed(&other[i]))
    return ad_trk_mate_ray_within(t, i, out, other, ray,
                                  AD_TRK_MATE_UNPLACED_HERE | AD_TRK_MATE_TRACKED_THERE,
                                  distances_say_j);
  AdVec3 X;
  double ri = ad_trk_ray_rms(t, p, &other[i], &X);
  if (p->flags & AD_TRACK_FLAG_CARRIED) {
    /* Carried with a mate carried too: the swapped pairing of the two
     * blobs and the other view's two positions fits the rays as well. */
    for (int a = 0; a < AD_TRK_MAX_ANCHORS; a++) {
      int j = t->mate[i * AD_TRK_MAX_ANCHORS + a];
      if (j < 0 || out[j].state != AD_TRACK_TRACKED || !(out[j].flags & AD_TRACK_FLAG_CARRIED) ||
          !placed(&out[j]) || !placed(&other[j]) ||
          hypot(out[j].u_px - p->u_px, out[j].v_px - p->v_px) <= DOUBT_SWAP_PX * t->scale)
        continue;
      double own = ri + ad_trk_ray_rms(t, &out[j], &other[j], &X);
      double swapped =
          ad_trk_ray_rms(t, p, &other[j], &X) + ad_trk_ray_rms(t, &out[j], &other[i], &X);
      if (swapped < own + 2.0 * ray)
        return 1;
    }
    return 0;
  }
  return isfinite(ri) && ri > ray &&
         ad_trk_mate_ray_within(t, i, out, other, ri, AD_TRK_MATE_UNTRACKED_HERE, NULL);
}

int ad_trk_mate_ray_within(const AdTracker *t, size_t i, const AdTrackPoint *out,
                           const AdTrackPoint *other, double bar, unsigned filter,
                           AdTrkMateCheck check)
{
  AdVec3 X;
  for (int a = 0; t->mate && a < AD_TRK_MAX_ANCHORS; a++) {
    int j = t->mate[i * AD_TRK_MAX_ANCHORS + a];
    if (j < 0 || !placed(&other[j]) ||
        ((filter & AD_TRK_MATE_UNTRACKED_HERE) && out[j].state == AD_TRACK_TRACKED) ||
        ((filter & AD_TRK_MATE_UNPLACED_HERE) && placed(&out[j])) ||
        ((filter & AD_TRK_MATE_TRACKED_THERE) && other[j].state != AD_TRACK_TRACKED))
      continue;
    if (ad_trk_ray_rms(t, &out[i], &other[j], &X) < bar &&
        (!check || check(t, i, (size_t)j, X)))
      return 1;
  }
  return 0;
}

void ad_trk_doubt(AdTracker *const t[2], AdTrackPoint *const out[2], unsigned char *scratch)
{
  if (!t[0]->stereo || !t[1]->stereo || !t[0]->mate || !t[1]->mate)
    return;
  size_t n = t[0]->n;
  /* Decided on the frame as the earlier stages left it, then applied. */
  unsigned char *mark[2] = {scratch, scratch + n};
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++)
      mark[k][i] = (unsigned char)doubted(t[k], i, out[k], out[1 - k]);
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++)
      if (mark[k][i]) {
        out[k][i].state = AD_TRACK_UNCERTAIN;
        out[k][i].flags = (out[k][i].flags & ~(unsigned)AD_TRACK_FLAG_CARRIED) |
                          AD_TRACK_FLAG_SHARED;
      }
}
