/* kin_lsq.h — private: the small least-squares kernels of the consistent
 * kinematics (consistent.c) over the 27 × 7 marker Jacobian of chain.c: JᵀJ
 * and its weighted form JᵀWJ segment by segment, Jᵀx, and the 7 × 7
 * Cholesky factor and solve. Static inline with fixed trip counts so that
 * the compiler unrolls them where they are used (the per-frame fit and
 * projections, twice per frame). Not installed.
 */
#ifndef ARMDYN_KIN_LSQ_H
#define ARMDYN_KIN_LSQ_H

#include "kin_internal.h"

#include <math.h>
#include <string.h>

/* Fully unrolls the loop that follows (fixed small trip counts). */
#if defined(__GNUC__)
#define KIN_UNROLL _Pragma("GCC unroll 32")
#else
#define KIN_UNROLL
#endif

/* Cholesky of the 7×7 symmetric a (lower triangle used) in place, the
 * diagonal holding the reciprocals of L's; 0 if not positive definite. */
static inline int chol7(double a[KIN_NV * KIN_NV])
{
  KIN_UNROLL
  for (int j = 0; j < KIN_NV; j++) {
    double d = a[j * KIN_NV + j];
    KIN_UNROLL
    for (int k = 0; k < j; k++)
      d -= a[j * KIN_NV + k] * a[j * KIN_NV + k];
    if (!(d > 0.0))
      return 0;
    double inv = 1.0 / sqrt(d);
    a[j * KIN_NV + j] = inv;
    KIN_UNROLL
    for (int i = j + 1; i < KIN_NV; i++) {
      double s = a[i * KIN_NV + j];
      KIN_UNROLL
      for (int k = 0; k < j; k++)
        s -= a[i * KIN_NV + k] * a[j * KIN_NV + k];
      a[i * KIN_NV + j] = s * inv;
    }
  }
  return 1;
}

/* L Lᵀ x = b for b whose first `first` entries are +0 (a unit column, say):
 * the forward pass starts there (its products with those zeros, ±0, would
 * leave every sum as it is, so the same bits as from 0). */
static inline void chol7_solve_from(const double l[KIN_NV * KIN_NV], double b[KIN_NV], int first)
{
  KIN_UNROLL
  for (int i = first; i < KIN_NV; i++) {
    double s = b[i];
    KIN_UNROLL
    for (int k = first; k < i; k++)
      s -= l[i * KIN_NV + k] * b[k];
    b[i] = s * l[i * KIN_NV + i];
  }
  KIN_UNROLL
  for (int i = KIN_NV - 1; i >= 0; i--) {
    double s = b[i];
    KIN_UNROLL
    for (int k = i + 1; k < KIN_NV; k++)
      s -= l[k * KIN_NV + i] * b[k];
    b[i] = s * l[i * KIN_NV + i];
  }
}

static inline void chol7_solve(const double l[KIN_NV * KIN_NV], double b[KIN_NV])
{
  chol7_solve_from(l, b, 0);
}

/* The 3 markers of one segment into Jᵀ x: columns j < nc (the Jacobian's
 * stored zeros — a marker does not move with the coordinates distal to its
 * segment, nor row c with the shoulder's column c — left out: a product
 * with an exact zero is ±0, and adding ±0 to a sum that starts at +0 leaves
 * its bits as they are, so the sums are the same to the bit). */
static inline void jt_mul_block(double *restrict acc, const double *restrict jac,
                                const AdVec3 *restrict x, int nc)
{
  for (int i = 0; i < 3; i++) {
    const double *row = jac + 3 * i * KIN_NV;
    double xv[3] = {x[i].x, x[i].y, x[i].z};
    KIN_UNROLL
    for (int r = 0; r < 3; r++)
      KIN_UNROLL
      for (int j = 0; j < nc; j++)
        if (j != r)
          acc[j] += row[r * KIN_NV + j] * xv[r];
  }
}

