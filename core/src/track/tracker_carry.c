/* tracker_carry.c — a marker carried by both cameras and its rigid
 * segment where its own view cannot place it: its blob shared with another
 * marker, hidden among its neighbours' balls, or searched for (track.h:
 * ad_tracker_pair_step, AD_TRACK_FLAG_CARRIED).
 *
 * Where it sits: the last stage of ad_tracker_pair_step (tracker_pair.c),
 * after the confirmation (tracker_confirm.c). Like it, it changes the
 * frame's outcome only (state, position, flag), never a tracker's filter,
 * clusters or learnt distances, so what the next frames see is what they
 * saw before and a carried position never vouches for another.
 *
 * Why: two balls merged into one blob (the demo's hand, camera 1: HA3
 * behind HA1, UNCERTAIN, SHARED, a stop for review at every frame in the
 * digitiser) and a marker searching beside its neighbours (the virtual
 * lab's eight runs: ≈ 460 missed marker-frames with the marker TRACKED in
 * the other view and both its mates in both) have no blob of their own in
 * this view, yet the other camera follows them and their segment is rigid.
 * For each segment (rigid cluster) in camera k:
 *   - its fixed markers: TRACKED in both views, triangulated
 *     (ad_recon_point, reprojection RMS ≤ CARRY_RAY_PX × scale): X_f;
 *   - its carried markers: not TRACKED here, TRACKED in the other view:
 *     their 3D points lie on that view's ray X = C + s d;
 *   - each carried marker's depth s from the fixed mate whose sphere
 *     |X − X_f| = d_f (the learnt distance, tracker_stereo_rigid.c) the ray
 *     crosses most steeply: at most two roots (tracker_stereo_rigid.c's
 *     formula), each with its spread, the image of the ray's stretch over
 *     which that sphere is met within its tolerance;
 *   - a placement (one root per carried marker) is consistent when every
 *     learnt distance — to each fixed mate, between carried markers —
 *     holds within its tolerance δ = max(3 %, 3 σ), each carried marker
 *     checked by at least CARRY_MIN_CHECKS of them besides the sphere its
 *     depth came from (the two views and the segment agree: a root alone
 *     always exists);
 *   - it is usable when each carried marker's image has a spread ≤
 *     CARRY_SPREAD_PX × scale, lies on a blob (within its radius + 0.5 px
 *     × scale: the ball is seen, merged or not) and, where the marker has
 *     a position here (UNCERTAIN), within CARRY_OWN_PX × scale of it;
 *   - the consistent placements must image each carried marker within
 *     CARRY_SPREAD_PX × scale of each other; where they do not (a ray
 *     meets the circle of two mates' spheres twice: the distances cannot
 *     tell), the usable one nearest the markers' predictions here is taken
 *     only when it lies within CARRY_PRED_PX × scale of them and every
 *     other one farther than twice that (the virtual lab's reach, camera
 *     1: HA1 carried 7 px off onto another blob before this rule; its own
 *     ball was not found by the blob search, its prediction 0.07 px off).
 * Each carried marker is then TRACKED at the image of its 3D point (flag
 * CARRIED, its other flags kept).
 * Measured (the virtual lab's eight runs, README "Tracking and
 * synchronisation"): 374 positions carried, median 0.16–0.32 px from the
 * truth per run, 2 of them 1.2–1.5 px, none > 3 px; with a spread bar of
 * 0.5 px instead of 1.5 px only 32 were carried (their true error was
 * 0.1–0.2 px: the 3 % tolerance is a loose bound). */
#include <math.h>
#include <string.h>

#include "stereo_help.h"
#include "tracker_carry.h"

/* The image spread of the ray's stretch around depth s over which sphere
 * (centre X, tolerance tol) is met within tol; and the steepness |cos|. */
static double spread_at(const AdTracker *t, const Carried *c, double s, AdVec3 X, double tol,
                        double *cosine)
{
  AdVec3 P = ad_v3_add(c->C, ad_v3_scale(c->d, s)), r = ad_v3_sub(P, X);
  double rn = ad_v3_norm(r);
  *cosine = rn > 0 ? fabs(ad_v3_dot(r, c->d)) / rn : 0.0;
  if (!(*cosine > 1e-6))
    return INFINITY;
  double ds = tol / *cosine, u0, v0, u1, v1;
  if (ad_dlt_project(&t->self, ad_v3_add(c->C, ad_v3_scale(c->d, s - ds)), &u0, &v0) != 0 ||
      ad_dlt_project(&t->self, ad_v3_add(c->C, ad_v3_scale(c->d, s + ds)), &u1, &v1) != 0)
    return INFINITY;
  return 0.5 * hypot(u1 - u0, v1 - v0);
}

