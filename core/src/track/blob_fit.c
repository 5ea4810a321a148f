/* blob_fit.c — merged blobs split by a model fit (track.h,
 * ad_blob_fit_parts): two or three markers a few pixels apart make one
 * blob, whose intensity-weighted centroid lies between them. Fitted here
 * with as many blurred discs of their known radius on a sloping
 * background, each marker gets its own sub-pixel centre.
 *
 * Where it sits: the tracker's merge stage (tracker_merge.c) calls it
 * for a blob that holds several predicted markers; callers may use it for
 * any such blob (a click on a merged pair).
 *
 * Model, at the centre (x + 0.5, y + 0.5) of every pixel of a box around
 * the parts (level l, 255 − l for dark markers):
 *     I(x, y) = b0 + bu (x − x̄) + bv (y − ȳ) + Σk Ak f(dk; rk, s),
 *     f(d; r, s) = ½ erfc((d − r) / (√2 s)),  dk = |(x, y) − ck|,
 * a disc of radius rk with a Gaussian edge of width s (shared: one lens,
 * one blur) — the radial profile of a disc convolved with a Gaussian,
 * exact far from the centre. Unknowns: the centres ck, amplitudes Ak,
 * the background plane and s; rk are given. Least squares by
 * Levenberg–Marquardt (Gauss–Newton steps on the normal equations, the
 * diagonal damped until the sum of squares drops), analytic Jacobian:
 *     ∂f/∂ck = φ(z) (x − ck) / (√2 s dk),  ∂f/∂s = φ(z) z / s,
 *     z = (dk − rk)/(√2 s), φ(z) = e^(−z²)/√π.
 * Quality: 1 − rms residual / smallest amplitude, clamped to [0, 1].
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/linalg.h"
#include "armdyn/track.h"

#define SQRT2 1.41421356237309504880
#define SQRT_PI 1.77245385090551602730
#define FIT_MAX_PARTS 3
#define FIT_MAX_PAR (3 * FIT_MAX_PARTS + 4)
#define FIT_ITER 40
#define FIT_STEP 0.5  /* px */
#define FIT_REACH 3.0 /* px */

typedef struct {
  const AdImage8 *img;
  int dark, x0, y0, x1, y1; /* box: columns x0 … x1, rows y0 … y1 */
  double xm, ym;            /* box centre (background plane origin) */
  size_t n_parts;
  double r[FIT_MAX_PARTS];
} Fit;

/* Parameters: c_k (u, v, A) for k < n, then b0, bu, bv, s. */
static double model(const Fit *f, const double *p, double x, double y, double *J)
{
  size_t n = f->n_parts;
  double s = p[3 * n + 3];
  double val = p[3 * n] + p[3 * n + 1] * (x - f->xm) + p[3 * n + 2] * (y - f->ym);
  if (J) {
    J[3 * n] = 1.0, J[3 * n + 1] = x - f->xm, J[3 * n + 2] = y - f->ym;
    J[3 * n + 3] = 0.0;
  }
  for (size_t k = 0; k < n; k++) {
    double du = x - p[3 * k], dv = y - p[3 * k + 1], d = hypot(du, dv);
    double z = (d - f->r[k]) / (SQRT2 * s);
    double fk = 0.5 * erfc(z), A = p[3 * k + 2];
    val += A * fk;
    if (J) {
      double phi = exp(-z * z) / SQRT_PI;
      double g = d > 1e-9 ? A * phi / (SQRT2 * s * d) : 0.0;
      J[3 * k] = g * du, J[3 * k + 1] = g * dv, J[3 * k + 2] = fk;
      J[3 * n + 3] += A * phi * z / s;
    }
  }
  return val;
}

static double level_at(const Fit *f, int x, int y)
{
  int l = f->img->pixels[(size_t)y * (size_t)f->img->width + (size_t)x];
  return f->dark ? 255 - l : l;
}

static double sum_sq(const Fit *f, const double *p)
{
  double ss = 0;
  for (int y = f->y0; y <= f->y1; y++)
    for (int x = f->x0; x <= f->x1; x++) {
      double e = level_at(f, x, y) - model(f, p, x + 0.5, y + 0.5, NULL);
      ss += e * e;
    }
  return ss;
}

