/* tracker_merge.c — the tracker's merge stage (track.h, tracker.c): two
 * or three markers a few pixels apart (the hand's balls at 640 × 480)
 * merge into one blob; the matching stage gives it to one of them and
 * makes both UNCERTAIN (SHARED), and the merged centroid lies between
 * them. Here such a blob is fitted with one disc per marker of its known
 * radius (ad_blob_fit_parts, blob_fit.c), started at the markers'
 * predictions, and each marker takes its disc's centre as its match. So
 * are two markers on two blobs that touch (each centroid pulled towards
 * the other, QUALITY).
 *
 * Where it sits: ad_tracker_step calls it after the UNCERTAIN rules
 * (tracker_match.c) and before the rigid clusters (tracker_rigid.c), which
 * can then lean on the split markers as on any clean match.
 *
 * A split is confident (the SHARED and QUALITY flags of the merge
 * cleared, AD_TRACK_FLAG_SPLIT set) only when all of these hold; else the
 * markers stay UNCERTAIN as judged (and coast as before):
 *  - every marker of the blob has a known radius and contrast, is not a
 *    seed of this frame, and was followed up to the frame before — or
 *    coasted at most max_lost_frames since (its blob SHARED or hidden, its
 *    filter not updated) and its disc's centre is within 1 px × scale of
 *    its prediction. Without that second case a marker whose first merged
 *    frame was not split could never be split again, and stopped (the
 *    reach's FA1 beside UA3 at the elbow, camera 2, 42 frames lost; the
 *    8 virtual-lab pair runs 304 → 244 misses);
 *  - the fit's quality ≥ 0.85 and each disc's amplitude within
 *    [0.5, 2] × its marker's running contrast;
 *  - each fitted centre within half the gate of its own prediction
 *    (Mahalanobis d² ≤ gate² / 4) and within its blob (its radius
 *    + 1 px × scale of its centroid);
 *  - the discs ≥ 0.6 px × scale apart, their spacing within 1.5 px × scale
 *    of the predictions' spacing;
 *  - no two markers read the other way round: for every pair, swapping
 *    their fitted centres costs at least ambiguity_margin more (the cost of
 *    the matching stage, d² with the likelihood's floor). */
#include <math.h>
#include <string.h>

#include "tracker_internal.h"

#define MERGE_MAX 3

/* Cost of a centre (u, v) for marker m: d² with the likelihood's floor. */
static double cost_at(const AdTracker *t, const Marker *m, double u, double v)
{
  double r2 = t->o.measurement_noise_px * t->o.measurement_noise_px;
  double fc = 0.5 * t->o.min_search_px / t->o.gate_sigma;
  double su = fmax(m->P[0][0][0] + r2, fc * fc), sv = fmax(m->P[1][0][0] + r2, fc * fc);
  return (u - m->cu) * (u - m->cu) / su + (v - m->cv) * (v - m->cv) / sv;
}

/* Gives marker i its part (u, v) of the merged blob as its match (the
 * caller checked there is room for one more blob id). */
static void take_part(AdTracker *t, size_t i, double u, double v, double quality)
{
  Marker *m = &t->m[i];
  AdBlob b = m->cand[m->assigned].blob;
  b.u_px = u, b.v_px = v;
  b.radius_px = m->radius_avg, b.contrast = m->contrast_avg;
  b.circularity = 1.0, b.quality = quality;
  int c = m->n_cand < MAX_CAND ? m->n_cand++ : MAX_CAND - 1;
  Cand *nc = &m->cand[c];
  nc->blob = b;
  nc->d2 = (u - m->cu) * (u - m->cu) / m->su + (v - m->cv) * (v - m->cv) / m->sv;
  nc->cost = cost_at(t, m, u, v) + m->lndet;
  nc->crowded = 0;
  nc->id = t->n_uniq++;
  t->uniq_uv[2 * nc->id] = u, t->uniq_uv[2 * nc->id + 1] = v;
  t->owner[nc->id] = (int)i;
  m->assigned = c;
  m->flags |= AD_TRACK_FLAG_SPLIT;
  m->flags &= ~(unsigned)(AD_TRACK_FLAG_SHARED | AD_TRACK_FLAG_QUALITY);
  double miss = t->o.gate_sigma * t->o.gate_sigma;
  if (!(nc->d2 > miss - t->o.ambiguity_margin))
    m->flags &= ~(unsigned)AD_TRACK_FLAG_JUMP;
}

