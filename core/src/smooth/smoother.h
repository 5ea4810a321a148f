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

/* Fully unrolls the loop that follows (constant trip counts of the band
 * kernels); GCC and Clang read it, other compilers may ignore it. */
#if defined(__GNUC__)
#define SM_UNROLL _Pragma("GCC unroll 16")
#else
#define SM_UNROLL
#endif
/* Inlines a kernel at each call, so that its lane count is a constant
 * there (spline_bspline_grid.c). */
#if defined(__GNUC__)
#define SM_ALWAYS_INLINE __attribute__((always_inline))
#else
#define SM_ALWAYS_INLINE
#endif

/* Largest B-spline degree held (2M − 1 for M = 3) and band width + 1. */
#define SM_MAX_DEGREE 5
#define SM_BW (SM_MAX_DEGREE + 1)
#define SM_TRACE_CACHE 24
/* Factors of BᵀB + αΩ kept per workspace (at most SM_FAC_CACHE, and at
 * most SM_FAC_CACHE_BYTES in all): the GCV grid's, which depend on the
 * knots and α only (issues 9 and 16: the pronation signal after the
 * markers, and the Monte Carlo's samples, visit the same grid points). */
#define SM_FAC_CACHE 20
#define SM_FAC_CACHE_BYTES ((size_t)8 << 20)

struct AdSmoother {
  size_t n_max; /* largest signal length the buffers hold */
  /* The prepared problem (sm_prepare): order, knots, α of the factor. */
  int cur_form;     /* 0 Reinsch form (cubic), 1 B-spline form (bs_m) */
  size_t cur_n;     /* knots */
  double cur_alpha; /* α of the current factor */
  /* Reinsch form (spline.c): knot intervals, the band of QᵀQ, the band of
   * R + αQᵀQ (then its Cholesky factor), the band of its inverse, the
   * right side. Band layout of linalg.h, 3 entries per row. */
  double *h;   /* n_max, s */
  double *ab;  /* 3·n_max */
  double *qq;  /* 3·n_max */
  double *sb;  /* 3·n_max */
  double *rhs; /* n_max */
  /* B-spline form (spline_bspline.c): the α- and y-independent parts of
   * one problem, kept so that GCV and several signals re-use them. Time is
   * scaled to u = (t − t0)/T. */
  int bs_m;          /* half-order M of the B-spline problem */
  size_t bs_nb;      /* basis functions, n + 2M − 2 */
  double bs_t0, bs_T;/* s: origin and unit of u */
  double *bs_tau;    /* n_max + 2·SM_MAX_DEGREE knots (u) */
  size_t *bs_span;   /* n_max: knot span of each data point */
  double *bs_val;    /* n_max × SM_BW: nonzero basis values at each data point */
  double *bs_d1;     /* n_max × SM_BW: their first derivatives (d/du) */
  double *bs_d2;     /* n_max × SM_BW: their second derivatives (d²/du²) */
  double *bs_btb;    /* (n_max + 4) × SM_BW band of BᵀB */
  double *bs_om;     /* (n_max + 4) × SM_BW band of the roughness matrix Ω (in u) */
  double *bs_fac;    /* (n_max + 4) × SM_BW band of BᵀB + αΩ, then its factor */
  double *bs_inv;    /* (n_max + 4) × SM_BW band of the inverse */
  double *bs_coef;   /* n_max + 4: coefficients of the last solve */
  /* The problem the arrays above hold (half-order, knots, the knots in s):
   * a second call with the same knots returns at once (the pronation
   * signal after the markers: issue 9, the analysis must take ≤ 2 ms). */
  int bs_key_m;      /* 0: none */
  size_t bs_key_n;
  double *bs_key_t;  /* n_max */
  /* tr(I − A) of that problem at the weights α (in u) it was computed for
   * (the GCV grid of the markers serves the pronation signal again). */
  double bs_tr_alpha[SM_TRACE_CACHE], bs_tr_val[SM_TRACE_CACHE];
  int bs_tr_n;
  /* The band factors of that problem at the weights α (in u) of the
   * factorisations that asked for the trace (the grid points; final fits
   * at a signal's own α are not kept): bs_fc[i] holds SM_BW·(n_max + 10)
   * doubles, allocated on first use, bs_fc_n of them valid. */
  double bs_fc_alpha[SM_FAC_CACHE];
  double *bs_fc[SM_FAC_CACHE];
  int bs_fc_n;
  /* spline_lanes.c: SM_LANES problems side by side (entry (j, o), lane l
   * at (j·SM_BW + o)·SM_LANES + l). */
  double *bs_fac4;   /* (n_max + 10) × SM_BW × SM_LANES: the factors */
  double *bs_coef4;  /* (n_max + 10) × SM_LANES: the coefficients */
  double *bs_y4;     /* n_max × SM_LANES: the data */
  /* gcv.c: its interleaved data and Bᵀy for the signals of a run, kept
   * (grown as needed) for the final fits; gcv_bty points into gcv_buf at
   * the last GCV run's Bᵀy, gcv_blocks blocks of SM_LANES (NULL: none). */
  double *gcv_buf;
  size_t gcv_cap;    /* doubles */
  const double *gcv_bty;
  size_t gcv_blocks;
  /* The last solve: knots, data, fitted values, second derivatives. */
  double *t;   /* n_max, s: knots of the prepared problem */
  double *y;   /* n_max: data at the knots */
  double *g;   /* n_max: fitted values at the knots */
  double *gam; /* n_max: Reinsch second derivatives at the knots */
  double *fill; /* n_max: a run with its short gaps interpolated */
  /* butterworth.c: padded signal and the two passes. */
  double *pad_a; /* 3·n_max */
  double *pad_b; /* 3·n_max */
};

