/* simulate.c — forward dynamics of the arm: RK4 on (q, q̇) with the
 * augmented system of eq. 29 solved at every stage, and coordinate
 * projection onto the constraint manifold after every step (see
 * simulate.h).
 *
 * Pipeline position: virtual lab (torques → motion), the inverse of eq. 30.
 */
#include "armdyn/simulate.h"

#include "armdyn/constraints.h"
#include "armdyn/eom.h"
#include "armdyn/linalg.h"

#include <math.h>
#include <string.h>

#define NA (AD_NQ + AD_NCONS) /* 35: size of the augmented system */

AdSimOptions ad_sim_default_options(void)
{
  AdSimOptions o;
  memset(&o, 0, sizeof o);
  o.step = 1e-3;
  o.project = 1;
  return o;
}

AdStatus ad_sim_accelerations(double qdd[AD_NQ], double lambda[AD_NCONS], double *rcond,
                              const AdModel *m, const double q[AD_NQ], const double qd[AD_NQ],
                              const double torque[AD_NTORQUE])
{
  double a[NA * NA];
  double mass[AD_NQ * AD_NQ], jac[AD_NCONS * AD_NQ];
  double rhs[NA], fw[AD_NQ], fc[AD_NQ], rt[AD_NQ];
  int ipiv[NA];
  ad_eom_mass_matrix(mass, m, q);
  ad_constraints_jacobian(jac, m, q, AD_ELBOW_DOT);
  memset(a, 0, sizeof a);
  for (int i = 0; i < AD_NQ; i++)
    memcpy(a + i * NA, mass + i * AD_NQ, AD_NQ * sizeof(double));
  for (int r = 0; r < AD_NCONS; r++)
    for (int c = 0; c < AD_NQ; c++) {
      a[(AD_NQ + r) * NA + c] = jac[r * AD_NQ + c]; /* Ψq */
      a[c * NA + AD_NQ + r] = jac[r * AD_NQ + c];   /* Ψqᵀ */
    }
  ad_eom_weight(fw, m);
  ad_eom_quadratic_velocity(fc, m, q, qd);
  ad_eom_torque_force(rt, m, q, torque);
  for (int i = 0; i < AD_NQ; i++)
    rhs[i] = fw[i] + fc[i] + rt[i];
  ad_constraints_gamma(rhs + AD_NQ, m, q, qd);
  double rc = 0.0;
  AdStatus st = ad_la_lu_factor(a, NA, ipiv, rcond ? &rc : NULL);
  if (rcond)
    *rcond = rc;
  if (st != AD_OK)
    return st;
  if ((st = ad_la_lu_solve(a, NA, ipiv, rhs, 1)) != AD_OK)
    return st;
  memcpy(qdd, rhs, AD_NQ * sizeof(double));
  if (lambda)
    memcpy(lambda, rhs + AD_NQ, AD_NCONS * sizeof(double));
  return AD_OK;
}

static double max_abs(const double *v, int n)
{
  double r = 0.0;
  for (int i = 0; i < n; i++)
    r = fmax(r, fabs(v[i]));
  return r;
}

/* out = M̃⁻¹ v for M̃ = M + diag(0, e eᵀ) per body. With G Gᵀ = |e|² I,
 * G e = 0 and Gᵀ G = |e|² I − e eᵀ, the Euler block (4 Gᵀ J G + e eᵀ) has
 * the inverse (¼ Gᵀ J⁻¹ G + e eᵀ) / |e|⁴. */
static void mtilde_solve(double out[AD_NQ], const AdModel *m, const double q[AD_NQ],
                         const double v[AD_NQ])
{
  for (int b = 0; b < AD_N_BODIES; b++) {
    const AdBodyParams *p = &m->body[b];
    for (int k = 0; k < 3; k++)
      out[AD_Q_POS(b) + k] = v[AD_Q_POS(b) + k] / p->mass;
    AdQuat e = ad_q_eul(q, b), x = ad_q_eul(v, b);
    AdMat34 G = ad_quat_G(e);
    AdVec3 w = ad_mat34_mul(&G, x);
    w = ad_v3(w.x / p->Jxx, w.y / p->Jyy, w.z / p->Jzz);
    double n2 = ad_quat_dot(e, e);
    AdQuat r = ad_quat_add(ad_quat_scale(ad_mat34_tmul(&G, w), 0.25),
                           ad_quat_scale(e, ad_quat_dot(e, x)));
    ad_q_set_eul(out, b, ad_quat_scale(r, 1.0 / (n2 * n2)));
  }
}