/* The group of markers sharing blob `id` (its owner first); their count. */
static int group_of(const AdTracker *t, int id, size_t *group)
{
  int n = 0;
  int o = t->owner[id];
  if (o < 0)
    return 0;
  group[n++] = (size_t)o;
  for (size_t i = 0; i < t->n; i++) {
    const Marker *m = &t->m[i];
    if ((int)i == o || !m->active || m->seeded_now || m->assigned < 0 ||
        !(m->flags & AD_TRACK_FLAG_SHARED) || m->cand[m->assigned].id != id)
      continue;
    if (n == MERGE_MAX)
      return MERGE_MAX + 1;
    group[n++] = i;
  }
  return n;
}

static void split_blob(AdTracker *t, const AdImage8 *img, const size_t *group, int n)
{
  AdBlobPart part[MERGE_MAX];
  const Marker *m0 = &t->m[group[0]];
  const AdBlob *merged = &m0->cand[m0->assigned].blob;
  int usable = 1;
  for (int k = 0; k < n; k++) {
    const Marker *m = &t->m[group[k]];
    usable &= m->radius_avg > 0 && m->contrast_avg > 0 &&
              m->blind_run <= t->o.max_lost_frames && !m->seeded_now && isfinite(m->cu) &&
              isfinite(m->cv);
    part[k].u_px = m->cu, part[k].v_px = m->cv;
    part[k].radius_px = m->radius_avg > 0.35 ? fmin(m->radius_avg, 20.0) : merged->radius_px;
  }
  /* A marker seeded on the merged blob measured the blob's radius: n equal
   * discs of radius r make one of about r √n. */
  for (int k = 0; k < n; k++) {
    const Marker *m = &t->m[group[k]];
    if (m->cand[m->assigned].id == m0->cand[m0->assigned].id &&
        part[k].radius_px > 0.85 * merged->radius_px)
      part[k].radius_px = merged->radius_px / sqrt((double)n);
  }
  if (!(part[0].radius_px > 0.3))
    return;
  double q = 0;
  if (ad_blob_fit_parts(part, (size_t)n, &q, img, t->o.blob.polarity, NULL) != AD_OK)
    return;
  int ok = usable && q >= 0.85;
  double s = t->scale, g2 = t->o.gate_sigma * t->o.gate_sigma;
  for (int k = 0; k < n && ok; k++) {
    const Marker *m = &t->m[group[k]];
    double ratio = part[k].amplitude / m->contrast_avg;
    double d2 = (part[k].u_px - m->cu) * (part[k].u_px - m->cu) / m->su +
                (part[k].v_px - m->cv) * (part[k].v_px - m->cv) / m->sv;
    const AdBlob *own = &m->cand[m->assigned].blob; /* the merged blob, or its touching one */
    ok = ratio >= 0.5 && ratio <= 2.0 && d2 <= 0.25 * g2 &&
         hypot(part[k].u_px - own->u_px, part[k].v_px - own->v_px) <= own->radius_px + s &&
         (m->blind_run == 0 || hypot(part[k].u_px - m->cu, part[k].v_px - m->cv) <= s);
  }
  for (int a = 0; a < n && ok; a++)
    for (int b = a + 1; b < n && ok; b++) {
      const Marker *ma = &t->m[group[a]], *mb = &t->m[group[b]];
      double sep = hypot(part[a].u_px - part[b].u_px, part[a].v_px - part[b].v_px);
      double sep_pred = hypot(ma->cu - mb->cu, ma->cv - mb->cv);
      double now = cost_at(t, ma, part[a].u_px, part[a].v_px) +
                   cost_at(t, mb, part[b].u_px, part[b].v_px);
      double swap = cost_at(t, ma, part[b].u_px, part[b].v_px) +
                    cost_at(t, mb, part[a].u_px, part[a].v_px);
      ok = sep >= 0.6 * s && fabs(sep - sep_pred) <= 1.5 * s &&
           swap - now >= t->o.ambiguity_margin;
    }
  if (!ok || t->n_uniq + n > (int)(t->n * MAX_CAND))
    return;
  for (int k = 0; k < n; k++)
    take_part(t, group[k], part[k].u_px, part[k].v_px, q);
}

