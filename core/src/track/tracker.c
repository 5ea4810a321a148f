/* tracker.c — the marker tracker of track.h: per marker a Kalman filter
 * per image axis (position, velocity[, acceleration]; frame time steps),
 * a search window from the innovation covariance, blob detection in it,
 * a joint assignment of blobs to markers, and the rules that make a frame
 * UNCERTAIN or LOST rather than wrong.
 *
 * Where it sits: fed one decoded frame at a time by the CLI's `track`
 * command or the digitiser's worker; its output goes to T.csv / the
 * database and from there to reconstruction.
 *
 * Matching. A blob is a candidate for a marker when it lies within
 * gate_sigma of the prediction (Mahalanobis, with the innovation variance
 * floored so the gate is at least min_search_px) and, with stereo, within
 * epipolar_tolerance_px of the epipolar line. Its cost is the negative
 * log-likelihood d² + ln(S_u S_v). Blobs are assigned greedily by cost
 * (each blob to one marker). The frame is UNCERTAIN when an alternative
 * explanation costs less than ambiguity_margin more: another free blob
 * for the same marker (AMBIGUOUS), or two markers swapping their blobs or
 * one of them taking the other's (SHARED, markers crossing or merged); or
 * when the blob is poor or changed size (QUALITY, a marker half hidden).
 * An UNCERTAIN frame does not update the filter: the marker coasts on
 * its prediction, as it does when it is LOST, for at most max_lost_frames
 * frames before it stops.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/reconstruct.h"
#include "blob_detect.h"
#include "stereo_help.h"

#define MAX_CAND 12 /* candidates kept per marker */
#define MAX_DET 64  /* blobs detected per window */

typedef struct {
  AdBlob blob;
  double cost; /* d² + ln(S_u S_v) */
  int id;      /* frame-wide blob id */
  int crowded; /* another blob touches it: its centroid may be pulled */
} Cand;

typedef struct {
  int active, pending;
  double seed_u, seed_v;
  double x[2][3], P[2][3][3]; /* per axis (u, v): state and covariance, px, px/frame … */
  double radius_avg;          /* px, running radius of the matched blobs (0: not known) */
  int lost_run;               /* frames since the last confident update */
  int blind_run;              /* frames since the last position used at all */
  int reacquire_left;
  AdVec3 X[2];                /* m, lab: last triangulated points (stereo) */
  long X_step[2];
  int n_X;
  /* this frame */
  double cu, cv, su, sv, lndet;
  Cand cand[MAX_CAND];
  int n_cand, assigned; /* index in cand, -1: none */
  unsigned flags;
  int seeded_now;
  int stereo_now;             /* the prediction came from the other camera */
  double contrast_avg;        /* grey levels, running contrast of the matched blobs */
} Marker;

struct AdTracker {
  AdTrackerOptions o;
  size_t n;
  Marker *m;
  int k;                  /* filter states per axis: 3 or 2 */
  double F[3][3], Q[3][3];
  double Fcv[3][3], Qcv[3][3]; /* the constant-velocity model, for coasting */
  AdBlobScratch scratch;
  AdBlob det[MAX_DET];
  double *uniq_uv;        /* n × MAX_CAND × 2: the frame's distinct blobs */
  int *owner;             /* n × MAX_CAND: marker a blob is assigned to, -1 */
  int n_uniq;
  int width, height;
  long step;
  int stereo;
  AdDltCamera self, other;
};

AdTrackerOptions ad_tracker_default_options(void)
{
  AdTrackerOptions o;
  o.blob = ad_blob_default_options();
  o.predictor = AD_TRACK_PREDICT_ACCELERATION;
  o.process_noise_px = 0.3;
  o.measurement_noise_px = 0.3;
  o.gate_sigma = 4.0;
  o.ambiguity_margin = 6.0;
  o.min_search_px = 6.0;
  o.max_search_px = 60.0;
  o.seed_search_px = 8.0;
  o.seed_velocity_px = 3.0;
  o.min_quality = 0.7;
  o.max_size_change = 1.2;
  o.max_lost_frames = 8;
  o.reacquire_frames = 2;
  o.epipolar_tolerance_px = 3.0;
  return o;
}

