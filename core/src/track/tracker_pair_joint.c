/* tracker_pair_joint.c — a segment lost in both cameras at once found
 * again by a joint search of both views (track.h: ad_tracker_pair_step,
 * AD_TRACK_FLAG_RELOCKED).
 *
 * Where it sits: ad_tracker_pair_step (tracker_pair.c) calls it after
 * both cameras have stepped a frame. The re-acquisition of one camera
 * (tracker_reacquire.c, tracker_stereo_rigid.c, tracker_stereo_joint.c)
 * leans on the other camera's positions of the segment; in the fast part
 * of the virtual lab's lift the hand's three balls are lost in both views
 * together, so neither camera can give the other a ray and both wait on
 * their 2D predictions (12 px off in camera 1) for the rest of the trial.
 *
 * The search, for each cluster of three markers none of which is seen in
 * both views and one at least lost in both:
 *   1. in each camera k where marker i is TRACKED, its position is its one
 *      blob; elsewhere the blobs within R = clamp(4 σ, 12, max_search) px
 *      × scale of its prediction there (SEARCHING: its cluster's; else
 *      its filter's), each of the marker's size and contrast (within 2 ×:
 *      the hand's balls lose contrast in the fast part) and roundness,
 *      touching no other marker-sized blob, no other marker's; at most 6
 *      per marker and view;
 *   2. each pair (blob in camera 1, blob in camera 2) triangulated
 *      (ad_recon_point, reprojection RMS ≤ epipolar_tolerance_px: the pair
 *      meets the epipolar constraint): marker i's 3D candidates;
 *   3. an assignment gives each marker one candidate, each blob of a
 *      view to one marker at most; it is consistent when every pair of
 *      markers has a learnt 3D distance (camera 1's tracker,
 *      tracker_stereo_rigid.c) and meets it within δ_ij;
 *   4. and when it has the cluster's handedness h = n̂·(R − X̄)/|R − X̄|,
 *      n = (X_2 − X_1) × (X_3 − X_1), X̄ their centroid, against each
 *      reference R whose sign is settled: camera 1's centre, camera 2's,
 *      the next segment's centroid (its markers all seen in both views).
 *      A sign is learnt every frame the cluster is all seen in both views
 *      and settled after ≥ 10 frames with never the other sign and |h| ≥
 *      0.2 (the lift's hand: against camera 2's centre |h| ≥ 0.26, against
 *      camera 1's the sign flips, against the forearm |h| falls to 0.05 —
 *      those are not used); now h must have it with |h| ≥ 0.1. Distances
 *      alone do not tell the hand's HA2 from HA3 (HA1–HA2 57.6 mm, HA1–HA3
 *      58.7 mm, within δ of each other), and its 2D predictions after a
 *      long loss can be a marker spacing off (12 px: HA1's window held
 *      HA2's ball, and a first version without this test re-locked the
 *      two swapped in both views); swapping two labels flips h. With two
 *      markers a swap keeps every distance, so all three are needed.
 *      Exactly one such assignment must exist, else nothing is done (a
 *      wrong confident position is worse than a gap);
 *   5. a marker placed in relock_frames frames in a row, its blob's offset
 *      from its prediction changing by at most 1.5 px × scale a frame, is
 *      re-locked in each view where it is not TRACKED (TRACKED, RELOCKED;
 *      the frames before stay gaps), and the frame's clean positions are
 *      recorded again so that the cluster's 2D offsets start from there.
 * Its cost: a few blob detections per searching marker and frame, only
 * while a segment is lost in both views. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/reconstruct.h"
#include "stereo_help.h"
#include "tracker_internal.h"

#define PJ_MAX 3  /* markers of a cluster searched together */
#define PJ_BLOBS 6
#define PJ_CAND 8

#define PJ_CONTRAST 2.0
#define CHIR_FRAMES 10.0
#define N_REF 3 /* handedness references: camera 1's centre, camera 2's, the next segment */

typedef struct {
  size_t marker;
  int fixed[2]; /* TRACKED in that view: b[k][0] is its position */
  int nb[2];
  AdBlob b[2][PJ_BLOBS];
  int n;
  int pick[PJ_CAND][2]; /* indices in b[0], b[1] */
  AdVec3 X[PJ_CAND];
} Member;

typedef struct {
  const AdTracker *t;
  Member *mb;
  int n;
  AdVec3 ref[N_REF];
  double learnt[N_REF]; /* the learnt handedness sign against each: +1, -1, 0 unsettled */
  int pick[PJ_MAX], best[PJ_MAX];
  int n_best;
} Search;

