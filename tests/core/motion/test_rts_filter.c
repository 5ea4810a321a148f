/* The coupled filter and backward pass of the joint-space RTS kinematics
 * (core/src/kinematics/rts_filter.c, private) against a textbook
 * Rauch–Tung–Striebel smoother written out here with dense 35 × 35
 * matrices: the Kalman filter with K = P⁻Hᵀ S⁻¹ and the backward
 * recursion x̂_k = x_k + P_k Fᵀ (P⁻_{k+1})⁻¹ (x̂_{k+1} − x⁻_{k+1})
 * (Särkkä 2013, Theorems 4.2 and 8.2), the solves by LAPACK. The
 * measurements: 7 coordinates of smooth signals with correlated noise
 * whose covariance changes from frame to frame, gaps of 1, 5 and 15 frames
 * and unmeasured frames at both ends; within 1e-7 of each derivative's
 * largest value (measured: 1e-9; the textbook form's solve with P⁻ loses
 * digits in long gaps: 5e-5 in a 40-frame one, where the two forms are the
 * same in exact arithmetic). Then that the segmented run (trials
 * longer than RTS_SEG frames: backward segment by segment from
 * checkpoints) gives the same numbers to the bit for segments of 1, 7, 300
 * and 1024 frames over a trial of 2500. The same with a process noise
 * that varies from frame to frame (rts_filter_smooth_tv, multipliers
 * 1e-2..1e2 and a burst of 50 ×), and multipliers of 1 give the bits of one
 * level. About 0.4 s. */
#include "ad_test.h"
#include "armdyn/rng.h"
#include "rts_internal.h"

#include <lapacke.h>

enum { N = RTS_NX, Z = RTS_NZ, B = RTS_B };

/* Measurements of n frames: z_j = sin of a few slow frequencies plus noise
 * of covariance σ² r_f (r_f = A_f A_fᵀ + 0.2 I, A_f changing slowly). */
static void make_meas(RtsMeas *z, size_t n, AdRng *rng)
{
  for (size_t f = 0; f < n; f++) {
    double r[Z * Z], a[Z * Z];
    for (int i = 0; i < Z * Z; i++)
      a[i] = 0.5 * sin(0.01 * (double)f * (1.0 + 0.1 * i) + i);
    for (int i = 0; i < Z; i++)
      for (int c = 0; c < Z; c++) {
        double s = i == c ? 0.2 : 0.0;
        for (int k = 0; k < Z; k++)
          s += a[i * Z + k] * a[c * Z + k];
        r[i * Z + c] = s;
      }
    memcpy(z[f].r, r, sizeof r);
    double e[Z];
    for (int i = 0; i < Z; i++)
      e[i] = ad_rng_gauss(rng);
    /* noise: chol(r) e, σ = 1e-3 */
    double l[Z * Z];
    memcpy(l, r, sizeof l);
    LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', Z, l, Z);
    for (int i = 0; i < Z; i++) {
      double v = 0.0;
      for (int k = 0; k <= i; k++)
        v += l[i * Z + k] * e[k];
      double t = 0.01 * (double)f;
      z[f].z[i] = 0.4 * sin(1.3 * t * (1 + i) + i) + 0.2 * cos(3.1 * t + 0.5 * i) + 1e-3 * v;
    }
    z[f].have = 1;
  }
}

