/* tracker_match.c — the tracker's matching stage (track.h, tracker.c):
 * each marker's prediction and search window (with the other camera's
 * epipolar line and 3D prediction when there is one), the blob
 * candidates in it, their joint assignment to markers and the rules that
 * make a match UNCERTAIN (see tracker.c's top comment). */
#include <math.h>
#include <string.h>

#include "stereo_help.h"
#include "tracker_internal.h"

int ad_trk_blob_owner(const AdTracker *t, double u, double v)
{
  for (int i = 0; i < t->n_uniq; i++)
    if (fabs(t->uniq_uv[2 * i] - u) < 0.5 && fabs(t->uniq_uv[2 * i + 1] - v) < 0.5)
      return t->owner[i];
  return -1;
}

int ad_trk_blob_id(AdTracker *t, double u, double v)
{
  for (int i = 0; i < t->n_uniq; i++)
    if (fabs(t->uniq_uv[2 * i] - u) < 0.5 && fabs(t->uniq_uv[2 * i + 1] - v) < 0.5)
      return i;
  t->uniq_uv[2 * t->n_uniq] = u, t->uniq_uv[2 * t->n_uniq + 1] = v;
  t->owner[t->n_uniq] = -1;
  return t->n_uniq++;
}

void ad_trk_seed_frame(AdTracker *t, Marker *m, int index, const AdImage8 *img, AdTrackPoint *p)
{
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, m->seed_u, m->seed_v, t->o.seed_search_px,
                             &t->o.blob, &t->scratch);
  double u = m->seed_u, v = m->seed_v, r = NAN, q = 1.0, best = INFINITY;
  /* Snapped only to a blob the click lies on (within its radius + 1 px at
   * 640 × 480): a blob further off is a neighbour, or two markers merged
   * whose centre is not this one (the demo's hand markers: the seed moved
   * 3 px onto the merged blob, then SHARED, stopped). */
  for (size_t i = 0; i < nd && i < MAX_DET; i++) {
    double d = hypot(t->det[i].u_px - m->seed_u, t->det[i].v_px - m->seed_v);
    if (d < best && d <= t->det[i].radius_px + t->scale)
      best = d, u = t->det[i].u_px, v = t->det[i].v_px, r = t->det[i].radius_px,
      q = t->det[i].quality;
  }
  ad_trk_kf_init(t, m, u, v);
  m->pending = 0;
  m->seeded_now = 1;
  m->fresh = 1;
  m->radius_avg = isfinite(r) ? r : 0.0;
  m->contrast_avg = 0.0;
  for (size_t i = 0; i < nd && i < MAX_DET; i++)
    if (t->det[i].u_px == u && t->det[i].v_px == v)
      m->contrast_avg = t->det[i].contrast, m->background_avg = t->det[i].background;
  if (isfinite(r))
    t->owner[ad_trk_blob_id(t, u, v)] = index;
  p->state = AD_TRACK_TRACKED;
  p->flags = AD_TRACK_FLAG_SEED;
  p->u_px = u, p->v_px = v, p->radius_px = r, p->quality = q;
  p->predicted_u_px = m->seed_u, p->predicted_v_px = m->seed_v;
}

/* Predicts marker m and collects its candidates. */
void ad_trk_search(AdTracker *t, Marker *m, const AdImage8 *img, const double *ouv)
{
  ad_trk_kf_predict(t, m);
  ad_trk_search_here(t, m, img, ouv);
}

