/* trial.c — virtual-lab trials: markers on the known arm, its static
 * trial, and the true angles, kinematics and torques (vlab_trial.h).
 *
 * Pipeline position: the source of ground truth for the motion-analysis
 * tests, the `synth` command and the accuracy benchmark.
 */
#include "armdyn/invdyn.h"
#include "armdyn/vlab_trial.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ad_vlab_subject_default(AdVlabSubject *s, AdVec3 shoulder_lab)
{
  memset(s, 0, sizeof *s);
  ad_model_paper(&s->model);
  s->model.shoulder_centre = shoulder_lab;
  const AdBodyParams *b = s->model.body;
  /* Static markers: on the joint centres' medio-lateral lines. */
  s->segment[AD_MK_SHOULDER] = AD_BODY_ARM;
  s->marker_body[AD_MK_SHOULDER] = ad_v3(b[0].a, 0, 0);
  s->segment[AD_MK_ELBOW_LAT] = s->segment[AD_MK_ELBOW_MED] = AD_BODY_ARM;
  s->marker_body[AD_MK_ELBOW_LAT] = ad_v3(-b[0].b, -0.032, 0);
  s->marker_body[AD_MK_ELBOW_MED] = ad_v3(-b[0].b, 0.032, 0);
  s->segment[AD_MK_WRIST_RAD] = s->segment[AD_MK_WRIST_ULN] = AD_BODY_FOREARM;
  s->marker_body[AD_MK_WRIST_RAD] = ad_v3(-b[1].b, -0.026, 0);
  s->marker_body[AD_MK_WRIST_ULN] = ad_v3(-b[1].b, 0.026, 0);
  s->segment[AD_MK_HAND_RAD] = s->segment[AD_MK_HAND_ULN] = AD_BODY_HAND;
  s->marker_body[AD_MK_HAND_RAD] = ad_v3(-b[2].b, -0.035, 0);
  s->marker_body[AD_MK_HAND_ULN] = ad_v3(-b[2].b, 0.035, 0);
  /* Dynamic clusters, lateral (−y) and anterior (−z at rest) faces; the
   * hand's on a plate over the radial half of its back (+z), the balls on
   * 8–36 mm stems, 4–5 cm apart and clear of MC2 and WRR: there both
   * cameras on the subject's right see them through the lift and the
   * reach (a ball on the ulnar side or on the palm is hidden by the hand
   * from one of them most of the time). */
  static const double dyn[9][3] = {
      {0.060, -0.045, -0.020}, {0.000, -0.050, 0.020}, {-0.070, -0.045, -0.015},
      {0.060, -0.035, -0.020}, {-0.010, -0.040, 0.015}, {-0.080, -0.030, -0.020},
      {0.030, -0.050, 0.015}, {-0.025, -0.042, 0.030}, {0.005, -0.015, 0.055}};
  for (int k = 0; k < 9; k++) {
    s->segment[AD_MK_DYNAMIC + k] = k / 3;
    s->marker_body[AD_MK_DYNAMIC + k] = ad_v3(dyn[k][0], dyn[k][1], dyn[k][2]);
  }
  s->static_angle[AD_JA_ELBOW_FLEXION] = 10.0 * AD_PI / 180.0;
}

static AdStatus markers_fk(AdVec3 out[AD_MK_N_ROLES], const AdVlabSubject *s,
                           const AdFkResult *fk)
{
  for (int r = 0; r < AD_MK_N_ROLES; r++) {
    int b = s->segment[r];
    out[r] = ad_v3_add(ad_q_pos(fk->q, b), ad_m3_mul_v(fk->R[b], s->marker_body[r]));
  }
  return AD_OK;
}

AdStatus ad_vlab_markers(AdVec3 out[AD_MK_N_ROLES], const AdVlabSubject *s,
                         const double angle[AD_N_JOINT_ANGLES], AdError *err)
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, angle, sizeof js.angle);
  AdFkResult fk;
  AdStatus st = ad_fk_solve(&s->model, &js, &fk, err);
  if (st != AD_OK)
    return st;
  return markers_fk(out, s, &fk);
}