/* The textbook smoother: xs as rts_filter_smooth writes it. */
static int reference(double *xs, const RtsMeas *z, size_t n, const double q[Z],
                     const double *qw, const double sc[Z])
{
  double Fb[B][B], q1[B][B], F[N * N] = {0}, Q[N * N] = {0};
  rts_model(Fb, q1);
  for (int j = 0; j < Z; j++)
    for (int a = 0; a < B; a++)
      for (int c = 0; c < B; c++) {
        F[(j * B + a) * N + j * B + c] = Fb[a][c];
        Q[(j * B + a) * N + j * B + c] = q[j] * q1[a][c];
      }
  double *xf = calloc(n * N, sizeof(double)), *Pf = calloc(n * N * N, sizeof(double));
  double *xp = calloc(n * N, sizeof(double)), *Pp = calloc(n * N * N, sizeof(double));
  if (!xf || !Pf || !xp || !Pp)
    return 0;
  size_t first = n, last = 0;
  double x[N] = {0}, P[N * N] = {0};
  for (size_t f = 0; f < n; f++) {
    if (first < n) { /* x⁻ = F x, P⁻ = F P Fᵀ + Q (Q of frame f: q_j qw_f,j Q1) */
      double t[N * N], x2[N];
      for (int j = 0; j < Z; j++)
        for (int a = 0; a < B; a++)
          for (int c = 0; c < B; c++)
            Q[(j * B + a) * N + j * B + c] = q[j] * (qw ? qw[f * Z + j] : 1.0) * q1[a][c];
      for (int i = 0; i < N; i++) {
        x2[i] = 0.0;
        for (int k = 0; k < N; k++)
          x2[i] += F[i * N + k] * x[k];
        for (int c = 0; c < N; c++) {
          double s = 0.0;
          for (int k = 0; k < N; k++)
            s += F[i * N + k] * P[k * N + c];
          t[i * N + c] = s;
        }
      }
      for (int i = 0; i < N; i++)
        for (int c = 0; c < N; c++) {
          double s = Q[i * N + c];
          for (int k = 0; k < N; k++)
            s += t[i * N + k] * F[c * N + k];
          P[i * N + c] = s;
        }
      memcpy(x, x2, sizeof x);
    }
    memcpy(xp + f * N, x, sizeof x);
    memcpy(Pp + f * N * N, P, sizeof P);
    if (z[f].have) {
      double R[Z * Z];
      for (int i = 0; i < Z; i++)
        for (int c = 0; c < Z; c++)
          R[i * Z + c] = sqrt(sc[i] * sc[c]) * z[f].r[i * Z + c];
      if (first == n) {
        memset(x, 0, sizeof x);
        memset(P, 0, sizeof P);
        for (int i = 0; i < Z; i++) {
          x[i * B] = z[f].z[i];
          for (int c = 0; c < Z; c++)
            P[i * B * N + c * B] = R[i * Z + c];
          for (int a = 1; a < B; a++)
            P[(i * B + a) * N + i * B + a] = RTS_P0_RATE;
        }
        memcpy(xp + f * N, x, sizeof x);
        memcpy(Pp + f * N * N, P, sizeof P);
        first = f;
      } else {
        /* K = P⁻Hᵀ S⁻¹: S Kᵀ = H P⁻ */
        double S[Z * Z], Kt[Z * N], nu[Z];
        for (int i = 0; i < Z; i++) {
          nu[i] = z[f].z[i] - x[i * B];
          for (int c = 0; c < Z; c++)
            S[i * Z + c] = P[i * B * N + c * B] + R[i * Z + c];
          for (int c = 0; c < N; c++)
            Kt[i * N + c] = P[i * B * N + c];
        }
        if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', Z, N, S, Z, Kt, N) != 0)
          return 0;
        double Pz[Z * N];
        for (int i = 0; i < Z; i++)
          memcpy(Pz + i * N, P + i * B * N, sizeof(double) * N);
        for (int i = 0; i < N; i++) {
          for (int k = 0; k < Z; k++)
            x[i] += Kt[k * N + i] * nu[k];
          for (int c = 0; c < N; c++)
            for (int k = 0; k < Z; k++)
              P[i * N + c] -= Kt[k * N + i] * Pz[k * N + c];
        }
        for (int i = 0; i < N; i++) /* kept symmetric */
          for (int c = 0; c < i; c++)
            P[i * N + c] = P[c * N + i] = 0.5 * (P[i * N + c] + P[c * N + i]);
      }
      last = f;
    }
    memcpy(xf + f * N, x, sizeof x);
    memcpy(Pf + f * N * N, P, sizeof P);
  }
  double xh[N];
  memcpy(xh, xf + last * N, sizeof xh);
  for (size_t f = last + 1; f-- > first;) {
    if (f < last) { /* G = P_f Fᵀ (P⁻_{f+1})⁻¹: P⁻_{f+1} Gᵀ = F P_f */
      double A[N * N], Gt[N * N], d[N];
      memcpy(A, Pp + (f + 1) * N * N, sizeof A);
      for (int i = 0; i < N; i++)
        for (int c = 0; c < N; c++) {
          double s = 0.0;
          for (int k = 0; k < N; k++)
            s += F[i * N + k] * Pf[f * N * N + k * N + c];
          Gt[i * N + c] = s;
        }
      if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', N, N, A, N, Gt, N) != 0)
        return 0;
      for (int i = 0; i < N; i++)
        d[i] = xh[i] - xp[(f + 1) * N + i];
      for (int i = 0; i < N; i++) {
        double s = xf[f * N + i];
        for (int k = 0; k < N; k++)
          s += Gt[k * N + i] * d[k];
        xh[i] = s;
      }
    }
    for (int j = 0; j < Z; j++)
      for (int a = 0; a < B; a++)
        xs[f * N + a * Z + j] = xh[j * B + a];
  }
  free(xf);
  free(Pf);
  free(xp);
  free(Pp);
  return 1;
}

