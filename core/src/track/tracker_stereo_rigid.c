/* tracker_stereo_rigid.c — a searching marker found through the other
 * camera and the 3D distances of its rigid cluster (track.h:
 * ad_tracker_set_stereo, ad_tracker_set_clusters, AD_TRACK_FLAG_SEARCHING).
 *
 * Where it sits: ad_tracker_step calls ad_trk_stereo_now after every
 * marker's outcome (tracker_outcome.c) and before the re-acquisition
 * (tracker_reacquire.c), which asks ad_trk_stereo_predict where a
 * SEARCHING marker should be and re-locks it there by its usual rules
 * (one clean blob of its own, relock_frames frames in a row, a steady
 * offset, on the epipolar line).
 *
 * Why: the cluster's 2D prediction (its mates' image offset, or their
 * turn and scale) fails where a segment turns edge-on to the camera — the
 * virtual lab's hand in camera 1 of the lift, predicted 16–22 px off —
 * while the other camera still follows the marker. Its 3D point then lies
 * on that camera's ray r(s) = C + s d through its position, and the
 * segment is rigid: at the distance d_j from each mate j triangulated in
 * this frame. A line meets the sphere |X − X_j| = d_j where
 *     s = −w·d ± √((w·d)² − (w·w − d_j²)),  w = C − X_j        (|d| = 1),
 * so one mate leaves at most two places; a place must meet every mate's
 * sphere within δ_j = max(0.03 d_j, 3 σ_j) (σ_j the spread of the learnt
 * distance). Each place is projected into this camera; its spread ± is
 * the image of the ray's stretch over which the best mate's sphere is met
 * within δ_j (Δs = δ_j |X − X_j| / |(X − X_j)·d|), at least 0.25 px ×
 * scale. A place with a spread above 1.5 px × scale (the ray grazing the
 * sphere) is not used: there the 2D prediction stays.
 *
 * The distances are learnt, not given: every frame where a marker and a
 * mate are both TRACKED here and seen by the other camera, both are
 * triangulated (ad_recon_point, reprojection RMS ≤ epipolar_tolerance_px)
 * and |X_i − X_j| accumulated (count, mean, spread); 10 such frames are
 * needed before the distance is used. Units: those of the calibration. */
#include <math.h>
#include <stdlib.h>

#include "armdyn/reconstruct.h"
#include "stereo_help.h"
#include "tracker_internal.h"

#define MIN_SAMPLES 10.0
#define FRONT_VOTES 64 /* points: a few wrong ones cannot turn the other camera's rays */

int ad_trk_stereo_mates(AdTracker *t)
{
  size_t n = t->n * AD_TRK_MAX_ANCHORS;
  if (!t->mate)
    t->mate = malloc(n * sizeof *t->mate);
  if (!t->dist)
    t->dist = malloc(3 * n * sizeof *t->dist);
  if (!t->mate || !t->dist)
    return 0;
  for (size_t i = 0; i < t->n; i++) {
    int *mi = &t->mate[i * AD_TRK_MAX_ANCHORS], k = 0;
    for (int a = 0; a < AD_TRK_MAX_ANCHORS; a++)
      mi[a] = -1;
    for (size_t j = 0; t->m[i].cluster >= 0 && j < t->n && k < AD_TRK_MAX_ANCHORS; j++)
      if (j != i && t->m[j].cluster == t->m[i].cluster)
        mi[k++] = (int)j;
  }
  for (size_t i = 0; i < 3 * n; i++)
    t->dist[i] = 0.0;
  return 1;
}

/* Marker i's learnt distance to its a-th mate: mean and tolerance; 0 while unknown. */
static int learnt(const AdTracker *t, size_t i, int a, double *mean, double *tol)
{
  const double *st = &t->dist[(i * AD_TRK_MAX_ANCHORS + (size_t)a) * 3];
  if (st[0] < MIN_SAMPLES)
    return 0;
  *mean = st[1] / st[0];
  *tol = fmax(0.03 * *mean, 3.0 * sqrt(fmax(st[2] / st[0] - *mean * *mean, 0.0)));
  return 1;
}

/* Which of marker i's mates j is (its slot), -1 when none. */
static int mate_slot(const AdTracker *t, size_t i, size_t j)
{
  for (int a = 0; t->mate && a < AD_TRK_MAX_ANCHORS; a++)
    if (t->mate[i * AD_TRK_MAX_ANCHORS + a] == (int)j)
      return a;
  return -1;
}

int ad_trk_learnt_distance(const AdTracker *t, size_t i, size_t j, double *mean, double *tol)
{
  int a = mate_slot(t, i, j);
  return a >= 0 && learnt(t, i, a, mean, tol);
}

/* One sample of the distance between i and its mate j; 0 when j is not
 * among i's mates (a cluster larger than AD_TRK_MAX_ANCHORS + 1). */
