/* motion_lab.h — the virtual-lab chain shared by the motion-analysis end-
 * to-end test and the motion benchmark: the cameras calibrated from the
 * cube's (noisy) views, a trial's markers observed and reconstructed, and
 * the torque error against the truth. Header-only test support (static
 * functions), not part of the product. */
#ifndef ARMDYN_TESTS_MOTION_LAB_H
#define ARMDYN_TESTS_MOTION_LAB_H

#include "armdyn/analysis.h"
#include "armdyn/reconstruct.h"
#include "armdyn/vlab_trial.h"

#include "armdyn/invdyn.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The sideways reach to 90° of shoulder abduction (the Cardan shoulder's
 * gimbal lock), elbow flexed and forearm pronated 30° at the target: rest
 * until t_start, move in t_move, hold t_hold, back, rest until duration (s). */
static inline void ml_motion_sideways(AdMotion *mo, double duration, double t_start, double t_move,
                                      double t_hold)
{
  memset(mo, 0, sizeof *mo);
  mo->kind = AD_MOTION_REACH;
  mo->duration = duration;
  mo->t_start = t_start;
  mo->t_move = t_move;
  mo->t_hold = t_hold;
  mo->target[AD_JA_SHOULDER_ABDUCTION] = AD_PI / 2;
  mo->target[AD_JA_ELBOW_FLEXION] = 30.0 * AD_PI / 180.0;
  mo->target[AD_JA_PRONATION] = 30.0 * AD_PI / 180.0;
}

/* The two default 640×480 cameras, undistorted. */
static inline void ml_cameras(AdVlabCamera cams[2])
{
  ad_vlab_camera_default(&cams[0], 0, AD_VLAB_VGA, 0);
  ad_vlab_camera_default(&cams[1], 1, AD_VLAB_VGA, 0);
}

/* DLT of each camera from the default cube seen with noise_px. Returns 0
 * when a calibration fails. */
static inline int ml_calibrate(AdDltCamera dlt[2], const AdVlabCamera cams[2], double noise_px,
                        AdRng *rng)
{
  AdVec3 cube[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(cube, ids, 1.0);
  for (int c = 0; c < 2; c++) {
    double uv[2 * AD_VLAB_CUBE_POINTS];
    if (ad_vlab_observe(&cams[c], cube, AD_VLAB_CUBE_POINTS, noise_px, rng, uv) !=
        AD_VLAB_CUBE_POINTS)
      return 0;
    AdDltOptions o = ad_dlt_default_options();
    if (ad_dlt_calibrate(&dlt[c], NULL, NULL, cube, uv, AD_VLAB_CUBE_POINTS, &o, NULL) != AD_OK)
      return 0;
  }
  return 1;
}

/* n_frames × n_markers points observed by the cameras with noise_px and
 * reconstructed with dlt into a TRC named by the protocol from role
 * first_role on. uv_keep (may be NULL) receives the 2D tracks (caller
 * frees). NULL when out of memory. */
static inline AdTrc *ml_reconstruct(const AdVec3 *pts, size_t n_frames, size_t n_markers,
                             int first_role, const AdDltCamera dlt[2],
                             const AdVlabCamera cams[2], double noise_px, AdRng *rng,
                             double rate_hz, double **uv_keep)
{
  double *uv = malloc(sizeof(double) * n_frames * n_markers * 4);
  AdTrc *t = ad_trc_new(n_frames, n_markers, rate_hz);
  if (!uv || !t) {
    free(uv);
    ad_trc_free(t);
    return NULL;
  }
  ad_vlab_observe_trial(uv, pts, n_frames, n_markers, cams, 2, noise_px, rng);
  AdProtocol p = ad_protocol_default();
  for (size_t k = 0; k < n_markers; k++)
    ad_trc_set_name(t, k, p.name[first_role + (int)k]);
  AdReconOptions ro = ad_recon_default_options();
  ad_recon_trial(t, NULL, NULL, dlt, 2, uv, &ro, NULL);
  if (uv_keep)
    *uv_keep = uv;
  else
    free(uv);
  return t;
}

/* Per-component RMS torque error in % of the true range, frames 0.5 s or
 * more from either end; an invalid frame there counts as an infinite
 * error. Returns the worst component. */
static inline double ml_torque_error(double pct[7], const AdAnalysis *a, const AdVlabTrial *t)
{
  double worst = 0.0, t_end = (double)(t->n_frames - 1) / t->rate_hz;
  for (int j = 0; j < 7; j++) {
    double lo = HUGE_VAL, hi = -HUGE_VAL, ss = 0.0;
    int k = 0;
    for (size_t f = 0; f < t->n_frames; f++) {
      double v = t->torque[f * 7 + (size_t)j], tt = (double)f / t->rate_hz;
      lo = fmin(lo, v);
      hi = fmax(hi, v);
      if (tt < 0.5 || tt > t_end - 0.5)
        continue;
      double e = a->valid[f] ? a->torque[f * 7 + (size_t)j] - v : HUGE_VAL;
      ss += e * e;
      k++;
    }
    pct[j] = 100.0 * sqrt(ss / k) / (hi - lo);
    worst = fmax(worst, pct[j]);
  }
  return worst;
}

/* The true range (max − min over the whole trial) of each torque
 * component, N·m: what ml_torque_error divides by. */
static inline void ml_torque_range(double range[7], const AdVlabTrial *t)
{
  for (int j = 0; j < 7; j++) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t f = 0; f < t->n_frames; f++) {
      lo = fmin(lo, t->torque[f * 7 + (size_t)j]);
      hi = fmax(hi, t->torque[f * 7 + (size_t)j]);
    }
    range[j] = hi - lo;
  }
}