AdTrackerOptions ad_tracker_options_for_frame(int width_px, int height_px)
{
  AdTrackerOptions o = ad_tracker_default_options();
  double s = fmax(width_px / 640.0, height_px / 480.0);
  if (!(s > 1))
    return o;
  o.process_noise_px *= s;
  o.min_search_px *= s;
  o.max_search_px = fmin(o.max_search_px * s, 500.0);
  o.seed_search_px *= s;
  o.seed_velocity_px *= s;
  o.blob.max_radius_px = fmin(o.blob.max_radius_px * s, 100.0);
  return o;
}

AdStatus ad_tracker_check_options(const AdTrackerOptions *o, AdError *err)
{
  if (!o)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "No tracker options were given.");
  AdStatus st = ad_blob_check_options(&o->blob, err);
  if (st != AD_OK)
    return st;
  if (o->predictor != AD_TRACK_PREDICT_ACCELERATION && o->predictor != AD_TRACK_PREDICT_VELOCITY)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Unknown tracker predictor %d.", (int)o->predictor);
  if (!(o->process_noise_px > 0 && o->process_noise_px < 1e3 && o->measurement_noise_px > 0 &&
        o->measurement_noise_px < 1e3 && o->gate_sigma >= 1 && o->gate_sigma <= 20 &&
        o->ambiguity_margin >= 0 && o->ambiguity_margin <= 100))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "Tracker noise, gate or margin out of range (noise > 0, gate 1 … 20, "
                        "margin 0 … 100).");
  if (!(o->min_search_px > 0 && o->min_search_px <= o->max_search_px && o->max_search_px <= 500 &&
        o->seed_search_px > 0 && o->seed_search_px <= 500 && o->seed_velocity_px >= 0 &&
        o->seed_velocity_px < 1e3))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "Tracker search radii out of range (0 < min ≤ max ≤ 500 px).");
  if (!(o->min_quality >= 0 && o->min_quality <= 1 && o->max_size_change >= 1 &&
        o->max_lost_frames >= 0 && o->reacquire_frames >= 0 && o->epipolar_tolerance_px > 0))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Tracker quality, size or lost-frame limits "
                                               "out of range.");
  return AD_OK;
}

AdTracker *ad_tracker_new(size_t n_markers, const AdTrackerOptions *options)
{
  if (n_markers < 1 || n_markers > 4096 || ad_tracker_check_options(options, NULL) != AD_OK)
    return NULL;
  AdTracker *t = calloc(1, sizeof *t);
  if (!t)
    return NULL;
  t->o = *options;
  t->n = n_markers;
  t->m = calloc(n_markers, sizeof *t->m);
  t->uniq_uv = malloc(n_markers * MAX_CAND * 2 * sizeof *t->uniq_uv);
  t->owner = malloc(n_markers * MAX_CAND * sizeof *t->owner);
  double r = fmax(options->max_search_px, options->seed_search_px);
  if (!t->m || !t->uniq_uv || !t->owner ||
      ad_blob_scratch_init(&t->scratch, ad_blob_region_pixels(r, &options->blob)) != AD_OK) {
    ad_tracker_free(t);
    return NULL;
  }
  /* Discrete models of continuous white jerk (acceleration) noise, dt = 1 frame. */
  double q2 = options->process_noise_px * options->process_noise_px;
  if (options->predictor == AD_TRACK_PREDICT_ACCELERATION) {
    t->k = 3;
    double F[3][3] = {{1, 1, 0.5}, {0, 1, 1}, {0, 0, 1}};
    double Q[3][3] = {{1.0 / 20, 1.0 / 8, 1.0 / 6}, {1.0 / 8, 1.0 / 3, 0.5}, {1.0 / 6, 0.5, 1}};
    memcpy(t->F, F, sizeof F);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        t->Q[i][j] = q2 * Q[i][j];
  } else {
    t->k = 2;
  }
  double Fcv[3][3] = {{1, 1, 0}, {0, 1, 0}, {0, 0, 0}};
  double Qcv[3][3] = {{1.0 / 3, 0.5, 0}, {0.5, 1, 0}, {0, 0, 0}};
  memcpy(t->Fcv, Fcv, sizeof Fcv);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      t->Qcv[i][j] = q2 * Qcv[i][j];
  if (t->k == 2)
    memcpy(t->F, t->Fcv, sizeof t->F), memcpy(t->Q, t->Qcv, sizeof t->Q);
  return t;
}

