/* invdyn.c — inverse dynamics entry points: input checks, solver choice,
 * whole trials and the joint reactions (invdyn.h). The solvers themselves
 * are invdyn_dense.c (reference) and invdyn_fast.c. */
#include "armdyn/invdyn.h"

#include <string.h>

static const char *const coord_names[7] = {"x", "y", "z", "e0", "e1", "e2", "e3"};
static const char *const what_names[3] = {"q", "qd", "qdd"};

static AdStatus check_inputs(const double *v[3], AdError *err)
{
  /* First all at once: x − x is +0 for a finite x and NaN otherwise, so
   * the three sums (q, q̇, q̈) are 0 exactly when every value is finite;
   * when one is not, the loop that names it. */
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  for (int i = 0; i < AD_NQ; i++) {
    s0 += v[0][i] - v[0][i];
    s1 += v[1][i] - v[1][i];
    s2 += v[2][i] - v[2][i];
  }
  if (!(s0 == 0.0 && s1 == 0.0 && s2 == 0.0))
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < AD_NQ; i++)
        if (!isfinite(v[k][i]))
          return ad_error_set(err, AD_ERR_BAD_INPUT, "%s %s_%d is not finite", what_names[k],
                              coord_names[i % 7], i / 7 + 1);
  for (int b = 0; b < AD_N_BODIES; b++) {
    double n = ad_quat_norm(ad_q_eul(v[0], b));
    if (!(fabs(n - 1.0) <= AD_INVDYN_EULER_NORM_TOL))
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "Euler parameters of body %d have norm %.6g, not within %g of 1", b + 1,
                          n, AD_INVDYN_EULER_NORM_TOL);
  }
  return AD_OK;
}

AdStatus ad_invdyn_frame(AdInvdynResult *out, const AdModel *m, AdInvdynWork *w,
                         AdInvdynSolver solver, const double q[AD_NQ], const double qd[AD_NQ],
                         const double qdd[AD_NQ], AdError *err)
{
  AD_ASSERT(out && m && q && qd && qdd);
  const double *v[3] = {q, qd, qdd};
  AdStatus st = check_inputs(v, err);
  if (st != AD_OK) {
    memset(out, 0, sizeof *out);
    out->near_singular = 1;
    return st;
  }
  if (solver == AD_SOLVER_DENSE) {
    AD_ASSERT(w);
    st = ad_invdyn_solve_dense(out, m, w, q, qd, qdd);
  } else {
    st = ad_invdyn_solve_fast(out, m, q, qd, qdd);
  }
  if (st != AD_OK)
    return ad_error_set(err, st, "the system of eq. 30 is singular (wrist at gimbal lock?)");
  return AD_OK;
}

AdStatus ad_invdyn_trial(AdInvdynResult *out, const AdModel *m, AdInvdynSolver solver, size_t n,
                         const double *q, const double *qd, const double *qdd, AdError *err)
{
  AD_ASSERT(out && m && (n == 0 || (q && qd && qdd)));
  AdInvdynWork w;
  AdError e1;
  for (size_t f = 0; f < n; f++) {
    AdStatus st = ad_invdyn_frame(&out[f], m, &w, solver, q + f * AD_NQ, qd + f * AD_NQ,
                                  qdd + f * AD_NQ, &e1);
    if (st != AD_OK) {
      ad_error_set(err, st, "frame %zu: %s", f, e1.message);
      if (err) {
        err->frame = (long)f;
        err->line = err->column = -1;
      }
      return st;
    }
  }
  return AD_OK;
}

const char *ad_invdyn_solver_name(AdInvdynSolver solver)
{
  return solver == AD_SOLVER_DENSE ? "dense" : "fast";
}

AdStatus ad_invdyn_solver_parse(const char *name, AdInvdynSolver *solver)
{
  if (name && strcmp(name, "fast") == 0)
    *solver = AD_SOLVER_FAST;
  else if (name && strcmp(name, "dense") == 0)
    *solver = AD_SOLVER_DENSE;
  else
    return AD_ERR_BAD_INPUT;
  return AD_OK;
}

void ad_invdyn_reactions(AdVec3 force[3], const AdInvdynResult *r)
{
  const int rows[3] = {AD_CONS_SHOULDER, AD_CONS_ELBOW, AD_CONS_WRIST};
  for (int k = 0; k < 3; k++)
    force[k] = ad_v3(r->lambda[rows[k]], r->lambda[rows[k] + 1], r->lambda[rows[k] + 2]);
}
