/* motions.c — the virtual lab's known motions as analytic joint-angle
 * trajectories (see motions.h). Forward kinematics turns them into the
 * consistent q, q̇, q̈ that are the ground truth of every later stage.
 */
#include "armdyn/motions.h"

#include <math.h>
#include <string.h>

#define DEG (AD_PI / 180.0)

void ad_motion_joint_limits(double lo[AD_N_JOINT_ANGLES], double hi[AD_N_JOINT_ANGLES])
{
  static const double l[AD_N_JOINT_ANGLES] = {-20, -10, -30, 5, -10, -40, -25};
  static const double h[AD_N_JOINT_ANGLES] = {120, 60, 60, 130, 100, 40, 20};
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    lo[j] = l[j] * DEG;
    hi[j] = h[j] * DEG;
  }
}

const char *ad_motion_name(AdMotionKind kind)
{
  switch (kind) {
  case AD_MOTION_LIFT: return "lift";
  case AD_MOTION_REACH: return "reach";
  case AD_MOTION_RANDOM: return "random";
  }
  return "unknown";
}

static AdStatus check_duration(double d, AdError *err)
{
  if (!isfinite(d) || d < 0.5 || d > 600.0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "motion: duration %g s is not in [0.5, 600] s", d);
  return AD_OK;
}

/* Clears m and sets the phases of a point-to-point motion: rest 10 % of
 * the duration, move f_move, hold f_hold, move back f_move, rest. */
static void point_to_point(AdMotion *m, AdMotionKind kind, double duration_s, double f_move,
                           double f_hold)
{
  memset(m, 0, sizeof *m);
  m->kind = kind;
  m->duration = duration_s;
  m->t_start = 0.1 * duration_s;
  m->t_move = f_move * duration_s;
  m->t_hold = f_hold * duration_s;
}

AdStatus ad_motion_lift(AdMotion *m, double valgus_rad, double duration_s, AdError *err)
{
  AD_ASSERT(m);
  AdStatus st = check_duration(duration_s, err);
  if (st != AD_OK)
    return st;
  if (!isfinite(valgus_rad) || fabs(valgus_rad - AD_PI / 2) > 30.0 * DEG)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "motion: valgus angle %g rad is not within 30° of 90°", valgus_rad);
  point_to_point(m, AD_MOTION_LIFT, duration_s, 0.3, 0.2);
  m->target[AD_JA_SHOULDER_FLEXION] = 90.0 * DEG;
  m->target[AD_JA_ELBOW_FLEXION] = 90.0 * DEG;
  /* With g12 rolled by π/2 − α about the humerus the cone the forearm axis
   * sweeps about g12 (half-angle α) contains the vertical. */
  m->target[AD_JA_SHOULDER_ROTATION] = AD_PI / 2 - valgus_rad;
  return AD_OK;
}

/* Hand end of model m for shoulder flexion x[0], abduction x[1], elbow
 * flexion x[2] with the other angles of `base`. */
static AdStatus hand_end(const AdModel *m, const double base[AD_N_JOINT_ANGLES], const double x[3],
                         AdVec3 *p, AdError *err)
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, base, sizeof js.angle);
  js.angle[AD_JA_SHOULDER_FLEXION] = x[0];
  js.angle[AD_JA_SHOULDER_ABDUCTION] = x[1];
  js.angle[AD_JA_ELBOW_FLEXION] = x[2];
  AdFkResult r;
  AdStatus st = ad_fk_solve(m, &js, &r, err);
  *p = r.point[AD_FK_HAND_END];
  return st;
}

/* Solves the 3×3 system J d = r by Cramer's rule; 0 when singular. */
static int solve3(double J[3][3], const double r[3], double d[3])
{
  AdMat3 A = {{{J[0][0], J[0][1], J[0][2]}, {J[1][0], J[1][1], J[1][2]}, {J[2][0], J[2][1], J[2][2]}}};
  AdVec3 c0 = ad_m3_col(A, 0), c1 = ad_m3_col(A, 1), c2 = ad_m3_col(A, 2), b = ad_v3(r[0], r[1], r[2]);
  double det = ad_v3_dot(c0, ad_v3_cross(c1, c2));
  if (!(fabs(det) > 1e-12))
    return 0;
  d[0] = ad_v3_dot(b, ad_v3_cross(c1, c2)) / det;
  d[1] = ad_v3_dot(c0, ad_v3_cross(b, c2)) / det;
  d[2] = ad_v3_dot(c0, ad_v3_cross(c1, b)) / det;
  return 1;
}

