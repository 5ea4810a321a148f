/* ad-digitiser-track-step.c — one frame of the digitiser's tracking run
 * (ad-digitiser-track.c): both cameras stepped together (the pair
 * stepper), and what each camera's points of the frame become — stored,
 * for review, a gap — and where a marker stops. */
#include "config.h"

#include "ad-digitiser-track-step.h"
#include "ad-digitiser-parts.h"
#include "ad-digitiser-rigid.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define N_CAMS 2
/* Uncertain frames that stop a marker: it may have taken the wrong blob. */
#define STOP_FLAGS                                                                             \
  ((unsigned)(AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_SHARED | AD_TRACK_FLAG_JUMP |            \
              AD_TRACK_FLAG_EPIPOLAR))

/* How close a tracked point must be to another marker's stored point to
 * be on it: the same blob's centre, found by this run and by the one that
 * stored it (in the demo's dynamic trial every such stop was within 0.16
 * px). */
#define ON_MATE_PX 0.5

/* 1 when (u, v) lies on another marker's stored point in frame f of camera
 * c (within ON_MATE_PX): the tracker took the blob a marker outside this
 * run (its cell was stored) was found on, which it does not know — the
 * demo's dynamic trial: HA3 tracked alone onto HA1's ball, HA3's own not
 * seen beside it, 3.1–4.1 px off for 21 frames without this stop. A clean
 * ball merely near another marker's point (a hidden marker placed beside
 * it, 1.7 px away) is the marker's own and does not stop it; the stop at
 * every point within 2 px did, and made the same 19 stops in the demo.
 * Stopping only on a blob the size of two balls (radius ≥ 1.3 × the
 * marker's own) kept 2 of the 19 and brought the 21 wrong points back:
 * the blob HA3 was taken onto is one ball, HA1's. */
static int on_stored_mate(const AdDigTrackJob *j, int c, int k, int f, double u, double v)
{
  for (int k2 = 0; k2 < j->n_markers; k2++) {
    const float *p = &j->stored_uv[2 * ad_dig_cell_i(j, c, k2, f)];
    if (k2 != k && isfinite(p[0]) && hypot(u - (double)p[0], v - (double)p[1]) < ON_MATE_PX)
      return k2;
  }
  return -1;
}

/* Without stereo (one camera tracked alone, not calibrated), 1 when the
 * tracked point (u, v) of marker k lies within MONO_STORED_PX of another
 * marker's stored point in frame f of camera c: the tracker does not know
 * the stored points. (A point on or beside another marker's point of the
 * same step is the tracker's own rule now, core/src/track/tracker_alone.c:
 * UNCERTAIN, SHARED, so it stops below.) A hidden marker placed by hand
 * 1.7 px from a clean ball does not stop the ball's marker
 * (test-digitiser-mate; 2 × the radius did). Measured on the demo's
 * dynamic trial with BENCH_MONO=1: HA2 went onto HA3's ball at frames
 * 62–65, 0.75 px from HA3's stored point. */
#define MONO_STORED_PX 1.0
static gboolean mono_on_stored(const AdDigTrackJob *j, int c, int k, int f, double u, double v)
{
  if (j->stereo)
    return FALSE;
  for (int k2 = 0; k2 < j->n_markers; k2++) {
    const float *s = &j->stored_uv[2 * ad_dig_cell_i(j, c, k2, f)];
    if (k2 != k && isfinite(s[0]) && hypot(u - (double)s[0], v - (double)s[1]) < MONO_STORED_PX)
      return TRUE;
  }
  return FALSE;
}

/* The position offered for review at such a stop: the marker's last
 * position (its seed or last tracked point, `last`) moved as the mate's
 * stored point moved from the frame before (the marker riding the ball it
 * is hidden by or merged with: HA3 beside HA1), else the tracker's. */
static gboolean ride_mate(const AdDigTrackJob *j, int c, int k2, int f, const double *last,
                          double *u, double *v)
{
  int prev = f - j->direction;
  if (prev < 0 || prev >= j->n_frames || !isfinite(last[0]))
    return FALSE;
  const float *a = &j->stored_uv[2 * ad_dig_cell_i(j, c, k2, prev)];
  const float *b = &j->stored_uv[2 * ad_dig_cell_i(j, c, k2, f)];
  if (!isfinite(a[0]) || !isfinite(b[0]))
    return FALSE;
  *u = last[0] + ((double)b[0] - (double)a[0]);
  *v = last[1] + ((double)b[1] - (double)a[1]);
  return TRUE;
}

/* A point of marker m in camera c at frame f an offer may build on
 * (AdDigKnownFunc): its stored point, else this frame's confident one
 * (tracked, no stop flag, not on another marker's stored point). */
