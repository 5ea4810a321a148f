/* tracker_reacquire.c — automatic re-acquisition of a stopped marker
 * (track.h: AD_TRACK_FLAG_SEARCHING, AD_TRACK_FLAG_RELOCKED,
 * relock_frames): the watch over the frames and the re-lock.
 *
 * Where it sits: the outcome stage (tracker_outcome.c) stops a marker lost
 * for too long through ad_trk_stop; ad_tracker_step calls
 * ad_trk_reacquire after every marker's outcome, before the clean
 * positions are recorded for the clusters (tracker_rigid.c). Its stages,
 * one file each:
 *   1. where the marker is predicted (tracker_reacquire_predict.c: its
 *      cluster mates in this view, the other camera's ray and the mates'
 *      3D distances, the neighbouring segment in 3D — tracker_next3d.c);
 *   2. which blob there may be it (tracker_reacquire_pick.c);
 *   3. here: the blob watched over consecutive frames, a segment predicted
 *      from the next one found together, and the re-lock.
 *
 * A marker with a rigid cluster does not stop for good: it goes dormant
 * (LOST, SEARCHING — no position, a gap) and its place is predicted every
 * frame. It is re-locked (TRACKED, RELOCKED; followed again by the filter
 * from there) once, for relock_frames consecutive frames, exactly one blob
 * that may be it (stage 2) lay within the gate of the prediction, and its
 * offset from the prediction changed by at most 0.5 px (× the frame's
 * scale against 640 × 480) from one frame to the next: a blob that moves
 * with the segment, not a still spot of the background the prediction
 * sweeps past. Only the last of those frames is TRACKED; the ones before
 * stay gaps. */
#include <math.h>
#include <string.h>

#include "tracker_internal.h"

void ad_trk_stop(AdTracker *t, Marker *m, AdTrackPoint *p)
{
  m->active = 0;
  if (t->o.relock_frames > 0 && t->clusters && m->cluster >= 0) {
    m->dormant = 1;
    m->relock_run = 0;
    p->flags |= AD_TRACK_FLAG_SEARCHING;
  } else {
    p->flags |= AD_TRACK_FLAG_STOPPED;
  }
}

int ad_tracker_searching(const AdTracker *t, size_t marker)
{
  return marker < t->n && t->m[marker].dormant;
}

/* Marker i found again on blob b: followed from here, moving as b did. */
void ad_trk_relock(AdTracker *t, size_t i, const AdBlob *b, const double *ouv, AdTrackPoint *p)
{
  Marker *m = &t->m[i];
  double vu = b->u_px - m->relock_u, vv = b->v_px - m->relock_v, sv = 0.5 * t->scale;
  ad_trk_kf_init(t, m, b->u_px, b->v_px);
  m->x[0][1] = vu, m->x[1][1] = vv;
  m->P[0][1][1] = m->P[1][1][1] = sv * sv;
  m->active = 1;
  m->dormant = 0;
  m->lost_run = m->blind_run = m->hidden_run = m->reacquire_left = 0;
  m->fresh = 0;
  m->n_X = 0;
  /* Brighter than its running contrast (taken up to its peak, pick_blob):
   * its own contrast from here, else every next frame's blob would be a
   * contrast change (QUALITY) again. */
  ad_trk_look_learn(m, b, m->contrast_avg > 0 && b->contrast > 1.5 * m->contrast_avg);
  t->owner[ad_trk_blob_id(t, b->u_px, b->v_px)] = (int)i;
  p->state = AD_TRACK_TRACKED;
  p->flags = AD_TRACK_FLAG_RELOCKED | AD_TRACK_FLAG_RIGID;
  p->u_px = b->u_px, p->v_px = b->v_px, p->radius_px = b->radius_px, p->quality = b->quality;
  ad_trk_remember_3d(t, m, b->u_px, b->v_px, ouv);
}

/* Markers of cluster c predicted from the next segment (its own markers
 * all dormant or unresolved) are found together or not at all: each
 * dormant one has its blob, and their offsets from the predictions agree
 * within 1 px × scale — the segment moved against the next one (its joint
 * turned) by a shift the predictions share, not by a turn, and no marker
 * took a mate's blob (that offset would differ by their spacing). */
static void check_together(AdTracker *t, int c)
{
  size_t n = 0;
  double su = 0, sv = 0;
  int all = 1;
  for (size_t i = 0; i < t->n; i++) {
    const Marker *m = &t->m[i];
    if (!m->dormant || m->cluster != c || !m->q_next)
      continue;
    n++;
    all = all && m->pick_ok;
    if (m->pick_ok)
      su += m->pick.u_px - m->qu, sv += m->pick.v_px - m->qv;
  }
  if (n == 0)
    return;
  int ok = all && n >= 2;
  for (size_t i = 0; ok && i < t->n; i++) {
    const Marker *m = &t->m[i];
    if (m->dormant && m->cluster == c && m->q_next)
      ok = hypot(m->pick.u_px - m->qu - su / (double)n, m->pick.v_px - m->qv - sv / (double)n) <=
           t->scale;
  }
  /* Not together: only a marker whose blob lies right at its prediction
   * (within 1 px × scale) may be taken up alone. */
  for (size_t i = 0; !ok && i < t->n; i++) {
    Marker *m = &t->m[i];
    if (m->dormant && m->cluster == c && m->q_next &&
        !(m->pick_ok && hypot(m->pick.u_px - m->qu, m->pick.v_px - m->qv) <= t->scale))
      m->pick_ok = 0;
  }
}

