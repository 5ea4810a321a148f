/* tracker_rigid.c — the tracker's rigid-cluster stage (track.h,
 * ad_tracker_set_clusters): markers glued to one segment (the three
 * technical markers of the upper arm, forearm or hand) move together, so a
 * marker the blobs alone cannot decide on — merged with a marker of the
 * next segment, another blob beside it, hidden — is predicted from its
 * cluster mates that were matched cleanly in the same frame.
 *
 * Where it sits: ad_tracker_step calls it after the joint assignment and
 * the UNCERTAIN rules (tracker_match.c) and before each marker's outcome
 * (tracker.c), which coasts an unresolved marker on this prediction
 * rather than on its own motion model and does not stop it.
 *
 * The prediction (measured on the rendered scenes of the tests: 4–5 times
 * closer than extrapolating the marker's own motion): the offset o of the
 * marker from the mean of its clean mates A, taken at the last frame r
 * where it and all of A were clean and extrapolated at the offset's
 * velocity over the frames before r, added to A's mean now:
 *     p̂(s) = Ā(s) + o(r) + (s − r) · (o(r) − o(r₂)) / (r − r₂).
 * Its spread grows with the age a = s − r as σ(a) = k (0.15 + 0.12 a^1.5)
 * px, k the frame's scale against 640 × 480 (fitted to the same scenes:
 * the mean error is about half of σ, the worst about 2 σ).
 *
 * A marker is settled by it (TRACKED, filter updated) only when the
 * prediction is fresh (σ ≤ 1.5 k px) and exactly one blob lies within
 * max(2 σ, 0.8 k) of it, round, of the marker's size and contrast, not
 * touching another blob, no other blob within three times that, and not
 * the clean match of another marker. Anything less leaves the frame as
 * the matching stage judged it.
 *
 * The prediction also vetoes (JUMP) a clean match: one far from it
 * (beyond 3 σ + 1.5 px × scale while σ ≤ 3 px × scale); one found again
 * after a gap beyond 2 σ + 1 px × scale (2.5 px × scale once σ is
 * larger); one nearer to an unresolved mate's prediction than to its own;
 * and, with the partner camera, one found again after a longer gap than a
 * marker coasts alone with no mate seen to predict it. tracker_reacquire.c
 * uses the same prediction for stopped (SEARCHING) markers. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tracker_internal.h"


AdStatus ad_tracker_set_clusters(AdTracker *t, const int *cluster, AdError *err)
{
  for (size_t i = 0; i < t->n; i++)
    if (cluster && cluster[i] < -1)
      return ad_error_set(err, AD_ERR_BAD_INPUT, "Marker %zu has cluster %d (-1 or ≥ 0).",
                          i + 1, cluster[i]);
  if (cluster && !t->hist) {
    t->hist = malloc(t->n * AD_TRK_HIST * 2 * sizeof *t->hist);
    if (!t->hist)
      return ad_error_set(err, AD_ERR_NOMEM, "Out of memory for the marker clusters.");
    for (size_t i = 0; i < t->n * AD_TRK_HIST * 2; i++)
      t->hist[i] = NAN;
  }
  t->clusters = 0;
  for (size_t i = 0; i < t->n; i++) {
    t->m[i].cluster = cluster ? cluster[i] : -1;
    t->clusters |= t->m[i].cluster >= 0;
  }
  if (!ad_trk_stereo_mates(t))
    return ad_error_set(err, AD_ERR_NOMEM, "Out of memory for the marker clusters.");
  return AD_OK;
}

static double *hist_at(const AdTracker *t, size_t i, long step)
{
  return &t->hist[(i * AD_TRK_HIST + (size_t)(step % AD_TRK_HIST)) * 2];
}

/* Mean of the anchors' positions at `step` (now: their matches); 0 when one is missing. */
static int anchor_mean(const AdTracker *t, const int *anchor, int n_anchor, long step,
                       const double *now_uv, double *mu, double *mv)
{
  double su = 0, sv = 0;
  for (int a = 0; a < n_anchor; a++) {
    const double *p = now_uv ? now_uv + 2 * a : hist_at(t, (size_t)anchor[a], step);
    if (!isfinite(p[0]))
      return 0;
    su += p[0], sv += p[1];
  }
  *mu = su / n_anchor, *mv = sv / n_anchor;
  return 1;
}

