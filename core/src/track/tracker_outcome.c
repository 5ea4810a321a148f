/* tracker_outcome.c — the tracker's outcome stage (track.h, tracker.c):
 * after the matching (tracker_match.c) and the rigid clusters
 * (tracker_rigid.c), each marker's state for the frame — TRACKED,
 * UNCERTAIN or LOST —, the filter update from a confident match only,
 * the loose follow of a close call, coasting on the stereo, cluster or
 * merged-pair prediction, and the stop rule (see tracker.c's top comment).
 */
#include <math.h>
#include <string.h>

#include "armdyn/reconstruct.h"
#include "tracker_internal.h"

/* With stereo, the 3D point of a confident match (this camera's (u, v),
 * the other camera's ouv), kept for the next frames' prediction. */
void ad_trk_remember_3d(AdTracker *t, Marker *m, double u, double v, const double *ouv)
{
  if (!t->stereo || !ouv || !isfinite(ouv[0]) || !isfinite(ouv[1]))
    return;
  AdDltCamera cams[2] = {t->self, t->other};
  double uv[4] = {u, v, ouv[0], ouv[1]};
  AdReconOptions ro = ad_recon_default_options();
  AdVec3 X;
  int nv = 0;
  if (ad_recon_point(&X, NULL, &nv, cams, 2, uv, &ro) != AD_OK || nv < 2 || !ad_v3_isfinite(X))
    return;
  m->X[1] = m->X[0], m->X_step[1] = m->X_step[0];
  m->X[0] = X, m->X_step[0] = t->step;
  m->n_X = m->n_X < 2 ? m->n_X + 1 : 2;
}

/* The first frame after a seed, a close call (ad_trk_close_call) whose
 * blob is still where the marker was seeded, within the likelihood's floor
 * (0.75 px at 640 × 480): only the seed's wide velocity prior made the
 * neighbour's blob a rival (a swap would need both markers to jump by
 * their spacing in one frame while this one's blob stayed put), so the
 * still marker is TRACKED. Without this, a still marker with a neighbour
 * a few pixels away was UNCERTAIN (SHARED) right after every seed, and the
 * digitiser stops a marker there. */
static int still_after_seed(const AdTracker *t, const Marker *m, int index)
{
  if (!ad_trk_close_call(t, m, index) || m->rigid_settled || m->pair_now)
    return 0;
  const AdBlob *b = &m->cand[m->assigned].blob;
  double still = 0.5 * t->o.min_search_px / t->o.gate_sigma;
  return hypot(b->u_px - m->cu, b->v_px - m->cv) <= still;
}

/* Writes the outcome of marker i and updates its filter from a confident
 * match only. An UNCERTAIN blob is not used even weakly: a marker that
 * another blob passes over would be dragged along by the merged centroid
 * (tried: the passing blob was then followed with confidence). */
void ad_trk_conclude(AdTracker *t, size_t i, const double *ouv, AdTrackPoint *p)
{
  Marker *m = &t->m[i];
  const unsigned bad = AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_QUALITY | AD_TRACK_FLAG_SHARED |
                       AD_TRACK_FLAG_JUMP;
  double r2 = t->o.measurement_noise_px * t->o.measurement_noise_px;
  int fresh = m->fresh;
  m->fresh = 0;
  if (fresh && still_after_seed(t, m, (int)i))
    m->flags &= ~(unsigned)(AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_SHARED);
  p->predicted_u_px = m->cu, p->predicted_v_px = m->cv;
  p->flags = m->flags | (m->rigid_settled || m->rigid_now ? AD_TRACK_FLAG_RIGID : 0u);
  if (m->assigned >= 0) {
    const AdBlob *b = &m->cand[m->assigned].blob;
    p->u_px = b->u_px, p->v_px = b->v_px, p->radius_px = b->radius_px, p->quality = b->quality;
    if (!(m->flags & bad)) {
      ad_trk_kf_update(t, m, b->u_px, b->v_px, r2);
      ad_trk_look_learn(m, b, 0);
      if (m->blind_run >= 1)
        m->reacquire_left = m->rigid_settled ? 0 : t->o.reacquire_frames;
      m->lost_run = m->blind_run = m->hidden_run = 0;
      if (m->reacquire_left > 0) {
        m->reacquire_left--;
        p->flags |= AD_TRACK_FLAG_REACQUIRED;
        p->state = AD_TRACK_UNCERTAIN;
      } else {
        p->state = AD_TRACK_TRACKED;
        ad_trk_remember_3d(t, m, b->u_px, b->v_px, ouv);
      }
      return;
    }
    p->state = AD_TRACK_UNCERTAIN;
  } else {
    p->state = AD_TRACK_LOST;
    p->u_px = p->v_px = p->radius_px = NAN;
    p->quality = 0.0;
  }
  if (ad_trk_close_call(t, m, (int)i)) {
    /* Only another marker's or blob's nearness: its own clean blob is
     * followed (loosely: r × 2) so that the gate shrinks and the call can
     * be made; the frame stays UNCERTAIN and it still stops in time. */
    const AdBlob *b = &m->cand[m->assigned].blob;
    ad_trk_kf_update(t, m, b->u_px, b->v_px, 4.0 * r2);
    if (++m->lost_run > t->o.max_lost_frames && !m->stereo_now && !m->rigid_now)
      ad_trk_stop(t, m, p);
    return;
  }
  if (m->pair_now)
    ad_trk_kf_update(t, m, m->pu, m->pv, m->ps * m->ps); /* its share of a merged blob */
  else if (m->rigid_now && !(m->stereo_now && m->rs * m->rs > 4.0))
    ad_trk_kf_update(t, m, m->ru, m->rv, m->rs * m->rs); /* coast on the cluster's */
  else if (isfinite(m->cu) && (m->cu != m->x[0][0] || m->cv != m->x[1][0]))
    ad_trk_kf_update(t, m, m->cu, m->cv, 4.0); /* coast on the stereo prediction */
  m->blind_run++;
  if (m->assigned < 0)
    m->hidden_run++;
  /* With the other camera's fresh 3D prediction the marker keeps going along it;
   * alone, a marker unseen for more than a few frames could come back on
   * any marker-like blob that has drifted into its widening gate. */
  ++m->lost_run;
  if (!m->stereo_now && !m->rigid_now && !m->pair_now &&
      (m->lost_run > t->o.max_lost_frames || m->hidden_run > t->o.max_blind_frames))
    ad_trk_stop(t, m, p);
  else if (m->rigid_now && !m->stereo_now && t->o.relock_frames > 0 &&
           m->rs > 3.0 * t->scale && m->lost_run > t->o.max_lost_frames)
    /* Carried by its mates on an offset gone stale while no blob was
     * clean enough to settle it: searched for instead (tracker_reacquire.c),
     * re-locked once its blob is clean and steady again. */
    ad_trk_stop(t, m, p);
}