static const double q[Z] = {1e-6, 3e-6, 1e-5, 2e-7, 5e-6, 1e-6, 4e-6};
static const double sc[Z] = {1e-6, 2e-6, 1e-6, 0.5e-6, 1e-6, 3e-6, 1e-6};

/* Per derivative a, the largest difference of xs from the reference xr over
 * frames first..last, relative to the reference's largest value: ≤ 1e-7
 * (a NaN counts as an infinite difference: fmax would drop it). */
static void check_against_reference(const double *xs, const double *xr, size_t first,
                                    size_t last, const char *what)
{
  for (int a = 0; a < B; a++) {
    double dmax = 0.0, vmax = 0.0;
    for (size_t f = first; f <= last; f++)
      for (int j = 0; j < Z; j++) {
        double d = fabs(xs[f * N + a * Z + j] - xr[f * N + a * Z + j]);
        dmax = d <= dmax ? dmax : isnan(d) ? HUGE_VAL : d;
        vmax = fmax(vmax, fabs(xr[f * N + a * Z + j]));
      }
    printf("%sderivative %d: largest difference %.3g of %.3g\n", what, a, dmax, vmax);
    AD_CHECK_MSG(dmax <= 1e-7 * vmax, "%sderivative %d: %g > 1e-7 x %g", what, a, dmax, vmax);
  }
}

static void test_against_textbook(void)
{
  enum { NF = 300 };
  RtsMeas *z = malloc(sizeof *z * NF);
  double *xs = calloc(NF * N, sizeof(double)), *xr = calloc(NF * N, sizeof(double));
  AD_CHECK(z && xs && xr);
  if (!z || !xs || !xr)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 7);
  make_meas(z, NF, &rng);
  for (size_t f = 0; f < 4; f++)
    z[f].have = 0; /* unmeasured start */
  for (size_t f = NF - 3; f < NF; f++)
    z[f].have = 0; /* and end */
  z[50].have = 0;
  for (size_t f = 100; f < 105; f++)
    z[f].have = 0;
  for (size_t f = 200; f < 215; f++)
    z[f].have = 0;
  size_t first = 0, last = 0;
  AD_CHECK(rts_filter_smooth(xs, &first, &last, z, NF, q, sc, RTS_SEG) == 1);
  AD_CHECK(first == 4 && last == NF - 4);
  AD_CHECK(reference(xr, z, NF, q, NULL, sc) == 1);
  check_against_reference(xs, xr, first, last, "");
  free(z);
  free(xs);
  free(xr);
}

static void test_segments(void)
{
  enum { NF = 2500 };
  RtsMeas *z = malloc(sizeof *z * NF);
  double *x0 = calloc(NF * N, sizeof(double)), *x1 = calloc(NF * N, sizeof(double));
  AD_CHECK(z && x0 && x1);
  if (!z || !x0 || !x1)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 8);
  make_meas(z, NF, &rng);
  z[0].have = z[NF - 1].have = 0;
  for (size_t f = 1020; f < 1030; f++) /* a gap across a segment boundary */
    z[f].have = 0;
  size_t f0, l0, f1, l1;
  AD_CHECK(rts_filter_smooth(x0, &f0, &l0, z, NF, q, sc, NF) == 1);
  static const size_t seg[4] = {1, 7, 300, RTS_SEG};
  for (int k = 0; k < 4; k++) {
    memset(x1, 0, sizeof(double) * NF * N);
    AD_CHECK(rts_filter_smooth(x1, &f1, &l1, z, NF, q, sc, seg[k]) == 1);
    AD_CHECK(f1 == f0 && l1 == l0 && f0 == 1 && l0 == NF - 2);
    AD_CHECK_MSG(memcmp(x0 + f0 * N, x1 + f0 * N, sizeof(double) * N * (l0 - f0 + 1)) == 0,
                 "segments of %zu frames: not the same numbers", seg[k]);
  }
  free(z);
  free(x0);
  free(x1);
}