/* Jᵀ x for the 27 × 7 Jacobian and 9 marker vectors x, segment by
 * segment as jtj (always inlined: the result stays in registers). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void jt_mul(double out[KIN_NV], const double *jac, const AdVec3 x[AD_N_DYN_MARKERS])
{
  double acc[KIN_NV] = {0};
  jt_mul_block(acc, jac, x, 3);
  jt_mul_block(acc, jac + 9 * KIN_NV, x + 3, 5);
  jt_mul_block(acc, jac + 18 * KIN_NV, x + 6, KIN_NV);
  for (int j = 0; j < KIN_NV; j++)
    out[j] = acc[j];
}

/* The rows of the 3 markers of one segment from jac: (JᵀJ)_jk += Σ J_rj
 * J_rk, j, k < nc (lower triangle). Row c of a marker's three is 0 in
 * column c (the shoulder's e_c × r, kin_markers): those products, exact
 * zeros, are left out (the other terms are added in the same order, so the
 * sums are the same to the bit). */
static inline void jtj_block(double *restrict a, const double *restrict jac, int nc)
{
  for (int i = 0; i < 3; i++)
    KIN_UNROLL
    for (int c = 0; c < 3; c++) {
      const double *row = jac + (3 * i + c) * KIN_NV;
      KIN_UNROLL
      for (int j = 0; j < nc; j++)
        KIN_UNROLL
        for (int k = 0; k <= j; k++)
          if (j != c && k != c)
            a[j * KIN_NV + k] += row[j] * row[k];
    }
}

/* The 9 rows of one segment into JᵀWJ (lower triangle, columns < nc) and
 * JᵀW x: rows r of jac with weights wt[r] and right sides y[r] (the exact
 * zeros of jtj_block left out likewise). */
static inline void jtwj_block(double *restrict a, double *restrict b, const double *restrict jac,
                              const double *restrict wt, const double *restrict y, int nc)
{
  for (int i = 0; i < 3; i++)
    KIN_UNROLL
    for (int c = 0; c < 3; c++) {
      int r = 3 * i + c;
      const double *row = jac + r * KIN_NV;
      double wr[KIN_NV];
      KIN_UNROLL
      for (int j = 0; j < nc; j++) {
        wr[j] = wt[r] * row[j];
        if (j != c)
          b[j] += wr[j] * y[r];
      }
      KIN_UNROLL
      for (int j = 0; j < nc; j++)
        KIN_UNROLL
        for (int k = 0; k <= j; k++)
          if (j != c && k != c)
            a[j * KIN_NV + k] += wr[j] * row[k];
    }
}

/* JᵀWJ (lower triangle) with row weights wt (27) and JᵀW x, segment by
 * segment as jtj (the acceleration projection, step 3). */
static inline void jtwj(double a[KIN_NV * KIN_NV], double b[KIN_NV], const double *jac,
                 const double wt[3 * AD_N_DYN_MARKERS], const AdVec3 x[AD_N_DYN_MARKERS])
{
  double y[3 * AD_N_DYN_MARKERS];
  for (int i = 0; i < AD_N_DYN_MARKERS; i++) {
    y[3 * i] = x[i].x;
    y[3 * i + 1] = x[i].y;
    y[3 * i + 2] = x[i].z;
  }
  memset(a, 0, sizeof(double) * KIN_NV * KIN_NV);
  for (int j = 0; j < KIN_NV; j++)
    b[j] = 0.0;
  jtwj_block(a, b, jac, wt, y, 3);
  jtwj_block(a, b, jac + 9 * KIN_NV, wt + 9, y + 9, 5);
  jtwj_block(a, b, jac + 18 * KIN_NV, wt + 18, y + 18, KIN_NV);
}

/* JᵀJ (lower triangle), segment by segment: the arm's 9 rows touch the
 * first 3 columns, the forearm's the first 5. */
static inline void jtj(double a[KIN_NV * KIN_NV], const double *jac)
{
  memset(a, 0, sizeof(double) * KIN_NV * KIN_NV);
  jtj_block(a, jac, 3);
  jtj_block(a, jac + 9 * KIN_NV, 5);
  jtj_block(a, jac + 18 * KIN_NV, KIN_NV);
}

#endif