void ad_trk_search_here(AdTracker *t, Marker *m, const AdImage8 *img, const double *ouv)
{
  m->cu = m->x[0][0], m->cv = m->x[1][0];
  double line[3];
  int has_line = 0;
  if (t->stereo && ouv && isfinite(ouv[0]) && isfinite(ouv[1])) {
    has_line = ad_dlt_epipolar_line(line, &t->other, &t->self, ouv[0], ouv[1]) == AD_OK;
    if (has_line && m->blind_run > 0 && m->n_X == 2 &&
        t->step - m->X_step[0] <= t->o.max_blind_frames + 1) {
      /* Not seen here lately: the 3D point, extrapolated at constant 3D
       * velocity, on the other camera's current ray — over a few frames
       * only (max_blind_frames + 1): further, the depth along that ray
       * drifts, and a mate of the segment lying along the line is taken
       * (the virtual lab's lift, camera 1 backwards, both cameras tracked
       * together: HA1 on HA3's blob 7.5 px along the line, 103 frames
       * > 3 px off with 9 frames allowed, none with 7 or fewer). */
      AdVec3 X = ad_v3_add(m->X[0], ad_v3_scale(ad_v3_sub(m->X[0], m->X[1]),
                                                (double)(t->step - m->X_step[0]) /
                                                    (double)(m->X_step[0] - m->X_step[1])));
      double u, v;
      if (ad_stereo_predict(&u, &v, &t->self, &t->other, X, ouv[0], ouv[1]) == 0 &&
          isfinite(u) && isfinite(v))
        m->cu = u, m->cv = v, m->stereo_now = 1;
    } else if (has_line) {
      /* Followed here: this camera's own prediction, moved onto the line
       * (the other camera fixes the direction across it, not the depth). */
      double u, v;
      if (ad_epipolar_foot(&u, &v, line, &t->self, m->cu, m->cv) == 0 &&
          hypot(u - m->cu, v - m->cv) < t->o.max_search_px)
        m->cu = u, m->cv = v;
    }
  }
  double r2 = t->o.measurement_noise_px * t->o.measurement_noise_px;
  double floor_s = t->o.min_search_px / t->o.gate_sigma;
  m->su = fmax(m->P[0][0][0] + r2, floor_s * floor_s);
  m->sv = fmax(m->P[1][0][0] + r2, floor_s * floor_s);
  /* The likelihood of a blob uses a lower floor than the search: a still
   * marker 7 px from another is not ambiguous because the window had to
   * be wide enough for a sudden start. */
  double fc = 0.5 * floor_s;
  double suc = fmax(m->P[0][0][0] + r2, fc * fc), svc = fmax(m->P[1][0][0] + r2, fc * fc);
  m->lndet = log(suc * svc);
  double radius = t->o.gate_sigma * sqrt(fmax(m->su, m->sv));
  radius = fmin(fmax(radius, t->o.min_search_px), t->o.max_search_px);
  m->n_cand = 0;
  m->assigned = -1;
  if (!isfinite(m->cu) || !isfinite(m->cv) || m->cu < -radius || m->cv < -radius ||
      m->cu > img->width + radius || m->cv > img->height + radius) {
    m->flags |= AD_TRACK_FLAG_NO_BLOB;
    return;
  }
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, m->cu, m->cv, radius, &t->o.blob, &t->scratch);
  double g2 = t->o.gate_sigma * t->o.gate_sigma;
  int outside = 0, off_line = 0;
  for (size_t i = 0; i < nd && i < MAX_DET; i++) {
    const AdBlob *b = &t->det[i];
    double du = b->u_px - m->cu, dv = b->v_px - m->cv;
    double d2 = du * du / m->su + dv * dv / m->sv;
    if (has_line && ad_epipolar_distance(line, &t->self, b->u_px, b->v_px) >
                        t->o.epipolar_tolerance_px) {
      off_line = 1;
      continue;
    }
    if (d2 > g2) {
      outside = 1;
      continue;
    }
    if (m->n_cand == MAX_CAND)
      continue;
    Cand *c = &m->cand[m->n_cand++];
    c->blob = *b;
    c->cost = du * du / suc + dv * dv / svc + m->lndet;
    c->d2 = d2;
    c->id = ad_trk_blob_id(t, b->u_px, b->v_px);
    c->crowded = 0;
    for (size_t j = 0; j < nd && j < MAX_DET; j++)
      if (j != i && hypot(t->det[j].u_px - b->u_px, t->det[j].v_px - b->v_px) <
                        b->radius_px + t->det[j].radius_px + 0.5)
        c->crowded = 1;
  }
  if (m->n_cand == 0)
    m->flags |= AD_TRACK_FLAG_NO_BLOB | (outside ? AD_TRACK_FLAG_JUMP : 0u) |
                (off_line ? AD_TRACK_FLAG_EPIPOLAR : 0u);
}

/* Greedy assignment by cost; seeds' blobs are taken already. */
void ad_trk_assign(AdTracker *t)
{
  for (;;) {
    double best = INFINITY;
    size_t bm = 0;
    int bc = -1;
    for (size_t i = 0; i < t->n; i++) {
      Marker *m = &t->m[i];
      if (!m->active || m->seeded_now || m->assigned >= 0)
        continue;
      for (int c = 0; c < m->n_cand; c++)
        if (t->owner[m->cand[c].id] < 0 && m->cand[c].cost < best)
          best = m->cand[c].cost, bm = i, bc = c;
    }
    if (bc < 0)
      return;
    t->m[bm].assigned = bc;
    t->owner[t->m[bm].cand[bc].id] = (int)bm;
  }
}

/* Cost for marker m of blob id, or INFINITY when it is not its candidate. */
static double cost_of(const Marker *m, int id)
{
  for (int c = 0; c < m->n_cand; c++)
    if (m->cand[c].id == id)
      return m->cand[c].cost;
  return INFINITY;
}

/* A marker followed up to the last frame that has no blob in its gate now
 * while another marker's blob, matched away from that marker's own
 * prediction (beyond one sigma of its gate), lies just beyond it (1.5 ×
 * its gate's radius): a hand starting or stopping abruptly moves every
 * ball by about a spacing, each onto where the next one was predicted,
 * the next one's blob out of its gate (random motion seed 4, camera 2:
 * HA2 took HA3's blob 3.1 px from its own still prediction, 6.6 px from
 * HA3's; TRACKED 9.5 px off). Either may own the blob: SHARED. */
