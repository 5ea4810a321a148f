/* dlt_refine.c — Levenberg–Marquardt refinement of a camera's L1..L11 and
 * its lens-distortion terms (REFERENCE §1: start from the 11-parameter
 * solution, refine by Levenberg–Marquardt), in the normalised coordinates
 * set up by dlt_calibrate.c. Private to core/src/calibrate (dlt_refine.h). */
#include "dlt_refine.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/linalg.h"

/* θ = [Pn / Pn[2][3] without its last entry (11), radial terms, decentring
 * terms]; residuals (2n, normalised px): corrected observation − projection. */
void ad_dlt_unpack(const AdDltProblem *pb, const double *theta, AdDltCamera *cam)
{
  memcpy(cam->L, theta, 11 * sizeof *theta);
  memset(cam->dist, 0, sizeof cam->dist);
  cam->has_centre = !pb->follow;
  cam->centre_px[0] = pb->centre[0];
  cam->centre_px[1] = pb->centre[1];
  for (int k = 0; k < pb->n_radial; k++)
    cam->dist[k] = theta[11 + k];
  if (pb->decentring) {
    cam->dist[3] = theta[11 + pb->n_radial];
    cam->dist[4] = theta[12 + pb->n_radial];
  }
}

static double residuals(const AdDltProblem *pb, const double *theta, double *r)
{
  AdDltCamera cam; /* in normalised units: "pixels" are normalised px */
  ad_dlt_unpack(pb, theta, &cam);
  double cost = 0.0;
  for (size_t i = 0; i < pb->n; i++) {
    AdVec3 X = ad_v3(pb->xn[3 * i], pb->xn[3 * i + 1], pb->xn[3 * i + 2]);
    double pu, pv, cu, cv;
    if (ad_dlt_project_linear(&cam, X, &pu, &pv) != 0)
      return (double)INFINITY;
    ad_dlt_correct(&cam, pb->un[2 * i], pb->un[2 * i + 1], &cu, &cv);
    r[2 * i] = cu - pu;
    r[2 * i + 1] = cv - pv;
    cost += r[2 * i] * r[2 * i] + r[2 * i + 1] * r[2 * i + 1];
  }
  return isfinite(cost) ? cost : (double)INFINITY;
}

