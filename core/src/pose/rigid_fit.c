/* rigid_fit.c — least-squares rotation and translation of a marker set
 * (SVD with the reflection fix; see pose.h and REFERENCE §3).
 *
 * Pipeline position: per segment and frame, between the smoothed (or
 * measured) dynamic markers and the segment's pose in ground.
 */
#include "armdyn/linalg.h"
#include "armdyn/pose.h"
#include "line_spread3.h"

#include <math.h>

/* Weight of marker i: w[i] when given, else its present flag (NULL: 1). */
static double weight(const double *w, const unsigned char *present, size_t i)
{
  return w ? w[i] : present ? (double)present[i] : 1.0;
}

static AdVec3 centroid(const AdVec3 *p, const unsigned char *present, size_t n, int *count)
{
  AdVec3 c = ad_v3(0, 0, 0);
  int k = 0;
  for (size_t i = 0; i < n; i++)
    if (!present || present[i]) {
      c = ad_v3_add(c, p[i]);
      k++;
    }
  *count = k;
  return k > 0 ? ad_v3_scale(c, 1.0 / k) : c;
}

double ad_pose_line_spread(const AdVec3 *p, const unsigned char *present, size_t n)
{
  int k;
  AdVec3 c = centroid(p, present, n, &k);
  if (k < 2)
    return 0.0;
  if (k == 3) { /* the closed form (line_spread3.h), as the segment check uses it */
    AdVec3 q[3];
    int m = 0;
    for (size_t i = 0; i < n && m < 3; i++)
      if (!present || present[i])
        q[m++] = p[i];
    return pose_line_spread3(q[0], q[1], q[2]);
  }
  /* Scatter matrix; its two smallest eigenvalues sum the squared
   * distances from the principal line. */
  double s[9] = {0};
  for (size_t i = 0; i < n; i++) {
    if (present && !present[i])
      continue;
    double r[3] = {p[i].x - c.x, p[i].y - c.y, p[i].z - c.z};
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        s[3 * a + b] += r[a] * r[b];
  }
  /* The two smallest sum to the trace less the largest, which the
   * trigonometric solution of the characteristic cubic gives (Smith 1961;
   * an absolute error of ~1e-16 trace, far below the 2 mm² at stake). */
  double tr = s[0] + s[4] + s[8], q = tr / 3.0;
  double p1 = s[1] * s[1] + s[2] * s[2] + s[5] * s[5];
  double lmax;
  if (p1 <= 0.0) {
    lmax = fmax(s[0], fmax(s[4], s[8]));
  } else {
    double p2 = (s[0] - q) * (s[0] - q) + (s[4] - q) * (s[4] - q) + (s[8] - q) * (s[8] - q) +
                2.0 * p1;
    double pp = sqrt(p2 / 6.0), b[9];
    for (int i = 0; i < 9; i++)
      b[i] = (s[i] - (i % 4 == 0 ? q : 0.0)) / pp;
    double det = b[0] * (b[4] * b[8] - b[5] * b[7]) - b[1] * (b[3] * b[8] - b[5] * b[6]) +
                 b[2] * (b[3] * b[7] - b[4] * b[6]);
    double r = fmax(-1.0, fmin(1.0, det / 2.0));
    lmax = q + 2.0 * pp * cos(acos(r) / 3.0);
  }
  double perp = tr - lmax;
  return perp > 0.0 ? sqrt(perp / k) : 0.0;
}

/* Eigenvector of the largest eigenvalue of the symmetric 4 × 4 n (cyclic
 * Jacobi rotations; n is destroyed). */