/* Step 1 in camera t: marker i's blobs within R of (cu, cv) ± sigma; -1
 * when there are too many. */
static int blobs_near(AdTracker *t, size_t i, const AdImage8 *img, const AdTrackPoint *out,
                      double cu, double cv, double sigma, AdBlob *b)
{
  const Marker *m = &t->m[i];
  double s = t->scale;
  double R = fmin(fmax(4.0 * sigma, 12.0 * s), t->o.max_search_px - 4.0 * s);
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, cu, cv, R + 4.0 * s, &t->o.blob,
                             &t->scratch);
  int n = 0;
  for (size_t k = 0; k < nd && k < MAX_DET; k++) {
    const AdBlob *d = &t->det[k];
    if (hypot(d->u_px - cu, d->v_px - cv) > R || d->quality < t->o.min_quality ||
        (m->radius_avg > 0 && (d->radius_px > t->o.max_size_change * m->radius_avg ||
                               d->radius_px * t->o.max_size_change < m->radius_avg)) ||
        (m->contrast_avg > 0 && (d->contrast > PJ_CONTRAST * m->contrast_avg ||
                                 PJ_CONTRAST * d->contrast < m->contrast_avg)) ||
        ad_trk_blob_owner(t, d->u_px, d->v_px) >= 0)
      continue;
    int clean = 1;
    for (size_t l = 0; l < nd && l < MAX_DET && clean; l++)
      clean = l == k || t->det[l].radius_px > 3.0 * d->radius_px ||
              hypot(t->det[l].u_px - d->u_px, t->det[l].v_px - d->v_px) >=
                  d->radius_px + t->det[l].radius_px + s;
    for (size_t j = 0; j < t->n && clean; j++)
      clean = j == i || out[j].state == AD_TRACK_LOST || !isfinite(out[j].u_px) ||
              hypot(out[j].u_px - d->u_px, out[j].v_px - d->v_px) >= d->radius_px + 1.5 * s;
    if (!clean)
      continue;
    if (n == PJ_BLOBS)
      return -1; /* a crowd: not searched */
    b[n++] = *d;
  }
  return n;
}

/* Member e's blobs in camera k (step 1); 0 when it cannot be searched there. */
static int member_view(AdTracker *t, size_t i, const AdImage8 *img, const AdTrackPoint *out,
                       Member *e, int k)
{
  const Marker *m = &t->m[i];
  e->fixed[k] = out[i].state == AD_TRACK_TRACKED;
  if (e->fixed[k]) {
    e->nb[k] = 1;
    e->b[k][0] = (AdBlob){.u_px = out[i].u_px, .v_px = out[i].v_px,
                          .radius_px = out[i].radius_px, .quality = out[i].quality};
    return 1;
  }
  double cu = m->qu, cv = m->qv, sg = m->qs;
  if (!m->dormant) {
    if (!m->active)
      return 0;
    cu = m->cu, cv = m->cv, sg = sqrt(fmax(m->su, m->sv));
  }
  if (!isfinite(cu) || !isfinite(cv) || !isfinite(sg))
    return 0;
  e->nb[k] = blobs_near(t, i, img, out, cu, cv, sg, e->b[k]);
  return e->nb[k] >= 0;
}

/* Step 2: marker e's 3D candidates from its blobs in both views. */
static int triangulate(const AdTracker *t0, Member *e)
{
  AdDltCamera cams[2] = {t0->self, t0->other};
  AdReconOptions ro = ad_recon_default_options();
  e->n = 0;
  for (int a = 0; a < e->nb[0]; a++)
    for (int b = 0; b < e->nb[1]; b++) {
      double uv[4] = {e->b[0][a].u_px, e->b[0][a].v_px, e->b[1][b].u_px, e->b[1][b].v_px};
      double res = NAN;
      int nv = 0;
      AdVec3 X;
      if (ad_recon_point(&X, &res, &nv, cams, 2, uv, &ro) != AD_OK || nv < 2 ||
          !ad_v3_isfinite(X) || !(res <= t0->o.epipolar_tolerance_px))
        continue;
      if (e->n == PJ_CAND)
        return -1;
      e->pick[e->n][0] = a, e->pick[e->n][1] = b;
      e->X[e->n++] = X;
    }
  return e->n;
}

static int same_blob(const AdBlob *a, const AdBlob *b)
{
  return hypot(a->u_px - b->u_px, a->v_px - b->v_px) < 0.5;
}