/* Damped Newton on the hand-end position from the start x; 1 on success. */
static int reach_newton(const AdModel *m, const double base[AD_N_JOINT_ANGLES], AdVec3 target,
                        double x[3])
{
  for (int it = 0; it < 60; it++) {
    AdVec3 p;
    if (hand_end(m, base, x, &p, NULL) != AD_OK)
      return 0;
    AdVec3 res = ad_v3_sub(target, p);
    double rn = ad_v3_norm(res);
    if (rn < 1e-13)
      return 1;
    double J[3][3];
    for (int k = 0; k < 3; k++) {
      double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
      xp[k] += 1e-7;
      xm[k] -= 1e-7;
      AdVec3 pp, pm;
      hand_end(m, base, xp, &pp, NULL);
      hand_end(m, base, xm, &pm, NULL);
      AdVec3 col = ad_v3_scale(ad_v3_sub(pp, pm), 0.5e7);
      J[0][k] = col.x;
      J[1][k] = col.y;
      J[2][k] = col.z;
    }
    double r3[3] = {res.x, res.y, res.z}, d[3];
    if (!solve3(J, r3, d))
      return 0;
    /* Halve the step until the residual decreases. */
    double lambda = 1.0;
    for (int ls = 0; ls < 30; ls++, lambda *= 0.5) {
      double xn[3] = {x[0] + lambda * d[0], x[1] + lambda * d[1], x[2] + lambda * d[2]};
      AdVec3 pn;
      hand_end(m, base, xn, &pn, NULL);
      if (ad_v3_norm(ad_v3_sub(target, pn)) < rn) {
        memcpy(x, xn, sizeof xn);
        break;
      }
    }
    if (lambda < 1e-8)
      return rn < 1e-10;
  }
  AdVec3 p;
  hand_end(m, base, x, &p, NULL);
  return ad_v3_norm(ad_v3_sub(target, p)) < 1e-10;
}

AdStatus ad_motion_reach(AdMotion *mo, const AdModel *model, AdVec3 target, double duration_s,
                         AdError *err)
{
  AD_ASSERT(mo && model);
  AdStatus st = check_duration(duration_s, err);
  if (st != AD_OK)
    return st;
  if (!ad_v3_isfinite(target))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "motion: reach target is not finite");
  const AdBodyParams *b = model->body;
  double L1 = b[0].a + b[0].b, L23 = b[1].a + b[1].b + b[2].a + b[2].b;
  double dist = ad_v3_norm(ad_v3_sub(target, model->shoulder_centre));
  if (dist > 0.97 * (L1 + L23) || dist < fabs(L1 - L23) + 0.3 * L23)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "motion: reach target at %.3f m from the shoulder is out of reach "
                        "(%.3f … %.3f m)", dist, fabs(L1 - L23) + 0.3 * L23, 0.97 * (L1 + L23));
  double base[AD_N_JOINT_ANGLES] = {0};
  base[AD_JA_PRONATION] = 60.0 * DEG;
  double lo[AD_N_JOINT_ANGLES], hi[AD_N_JOINT_ANGLES];
  ad_motion_joint_limits(lo, hi);
  /* Elbow flexion from the law of cosines with the forearm and hand in
   * line; a few shoulder starts. */
  double c = (L1 * L1 + L23 * L23 - dist * dist) / (2.0 * L1 * L23);
  double elbow0 = AD_PI - acos(fmax(-1.0, fmin(1.0, c)));
  static const double starts[][2] = {{60, 0}, {30, 0}, {90, 0}, {60, 30}, {30, 30}, {90, 30}, {0, 0}};
  for (size_t k = 0; k < sizeof starts / sizeof starts[0]; k++) {
    double x[3] = {starts[k][0] * DEG, starts[k][1] * DEG, elbow0};
    if (!reach_newton(model, base, target, x))
      continue;
    if (x[0] < lo[0] || x[0] > hi[0] || x[1] < lo[1] || x[1] > hi[1] || x[2] < lo[3] || x[2] > hi[3])
      continue;
    point_to_point(mo, AD_MOTION_REACH, duration_s, 0.35, 0.1);
    memcpy(mo->target, base, sizeof base);
    mo->target[AD_JA_SHOULDER_FLEXION] = x[0];
    mo->target[AD_JA_SHOULDER_ABDUCTION] = x[1];
    mo->target[AD_JA_ELBOW_FLEXION] = x[2];
    return AD_OK;
  }
  return ad_error_set(err, AD_ERR_NO_CONVERGE,
                      "motion: no arm pose inside the joint limits puts the hand on (%.3f, %.3f, %.3f) m",
                      target.x, target.y, target.z);
}

