/* dlt_calibrate.c — solving a camera's DLT parameters from control points
 * (REFERENCE §1): the geometry check, the linear solution (Hartley-
 * normalised homogeneous SVD, or plain least squares with L12 = 1), the
 * Levenberg–Marquardt refinement of the lens-distortion terms (its
 * iterations are dlt_refine.c) and the per-point residuals. First stage of
 * the measuring chain (see dlt.h).
 *
 * Everything non-linear runs in normalised coordinates (control points
 * centred and scaled to RMS distance √3, image points to √2), where the
 * parameters are of order one; the result is mapped back to pixels and
 * metres. The normalisation is an isotropic scaling plus a translation,
 * so the principal point, hence the distortion model, maps exactly.
 */
#include "armdyn/dlt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/linalg.h"
#include "dlt_refine.h"

AdDltOptions ad_dlt_default_options(void)
{
  AdDltOptions o = {.method = AD_DLT_NORMALISED, .n_radial = 0, .decentring = 0,
                    .max_iterations = 100, .centre_follows_L = 0, .planarity_limit = 0.01,
                    .mismatch_limit = 0.25};
  return o;
}

AdStatus ad_dlt_check_geometry(const AdVec3 *X, size_t n, double planarity_limit, AdError *err)
{
  if (n < 6)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%zu control points: the DLT needs at least 6, not coplanar", n);
  AdVec3 c = ad_v3(0, 0, 0);
  for (size_t i = 0; i < n; i++) {
    if (!ad_v3_isfinite(X[i]))
      return ad_error_set(err, AD_ERR_BAD_INPUT, "control point %zu has a non-finite coordinate",
                          i + 1);
    c = ad_v3_add(c, X[i]);
  }
  c = ad_v3_scale(c, 1.0 / (double)n);
  double *a = malloc(n * 3 * sizeof *a);
  if (!a)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  for (size_t i = 0; i < n; i++) {
    AdVec3 d = ad_v3_sub(X[i], c);
    a[3 * i] = d.x;
    a[3 * i + 1] = d.y;
    a[3 * i + 2] = d.z;
  }
  double s[3];
  AdStatus st = ad_la_svd(NULL, s, NULL, a, (int)n, 3);
  free(a);
  if (st != AD_OK)
    return ad_error_set(err, st, "SVD of the control points failed");
  /* s_k / √n is the RMS spread of the cloud along its k-th principal axis. */
  double rn = sqrt((double)n);
  if (!(s[0] > 0.0))
    return ad_error_set(err, AD_ERR_DEGENERATE, "all %zu control points are at the same place", n);
  if (s[1] < planarity_limit * s[0])
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "the control points are collinear (RMS %.1f mm off their line, %.0f mm "
                        "along it): the DLT needs points spread in 3D",
                        1e3 * hypot(s[1], s[2]) / rn, 1e3 * s[0] / rn);
  if (s[2] < planarity_limit * s[0])
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "the control points are coplanar (RMS %.1f mm off their plane, %.0f mm "
                        "in it): the DLT needs points in depth too",
                        1e3 * s[2] / rn, 1e3 * hypot(s[0], s[1]) / rn);
  return AD_OK;
}

/* Isotropic normalisation of the 3D and 2D points. */
typedef struct {
  AdVec3 c3;      /* centroid of the control points, m */
  double s3;      /* 1/m: scale to RMS distance √3 */
  double cu, cv;  /* centroid of the image points, px */
  double s2;      /* 1/px: scale to RMS distance √2 */
} Norm;

static void make_norm(Norm *nm, const AdVec3 *X, const double *uv, size_t n)
{
  AdVec3 c = ad_v3(0, 0, 0);
  double cu = 0, cv = 0;
  for (size_t i = 0; i < n; i++) {
    c = ad_v3_add(c, X[i]);
    cu += uv[2 * i];
    cv += uv[2 * i + 1];
  }
  c = ad_v3_scale(c, 1.0 / (double)n);
  cu /= (double)n;
  cv /= (double)n;
  double d3 = 0, d2 = 0;
  for (size_t i = 0; i < n; i++) {
    AdVec3 d = ad_v3_sub(X[i], c);
    d3 += ad_v3_dot(d, d);
    d2 += (uv[2 * i] - cu) * (uv[2 * i] - cu) + (uv[2 * i + 1] - cv) * (uv[2 * i + 1] - cv);
  }
  nm->c3 = c;
  nm->s3 = d3 > 0 ? sqrt(3.0 * (double)n / d3) : 1.0;
  nm->cu = cu;
  nm->cv = cv;
  nm->s2 = d2 > 0 ? sqrt(2.0 * (double)n / d2) : 1.0;
}