void ad_tracker_free(AdTracker *t)
{
  if (!t)
    return;
  ad_blob_scratch_release(&t->scratch);
  free(t->m);
  free(t->uniq_uv);
  free(t->owner);
  free(t);
}

size_t ad_tracker_n_markers(const AdTracker *t) { return t->n; }

AdStatus ad_tracker_seed(AdTracker *t, size_t marker, double u_px, double v_px, AdError *err)
{
  if (marker >= t->n)
    return ad_error_set(err, AD_ERR_RANGE, "Marker %zu does not exist (the tracker has %zu).",
                        marker + 1, t->n);
  if (!isfinite(u_px) || !isfinite(v_px))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "The seed of marker %zu is not a finite pixel.",
                        marker + 1);
  Marker *m = &t->m[marker];
  memset(m, 0, sizeof *m);
  m->active = m->pending = 1;
  m->seed_u = u_px, m->seed_v = v_px;
  return AD_OK;
}

void ad_tracker_drop(AdTracker *t, size_t marker)
{
  if (marker < t->n)
    memset(&t->m[marker], 0, sizeof t->m[marker]);
}

int ad_tracker_active(const AdTracker *t, size_t marker)
{
  return marker < t->n && t->m[marker].active;
}

static void kf_init(const AdTracker *t, Marker *m, double u, double v)
{
  double r2 = t->o.measurement_noise_px * t->o.measurement_noise_px;
  double sv = t->o.seed_velocity_px, sa = 0.25 * t->o.seed_velocity_px;
  for (int a = 0; a < 2; a++) {
    memset(m->x[a], 0, sizeof m->x[a]);
    memset(m->P[a], 0, sizeof m->P[a]);
    m->x[a][0] = a == 0 ? u : v;
    m->P[a][0][0] = r2;
    m->P[a][1][1] = sv * sv;
    m->P[a][2][2] = t->k == 3 ? sa * sa : 0.0;
  }
}

/* One frame ahead. A marker not seen last frame coasts at constant
 * velocity: an acceleration extrapolated blind grows the gate as t⁵ and
 * soon takes in every blob around. */
static void kf_predict(const AdTracker *t, Marker *m)
{
  int k = t->k;
  const double(*F)[3] = t->F, (*Q)[3] = t->Q;
  if (m->blind_run > 0) {
    F = t->Fcv, Q = t->Qcv;
    /* The velocity of a marker followed frame by frame is known better
     * than the filter, tuned to follow sudden changes, says: trusted to
     * 1.5 × process_noise_px per frame while coasting. */
    double vmax = 1.5 * t->o.process_noise_px;
    for (int a = 0; a < 2; a++) {
      for (int i = 0; i < 3; i++)
        m->x[a][2] = 0.0, m->P[a][2][i] = m->P[a][i][2] = 0.0;
      if (m->blind_run == 1 && m->P[a][1][1] > vmax * vmax) {
        double s = vmax / sqrt(m->P[a][1][1]);
        m->P[a][0][1] *= s, m->P[a][1][0] *= s, m->P[a][1][1] = vmax * vmax;
      }
    }
  }
  for (int a = 0; a < 2; a++) {
    double x[3] = {0}, FP[3][3] = {{0}};
    for (int i = 0; i < k; i++)
      for (int j = 0; j < k; j++) {
        x[i] += F[i][j] * m->x[a][j];
        for (int l = 0; l < k; l++)
          FP[i][j] += F[i][l] * m->P[a][l][j];
      }
    for (int i = 0; i < k; i++) {
      m->x[a][i] = x[i];
      for (int j = 0; j < k; j++) {
        double s = Q[i][j];
        for (int l = 0; l < k; l++)
          s += FP[i][l] * F[j][l];
        m->P[a][i][j] = s;
      }
    }
  }
}

