/* spline_bspline_grid.c — the GCV grid of the quintic smoothing spline
 * (B-spline form, spline_bspline.c) for many signals on the same knots:
 * Bᵀy for every signal once, then, for each trial weight α of the grid,
 * every signal's residual sum of squares with the one factor of
 * BᵀB + α Ω that sm_bspline_factor left in w->bs_fac.
 *
 * Pipeline position: inside the GCV choice of gcv.c (called from
 * ad_smooth_many, smooth.c); sm_bspline_bty_many also gives the right
 * sides of the final per-signal fits of spline_lanes.c (smooth.c).
 *
 * Why a file of its own: these are the hot loops of the marker smoothing,
 * written over SM_LANES signals with fixed trip counts so that the
 * compiler vectorises them; each lane performs the arithmetic of the
 * one-signal solve (sm_bspline_solve), so the residuals are the same to
 * the bit, one signal or many.
 */
#include "armdyn/linalg.h"
#include "smoother.h"

#include <stddef.h>

/* Signals are handled in blocks of SM_LANES, laid out block by block
 * (block b, row i, lane l at (b·rows + i)·SM_LANES + l), so that every
 * inner loop has a fixed trip count the compiler can vectorise. */

/* The blocks' Bᵀy for degree k (the quintic's k = 5 given as a constant,
 * so that the loop over the basis functions unrolls). */
SM_ALWAYS_INLINE
static inline void bty_blocks(const AdSmoother *w, size_t n_blk, const double *restrict yi,
                              double *restrict bty, const int k)
{
  size_t nb = w->bs_nb, n = w->cur_n;
  for (size_t j = 0; j < nb * n_blk * SM_LANES; j++)
    bty[j] = 0.0;
  for (size_t b = 0; b < n_blk; b++)
    for (size_t i = 0; i < n; i++) {
      const double *bv = w->bs_val + i * SM_BW, *y = yi + (b * n + i) * SM_LANES;
      size_t j0 = w->bs_span[i] - (size_t)k;
      SM_UNROLL
      for (int r = 0; r <= k; r++) {
        double bb = bv[r], *row = bty + (b * nb + j0 + (size_t)r) * SM_LANES;
        for (int l = 0; l < SM_LANES; l++)
          row[l] += bb * y[l];
      }
    }
}

void sm_bspline_bty_many(const AdSmoother *w, size_t n_blk, const double *restrict yi,
                         double *restrict bty)
{
  if (w->bs_m == 3)
    bty_blocks(w, n_blk, yi, bty, 5);
  else
    bty_blocks(w, n_blk, yi, bty, 2 * w->bs_m - 1);
}

/* The kernels below run over NL lanes of a block whose rows hold ST
 * doubles (the lanes of one block: NL = ST = SM_LANES; one lane of a
 * block: NL = 1, ST = SM_LANES, the pointers offset to the lane). They are
 * inlined with constant NL and ST, so each lane performs the same
 * arithmetic whichever the count: the residuals are the same to the bit. */

/* Row j of the forward solve L z = b (quintic, band width 6), with
 * `first` = min(5, j) earlier rows: z_j = (b_j − Σ L(j, j − o) z_{j−o}) /
 * L(j, j), the sum from o = first down to 1, then the product with the
 * reciprocal of the pivot. */
SM_ALWAYS_INLINE
static inline void lanes_fwd_row(const double *restrict fac, const double *restrict rhs,
                                 double *restrict c, size_t j, size_t first, const int NL,
                                 const int ST)
{
  double acc[SM_LANES];
  for (int l = 0; l < NL; l++)
    acc[l] = rhs[j * (size_t)ST + (size_t)l];
  SM_UNROLL
  for (size_t o = first; o >= 1; o--) {
    double lo = fac[(j - o) * 6 + o];
    const double *co = c + (j - o) * (size_t)NL;
    for (int l = 0; l < NL; l++)
      acc[l] -= lo * co[l];
  }
  double inv = 1.0 / fac[j * 6];
  for (int l = 0; l < NL; l++)
    c[j * (size_t)NL + (size_t)l] = acc[l] * inv;
}

/* Row j of the backward solve (Lᵀ c = z) with `last` entries below the
 * diagonal. */
SM_ALWAYS_INLINE
static inline void lanes_back(const double *restrict col, double *restrict c, size_t j,
                              size_t last, const int NL)
{
  double inv = 1.0 / col[0], *cj = c + j * (size_t)NL, acc[SM_LANES];
  for (int l = 0; l < NL; l++)
    acc[l] = cj[l];
  SM_UNROLL
  for (size_t o = 1; o <= last; o++) {
    double lo = col[o];
    const double *co = cj + o * (size_t)NL;
    for (int l = 0; l < NL; l++)
      acc[l] -= lo * co[l];
  }
  for (int l = 0; l < NL; l++)
    cj[l] = acc[l] * inv;
}

/* NL lanes of one block: yi and rhs (its data and Bᵀy, rows of ST), c the
 * work (nb × NL), sum the lanes' residual sums of squares. */