/* The two rows of a control point in the homogeneous DLT system
 * (REFERENCE §1): [X Y Z 1 0 0 0 0 −uX −uY −uZ −u] and
 * [0 0 0 0 X Y Z 1 −vX −vY −vZ −v], times the 12-vector of L1..L11, L12. */
static void dlt_row_pair(double r1[12], double r2[12], AdVec3 p, double u, double v)
{
  const double h[4] = {p.x, p.y, p.z, 1.0};
  for (int k = 0; k < 4; k++) {
    r1[k] = h[k];
    r1[4 + k] = 0.0;
    r1[8 + k] = -u * h[k];
    r2[k] = 0.0;
    r2[4 + k] = h[k];
    r2[8 + k] = -v * h[k];
  }
}

/* Homogeneous normalised DLT: the 3×4 matrix pn (row-major) in normalised
 * coordinates, the last right-singular vector of the 2n×12 system, and
 * s[10]/s[0], how well the 11 dimensions of the solution are determined. */
static AdStatus solve_normalised(double pn[12], double *rank_ratio, const Norm *nm,
                                 const AdVec3 *X, const double *uv, size_t n)
{
  size_t rows = 2 * n;
  double *a = malloc(rows * 12 * sizeof *a);
  double *vt = malloc(12 * 12 * sizeof *vt);
  double *s = malloc(12 * sizeof *s);
  AdStatus st = AD_ERR_NOMEM;
  if (a && vt && s) {
    for (size_t i = 0; i < n; i++) {
      AdVec3 p = ad_v3_scale(ad_v3_sub(X[i], nm->c3), nm->s3);
      double u = nm->s2 * (uv[2 * i] - nm->cu), v = nm->s2 * (uv[2 * i + 1] - nm->cv);
      dlt_row_pair(a + 2 * i * 12, a + (2 * i + 1) * 12, p, u, v);
    }
    st = ad_la_svd(NULL, s, vt, a, (int)rows, 12);
    if (st == AD_OK) {
      memcpy(pn, vt + 11 * 12, 12 * sizeof *pn);
      *rank_ratio = s[0] > 0 ? s[10] / s[0] : 0.0;
    }
  }
  free(a);
  free(vt);
  free(s);
  return st;
}

/* Plain least squares with L12 = 1 on raw coordinates (what vailá and most
 * published DLT tables do): 2n×11, dgelsd. */
static AdStatus solve_plain(double L[11], const AdVec3 *X, const double *uv, size_t n)
{
  size_t rows = 2 * n;
  double *a = malloc(rows * 11 * sizeof *a);
  double *b = malloc(rows * sizeof *b);
  AdStatus st = AD_ERR_NOMEM;
  if (a && b) {
    for (size_t i = 0; i < n; i++) {
      /* L12 = 1: the 12th column, −u (−v), moves to the right-hand side. */
      double u = uv[2 * i], v = uv[2 * i + 1], r1[12], r2[12];
      dlt_row_pair(r1, r2, X[i], u, v);
      memcpy(a + 2 * i * 11, r1, 11 * sizeof *a);
      memcpy(a + (2 * i + 1) * 11, r2, 11 * sizeof *a);
      b[2 * i] = u;
      b[2 * i + 1] = v;
    }
    int rank = 0;
    st = ad_la_lstsq(a, (int)rows, 11, b, 1, 1e-13, &rank);
    if (st == AD_OK && rank < 11)
      st = AD_ERR_SINGULAR;
    if (st == AD_OK)
      memcpy(L, b, 11 * sizeof *L);
  }
  free(a);
  free(b);
  return st;
}

/* Pixel/metre parameters from the normalised 3×4 matrix: P = T2⁻¹ Pn T3,
 * scaled so that P[2][3] = 1. Returns -1 when P[2][3] vanishes (the lab
 * origin in the principal plane of the camera). */