/* The normal equations JᵀJ, Jᵀe at p. */
static void normal_eq(const Fit *f, const double *p, int np, double *H, double *g)
{
  double J[FIT_MAX_PAR];
  memset(H, 0, (size_t)(np * np) * sizeof *H);
  memset(g, 0, (size_t)np * sizeof *g);
  for (int y = f->y0; y <= f->y1; y++)
    for (int x = f->x0; x <= f->x1; x++) {
      double e = level_at(f, x, y) - model(f, p, x + 0.5, y + 0.5, J);
      for (int i = 0; i < np; i++) {
        g[i] += J[i] * e;
        for (int j = 0; j <= i; j++)
          H[i * np + j] += J[i] * J[j];
      }
    }
  for (int i = 0; i < np; i++)
    for (int j = i + 1; j < np; j++)
      H[i * np + j] = H[j * np + i];
}

/* Levenberg–Marquardt from p (np parameters); a centre moves at most
 * FIT_STEP px per step and FIT_REACH px from its start g, an amplitude
 * stays within [0.02, 2] × amax. Returns the sum of squares. */
static double fit_from(const Fit *f, double *p, int np, const double *g0, double amax)
{
  double trial[FIT_MAX_PAR], H[FIT_MAX_PAR * FIT_MAX_PAR], g[FIT_MAX_PAR], step[FIT_MAX_PAR];
  double ss = sum_sq(f, p), lambda = 1e-2;
  int n = (int)f->n_parts;
  for (int it = 0; it < FIT_ITER; it++) {
    normal_eq(f, p, np, H, g);
    int better = 0;
    for (int tries = 0; tries < 8 && !better; tries++) {
      double A[FIT_MAX_PAR * FIT_MAX_PAR];
      memcpy(A, H, (size_t)(np * np) * sizeof *A);
      memcpy(step, g, (size_t)np * sizeof *step);
      for (int i = 0; i < np; i++)
        A[i * np + i] = H[i * np + i] * (1.0 + lambda) + 1e-9;
      if (ad_la_spd_solve(A, np, step, 1) != AD_OK) {
        lambda *= 10;
        continue;
      }
      for (int i = 0; i < np; i++)
        trial[i] = p[i] + step[i];
      for (int k = 0; k < n; k++) {
        for (int a = 0; a < 2; a++) {
          double *c = &trial[3 * k + a];
          *c = fmin(fmax(*c, p[3 * k + a] - FIT_STEP), p[3 * k + a] + FIT_STEP);
          *c = fmin(fmax(*c, g0[2 * k + a] - FIT_REACH), g0[2 * k + a] + FIT_REACH);
        }
        trial[3 * k + 2] = fmin(fmax(trial[3 * k + 2], 0.02 * amax), 2.0 * amax);
      }
      trial[np - 1] = fmin(fmax(trial[np - 1], 0.25), 3.0);
      double ss2 = sum_sq(f, trial);
      if (ss2 < ss) {
        better = 1;
        double gain = ss - ss2;
        memcpy(p, trial, (size_t)np * sizeof *p);
        ss = ss2;
        lambda = fmax(lambda * 0.3, 1e-7);
        if (gain < 1e-7 * ss + 1e-9)
          it = FIT_ITER;
      } else {
        lambda *= 10;
      }
    }
    if (!better)
      break;
  }
  return ss;
}

