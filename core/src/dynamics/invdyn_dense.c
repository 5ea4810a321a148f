/* invdyn_dense.c — eq. 30 assembled as a dense 21×21 system and solved
 * with LAPACK's LU: the reference solver (invdyn.h). */
#include "armdyn/eom.h"
#include "armdyn/invdyn.h"
#include "armdyn/linalg.h"

#include <string.h>

AdStatus ad_invdyn_solve_dense(AdInvdynResult *out, const AdModel *m, AdInvdynWork *w,
                               const double q[AD_NQ], const double qd[AD_NQ],
                               const double qdd[AD_NQ])
{
  AD_ASSERT(out && m && w && q && qd && qdd);
  /* left-hand side [R Ψqᵀ] (eq. 30) */
  ad_eom_torque_matrix(w->r, m, q);
  ad_constraints_jacobian(w->jac, m, q, AD_ELBOW_DOT);
  for (int r = 0; r < AD_NQ; r++) {
    for (int c = 0; c < AD_NTORQUE; c++)
      w->a[r * AD_NQ + c] = w->r[r * AD_NTORQUE + c];
    for (int c = 0; c < AD_NCONS; c++)
      w->a[r * AD_NQ + AD_NTORQUE + c] = w->jac[c * AD_NQ + r];
  }
  /* right-hand side M q̈ − Fw − Fc */
  ad_eom_mass_times(w->rhs, m, q, qdd);
  ad_eom_weight(w->tmp, m);
  for (int i = 0; i < AD_NQ; i++)
    w->rhs[i] -= w->tmp[i];
  ad_eom_quadratic_velocity(w->tmp, m, q, qd);
  for (int i = 0; i < AD_NQ; i++)
    w->rhs[i] -= w->tmp[i];

  double rcond = 0.0;
  AdStatus st = ad_la_lu_factor(w->a, AD_NQ, w->ipiv, &rcond);
  if (st == AD_OK)
    st = ad_la_lu_solve(w->a, AD_NQ, w->ipiv, w->rhs, 1);
  if (st != AD_OK) {
    memset(out, 0, sizeof *out);
    out->near_singular = 1;
    return AD_ERR_SINGULAR;
  }
  for (int k = 0; k < AD_NTORQUE; k++)
    out->torque[k] = w->rhs[k];
  for (int k = 0; k < AD_NCONS; k++)
    out->lambda[k] = -w->rhs[AD_NTORQUE + k];
  out->rcond = rcond;
  out->near_singular = !(rcond >= AD_INVDYN_RCOND_MIN_DENSE);
  return AD_OK;
}