static int denormalise(double L[11], const double pn[12], const Norm *nm)
{
  double p[12];
  /* Pn T3, T3 = [s3 I, −s3 c3; 0 1] */
  double c[3] = {nm->c3.x, nm->c3.y, nm->c3.z};
  for (int r = 0; r < 3; r++) {
    const double *q = pn + 4 * r;
    double t = q[3];
    for (int k = 0; k < 3; k++) {
      p[4 * r + k] = nm->s3 * q[k];
      t -= nm->s3 * q[k] * c[k];
    }
    p[4 * r + 3] = t;
  }
  /* T2⁻¹ (Pn T3), T2⁻¹ = [I/s2, (cu, cv); 0 1] */
  for (int k = 0; k < 4; k++) {
    p[k] = p[k] / nm->s2 + nm->cu * p[8 + k];
    p[4 + k] = p[4 + k] / nm->s2 + nm->cv * p[8 + k];
  }
  double w = p[11];
  double scale = fabs(p[8]) + fabs(p[9]) + fabs(p[10]);
  if (!(fabs(w) > 1e-12 * scale) || !isfinite(w))
    return -1;
  for (int k = 0; k < 11; k++)
    L[k] = p[k] / w;
  return 0;
}

/* Normalised-space 3×4 matrix of a pixel-space camera: Pn = T2 P T3⁻¹. */
static void normalise_camera(double pn[12], const double L[11], const Norm *nm)
{
  double p[12];
  memcpy(p, L, 11 * sizeof *p);
  p[11] = 1.0;
  double c[3] = {nm->c3.x, nm->c3.y, nm->c3.z};
  double q[12];
  /* P T3⁻¹, T3⁻¹ = [I/s3, c3; 0 1] */
  for (int r = 0; r < 3; r++) {
    double t = p[4 * r + 3];
    for (int k = 0; k < 3; k++) {
      q[4 * r + k] = p[4 * r + k] / nm->s3;
      t += p[4 * r + k] * c[k];
    }
    q[4 * r + 3] = t;
  }
  for (int k = 0; k < 4; k++) {
    pn[k] = nm->s2 * (q[k] - nm->cu * q[8 + k]);
    pn[4 + k] = nm->s2 * (q[4 + k] - nm->cv * q[8 + k]);
    pn[8 + k] = q[8 + k];
  }
}