AdStatus ad_blob_fit_parts(AdBlobPart *parts, size_t n_parts, double *quality,
                           const AdImage8 *img, AdBlobPolarity polarity, AdError *err)
{
  if (!parts || n_parts < 1 || n_parts > FIT_MAX_PARTS || !img || !img->pixels ||
      img->width <= 0 || img->height <= 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "A blob fit needs an image and 1 … %d parts.", FIT_MAX_PARTS);
  Fit f = {.img = img, .dark = polarity == AD_BLOB_DARK, .n_parts = n_parts};
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY, rmax = 0;
  for (size_t k = 0; k < n_parts; k++) {
    const AdBlobPart *q = &parts[k];
    if (!isfinite(q->u_px) || !isfinite(q->v_px) || !(q->radius_px > 0.3 && q->radius_px <= 20))
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "Blob part %zu has no finite centre or a radius not in (0.3, 20] px.",
                          k + 1);
    u0 = fmin(u0, q->u_px), u1 = fmax(u1, q->u_px);
    v0 = fmin(v0, q->v_px), v1 = fmax(v1, q->v_px);
    rmax = fmax(rmax, q->radius_px);
    f.r[k] = q->radius_px;
  }
  double margin = rmax + 2.5;
  f.x0 = (int)floor(u0 - margin), f.x1 = (int)floor(u1 + margin);
  f.y0 = (int)floor(v0 - margin), f.y1 = (int)floor(v1 + margin);
  f.x0 = f.x0 < 0 ? 0 : f.x0, f.y0 = f.y0 < 0 ? 0 : f.y0;
  f.x1 = f.x1 >= img->width ? img->width - 1 : f.x1;
  f.y1 = f.y1 >= img->height ? img->height - 1 : f.y1;
  int np = (int)(3 * n_parts + 4);
  long npix = (long)(f.x1 - f.x0 + 1) * (f.y1 - f.y0 + 1);
  if (f.x1 < f.x0 || f.y1 < f.y0 || npix < 2L * np)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "The blob to fit lies outside the image.");
  f.xm = 0.5 * (f.x0 + f.x1 + 1), f.ym = 0.5 * (f.y0 + f.y1 + 1);
  /* Start: background from the box's darkest quarter (its edge), each
   * amplitude the level at its centre above it, s = 0.7 px. */
  double lo = 255, hi = 0, mean = 0;
  for (int y = f.y0; y <= f.y1; y++)
    for (int x = f.x0; x <= f.x1; x++) {
      double l = level_at(&f, x, y);
      lo = fmin(lo, l), hi = fmax(hi, l), mean += l;
    }
  mean /= (double)npix;
  double b0 = 0.5 * (lo + mean);
  /* Starts: the guesses; the guesses moved so that their mean is the
   * box's weighted centroid (a prediction off as a whole); that one with
   * their spread grown by half (guesses too close together). The lowest
   * sum of squares wins. */
  double wu = 0, wv = 0, ws = 0, gu = 0, gv = 0;
  for (int y = f.y0; y <= f.y1; y++)
    for (int x = f.x0; x <= f.x1; x++) {
      double w = level_at(&f, x, y) - b0;
      if (w > 0)
        ws += w, wu += w * (x + 0.5), wv += w * (y + 0.5);
    }
  for (size_t k = 0; k < n_parts; k++)
    gu += parts[k].u_px / (double)n_parts, gv += parts[k].v_px / (double)n_parts;
  double best[FIT_MAX_PAR], best_ss = INFINITY;
  for (int start = 0; start < 3; start++) {
    double p[FIT_MAX_PAR] = {0}, gk[2 * FIT_MAX_PARTS];
    for (size_t k = 0; k < n_parts; k++) {
      double du = parts[k].u_px - gu, dv = parts[k].v_px - gv, grow = start == 2 ? 1.5 : 1.0;
      double mu = start == 0 || !(ws > 0) ? gu : wu / ws, mv = start == 0 || !(ws > 0) ? gv : wv / ws;
      gk[2 * k] = mu + grow * du, gk[2 * k + 1] = mv + grow * dv;
      int x = (int)floor(gk[2 * k]), y = (int)floor(gk[2 * k + 1]);
      x = x < f.x0 ? f.x0 : x > f.x1 ? f.x1 : x;
      y = y < f.y0 ? f.y0 : y > f.y1 ? f.y1 : y;
      p[3 * k] = gk[2 * k], p[3 * k + 1] = gk[2 * k + 1];
      p[3 * k + 2] = fmax(level_at(&f, x, y) - b0, 0.3 * (hi - b0)) / (double)n_parts;
    }
    p[3 * n_parts] = b0;
    p[np - 1] = 0.7;
    double ss = fit_from(&f, p, np, gk, hi - b0);
    if (ss < best_ss)
      best_ss = ss, memcpy(best, p, sizeof best);
  }
  double *p = best, ss = best_ss;
  double amin = INFINITY;
  for (size_t k = 0; k < n_parts; k++) {
    parts[k].u_px = p[3 * k], parts[k].v_px = p[3 * k + 1], parts[k].amplitude = p[3 * k + 2];
    amin = fmin(amin, p[3 * k + 2]);
  }
  double rms = sqrt(ss / (double)(npix - np > 1 ? npix - np : 1));
  if (quality)
    *quality = amin > 0 ? fmin(fmax(1.0 - rms / amin, 0.0), 1.0) : 0.0;
  for (int i = 0; i < np; i++)
    if (!isfinite(p[i]))
      return ad_error_set(err, AD_ERR_SINGULAR, "The blob fit did not converge.");
  return AD_OK;
}