static gboolean known_point(const AdDigTrackJob *j, const AdTrackPoint *const pts[2], int c, int m,
                            int f, double uv[2])
{
  const float *s = &j->stored_uv[2 * ad_dig_cell_i(j, c, m, f)];
  if (isfinite(s[0])) {
    uv[0] = (double)s[0];
    uv[1] = (double)s[1];
    return TRUE;
  }
  const AdTrackPoint *p = pts[c] ? &pts[c][m] : NULL;
  if (!p || p->state != AD_TRACK_TRACKED || (p->flags & STOP_FLAGS) ||
      on_stored_mate(j, c, m, f, p->u_px, p->v_px) >= 0)
    return FALSE;
  uv[0] = p->u_px;
  uv[1] = p->v_px;
  return TRUE;
}

/* The position offered for review of marker k (camera c, frame f) in
 * *cell, first the tracker's (its blob, its prediction, or riding the mate
 * it lies on: `how`): with job->offers, replaced by the one its rigid
 * cluster and the other camera give (ad-digitiser-rigid.h), that refined
 * on a blob shared with a neighbour (ad-digitiser-parts.h). Measured on
 * the demo store (bench-digitiser clicks): the dynamic trial's clicks 51 →
 * 42 with the cluster's position, → 35 with the refinement; noisy
 * technician (seeds 1/2/3) 55/51/49 → 35/35/35; 0 points > 3 px off.
 * A marker going on (*stop FALSE, `may_stop`) whose cluster position lies
 * more than DISAGREE_PX from the tracker's is stopped: the tracker is on
 * another ball (the demo, a technician clicking 2–3 px off: HA2 going on
 * from HA3's ball, its cluster position 3–7 px away, then tracked 9–10 px
 * off for 111 frames). Reported to job->offer_func. */
#define DISAGREE_PX 2.5
static void offer(const AdDigTrackJob *j, const AdImage8 *img, const AdTrackPoint *const pts[2],
                  int c, int k, int f, const AdTrackPoint *p, int mate, gboolean may_stop,
                  gboolean *stop, const char *how, AdDigCell *cell)
{
  if (j->offers) {
    if (ad_dig_rigid_offer(j->rigid, j, pts, known_point, c, k, f, &cell->u_px, &cell->v_px)) {
      how = "cluster";
      if (may_stop && !*stop && isfinite(p->u_px) &&
          hypot(cell->u_px - p->u_px, cell->v_px - p->v_px) > DISAGREE_PX)
        *stop = TRUE;
    }
    if (ad_dig_parts_refine(j, img, pts, known_point, c, k, f, &cell->u_px, &cell->v_px))
      how = strcmp(how, "cluster") == 0 ? "cluster, fitted" : "fitted";
    else if (strcmp(how, "cluster") == 0 &&
             ad_dig_parts_snap(j, img, pts, known_point, c, k, f, &cell->u_px, &cell->v_px))
      how = "cluster, snapped";
  }
  if (j->offer_func) {
    AdDigOffer o = {c, k, f, p->state, p->flags, mate, *stop, {p->u_px, p->v_px},
                    {cell->u_px, cell->v_px}, how};
    j->offer_func(&o, j->offer_user);
  }
}

/* ARMDYN_DIG_DEBUG=1: each marker's stop printed (stderr), read once. */
static gboolean debug_stops(void)
{
  static gsize once = 0;
  static gboolean on = FALSE;
  if (g_once_init_enter(&once)) {
    on = g_getenv("ARMDYN_DIG_DEBUG") != NULL;
    g_once_init_leave(&once, 1);
  }
  return on;
}

/* Camera c's points of trial frame f (out: n_markers; other: the other
 * camera's of the same frame, NULL: none) into edits: stored, for review,
 * or a gap; a marker that stops is dropped from the tracker t and from
 * `active` (n_active counts the active markers left). */