/* The handedness of three points against R (step 4); NAN when degenerate. */
static double handedness(AdVec3 X0, AdVec3 X1, AdVec3 X2, AdVec3 R)
{
  AdVec3 nrm = ad_v3_cross(ad_v3_sub(X1, X0), ad_v3_sub(X2, X0));
  AdVec3 c = ad_v3_scale(ad_v3_add(ad_v3_add(X0, X1), X2), 1.0 / 3.0), w = ad_v3_sub(R, c);
  double a = ad_v3_norm(nrm), b = ad_v3_norm(w);
  return a > 0 && b > 0 ? ad_v3_dot(nrm, w) / (a * b) : (double)NAN;
}

static int fits(const Search *s, int k, int c)
{
  const Member *a = &s->mb[k];
  for (int l = 0; l < k; l++) {
    const Member *b = &s->mb[l];
    int cl = s->pick[l];
    double mean, tol;
    if (same_blob(&a->b[0][a->pick[c][0]], &b->b[0][b->pick[cl][0]]) ||
        same_blob(&a->b[1][a->pick[c][1]], &b->b[1][b->pick[cl][1]]) ||
        !ad_trk_learnt_distance(s->t, a->marker, b->marker, &mean, &tol) ||
        fabs(ad_v3_norm(ad_v3_sub(a->X[c], b->X[cl])) - mean) > tol)
      return 0;
  }
  return 1;
}

/* Steps 3–4: every assignment placing all members. */
static void enumerate(Search *s, int k)
{
  if (k == s->n) {
    for (int r = 0; r < N_REF; r++) {
      double h = handedness(s->mb[0].X[s->pick[0]], s->mb[1].X[s->pick[1]],
                            s->mb[2].X[s->pick[2]], s->ref[r]);
      if (s->learnt[r] != 0.0 && !(h * s->learnt[r] >= 0.1))
        return;
    }
    if (s->n_best++ == 0)
      memcpy(s->best, s->pick, sizeof s->best);
    return;
  }
  for (int c = 0; c < s->mb[k].n; c++)
    if (fits(s, k, c)) {
      s->pick[k] = c;
      enumerate(s, k + 1);
    }
}

/* Step 5 for marker i of camera t on blob b (the partner's blob ob): its
 * offset from the prediction may change by 1.5 px × scale a frame (the
 * blob moves with the segment, not a still spot the prediction passes). */
static int count_frame(AdTracker *t, size_t i, const AdBlob *b, const AdBlob *ob,
                       AdTrackPoint *p)
{
  Marker *m = &t->m[i];
  double qu = m->dormant ? m->qu : m->cu, qv = m->dormant ? m->qv : m->cv;
  double du = b->u_px - qu, dv = b->v_px - qv;
  int steady = m->pj_run > 0 && m->pj_step == t->step - 1 &&
               hypot(du - m->pj_du, dv - m->pj_dv) <= 1.5 * t->scale;
  m->pj_run = steady ? m->pj_run + 1 : 1;
  if (m->pj_run >= t->o.relock_frames && m->pj_run > 1) {
    double ouv[2] = {ob->u_px, ob->v_px};
    m->relock_u = m->pj_u, m->relock_v = m->pj_v;
    ad_trk_relock(t, i, b, ouv, p);
    m->pj_run = 0;
    return 1;
  }
  m->pj_step = t->step;
  m->pj_u = b->u_px, m->pj_v = b->v_px;
  m->pj_du = du, m->pj_dv = dv;
  return 0;
}

/* The centroid of cluster c's markers, all seen in both views (X_ok). */
static int centroid(const AdTracker *t, int c, AdVec3 *R)
{
  AdVec3 sum = {0, 0, 0};
  int n = 0;
  for (size_t j = 0; j < t->n; j++)
    if (t->m[j].cluster == c) {
      if (!t->m[j].X_ok)
        return 0;
      sum = ad_v3_add(sum, t->m[j].X_now);
      n++;
    }
  if (n == 0)
    return 0;
  *R = ad_v3_scale(sum, 1.0 / n);
  return 1;
}

/* Cluster c's markers (at most 3 kept), their count. */
static int members_of(const AdTracker *t, int c, size_t *idx)
{
  int n = 0;
  for (size_t j = 0; j < t->n; j++)
    if (t->m[j].cluster == c) {
      if (n == PJ_MAX)
        return PJ_MAX + 1;
      idx[n++] = j;
    }
  return n;
}

