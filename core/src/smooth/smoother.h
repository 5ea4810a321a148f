/* smoother.h — private: the AdSmoother workspace shared by the smoothing
 * files (spline.c, butterworth.c, smooth.c). Not installed. */
#ifndef ARMDYN_SMOOTHER_H
#define ARMDYN_SMOOTHER_H

#include <stddef.h>

#include "armdyn/smooth.h"

/* C11 without XSI has no M_PI. */
#define SM_PI 3.14159265358979323846
#define SM_SQRT2 1.41421356237309504880

struct AdSmoother {
  size_t n_max; /* largest signal length the buffers hold */
  /* spline.c: knot intervals, the band of R + αQᵀQ (then its Cholesky
   * factor), the band of QᵀQ, the band of the inverse, the right side. */
  double *h;   /* n_max, s */
  double *ab;  /* 3·n_max, band storage of linalg.h */
  double *qq;  /* 3·n_max, same layout */
  double *sb;  /* 3·n_max, band of (R + αQᵀQ)⁻¹ */
  double *rhs; /* n_max */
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

#endif