/* splitmix64: a tiny deterministic generator, state held by the caller. */
static uint64_t next_u64(uint64_t *s)
{
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static double uniform01(uint64_t *s) { return (double)(next_u64(s) >> 11) * 0x1.0p-53; }

AdStatus ad_motion_random(AdMotion *m, uint64_t seed, double duration_s, AdError *err)
{
  AD_ASSERT(m);
  AdStatus st = check_duration(duration_s, err);
  if (st != AD_OK)
    return st;
  memset(m, 0, sizeof *m);
  m->kind = AD_MOTION_RANDOM;
  m->duration = duration_s;
  m->n_harmonics = 3;
  double lo[AD_N_JOINT_ANGLES], hi[AD_N_JOINT_ANGLES];
  ad_motion_joint_limits(lo, hi);
  uint64_t s = seed;
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    m->centre[j] = 0.5 * (lo[j] + hi[j]);
    double w[AD_MOTION_MAX_HARMONICS], wsum = 0.0;
    for (int k = 0; k < m->n_harmonics; k++) {
      w[k] = 0.2 + uniform01(&s);
      wsum += w[k];
    }
    double half = 0.45 * (hi[j] - lo[j]); /* 90 % of the half-range */
    for (int k = 0; k < m->n_harmonics; k++) {
      m->amp[j][k] = half * w[k] / wsum;
      m->freq[j][k] = 0.15 + 1.05 * uniform01(&s);
      m->phase[j][k] = 2.0 * AD_PI * uniform01(&s);
    }
  }
  return AD_OK;
}

/* Minimum-jerk blend from 0 to 1 over [0, T]: value, rate, acceleration. */
static void min_jerk(double t, double T, double *s, double *sd, double *sdd)
{
  if (t <= 0.0 || t >= T) {
    *s = t <= 0.0 ? 0.0 : 1.0;
    *sd = *sdd = 0.0;
    return;
  }
  double u = t / T;
  *s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
  *sd = 30.0 * u * u * (1.0 - u) * (1.0 - u) / T;
  *sdd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (T * T);
}

AdStatus ad_motion_eval(const AdMotion *m, double t, AdJointState *out, AdError *err)
{
  AD_ASSERT(m && out);
  if (!isfinite(t))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "motion: time %g s is not finite", t);
  if (m->kind == AD_MOTION_RANDOM) {
    for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
      double a = m->centre[j], ad = 0.0, add = 0.0;
      for (int k = 0; k < m->n_harmonics; k++) {
        double w = 2.0 * AD_PI * m->freq[j][k];
        double sn = sin(w * t + m->phase[j][k]), cs = cos(w * t + m->phase[j][k]);
        a += m->amp[j][k] * sn;
        ad += m->amp[j][k] * w * cs;
        add -= m->amp[j][k] * w * w * sn;
      }
      out->angle[j] = a;
      out->rate[j] = ad;
      out->accel[j] = add;
    }
    return AD_OK;
  }
  /* Point-to-point: out, hold, back. */
  double s, sd, sdd;
  double t_back = m->t_start + m->t_move + m->t_hold;
  if (t < t_back) {
    min_jerk(t - m->t_start, m->t_move, &s, &sd, &sdd);
  } else {
    min_jerk(t - t_back, m->t_move, &s, &sd, &sdd);
    s = 1.0 - s;
    sd = -sd;
    sdd = -sdd;
  }
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    double d = m->target[j] - m->rest[j];
    out->angle[j] = m->rest[j] + s * d;
    out->rate[j] = sd * d;
    out->accel[j] = sdd * d;
  }
  return AD_OK;
}