static int add_sample(AdTracker *t, size_t i, size_t j, double d)
{
  int a = mate_slot(t, i, j);
  if (a < 0)
    return 0;
  double *st = &t->dist[(i * AD_TRK_MAX_ANCHORS + (size_t)a) * 3];
  st[0] += 1.0, st[1] += d, st[2] += d * d;
  return 1;
}

AdStatus ad_tracker_add_distance(AdTracker *t, size_t i, size_t j, double d_m, AdError *err)
{
  if (i >= t->n || j >= t->n)
    return ad_error_set(err, AD_ERR_RANGE, "Marker %zu or %zu does not exist (the tracker has "
                                           "%zu).", i + 1, j + 1, t->n);
  if (!(isfinite(d_m) && d_m > 0) || i == j || !t->mate || t->m[i].cluster < 0 ||
      t->m[i].cluster != t->m[j].cluster)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Markers %zu and %zu are not cluster mates, or "
                                               "their distance %g m is not positive.",
                        i + 1, j + 1, d_m);
  int used = add_sample(t, i, j, d_m);
  used += add_sample(t, j, i, d_m);
  if (!used)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Markers %zu and %zu are in one cluster, but "
                                               "neither is among the other's first %d mates: "
                                               "their distance is not used.",
                        i + 1, j + 1, AD_TRK_MAX_ANCHORS);
  return AD_OK;
}

void ad_trk_stereo_now(AdTracker *t, const double *other_uv, AdTrackPoint *out)
{
  for (size_t i = 0; i < t->n; i++)
    t->m[i].X_ok = 0;
  if (!t->stereo || !other_uv)
    return;
  AdDltCamera cams[2] = {t->self, t->other};
  AdReconOptions ro = ad_recon_default_options();
  for (size_t i = 0; i < t->n; i++) {
    const double *o = other_uv + 2 * i;
    if (out[i].state != AD_TRACK_TRACKED || !isfinite(out[i].u_px) || !isfinite(o[0]) ||
        !isfinite(o[1]))
      continue;
    double uv[4] = {out[i].u_px, out[i].v_px, o[0], o[1]}, res = NAN;
    int nv = 0;
    AdVec3 X;
    if (ad_recon_point(&X, &res, &nv, cams, 2, uv, &ro) == AD_OK && nv >= 2 &&
        ad_v3_isfinite(X) && res <= t->o.epipolar_tolerance_px) {
      t->m[i].X_now = X, t->m[i].X_ok = 1;
      /* A point both cameras saw: in front of the other one. */
      double r = ad_stereo_denominator(&t->other, X);
      int vote = t->other_front + (r > 0) - (r < 0);
      t->other_front = vote > FRONT_VOTES ? FRONT_VOTES : vote < -FRONT_VOTES ? -FRONT_VOTES : vote;
    }
  }
  if (!t->mate)
    return;
  /* The veto: a TRACKED marker whose point breaks more of its learnt
   * distances (by more than twice the tolerance) than it keeps, or breaks
   * one and keeps none, is UNCERTAIN (JUMP): one of them took another
   * blob (the demo's dynamic trial, camera 1: HA3 on the blob it shared
   * with HA1, 3.1–3.8 px off for 26 frames). */
  int veto[AD_TRK_MAX_ANCHORS + 1], n_veto = 0;
  size_t vi[AD_TRK_MAX_ANCHORS + 1];
  for (size_t i = 0; i < t->n; i++) {
    if (!t->m[i].X_ok)
      continue;
    int bad = 0, good = 0;
    for (int a = 0; a < AD_TRK_MAX_ANCHORS; a++) {
      int j = t->mate[i * AD_TRK_MAX_ANCHORS + a];
      double mean, tol;
      if (j < 0 || !t->m[j].X_ok || !learnt(t, i, a, &mean, &tol))
        continue;
      double d = ad_v3_norm(ad_v3_sub(t->m[i].X_now, t->m[j].X_now));
      if (fabs(d - mean) > 2.0 * tol)
        bad++;
      else
        good++;
    }
    if ((bad > good || (bad > 0 && good == 0)) && n_veto < AD_TRK_MAX_ANCHORS + 1)
      veto[n_veto] = 1, vi[n_veto++] = i;
  }
  for (int k = 0; k < n_veto; k++)
    if (veto[k]) {
      out[vi[k]].state = AD_TRACK_UNCERTAIN;
      out[vi[k]].flags |= AD_TRACK_FLAG_JUMP;
      t->m[vi[k]].X_ok = 0;
    }
  for (size_t i = 0; i < t->n; i++) {
    if (!t->m[i].X_ok)
      continue;
    for (int a = 0; a < AD_TRK_MAX_ANCHORS; a++) {
      int j = t->mate[i * AD_TRK_MAX_ANCHORS + a];
      if (j < 0 || !t->m[j].X_ok)
        continue;
      double d = ad_v3_norm(ad_v3_sub(t->m[i].X_now, t->m[j].X_now));
      double *st = &t->dist[(i * AD_TRK_MAX_ANCHORS + (size_t)a) * 3];
      st[0] += 1.0, st[1] += d, st[2] += d * d;
    }
  }
}

