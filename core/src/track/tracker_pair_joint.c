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
 *      where that finds no single assignment (or some of the cluster's
 *      markers are seen in both views, the others lost in both), the
 *      sphere search: marker i's ball lies on |X − C| = r_i ± tol_i about
 *      the segment's joint centre C with a neighbour seen in both views
 *      (tracker_joint_centre.c; only when the handedness against C is
 *      settled, step 4), so its blobs are those within the sphere's
 *      outline in each view (C's image, radius the farthest image of C ±
 *      (r_i + tol_i) along the lab's axes × 1.1; windows of max_search
 *      px, six more around the first when the outline is larger), at most
 *      16, and step 2 keeps only the points on the sphere;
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
 *      the next segment's centroid (its markers all seen in both views),
 *      the joint centres (tracker_pair_hand.c). A sign is learnt every frame the cluster is all seen in both views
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
 *   5. (tracker_pair_relock.c) a marker placed in relock_frames frames
 *      in a row, its blob's offset from its prediction changing by at
 *      most 1.5 px × scale a frame (on the sphere: its offset from C's
 *      image changing by ≤ 12 px × scale a frame, and that change by ≤
 *      1.5 px × scale), is re-locked in each view where it is not TRACKED (TRACKED, RELOCKED;
 *      the frames before stay gaps), and the frame's clean positions are
 *      recorded again so that the cluster's 2D offsets start from there.
 * Its cost: a few blob detections per searching marker and frame (up to
 * 7 per view on the sphere), only while a segment is lost in both views.
 * Measured (track15): the sphere search re-locks a segment hidden in both
 * views while its joint turned by 0.9–1.3 rad (test_tracker_joint_centre:
 * 0 → 65 % and 53 → 77 % within 1 px after its return); on the 40
 * virtual-lab runs it never fires (the neighbour is seldom seen in both
 * views long enough for the joint's fit, README). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/reconstruct.h"
#include "stereo_help.h"
#include "tracker_internal.h"

#define PJ_MAX 3  /* markers of a cluster searched together */
#define PJ_BLOBS 6   /* blobs per marker and view near its prediction */
#define PJ_SBLOBS 16 /* on its sphere about a joint centre */
#define PJ_CAND 8

#define PJ_CONTRAST 2.0

typedef struct {
  size_t marker;
  int fixed[2]; /* TRACKED in that view: b[k][0] is its position */
  int nb[2];
  AdBlob b[2][PJ_SBLOBS];
  int sphere;       /* searched on its sphere |X − C| = r ± tol, m */
  AdVec3 C;
  double r, tol;
  double ref[2][2]; /* px: C's image in each view (the sphere search's reference) */
  int n;
  int pick[PJ_CAND][2]; /* indices in b[0], b[1] */
  AdVec3 X[PJ_CAND];
} Member;

typedef struct {
  const AdTracker *t;
  Member *mb;
  int n;
  AdVec3 ref[AD_TRK_N_REF];
  double learnt[AD_TRK_N_REF]; /* the learnt handedness sign against each: +1, -1, 0 unsettled */
  int pick[PJ_MAX], best[PJ_MAX];
  int n_best;
} Search;

/* Step 1 in camera t: marker i's blobs within R px of (cu, cv) (at most
 * max_search_px − 4 px × scale) and within Rq of q, added to the n in b
 * (a blob already there is not added again); the count, -1 when more than
 * cap. */
static int blobs_near(AdTracker *t, size_t i, const AdImage8 *img, const AdTrackPoint *out,
                      double cu, double cv, double R, const double *q, double Rq, AdBlob *b,
                      int n, int cap)
{
  const Marker *m = &t->m[i];
  double s = t->scale;
  R = fmin(R, t->o.max_search_px - 4.0 * s);
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, cu, cv, R + 4.0 * s, &t->o.blob,
                             &t->scratch);
  for (size_t k = 0; k < nd && k < MAX_DET; k++) {
    const AdBlob *d = &t->det[k];
    int seen = 0;
    for (int l = 0; l < n && !seen; l++)
      seen = hypot(b[l].u_px - d->u_px, b[l].v_px - d->v_px) < 0.5;
    if (seen || hypot(d->u_px - cu, d->v_px - cv) > R ||
        hypot(d->u_px - q[0], d->v_px - q[1]) > Rq || d->quality < t->o.min_quality ||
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
    if (n == cap)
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
  if (e->sphere) {
    /* The sphere's outline in this view: C's image, and the farthest
     * image of C ± r along the lab's axes (× 1.1: perspective). */
    double *q = e->ref[k], R = 0.0;
    if (ad_dlt_project(&t->self, e->C, &q[0], &q[1]) != 0 || !isfinite(q[0]) ||
        !isfinite(q[1]))
      return 0;
    for (int a = 0; a < 6; a++) {
      AdVec3 d = {0, 0, 0};
      double u, v, *da = a % 3 == 0 ? &d.x : a % 3 == 1 ? &d.y : &d.z;
      *da = a < 3 ? e->r + e->tol : -(e->r + e->tol);
      if (ad_dlt_project(&t->self, ad_v3_add(e->C, d), &u, &v) != 0 || !isfinite(u) ||
          !isfinite(v))
        return 0;
      R = fmax(R, hypot(u - q[0], v - q[1]));
    }
    /* Searched in windows of at most max_search_px: C's image and, for a
     * larger outline, six around it (a hexagonal cover, up to about 2 × that). */
    double Rq = 1.1 * R + 2.0 * t->scale, W = t->o.max_search_px - 4.0 * t->scale;
    int n = blobs_near(t, i, img, out, q[0], q[1], Rq, q, Rq, e->b[k], 0, PJ_SBLOBS);
    for (int a = 0; a < 6 && Rq > W && n >= 0; a++) {
      double ang = a * acos(-1.0) / 3.0, d = fmin(Rq - 0.5 * W, W * sqrt(3.0) * 0.999);
      n = blobs_near(t, i, img, out, q[0] + d * cos(ang), q[1] + d * sin(ang), W, q, Rq,
                     e->b[k], n, PJ_SBLOBS);
    }
    e->nb[k] = n;
    return n >= 0;
  }
  double cu = m->qu, cv = m->qv, sg = m->qs;
  if (!m->dormant) {
    if (!m->active)
      return 0;
    cu = m->cu, cv = m->cv, sg = sqrt(fmax(m->su, m->sv));
  }
  if (!isfinite(cu) || !isfinite(cv) || !isfinite(sg))
    return 0;
  double R = fmax(4.0 * sg, 12.0 * t->scale), q[2] = {cu, cv};
  e->nb[k] = blobs_near(t, i, img, out, cu, cv, R, q, INFINITY, e->b[k], 0, PJ_BLOBS);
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
          !ad_v3_isfinite(X) || !(res <= t0->o.epipolar_tolerance_px) ||
          (e->sphere && !(fabs(ad_v3_norm(ad_v3_sub(X, e->C)) - e->r) <= e->tol)))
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
    for (int r = 0; r < AD_TRK_N_REF; r++) {
      if (s->learnt[r] == 0.0)
        continue; /* not settled, or not available now */
      double h = ad_trk_handedness(s->mb[0].X[s->pick[0]], s->mb[1].X[s->pick[1]],
                                   s->mb[2].X[s->pick[2]], s->ref[r]);
      if (!(h * s->learnt[r] >= 0.1))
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

/* Steps 1–4 for the cluster's markers idx: near their predictions (side
 * −1) or on their spheres about its joint centre with the previous (side
 * 0) or the next (1) segment; the number of assignments (s->best: the
 * first). */
static int search(AdTracker *const t[2], const AdImage8 *const img[2],
                  AdTrackPoint *const out[2], const size_t *idx, int side, Search *s)
{
  AdVec3 C;
  double r[3], tol[3];
  if (side >= 0 && !ad_trk_joint_centre(t[0], t[0]->m[idx[0]].cluster, side, &C, r, tol))
    return 0;
  for (int k = 0; k < 3; k++) {
    Member *e = &s->mb[k];
    e->marker = idx[k];
    e->sphere = side >= 0;
    if (e->sphere)
      e->C = C, e->r = r[k], e->tol = tol[k];
    for (int v = 0; v < 2; v++)
      if (!member_view(t[v], idx[k], img[v], out[v], e, v))
        return 0;
    if (triangulate(t[0], e) <= 0)
      return 0;
  }
  s->n_best = 0;
  enumerate(s, 0);
  return s->n_best;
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

void ad_trk_pair_joint(AdTracker *const t[2], const AdImage8 *const img[2],
                       AdTrackPoint *const out[2])
{
  AdTracker *t0 = t[0];
  if (!t0->stereo || !t0->mate || !t0->clusters || !t[1]->clusters)
    return;
  ad_trk_joint_learn(t[0]);
  ad_trk_joint_learn(t[1]);
  int max_c = -1;
  for (size_t i = 0; i < t0->n; i++)
    max_c = t0->m[i].cluster > max_c ? t0->m[i].cluster : max_c;
  for (int c = 0; c <= max_c; c++) {
    size_t idx[PJ_MAX];
    if (members_of(t0, c, idx) != 3)
      continue;
    AdVec3 R[AD_TRK_N_REF];
    double sign[AD_TRK_N_REF];
    int settled = ad_trk_pair_hand(t0, c, idx, R, sign);
    int any_x = 0, all_x = 1, lost_both = 0;
    for (int k = 0; k < 3; k++) {
      size_t i = idx[k];
      any_x = any_x || t0->m[i].X_ok || t[1]->m[i].X_ok;
      all_x = all_x && (t0->m[i].X_ok || t[1]->m[i].X_ok);
      lost_both = lost_both || (out[0][i].state != AD_TRACK_TRACKED &&
                                out[1][i].state != AD_TRACK_TRACKED);
    }
    if (!settled || all_x || !lost_both)
      continue;
    Member mb[PJ_MAX];
    Search s = {.t = t0, .mb = mb, .n = 3, .n_best = 0};
    memcpy(s.ref, R, sizeof s.ref);
    memcpy(s.learnt, sign, sizeof s.learnt);
    /* Near the predictions; else on the spheres about a joint centre
     * whose handedness is learnt (a mirror image keeps every distance). */
    int found = any_x ? 0 : search(t, img, out, idx, -1, &s);
    for (int side = 0; side < 2 && found != 1; side++)
      if (sign[3 + side] != 0.0)
        found = search(t, img, out, idx, side, &s);
    if (found != 1)
      continue;
    int relocked = 0;
    for (int k = 0; k < 3; k++) {
      const Member *e = &mb[k];
      const int *pk = e->pick[s.best[k]];
      for (int v = 0; v < 2; v++)
        if (!e->fixed[v])
          relocked += ad_trk_pair_relock(t[v], e->marker, &e->b[v][pk[v]], &e->b[1 - v][pk[1 - v]],
                                         e->sphere ? e->ref[v] : NULL, &out[v][e->marker]);
    }
    /* The frame's clean positions again, with those re-locked: the
     * cluster's 2D offsets start from here, not from before the loss. */
    for (int v = 0; v < 2 && relocked; v++)
      ad_trk_rigid_record(t[v], out[v]);
  }
}