static void neighbour_gone(AdTracker *t, const Marker *m)
{
  double gate = t->o.gate_sigma * sqrt(fmax(m->su, m->sv));
  double reach = 1.5 * fmin(fmax(gate, t->o.min_search_px), t->o.max_search_px);
  for (size_t j = 0; j < t->n; j++) {
    Marker *mo = &t->m[j];
    if (mo == m || !mo->active || mo->seeded_now || mo->assigned < 0)
      continue;
    const Cand *a = &mo->cand[mo->assigned];
    if (a->d2 > 1.0 && hypot(a->blob.u_px - m->cu, a->blob.v_px - m->cv) < reach)
      mo->flags |= AD_TRACK_FLAG_SHARED;
  }
}

/* The rules of UNCERTAIN (see the top of the file). */
void ad_trk_judge(AdTracker *t)
{
  double miss = t->o.gate_sigma * t->o.gate_sigma, margin = t->o.ambiguity_margin;
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    if (!m->active || m->seeded_now)
      continue;
    if (m->assigned < 0) {
      /* Candidates but all taken: the marker may be merged into another's blob. */
      for (int c = 0; c < m->n_cand; c++) {
        int o = t->owner[m->cand[c].id];
        if (o < 0 || t->m[o].seeded_now)
          continue;
        Marker *mo = &t->m[o];
        double now = mo->cand[mo->assigned].cost + miss + m->lndet;
        double alt = m->cand[c].cost + miss + mo->lndet;
        if (alt - now < margin) {
          mo->flags |= AD_TRACK_FLAG_SHARED;
          m->flags |= AD_TRACK_FLAG_SHARED;
          m->assigned = c; /* reported, UNCERTAIN */
          break;
        }
      }
      if (m->assigned < 0) {
        m->flags |= AD_TRACK_FLAG_NO_BLOB;
        if (m->n_cand == 0 && m->blind_run == 0)
          neighbour_gone(t, m);
      }
      continue;
    }
    const Cand *a = &m->cand[m->assigned];
    for (int c = 0; c < m->n_cand; c++) {
      if (c == m->assigned)
        continue;
      int o = t->owner[m->cand[c].id];
      if (o < 0) {
        if (m->cand[c].cost - a->cost < margin)
          m->flags |= AD_TRACK_FLAG_AMBIGUOUS;
      } else if (o != (int)i && !t->m[o].seeded_now && t->m[o].assigned >= 0) {
        Marker *mo = &t->m[o];
        double now = a->cost + mo->cand[mo->assigned].cost;
        double alt = m->cand[c].cost + fmin(cost_of(mo, a->id), miss + mo->lndet);
        if (alt - now < margin) {
          m->flags |= AD_TRACK_FLAG_SHARED;
          mo->flags |= AD_TRACK_FLAG_SHARED;
        }
      }
    }
    /* Near the gate's edge a miss (the marker hidden, this blob something
     * else) explains the frame almost as well. */
    double d2 = a->d2;
    if (d2 > miss - margin || (m->blind_run > 0 && d2 > 0.25 * miss))
      m->flags |= AD_TRACK_FLAG_JUMP; /* after a gap: beyond half the gate */
    if (a->blob.quality < t->o.min_quality || a->crowded)
      m->flags |= AD_TRACK_FLAG_QUALITY;
    if (ad_trk_contrast_changed(t, m, &a->blob))
      m->flags |= AD_TRACK_FLAG_QUALITY;
    if (m->radius_avg > 0) {
      double ratio = a->blob.radius_px / m->radius_avg;
      if (ratio > t->o.max_size_change || ratio * t->o.max_size_change < 1)
        m->flags |= AD_TRACK_FLAG_QUALITY;
    }
  }
}

/* A frame UNCERTAIN only because another blob or marker is close
 * (AMBIGUOUS, SHARED), on a clean blob of its own (not touching another,
 * of good quality, its own in the assignment, the nearest to the
 * prediction), the marker followed up to the frame before. */
int ad_trk_close_call(const AdTracker *t, const Marker *m, int index)
{
  const unsigned close = AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_SHARED;
  if (m->assigned < 0 || (m->flags & (AD_TRACK_FLAG_QUALITY | AD_TRACK_FLAG_JUMP)) ||
      !(m->flags & close) || m->blind_run > 0 || m->pair_now)
    return 0;
  const Cand *a = &m->cand[m->assigned];
  if (a->crowded || a->blob.quality < t->o.min_quality || t->owner[a->id] != index)
    return 0;
  double da = hypot(a->blob.u_px - m->cu, a->blob.v_px - m->cv);
  for (int c = 0; c < m->n_cand; c++)
    if (c != m->assigned && hypot(m->cand[c].blob.u_px - m->cu, m->cand[c].blob.v_px - m->cv) <
                                2.0 * da + 1.0)
      return 0;
  return 1;
}