void ad_dig_track_take_points(const AdDigTrackJob *j, int c, int f, const AdImage8 *img,
                              const AdTrackPoint *out, const AdTrackPoint *other, AdTracker *t,
                              gboolean *active, double *last_uv, GArray *edits, int *n_active)
{
  const AdTrackPoint *pts[N_CAMS];
  pts[c] = out;
  pts[1 - c] = other;
  for (int k = 0; f != j->from && k < j->n_markers; k++) {
    if (!active[c * j->n_markers + k])
      continue;
    const AdTrackPoint *p = &out[k];
    guint8 have = j->state[ad_dig_cell_i(j, c, k, f)];
    AdDigEdit e = {c, k, f, {AD_DIG_TRACKED, p->u_px, p->v_px}};
    gboolean stop = FALSE;
    double *last = &last_uv[2 * (c * j->n_markers + k)];
    int mate;
    if (ad_dig_stored_cell(have)) {
      stop = TRUE; /* what is stored is kept: the marker's run ends before it */
    } else if (p->state != AD_TRACK_LOST &&
               (mate = on_stored_mate(j, c, k, f, p->u_px, p->v_px)) >= 0) {
      /* Another marker's stored point: a position to review, and it stops. */
      e.cell = (AdDigCell){AD_DIG_UNCERTAIN, p->u_px, p->v_px};
      stop = TRUE;
      offer(j, img, pts, c, k, f, p, mate, FALSE, &stop,
            ride_mate(j, c, mate, f, last, &e.cell.u_px, &e.cell.v_px) ? "riding" : "tracker",
            &e.cell);
      g_array_append_val(edits, e);
    } else if (p->state == AD_TRACK_TRACKED && mono_on_stored(j, c, k, f, p->u_px, p->v_px)) {
      /* One camera alone, beside another marker's stored point: a position
       * to review, and it stops. */
      e.cell = (AdDigCell){AD_DIG_UNCERTAIN, p->u_px, p->v_px};
      stop = TRUE;
      offer(j, img, pts, c, k, f, p, -1, FALSE, &stop, "tracker", &e.cell);
      g_array_append_val(edits, e);
      last[0] = last[1] = NAN;
    } else if (p->state == AD_TRACK_UNCERTAIN) {
      /* Shown for review, not stored. Found again after a gap, or a
       * blob of changed size or contrast (partly hidden): the marker
       * goes on (the filter is not updated from it); two blobs, a
       * blob shared with another marker, a jump or a blob off the
       * epipolar line may be the wrong blob: the marker stops there,
       * and where its cluster's position disagrees (offer()). */
      e.cell = (AdDigCell){AD_DIG_UNCERTAIN, p->u_px, p->v_px};
      stop = (p->flags & STOP_FLAGS) != 0;
      offer(j, img, pts, c, k, f, p, -1, TRUE, &stop, "tracker", &e.cell);
      g_array_append_val(edits, e);
      last[0] = last[1] = NAN; /* only a confident frame before is ridden from */
    } else if (p->state == AD_TRACK_LOST) {
      last[0] = last[1] = NAN;
      /* A gap (hidden, or no clean blob): nothing stored; the tracker
       * coasts on its prediction until it stops. */
      stop = (p->flags & AD_TRACK_FLAG_STOPPED) != 0;
      if (stop && isfinite(p->predicted_u_px) && isfinite(p->predicted_v_px)) {
        e.cell = (AdDigCell){AD_DIG_UNCERTAIN, p->predicted_u_px, p->predicted_v_px};
        offer(j, img, pts, c, k, f, p, -1, FALSE, &stop, "prediction", &e.cell);
        g_array_append_val(edits, e);
      }
    } else {
      g_array_append_val(edits, e);
      last[0] = p->u_px;
      last[1] = p->v_px;
    }
    if (stop) {
      if (debug_stops())
        fprintf(stderr, "dig-stop: camera %d marker %d frame %d (run from %d): %s, state %d "
                        "flags 0x%x\n",
                c + 1, k, f + 1, j->from + 1,
                ad_dig_stored_cell(have) ? "stored point ahead"
                : e.cell.state == AD_DIG_UNCERTAIN ? "to review"
                                                    : "lost",
                p->state, p->flags);
      active[c * j->n_markers + k] = FALSE;
      ad_tracker_drop(t, (size_t)k);
      (*n_active)--;
    }
  }
}

/* Trial frame f of both cameras stepped together (ad_tracker_pair_step:
 * each camera helped by the other's positions of the same instant, and
 * the joint searches of a segment lost in one view or in both); a camera
 * with no marker left, or whose video has no such frame, is left out
 * (the other is stepped alone). out: 2 × n_markers. FALSE with err. */
gboolean ad_dig_track_pair_frame(AdDigTrackJob *j, AdTrackerPair *pair, AdFrameCache *const *cache,
                                 AdImage8 *const *img, int f, AdTrackPoint *out,
                                 AdTracker *const *tr, gboolean *active, double *last_uv,
                                 GArray *edits, int *n_active, AdError *err)
{
  const AdImage8 *frame[N_CAMS] = {NULL, NULL};
  long vf[N_CAMS] = {0, 0};
  for (int c = 0; c < N_CAMS; c++) {
    gboolean any = FALSE;
    for (int k = 0; k < j->n_markers; k++)
      any = any || active[c * j->n_markers + k];
    if (!any)
      continue;
    vf[c] = (long)f + j->sync_offset[c];
    if (vf[c] < 0 || vf[c] >= ad_frame_cache_info(cache[c])->n_frames) {
      for (int k = 0; k < j->n_markers; k++) /* this video has no such frame */
        if (active[c * j->n_markers + k]) {
          active[c * j->n_markers + k] = FALSE;
          (*n_active)--;
        }
      continue;
    }
    if (ad_frame_cache_get_grey(cache[c], vf[c], img[c], err) != AD_OK)
      return FALSE;
    frame[c] = img[c];
  }
  if (!frame[0] && !frame[1])
    return TRUE;
  AdTrackPoint *o[N_CAMS] = {out, out + j->n_markers};
  if (ad_tracker_pair_step(pair, frame, vf, o, err) != AD_OK)
    return FALSE;
  if (frame[0] && frame[1]) {
    const AdTrackPoint *pts[N_CAMS] = {o[0], o[1]};
    ad_dig_rigid_add_frame(j->rigid, j, pts, known_point, f);
  }
  for (int c = 0; c < N_CAMS; c++)
    if (frame[c])
      ad_dig_track_take_points(j, c, f, frame[c], o[c], frame[1 - c] ? o[1 - c] : NULL, tr[c],
                               active, last_uv, edits, n_active);
  return TRUE;
}