static void kf_update(const AdTracker *t, Marker *m, double u, double v, double r2)
{
  int k = t->k;
  for (int a = 0; a < 2; a++) {
    double y = (a == 0 ? u : v) - m->x[a][0], S = m->P[a][0][0] + r2, K[3], P0[3];
    for (int i = 0; i < k; i++)
      K[i] = m->P[a][i][0] / S, P0[i] = m->P[a][0][i];
    for (int i = 0; i < k; i++) {
      m->x[a][i] += K[i] * y;
      for (int j = 0; j < k; j++)
        m->P[a][i][j] -= K[i] * P0[j];
    }
  }
}

AdStatus ad_tracker_set_stereo(AdTracker *t, const AdDltCamera *self, const AdDltCamera *other,
                               AdError *err)
{
  if (!self || !other) {
    t->stereo = 0;
    return AD_OK;
  }
  double line[3];
  AdStatus st = ad_dlt_epipolar_line(line, other, self, 100.0, 100.0);
  if (st == AD_OK)
    st = ad_dlt_epipolar_line(line, self, other, 100.0, 100.0);
  if (st != AD_OK)
    return ad_error_set(err, st, st == AD_ERR_SINGULAR
                                     ? "A camera of the stereo pair has no projection centre."
                                     : "The two cameras share their projection centre.");
  t->self = *self, t->other = *other, t->stereo = 1;
  for (size_t i = 0; i < t->n; i++)
    t->m[i].n_X = 0;
  return AD_OK;
}

/* Frame-wide id of a blob seen at (u, v): the same blob found in two
 * markers' windows is one blob. */
static int blob_id(AdTracker *t, double u, double v)
{
  for (int i = 0; i < t->n_uniq; i++)
    if (fabs(t->uniq_uv[2 * i] - u) < 0.5 && fabs(t->uniq_uv[2 * i + 1] - v) < 0.5)
      return i;
  t->uniq_uv[2 * t->n_uniq] = u, t->uniq_uv[2 * t->n_uniq + 1] = v;
  t->owner[t->n_uniq] = -1;
  return t->n_uniq++;
}

static void seed_frame(AdTracker *t, Marker *m, int index, const AdImage8 *img, AdTrackPoint *p)
{
  size_t nd = ad_blob_detect(t->det, MAX_DET, img, m->seed_u, m->seed_v, t->o.seed_search_px,
                             &t->o.blob, &t->scratch);
  double u = m->seed_u, v = m->seed_v, r = NAN, q = 1.0, best = INFINITY;
  for (size_t i = 0; i < nd && i < MAX_DET; i++) {
    double d = hypot(t->det[i].u_px - m->seed_u, t->det[i].v_px - m->seed_v);
    if (d < best)
      best = d, u = t->det[i].u_px, v = t->det[i].v_px, r = t->det[i].radius_px,
      q = t->det[i].quality;
  }
  kf_init(t, m, u, v);
  m->pending = 0;
  m->seeded_now = 1;
  m->radius_avg = isfinite(r) ? r : 0.0;
  m->contrast_avg = 0.0;
  for (size_t i = 0; i < nd && i < MAX_DET; i++)
    if (t->det[i].u_px == u && t->det[i].v_px == v)
      m->contrast_avg = t->det[i].contrast;
  if (isfinite(r))
    t->owner[blob_id(t, u, v)] = index;
  p->state = AD_TRACK_TRACKED;
  p->flags = AD_TRACK_FLAG_SEED;
  p->u_px = u, p->v_px = v, p->radius_px = r, p->quality = q;
  p->predicted_u_px = m->seed_u, p->predicted_v_px = m->seed_v;
}