/* Offset of marker i from the anchors' mean at `step`; 0 when unknown. */
int ad_trk_offset_at(const AdTracker *t, size_t i, const int *anchor, int n_anchor, long step,
                     double *ou, double *ov)
{
  const double *p = hist_at(t, i, step);
  double mu, mv;
  if (step < 1 || !isfinite(p[0]) || !anchor_mean(t, anchor, n_anchor, step, NULL, &mu, &mv))
    return 0;
  *ou = p[0] - mu, *ov = p[1] - mv;
  return 1;
}

/* The anchors at step r mapped onto them at step `to` (now_uv: their
 * positions then, NULL: the history's) by the 2D similarity (rotation,
 * scale, shift) that fits best in least squares — as complex numbers,
 * z' = a (z − z̄) + z̄', a = Σ conj(z − z̄)(z' − z̄') / Σ |z − z̄|² —
 * applied to marker i's position at r. 0 with one anchor, anchors less
 * than 2 px × scale apart, or a map turning by more than 60° or scaling
 * outside [0.7, 1.4] (not a rigid body's image). */
int ad_trk_similarity_at(const AdTracker *t, size_t i, const int *anchor, int n_anchor, long r,
                         long to, const double *now_uv, double *pu, double *pv)
{
  if (n_anchor < 2)
    return 0;
  double mu0, mv0, mu1, mv1;
  if (!anchor_mean(t, anchor, n_anchor, r, NULL, &mu0, &mv0) ||
      !anchor_mean(t, anchor, n_anchor, to, now_uv, &mu1, &mv1))
    return 0;
  double re = 0, im = 0, nn = 0;
  for (int a = 0; a < n_anchor; a++) {
    const double *z = hist_at(t, (size_t)anchor[a], r);
    const double *z1 = now_uv ? now_uv + 2 * a : hist_at(t, (size_t)anchor[a], to);
    double x = z[0] - mu0, y = z[1] - mv0;
    double x1 = z1[0] - mu1, y1 = z1[1] - mv1;
    re += x * x1 + y * y1, im += x * y1 - y * x1, nn += x * x + y * y;
  }
  double s = t->scale;
  if (nn < 4.0 * s * s * n_anchor)
    return 0;
  double ar = re / nn, ai = im / nn, mag = hypot(ar, ai);
  if (mag < 0.7 || mag > 1.4 || ar < 0.5 * mag)
    return 0;
  const double *p = hist_at(t, i, r);
  double x = p[0] - mu0, y = p[1] - mv0;
  *pu = mu1 + ar * x - ai * y, *pv = mv1 + ai * x + ar * y;
  return 1;
}

/* Marker i at step `to` from its offset at r (all clean there) and the
 * anchors' mean at `to`, the offset extrapolated at its velocity over the
 * frames before r (at most AD_TRK_RIGID_VEL_FRAMES). */
static int shift_at(const AdTracker *t, size_t i, const int *anchor, int n_anchor, long r,
                    long to, const double *now_uv, double *pu, double *pv)
{
  double ou, ov, ou2, ov2, mu, mv;
  if (!ad_trk_offset_at(t, i, anchor, n_anchor, r, &ou, &ov) ||
      !anchor_mean(t, anchor, n_anchor, to, now_uv, &mu, &mv))
    return 0;
  double vu = 0, vv = 0;
  for (long r2 = r - 4; r2 <= r - 2; r2++)
    if (ad_trk_offset_at(t, i, anchor, n_anchor, r2, &ou2, &ov2)) {
      vu = (ou - ou2) / (double)(r - r2), vv = (ov - ov2) / (double)(r - r2);
      break;
    }
  double av = fmin((double)(to - r), AD_TRK_RIGID_VEL_FRAMES);
  *pu = mu + ou + av * vu, *pv = mv + ov + av * vv;
  return 1;
}

