/* tracker_stereo_joint.c — the searching markers of a rigid cluster
 * found together through the other camera's rays (track.h:
 * AD_TRACK_FLAG_SEARCHING, AD_TRACK_FLAG_RELOCKED).
 *
 * Where it sits: ad_trk_reacquire (tracker_reacquire.c) predicts each
 * SEARCHING marker's place, from its mates here (2D) or from one mate
 * seen in both cameras and the other camera's ray (3D,
 * tracker_stereo_rigid.c). When every marker of a segment is searching
 * here while the other camera still follows them — the virtual lab's
 * forearm in camera 1 of the reach, lost for 150 frames while camera 2
 * had all three — neither works: no mate is seen in both views, and the
 * next segment's 2D prediction drifts 5–46 px off. This stage then
 * searches for them together, before the re-lock rules run:
 *   1. each searching marker i the other camera has (TRACKED there) has a
 *      ray there, so its blob here lies on that ray's epipolar line
 *      (within epipolar_tolerance_px); the blobs near the line within
 *      max_search_px of the line's point nearest the 2D prediction (or of
 *      the marker's last place), of the marker's size and contrast (as the
 *      re-lock asks) and no other marker's, are its candidates, each
 *      triangulated with the other camera's position (reprojection RMS
 *      ≤ epipolar_tolerance_px) to X_i;
 *   2. an assignment gives each marker one candidate or none, each blob
 *      to one marker at most; it is consistent when every pair (i, j) it
 *      places has a learnt distance (tracker_stereo_rigid.c) and
 *      | |X_i − X_j| − d_ij | ≤ δ_ij;
 *   3. of the consistent assignments placing the most markers (at least
 *      two), exactly one must exist: then each marker it places is
 *      predicted at its blob (± 0.5 px × scale) and the re-lock takes it
 *      up by its usual rules over relock_frames frames in a row, each of
 *      which must have come from this search; two or more: none (a wrong
 *      confident position is worse than a gap).
 * The labels come from the other camera (each marker has its own ray), so
 * a mirror swap of two markers of equal distances (the hand's HA1–HA2
 * 57.6 mm and HA1–HA3 58.7 mm) would need each blob on the other's
 * epipolar line as well: then both assignments are consistent and none is
 * taken. */
#include <math.h>
#include <string.h>

#include "armdyn/reconstruct.h"
#include "stereo_help.h"
#include "tracker_internal.h"

#define JOINT_MAX 4 /* searching markers of a cluster searched together */

typedef AdTrkLineCand Member;

typedef struct {
  const AdTracker *t;
  Member *mb;
  int n;
  int pick[JOINT_MAX], best[JOINT_MAX];
  int best_count, n_best; /* placed markers of the best, how many assignments reach it */
} Search;

/* 1 when blob b (u, v, radius) is another marker's position this frame. */
static int others(const AdTracker *t, size_t i, const AdTrackPoint *out, const AdBlob *b)
{
  for (size_t j = 0; j < t->n; j++)
    if (j != i && out[j].state != AD_TRACK_LOST && isfinite(out[j].u_px) &&
        hypot(out[j].u_px - b->u_px, out[j].v_px - b->v_px) < b->radius_px + 1.5 * t->scale)
      return 1;
  return 0;
}