/* Marker i's match is a blob another blob touches (crowded, QUALITY) and
 * that blob is marker j's match: j, else -1. */
static int touching_mate(const AdTracker *t, size_t i)
{
  const Marker *m = &t->m[i];
  if (!m->active || m->seeded_now || m->assigned < 0 || !m->cand[m->assigned].crowded ||
      (m->flags & AD_TRACK_FLAG_SPLIT))
    return -1;
  const AdBlob *a = &m->cand[m->assigned].blob;
  for (size_t j = 0; j < t->n; j++) {
    const Marker *mj = &t->m[j];
    if (j == i || !mj->active || mj->seeded_now || mj->assigned < 0 ||
        !mj->cand[mj->assigned].crowded || (mj->flags & AD_TRACK_FLAG_SPLIT) ||
        mj->cand[mj->assigned].id == m->cand[m->assigned].id)
      continue;
    const AdBlob *b = &mj->cand[mj->assigned].blob;
    if (hypot(a->u_px - b->u_px, a->v_px - b->v_px) < a->radius_px + b->radius_px + 0.5)
      return (int)j;
  }
  return -1;
}

void ad_trk_seed_merged(AdTracker *t, AdTrackPoint *out)
{
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    if (!m->seeded_now || !isfinite(out[i].radius_px))
      continue;
    int shared = 0;
    for (size_t j = 0; j < t->n; j++)
      shared |= j != i && t->m[j].seeded_now && isfinite(out[j].radius_px) &&
                out[j].u_px == out[i].u_px && out[j].v_px == out[i].v_px;
    if (!shared || (out[i].u_px == m->seed_u && out[i].v_px == m->seed_v))
      continue;
    /* Two seeds on one blob: two markers merged; each keeps its click, with
     * a disc of the merged blob's radius / √2 (two equal discs). */
    ad_trk_kf_init(t, m, m->seed_u, m->seed_v);
    m->radius_avg = out[i].radius_px / sqrt(2.0);
    out[i].u_px = m->seed_u, out[i].v_px = m->seed_v;
    out[i].radius_px = m->radius_avg;
  }
}

void ad_trk_merge(AdTracker *t, const AdImage8 *img)
{
  int n_ids = t->n_uniq;
  size_t group[MERGE_MAX + 1];
  /* Also with the partner camera (stereo): a split of a shared blob once
   * lost coverage there (the stereo test's random view 70.8 → 64.6 %) and
   * was left to the matching; with the rules since, it gains (that test
   * 93.28 → 93.31 % pooled; the virtual lab's reach, both cameras tracked
   * together, camera 1 backwards 67.7 → 73.2 %). */
  for (int id = 0; id < n_ids; id++) {
    int n = group_of(t, id, group);
    if (n < 2 || n > MERGE_MAX)
      continue;
    const Marker *mo = &t->m[group[0]];
    if (mo->seeded_now || mo->assigned < 0 || mo->cand[mo->assigned].id != id ||
        !(mo->flags & AD_TRACK_FLAG_SHARED))
      continue;
    split_blob(t, img, group, n);
  }
  /* Two markers on two blobs that touch (each centroid pulled towards the
   * other): fitted together the same way. */
  for (size_t i = 0; i < t->n; i++) {
    int j = touching_mate(t, i);
    if (j < 0)
      continue;
    group[0] = i, group[1] = (size_t)j;
    split_blob(t, img, group, 2);
  }
}