/* The prediction p̂ and its σ for marker i from its clean anchors now,
 * from the last frame r where all were clean: the mean shift with the
 * offset's velocity, or — with two or more anchors — the similarity of
 * their images between r and now (the segment's turn and scale in the
 * image, which the shift misses in a fast swing), whichever of the two
 * would have predicted the marker better at r from a clean frame 3–6
 * frames before it (the shift when that cannot be told). */
int ad_trk_predict(const AdTracker *t, size_t i, const int *anchor, int n_anchor,
                   const double *now_uv, double *pu, double *pv, double *sigma)
{
  long s = t->step;
  for (long r = s - 1; r > s - AD_TRK_HIST + 6 && r >= 1; r--) {
    double ou, ov;
    if (!ad_trk_offset_at(t, i, anchor, n_anchor, r, &ou, &ov))
      continue;
    *sigma = t->scale * (0.15 + 0.12 * pow((double)(s - r), 1.5));
    const double *pr = hist_at(t, i, r);
    for (long r0 = r - 3; n_anchor >= 2 && r0 >= r - 6 && r0 >= 1; r0--) {
      double su, sv, hu, hv;
      if (!ad_trk_similarity_at(t, i, anchor, n_anchor, r0, r, NULL, &su, &sv) ||
          !shift_at(t, i, anchor, n_anchor, r0, r, NULL, &hu, &hv))
        continue;
      if (hypot(su - pr[0], sv - pr[1]) < hypot(hu - pr[0], hv - pr[1]) &&
          ad_trk_similarity_at(t, i, anchor, n_anchor, r, s, now_uv, pu, pv))
        return 1;
      break;
    }
    return shift_at(t, i, anchor, n_anchor, r, s, now_uv, pu, pv);
  }
  return 0;
}

/* A clean match this frame: a position the mates can lean on. */
static int clean_now(const AdTracker *t, const Marker *m, const AdTrackPoint *p)
{
  const unsigned bad = AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_QUALITY | AD_TRACK_FLAG_SHARED |
                       AD_TRACK_FLAG_JUMP;
  if (!m->active)
    return 0;
  if (m->seeded_now)
    return isfinite(p->radius_px);
  (void)t;
  return m->assigned >= 0 && !(m->flags & bad) && m->blind_run == 0 && m->reacquire_left == 0;
}

/* Tries to settle marker m on the one blob at the prediction. */
static void settle(AdTracker *t, Marker *m, int index, const AdImage8 *img)
{
  double g = fmax(2.0 * m->rs, 0.8 * t->scale);
  double r_m = m->radius_avg > 0 ? m->radius_avg : 2.0 * t->scale;
  double radius = fmin(3.0 * g + 3.0 * r_m, t->o.max_search_px);
  if (m->rs > 1.5 * t->scale || !isfinite(m->ru) || m->ru < 0 || m->rv < 0 ||
      m->ru > img->width || m->rv > img->height)
    return;
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, m->ru, m->rv, radius, &t->o.blob,
                             &t->scratch);
  int pick = -1;
  for (size_t k = 0; k < nd && k < MAX_DET; k++) {
    double d = hypot(t->det[k].u_px - m->ru, t->det[k].v_px - m->rv);
    if (d <= g) {
      if (pick >= 0)
        return; /* two blobs at the prediction */
      pick = (int)k;
    }
  }
  if (pick < 0)
    return;
  const AdBlob *b = &t->det[pick];
  for (size_t k = 0; k < nd && k < MAX_DET; k++) {
    if ((int)k == pick)
      continue;
    double d = hypot(t->det[k].u_px - b->u_px, t->det[k].v_px - b->v_px);
    if (d < 3.0 * g + b->radius_px + t->det[k].radius_px)
      return; /* another blob near: it could be this marker, or pull its centroid */
  }
  if (b->quality < t->o.min_quality ||
      (m->radius_avg > 0 && (b->radius_px > t->o.max_size_change * m->radius_avg ||
                             b->radius_px * t->o.max_size_change < m->radius_avg)) ||
      (m->contrast_avg > 0 &&
       (b->contrast > 1.5 * m->contrast_avg || 1.5 * b->contrast < m->contrast_avg)))
    return;
  int id = ad_trk_blob_id(t, b->u_px, b->v_px);
  int o = t->owner[id];
  if (o >= 0 && o != index)
    return; /* another marker's blob */
  /* One camera alone, a blob another marker is SHARED on this frame: the
   * cluster cannot tell whose it is (tracker_alone.c: the demo's HA3 on
   * HA1's ball). Not with stereo (the epipolar line tells them apart; the
   * veto cost the vlab's lift 89.7 → 85.9 %, 52 rows > 3 px off). */
  for (size_t j = 0; !t->stereo && j < t->n; j++) {
    const Marker *mj = &t->m[j];
    if ((int)j != index && mj->active && mj->assigned >= 0 &&
        (mj->flags & AD_TRACK_FLAG_SHARED) && mj->cand[mj->assigned].id == id)
      return;
  }
  int c = 0;
  while (c < m->n_cand && m->cand[c].id != id)
    c++;
  if (c == m->n_cand) {
    if (m->n_cand == MAX_CAND)
      c = MAX_CAND - 1;
    else
      m->n_cand++;
    m->cand[c].blob = *b;
    m->cand[c].cost = 0.0;
    m->cand[c].d2 = 0.0;
    m->cand[c].id = id;
    m->cand[c].crowded = 0;
  }
  m->assigned = c;
  t->owner[id] = index;
  m->flags = 0;
  m->rigid_settled = 1;
}