/* Marker i's candidates (step 1; tracker_internal.h). */
int ad_trk_line_candidates(AdTracker *t, size_t i, const AdImage8 *img, const double *ouv,
                           const AdTrackPoint *out, AdTrkLineCand *mb)
{
  Marker *m = &t->m[i];
  mb->marker = i, mb->n = 0;
  double line[3], cu = isfinite(m->qu) ? m->qu : m->x[0][0], cv = isfinite(m->qv) ? m->qv : m->x[1][0];
  if (!isfinite(ouv[0]) || !isfinite(ouv[1]) || !isfinite(cu) || !isfinite(cv) ||
      ad_dlt_epipolar_line(line, &t->other, &t->self, ouv[0], ouv[1]) != AD_OK ||
      ad_epipolar_foot(&cu, &cv, line, &t->self, cu, cv) != 0)
    return 0;
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, cu, cv, t->o.max_search_px, &t->o.blob,
                             &t->scratch);
  AdDltCamera cams[2] = {t->self, t->other};
  AdReconOptions ro = ad_recon_default_options();
  for (size_t k = 0; k < nd && k < MAX_DET; k++) {
    const AdBlob *b = &t->det[k];
    if (hypot(b->u_px - cu, b->v_px - cv) > t->o.max_search_px ||
        ad_epipolar_distance(line, &t->self, b->u_px, b->v_px) > t->o.epipolar_tolerance_px ||
        b->quality < t->o.min_quality ||
        (m->radius_avg > 0 && (b->radius_px > t->o.max_size_change * m->radius_avg ||
                               b->radius_px * t->o.max_size_change < m->radius_avg)) ||
        (m->contrast_avg > 0 &&
         (b->contrast > 1.5 * m->contrast_avg || 1.5 * b->contrast < m->contrast_avg)) ||
        ad_trk_blob_owner(t, b->u_px, b->v_px) >= 0 || others(t, i, out, b))
      continue;
    double uv[4] = {b->u_px, b->v_px, ouv[0], ouv[1]}, res = NAN;
    int nv = 0;
    AdVec3 X;
    if (ad_recon_point(&X, &res, &nv, cams, 2, uv, &ro) != AD_OK || nv < 2 ||
        !ad_v3_isfinite(X) || !(res <= t->o.epipolar_tolerance_px))
      continue;
    if (mb->n == AD_TRK_LINE_CAND)
      return 0; /* a crowd along the line: not searched */
    mb->uv[mb->n][0] = b->u_px, mb->uv[mb->n][1] = b->v_px;
    mb->X[mb->n] = X;
    mb->n++;
  }
  return mb->n;
}

/* Member k given candidate c is consistent with the members before it. */
static int fits(const Search *s, int k, int c)
{
  const Member *a = &s->mb[k];
  for (int l = 0; l < k; l++) {
    int cl = s->pick[l];
    if (cl < 0)
      continue;
    const Member *b = &s->mb[l];
    double mean, tol;
    if (hypot(b->uv[cl][0] - a->uv[c][0], b->uv[cl][1] - a->uv[c][1]) < 0.5 ||
        !ad_trk_learnt_distance(s->t, a->marker, b->marker, &mean, &tol) ||
        fabs(ad_v3_norm(ad_v3_sub(a->X[c], b->X[cl])) - mean) > tol)
      return 0;
  }
  return 1;
}

/* Every assignment from member k on (step 2), the best kept (step 3). */
static void enumerate(Search *s, int k, int placed)
{
  if (k == s->n) {
    if (placed < 2 || placed < s->best_count)
      return;
    if (placed > s->best_count)
      s->best_count = placed, s->n_best = 0;
    s->n_best++;
    memcpy(s->best, s->pick, sizeof s->best);
    return;
  }
  s->pick[k] = -1;
  enumerate(s, k + 1, placed);
  for (int c = 0; c < s->mb[k].n; c++)
    if (fits(s, k, c)) {
      s->pick[k] = c;
      enumerate(s, k + 1, placed + 1);
    }
  s->pick[k] = -1;
}

int ad_trk_stereo_joint(AdTracker *t, int c, const AdImage8 *img, const double *other_uv,
                        const AdTrackPoint *out)
{
  if (!t->stereo || !t->mate || !other_uv || c < 0)
    return 0;
  Member mb[JOINT_MAX];
  int n = 0;
  for (size_t i = 0; i < t->n; i++) {
    const Marker *m = &t->m[i];
    if (m->cluster != c)
      continue;
    if (m->X_ok)
      return 0; /* a mate seen in both views: tracker_stereo_rigid.c's case */
    if (!m->dormant)
      continue;
    if (n == JOINT_MAX)
      return 0;
    if (ad_trk_line_candidates(t, i, img, other_uv + 2 * i, out, &mb[n]) > 0)
      n++;
  }
  if (n < 2)
    return 0;
  Search s = {.t = t, .mb = mb, .n = n, .best_count = 0, .n_best = 0};
  enumerate(&s, 0, 0);
  if (s.n_best != 1)
    return 0;
  int placed = 0;
  for (int k = 0; k < n; k++) {
    if (s.best[k] < 0)
      continue;
    Marker *m = &t->m[mb[k].marker];
    m->qu = mb[k].uv[s.best[k]][0], m->qv = mb[k].uv[s.best[k]][1];
    m->qs = 0.5 * t->scale;
    m->q_next = 0;
    m->joint_now = 1;
    placed++;
  }
  return placed;
}
