/* smoother.h — private: the AdSmoother workspace shared by the smoothing
 * files (spline.c, spline_bspline.c, butterworth.c, smooth.c), and the
 * order-generic spline entry points they share. Not installed. */
#ifndef ARMDYN_SMOOTHER_H
#define ARMDYN_SMOOTHER_H

#include <stddef.h>

#include "armdyn/smooth.h"

/* C11 without XSI has no M_PI. */
#define SM_PI 3.14159265358979323846
#define SM_SQRT2 1.41421356237309504880

/* Largest B-spline degree held (2M − 1 for M = 3) and band width + 1. */
#define SM_MAX_DEGREE 5
#define SM_BW (SM_MAX_DEGREE + 1)

struct AdSmoother {
  size_t n_max; /* largest signal length the buffers hold */
  /* spline.c (Reinsch): knot intervals, the band of R + αQᵀQ (then its
   * Cholesky factor), the band of QᵀQ, the band of the inverse, the right
   * side. Band layout of linalg.h, 3 entries per row. */
  double *h;   /* n_max, s */
  double *ab;  /* 3·n_max */
  double *qq;  /* 3·n_max */
  double *sb;  /* 3·n_max */
  double *rhs; /* n_max */
  /* spline_bspline.c: one assembled B-spline problem, α-independent parts
   * kept so GCV can re-solve cheaply. Time is scaled to u = (t − t0)/T. */
  int bs_m;          /* half-order M of the assembled problem */
  size_t bs_n;       /* data points */
  size_t bs_nb;      /* basis functions, n + 2M − 2 */
  double bs_t0, bs_T;/* s: origin and unit of u */
  double *bs_tau;    /* n_max + 2·SM_MAX_DEGREE knots (u) */
  size_t *bs_span;   /* n_max: knot span of each data point */
  double *bs_val;    /* n_max × SM_BW: nonzero basis values at each data point */
  double *bs_btb;    /* (n_max + 4) × SM_BW band of BᵀB */
  double *bs_om;     /* (n_max + 4) × SM_BW band of the roughness matrix Ω (in u) */
  double *bs_fac;    /* (n_max + 4) × SM_BW band of BᵀB + αΩ, then its factor */
  double *bs_inv;    /* (n_max + 4) × SM_BW band of the inverse */
  double *bs_bty;    /* n_max + 4: Bᵀy */
  double *bs_coef;   /* n_max + 4: coefficients of the last fit */
  /* smooth.c: one run's knots, data, fit and second derivatives. */
  double *t;   /* n_max, s */
  double *y;   /* n_max */
  double *g;   /* n_max */
  double *gam; /* n_max */
  double *fill; /* n_max: a run with its short gaps interpolated */
  /* butterworth.c: padded signal and the two passes. */
  double *pad_a; /* 3·n_max */
  double *pad_b; /* 3·n_max */
};

/* Band of S = B⁻¹ (|i − j| ≤ kd, same layout as the factor) from the band
 * Cholesky factor lb of the m×m matrix B (spline.c). */
void sm_band_inverse(double *sb, const double *lb, size_t m, int kd);

/* B-spline form in two steps: assemble the α-independent parts for data
 * (t, y), then solve for one α (g: fitted values, trace: tr(I − A) or
 * NULL). spline_bspline.c. */
void sm_bspline_assemble(AdSmoother *w, int m, size_t n, const double *t, const double *y);
AdStatus sm_bspline_solve(AdSmoother *w, double alpha, double *g, double *trace);

/* Order-generic fit used by smooth.c: m = 2 Reinsch (w->g, w->gam), m = 3
 * B-spline (w->g and the coefficients). GCV picks α between cut-offs
 * fc_min_hz and fc_max_hz. Evaluation at any x of the run. spline.c. */
AdStatus sm_fit(AdSmoother *w, int m, size_t n, const double *t, const double *y, double alpha,
                double *trace);
AdStatus sm_fit_gcv(AdSmoother *w, int m, size_t n, const double *t, const double *y,
                    double fc_min_hz, double fc_max_hz, double *alpha, double *trace);
void sm_eval(const AdSmoother *w, int m, size_t n, const double *t, double x, double *v,
             double *d, double *dd);

#endif
