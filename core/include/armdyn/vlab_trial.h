/* vlab_trial.h — virtual-lab trials: a known arm and motion, markers on
 * its segments as the protocol places them, a static trial, and the true
 * joint angles, kinematics and torques (DESIGN §5).
 *
 * Pipeline position: the ground truth of the motion analysis. A motion
 * (motions.h) gives the joint angles; forward kinematics (forward_
 * kinematics.h) the consistent q, q̇, q̈; eq. 30 (invdyn.h) the true
 * torques; markers fixed in the body frames give the 3D marker paths,
 * which the cameras of vlab_cameras.h turn into 2D tracks with pixel
 * noise. Everything is in the lab frame (the cube's), metres.
 *
 * Marker placement (ad_vlab_subject_default), body frames of model.h
 * (x to the proximal joint, y medial, z = x × y, origin at the CoM):
 *   SHO at the shoulder centre; ELL/ELM at the elbow centre ∓ 32 mm along
 *   the arm's y; WRR/WRU at the wrist ∓ 26 mm along the forearm's y;
 *   MC2/MC5 at the hand end ∓ 35 mm along the hand's y — so the static
 *   trial's anatomical frames are exactly the body frames and its valgus
 *   angle is the model's; three dynamic markers per segment, 4–6 cm off
 *   the axis: on the lateral and anterior faces of the upper arm and
 *   forearm, on stems over the radial half of the back of the hand.
 */
#ifndef ARMDYN_VLAB_TRIAL_H
#define ARMDYN_VLAB_TRIAL_H

#include <stddef.h>

#include "armdyn/forward_kinematics.h"
#include "armdyn/model.h"
#include "armdyn/motions.h"
#include "armdyn/protocol.h"
#include "armdyn/rng.h"
#include "armdyn/vlab_cameras.h"

typedef struct {
  AdModel model;                     /* the true arm; shoulder_centre in the lab frame */
  int segment[AD_MK_N_ROLES];        /* body carrying each protocol marker (AD_BODY_*) */
  AdVec3 marker_body[AD_MK_N_ROLES]; /* m, that body's frame */
  double static_angle[AD_N_JOINT_ANGLES]; /* rad, pose of the static trial */
} AdVlabSubject;

/* The paper's arm (Table II, α = 95°) with its shoulder at shoulder_lab
 * (m, lab frame), markers as above, static pose: arm hanging, elbow flexed
 * 10°. */
void ad_vlab_subject_default(AdVlabSubject *s, AdVec3 shoulder_lab);

/* The 16 protocol markers (lab frame, m) of the subject at joint angles
 * angle (rad). */
AdStatus ad_vlab_markers(AdVec3 out[AD_MK_N_ROLES], const AdVlabSubject *s,
                         const double angle[AD_N_JOINT_ANGLES], AdError *err);

/* One synthetic trial. Owned by the caller (ad_vlab_trial_new → _free). */
typedef struct {
  AdVlabSubject subject;
  double rate_hz;        /* Hz */
  size_t n_static;       /* frames of the static trial */
  size_t n_frames;       /* frames of the dynamic trial */
  AdVec3 *static_markers;/* n_static × 16, m, lab frame, exact */
  AdVec3 *markers;       /* n_frames × 9 dynamic markers (protocol order), m, lab frame, exact */
  double *angle;         /* n_frames × 7, rad */
  double *q, *qd, *qdd;  /* n_frames × 21 (model.h layout), exact */
  double *torque;        /* n_frames × 7, N·m, eq. 27 order, eq. 30 of the exact q */
} AdVlabTrial;

/* Samples `motion` at rate_hz for n_frames frames (t = f / rate_hz) and
 * the static pose for n_static frames. AD_ERR_BAD_INPUT for bad sizes or
 * rate, errors of the motion or of eq. 30 (naming the frame), AD_ERR_NOMEM. */
AdStatus ad_vlab_trial_new(AdVlabTrial **out, const AdVlabSubject *s, const AdMotion *motion,
                           double rate_hz, size_t n_frames, size_t n_static, AdError *err);
void ad_vlab_trial_free(AdVlabTrial *t);

/* 2D observations of n_frames × n_markers points (pts, row-major) by
 * n_cams cameras with Gaussian noise sigma_px: uv receives n_frames ×
 * n_markers × n_cams × 2 pixels (the layout of ad_recon_trial), NaN where a
 * camera does not see a marker (behind it or outside its image). rng may
 * be NULL when sigma_px is 0. */
void ad_vlab_observe_trial(double *uv, const AdVec3 *pts, size_t n_frames, size_t n_markers,
                           const AdVlabCamera *cams, size_t n_cams, double sigma_px, AdRng *rng);

#endif