/* ---- independent trial conditions (issue 9) ----------------------------- */

/* Dynamic marker clusters as an outside reviewer lays them out: on each
 * segment s markers at 25, 55 and 80 % of its length from the proximal
 * joint, on a circle of radius radius_m[s] about the long axis, 120° apart
 * starting laterally (body frame of model.h). */
static inline void ml_cluster_layout(AdVlabSubject *s, const double radius_m[3])
{
  static const double frac[3] = {0.25, 0.55, 0.80};
  for (int g = 0; g < 3; g++) {
    double a = s->model.body[g].a, len = a + s->model.body[g].b;
    for (int k = 0; k < 3; k++) {
      double phi = AD_PI + k * 2.0 * AD_PI / 3.0;
      s->marker_body[AD_MK_DYNAMIC + 3 * g + k] =
          ad_v3(a - frac[k] * len, radius_m[g] * cos(phi), radius_m[g] * sin(phi));
    }
  }
}

/* n_frames × n_markers points with isotropic Gaussian noise sigma_m per
 * coordinate (0: exact) into a TRC named by the protocol from first_role. */
static inline AdTrc *ml_trc_3d(const AdVec3 *pts, size_t n_frames, size_t n_markers, int first_role,
                        double sigma_m, AdRng *rng, double rate_hz)
{
  AdTrc *t = ad_trc_new(n_frames, n_markers, rate_hz);
  if (!t)
    return NULL;
  AdProtocol p = ad_protocol_default();
  for (size_t k = 0; k < n_markers; k++)
    ad_trc_set_name(t, k, p.name[first_role + (int)k]);
  for (size_t f = 0; f < n_frames; f++)
    for (size_t k = 0; k < n_markers; k++) {
      AdVec3 q = pts[f * n_markers + k];
      if (sigma_m > 0.0)
        q = ad_v3_add(q, ad_v3(sigma_m * ad_rng_gauss(rng), sigma_m * ad_rng_gauss(rng),
                               sigma_m * ad_rng_gauss(rng)));
      ad_trc_set_point(t, f, k, q);
    }
  return t;
}

/* The static and dynamic trials of t as measured: through the two
 * cameras with px pixel noise (a calibration with that noise, then
 * reconstruction) when px > 0, else as 3D markers with sigma_m of noise on
 * the dynamic ones (the static trial exact). Both NULL-checked by the
 * caller; freed with ad_trc_free. */
static inline void ml_measure(AdTrc **st, AdTrc **dy, const AdVlabTrial *t, double px,
                              double sigma_m, AdRng *rng)
{
  if (px > 0.0) {
    AdVlabCamera cams[2];
    AdDltCamera dlt[2];
    ml_cameras(cams);
    ml_calibrate(dlt, cams, px, rng);
    *st = ml_reconstruct(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, dlt, cams, px, rng,
                         60.0, NULL);
    *dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, px, rng, 60.0,
                         NULL);
  } else {
    *st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, rng, 60.0);
    *dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, sigma_m, rng, 60.0);
  }
}