AdStatus ad_sim_accelerations_schur(double qdd[AD_NQ], double lambda[AD_NCONS], const AdModel *m,
                                    const double q[AD_NQ], const double qd[AD_NQ],
                                    const double torque[AD_NTORQUE])
{
  double jac[AD_NCONS * AD_NQ], x[AD_NCONS][AD_NQ], s[AD_NCONS * AD_NCONS];
  double Q[AD_NQ], fc[AD_NQ], rt[AD_NQ], mq[AD_NQ], gam[AD_NCONS], lam[AD_NCONS];
  int ipiv[AD_NCONS];
  ad_eom_weight(Q, m);
  ad_eom_quadratic_velocity(fc, m, q, qd);
  ad_eom_torque_force(rt, m, q, torque);
  for (int i = 0; i < AD_NQ; i++)
    Q[i] += fc[i] + rt[i];
  /* Add e eᵀ ë = −e (ėᵀ ė) (the normalisation row of Ψq q̈ = γ) to both sides. */
  for (int b = 0; b < AD_N_BODIES; b++) {
    AdQuat e = ad_q_eul(q, b), ed = ad_q_eul(qd, b);
    double edot2 = ad_quat_dot(ed, ed);
    for (int k = 0; k < 4; k++)
      Q[AD_Q_EUL(b) + k] -= e.e[k] * edot2;
  }
  ad_constraints_jacobian(jac, m, q, AD_ELBOW_DOT);
  ad_constraints_gamma(gam, m, q, qd);
  /* x_r = M̃⁻¹ (row r of Ψq)ᵀ; S = Ψq M̃⁻¹ Ψqᵀ; S λ = Ψq M̃⁻¹ Q − γ. */
  for (int r = 0; r < AD_NCONS; r++)
    mtilde_solve(x[r], m, q, jac + r * AD_NQ);
  mtilde_solve(mq, m, q, Q);
  for (int r = 0; r < AD_NCONS; r++) {
    double b = -gam[r];
    for (int c = 0; c < AD_NQ; c++)
      b += jac[r * AD_NQ + c] * mq[c];
    lam[r] = b;
    for (int k = 0; k <= r; k++) {
      double v = 0.0;
      for (int c = 0; c < AD_NQ; c++)
        v += jac[r * AD_NQ + c] * x[k][c];
      s[r * AD_NCONS + k] = s[k * AD_NCONS + r] = v;
    }
  }
  AdStatus st = ad_la_lu_factor(s, AD_NCONS, ipiv, NULL);
  if (st == AD_OK)
    st = ad_la_lu_solve(s, AD_NCONS, ipiv, lam, 1);
  if (st != AD_OK)
    return st;
  for (int c = 0; c < AD_NQ; c++) {
    double v = mq[c];
    for (int r = 0; r < AD_NCONS; r++)
      v -= x[r][c] * lam[r];
    qdd[c] = v;
  }
  if (lambda)
    memcpy(lambda, lam, sizeof lam);
  return AD_OK;
}

/* Minimum-norm correction x ← x − Jᵀ (J Jᵀ)⁻¹ r, J = Ψq(q) (14×21); returns
 * max |Δx| through *dx. */
static AdStatus min_norm_correct(double x[AD_NQ], const double jac[AD_NCONS * AD_NQ],
                                 const double r[AD_NCONS], double *dx)
{
  double jjt[AD_NCONS * AD_NCONS], y[AD_NCONS];
  int ipiv[AD_NCONS];
  for (int i = 0; i < AD_NCONS; i++)
    for (int k = 0; k <= i; k++) {
      double s = 0.0;
      for (int c = 0; c < AD_NQ; c++)
        s += jac[i * AD_NQ + c] * jac[k * AD_NQ + c];
      jjt[i * AD_NCONS + k] = jjt[k * AD_NCONS + i] = s;
    }
  memcpy(y, r, sizeof y);
  AdStatus st = ad_la_lu_factor(jjt, AD_NCONS, ipiv, NULL);
  if (st == AD_OK)
    st = ad_la_lu_solve(jjt, AD_NCONS, ipiv, y, 1);
  if (st != AD_OK)
    return st;
  double worst = 0.0;
  for (int c = 0; c < AD_NQ; c++) {
    double d = 0.0;
    for (int i = 0; i < AD_NCONS; i++)
      d += jac[i * AD_NQ + c] * y[i];
    x[c] -= d;
    worst = fmax(worst, fabs(d));
  }
  *dx = worst;
  return AD_OK;
}

