/* tracker_pair.c — the two cameras of a trial tracked together
 * (track.h: ad_tracker_pair_new, ad_tracker_pair_step).
 *
 * Where it sits: above ad_tracker_step (tracker.c), for callers that have
 * both videos (the digitiser's tracking run, bench-track-vlab). Each
 * camera's tracker takes the other camera's positions of the same frame
 * (other_uv: its epipolar line, its 3D prediction of a marker hidden here,
 * the 3D distances that re-acquire a searching marker —
 * tracker_stereo_rigid.c). Stepping one camera after the other would give
 * that help to the second one only; so each frame
 *   1. camera a (alternately 0 and 1) is stepped alone, its state kept;
 *   2. camera b is stepped with a's TRACKED positions of this frame;
 *   3. a is put back as it was and stepped again with b's TRACKED
 *      positions.
 * Only TRACKED positions are handed over (an UNCERTAIN one may be another
 * marker's blob). Costs one and a half camera steps per camera. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tracker_internal.h"

struct AdTrackerPair {
  AdTracker *t[2];
  size_t n;
  Marker *saved;
  double *uv; /* n × 2 px */
  unsigned char *mark; /* 2 n: the scratch of tracker_confirm.c, tracker_carry.c,
                          tracker_doubt.c and tracker_lone.c */
  double *carry_uv;    /* 4 n px: tracker_carry.c's scratch */
  long steps;
};

AdTrackerPair *ad_tracker_pair_new(AdTracker *camera0, AdTracker *camera1)
{
  if (!camera0 || !camera1 || camera0 == camera1 || camera0->n != camera1->n)
    return NULL;
  AdTrackerPair *p = calloc(1, sizeof *p);
  if (!p)
    return NULL;
  p->t[0] = camera0, p->t[1] = camera1, p->n = camera0->n;
  p->saved = malloc(p->n * sizeof *p->saved);
  p->uv = malloc(2 * p->n * sizeof *p->uv);
  p->mark = malloc(2 * p->n + 1);
  p->carry_uv = malloc(4 * p->n * sizeof *p->carry_uv);
  if (!p->saved || !p->uv || !p->mark || !p->carry_uv) {
    ad_tracker_pair_free(p);
    return NULL;
  }
  return p;
}

void ad_tracker_pair_free(AdTrackerPair *p)
{
  if (!p)
    return;
  free(p->saved);
  free(p->uv);
  free(p->mark);
  free(p->carry_uv);
  free(p);
}

/* The TRACKED positions of out (camera t's), NaN elsewhere and where t
 * waits for a lone return's confirmation (tracker_lone.c: handed over,
 * its epipolar line would lead the other camera's search to the same
 * wrong ball, and rule (a) would then confirm it). */
static void sure_positions(const AdTrackerPair *p, const AdTracker *t, const AdTrackPoint *out)
{
  for (size_t i = 0; i < p->n; i++) {
    int sure = out[i].state == AD_TRACK_TRACKED && !ad_trk_is_lone(t, i);
    p->uv[2 * i] = sure ? out[i].u_px : (double)NAN;
    p->uv[2 * i + 1] = sure ? out[i].v_px : (double)NAN;
  }
}

AdStatus ad_tracker_pair_step(AdTrackerPair *p, const AdImage8 *const frame[2],
                              const long frame_index[2], AdTrackPoint *const out[2],
                              AdError *err)
{
  if (!frame[0] || !frame[1]) { /* one camera has no such frame: the other alone */
    int c = frame[0] ? 0 : 1, have[2] = {c == 0, c == 1};
    if (!frame[c])
      return AD_OK;
    AdStatus st = ad_tracker_step(p->t[c], frame[c], frame_index[c], NULL, out[c], err);
    if (st == AD_OK) /* a ball found again alone (tracker_lone.c), this view only */
      ad_trk_lone(p->t, out, have, p->mark);
    return st;
  }
  int a = (int)(p->steps++ % 2), b = 1 - a;
  AdTracker *ta = p->t[a];
  long step = ta->step;
  int width = ta->width, height = ta->height;
  memcpy(p->saved, ta->m, p->n * sizeof *p->saved);
  AdStatus st = ad_tracker_step(ta, frame[a], frame_index[a], NULL, out[a], err);
  if (st != AD_OK)
    return st;
  sure_positions(p, ta, out[a]);
  if ((st = ad_tracker_step(p->t[b], frame[b], frame_index[b], p->uv, out[b], err)) != AD_OK)
    return st;
  /* Back to before step 1 (the clusters' history slot of this step is
   * written again by the step below). */
  memcpy(ta->m, p->saved, p->n * sizeof *p->saved);
  ta->step = step, ta->width = width, ta->height = height;
  sure_positions(p, p->t[b], out[b]);
  if ((st = ad_tracker_step(ta, frame[a], frame_index[a], p->uv, out[a], err)) != AD_OK)
    return st;
  /* A segment lost in both views: searched in both (tracker_pair_joint.c),
   * near its predictions or on the spheres about its joint centres, which
   * it learns first (tracker_joint_centre.c). */
  ad_trk_pair_joint(p->t, frame, out);
  /* An UNCERTAIN position both views and its segment confirm (tracker_confirm.c). */
  ad_trk_confirm(p->t, out, p->mark);
  /* One not placed in a view, carried by the other and its segment (tracker_carry.c). */
  ad_trk_carry(p->t, frame, out, p->mark, p->carry_uv);
  /* A TRACKED blob the other view says is a neighbour's (tracker_doubt.c). */
  ad_trk_doubt(p->t, out, p->mark);
  /* A segment's handedness flipped: two of its labels swapped (tracker_pair_hand.c). */
  ad_trk_hand_flip(p->t, out);
  /* A ball found again alone, not yet confirmed (tracker_lone.c). */
  ad_trk_lone(p->t, out, (const int[2]){1, 1}, p->mark);
  return AD_OK;
}