/* The handedness of cluster c (markers idx) against reference r (R, NULL
 * when not available this frame), learnt while its markers are all seen in
 * both views; returns the learnt sign, 0 while not settled. */
static double learn_sign(AdTracker *t0, const size_t *idx, int r, const AdVec3 *R)
{
  double *ch = &t0->chir[(N_REF * idx[0] + (size_t)r) * 3];
  int all = R != NULL;
  for (int k = 0; k < 3 && all; k++)
    all = t0->m[idx[k]].X_ok;
  if (all) {
    double h = handedness(t0->m[idx[0]].X_now, t0->m[idx[1]].X_now, t0->m[idx[2]].X_now, *R);
    if (isfinite(h)) {
      ch[h > 0 ? 0 : 1] += 1.0;
      ch[2] = fmin(ch[2], fabs(h));
    }
  }
  if (R && ch[0] >= CHIR_FRAMES && ch[1] == 0 && ch[2] >= 0.2)
    return 1.0;
  if (R && ch[1] >= CHIR_FRAMES && ch[0] == 0 && ch[2] >= 0.2)
    return -1.0;
  return 0.0;
}

void ad_trk_pair_joint(AdTracker *const t[2], const AdImage8 *const img[2],
                       AdTrackPoint *const out[2])
{
  AdTracker *t0 = t[0];
  if (!t0->stereo || !t0->mate || !t0->clusters || !t[1]->clusters)
    return;
  if (!t0->chir) {
    t0->chir = malloc(N_REF * 3 * t0->n * sizeof *t0->chir);
    if (!t0->chir)
      return;
    for (size_t i = 0; i < N_REF * t0->n; i++)
      t0->chir[3 * i] = t0->chir[3 * i + 1] = 0.0, t0->chir[3 * i + 2] = INFINITY;
  }
  int max_c = -1;
  for (size_t i = 0; i < t0->n; i++)
    max_c = t0->m[i].cluster > max_c ? t0->m[i].cluster : max_c;
  for (int c = 0; c <= max_c; c++) {
    size_t idx[PJ_MAX];
    if (members_of(t0, c, idx) != 3)
      continue;
    AdVec3 R[N_REF];
    double sign[N_REF];
    int ref[N_REF] = {ad_dlt_camera_centre(&t0->self, &R[0]) == AD_OK,
                      ad_dlt_camera_centre(&t0->other, &R[1]) == AD_OK,
                      centroid(t0, c > 0 ? c - 1 : c + 1, &R[2])};
    int settled = 0;
    for (int r = 0; r < N_REF; r++) {
      sign[r] = learn_sign(t0, idx, r, ref[r] ? &R[r] : NULL);
      settled += sign[r] != 0.0;
    }
    int any_x = 0, lost_both = 0;
    for (int k = 0; k < 3; k++) {
      size_t i = idx[k];
      any_x = any_x || t0->m[i].X_ok || t[1]->m[i].X_ok;
      lost_both = lost_both || (out[0][i].state != AD_TRACK_TRACKED &&
                                out[1][i].state != AD_TRACK_TRACKED);
    }
    if (!settled || any_x || !lost_both)
      continue;
    Member mb[PJ_MAX];
    int ok = 1;
    for (int k = 0; k < 3 && ok; k++) {
      mb[k].marker = idx[k];
      for (int v = 0; v < 2 && ok; v++)
        ok = member_view(t[v], idx[k], img[v], out[v], &mb[k], v);
      ok = ok && triangulate(t0, &mb[k]) > 0;
    }
    if (!ok)
      continue;
    Search s = {.t = t0, .mb = mb, .n = 3, .n_best = 0};
    memcpy(s.ref, R, sizeof s.ref);
    memcpy(s.learnt, sign, sizeof s.learnt);
    enumerate(&s, 0);
    if (s.n_best != 1)
      continue;
    int relocked = 0;
    for (int k = 0; k < 3; k++) {
      const Member *e = &mb[k];
      const int *pk = e->pick[s.best[k]];
      for (int v = 0; v < 2; v++)
        if (!e->fixed[v])
          relocked += count_frame(t[v], e->marker, &e->b[v][pk[v]], &e->b[1 - v][pk[1 - v]],
                                  &out[v][e->marker]);
    }
    /* The frame's clean positions again, with those re-locked: the
     * cluster's 2D offsets start from here, not from before the loss. */
    for (int v = 0; v < 2 && relocked; v++)
      ad_trk_rigid_record(t[v], out[v]);
  }
}