void ad_trk_reacquire(AdTracker *t, const AdImage8 *img, const double *other_uv,
                      AdTrackPoint *out)
{
  int any = 0, max_c = -1;
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    m->qu = m->qv = m->qs = NAN;
    m->q_next = m->pick_ok = m->joint_now = 0;
    if (!m->dormant)
      continue;
    any = 1;
    max_c = m->cluster > max_c ? m->cluster : max_c;
    int how = ad_trk_rigid_predict(t, i, out, &m->qu, &m->qv, &m->qs);
    if (!how)
      m->qu = m->qv = m->qs = NAN;
    /* The other camera's ray and the mates' 3D distances, where they fix
     * the place (tracker_stereo_rigid.c), come before the 2D prediction. */
    double suv[4], ss = NAN;
    int ns = ad_trk_stereo_predict(t, i, other_uv ? other_uv + 2 * i : NULL, !how, suv, &ss);
    if (ns == 2)
      ns = ad_trk_one_place(t, img, suv, ss);
    if (ns == 1)
      m->qu = suv[0], m->qv = suv[1], m->qs = ss, how = 1;
    else if (ns < 0)
      m->qu = m->qv = m->qs = NAN, how = 0; /* two places with a blob: neither */
    m->q_next = how == 2;
    /* Where the ray does not fix it: the neighbouring segment in 3D too
     * (tracker_next3d.c), tried first below. */
    m->n3_now = ns != 1 && ad_trk_next3d_predict(t, i, &m->n3u, &m->n3v, &m->n3s);
  }
  if (!any)
    return;
  /* A segment searching here that the other camera follows: its markers
   * found together on their rays (tracker_stereo_joint.c). */
  for (int c = 0; c <= max_c; c++)
    ad_trk_stereo_joint(t, c, img, other_uv, out);
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    const double *ouv = other_uv ? other_uv + 2 * i : NULL;
    if (m->dormant && m->n3_now && !m->joint_now) {
      /* The 3D prediction of the neighbouring segment first; a blob there
       * makes it the prediction, else the 2D one is tried as before. */
      double u = m->qu, v = m->qv, sg = m->qs;
      int next = m->q_next;
      m->qu = m->n3u, m->qv = m->n3v, m->qs = m->n3s, m->q_next = 1;
      if ((m->pick_ok = ad_trk_pick_blob(t, i, img, ouv, out, &m->pick) >= 0))
        continue;
      m->qu = u, m->qv = v, m->qs = sg, m->q_next = next;
    }
    if (m->dormant && isfinite(m->qu))
      m->pick_ok = ad_trk_pick_blob(t, i, img, ouv, out, &m->pick) >= 0;
  }
  for (int c = 0; c <= max_c; c++)
    check_together(t, c);
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    if (!m->dormant)
      continue;
    AdTrackPoint *p = &out[i];
    memset(p, 0, sizeof *p);
    p->state = AD_TRACK_LOST;
    p->flags = AD_TRACK_FLAG_SEARCHING;
    p->u_px = p->v_px = p->radius_px = NAN;
    p->predicted_u_px = m->qu, p->predicted_v_px = m->qv;
    if (!m->pick_ok) {
      m->relock_run = 0;
      continue;
    }
    const AdBlob *b = &m->pick;
    double du = b->u_px - m->qu, dv = b->v_px - m->qv;
    if (m->relock_run > 0 && m->relock_step == t->step - 1 &&
        m->relock_joint == m->joint_now &&
        hypot(du - m->relock_du, dv - m->relock_dv) <= 0.5 * t->scale)
      m->relock_run++;
    else
      m->relock_run = 1;
    if (m->relock_run >= t->o.relock_frames && m->relock_run > 1) {
      ad_trk_relock(t, i, b, other_uv ? other_uv + 2 * i : NULL, p);
      m->contest = m->pick_contest;
      continue;
    }
    m->relock_step = t->step;
    m->relock_u = b->u_px, m->relock_v = b->v_px;
    m->relock_du = du, m->relock_dv = dv;
    m->relock_joint = m->joint_now;
  }
}

/* A re-lock on a ball a mate's fresher prediction finds nearest
 * (tracker_reacquire_pick.c: contested) is a guess between the two
 * balls, which nothing in this view can settle: the marker's later frames
 * follow the blob it took and are as likely a mate's. Its TRACKED
 * positions are reported UNCERTAIN (REACQUIRED) until it is lost (LOST,
 * SEARCHING) or seeded again, before the clean positions are recorded
 * for the clusters (so that the mates' predictions do not lean on it);
 * with the partner camera, the pair's confirmation (tracker_confirm.c)
 * may still make a frame TRACKED where the two views' rays meet. */
void ad_trk_contest(AdTracker *t, AdTrackPoint *out)
{
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    AdTrackPoint *p = &out[i];
    if (!m->contest)
      continue;
    if (!m->active || p->state == AD_TRACK_LOST || (p->flags & AD_TRACK_FLAG_SEED)) {
      m->contest = 0;
      continue;
    }
    if (p->state == AD_TRACK_TRACKED) {
      p->state = AD_TRACK_UNCERTAIN;
      p->flags = (p->flags & ~(unsigned)AD_TRACK_FLAG_RELOCKED) | AD_TRACK_FLAG_REACQUIRED;
    }
  }
}
