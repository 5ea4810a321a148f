/* tracker_shift.c — a segment that starts or stops at once, followed by
 * one shift of all its markers' predictions (tracker.c's matching stage).
 *
 * Where it sits: ad_tracker_step calls ad_trk_shift after each marker's
 * search (tracker_match.c) and before the assignment; ad_trk_shift_flag
 * after the judgement.
 *
 * Why: measured on the virtual lab's random motion (seed 4, both cameras
 * tracked together, forwards), the hand rests for the first 23–30 frames
 * and then moves 6.6 px in one frame. Every ball's gate is the 6 px floor
 * of a still marker, so a ball has no blob in it, or only a neighbour's
 * (refused as SHARED since track13); the three balls were lost in both
 * views at once, their 2D predictions drifted 30–60 px away, and the hand
 * and then the forearm were never found again: 2 361 of the run's 4 384
 * visible marker-frames (both cameras; camera 1 at 38 %). A segment's
 * balls move together: one image shift d (the same for each ball within
 * 1.5 px: the hand turns a little too) puts a blob under every ball's
 * prediction.
 *
 * The rule, for the markers of a cluster followed up to the frame before
 * (blind_run 0; at least two: going backwards, the hand's HA1 was
 * searching already when HA2 and HA3 stopped at once), one at least with
 * no blob in its gate:
 *   1. the blobs within SH_RANGE × min_search_px of the markers'
 *      predictions, each of the marker's size (within max_size_change)
 *      and of quality ≥ min_quality;
 *   2. each blob b of a marker k gives a shift d = b − p_k (|d| ≤
 *      SH_RANGE × min_search_px); d holds when every other marker j has a
 *      blob of its size within SH_TOL px × scale of p_j + d, all distinct,
 *      and the mean shift of those blobs leaves each within SH_TOL;
 *   3. exactly one such shift (two more than 2 SH_TOL apart: neither —
 *      the hand's balls sit 3–9 px apart, so a shift by one spacing can
 *      fit two of three, never all three of a non-degenerate triangle;
 *      two balls fit a wrong shift only where two other blobs repeat
 *      their spacing within 2 SH_TOL; if the right shift fits as well,
 *      neither is taken),
 *      and |d| ≥ half the gate floor (a smaller one the gates take);
 *   4. each marker's predicted position and velocity move by d (a ball
 *      that was at rest now moves d a frame; one whose prediction overshot
 *      a stop, by −v, now rests), and its search is done again there
 *      (ad_trk_search_here), with the usual assignment and UNCERTAIN rules
 *      after;
 *   5. the frame is JUMP (UNCERTAIN: the new velocity is a guess from one
 *      frame); the next frames are judged as usual from the moved filter.
 * Its cost: one blob detection per cluster in trouble. */
#include <math.h>

#include "tracker_internal.h"

#define SH_MAX 8        /* markers of a cluster shifted together */
#define SH_RANGE 3.0    /* × min_search_px: the largest shift */
#define SH_TOL 1.5      /* px × scale: each ball's blob from its shifted prediction */

typedef struct {
  size_t idx[SH_MAX];
  int n;
  AdBlob b[MAX_DET];
  int nb;
} Group;

static int own_size(const AdTracker *t, const Marker *m, const AdBlob *b)
{
  return b->quality >= t->o.min_quality &&
         (m->radius_avg <= 0 || (b->radius_px <= t->o.max_size_change * m->radius_avg &&
                                 b->radius_px * t->o.max_size_change >= m->radius_avg));
}

/* Step 2 for shift (du, dv): 1 when every marker has its own blob there,
 * the refined shift in (du, dv). */