SM_ALWAYS_INLINE
static inline void rss_block(const AdSmoother *w, const double *restrict yi,
                             const double *restrict rhs, double *restrict c,
                             double *restrict out, const int NL, const int ST)
{
  enum { K = 5 };
  size_t nb = w->bs_nb, n = w->cur_n, bw = K + 1;
  const double *fac = w->bs_fac;
  /* L y = b, then Lᵀ c = y; the interior rows with the full band. The
   * forward sweep by rows (each row's earlier terms subtracted in
   * ascending order: the same arithmetic as by columns), reading b in
   * place of a copy. */
  size_t j = 0;
  for (; j < K && j < nb; j++)
    lanes_fwd_row(fac, rhs, c, j, j, NL, ST);
  for (; j < nb; j++)
    lanes_fwd_row(fac, rhs, c, j, K, NL, ST);
  for (j = nb; j-- > 0 && j + K >= nb;)
    lanes_back(fac + j * bw, c, j, nb - 1 - j, NL);
  for (j++; j-- > 0;)
    lanes_back(fac + j * bw, c, j, K, NL);
  double sum[SM_LANES] = {0};
  for (size_t i = 0; i < n; i++) {
    const double *bv = w->bs_val + i * SM_BW, *y = yi + i * (size_t)ST;
    const double *cr = c + (w->bs_span[i] - K) * (size_t)NL;
    double g[SM_LANES] = {0};
    SM_UNROLL
    for (int r = 0; r <= K; r++) {
      double bb = bv[r];
      for (int l = 0; l < NL; l++)
        g[l] += bb * cr[(size_t)r * (size_t)NL + (size_t)l];
    }
    for (int l = 0; l < NL; l++) {
      double d = y[l] - g[l];
      sum[l] += d * d;
    }
  }
  for (int l = 0; l < NL; l++)
    out[l] = sum[l];
}

/* The lanes of pending[0..np) (block·SM_LANES + lane) solved together:
 * copied into the block `pack` (n + nb rows of SM_LANES; the spare lanes
 * zero), solved as one block, their sums put back. */
static void rss_packed(const AdSmoother *w, const double *restrict yi, const double *restrict bty,
                       double *restrict work, double *restrict pack, double *restrict rss,
                       const size_t *pending, int np)
{
  size_t nb = w->bs_nb, n = w->cur_n;
  double *py = pack, *pb = pack + n * SM_LANES, out[SM_LANES];
  for (int l = 0; l < SM_LANES; l++) {
    size_t b = l < np ? pending[l] / SM_LANES : 0, lane = l < np ? pending[l] % SM_LANES : 0;
    const double *yb = yi + b * n * SM_LANES + lane, *rb = bty + b * nb * SM_LANES + lane;
    for (size_t i = 0; i < n; i++)
      py[i * SM_LANES + (size_t)l] = l < np ? yb[i * SM_LANES] : 0.0;
    for (size_t j = 0; j < nb; j++)
      pb[j * SM_LANES + (size_t)l] = l < np ? rb[j * SM_LANES] : 0.0;
  }
  rss_block(w, py, pb, work, out, SM_LANES, SM_LANES);
  for (int l = 0; l < np; l++)
    rss[pending[l]] = out[l];
}

void sm_bspline_rss_many(const AdSmoother *w, size_t n_blk, size_t n_sig,
                         const double *restrict yi, const double *restrict bty,
                         double *restrict work, double *restrict pack, double *restrict rss,
                         const unsigned char *want)
{
  AD_ASSERT(w->bs_m == 3);
  size_t nb = w->bs_nb, n = w->cur_n;
  /* Lanes of blocks wanted only in part, gathered four at a time (with
   * pack); a block wanted whole is solved in place. */
  size_t pending[SM_LANES];
  int np = 0;
  for (size_t b = 0; b < n_blk; b++) {
    unsigned mask = want ? want[b] : 0xfu;
    if (!mask)
      continue;
    size_t real = n_sig - b * SM_LANES < SM_LANES ? n_sig - b * SM_LANES : SM_LANES;
    if (!pack || mask == (1u << real) - 1u || mask == 0xfu) {
      if (!(mask & (mask - 1))) { /* one lane: its column alone */
        int l = mask == 1u ? 0 : mask == 2u ? 1 : mask == 4u ? 2 : 3;
        rss_block(w, yi + b * n * SM_LANES + l, bty + b * nb * SM_LANES + l, work,
                  rss + b * SM_LANES + l, 1, SM_LANES);
      } else {
        rss_block(w, yi + b * n * SM_LANES, bty + b * nb * SM_LANES, work, rss + b * SM_LANES,
                  SM_LANES, SM_LANES);
      }
      continue;
    }
    for (int l = 0; l < SM_LANES; l++)
      if (mask >> l & 1u) {
        pending[np++] = b * SM_LANES + (size_t)l;
        if (np == SM_LANES) {
          rss_packed(w, yi, bty, work, pack, rss, pending, np);
          np = 0;
        }
      }
  }
  if (np == 1) { /* one lane left: its column alone, in place */
    size_t b = pending[0] / SM_LANES, l = pending[0] % SM_LANES;
    rss_block(w, yi + b * n * SM_LANES + l, bty + b * nb * SM_LANES + l, work, rss + pending[0],
              1, SM_LANES);
  } else if (np > 1) {
    rss_packed(w, yi, bty, work, pack, rss, pending, np);
  }
}