/* Predicts marker m and collects its candidates. */
static void search(AdTracker *t, Marker *m, const AdImage8 *img, const double *ouv)
{
  kf_predict(t, m);
  m->cu = m->x[0][0], m->cv = m->x[1][0];
  double line[3];
  int has_line = 0;
  if (t->stereo && ouv && isfinite(ouv[0]) && isfinite(ouv[1])) {
    has_line = ad_dlt_epipolar_line(line, &t->other, &t->self, ouv[0], ouv[1]) == AD_OK;
    if (m->n_X > 0) {
      /* Extrapolated at constant 3D velocity over short gaps; after long
       * ones only the last point's depth helps. */
      AdVec3 X = m->X[0];
      if (m->n_X == 2 && t->step - m->X_step[0] <= t->o.max_lost_frames + 1)
        X = ad_v3_add(X, ad_v3_scale(ad_v3_sub(m->X[0], m->X[1]),
                                     (double)(t->step - m->X_step[0]) /
                                         (double)(m->X_step[0] - m->X_step[1])));
      double u, v;
      if (ad_stereo_predict(&u, &v, &t->self, &t->other, X, ouv[0], ouv[1]) == 0 &&
          isfinite(u) && isfinite(v))
        m->cu = u, m->cv = v, m->stereo_now = 1;
    }
  }
  double r2 = t->o.measurement_noise_px * t->o.measurement_noise_px;
  double floor_s = t->o.min_search_px / t->o.gate_sigma;
  m->su = fmax(m->P[0][0][0] + r2, floor_s * floor_s);
  m->sv = fmax(m->P[1][0][0] + r2, floor_s * floor_s);
  m->lndet = log(m->su * m->sv);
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
    c->cost = d2 + m->lndet;
    c->id = blob_id(t, b->u_px, b->v_px);
    c->crowded = 0;
    for (size_t j = 0; j < nd && j < MAX_DET; j++)
      if (j != i && hypot(t->det[j].u_px - b->u_px, t->det[j].v_px - b->v_px) <
                        b->radius_px + t->det[j].radius_px + 3.0)
        c->crowded = 1;
  }
  if (m->n_cand == 0)
    m->flags |= AD_TRACK_FLAG_NO_BLOB | (outside ? AD_TRACK_FLAG_JUMP : 0u) |
                (off_line ? AD_TRACK_FLAG_EPIPOLAR : 0u);
}

/* Greedy assignment by cost; seeds' blobs are taken already. */
static void assign(AdTracker *t)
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

/* The rules of UNCERTAIN (see the top of the file). */
static void judge(AdTracker *t)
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
      if (m->assigned < 0)
        m->flags |= AD_TRACK_FLAG_NO_BLOB;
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
    double d2 = a->cost - m->lndet;
    if (d2 > miss - margin || (m->blind_run > 0 && d2 > 0.25 * miss))
      m->flags |= AD_TRACK_FLAG_JUMP; /* after a gap: beyond half the gate */
    if (a->blob.quality < t->o.min_quality || a->crowded)
      m->flags |= AD_TRACK_FLAG_QUALITY;
    if (m->contrast_avg > 0) {
      double ratio = a->blob.contrast / m->contrast_avg;
      if (ratio > 1.5 || ratio < 1 / 1.5)
        m->flags |= AD_TRACK_FLAG_QUALITY;
    }
    if (m->radius_avg > 0) {
      double ratio = a->blob.radius_px / m->radius_avg;
      if (ratio > t->o.max_size_change || ratio * t->o.max_size_change < 1)
        m->flags |= AD_TRACK_FLAG_QUALITY;
    }
  }
}

static void remember_3d(AdTracker *t, Marker *m, double u, double v, const double *ouv)
{
  if (!t->stereo || !ouv || !isfinite(ouv[0]) || !isfinite(ouv[1]))
    return;
  AdDltCamera cams[2] = {t->self, t->other};
  double uv[4] = {u, v, ouv[0], ouv[1]};
  AdReconOptions ro = ad_recon_default_options();
  AdVec3 X;
  int nv = 0;
  if (ad_recon_point(&X, NULL, &nv, cams, 2, uv, &ro) != AD_OK || nv < 2 || !ad_v3_isfinite(X))
    return;
  m->X[1] = m->X[0], m->X_step[1] = m->X_step[0];
  m->X[0] = X, m->X_step[0] = t->step;
  m->n_X = m->n_X < 2 ? m->n_X + 1 : 2;
}

/* Writes the outcome of marker i and updates its filter from a confident
 * match only. An UNCERTAIN blob is not used even weakly: a marker that
 * another blob passes over would be dragged along by the merged centroid
 * (tried: the passing blob was then followed with confidence). */
