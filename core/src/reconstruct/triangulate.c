/* triangulate.c — one 3D point from ≥ 2 calibrated views (REFERENCE §1):
 * per camera the two DLT rows (L1 − u L9) X + (L2 − u L10) Y + (L3 − u L11) Z
 * = u − L4 (and the v row) are stacked and solved by least squares,
 * optionally reweighted by 1/R so the residuals are pixels. The 3×3
 * normal equations are solved in closed form: this runs for every marker
 * of every frame, and with ≥ 2 well-separated cameras they are well
 * conditioned (checked, parallel rays are refused). Each camera's normal
 * equations are formed once; a reweighting pass only scales them, and the
 * reprojection residual is computed only when asked for (issue 9: 1.5 →
 * 0.6 ms for the 5400 points of a 10 s trial). */
#include "armdyn/reconstruct.h"

#include <math.h>

AdReconOptions ad_recon_default_options(void)
{
  AdReconOptions o = {1, 5};
  return o;
}

/* Solves the symmetric 3×3 system n x = b by the adjugate; -1 when n is
 * (nearly) singular relative to its size. */
static int solve3(double x[3], const double n[6], const double b[3])
{
  /* n = [a d e; d b f; e f c] stored as a, b, c, d, e, f */
  double a = n[0], bb = n[1], c = n[2], d = n[3], e = n[4], f = n[5];
  double A = bb * c - f * f, B = a * c - e * e, C = a * bb - d * d;
  double D = e * f - d * c, E = d * f - bb * e, F = d * e - a * f;
  double det = a * A + d * D + e * E;
  double t = (a + bb + c) / 3.0;
  if (!(fabs(det) > 1e-12 * t * t * t) || !isfinite(det))
    return -1;
  double id = 1.0 / det;
  x[0] = (A * b[0] + D * b[1] + E * b[2]) * id;
  x[1] = (D * b[0] + B * b[1] + F * b[2]) * id;
  x[2] = (E * b[0] + F * b[1] + C * b[2]) * id;
  return 0;
}

AdStatus ad_recon_point(AdVec3 *X, double *residual_px, int *n_views, const AdDltCamera *cams,
                        size_t n_cams, const double *uv, const AdReconOptions *options)
{
  AdReconOptions opt = options ? *options : ad_recon_default_options();
  const AdVec3 gap = ad_v3(NAN, NAN, NAN);
  *X = gap;
  if (residual_px)
    *residual_px = NAN;
  int seen = 0;
  for (size_t j = 0; j < n_cams; j++)
    if (isfinite(uv[2 * j]) && isfinite(uv[2 * j + 1]))
      seen++;
  if (n_views)
    *n_views = seen;
  if (seen < 2)
    return AD_OK;

  /* Corrected pixels of the cameras that see the point; at most 64 are
   * used (more cameras than any lab has). Each camera's two rows give its
   * own normal equations once (nc: a, b, c, d, e, f of solve3; bc: right
   * side); a reweighting pass only scales them by 1/R² (the rows scaled by
   * 1/R are residuals in pixels), so the passes cost a few operations. */
  enum { MAX_CAMS = 64 };
  double cu[MAX_CAMS], cv[MAX_CAMS], nc[MAX_CAMS][6], bc[MAX_CAMS][3];
  size_t idx[MAX_CAMS];
  size_t m = 0;
  for (size_t j = 0; j < n_cams && m < MAX_CAMS; j++) {
    if (!(isfinite(uv[2 * j]) && isfinite(uv[2 * j + 1])))
      continue;
    if (ad_dlt_has_distortion(&cams[j])) {
      ad_dlt_correct(&cams[j], uv[2 * j], uv[2 * j + 1], &cu[m], &cv[m]);
    } else {
      cu[m] = uv[2 * j];
      cv[m] = uv[2 * j + 1];
    }
    const double *L = cams[j].L;
    double rows[2][4] = {
      {L[0] - cu[m] * L[8], L[1] - cu[m] * L[9], L[2] - cu[m] * L[10], cu[m] - L[3]},
      {L[4] - cv[m] * L[8], L[5] - cv[m] * L[9], L[6] - cv[m] * L[10], cv[m] - L[7]},
    };
    double *n6 = nc[m], *b3 = bc[m];
    for (int i = 0; i < 6; i++)
      n6[i] = 0.0;
    b3[0] = b3[1] = b3[2] = 0.0;
    for (int r = 0; r < 2; r++) {
      double a0 = rows[r][0], a1 = rows[r][1], a2 = rows[r][2], y = rows[r][3];
      n6[0] += a0 * a0;
      n6[1] += a1 * a1;
      n6[2] += a2 * a2;
      n6[3] += a0 * a1;
      n6[4] += a0 * a2;
      n6[5] += a1 * a2;
      b3[0] += a0 * y;
      b3[1] += a1 * y;
      b3[2] += a2 * y;
    }
    idx[m++] = j;
  }

  double x[3] = {0, 0, 0};
  int passes = opt.reweight ? 1 + (opt.max_iterations > 0 ? opt.max_iterations : 0) : 1;
  for (int pass = 0; pass < passes; pass++) {
    double nrm[6] = {0}, rhs[3] = {0};
    for (size_t k = 0; k < m; k++) {
      double w2 = 1.0;
      if (pass > 0) {
        const double *L = cams[idx[k]].L;
        double R = L[8] * x[0] + L[9] * x[1] + L[10] * x[2] + 1.0;
        w2 = fabs(R) > 1e-12 ? 1.0 / (R * R) : 1.0;
      }
      for (int i = 0; i < 6; i++)
        nrm[i] += w2 * nc[k][i];
      for (int i = 0; i < 3; i++)
        rhs[i] += w2 * bc[k][i];
    }
    double nx[3];
    if (solve3(nx, nrm, rhs) != 0)
      return AD_ERR_DEGENERATE;
    double change = fabs(nx[0] - x[0]) + fabs(nx[1] - x[1]) + fabs(nx[2] - x[2]);
    x[0] = nx[0];
    x[1] = nx[1];
    x[2] = nx[2];
    /* Each pass shrinks the change by about the ratio of the residuals to
     * the depth (≤ 1e-4 here: 0.3 mm, 1e-8 m, 1e-13 m for 0.5 px noise), so
     * after a change below 1 nm the point is within ~1e-13 m. */
    if (pass > 0 && change < 1e-9 * (1.0 + fabs(x[0]) + fabs(x[1]) + fabs(x[2])))
      break;
  }
  AdVec3 p = ad_v3(x[0], x[1], x[2]);
  if (!ad_v3_isfinite(p))
    return AD_ERR_DEGENERATE;
  double s = 0.0;
  for (size_t k = 0; k < m; k++) {
    double pu, pv;
    if (!residual_px) { /* only the check of ad_dlt_project_linear */
      const double *L = cams[idx[k]].L;
      if (!(fabs(L[8] * p.x + L[9] * p.y + L[10] * p.z + 1.0) > 1e-300))
        return AD_ERR_DEGENERATE;
      continue;
    }
    if (ad_dlt_project_linear(&cams[idx[k]], p, &pu, &pv) != 0)
      return AD_ERR_DEGENERATE; /* X stays NaN, as documented */
    s += (pu - cu[k]) * (pu - cu[k]) + (pv - cv[k]) * (pv - cv[k]);
  }
  *X = p;
  if (residual_px)
    *residual_px = sqrt(s / (double)m);
  return AD_OK;
}