static void jacobi4_top(double v_top[4], double n[4][4])
{
  double v[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  double scale = 0.0;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      scale += n[i][j] * n[i][j];
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = 0.0;
    for (int i = 0; i < 4; i++)
      for (int j = i + 1; j < 4; j++)
        off += n[i][j] * n[i][j];
    if (off <= 1e-32 * scale)
      break;
    for (int p = 0; p < 3; p++)
      for (int q = p + 1; q < 4; q++) {
        if (n[p][q] == 0.0)
          continue;
        /* The rotation that zeroes n[p][q]: t = tan θ, the smaller root. */
        double theta = (n[q][q] - n[p][p]) / (2.0 * n[p][q]);
        double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), sn = t * c;
        for (int k = 0; k < 4; k++) { /* columns p, q */
          double a = n[k][p], b = n[k][q];
          n[k][p] = c * a - sn * b;
          n[k][q] = sn * a + c * b;
        }
        for (int k = 0; k < 4; k++) { /* rows p, q */
          double a = n[p][k], b = n[q][k];
          n[p][k] = c * a - sn * b;
          n[q][k] = sn * a + c * b;
        }
        for (int k = 0; k < 4; k++) {
          double a = v[k][p], b = v[k][q];
          v[k][p] = c * a - sn * b;
          v[k][q] = sn * a + c * b;
        }
      }
  }
  int top = 0;
  for (int i = 1; i < 4; i++)
    if (n[i][i] > n[top][top])
      top = i;
  for (int k = 0; k < 4; k++)
    v_top[k] = v[k][top];
}

/* The rotation maximising Σ w bᵀ R a for c = Σ w (b − b̄)(a − ā)ᵀ (row-major):
 * the unit quaternion of the largest eigenvalue of Horn's (1987) 4 × 4
 * matrix, always a proper rotation. */
static AdMat3 horn_rotation(const double c[9])
{
  /* S_xy = Σ a_x b_y = c[3 y + x]. */
  double sxx = c[0], syy = c[4], szz = c[8];
  double sxy = c[3], syx = c[1], sxz = c[6], szx = c[2], syz = c[7], szy = c[5];
  double n[4][4] = {{sxx + syy + szz, syz - szy, szx - sxz, sxy - syx},
                    {syz - szy, sxx - syy - szz, sxy + syx, szx + sxz},
                    {szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy},
                    {sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz}};
  double e[4];
  jacobi4_top(e, n);
  double nn = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]);
  double w = e[0] / nn, x = e[1] / nn, y = e[2] / nn, z = e[3] / nn;
  AdMat3 r;
  r.m[0][0] = w * w + x * x - y * y - z * z;
  r.m[0][1] = 2.0 * (x * y - w * z);
  r.m[0][2] = 2.0 * (x * z + w * y);
  r.m[1][0] = 2.0 * (x * y + w * z);
  r.m[1][1] = w * w - x * x + y * y - z * z;
  r.m[1][2] = 2.0 * (y * z - w * x);
  r.m[2][0] = 2.0 * (x * z - w * y);
  r.m[2][1] = 2.0 * (y * z + w * x);
  r.m[2][2] = w * w - x * x - y * y + z * z;
  return r;
}