AdStatus ad_dlt_refine(const AdDltProblem *pb, double *theta, int max_iter, int *iterations)
{
  int p = pb->n_params;
  size_t m = 2 * pb->n;
  double *r = malloc(m * sizeof *r);
  double *rt = malloc(m * sizeof *rt);
  double *rm = malloc(m * sizeof *rm);
  double *J = malloc(m * (size_t)p * sizeof *J);
  double *A = malloc((size_t)(p * p) * sizeof *A);
  double *g = malloc((size_t)p * sizeof *g);
  double *trial = malloc((size_t)p * sizeof *trial);
  int *ipiv = malloc((size_t)p * sizeof *ipiv);
  AdStatus st = AD_OK;
  if (!r || !rt || !rm || !J || !A || !g || !trial || !ipiv) {
    st = AD_ERR_NOMEM;
    goto done;
  }
  double cost = residuals(pb, theta, r);
  if (!isfinite(cost)) {
    st = AD_ERR_NO_CONVERGE;
    goto done;
  }
  double lambda = 1e-3, nu = 2.0;
  /* Cost 10 iterations ago: with few control points the distortion terms
   * and L1..L11 are correlated, and Gauss–Newton then crawls along a flat
   * valley; once 10 iterations improve the RMS residual by less than one
   * part in a million, nothing a technician could see is left to gain. */
  double history[10];
  int it = 0;
  for (; it < max_iter; it++) {
    if (it >= 10 && history[it % 10] - cost <= 2e-6 * cost)
      break;
    history[it % 10] = cost;
    /* Central-difference Jacobian: the model is cheap and smooth, and the
     * principal point's dependence on L1..L11 comes for free. */
    for (int k = 0; k < p; k++) {
      double h = 1e-6 * (fabs(theta[k]) > 1e-2 ? fabs(theta[k]) : 1e-2);
      memcpy(trial, theta, (size_t)p * sizeof *trial);
      trial[k] = theta[k] + h;
      double c1 = residuals(pb, trial, rt);
      trial[k] = theta[k] - h;
      double c2 = residuals(pb, trial, rm);
      if (!isfinite(c1) || !isfinite(c2)) {
        st = AD_ERR_NO_CONVERGE;
        goto done;
      }
      for (size_t i = 0; i < m; i++)
        J[i * (size_t)p + (size_t)k] = (rt[i] - rm[i]) / (2.0 * h);
    }
    double JtJ[32 * 32];
    AD_ASSERT(p <= 32);
    for (int a = 0; a < p; a++) {
      double s = 0.0;
      for (size_t i = 0; i < m; i++)
        s += J[i * (size_t)p + (size_t)a] * r[i];
      g[a] = s;
      for (int b = a; b < p; b++) {
        double t = 0.0;
        for (size_t i = 0; i < m; i++)
          t += J[i * (size_t)p + (size_t)a] * J[i * (size_t)p + (size_t)b];
        JtJ[a * p + b] = JtJ[b * p + a] = t;
      }
    }
    double gmax = 0.0;
    for (int a = 0; a < p; a++)
      gmax = fmax(gmax, fabs(g[a]));
    if (gmax < 1e-15 * (1.0 + cost) || cost < 1e-28 * (double)m)
      break; /* stationary, or an exact fit (noise-free data) */
    /* Nielsen's damping update: λ shrinks only as far as the quadratic
     * model predicts the actual decrease (gain ratio ρ), which stops the
     * zig-zag of undamped Gauss–Newton steps across a curved valley. */
    int accepted = 0;
    while (!accepted) {
      memcpy(A, JtJ, (size_t)(p * p) * sizeof *A);
      for (int a = 0; a < p; a++)
        A[a * p + a] += lambda * fmax(JtJ[a * p + a], 1e-12);
      for (int a = 0; a < p; a++)
        trial[a] = -g[a];
      if (ad_la_lu_factor(A, p, ipiv, NULL) != AD_OK ||
          ad_la_lu_solve(A, p, ipiv, trial, 1) != AD_OK) {
        lambda *= nu;
        nu *= 2.0;
      } else {
        /* predicted decrease of |r|²: −2 gᵀδ − δᵀ JᵀJ δ */
        double pred = 0.0, step = 0.0, size = 0.0;
        for (int a = 0; a < p; a++) {
          double q = 0.0;
          for (int b = 0; b < p; b++)
            q += JtJ[a * p + b] * trial[b];
          pred -= 2.0 * g[a] * trial[a] + trial[a] * q;
        }
        for (int a = 0; a < p; a++) {
          step += trial[a] * trial[a];
          size += theta[a] * theta[a];
          trial[a] += theta[a];
        }
        double c = residuals(pb, trial, rt);
        double rho = pred > 0 ? (cost - c) / pred : -1.0;
        if (c < cost && rho > 0) {
          double gain = cost - c;
          memcpy(theta, trial, (size_t)p * sizeof *theta);
          memcpy(r, rt, m * sizeof *r);
          cost = c;
          double t = 2.0 * rho - 1.0;
          lambda *= fmax(1.0 / 3.0, 1.0 - t * t * t);
          lambda = fmax(lambda, 1e-12);
          nu = 2.0;
          accepted = 1;
          if (gain <= 1e-10 * cost || step <= 1e-20 * size) {
            it++;
            goto converged;
          }
        } else {
          lambda *= nu;
          nu *= 2.0;
        }
      }
      if (lambda > 1e12)
        goto converged; /* no descent left: at a minimum to working precision */
    }
  }
  if (it == max_iter && max_iter > 0)
    st = AD_ERR_NO_CONVERGE;
converged:
  *iterations = it;
done:
  free(r);
  free(rt);
  free(rm);
  free(J);
  free(A);
  free(g);
  free(trial);
  free(ipiv);
  return st;
}
