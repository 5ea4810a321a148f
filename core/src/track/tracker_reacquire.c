/* tracker_reacquire.c — automatic re-acquisition of a stopped marker
 * (track.h: AD_TRACK_FLAG_SEARCHING, AD_TRACK_FLAG_RELOCKED,
 * relock_frames).
 *
 * Where it sits: the outcome stage (tracker_outcome.c) stops a marker lost
 * for too long through ad_trk_stop; ad_tracker_step calls
 * ad_trk_reacquire after every marker's outcome, before the clean
 * positions are recorded for the clusters (tracker_rigid.c).
 *
 * A marker with a rigid cluster does not stop for good: it goes dormant
 * (LOST, SEARCHING — no position, a gap) and its place is predicted every
 * frame from its mates TRACKED in that frame (ad_trk_rigid_predict: the
 * offset from their mean when all were last clean, or their images' turn
 * and scale since then). It is re-locked (TRACKED, RELOCKED; followed
 * again by the filter from there) once, for relock_frames consecutive
 * frames, exactly one blob lay within the gate g of the prediction, and
 *   - it is round enough (quality ≥ min_quality), of the marker's running
 *     radius (within max_size_change) and contrast (within 1.5 ×; above
 *     it, up to 1.5 × the highest running contrast the marker had: motion
 *     blur dims a ball in a fast swing, and the virtual lab's hand, still
 *     again after the lift, was 2.2–2.8 × its running contrast, learnt in
 *     the blur, for 80 frames of search);
 *   - no other blob lies within 2 g + both radii of it (not merged, not
 *     touched, nothing the marker could be instead);
 *   - it is no other marker's: not the blob of any other marker's position
 *     this frame (TRACKED or UNCERTAIN), and it is at least twice as far
 *     from the prediction of any other dormant marker as from this one's
 *     (two stopped mates must not take each other's blobs);
 *   - with stereo, it lies on the other camera's epipolar line of the
 *     marker where that camera has it;
 *   - its offset from the prediction changed by at most 0.5 px (× the
 *     frame's scale against 640 × 480) from one frame to the next: a blob
 *     that moves with the segment, not a still spot of the background the
 *     prediction sweeps past.
 * Only the last of those frames is TRACKED; the ones before stay gaps.
 * The gate g = clamp(2 σ, 1.5, 3) px × scale, σ the prediction's spread:
 * less than half the spacing of a segment's markers, so that an unseeded
 * or stopped mate's blob is not within it while this one's is. */
#include <math.h>
#include <string.h>

#include "stereo_help.h"
#include "tracker_internal.h"

int ad_trk_rigid_predict(const AdTracker *t, size_t i, const AdTrackPoint *out, double *u,
                         double *v, double *s)
{
  if (!t->clusters || t->m[i].cluster < 0)
    return 0;
  int anchor[AD_TRK_MAX_ANCHORS], n_anchor = 0;
  double now_uv[2 * AD_TRK_MAX_ANCHORS];
  for (size_t j = 0; j < t->n && n_anchor < AD_TRK_MAX_ANCHORS; j++)
    if (j != i && t->m[j].cluster == t->m[i].cluster && t->m[j].active &&
        out[j].state == AD_TRACK_TRACKED && isfinite(out[j].u_px) && isfinite(out[j].v_px)) {
      anchor[n_anchor] = (int)j;
      now_uv[2 * n_anchor] = out[j].u_px, now_uv[2 * n_anchor + 1] = out[j].v_px;
      n_anchor++;
    }
  /* None of its own segment's markers seen: the next segment's (the
   * joint between them moves little against the segment's size). */
  int next = n_anchor == 0;
  for (int dc = -1; n_anchor == 0 && dc <= 1; dc += 2)
    for (size_t j = 0; j < t->n && n_anchor < AD_TRK_MAX_ANCHORS; j++)
      if (t->m[j].cluster == t->m[i].cluster + dc && t->m[j].active &&
          out[j].state == AD_TRACK_TRACKED && isfinite(out[j].u_px) && isfinite(out[j].v_px)) {
        anchor[n_anchor] = (int)j;
        now_uv[2 * n_anchor] = out[j].u_px, now_uv[2 * n_anchor + 1] = out[j].v_px;
        n_anchor++;
      }
  if (n_anchor == 0 || !ad_trk_predict(t, i, anchor, n_anchor, now_uv, u, v, s))
    return 0;
  /* Long after the marker was last seen, the segment's turn and scale in
   * the image since then matter more than the offset's old velocity. */
  for (long r = t->step - 1; n_anchor >= 2 && r > t->step - AD_TRK_HIST + 6 && r >= 1; r--) {
    double ou, ov;
    if (!ad_trk_offset_at(t, i, anchor, n_anchor, r, &ou, &ov))
      continue;
    if (t->step - r > (long)AD_TRK_RIGID_VEL_FRAMES)
      ad_trk_similarity_at(t, i, anchor, n_anchor, r, t->step, now_uv, u, v);
    break;
  }
  return next ? 2 : 1;
}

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