static AdStatus fit(AdRigidFit *out, const AdVec3 *ref, const AdVec3 *obs,
                    const unsigned char *present, const double *w, size_t n, double min_spread_m,
                    AdError *err)
{
  AD_ASSERT(out && ref && obs);
  int k = 0;
  double sw = 0.0;
  unsigned char used[AD_POSE_MAX_WEIGHTED];
  for (size_t i = 0; i < n; i++) {
    double wi = weight(w, present, i);
    if (w && i < AD_POSE_MAX_WEIGHTED)
      used[i] = wi > 0.0;
    if (!(wi > 0.0))
      continue;
    if (!ad_v3_isfinite(ref[i]) || !ad_v3_isfinite(obs[i]) || !isfinite(wi))
      return ad_error_set(err, AD_ERR_BAD_INPUT, "marker %zu has a non-finite coordinate", i);
    k++;
    sw += wi;
  }
  if (k < 3)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%d markers present, a rigid fit needs 3", k);
  const unsigned char *sel = w ? used : present;
  double spread_ref = ad_pose_line_spread(ref, sel, n);
  double spread_obs = ad_pose_line_spread(obs, sel, n);
  if (spread_ref < min_spread_m || spread_obs < min_spread_m)
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "markers are collinear (%.2f mm reference, %.2f mm observed from a line, "
                        "at least %.2f mm needed)",
                        spread_ref * 1e3, spread_obs * 1e3, min_spread_m * 1e3);
  AdVec3 ca = ad_v3(0, 0, 0), cb = ad_v3(0, 0, 0);
  for (size_t i = 0; i < n; i++) {
    double wi = weight(w, present, i);
    if (wi > 0.0) {
      ca = ad_v3_add(ca, ad_v3_scale(ref[i], wi));
      cb = ad_v3_add(cb, ad_v3_scale(obs[i], wi));
    }
  }
  ca = ad_v3_scale(ca, 1.0 / sw);
  cb = ad_v3_scale(cb, 1.0 / sw);
  double c[9] = {0};
  for (size_t i = 0; i < n; i++) {
    double wi = weight(w, present, i);
    if (!(wi > 0.0))
      continue;
    double a[3] = {ref[i].x - ca.x, ref[i].y - ca.y, ref[i].z - ca.z};
    double b[3] = {obs[i].x - cb.x, obs[i].y - cb.y, obs[i].z - cb.z};
    for (int r = 0; r < 3; r++)
      for (int s = 0; s < 3; s++)
        c[3 * r + s] += wi * b[r] * a[s];
  }
  if (w) {
    /* The weighted fit (more than 3 markers, every frame): Horn's
     * quaternion, about 10× faster than LAPACK's SVD and the same optimum. */
    out->R = horn_rotation(c);
    goto translation;
  }
  double u[9], sv[3], vt[9];
  if (ad_la_svd(u, sv, vt, c, 3, 3) != AD_OK)
    return ad_error_set(err, AD_ERR_NO_CONVERGE, "the SVD of the marker cross-covariance failed");
  /* det(U Vᵀ) = det U · det Vᵀ, each ±1. */
  double du = u[0] * (u[4] * u[8] - u[5] * u[7]) - u[1] * (u[3] * u[8] - u[5] * u[6]) +
              u[2] * (u[3] * u[7] - u[4] * u[6]);
  double dv = vt[0] * (vt[4] * vt[8] - vt[5] * vt[7]) - vt[1] * (vt[3] * vt[8] - vt[5] * vt[6]) +
              vt[2] * (vt[3] * vt[7] - vt[4] * vt[6]);
  double dd[3] = {1.0, 1.0, du * dv < 0.0 ? -1.0 : 1.0};
  for (int r = 0; r < 3; r++)
    for (int s = 0; s < 3; s++) {
      double v = 0.0;
      for (int q = 0; q < 3; q++)
        v += u[3 * r + q] * dd[q] * vt[3 * q + s];
      out->R.m[r][s] = v;
    }
translation:
  out->d = ad_v3_sub(cb, ad_m3_mul_v(out->R, ca));
  double ss = 0.0;
  for (size_t i = 0; i < n; i++) {
    double wi = weight(w, present, i);
    if (!(wi > 0.0))
      continue;
    AdVec3 e = ad_v3_sub(ad_v3_add(ad_m3_mul_v(out->R, ref[i]), out->d), obs[i]);
    ss += wi * ad_v3_dot(e, e);
  }
  out->rms_m = sqrt(ss / sw);
  out->n_used = k;
  return AD_OK;
}

AdStatus ad_pose_rigid_fit(AdRigidFit *out, const AdVec3 *ref, const AdVec3 *obs,
                           const unsigned char *present, size_t n, double min_spread_m,
                           AdError *err)
{
  return fit(out, ref, obs, present, NULL, n, min_spread_m, err);
}

AdStatus ad_pose_rigid_fit_weighted(AdRigidFit *out, const AdVec3 *ref, const AdVec3 *obs,
                                    const double *w, size_t n, double min_spread_m, AdError *err)
{
  AD_ASSERT(w);
  if (n > AD_POSE_MAX_WEIGHTED)
    return ad_error_set(err, AD_ERR_RANGE, "%zu markers, a weighted fit takes at most %d", n,
                        AD_POSE_MAX_WEIGHTED);
  return fit(out, ref, obs, NULL, w, n, min_spread_m, err);
}
