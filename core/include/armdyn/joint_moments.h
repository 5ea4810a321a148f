/* joint_moments.h — clinical net joint moments from the torques and
 * multipliers of eq. 30 (invdyn.h).
 *
 * Pipeline position: after the inverse dynamics, before metrics, plots and
 * reports. All moments are NET moments ON THE DISTAL SEGMENT (from the
 * proximal one, or the trunk), N·m, about anatomical axes, "flexion +",
 * for a right arm (a left arm is mirrored before the analysis and its
 * results mirrored back, DESIGN §4). Frames as DESIGN §3–4: x along the
 * segment towards the proximal joint, y medial, z = x × y.
 *
 * Net moment vectors (ground frame), each including the moment of the
 * angle constraint (see invdyn.h for λ):
 *   shoulder, on the arm:      M_s = A1 T10
 *   elbow, on the forearm:     M_e = −T12y1 g12 + T21x2 f22 + λ6 g12 × f22
 *   wrist, on the hand:        M_w = −T32y2 g23 − T32z2 h23 + λ10 g23 × h33
 * (the spherical reaction forces act at the joint centre and add no moment
 * about it). Clinical components and their signs:
 *   shoulder_flexion      = −M_s · y1  (flexion: the arm turns about −y1,
 *                                       the elbow moving forward and up)
 *   shoulder_abduction    = +M_s · z1  (abduction: about +z1, elbow lateral)
 *   shoulder_int_rotation = +M_s · x1  (internal rotation about +x1)
 *   elbow_flexion         = −M_e · g12 = T12y1 − cos α · T21x2 (for
 *                                       consistent data; about −g12)
 *   elbow_pronation       = +M_e · f22 = T21x2 − cos α · T12y1 (about +f22)
 *   wrist_flexion         = −M_w · g23 = T32y2 (about −g23)
 *   wrist_radial_dev      = +M_w · h33 (radial deviation about +h33)
 * The elbow components are projections on the two elbow axes, which are α
 * (≈ 95°) apart: T12y1 and T21x2 are oblique components, not projections
 * (REFERENCE §0.4). Elbow and wrist components are about the joint axes of
 * forward_kinematics.h, so each times its angle rate is that joint's power.
 * The shoulder components are about the humerus's own current axes (what a
 * dynamometer aligned with the arm reads), not about the trunk-fixed
 * flexion axis and floating abduction axis of the shoulder angles: a
 * humeral rotation θ mixes flexion and abduction by cos θ and sin θ (the
 * demo's top pose, θ = −5°: 5.919 N·m of flexion against 5.942 N·m about
 * the trunk's lateral axis), and their products with the angle rates are
 * not joint powers.
 */
#ifndef ARMDYN_JOINT_MOMENTS_H
#define ARMDYN_JOINT_MOMENTS_H

#include "armdyn/invdyn.h"

typedef struct {
  double shoulder_flexion;      /* N·m */
  double shoulder_abduction;    /* N·m */
  double shoulder_int_rotation; /* N·m */
  double elbow_flexion;         /* N·m */
  double elbow_pronation;       /* N·m */
  double wrist_flexion;         /* N·m */
  double wrist_radial_dev;      /* N·m */
  AdVec3 net[3];                /* N·m, ground: M_s, M_e, M_w above */
} AdJointMoments;

/* Clinical moments of one frame from the model, that frame's q (21, the
 * Euler parameters are normalised here for the axes) and its eq. 30
 * result. Pure, thread-safe. */
void ad_joint_moments(AdJointMoments *out, const AdModel *m, const double q[AD_NQ],
                      const AdInvdynResult *r);

#endif