/* Marker i shares its blob with marker j of another segment: its part of
 * the merged blob is where it was against j when both were last clean,
 * M + (p_i − p_j)(r) / 2, M the merged centroid. */
static void merged_share(AdTracker *t, size_t i)
{
  Marker *m = &t->m[i];
  if (m->assigned < 0 || !(m->flags & AD_TRACK_FLAG_SHARED) || m->rigid_settled)
    return;
  const AdBlob *b = &m->cand[m->assigned].blob;
  for (size_t j = 0; j < t->n; j++) {
    const Marker *mj = &t->m[j];
    if (j == i || mj->cluster < 0 || mj->cluster == m->cluster || !mj->active ||
        mj->assigned < 0 || mj->cand[mj->assigned].id != m->cand[m->assigned].id)
      continue;
    for (long r = t->step - 1; r > t->step - AD_TRK_HIST && r >= 1; r--) {
      const double *pi = hist_at(t, i, r), *pj = hist_at(t, j, r);
      if (!isfinite(pi[0]) || !isfinite(pj[0]))
        continue;
      double du = pi[0] - pj[0], dv = pi[1] - pj[1], d = hypot(du, dv);
      double ri = m->radius_avg > 0 ? m->radius_avg : b->radius_px;
      double rj = mj->radius_avg > 0 ? mj->radius_avg : b->radius_px;
      if (d > 1.5 * (ri + rj) + 1.0)
        return; /* apart when last seen: not a merge of the two */
      m->pair_now = 1;
      m->pu = b->u_px + 0.5 * du, m->pv = b->v_px + 0.5 * dv;
      m->ps = hypot(0.25 * d, 0.3 * t->scale);
      return;
    }
    return;
  }
}