/* A sum-of-sines motion whose shoulder is NOT parametrised by ArmDyn's
 * Cardan angles (as an independent simulator would make it): the arm's
 * orientation is R_mid · exp([r(t)]×) with each component of the rotation
 * vector r a sum of 3 sines (0.2–1.2 Hz); the elbow and wrist angles are
 * those of ad_motion_random with its frequencies mapped to 0.2–1.2 Hz. The
 * truth (angles of forward_kinematics.h, their rates and accelerations by
 * 5-point differences of the analytic orientation, h = 1 ms, error
 * < 1e-7) then goes through the same forward kinematics and eq. 30. */
typedef struct {
  AdMotion distal;
  double amp[3][3], freq[3][3], phase[3][3];
  AdMat3 R_mid;
} MlForeign;

static inline AdMat3 ml_rotvec(AdVec3 r)
{
  double th = ad_v3_norm(r);
  AdMat3 k = ad_m3_skew(th > 0.0 ? ad_v3_scale(r, 1.0 / th) : ad_v3(0, 0, 0));
  AdMat3 k2 = ad_m3_mul(k, k), out = ad_m3_identity();
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      out.m[i][j] += sin(th) * k.m[i][j] + (1.0 - cos(th)) * k2.m[i][j];
  return out;
}

static inline void ml_foreign_make(MlForeign *g, const AdVlabSubject *s, uint64_t seed, double duration_s)
{
  ad_motion_random(&g->distal, seed, duration_s, NULL);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    for (int k = 0; k < g->distal.n_harmonics; k++)
      g->distal.freq[j][k] = 0.2 + (g->distal.freq[j][k] - 0.15) / 1.05;
  AdRng rng;
  ad_rng_seed(&rng, seed * 7 + 3);
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 3; k++) {
      g->amp[c][k] = (c == 0 ? 0.35 : 0.25) * (0.3 + ad_rng_uniform(&rng));
      g->freq[c][k] = 0.2 + ad_rng_uniform(&rng);
      g->phase[c][k] = 2.0 * AD_PI * ad_rng_uniform(&rng);
    }
  AdJointState mid;
  memset(&mid, 0, sizeof mid);
  mid.angle[AD_JA_SHOULDER_FLEXION] = 50.0 * AD_PI / 180.0;
  mid.angle[AD_JA_SHOULDER_ABDUCTION] = 15.0 * AD_PI / 180.0;
  mid.angle[AD_JA_SHOULDER_ROTATION] = 15.0 * AD_PI / 180.0;
  AdFkResult fk;
  ad_fk_solve(&s->model, &mid, &fk, NULL);
  g->R_mid = fk.R[0];
}

static inline void ml_foreign_angles(double th[7], const AdVlabSubject *s, const MlForeign *g, double t,
                              const double *near)
{
  AdJointState js;
  ad_motion_eval(&g->distal, t, &js, NULL);
  double rv[3] = {0, 0, 0};
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 3; k++)
      rv[c] += g->amp[c][k] * sin(2.0 * AD_PI * g->freq[c][k] * t + g->phase[c][k]);
  AdMat3 R[3];
  R[0] = ad_m3_mul(g->R_mid, ml_rotvec(ad_v3(rv[0], rv[1], rv[2])));
  AdJointState z = js;
  z.angle[0] = z.angle[1] = z.angle[2] = 0.0;
  AdFkResult fk;
  ad_fk_solve(&s->model, &z, &fk, NULL);
  R[1] = ad_m3_mul(R[0], ad_m3_mul(ad_m3_transpose(fk.R[0]), fk.R[1]));
  R[2] = ad_m3_mul(R[1], ad_m3_mul(ad_m3_transpose(fk.R[1]), fk.R[2]));
  ad_fk_angles_from_rotations(R, s->model.alpha, th, NULL, NULL);
  for (int j = 3; j < 7; j++)
    th[j] = js.angle[j];
  for (int j = 0; near && j < 3; j++)
    th[j] = near[j] + remainder(th[j] - near[j], 2.0 * AD_PI);
}

/* An empty trial of the subject s (same layout as ad_vlab_trial_new; 30
 * exact static frames at s's static pose), its dynamic frames to be set
 * by ml_trial_set_frame. NULL when out of memory. */
