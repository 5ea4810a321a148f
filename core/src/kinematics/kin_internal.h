/* kin_internal.h — private: what the kinematics files share. Not installed.
 *
 *  - marker_smoothing.c: the 27 dynamic-marker coordinates smoothed and
 *    differentiated (the first stage of the raw and the consistent path);
 *  - chain.c: the arm as a chain with a free shoulder orientation (the
 *    parametrisation of the consistent path's fit and projections);
 *  - pronation.c: the consistent path's joint-space pronation step;
 *  - chain_output.c: its output per frame.
 */
#ifndef ARMDYN_KIN_INTERNAL_H
#define ARMDYN_KIN_INTERNAL_H

#include "armdyn/euler.h"
#include "armdyn/kinematics.h"

enum { KIN_NS = 3 * AD_N_DYN_MARKERS, KIN_NV = 7 };

/* Smoothed markers: signal c of marker i is row 3 i + c, n frames each. */
typedef struct {
  size_t n;
  double *pos;          /* KIN_NS × n, m */
  double *vel;          /* KIN_NS × n, m/s */
  double *acc;          /* KIN_NS × n, m/s² */
  unsigned char *valid; /* KIN_NS × n: 1 where the smoother gave an estimate */
  double fc[KIN_NS];    /* Hz: each signal's cut-off (GCV's choice) */
  AdSmoother *w;        /* the workspace, kept for the pronation signal (same knots:
                           the spline's band matrices are re-used): the
                           options' workspace when it holds the trial, else
                           one of its own (own_w) */
  int own_w;
} KinMarkers;

/* Smooths every coordinate of the trial's dynamic markers (smooth.h; the
 * markers with the same gaps share one call) and writes the cut-off range
 * and filled-frame count into kin. On error err names the marker.
 * kin_markers_free releases (NULL-safe members). */
AdStatus kin_smooth_markers(KinMarkers *out, AdTrialKinematics *kin, const AdMarkerTrial *mt,
                            const AdSmoothOptions *smooth, AdError *err);
void kin_markers_free(KinMarkers *km);

/* The arm's pose in the consistent path's coordinates: the arm's Euler
 * parameters (the spherical shoulder, no gimbal lock) and the 4 elbow and
 * wrist angles of forward_kinematics.h (elbow flexion, pronation, wrist
 * flexion, radial deviation), and what follows from them. */
typedef struct {
  AdQuat e[3];      /* Euler parameters of arm, forearm, hand */
  AdMat3 R[3];      /* R_ground_body */
  AdVec3 joint[4];  /* m, ground: shoulder, elbow, wrist centres, hand end */
  AdVec3 com[3];    /* m, ground: centres of mass */
  AdVec3 axis[KIN_NV];   /* ground unit axes of the 7 velocity coordinates (below);
                            coordinates 0–2 turn about joint[0], 3–4 about
                            joint[1], 5–6 about joint[2] */
} KinPose;

/* Velocity coordinates v (7): the arm's angular velocity in ground
 * (rad/s, 3), then the rates of the 4 angles (rad/s). The angular velocity
 * of body s in ground is Ω_s = Σ over the coordinates j proximal to it of
 * v_j axis_j; a point p of body s moves at Σ v_j axis_j × (p − centre_j). */

/* The pose for arm Euler parameters e1 (unit) and angles th (4, rad). */
void kin_pose(KinPose *p, const AdModel *m, AdQuat e1, const double th[4]);

/* What kin_pose computes from e1, th[0], th[2] and th[3] alone (the forearm
 * before its pronation turn; cos and sin of the wrist's half angles):
 * kin_pose_turns takes it from use (filled for the same e1, th[0], th[2],
 * th[3]; only th[1] may differ) or, use NULL, computes it and stores it in
 * t (when not NULL). So a second pose with another pronation costs one
 * sine and cosine instead of four, with the same bits (the pronation step,
 * then the output: issue 9's ≤ 2 ms). */
typedef struct {
  AdQuat e2;
  double c2, s2, c3, s3;
} KinTurns;
void kin_pose_turns(KinPose *p, const AdModel *m, AdQuat e1, const double th[4],
                    const KinTurns *use, KinTurns *t);

/* Marker k of segment s in its body frame (origin at the CoM), m. */
AdVec3 kin_marker_body(const AdModel *m, const AdStaticTrial *st, int s, int k);

/* The 9 model markers at pose p (ground, m) and, if jac is not NULL, their
 * Jacobian with respect to v (27 × 7 row-major, m/rad). */