/* Projects q onto Ψ = 0 and q̇ onto Ψq q̇ = 0. */
static AdStatus project(const AdModel *m, double q[AD_NQ], double qd[AD_NQ], double *corr)
{
  double psi[AD_NCONS], jac[AD_NCONS * AD_NQ], psid[AD_NCONS], dx;
  /* Rounding level of the joint positions (m), whatever the ground origin. */
  const double tol = 1e-14 * (1.0 + ad_v3_norm(m->shoulder_centre));
  *corr = 0.0;
  for (int it = 0;; it++) {
    ad_constraints_eval(psi, m, q, AD_ELBOW_DOT);
    double worst = max_abs(psi, AD_NCONS);
    if (worst <= tol || (it == 8 && worst <= 1e3 * tol))
      break;
    if (it == 8)
      return AD_ERR_NO_CONVERGE;
    ad_constraints_jacobian(jac, m, q, AD_ELBOW_DOT);
    AdStatus st = min_norm_correct(q, jac, psi, &dx);
    if (st != AD_OK)
      return st;
    *corr = fmax(*corr, dx);
  }
  ad_constraints_jacobian(jac, m, q, AD_ELBOW_DOT);
  ad_constraints_velocity(psid, m, q, qd);
  if (max_abs(psid, AD_NCONS) > 0.0) {
    AdStatus st = min_norm_correct(qd, jac, psid, &dx);
    if (st != AD_OK)
      return st;
  }
  return AD_OK;
}

static AdStatus torques_at(const AdSimOptions *o, double t0, double t, const double q[AD_NQ],
                           const double qd[AD_NQ], double T[AD_NTORQUE])
{
  if (o->torque) {
    AdStatus st = o->torque(o->user, t, q, qd, T);
    if (st != AD_OK)
      return st;
  } else if (o->torque_table && o->n_table > 0) {
    double u = (t - t0) * o->table_rate_hz;
    size_t last = o->n_table - 1;
    if (u <= 0.0 || last == 0) {
      memcpy(T, o->torque_table, AD_NTORQUE * sizeof(double));
    } else if (u >= (double)last) {
      memcpy(T, o->torque_table + last * AD_NTORQUE, AD_NTORQUE * sizeof(double));
    } else {
      size_t k = (size_t)u;
      double w = u - (double)k;
      for (int j = 0; j < AD_NTORQUE; j++)
        T[j] = (1.0 - w) * o->torque_table[k * AD_NTORQUE + j] +
               w * o->torque_table[(k + 1) * AD_NTORQUE + j];
    }
  } else {
    memset(T, 0, AD_NTORQUE * sizeof(double));
  }
  for (int j = 0; j < AD_NTORQUE; j++)
    if (!isfinite(T[j]))
      return AD_ERR_BAD_INPUT;
  return AD_OK;
}

/* Accelerations of the state (q, q̇) at t; also returns T and λ. */
static AdStatus deriv(const AdModel *m, const AdSimOptions *o, double t0, double t,
                      const double q[AD_NQ], const double qd[AD_NQ], double qdd[AD_NQ],
                      double T[AD_NTORQUE], double lambda[AD_NCONS], AdError *err)
{
  AdStatus st = torques_at(o, t0, t, q, qd, T);
  if (st == AD_ERR_BAD_INPUT)
    return ad_error_set(err, st, "simulation: the torque at t = %.6f s is not finite", t);
  if (st != AD_OK)
    return ad_error_set(err, st, "simulation: the torque callback failed at t = %.6f s", t);
  st = ad_sim_accelerations_schur(qdd, lambda, m, q, qd, T);
  if (st != AD_OK)
    return ad_error_set(err, st, "simulation: singular augmented matrix at t = %.6f s", t);
  return AD_OK;
}

static void fill_sample(const AdModel *m, AdSimSample *s, double t, const double q[AD_NQ],
                        const double qd[AD_NQ])
{
  s->t = t;
  memcpy(s->q, q, sizeof s->q);
  memcpy(s->qd, qd, sizeof s->qd);
  double psi[AD_NCONS], psid[AD_NCONS], mq[AD_NQ];
  ad_constraints_eval(psi, m, q, AD_ELBOW_DOT);
  ad_constraints_velocity(psid, m, q, qd);
  s->drift_pos = max_abs(psi, AD_NCONS);
  s->drift_vel = max_abs(psid, AD_NCONS);
  ad_eom_mass_times(mq, m, q, qd);
  double ke = 0.0;
  for (int i = 0; i < AD_NQ; i++)
    ke += 0.5 * qd[i] * mq[i];
  s->kinetic = ke;
  double pe = 0.0;
  for (int b = 0; b < AD_N_BODIES; b++)
    pe -= m->body[b].mass * ad_v3_dot(m->gravity, ad_q_pos(q, b));
  s->potential = pe;
}