/* The one blob that may be marker i's this frame, or -1. */
static int pick_blob(AdTracker *t, size_t i, const AdImage8 *img, const double *ouv,
                     const AdTrackPoint *out, AdBlob *pick)
{
  Marker *m = &t->m[i];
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
  if (b->quality < t->o.min_quality ||
      (m->radius_avg > 0 && (b->radius_px > t->o.max_size_change * m->radius_avg ||
                             b->radius_px * t->o.max_size_change < m->radius_avg)) ||
      (m->contrast_avg > 0 && (b->contrast > 1.5 * fmax(m->contrast_avg, m->contrast_peak) ||
                               1.5 * b->contrast < m->contrast_avg)))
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
  return k;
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
  m->radius_avg = m->radius_avg > 0 ? 0.8 * m->radius_avg + 0.2 * b->radius_px : b->radius_px;
  /* Brighter than its running contrast (taken up to its peak, pick_blob):
   * its own contrast from here, else every next frame's blob would be a
   * contrast change (QUALITY) again. */
  int brighter = m->contrast_avg > 0 && b->contrast > 1.5 * m->contrast_avg;
  m->contrast_avg = m->contrast_avg > 0 && !brighter ? 0.8 * m->contrast_avg + 0.2 * b->contrast
                                                     : b->contrast;
  m->contrast_peak = fmax(m->contrast_peak, m->contrast_avg);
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

/* Of two places of the stereo prediction (uv: 2 × 2 px, ± s), the one
 * with a blob within the gate: 1 (moved to uv[0, 1]), 0 when neither
 * has one, -1 when both have. */
static int one_place(AdTracker *t, const AdImage8 *img, double *uv, double s)
{
  double g = fmin(fmax(2.0 * s, 1.5 * t->scale), 3.0 * t->scale);
  int with = -1;
  for (int k = 0; k < 2; k++) {
    size_t nd = ad_blob_detect(t->det, MAX_DET, img, uv[2 * k], uv[2 * k + 1], g, &t->o.blob,
                               &t->scratch);
    int any = 0;
    for (size_t j = 0; j < nd && j < MAX_DET; j++)
      any = any || hypot(t->det[j].u_px - uv[2 * k], t->det[j].v_px - uv[2 * k + 1]) <= g;
    if (any && with >= 0)
      return -1;
    if (any)
      with = k;
  }
  if (with < 0)
    return 0;
  uv[0] = uv[2 * with], uv[1] = uv[2 * with + 1];
  return 1;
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
    int ns = ad_trk_stereo_predict(t, i, other_uv ? other_uv + 2 * i : NULL, suv, &ss);
    if (ns == 2)
      ns = one_place(t, img, suv, ss);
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
      if ((m->pick_ok = pick_blob(t, i, img, ouv, out, &m->pick) >= 0))
        continue;
      m->qu = u, m->qv = v, m->qs = sg, m->q_next = next;
    }
    if (m->dormant && isfinite(m->qu))
      m->pick_ok = pick_blob(t, i, img, ouv, out, &m->pick) >= 0;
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
      continue;
    }
    m->relock_step = t->step;
    m->relock_u = b->u_px, m->relock_v = b->v_px;
    m->relock_du = du, m->relock_dv = dv;
    m->relock_joint = m->joint_now;
  }
}