/* Carried marker c's depths from the fixed mate whose sphere its ray
 * crosses most steeply (smallest spread); 0 when none gives one. */
static int roots(const Segment *g, Carried *c)
{
  const AdTracker *t = g->t;
  c->n_root = 0;
  double best = INFINITY;
  for (int f = 0; f < g->n_fixed; f++) {
    double mean, tol;
    if (!ad_trk_learnt_distance(t, c->i, g->fixed[f], &mean, &tol))
      continue;
    AdVec3 w = ad_v3_sub(c->C, g->Xf[f]);
    double b = ad_v3_dot(w, c->d), disc = b * b - (ad_v3_dot(w, w) - mean * mean);
    double s[2];
    int n = 0;
    if (disc > 0)
      s[n++] = -b - sqrt(disc), s[n++] = -b + sqrt(disc);
    else if (fabs(sqrt(fmax(ad_v3_dot(w, w) - b * b, 0.0)) - mean) <= tol)
      s[n++] = -b;
    double sig[2], worst = 0.0, cosine;
    int m = 0;
    for (int k = 0; k < n; k++) {
      if (!(s[k] > 0))
        continue;
      double sg = spread_at(t, c, s[k], g->Xf[f], tol, &cosine);
      s[m] = s[k], sig[m] = sg, worst = fmax(worst, sg), m++;
    }
    if (m > 0 && worst < best) {
      best = worst;
      c->n_root = m;
      for (int k = 0; k < m; k++)
        c->s[k] = s[k], c->sig[k] = sig[k];
    }
  }
  return c->n_root;
}

int ad_trk_carry_blob_at(AdTracker *t, const AdImage8 *img, double u, double v)
{
  double s = t->scale;
  if (!(u > 0 && v > 0 && u < img->width && v < img->height))
    return 0;
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, u, v, 6.0 * s, &t->o.blob, &t->scratch);
  for (size_t k = 0; k < nd && k < MAX_DET; k++)
    if (hypot(t->det[k].u_px - u, t->det[k].v_px - v) <= t->det[k].radius_px + 0.5 * s)
      return 1;
  return 0;
}

AdVec3 ad_trk_carry_point(const Carried *a, int r)
{
  return ad_v3_add(a->C, ad_v3_scale(a->d, a->s[r]));
}

/* Combination `pick` (each carried marker's root): every learnt distance
 * held, and each carried marker checked CARRY_MIN_CHECKS times beyond its
 * root's own sphere (counted loosely: any distance it takes part in). */
static int consistent(const Segment *g, const int *pick)
{
  const AdTracker *t = g->t;
  for (int a = 0; a < g->n_cr; a++) {
    AdVec3 Xa = ad_trk_carry_point(&g->cr[a], pick[a]);
    int checks = -1; /* the root's own sphere is held by construction */
    for (int f = 0; f < g->n_fixed; f++) {
      double mean, tol;
      if (!ad_trk_learnt_distance(t, g->cr[a].i, g->fixed[f], &mean, &tol))
        continue;
      if (fabs(ad_v3_norm(ad_v3_sub(Xa, g->Xf[f])) - mean) > tol)
        return 0;
      checks++;
    }
    for (int b = 0; b < g->n_cr; b++) {
      double mean, tol;
      if (b == a || !ad_trk_learnt_distance(t, g->cr[a].i, g->cr[b].i, &mean, &tol))
        continue;
      if (fabs(ad_v3_norm(ad_v3_sub(Xa, ad_trk_carry_point(&g->cr[b], pick[b]))) - mean) > tol)
        return 0;
      checks++;
    }
    if (checks < (g->two_rays ? 0 : CARRY_MIN_CHECKS))
      return 0;
  }
  return 1;
}