static inline AdVlabTrial *ml_trial_alloc(const AdVlabSubject *s, double rate_hz, size_t n_frames)
{
  AdVlabTrial *t = calloc(1, sizeof *t);
  if (!t)
    return NULL;
  t->subject = *s;
  t->rate_hz = rate_hz;
  t->n_static = 30;
  t->n_frames = n_frames;
  t->static_markers = malloc(sizeof(AdVec3) * 30 * AD_MK_N_ROLES);
  t->markers = malloc(sizeof(AdVec3) * n_frames * 9);
  t->angle = malloc(sizeof(double) * n_frames * 7);
  t->q = malloc(sizeof(double) * n_frames * AD_NQ);
  t->qd = malloc(sizeof(double) * n_frames * AD_NQ);
  t->qdd = malloc(sizeof(double) * n_frames * AD_NQ);
  t->torque = malloc(sizeof(double) * n_frames * 7);
  if (!t->static_markers || !t->markers || !t->angle || !t->q || !t->qd || !t->qdd || !t->torque) {
    ad_vlab_trial_free(t);
    return NULL;
  }
  AdVec3 m16[AD_MK_N_ROLES];
  ad_vlab_markers(m16, s, s->static_angle, NULL);
  for (int f = 0; f < 30; f++)
    memcpy(t->static_markers + f * AD_MK_N_ROLES, m16, sizeof m16);
  return t;
}

/* Frame f of t from the exact joint state js (angles, rates,
 * accelerations): forward kinematics, eq. 30 (dense solver), markers. */
static inline void ml_trial_set_frame(AdVlabTrial *t, size_t f, const AdJointState *js,
                                      AdInvdynWork *work)
{
  const AdVlabSubject *s = &t->subject;
  AdVec3 m16[AD_MK_N_ROLES];
  AdFkResult fk;
  AdInvdynResult id;
  ad_fk_solve(&s->model, js, &fk, NULL);
  ad_invdyn_frame(&id, &s->model, work, AD_SOLVER_DENSE, fk.q, fk.qd, fk.qdd, NULL);
  ad_vlab_markers(m16, s, js->angle, NULL);
  memcpy(t->markers + f * 9, m16 + AD_MK_DYNAMIC, sizeof(AdVec3) * 9);
  memcpy(t->angle + f * 7, js->angle, sizeof js->angle);
  memcpy(t->q + f * AD_NQ, fk.q, sizeof fk.q);
  memcpy(t->qd + f * AD_NQ, fk.qd, sizeof fk.qd);
  memcpy(t->qdd + f * AD_NQ, fk.qdd, sizeof fk.qdd);
  memcpy(t->torque + f * 7, id.torque, sizeof id.torque);
}

/* The trial of such a motion (same layout as ad_vlab_trial_new; 30 static
 * frames). NULL when out of memory. */
static inline AdVlabTrial *ml_foreign_trial(const AdVlabSubject *s, const MlForeign *g, double rate_hz,
                                     size_t n_frames)
{
  AdVlabTrial *t = ml_trial_alloc(s, rate_hz, n_frames);
  if (!t)
    return NULL;
  double prev[7];
  AdInvdynWork work;
  for (size_t f = 0; f < n_frames; f++) {
    double tt = (double)f / rate_hz, h = 1e-3, a[5][7], c[7];
    ml_foreign_angles(c, s, g, tt, f > 0 ? prev : NULL);
    for (int k = -2; k <= 2; k++)
      ml_foreign_angles(a[k + 2], s, g, tt + k * h, c);
    AdJointState js;
    for (int j = 0; j < 7; j++) {
      js.angle[j] = c[j];
      js.rate[j] = (a[0][j] - 8.0 * a[1][j] + 8.0 * a[3][j] - a[4][j]) / (12.0 * h);
      js.accel[j] = (-a[0][j] + 16.0 * a[1][j] - 30.0 * a[2][j] + 16.0 * a[3][j] - a[4][j]) /
                    (12.0 * h * h);
    }
    memcpy(prev, c, sizeof c);
    ml_trial_set_frame(t, f, &js, &work);
  }
  return t;
}

/* The analysis options of the virtual-lab subject (65 kg, 1.74 m, the
 * paper's anthropometry) on kinematics `path`. */
static inline AdAnalysisOptions ml_options(AdKinPath path)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = path;
  return o;
}

/* Torque error (ml_torque_error) of one analysis of (static, dynamic) with
 * the paper's anthropometry and kinematics `path`; 0 when it failed. */
static inline int ml_analyse(double pct[7], const AdVlabTrial *t, const AdTrc *st, const AdTrc *dy,
                      AdKinPath path)
{
  AdAnalysisOptions o = ml_options(path);
  AdAnalysis *a = NULL;
  if (ad_analysis_run(&a, st, dy, &o, NULL) != AD_OK)
    return 0;
  ml_torque_error(pct, a, t);
  ad_analysis_free(a);
  return 1;
}

#endif
