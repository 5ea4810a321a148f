/* joint_metric.h — the per-joint torque error of the accuracy matrix
 * (issue 9, DESIGN §6), beside motion_lab.h's per-component one.
 *
 * ml_torque_error divides each component's RMS error by that component's
 * own true range. A component whose range is a small fraction of its
 * joint's load (shoulder flexion T10y1 during a sideways reach: 0.46 N·m
 * beside 8.2 N·m of abduction) then reports, as a huge %, the share of the
 * joint's load that a slightly mis-estimated axis lets into it (δ·|M|).
 * Here each component's RMS error is divided instead by the range of its
 * joint's net moment VECTOR: the diameter max |M(f) − M(g)| over the trial
 * of the moment the proximal segment (or trunk) exerts on the distal one
 * about the joint centre, in the distal segment's frame (for the shoulder
 * that is T10 itself), motor and angle-constraint parts together (shoulder: T10y1, T10x1, T10z1; elbow: T12y1, T21x2; wrist:
 * T32y2, T32z2). For a joint whose moment stays along one fixed direction
 * the diameter is that component's range, so both measures agree; the
 * shoulder's diameter lies between its largest component range and √3
 * times it.
 * The net moments of the truth come from the test-only per-body
 * Newton–Euler oracle (core/dynamics/newton_euler.h), not from eq. 30.
 * Header-only test support (static functions), not part of the product. */
#ifndef ARMDYN_TESTS_JOINT_METRIC_H
#define ARMDYN_TESTS_JOINT_METRIC_H

#include "armdyn/analysis.h"
#include "armdyn/vlab_trial.h"
#include "core/dynamics/newton_euler.h"

#include <math.h>
#include <stdlib.h>

/* Joint of each torque component (eq. 27 order): 0 shoulder, 1 elbow,
 * 2 wrist. */
static const int jm_joint[7] = {0, 0, 0, 1, 1, 2, 2};

/* max |p[i] − p[j]| over the n points (0 for n < 2). */
static inline double jm_diameter(const AdVec3 *p, size_t n)
{
  double d2 = 0.0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      AdVec3 d = ad_v3_sub(p[i], p[j]);
      d2 = fmax(d2, ad_v3_dot(d, d));
    }
  return sqrt(d2);
}

/* The per-joint error from plain arrays, so that it can be checked by
 * hand: est, truth n × 7 torques (N·m; est may hold NaN = an invalid frame,
 * an infinite error), net n × 3 joint net moments of the truth (N·m,
 * each in its distal segment's frame), use[f] 1 for the frames the error is taken over. pct[j]: RMS of
 * est − truth over those frames in % of the diameter of net[·][joint of j]
 * over all n frames. */
static inline void jm_error(double pct[7], const double *est, const double *truth,
                            const AdVec3 *net, const unsigned char *use, size_t n)
{
  double diam[3];
  AdVec3 *col = malloc(sizeof(AdVec3) * (n ? n : 1));
  for (int k = 0; k < 3; k++) {
    for (size_t f = 0; col && f < n; f++)
      col[f] = net[f * 3 + (size_t)k];
    diam[k] = col ? jm_diameter(col, n) : (double)NAN;
  }
  free(col);
  for (int j = 0; j < 7; j++) {
    double ss = 0.0;
    size_t k = 0;
    for (size_t f = 0; f < n; f++) {
      if (!use[f])
        continue;
      double e = est[f * 7 + (size_t)j] - truth[f * 7 + (size_t)j];
      ss += isfinite(e) ? e * e : HUGE_VAL;
      k++;
    }
    pct[j] = k ? 100.0 * sqrt(ss / (double)k) / diam[jm_joint[j]] : (double)NAN;
  }
}

/* The net joint moments (n × 3, each in its distal segment's frame) of a
 * virtual-lab trial's truth by Newton–Euler (ground), rotated; *max_dt receives the largest difference between the
 * oracle's torques and the trial's (eq. 30), N·m. NULL when out of memory
 * (caller frees). */
static inline AdVec3 *jm_truth_moments(const AdVlabTrial *t, double *max_dt)
{
  AdVec3 *net = malloc(sizeof(AdVec3) * 3 * t->n_frames);
  *max_dt = 0.0;
  for (size_t f = 0; net && f < t->n_frames; f++) {
    double T[7], mu[2];
    AdVec3 F[3];
    ne_inverse_dynamics_m(T, F, mu, net + 3 * f, &t->subject.model, t->q + f * AD_NQ,
                          t->qd + f * AD_NQ, t->qdd + f * AD_NQ);
    for (int j = 0; j < 7; j++)
      *max_dt = fmax(*max_dt, fabs(T[j] - t->torque[f * 7 + (size_t)j]));
    for (int i = 0; i < 3; i++)
      net[3 * f + (size_t)i] = ne_rot_t(ne_at(t->q + f * AD_NQ, i), net[3 * f + (size_t)i]);
  }
  return net;
}

/* jm_error of analysis a against trial t over the frames 0.5 s or more
 * from either end (ml_torque_error's frames). Returns 0 when out of memory. */
static inline int jm_torque_error(double pct[7], const AdAnalysis *a, const AdVlabTrial *t)
{
  double dt;
  AdVec3 *net = jm_truth_moments(t, &dt);
  unsigned char *use = malloc(t->n_frames ? t->n_frames : 1);
  double *est = malloc(sizeof(double) * 7 * (t->n_frames ? t->n_frames : 1));
  int ok = net && use && est;
  double t_end = (double)(t->n_frames - 1) / t->rate_hz;
  for (size_t f = 0; ok && f < t->n_frames; f++) {
    double tt = (double)f / t->rate_hz;
    use[f] = !(tt < 0.5 || tt > t_end - 0.5);
    for (int j = 0; j < 7; j++)
      est[f * 7 + (size_t)j] = a->valid[f] ? a->torque[f * 7 + (size_t)j] : (double)NAN;
  }
  if (ok)
    jm_error(pct, est, t->torque, net, use, t->n_frames);
  free(net);
  free(use);
  free(est);
  return ok;
}

#endif