typedef struct {
  AdVec3 X;  /* the mate's point now */
  double d;  /* learnt distance */
  double tol;
} Sphere;

/* The projected spread of the ray's stretch around s where sphere q is met within its tolerance. */
static double spread_px(const AdTracker *t, AdVec3 C, AdVec3 d, double s, const Sphere *q)
{
  AdVec3 X = ad_v3_add(C, ad_v3_scale(d, s)), r = ad_v3_sub(X, q->X);
  double rn = ad_v3_norm(r), c = fabs(ad_v3_dot(r, d)) / (rn > 0 ? rn : 1.0);
  if (!(c > 1e-6))
    return INFINITY;
  double ds = q->tol / c, u0, v0, u1, v1;
  if (ad_dlt_project(&t->self, ad_v3_add(C, ad_v3_scale(d, s - ds)), &u0, &v0) != 0 ||
      ad_dlt_project(&t->self, ad_v3_add(C, ad_v3_scale(d, s + ds)), &u1, &v1) != 0)
    return INFINITY;
  return 0.5 * hypot(u1 - u0, v1 - v0);
}

int ad_trk_stereo_predict(const AdTracker *t, size_t i, const double *ouv, int joint,
                          double *uv, double *s)
{
  if (!t->stereo || !t->mate || !ouv || !isfinite(ouv[0]) || !isfinite(ouv[1]))
    return 0;
  Sphere q[AD_TRK_MAX_ANCHORS];
  int nq = 0;
  for (int a = 0; a < AD_TRK_MAX_ANCHORS; a++) {
    int j = t->mate[i * AD_TRK_MAX_ANCHORS + a];
    double mean, tol;
    if (j < 0 || !t->m[j].X_ok || !learnt(t, i, a, &mean, &tol))
      continue;
    q[nq++] = (Sphere){t->m[j].X_now, mean, tol};
  }
  /* No mate seen in both views and (joint) no other prediction: the
   * sphere about its segment's joint with a neighbour seen in both views
   * (tracker_joint_centre.c). Measured (track15): used also where the 2D
   * prediction exists, it moved the reach's FA3 to a re-lock that cost
   * FA2 its carry (the development runs' worst 98.13 → 96.74 %). */
  for (int side = 0; side < 2 && nq == 0 && joint; side++) {
    double r, tol;
    AdVec3 J;
    if (ad_trk_joint_sphere(t, i, side, &J, &r, &tol))
      q[nq++] = (Sphere){J, r, tol};
  }
  AdVec3 C, d;
  if (nq == 0 || ad_stereo_ray(&C, &d, &t->other, ouv[0], ouv[1], t->other_front) != 0)
    return 0;
  /* The places on the ray at the first mate's distance (or the nearest
   * point when the ray passes within its tolerance of that sphere). */
  AdVec3 w = ad_v3_sub(C, q[0].X);
  double b = ad_v3_dot(w, d), disc = b * b - (ad_v3_dot(w, w) - q[0].d * q[0].d);
  double cand[2];
  int nc = 0;
  if (disc > 0) {
    cand[nc++] = -b - sqrt(disc);
    cand[nc++] = -b + sqrt(disc);
  } else if (fabs(sqrt(fmax(ad_v3_dot(w, w) - b * b, 0.0)) - q[0].d) <= q[0].tol) {
    cand[nc++] = -b;
  }
  int n = 0;
  double sig[2] = {0.0, 0.0};
  for (int k = 0; k < nc; k++) {
    if (!(cand[k] > 0))
      continue; /* behind the other camera */
    AdVec3 X = ad_v3_add(C, ad_v3_scale(d, cand[k]));
    int ok = 1;
    double best = INFINITY;
    for (int a = 0; a < nq && ok; a++) {
      ok = fabs(ad_v3_norm(ad_v3_sub(X, q[a].X)) - q[a].d) <= q[a].tol;
      best = fmin(best, spread_px(t, C, d, cand[k], &q[a]));
    }
    double u, v;
    if (!ok || ad_dlt_project(&t->self, X, &u, &v) != 0 || !isfinite(u) || !isfinite(v))
      continue;
    best = fmax(best, 0.25 * t->scale);
    double apart = n == 1 ? hypot(u - uv[0], v - uv[1]) : (double)INFINITY;
    if (n == 1 && apart <= fmax(best, sig[0])) {
      /* The two places image together: one, between them. */
      uv[0] = 0.5 * (uv[0] + u), uv[1] = 0.5 * (uv[1] + v);
      sig[0] = fmax(sig[0], best) + 0.5 * apart;
      continue;
    }
    uv[2 * n] = u, uv[2 * n + 1] = v, sig[n] = best;
    n++;
  }
  for (int k = 0; k < n; k++)
    if (sig[k] > 1.5 * t->scale)
      return 0; /* the ray grazes the sphere: its depth is not fixed */
  if (n > 0)
    *s = n == 2 ? fmax(sig[0], sig[1]) : sig[0];
  return n;
}