/* Combinations a and b image every carried marker within the spread. */
static int same_place(const Segment *g, const int *a, const int *b, double tol)
{
  for (int k = 0; k < g->n_cr; k++) {
    const double *u0 = g->cr[k].uv[a[k]], *u1 = g->cr[k].uv[b[k]];
    if (hypot(u0[0] - u1[0], u0[1] - u1[1]) > tol)
      return 0;
  }
  return 1;
}

/* The farthest of combination pick's images from the markers' predictions
 * here (INFINITY when one has none). */
static double off_prediction(const Segment *g, const int *pick, const AdTrackPoint *out)
{
  double worst = 0.0;
  for (int k = 0; k < g->n_cr; k++) {
    const AdTrackPoint *p = &out[g->cr[k].i];
    const double *uv = g->cr[k].uv[pick[k]];
    double d = hypot(uv[0] - p->predicted_u_px, uv[1] - p->predicted_v_px);
    worst = isfinite(d) ? fmax(worst, d) : (double)INFINITY;
  }
  return worst;
}

int ad_trk_carry_images(const Segment *g, AdTracker *t, const AdImage8 *img,
                        const AdTrackPoint *out, Carried *c)
{
  double s = t->scale;
  if (!roots(g, c))
    return 0;
  const AdTrackPoint *p = &out[c->i];
  for (int r = 0; r < c->n_root; r++) {
    double *uv = c->uv[r];
    int pr = ad_dlt_project(&t->self, ad_trk_carry_point(c, r), &uv[0], &uv[1]) == 0 &&
             isfinite(uv[0]) && isfinite(uv[1]);
    if (!pr)
      uv[0] = uv[1] = INFINITY;
    int seen = pr && c->sig[r] <= 2.0 * CARRY_SPREAD_PX * s &&
               (p->state != AD_TRACK_UNCERTAIN || !isfinite(p->u_px) ||
                hypot(uv[0] - p->u_px, uv[1] - p->v_px) <= CARRY_OWN_PX * s) &&
               ad_trk_carry_blob_at(t, img, uv[0], uv[1]);
    c->usable[r] = seen && c->sig[r] <= CARRY_SPREAD_PX * s;
    c->wide[r] = seen && !c->usable[r];
  }
  return c->n_root;
}

int ad_trk_carry_place(Segment *g, AdTracker *t, const AdImage8 *img, const AdTrackPoint *out,
                       int partial)
{
  double s = t->scale;
  int n_combo = 1;
  for (int a = 0; a < g->n_cr; a++) {
    if (!ad_trk_carry_images(g, t, img, out, &g->cr[a]))
      return 0;
    n_combo *= g->cr[a].n_root;
  }
  /* The placements every learnt distance allows; of the usable ones, the
   * nearest the markers' predictions, and how near the others come. */
  int pick[CARRY_MAX], first[CARRY_MAX], best[CARRY_MAX], n_ok = 0, n_best = 0, apart = 0;
  double best_off = INFINITY, next_off = INFINITY;
  for (int combo = 0; combo < n_combo; combo++) {
    int rest = combo, on_blobs = 1, n_usable = 0;
    for (int a = 0; a < g->n_cr; a++) {
      pick[a] = rest % g->cr[a].n_root, rest /= g->cr[a].n_root;
      on_blobs = on_blobs && (g->cr[a].usable[pick[a]] || (partial && g->cr[a].wide[pick[a]]));
      n_usable += g->cr[a].usable[pick[a]];
    }
    on_blobs = on_blobs && n_usable > 0;
    if (!consistent(g, pick))
      continue;
    if (n_ok++ == 0)
      memcpy(first, pick, sizeof pick);
    else if (!same_place(g, first, pick, CARRY_SPREAD_PX * s))
      apart = 1;
    double off = off_prediction(g, pick, out);
    if (on_blobs && (n_best == 0 || off < best_off)) {
      if (n_best > 0)
        next_off = fmin(next_off, best_off);
      memcpy(best, pick, sizeof pick);
      best_off = off, n_best++;
    } else {
      next_off = fmin(next_off, off);
    }
  }
  if (n_best == 0)
    return 0;
  /* Two places the distances cannot tell apart (a ray meets the circle of
   * two mates' spheres twice): the one on blobs at the markers'
   * predictions, the others far from them. Partial (an anchor blob, the
   * markers searching: their predictions stale, 4.4 px off on the reach's
   * forearm while the other place was 23 px off): within 3 × CARRY_PRED_PX
   * and the others 3 times as far. */
  int near = partial ? best_off <= 3.0 * CARRY_PRED_PX * s && next_off > 3.0 * best_off &&
                           next_off > 2.0 * CARRY_PRED_PX * s
                     : best_off <= CARRY_PRED_PX * s && next_off > 2.0 * CARRY_PRED_PX * s;
  if (apart && !near)
    return 0;
  for (int a = 0; a < g->n_cr; a++)
    g->cr[a].pick = best[a];
  return 1;
}