/* The GCV choice (gcv.c) for the signals of one run of samples: y (n_sig
 * × n, signal-major), knot_of (n: the knot of a present frame or −1)
 * between frames first and last, np knots, on the problem prepared in w. */
#define SM_GCV_GRID 20
typedef struct {
  size_t n, n_sig;
  const double *y;
  const long *knot_of;
  size_t first, last, np;
} SmRun;

/* Grid log α_k = u_lo + k·step (k < SM_GCV_GRID), the walk from the point
 * nearest u_start; score (n_sig × SM_GCV_GRID) receives the evaluated
 * scores (NaN where not evaluated, HUGE_VAL where the system failed),
 * best (n_sig) the chosen grid index, trace_k (SM_GCV_GRID) tr(I − A) at
 * the evaluated grid points (NaN elsewhere). AD_ERR_SINGULAR when a signal
 * has no finite score, AD_ERR_NOMEM. Leaves w factored at some grid α. */
AdStatus sm_gcv_choose(AdSmoother *w, const SmRun *run, double u_lo, double step,
                       double u_start, double *score, int *best, double *trace_k);
/* The α of each signal from its GCV choice: the vertex of the parabola
 * through log V at the chosen grid point and its neighbours (log α), and
 * tr(I − A) there interpolated from trace_k the same way (the report's
 * degrees of freedom); at the grid's ends the grid point itself. */
void sm_gcv_refine(const double *score, const int *best, const double *trace_k, size_t n_sig,
                   double u_lo, double step, double *alpha, double *trace);

/* Band Cholesky of the n×n matrix in ab (layout of linalg.h's band
 * routines, bandwidth kd) in place, and the solve with it (band.c).
 * AD_ERR_SINGULAR when a pivot is not positive. */
AdStatus sm_band_chol_factor(double *ab, size_t n, int kd);
void sm_band_chol_solve(const double *ab, size_t n, int kd, double *b);

/* Band of S = B⁻¹ (|i − j| ≤ kd, same layout as the factor) from the band
 * Cholesky factor lb of the m×m matrix B (spline.c). */
void sm_band_inverse(double *sb, const double *lb, size_t m, int kd);

/* The smoothing spline of order 2m in three steps, so that GCV and
 * several signals on the same knots share the work:
 *  sm_prepare: knots t (n, copied to w->t), m = 2 (Reinsch) or 3 (B-spline);
 *  sm_factor: the band system for α, factored; trace (may be NULL)
 *             receives tr(I − A) (Hutchinson–de Hoog);
 *  sm_solve:  the fit of data y (n) with the current factor: fitted values
 *             in g (n, may be w->g) and the coefficients kept in w;
 *  sm_eval / sm_eval_knot: value and derivatives of the last solve at any
 *             x in [t0, t_{n−1}] / at knot i (faster).
 * spline.c dispatches; the B-spline parts are in spline_bspline.c. */