void kin_markers(AdVec3 pred[AD_N_DYN_MARKERS], double *jac, const KinPose *p, const AdModel *m,
                 const AdStaticTrial *st);

/* kin_pose, then kin_markers at that pose (the per-frame fit's evaluation,
 * rts_fit.c) in one call; wide: the version compiled for AVX2
 * (rts_taylor.h, when rts_avx2(); without FMA: the same bits). */
void kin_pose_markers(KinPose *p, AdVec3 pred[AD_N_DYN_MARKERS], double *jac, const AdModel *m,
                      const AdStaticTrial *st, AdQuat e1, const double th[4], int wide);

/* Velocities and accelerations of the chain at pose p for velocity
 * coordinates v and their rates vd (7 each; vd = 0 gives the velocity-
 * dependent part of the accelerations): body angular velocities and
 * accelerations (ground) and, if not NULL, the 9 markers' velocities and
 * accelerations (ground; mpos: their positions at p as kin_markers gave
 * them, or NULL to compute them again) and q, q̇, q̈ (21 each, model.h
 * layout). */
typedef struct {
  AdVec3 w[3], wd[3];          /* rad/s, rad/s², ground */
  AdVec3 jv[4], ja[4];         /* m/s, m/s²: joint centres as in KinPose */
} KinMotion;
void kin_motion(KinMotion *mo, AdVec3 *mvel, AdVec3 *macc, const AdVec3 *mpos, double *q,
                double *qd, double *qdd, const KinPose *p, const AdModel *m,
                const AdStaticTrial *st, const double v[KIN_NV], const double vd[KIN_NV]);

/* The consistent path's joint-space state of one frame. */
typedef struct {
  AdQuat e1;          /* the arm's Euler parameters */
  double th[4];       /* elbow flexion, pronation, wrist flexion, deviation (rad) */
  double v[KIN_NV];   /* ω1 (ground, rad/s), angle rates (rad/s) */
  double vd[KIN_NV];  /* ω̇1 (ground, rad/s²), angle accelerations (rad/s²) */
} KinState;

/* The output's pose, markers and motion of state x in one call
 * (kin_pose_turns with t, kin_markers without a Jacobian, kin_motion with
 * q, q̇, q̈ and no markers' motion); wide: the version compiled for AVX2
 * (rts_taylor.h, when rts_avx2(); without FMA: the same bits). */
void kin_pose_output(KinPose *p, AdVec3 pred[AD_N_DYN_MARKERS], KinMotion *mo, double *q,
                     double *qd, double *qdd, const AdModel *m, const AdStaticTrial *st,
                     const KinState *x, const KinTurns *t, int wide);

/* pronation.c: pronation refitted to the measured markers and smoothed
 * in joint space for the frames with ok[f] (x: n frames of mt, updated in
 * place; out: its cut-off range widened to the pronation signal's), with
 * the workspace w (≥ n samples; the markers'). Where it evaluates a
 * frame's pose, turns[f] receives its KinTurns and have_turns[f] = 1 (n
 * each, have_turns zeroed by the caller), for kin_emit_frame_turns. */
void kin_pronation_pass(KinState *x, const unsigned char *ok, KinTurns *turns,
                        unsigned char *have_turns, AdTrialKinematics *out, const AdModel *m,
                        const AdStaticTrial *st, const AdMarkerTrial *mt,
                        const AdSmoothOptions *smooth, AdSmoother *w);

/* chain_output.c: frame f of out from its state x (q, q̇, q̈, the reported
 * angles — the shoulder's kept on the branch of prev_ang, updated, when
 * *have_ang — and the residuals of mt's markers), valid = 1;
 * kin_clear_frame: frame f excluded (NaN, valid = 0). */
void kin_emit_frame(AdTrialKinematics *out, size_t f, const KinState *x, double prev_ang[3],
                    int *have_ang, const AdModel *m, const AdStaticTrial *st,
                    const AdMarkerTrial *mt);
/* kin_emit_frame with the frame's KinTurns when t is not NULL (filled for
 * x's e1, th[0], th[2], th[3]). */
void kin_emit_frame_turns(AdTrialKinematics *out, size_t f, const KinState *x,
                          const KinTurns *t, double prev_ang[3], int *have_ang, const AdModel *m,
                          const AdStaticTrial *st, const AdMarkerTrial *mt);
void kin_clear_frame(AdTrialKinematics *out, size_t f);

#endif