void ad_trk_rigid(AdTracker *t, const AdImage8 *img, const AdTrackPoint *out)
{
  for (size_t i = 0; i < t->n; i++)
    t->m[i].rigid_now = t->m[i].rigid_settled = t->m[i].pair_now = 0;
  if (!t->clusters)
    return;
  int *clean = t->rigid_clean, *has_pred = t->rigid_clean + t->n;
  for (size_t i = 0; i < t->n; i++)
    clean[i] = clean_now(t, &t->m[i], &out[i]), has_pred[i] = 0;
  int anchor[AD_TRK_MAX_ANCHORS];
  double now_uv[2 * AD_TRK_MAX_ANCHORS];
  const unsigned bad = AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_QUALITY | AD_TRACK_FLAG_SHARED |
                       AD_TRACK_FLAG_JUMP;
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    if (m->cluster < 0 || !m->active || m->seeded_now)
      continue;
    int n_anchor = 0;
    for (size_t j = 0; j < t->n && n_anchor < AD_TRK_MAX_ANCHORS; j++) {
      if (j == i || t->m[j].cluster != m->cluster || !clean[j])
        continue;
      const Marker *mj = &t->m[j];
      anchor[n_anchor] = (int)j;
      if (mj->seeded_now)
        now_uv[2 * n_anchor] = out[j].u_px, now_uv[2 * n_anchor + 1] = out[j].v_px;
      else
        now_uv[2 * n_anchor] = mj->cand[mj->assigned].blob.u_px,
        now_uv[2 * n_anchor + 1] = mj->cand[mj->assigned].blob.v_px;
      n_anchor++;
    }
    double ru, rv, rs;
    if (n_anchor == 0 || !ad_trk_predict(t, i, anchor, n_anchor, now_uv, &ru, &rv, &rs)) {
      /* Found again after a gap longer than a marker coasts alone (the
       * other camera's prediction carried it) with none of its mates to
       * vouch for the blob: it may be a mate's (one never seeded, or lost
       * too), which lies on the same epipolar line, unless it sits at the
       * prediction (within 1.5 px × scale). */
      if (t->stereo && m->blind_run > t->o.max_blind_frames && m->assigned >= 0 &&
          !(m->flags & bad) &&
          hypot(m->cand[m->assigned].blob.u_px - m->cu, m->cand[m->assigned].blob.v_px - m->cv) >
              1.5 * t->scale)
        m->flags |= AD_TRACK_FLAG_JUMP | AD_TRACK_FLAG_RIGID;
      continue;
    }
    m->ru = ru, m->rv = rv, m->rs = rs;
    has_pred[i] = 1;
    if (m->assigned >= 0 && !(m->flags & bad)) {
      /* A match the blobs call clean (or a re-acquisition) far from where
       * its mates put it: another marker's blob, most likely. */
      const AdBlob *b = &m->cand[m->assigned].blob;
      double d = hypot(b->u_px - ru, b->v_px - rv), s = t->scale;
      if (rs <= 3.0 * s && d > 3.0 * rs + 1.5 * s)
        m->flags |= AD_TRACK_FLAG_JUMP | AD_TRACK_FLAG_RIGID;
      /* Found again after a gap: its mates' prediction is closer than
       * its σ says (about half of it, and a stale one too); a blob beyond
       * 2 σ + 1 px × scale of it (2.5 px × scale once σ > 3 px × scale) is
       * a neighbour's (a mate never seeded, one lost) as likely as its own. */
      double far = rs <= 3.0 * s ? 2.0 * rs + s : 2.5 * s;
      if ((m->blind_run > 0 || m->reacquire_left > 0) && d > far)
        m->flags |= AD_TRACK_FLAG_JUMP | AD_TRACK_FLAG_RIGID;
    }
    if (clean[i])
      continue;
    m->ru = ru, m->rv = rv, m->rs = rs;
    m->rigid_now = 1;
    settle(t, m, (int)i, img);
  }
  /* A clean match nearer to where an unresolved marker is predicted than
   * to its own prediction: that marker's blob, most likely (two markers
   * merged, the other lost). */
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    if (!has_pred[i] || m->assigned < 0 || (m->flags & bad))
      continue;
    const AdBlob *b = &m->cand[m->assigned].blob;
    double d = hypot(b->u_px - m->ru, b->v_px - m->rv);
    for (size_t j = 0; j < t->n; j++)
      if (j != i && t->m[j].rigid_now && !clean[j] &&
          hypot(b->u_px - t->m[j].ru, b->v_px - t->m[j].rv) < d)
        m->flags |= AD_TRACK_FLAG_JUMP | AD_TRACK_FLAG_RIGID;
  }
  for (size_t i = 0; i < t->n; i++)
    if (t->m[i].cluster >= 0 && t->m[i].active && !t->m[i].seeded_now && !clean[i])
      merged_share(t, i);
}

void ad_trk_rigid_record(AdTracker *t, const AdTrackPoint *out)
{
  if (!t->clusters)
    return;
  for (size_t i = 0; i < t->n; i++) {
    double *h = hist_at(t, i, t->step);
    int ok = out[i].state == AD_TRACK_TRACKED && isfinite(out[i].u_px);
    h[0] = ok ? out[i].u_px : (double)NAN;
    h[1] = ok ? out[i].v_px : (double)NAN;
  }
}