AdStatus ad_dlt_calibrate(AdDltCamera *cam, AdDltReport *report, double *residual_px,
                          const AdVec3 *X, const double *uv, size_t n,
                          const AdDltOptions *options, AdError *err)
{
  ad_error_clear(err);
  AdDltOptions opt = options ? *options : ad_dlt_default_options();
  if (opt.n_radial < 0 || opt.n_radial > 3 || opt.max_iterations < 0 ||
      !(opt.planarity_limit >= 0.0) || !(opt.mismatch_limit >= 0.0))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "invalid calibration options");
  AdStatus st = ad_dlt_check_geometry(X, n, opt.planarity_limit, err);
  if (st != AD_OK)
    return st;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(uv[2 * i]) || !isfinite(uv[2 * i + 1]))
      return ad_error_set(err, AD_ERR_BAD_INPUT, "image point %zu is not a finite pixel", i + 1);
  int n_params = 11 + opt.n_radial + (opt.decentring ? 2 : 0);
  if (2 * n <= (size_t)n_params)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%zu control points are too few for %d parameters (11 DLT + %d "
                        "distortion terms): at least %d are needed",
                        n, n_params, n_params - 11, n_params / 2 + 1);

  Norm nm;
  make_norm(&nm, X, uv, n);
  double pn[12], rank_ratio = 0.0;
  st = solve_normalised(pn, &rank_ratio, &nm, X, uv, n);
  if (st != AD_OK)
    return ad_error_set(err, st, "the linear DLT system could not be solved (%s)",
                        ad_status_str(st));
  if (!(rank_ratio > 1e-10))
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "the image points do not determine the camera (the linear system is "
                        "rank deficient): are the clicks in the right order?");
  AdDltCamera c;
  memset(&c, 0, sizeof c);
  if (opt.method == AD_DLT_PLAIN) {
    st = solve_plain(c.L, X, uv, n);
    if (st != AD_OK)
      return ad_error_set(err, AD_ERR_DEGENERATE,
                          "the plain least-squares DLT is rank deficient (%s)", ad_status_str(st));
  } else if (denormalise(c.L, pn, &nm) != 0) {
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "the lab origin lies in the camera's principal plane: L1..L11 cannot be "
                        "scaled to L12 = 1; move the origin of the cube coordinates");
  }

  int iterations = 0;
  if (n_params > 11) {
    double *xn = malloc(n * 3 * sizeof *xn);
    double *un = malloc(n * 2 * sizeof *un);
    if (!xn || !un) {
      free(xn);
      free(un);
      return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
      AdVec3 p = ad_v3_scale(ad_v3_sub(X[i], nm.c3), nm.s3);
      xn[3 * i] = p.x;
      xn[3 * i + 1] = p.y;
      xn[3 * i + 2] = p.z;
      un[2 * i] = nm.s2 * (uv[2 * i] - nm.cu);
      un[2 * i + 1] = nm.s2 * (uv[2 * i + 1] - nm.cv);
    }
    /* The distortion centre: the linear solution's principal point. */
    double u0, v0;
    ad_dlt_principal_point(&c, &u0, &v0);
    AdDltProblem pb = {xn, un, n, opt.n_radial, opt.decentring ? 1 : 0, n_params,
                       {nm.s2 * (u0 - nm.cu), nm.s2 * (v0 - nm.cv)}, opt.centre_follows_L ? 1 : 0};
    double theta[16] = {0};
    double q[12];
    normalise_camera(q, c.L, &nm);
    for (int k = 0; k < 11; k++)
      theta[k] = q[k] / q[11];
    st = ad_dlt_refine(&pb, theta, opt.max_iterations, &iterations);
    if (st == AD_OK) {
      AdDltCamera cn;
      ad_dlt_unpack(&pb, theta, &cn);
      double full[12];
      memcpy(full, cn.L, 11 * sizeof *full);
      full[11] = 1.0;
      if (denormalise(c.L, full, &nm) != 0)
        st = AD_ERR_DEGENERATE;
      double s2 = nm.s2;
      c.dist[0] = cn.dist[0] * s2 * s2;
      c.dist[1] = cn.dist[1] * pow(s2, 4);
      c.dist[2] = cn.dist[2] * pow(s2, 6);
      c.dist[3] = cn.dist[3] * s2;
      c.dist[4] = cn.dist[4] * s2;
      c.has_centre = !pb.follow;
      c.centre_px[0] = pb.follow ? 0.0 : u0;
      c.centre_px[1] = pb.follow ? 0.0 : v0;
    }
    free(xn);
    free(un);
    if (st != AD_OK)
      return ad_error_set(err, st,
                          "the lens-distortion refinement did not converge in %d iterations (%s)",
                          iterations, ad_status_str(st));
  }

  /* Residuals: distance between the observed pixel and the full projection. */
  double sum = 0.0, worst = 0.0;
  for (size_t i = 0; i < n; i++) {
    double pu, pv, d;
    if (ad_dlt_project(&c, X[i], &pu, &pv) == 0) {
      d = hypot(pu - uv[2 * i], pv - uv[2 * i + 1]);
    } else {
      /* Fall back to the corrected-space residual the fit minimised. */
      double cu, cv;
      if (ad_dlt_project_linear(&c, X[i], &pu, &pv) != 0)
        return ad_error_set(err, AD_ERR_DEGENERATE,
                            "control point %zu lies in the camera's principal plane", i + 1);
      ad_dlt_correct(&c, uv[2 * i], uv[2 * i + 1], &cu, &cv);
      d = hypot(pu - cu, pv - cv);
    }
    if (residual_px)
      residual_px[i] = d;
    sum += d * d;
    worst = fmax(worst, d);
  }
  /* Clicks that belong to other ids: the fit is no camera. A real view's
   * RMS residual is a few px at most (vailá's 8 cameras: ≤ 3.3 % of the
   * points' spread); every click one id late gives 8× the spread, one
   * swapped pair of 26 more than the spread. */
  double rms = sqrt(sum / (double)n), spread = sqrt(2.0) / nm.s2;
  if (opt.mismatch_limit > 0.0 && rms > opt.mismatch_limit * spread)
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "the image points do not fit a view of these control points (RMS "
                        "residual %.0f px, %.0f %% of the %.0f px spread of the points): are the "
                        "clicks in the order of the control points?",
                        rms, 100.0 * rms / spread, spread);
  if (report) {
    report->n_points = n;
    report->n_params = (size_t)n_params;
    report->rms_px = rms;
    report->max_px = worst;
    report->iterations = iterations;
    report->rank_ratio = rank_ratio;
  }
  *cam = c;
  return AD_OK;
}
