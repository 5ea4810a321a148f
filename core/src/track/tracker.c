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
 * frames before it stops — with two exceptions: a marker whose only
 * trouble is a close neighbour, on a clean blob of its own that is the
 * nearest to its prediction, follows that blob loosely (so the gate can
 * shrink and the call be made; a seed's wide velocity prior would keep two
 * still markers 7 px apart ambiguous for ever), and a marker of a rigid
 * cluster coasts on its mates' prediction (tracker_rigid.c) and does not
 * stop while they are seen. A blob that holds two or three predicted
 * markers is fitted with as many discs of their known radius
 * (tracker_merge.c, blob_fit.c); each marker takes its disc's centre
 * when the fit is good and cannot be read the other way round.
 * A segment that starts or stops at once, its balls beyond their gates
 * together, is followed by one shift of their predictions
 * (tracker_shift.c). The outcome of each frame is tracker_outcome.c's.
 * A marker of a cluster that must stop is SEARCHING instead, and
 * re-locked by tracker_reacquire.c when one blob stays at its cluster's
 * prediction.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tracker_internal.h"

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
  o.min_quality = 0.5;
  o.max_size_change = 1.2;
  o.max_lost_frames = 8;
  o.max_blind_frames = 3;
  o.reacquire_frames = 2;
  o.epipolar_tolerance_px = 3.0;
  o.relock_frames = 4;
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
        o->max_lost_frames >= 0 && o->max_blind_frames >= 0 && o->reacquire_frames >= 0 &&
        o->epipolar_tolerance_px > 0 && o->relock_frames >= 0 && o->relock_frames <= 1000))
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
  t->rigid_clean = malloc(2 * n_markers * sizeof *t->rigid_clean);
  t->scale = options->min_search_px / 6.0;
  for (size_t i = 0; t->m && i < n_markers; i++)
    t->m[i].cluster = -1;
  double r = fmax(options->max_search_px, options->seed_search_px);
  if (!t->m || !t->uniq_uv || !t->owner || !t->rigid_clean ||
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
  free(t->rigid_clean);
  free(t->hist);
  free(t->mate);
  free(t->dist);
  free(t->chir);
  free(t->flipped);
  free(t->joint);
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
  int cluster = m->cluster;
  memset(m, 0, sizeof *m);
  m->cluster = cluster;
  m->active = m->pending = 1;
  m->seed_u = u_px, m->seed_v = v_px;
  return AD_OK;
}

void ad_tracker_drop(AdTracker *t, size_t marker)
{
  if (marker < t->n) {
    int cluster = t->m[marker].cluster;
    memset(&t->m[marker], 0, sizeof t->m[marker]);
    t->m[marker].cluster = cluster;
  }
}

int ad_tracker_active(const AdTracker *t, size_t marker)
{
  return marker < t->n && t->m[marker].active;
}

void ad_trk_kf_init(const AdTracker *t, Marker *m, double u, double v)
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
void ad_trk_kf_predict(const AdTracker *t, Marker *m)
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

void ad_trk_kf_update(const AdTracker *t, Marker *m, double u, double v, double r2)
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
  t->self = *self, t->other = *other, t->stereo = 1, t->other_front = 0;
  for (size_t i = 0; i < t->n; i++)
    t->m[i].n_X = 0;
  return AD_OK;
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
      ad_trk_seed_frame(t, &t->m[i], (int)i, frame, &out[i]);
  ad_trk_seed_merged(t, out);
  for (size_t i = 0; i < t->n; i++)
    if (t->m[i].active && !t->m[i].seeded_now)
      ad_trk_search(t, &t->m[i], frame, other_uv ? other_uv + 2 * i : NULL);
  ad_trk_shift(t, frame, other_uv);
  ad_trk_assign(t);
  ad_trk_judge(t);
  ad_trk_shift_flag(t);
  ad_trk_merge(t, frame);
  ad_trk_rigid(t, frame, out);
  ad_trk_alone_match(t, out);
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    AdTrackPoint *p = &out[i];
    if (m->seeded_now) {
      if (isfinite(p->radius_px))
        ad_trk_remember_3d(t, m, p->u_px, p->v_px, other_uv ? other_uv + 2 * i : NULL);
      continue;
    }
    if (!m->active) {
      memset(p, 0, sizeof *p);
      p->state = AD_TRACK_LOST;
      p->u_px = p->v_px = p->radius_px = NAN;
      p->predicted_u_px = p->predicted_v_px = NAN;
      continue;
    }
    ad_trk_conclude(t, i, other_uv ? other_uv + 2 * i : NULL, p);
  }
  ad_trk_stereo_now(t, other_uv, out);
  ad_trk_next3d_record(t);
  ad_trk_reacquire(t, frame, other_uv, out);
  ad_trk_contest(t, out);
  ad_trk_alone(t, out);
  ad_trk_rigid_record(t, out);
  return AD_OK;
}