/* Camera k's segment of marker i0's cluster gathered and placed; the
 * markers carried marked in mark (1) with their positions in uv. */
static void carry_segment(AdTracker *t, const AdImage8 *img, const AdTrackPoint *out,
                          const AdTrackPoint *other, size_t i0, unsigned char *mark, double *uv)
{
  Segment g = {.t = t};
  int c = t->m[i0].cluster;
  for (size_t j = 0; j < t->n; j++) {
    if (t->m[j].cluster != c || other[j].state != AD_TRACK_TRACKED || !isfinite(other[j].u_px))
      continue;
    if (out[j].state == AD_TRACK_TRACKED) {
      if (g.n_fixed < CARRY_MAX_FIXED &&
          ad_trk_meet(t, &out[j], &other[j], CARRY_RAY_PX * t->scale, &g.Xf[g.n_fixed]))
        g.fixed[g.n_fixed++] = j;
    } else {
      if (g.n_cr == CARRY_MAX)
        return;
      Carried *cr = &g.cr[g.n_cr];
      cr->i = j;
      if (ad_stereo_ray(&cr->C, &cr->d, &t->other, other[j].u_px, other[j].v_px,
                        t->other_front) != 0)
        return;
      g.n_cr++;
    }
  }
  double at[CARRY_MAX][2];
  if (g.n_cr == 0)
    return;
  if (g.n_fixed == 0) { /* the whole segment lost here (tracker_carry_segment.c) */
    if (!ad_trk_carry_anchored(&g, t, img, out, other, at))
      return;
  } else {
    if (!ad_trk_carry_place(&g, t, img, out, 0))
      return;
    for (int a = 0; a < g.n_cr; a++)
      at[a][0] = g.cr[a].uv[g.cr[a].pick][0], at[a][1] = g.cr[a].uv[g.cr[a].pick][1];
  }
  for (int a = 0; a < g.n_cr; a++) {
    size_t i = g.cr[a].i;
    if (!isfinite(at[a][0]))
      continue; /* checked, not carried (tracker_carry_segment.c) */
    mark[i] = 1;
    uv[2 * i] = at[a][0], uv[2 * i + 1] = at[a][1];
  }
}

void ad_trk_carry(AdTracker *const t[2], const AdImage8 *const img[2],
                  AdTrackPoint *const out[2], unsigned char *mark, double *uv)
{
  if (!t[0]->stereo || !t[1]->stereo || !t[0]->mate || !t[1]->mate)
    return;
  size_t n = t[0]->n;
  unsigned char *mk[2] = {mark, mark + n};
  double *uvk[2] = {uv, uv + 2 * n};
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++)
      mk[k][i] = 0;
  /* Decided on the frame as the steps and the confirmation left it, then applied. */
  for (int k = 0; k < 2; k++) {
    if (!img[k])
      continue;
    for (size_t i = 0; i < n; i++) {
      int first = t[k]->m[i].cluster >= 0;
      for (size_t j = 0; first && j < i; j++)
        first = t[k]->m[j].cluster != t[k]->m[i].cluster;
      if (first)
        carry_segment(t[k], img[k], out[k], out[1 - k], i, mk[k], uvk[k]);
    }
  }
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < n; i++)
      if (mk[k][i]) {
        AdTrackPoint *p = &out[k][i];
        p->state = AD_TRACK_TRACKED;
        p->flags |= AD_TRACK_FLAG_CARRIED;
        p->u_px = uvk[k][2 * i], p->v_px = uvk[k][2 * i + 1];
        if (!isfinite(p->radius_px))
          p->radius_px = t[k]->m[i].radius_avg > 0 ? t[k]->m[i].radius_avg : (double)NAN;
        if (!isfinite(p->quality))
          p->quality = 0.0;
      }
}
