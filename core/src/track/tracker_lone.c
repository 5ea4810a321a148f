/* tracker_lone.c — a ball found again while its whole segment is lost in
 * both views kept UNCERTAIN until something confirms it (track.h:
 * ad_tracker_pair_step, AD_TRACK_FLAG_REACQUIRED).
 *
 * Where it sits: the last stage of ad_tracker_pair_step (tracker_pair.c),
 * after the doubt (tracker_doubt.c). Like the confirm, carry and doubt
 * stages it changes the frame's outcome only (state and flags) and keeps
 * one number per marker (lone); filters, clusters and learnt distances
 * are left alone. tracker_pair.c does not hand a lone position to the
 * other camera (ad_trk_is_lone): its epipolar line would lead that camera
 * to the same wrong ball, and the two would then agree. (In the frame of
 * the return itself it is handed over: track19's ad_trk_lone_here, which
 * held it back there too, had no test that failed without it, changed
 * none of the 68 virtual-lab runs' tracks and was removed, track20; on
 * the fresh random lab s17 its removal gave 9 more rows within 1 px and
 * none wrong; doc/tracking.md.)
 *
 * Why: on a virtual-lab run generated after the rules were tuned (random
 * motion, seed 11, camera 1 backwards) the forearm was lost in both
 * views; FA3 was found again on FA2's ball (0.5 px from FA2's truth,
 * 15.7 px from its own) and followed TRACKED, 14.5–16.5 px off (65 rows
 * more than 3 px off). Nothing could tell: no mate was seen in either view, and camera 2
 * had none of the forearm. A ball found again alone has only its own 2D
 * prediction, made across the whole loss, to say which ball it is; a
 * neighbour's ball lies one spacing away, inside that prediction's gate.
 *
 * The rule, for marker i with cluster mates in camera k: it returns when
 * it is re-locked (TRACKED, RELOCKED; tracker_reacquire.c) on a blob at
 * the place its neighbouring segment predicted (none of its own mates was
 * seen in this view: q_next). That prediction crosses a joint whose angle
 * changed during the loss, so it can be a ball spacing off; a prediction
 * from its own mates or its own filter cannot be lone.
 * Its return is lone when some mate is followed (seeded and not stopped
 * for good: active or searching, in either view) and none is anchored
 * now: TRACKED in either view and neither returning now nor lone. Mates
 * not followed at all (not seeded in this run, as in the digitiser's runs
 * of a few markers) say nothing about where the segment is. A lone
 * marker stays lone until
 *   (a) the other camera has it TRACKED, not lone there too, and the two
 *       rays meet within CONFIRM_RAY_PX × scale (the confirmation's bar),
 *       no mate's position there meeting its ray better (tracker_doubt.c's
 *       test, ad_trk_mate_ray_within): an independent view of the same
 *       ball (two lone returns of one frame, each on the neighbour's ball
 *       at its view's prediction, meet as well: test_tracker_lone.c's
 *       variant with B back in both views); or
 *   (b) its mates TRACKED in this view (anchored, or found again too)
 *       predict it (its cluster's 2D offsets, ad_trk_rigid_predict) within
 *       LONE_RIGID_PX × scale: the segment is seen again and the ball sits
 *       where the segment puts it, not a spacing away (a ball on its
 *       neighbour's would need the neighbour one spacing off too, along
 *       the same line);
 * or until it has no position (LOST) or is seeded again. In the frames
 * where one camera has no frame (the other started later, or stopped
 * earlier) only that camera's view counts, and only (b) can confirm.
 * While lone, a TRACKED position becomes UNCERTAIN, flag REACQUIRED (found
 * again after lost frames: not yet trusted); the tracker still follows
 * it.
 * Measured on 52 virtual-lab runs (doc/tracking.md): TRACKED > 3 px off
 * 65 → 0 on seed 11, 0 → 0 on the other 48; no other row changes. A
 * broader first rule (any marker TRACKED again after a loss or an
 * UNCERTAIN frame) removed the 65 too but cost 130 positions within 1 px
 * and the demo store's dynamic trial 4 clicks and 194 Enter presses. */
#include <math.h>

#include "tracker_internal.h"

#define LONE_RIGID_PX 2.0 /* px at 640 × 480: a neighbour's ball lies one spacing away (5 px
                            and more where two balls are imaged apart); chosen, not tuned */

static int tracked(const AdTrackPoint *p)
{
  return p->state == AD_TRACK_TRACKED && isfinite(p->u_px) && isfinite(p->v_px);
}