static int all_finite(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

/* One classical RK4 step of length h from (t, q, q̇), in place. */
static AdStatus rk4_step(const AdModel *m, const AdSimOptions *o, double t0, double t, double h,
                         double q[AD_NQ], double qd[AD_NQ], AdError *err)
{
  static const double c[4] = {0.0, 0.5, 0.5, 1.0}, w[4] = {1.0, 2.0, 2.0, 1.0};
  double kq[AD_NQ], kv[AD_NQ], qs[AD_NQ], vs[AD_NQ], dq[AD_NQ] = {0}, dv[AD_NQ] = {0}, T[AD_NTORQUE];
  memcpy(qs, q, sizeof qs);
  memcpy(vs, qd, sizeof vs);
  for (int stage = 0; stage < 4; stage++) {
    if (stage > 0)
      for (int i = 0; i < AD_NQ; i++) {
        qs[i] = q[i] + c[stage] * h * kq[i];
        vs[i] = qd[i] + c[stage] * h * kv[i];
      }
    /* k_q of this stage is the stage velocity; k_v its acceleration. */
    double acc[AD_NQ];
    AdStatus st = deriv(m, o, t0, t + c[stage] * h, qs, vs, acc, T, NULL, err);
    if (st != AD_OK)
      return st;
    memcpy(kq, vs, sizeof kq);
    memcpy(kv, acc, sizeof kv);
    for (int i = 0; i < AD_NQ; i++) {
      dq[i] += w[stage] * kq[i];
      dv[i] += w[stage] * kv[i];
    }
  }
  for (int i = 0; i < AD_NQ; i++) {
    q[i] += h / 6.0 * dq[i];
    qd[i] += h / 6.0 * dv[i];
  }
  return AD_OK;
}

AdStatus ad_sim_run(const AdModel *m, const AdSimOptions *opt, double t0, const double q0[AD_NQ],
                    const double qd0[AD_NQ], double sample_rate_hz, size_t n_samples,
                    AdSimSample *out, size_t *n_done, AdError *err)
{
  AD_ASSERT(m && opt && q0 && qd0 && (out || n_samples == 0));
  if (n_done)
    *n_done = 0;
  if (!(isfinite(opt->step) && opt->step > 0.0))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "simulation: step %g s must be finite and > 0", opt->step);
  if (!(isfinite(sample_rate_hz) && sample_rate_hz > 0.0))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "simulation: sample rate %g Hz must be finite and > 0",
                        sample_rate_hz);
  if (!opt->torque && opt->torque_table && !(isfinite(opt->table_rate_hz) && opt->table_rate_hz > 0.0))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "simulation: torque table rate %g Hz must be > 0",
                        opt->table_rate_hz);
  if (!isfinite(t0) || !all_finite(q0, AD_NQ) || !all_finite(qd0, AD_NQ))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "simulation: the initial state is not finite");
  double q[AD_NQ], qd[AD_NQ], psi[AD_NCONS], psid[AD_NCONS];
  memcpy(q, q0, sizeof q);
  memcpy(qd, qd0, sizeof qd);
  ad_constraints_eval(psi, m, q, AD_ELBOW_DOT);
  ad_constraints_velocity(psid, m, q, qd);
  if (max_abs(psi, AD_NCONS) > 1e-6 || max_abs(psid, AD_NCONS) > 1e-6)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "simulation: the initial state violates the constraints (|Ψ| %.3g, |Ψq q̇| %.3g)",
                        max_abs(psi, AD_NCONS), max_abs(psid, AD_NCONS));
  double corr = 0.0;
  if (project(m, q, qd, &corr) != AD_OK)
    return ad_error_set(err, AD_ERR_NO_CONVERGE, "simulation: could not project the initial state");

  double dt_sample = 1.0 / sample_rate_hz;
  long n_sub = (long)ceil(dt_sample / opt->step - 1e-9);
  if (n_sub < 1)
    n_sub = 1;
  double h = dt_sample / (double)n_sub;
  double t = t0;
  double max_corr = corr;
  for (size_t s = 0; s < n_samples; s++) {
    if (s > 0) {
      max_corr = 0.0;
      for (long k = 0; k < n_sub; k++) {
        AdStatus st = rk4_step(m, opt, t0, t, h, q, qd, err);
        if (st != AD_OK)
          return st;
        t = t0 + ((double)(s - 1) * (double)n_sub + (double)(k + 1)) * h;
        if (!all_finite(q, AD_NQ) || !all_finite(qd, AD_NQ))
          return ad_error_set(err, AD_ERR_NO_CONVERGE, "simulation: the state diverged at t = %.6f s", t);
        if (opt->project) {
          if (project(m, q, qd, &corr) != AD_OK)
            return ad_error_set(err, AD_ERR_NO_CONVERGE,
                                "simulation: projection onto the constraints failed at t = %.6f s", t);
          max_corr = fmax(max_corr, corr);
        }
      }
    }
    AdSimSample *o = &out[s];
    fill_sample(m, o, t, q, qd);
    o->correction = max_corr;
    AdStatus st = deriv(m, opt, t0, t, q, qd, o->qdd, o->torque, o->lambda, err);
    if (st != AD_OK)
      return st;
    if (n_done)
      *n_done = s + 1;
  }
  return AD_OK;
}