/* Per-frame multipliers of 1e-2..1e2, changing slowly, and a burst of
 * 50 × at frames 150..160 (the stop of a movement). */
static void make_qw(double *qw, size_t n)
{
  for (size_t f = 0; f < n; f++)
    for (int j = 0; j < Z; j++) {
      double v = exp(4.6 * sin(0.02 * (double)f + 0.7 * j));
      if (f >= 150 && f < 160)
        v = 50.0;
      qw[f * Z + j] = v;
    }
}

/* The process noise that varies in time (rts_filter_smooth_tv): the same
 * textbook smoother with Q per frame, within 1e-7 as above; with every
 * multiplier 1 the same bits as rts_filter_smooth; segmented runs the same
 * bits as one. */
static void test_time_varying(void)
{
  enum { NF = 300, NL = 1100 };
  RtsMeas *z = malloc(sizeof *z * NL);
  double *xs = calloc(NL * N, sizeof(double)), *xr = calloc(NL * N, sizeof(double));
  double *qw = malloc(sizeof(double) * NL * Z), *ones = malloc(sizeof(double) * NL * Z);
  AD_CHECK(z && xs && xr && qw && ones);
  if (!z || !xs || !xr || !qw || !ones)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 9);
  make_meas(z, NF, &rng);
  z[0].have = z[NF - 1].have = 0;
  for (size_t f = 100; f < 105; f++)
    z[f].have = 0;
  make_qw(qw, NL);
  size_t first = 0, last = 0;
  AD_CHECK(rts_filter_smooth_tv(xs, &first, &last, z, NF, q, qw, sc, RTS_SEG) == 1);
  AD_CHECK(first == 1 && last == NF - 2);
  AD_CHECK(reference(xr, z, NF, q, qw, sc) == 1);
  check_against_reference(xs, xr, first, last, "per-frame Q, ");
  /* The burst must matter: the smoothed states differ from those of one
   * level (else the test above could pass with qw ignored). */
  AD_CHECK(rts_filter_smooth(xr, &first, &last, z, NF, q, sc, RTS_SEG) == 1);
  double d4 = 0.0, v4 = 0.0;
  for (size_t f = first; f <= last; f++)
    for (int j = 0; j < Z; j++) {
      d4 = fmax(d4, fabs(xs[f * N + 4 * Z + j] - xr[f * N + 4 * Z + j]));
      v4 = fmax(v4, fabs(xr[f * N + 4 * Z + j]));
    }
  AD_CHECK_MSG(d4 > 0.1 * v4, "per-frame Q changed the 4th derivative by only %g of %g", d4, v4);
  for (size_t i = 0; i < (size_t)NL * Z; i++)
    ones[i] = 1.0;
  make_meas(z, NL, &rng);
  z[0].have = 0;
  for (size_t f = 1020; f < 1030; f++)
    z[f].have = 0;
  size_t f0, l0, f1, l1;
  AD_CHECK(rts_filter_smooth(xs, &f0, &l0, z, NL, q, sc, RTS_SEG) == 1);
  AD_CHECK(rts_filter_smooth_tv(xr, &f1, &l1, z, NL, q, ones, sc, RTS_SEG) == 1);
  AD_CHECK_MSG(f0 == f1 && l0 == l1 &&
                   memcmp(xs + f0 * N, xr + f0 * N, sizeof(double) * N * (l0 - f0 + 1)) == 0,
               "multipliers of 1: not the same numbers as one level");
  AD_CHECK(rts_filter_smooth_tv(xs, &f0, &l0, z, NL, q, qw, sc, NL) == 1);
  AD_CHECK(rts_filter_smooth_tv(xr, &f1, &l1, z, NL, q, qw, sc, 300) == 1);
  AD_CHECK_MSG(f0 == f1 && l0 == l1 &&
                   memcmp(xs + f0 * N, xr + f0 * N, sizeof(double) * N * (l0 - f0 + 1)) == 0,
               "per-frame Q in segments of 300 frames: not the same numbers");
  free(z);
  free(xs);
  free(xr);
  free(qw);
  free(ones);
}

int main(void)
{
  test_against_textbook();
  test_segments();
  test_time_varying();
  return ad_test_finish();
}