static int holds(const AdTracker *t, const Group *g, double *du, double *dv)
{
  double tol = SH_TOL * t->scale;
  int used[SH_MAX];
  double su = 0, sv = 0;
  for (int k = 0; k < g->n; k++) {
    const Marker *m = &t->m[g->idx[k]];
    int best = -1;
    double bd = tol;
    for (int l = 0; l < g->nb; l++) {
      double d = hypot(g->b[l].u_px - (m->cu + *du), g->b[l].v_px - (m->cv + *dv));
      if (d <= bd && own_size(t, m, &g->b[l]))
        bd = d, best = l;
    }
    if (best < 0)
      return 0;
    for (int j = 0; j < k; j++)
      if (used[j] == best)
        return 0;
    used[k] = best;
    su += g->b[best].u_px - m->cu, sv += g->b[best].v_px - m->cv;
  }
  double mu = su / g->n, mv = sv / g->n;
  for (int k = 0; k < g->n; k++) {
    const Marker *m = &t->m[g->idx[k]];
    if (hypot(g->b[used[k]].u_px - (m->cu + mu), g->b[used[k]].v_px - (m->cv + mv)) > tol)
      return 0;
  }
  *du = mu, *dv = mv;
  return 1;
}

/* Steps 1–3 for cluster c: 1 with its one shift in (du, dv). */
static int one_shift(AdTracker *t, const AdImage8 *img, Group *g, double *du, double *dv)
{
  double s = t->scale, range = SH_RANGE * t->o.min_search_px;
  double cu = 0, cv = 0, spread = 0;
  for (int k = 0; k < g->n; k++)
    cu += t->m[g->idx[k]].cu / g->n, cv += t->m[g->idx[k]].cv / g->n;
  for (int k = 0; k < g->n; k++)
    spread = fmax(spread, hypot(t->m[g->idx[k]].cu - cu, t->m[g->idx[k]].cv - cv));
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, cu, cv, spread + range + 2.0 * s,
                             &t->o.blob, &t->scratch);
  g->nb = 0;
  for (size_t l = 0; l < nd && l < MAX_DET; l++)
    g->b[g->nb++] = t->det[l];
  int found = 0;
  double fu = 0, fv = 0;
  for (int k = 0; k < g->n; k++)
    for (int l = 0; l < g->nb; l++) {
      const Marker *m = &t->m[g->idx[k]];
      double u = g->b[l].u_px - m->cu, v = g->b[l].v_px - m->cv;
      if (hypot(u, v) > range || !own_size(t, m, &g->b[l]) || !holds(t, g, &u, &v))
        continue;
      if (found && hypot(u - fu, v - fv) <= 2.0 * SH_TOL * s)
        continue; /* the same shift again */
      if (found++)
        return 0;
      fu = u, fv = v;
    }
  if (found != 1 || hypot(fu, fv) < 0.5 * t->o.min_search_px)
    return 0;
  *du = fu, *dv = fv;
  return 1;
}

void ad_trk_shift(AdTracker *t, const AdImage8 *img, const double *other_uv)
{
  for (size_t i = 0; i < t->n; i++)
    t->m[i].shifted = 0;
  if (!t->clusters)
    return;
  int max_c = -1;
  for (size_t i = 0; i < t->n; i++)
    max_c = t->m[i].cluster > max_c ? t->m[i].cluster : max_c;
  for (int c = 0; c <= max_c; c++) {
    Group g = {.n = 0};
    int gone = 0;
    for (size_t i = 0; i < t->n && g.n < SH_MAX; i++) {
      const Marker *m = &t->m[i];
      if (m->cluster != c || !m->active || m->seeded_now || m->pending || m->blind_run != 0 ||
          !isfinite(m->cu) || !isfinite(m->cv))
        continue; /* not followed up to this frame: not shifted */
      g.idx[g.n++] = i;
      gone += m->n_cand == 0;
    }
    double du, dv;
    if (g.n < 2 || !gone || !one_shift(t, img, &g, &du, &dv))
      continue;
    for (int k = 0; k < g.n; k++) {
      Marker *m = &t->m[g.idx[k]];
      m->x[0][0] += du, m->x[0][1] += du;
      m->x[1][0] += dv, m->x[1][1] += dv;
      m->flags = 0;
      m->stereo_now = 0;
      m->shifted = 1;
      ad_trk_search_here(t, m, img, other_uv ? other_uv + 2 * g.idx[k] : NULL);
    }
  }
}

void ad_trk_shift_flag(AdTracker *t)
{
  for (size_t i = 0; i < t->n; i++)
    if (t->m[i].shifted)
      t->m[i].flags |= AD_TRACK_FLAG_JUMP;
}