void sm_prepare(AdSmoother *w, int m, size_t n, const double *t);
AdStatus sm_factor(AdSmoother *w, double alpha, double *trace);
AdStatus sm_solve(AdSmoother *w, const double *y, double *g);
void sm_eval(const AdSmoother *w, double x, double *v, double *d, double *dd);
void sm_eval_knot(const AdSmoother *w, size_t i, double *v, double *d, double *dd);

void sm_bspline_prepare(AdSmoother *w, int m, size_t n, const double *t);
AdStatus sm_bspline_factor(AdSmoother *w, double alpha, double *trace);
AdStatus sm_bspline_solve(AdSmoother *w, const double *y, double *g);
/* The GCV grid for several signals on the prepared B-spline problem at
 * once, in n_blk blocks of SM_LANES signals (block b, row i, lane l at
 * (b·rows + i)·SM_LANES + l): yi the data (rows = knots), bty (rows = nb)
 * receives Bᵀy once; with the current factor, sm_bspline_rss_many gives
 * each signal's residual sum of squares (rss, n_blk·SM_LANES) using work
 * (nb·SM_LANES doubles), for the n_sig signals' lanes set in want[b]
 * (bit l: lane l of block b; want NULL: all). A block wanted whole is
 * solved in place; the lanes of blocks wanted in part are gathered four at
 * a time into pack ((rows + nb)·SM_LANES doubles) and solved together, a
 * last one alone (pack NULL: every block wanted in part solved in place,
 * one lane alone or the whole block). The other lanes' rss may be written
 * too. Each lane's arithmetic is the same whichever way. */
#define SM_LANES 4
void sm_bspline_bty_many(const AdSmoother *w, size_t n_blk, const double *restrict yi,
                         double *restrict bty);
void sm_bspline_rss_many(const AdSmoother *w, size_t n_blk, size_t n_sig,
                         const double *restrict yi, const double *restrict bty,
                         double *restrict work, double *restrict pack, double *restrict rss,
                         const unsigned char *want);
void sm_bspline_eval_knot(const AdSmoother *w, size_t i, double *v, double *d, double *dd);

/* spline_lanes.c, on the prepared quintic (M = 3) problem: SM_LANES fits
 * at once, lane l with weight alpha[l] and right side bty[j·SM_LANES + l]
 * (Bᵀy of its data, sm_bspline_bty_many; may be w->bs_coef4 itself),
 * coefficients kept in w->bs_coef4. AD_ERR_SINGULAR when a lane's system
 * does not factor (then no lane is solved). The same arithmetic per lane as
 * sm_bspline_factor + sm_bspline_solve. sm_bspline_eval_knot_lanes: value
 * and derivatives at knot i, every lane; sm_bspline_take_lane copies one
 * lane's coefficients to w->bs_coef, for sm_eval between the knots. */
AdStatus sm_bspline_fit_lanes(AdSmoother *w, const double alpha[SM_LANES], const double *bty);
void sm_bspline_take_lane(AdSmoother *w, int lane);

/* Inline, so that the values stay in registers on their way to the
 * caller's arrays (smooth_run.c; once per knot and block of signals). */
static inline void sm_bspline_eval_knot_lanes(const AdSmoother *w, size_t i,
                                              double v[SM_LANES], double d[SM_LANES],
                                              double dd[SM_LANES])
{
  enum { K = 5 };
  const double *bv = w->bs_val + i * SM_BW, *b1 = w->bs_d1 + i * SM_BW,
               *b2 = w->bs_d2 + i * SM_BW, *c = w->bs_coef4 + (w->bs_span[i] - K) * SM_LANES;
  double s0[SM_LANES] = {0}, s1[SM_LANES] = {0}, s2[SM_LANES] = {0};
  SM_UNROLL
  for (int r = 0; r <= K; r++)
    for (int l = 0; l < SM_LANES; l++) {
      double cr = c[(size_t)r * SM_LANES + (size_t)l];
      s0[l] += cr * bv[r];
      s1[l] += cr * b1[r];
      s2[l] += cr * b2[r];
    }
  double T = w->bs_T;
  for (int l = 0; l < SM_LANES; l++) {
    v[l] = s0[l];
    d[l] = s1[l] / T;
    dd[l] = s2[l] / (T * T);
  }
}

#endif