void ad_vlab_trial_free(AdVlabTrial *t)
{
  if (!t)
    return;
  free(t->static_markers);
  free(t->markers);
  free(t->angle);
  free(t->q);
  free(t->qd);
  free(t->qdd);
  free(t->torque);
  free(t);
}

AdStatus ad_vlab_trial_new(AdVlabTrial **out, const AdVlabSubject *s, const AdMotion *motion,
                           double rate_hz, size_t n_frames, size_t n_static, AdError *err)
{
  *out = NULL;
  if (!(rate_hz > 0.0) || !isfinite(rate_hz) || n_frames < 1 || n_static < 1)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "virtual trial: rate %g Hz, %zu frames and %zu static frames must be "
                        "positive",
                        rate_hz, n_frames, n_static);
  AdVlabTrial *t = calloc(1, sizeof *t);
  if (!t)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  t->subject = *s;
  t->rate_hz = rate_hz;
  t->n_static = n_static;
  t->n_frames = n_frames;
  t->static_markers = malloc(sizeof(AdVec3) * n_static * AD_MK_N_ROLES);
  t->markers = malloc(sizeof(AdVec3) * n_frames * 9);
  t->angle = malloc(sizeof(double) * n_frames * AD_N_JOINT_ANGLES);
  t->q = malloc(sizeof(double) * n_frames * AD_NQ);
  t->qd = malloc(sizeof(double) * n_frames * AD_NQ);
  t->qdd = malloc(sizeof(double) * n_frames * AD_NQ);
  t->torque = malloc(sizeof(double) * n_frames * AD_NTORQUE);
  if (!t->static_markers || !t->markers || !t->angle || !t->q || !t->qd || !t->qdd ||
      !t->torque) {
    ad_vlab_trial_free(t);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n_frames);
  }
  AdVec3 m16[AD_MK_N_ROLES];
  AdStatus st = ad_vlab_markers(m16, s, s->static_angle, err);
  for (size_t f = 0; st == AD_OK && f < n_static; f++)
    memcpy(t->static_markers + f * AD_MK_N_ROLES, m16, sizeof m16);
  AdInvdynWork work;
  for (size_t f = 0; st == AD_OK && f < n_frames; f++) {
    AdJointState js;
    AdFkResult fk;
    AdInvdynResult id;
    st = ad_motion_eval(motion, (double)f / rate_hz, &js, err);
    if (st == AD_OK)
      st = ad_fk_solve(&s->model, &js, &fk, err);
    if (st == AD_OK)
      st = ad_invdyn_frame(&id, &s->model, &work, AD_SOLVER_DENSE, fk.q, fk.qd, fk.qdd, err);
    if (st != AD_OK) {
      if (err)
        err->frame = (long)f;
      break;
    }
    markers_fk(m16, s, &fk);
    memcpy(t->markers + f * 9, m16 + AD_MK_DYNAMIC, sizeof(AdVec3) * 9);
    memcpy(t->angle + f * AD_N_JOINT_ANGLES, js.angle, sizeof js.angle);
    memcpy(t->q + f * AD_NQ, fk.q, sizeof fk.q);
    memcpy(t->qd + f * AD_NQ, fk.qd, sizeof fk.qd);
    memcpy(t->qdd + f * AD_NQ, fk.qdd, sizeof fk.qdd);
    memcpy(t->torque + f * AD_NTORQUE, id.torque, sizeof id.torque);
  }
  if (st != AD_OK) {
    ad_vlab_trial_free(t);
    return st;
  }
  *out = t;
  return AD_OK;
}

void ad_vlab_observe_trial(double *uv, const AdVec3 *pts, size_t n_frames, size_t n_markers,
                           const AdVlabCamera *cams, size_t n_cams, double sigma_px, AdRng *rng)
{
  double one[2];
  for (size_t f = 0; f < n_frames; f++)
    for (size_t k = 0; k < n_markers; k++)
      for (size_t c = 0; c < n_cams; c++) {
        ad_vlab_observe(&cams[c], &pts[f * n_markers + k], 1, sigma_px, rng, one);
        double *o = uv + ((f * n_markers + k) * n_cams + c) * 2;
        o[0] = one[0];
        o[1] = one[1];
      }
}