/* Re-locked (tracker_reacquire.c) where the next segment predicted it. */
static int returns(const Marker *m, const AdTrackPoint *p)
{
  return tracked(p) && (p->flags & AD_TRACK_FLAG_RELOCKED) && !(p->flags & AD_TRACK_FLAG_SEED) &&
         m->q_next;
}

/* Marker j anchors its segment now in a view of have (returning: the
 * markers returning this frame, by view). */
static int anchored(AdTracker *const t[2], AdTrackPoint *const out[2], const int have[2],
                    unsigned char *const returning[2], size_t j)
{
  for (int k = 0; k < 2; k++)
    if (have[k] && tracked(&out[k][j]) && !returning[k][j] && !t[k]->m[j].lone)
      return 1;
  return 0;
}

/* Marker j is followed or searched for in a view of have (seeded in this
 * run and not stopped for good). */
static int followed(AdTracker *const t[2], const int have[2], size_t j)
{
  for (int k = 0; k < 2; k++)
    if (have[k] && (t[k]->m[j].active || t[k]->m[j].dormant))
      return 1;
  return 0;
}

/* (a): the other camera's TRACKED position of i, not lone there too,
 * meets its ray, no mate's there meets it better. */
static int rays_meet(const AdTracker *t, size_t i, const AdTrackPoint *out,
                     const AdTracker *ot, const AdTrackPoint *other)
{
  if (!tracked(&other[i]) || !t->stereo || ot->m[i].lone)
    return 0;
  AdVec3 X;
  double ri = ad_trk_ray_rms(t, &out[i], &other[i], &X);
  return ri <= CONFIRM_RAY_PX * t->scale &&
         !ad_trk_mate_ray_within(t, i, out, other, ri, AD_TRK_MATE_ANY, NULL);
}

/* (b): its mates TRACKED in this view predict it where it is. */
static int segment_agrees(const AdTracker *t, size_t i, const AdTrackPoint *out)
{
  double u, v, s;
  return ad_trk_rigid_predict(t, i, out, &u, &v, &s) == 1 &&
         hypot(out[i].u_px - u, out[i].v_px - v) <= LONE_RIGID_PX * t->scale;
}

void ad_trk_lone(AdTracker *const t[2], AdTrackPoint *const out[2], const int have[2],
                 unsigned char *scratch)
{
  if (!t[0]->clusters || !t[1]->clusters)
    return;
  size_t n = t[0]->n;
  unsigned char *returning[2] = {scratch, scratch + n};
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++) {
      Marker *m = &t[k]->m[i];
      const AdTrackPoint *p = &out[k][i];
      returning[k][i] = 0;
      if (!have[k])
        continue;
      returning[k][i] = (unsigned char)returns(m, p);
      if (p->state == AD_TRACK_LOST || (p->flags & AD_TRACK_FLAG_SEED))
        m->lone = 0;
    }
  /* New lone returns: no mate anchored in the views of this frame. */
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++) {
      Marker *m = &t[k]->m[i];
      if (!returning[k][i] || m->lone || m->cluster < 0)
        continue;
      int mates = 0, anchors = 0;
      for (size_t j = 0; j < n; j++)
        if (j != i && m->cluster == t[k]->m[j].cluster)
          mates += followed(t, have, j), anchors += anchored(t, out, have, returning, j);
      m->lone = mates > 0 && anchors == 0;
    }
  /* Confirmed, else UNCERTAIN: decided on the frame as it came in. */
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; have[k] && i < n; i++) {
      Marker *m = &t[k]->m[i];
      if (m->lone && tracked(&out[k][i]) &&
          ((have[1 - k] && rays_meet(t[k], i, out[k], t[1 - k], out[1 - k])) ||
           segment_agrees(t[k], i, out[k])))
        m->lone = 2; /* confirmed this frame; cleared below (both views decided first) */
    }
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; have[k] && i < n; i++) {
      Marker *m = &t[k]->m[i];
      if (m->lone == 2)
        m->lone = 0;
      else if (m->lone && tracked(&out[k][i])) {
        out[k][i].state = AD_TRACK_UNCERTAIN;
        out[k][i].flags = (out[k][i].flags & ~(unsigned)(AD_TRACK_FLAG_RELOCKED |
                                                          AD_TRACK_FLAG_CONFIRMED |
                                                          AD_TRACK_FLAG_CARRIED)) |
                          AD_TRACK_FLAG_REACQUIRED;
      }
    }
}

int ad_trk_is_lone(const AdTracker *t, size_t i)
{
  return t->m[i].lone != 0;
}