static void conclude(AdTracker *t, size_t i, const double *ouv, AdTrackPoint *p)
{
  Marker *m = &t->m[i];
  const unsigned bad = AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_QUALITY | AD_TRACK_FLAG_SHARED |
                       AD_TRACK_FLAG_JUMP;
  double r2 = t->o.measurement_noise_px * t->o.measurement_noise_px;
  p->predicted_u_px = m->cu, p->predicted_v_px = m->cv;
  p->flags = m->flags;
  if (m->assigned >= 0) {
    const AdBlob *b = &m->cand[m->assigned].blob;
    p->u_px = b->u_px, p->v_px = b->v_px, p->radius_px = b->radius_px, p->quality = b->quality;
    if (!(m->flags & bad)) {
      kf_update(t, m, b->u_px, b->v_px, r2);
      m->radius_avg = m->radius_avg > 0 ? 0.8 * m->radius_avg + 0.2 * b->radius_px : b->radius_px;
      m->contrast_avg = m->contrast_avg > 0 ? 0.8 * m->contrast_avg + 0.2 * b->contrast
                                            : b->contrast;
      if (m->blind_run >= 1)
        m->reacquire_left = t->o.reacquire_frames;
      m->lost_run = m->blind_run = 0;
      if (m->reacquire_left > 0) {
        m->reacquire_left--;
        p->flags |= AD_TRACK_FLAG_REACQUIRED;
        p->state = AD_TRACK_UNCERTAIN;
      } else {
        p->state = AD_TRACK_TRACKED;
        remember_3d(t, m, b->u_px, b->v_px, ouv);
      }
      return;
    }
    p->state = AD_TRACK_UNCERTAIN;
  } else {
    p->state = AD_TRACK_LOST;
    p->u_px = p->v_px = p->radius_px = NAN;
    p->quality = 0.0;
  }
  if (isfinite(m->cu) && (m->cu != m->x[0][0] || m->cv != m->x[1][0]))
    kf_update(t, m, m->cu, m->cv, 4.0); /* coast on the stereo prediction */
  m->blind_run++;
  /* With the other camera's prediction the marker keeps going along it. */
  if (++m->lost_run > t->o.max_lost_frames && !m->stereo_now) {
    m->active = 0;
    p->flags |= AD_TRACK_FLAG_STOPPED;
  }
}

AdStatus ad_tracker_step(AdTracker *t, const AdImage8 *frame, long frame_index,
                         const double *other_uv, AdTrackPoint *out, AdError *err)
{
  if (!frame || !frame->pixels || frame->width <= 0 || frame->height <= 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Frame %ld is empty.", frame_index);
  if (t->width == 0)
    t->width = frame->width, t->height = frame->height;
  if (frame->width != t->width || frame->height != t->height)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "Frame %ld is %d × %d px, the frames before it %d × %d px.", frame_index,
                        frame->width, frame->height, t->width, t->height);
  t->step++;
  t->n_uniq = 0;
  for (size_t i = 0; i < t->n; i++) {
    t->m[i].flags = 0;
    t->m[i].seeded_now = 0;
    t->m[i].stereo_now = 0;
    t->m[i].n_cand = 0;
    t->m[i].assigned = -1;
  }
  for (size_t i = 0; i < t->n; i++)
    if (t->m[i].active && t->m[i].pending)
      seed_frame(t, &t->m[i], (int)i, frame, &out[i]);
  for (size_t i = 0; i < t->n; i++)
    if (t->m[i].active && !t->m[i].seeded_now)
      search(t, &t->m[i], frame, other_uv ? other_uv + 2 * i : NULL);
  assign(t);
  judge(t);
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    AdTrackPoint *p = &out[i];
    if (m->seeded_now) {
      if (isfinite(p->radius_px))
        remember_3d(t, m, p->u_px, p->v_px, other_uv ? other_uv + 2 * i : NULL);
      continue;
    }
    if (!m->active) {
      memset(p, 0, sizeof *p);
      p->state = AD_TRACK_LOST;
      p->u_px = p->v_px = p->radius_px = NAN;
      p->predicted_u_px = p->predicted_v_px = NAN;
      continue;
    }
    conclude(t, i, other_uv ? other_uv + 2 * i : NULL, p);
  }
  return AD_OK;
}
