/* rts_noise.c — the process noise of the joint-space Kalman / RTS
 * kinematics (rts_smoother.c), chosen per coordinate from the data by
 * maximum likelihood.
 *
 * Pipeline position: between the per-frame pseudo-measurements
 * (rts_measure.c) and the coupled filter.
 *
 * Model of coordinate j (state y: z and its first B − 1 derivatives, each
 * times dt^k; time in frames; B = RTS_B): white noise of spectral density
 * λ s on derivative B, discretised exactly (the B = 3 case is the "white
 * noise jerk" model of Bar-Shalom, Li & Kirubarajan 2001, Estimation with
 * Applications to Tracking and Navigation, ch. 6):
 *   y_{k+1} = F y_k + w,  F_ab = 1/(b − a)! (b ≥ a),
 *   Q = λ s Q1,  Q1_ab = 1/((B−1−a)! (B−1−b)! (2B−1−a−b)),
 * measured as z_k = y_k,0 + v, v ~ N(0, s r_k) with r_k the fit's variance
 * per unit marker variance (diagonal element j); the filter runs in Taylor
 * units (y_a / a!: F the Pascal matrix, its products additions only;
 * rts_taylor.h), the same model. The measurements of one
 * coordinate alone follow exactly this scalar model (the coordinates'
 * processes are independent), so its likelihood is a consistent criterion
 * for λ; the coupled filter then uses all 7 with their correlations. The
 * log-likelihood is the Kalman filter's prediction-error decomposition
 * (Schweppe 1965, IEEE Trans. Inf. Theory 11:61; Harvey 1989, Forecasting,
 * Structural Time Series Models and the Kalman Filter, §3.4):
 * −½ Σ (log S_k + ν_k² / S_k) over the innovations ν_k of variance S_k, the
 * first B measured frames left out (they only settle the diffuse start),
 * with s profiled out (ŝ = mean of ν_k²/S_k). With this model the smoother
 * is a natural smoothing spline of order 2B (Wecker & Ansley 1983, JASA
 * 78:81) and the maximum-likelihood λ is Wahba's GML choice (Wahba 1985,
 * Ann. Stat. 13:1378).
 *
 * λ is searched as the equivalent −3 dB cut-off fc of the steady-state
 * smoother, whose gain is 1/(1 + r (ω dt)^(2B) / λ) (the spline's, as
 * smooth.h defines its cut-off): λ = r̃ (2π fc dt)^(2B) / (√2 − 1) with r̃
 * the median r_k; a grid of 12 cut-offs from 0.2 Hz to 0.4 × the frame
 * rate (4 at a time in one pass over the frames, the middle 4 first; the
 * first 4 left out when the middle rises to its peak, the last 4 when the
 * first 8 passed it), then parabolic steps on log fc around the best.
 */
#include "rts_internal.h"
#include "rts_taylor.h"

#include <math.h>
#include <stdlib.h>

/* The k-th smallest of v[0..n) (0-based; v reordered): Hoare's selection
 * (Hoare 1961, CACM 4:321, "FIND"), the same value a sort would put at k
 * in a tenth of qsort's time. */
static double select_kth(double *v, size_t n, size_t k)
{
  size_t lo = 0, hi = n - 1;
  while (lo < hi) {
    double pivot = v[lo + (hi - lo) / 2];
    size_t i = lo, j = hi;
    while (i <= j) {
      while (v[i] < pivot)
        i++;
      while (v[j] > pivot)
        j--;
      if (i <= j) {
        double t = v[i];
        v[i] = v[j], v[j] = t;
        i++;
        if (j == 0)
          break;
        j--;
      }
    }
    if (k <= j) /* here v[lo..j] ≤ pivot ≤ v[i..hi], j < i */
      hi = j;
    else if (k >= i)
      lo = i;
    else
      break;
  }
  return v[k];
}

/* Median of coordinate j's measurement variances (per unit variance). */
static double median_r(const RtsMeas *z, size_t n, int j)
{
  double *v = malloc(sizeof(double) * (n + 1));
  size_t k = 0;
  if (!v)
    return 1.0;
  for (size_t f = 0; f < n; f++)
    if (z[f].have)
      v[k++] = z[f].r[j * RTS_NZ + j];
  double med = 1.0;
  if (k) {
    med = select_kth(v, k, k / 2);
  }
  free(v);
  return med;
}

static double lambda_of(double fc_hz, double r_med, double rate_hz)
{
  return r_med * pow(2.0 * AD_PI * fc_hz / rate_hz, 2.0 * RTS_B) / (sqrt(2.0) - 1.0);
}

/* The grid goes 4 cut-offs a pass (rts_loglik.c's lanes). */
enum { RTS_GRID_G = 4 };

/* One coordinate's search: the best point so far and the three best
 * points of the parabolic steps (ordered by t = log fc). */
typedef struct {
  double r_med, best, best_fc, best_s, t[3], l3[3], s3[3], tv;
  int active;
} Search;

/* The grid's last 4 cut-offs (6.5–24 Hz at 60 Hz) are left out when the
 * first RTS_GRID_HEAD already passed the peak: their best is at most at
 * index RTS_GRID_HEAD − 1 − RTS_GRID_FALLS and the likelihood falls at every
 * step from there on, at least RTS_GRID_FALLS steps (issue 9, 2026-12-17;
 * the likelihood's peak is at 1–4 Hz on the test trials). Measured
 * (bench-kinematics-matrix --means 4, every condition and draw, and
 * bench-rts-check's five analyses): with 1 fall and with 2 every rts
 * output the same as with the full grid; saved on a 10 s trial 4.1 M
 * (1 fall) and 2.7 M (2) of 77 M instructions. The grid itself cut to 8
 * points saved 4.7 M but changed the choice: the bar's misses 17, 18,
 * 30, 23, 17 → 30, 26, 42, 25, 31 (README). */
enum { RTS_GRID_HEAD = 8, RTS_GRID_FALLS = 1 };

static int grid_past_peak(const double *lg)
{
  int b = 0, falls = 1;
  for (int k = 1; k < RTS_GRID_HEAD; k++)
    b = lg[k] > lg[b] ? k : b;
  for (int k = b; k < RTS_GRID_HEAD - 1; k++)
    falls &= lg[k + 1] < lg[k];
  return falls && b <= RTS_GRID_HEAD - 1 - RTS_GRID_FALLS;
}

/* The grid's middle 4 (1.15–4.2 Hz at 60 Hz) rise from their first to
 * their best, which is not the first: the low 4 (0.2–0.74 Hz) are left
 * out (the mirror of grid_past_peak; issue 9, 2026-12-17). Measured: saved
 * 4.1 M of 67.4 M instructions on a 10 s trial; bench-rts-check's five
 * analyses the same to the bit; bench-kinematics-matrix's rts cells the
 * same (one draw; its misses 60, 63, 98, 43, 41 → 60, 62, 98, 43, 41);
 * --means 4: the worst means the same but two, both 2 s reaches whose
 * likelihood has a second peak below 0.74 Hz (0.5 px own range T10x1
 * 7.66 → 6.49 %, 1 px joint T32y2 3.56 → 3.59 %), the bar's misses the
 * same. */
static int grid_rises_to_peak(const double *lg)
{
  int b = RTS_GRID_G, rises = 1;
  for (int k = RTS_GRID_G + 1; k < 2 * RTS_GRID_G; k++)
    b = lg[k] > lg[b] ? k : b;
  for (int k = RTS_GRID_G; k < b; k++)
    rises &= lg[k + 1] > lg[k];
  return rises && b >= RTS_GRID_G + RTS_GRID_FALLS;
}

void rts_ml_noise(double q[RTS_NZ], double s[RTS_NZ], double fc[RTS_NZ], const RtsMeas *z,
                  size_t n, double sigma2, double rate_hz, double fixed_fc_hz)
{
  enum { NG = 12, Z = RTS_NZ };
  double p0 = RTS_P0_RATE / fmax(sigma2, RTS_MIN_VAR);
  double lo = log(0.2), hi = log(0.4 * rate_hz), step = (hi - lo) / (NG - 1);
  Search se[Z];
  int jl[Z];
  double lam[Z], ll[Z], sv[Z];
  for (int j = 0; j < Z; j++) {
    se[j].r_med = median_r(z, n, j);
    se[j].best_fc = fixed_fc_hz, se[j].best_s = 0.0, se[j].best = -HUGE_VAL;
    jl[j] = j;
    lam[j] = lambda_of(fixed_fc_hz, se[j].r_med, rate_hz);
  }
  if (fixed_fc_hz > 0.0) {
    rts_loglik_lanes(ll, sv, z, n, jl, lam, Z, p0);
    for (int j = 0; j < Z; j++)
      se[j].best = ll[j], se[j].best_s = sv[j];
  } else {
    /* A grid of 12 cut-offs per coordinate, then successive parabolic
     * interpolation on log fc through the best three points (the
     * log-likelihood is smooth there), up to 4 steps, the coordinates
     * still stepping evaluated together. */
    for (int j = 0; j < Z; j++) {
      Search *c = &se[j];
      double lg[NG], sg[NG], lm[NG];
      int jj[NG], ib = 0;
      for (int i = 0; i < NG; i++)
        lm[i] = lambda_of(exp(lo + step * i), c->r_med, rate_hz), jj[i] = j;
      /* The middle 4 first; the low 4 only when the middle's best is at
       * its low end or not reached by a rise from there; the high 4 only
       * when the first 8 have not passed the peak. */
      rts_loglik_lanes(lg + RTS_GRID_G, sg + RTS_GRID_G, z, n, jj + RTS_GRID_G, lm + RTS_GRID_G,
                   RTS_GRID_G, p0);
      if (grid_rises_to_peak(lg)) {
        for (int k = 0; k < RTS_GRID_G; k++)
          lg[k] = -HUGE_VAL, sg[k] = 0.0;
      } else {
        rts_loglik_lanes(lg, sg, z, n, jj, lm, RTS_GRID_G, p0);
      }
      if (grid_past_peak(lg)) {
        for (int k = RTS_GRID_HEAD; k < NG; k++)
          lg[k] = -HUGE_VAL, sg[k] = 0.0;
      } else {
        rts_loglik_lanes(lg + RTS_GRID_HEAD, sg + RTS_GRID_HEAD, z, n, jj + RTS_GRID_HEAD,
                     lm + RTS_GRID_HEAD, RTS_GRID_G, p0);
      }
      for (int i = 0; i < NG; i++)
        if (lg[i] > c->best)
          c->best = lg[i], ib = i, c->best_fc = exp(lo + step * i), c->best_s = sg[i];
      int i0 = ib < 1 ? 0 : ib > NG - 2 ? NG - 3 : ib - 1;
      for (int k = 0; k < 3; k++) {
        c->t[k] = lo + step * (i0 + k);
        c->l3[k] = lg[i0 + k];
        c->s3[k] = sg[i0 + k];
      }
      c->active = 1;
    }
    for (int it = 0; it < 4; it++) {
      int m = 0;
      for (int j = 0; j < Z; j++) {
        Search *c = &se[j];
        if (!c->active)
          continue;
        double *t = c->t, *l3 = c->l3;
        double d1 = (t[1] - t[0]) * (l3[1] - l3[2]), d2 = (t[1] - t[2]) * (l3[1] - l3[0]);
        double den = 2.0 * (d1 - d2);
        if (!(fabs(den) > 0.0)) {
          c->active = 0;
          continue;
        }
        double tv = t[1] - ((t[1] - t[0]) * d1 - (t[1] - t[2]) * d2) / den;
        c->tv = fmin(fmax(tv, lo), hi);
        jl[m] = j;
        lam[m++] = lambda_of(exp(c->tv), c->r_med, rate_hz);
      }
      if (!m)
        break;
      rts_loglik_lanes(ll, sv, z, n, jl, lam, m, p0);
      for (int g = 0; g < m; g++) {
        Search *c = &se[jl[g]];
        double lv = ll[g], svv = sv[g], tv = c->tv, *t = c->t, *l3 = c->l3, *s3 = c->s3;
        if (lv > c->best)
          c->best = lv, c->best_fc = exp(tv), c->best_s = svv;
        /* Keep the three best points, ordered by t. */
        int worst = 0;
        for (int k = 1; k < 3; k++)
          if (l3[k] < l3[worst])
            worst = k;
        if (lv <= l3[worst]) {
          c->active = 0;
          continue;
        }
        t[worst] = tv, l3[worst] = lv, s3[worst] = svv;
        for (int a2 = 0; a2 < 2; a2++)
          for (int b2 = 0; b2 < 2 - a2; b2++)
            if (t[b2] > t[b2 + 1]) {
              double tt = t[b2];
              t[b2] = t[b2 + 1], t[b2 + 1] = tt;
              tt = l3[b2], l3[b2] = l3[b2 + 1], l3[b2 + 1] = tt;
              tt = s3[b2], s3[b2] = s3[b2 + 1], s3[b2 + 1] = tt;
            }
      }
    }
  }
  for (int j = 0; j < Z; j++) {
    Search *c = &se[j];
    s[j] = c->best > -HUGE_VAL && c->best_s > 0.0 ? c->best_s : fmax(sigma2, RTS_MIN_VAR);
    q[j] = lambda_of(c->best_fc, c->r_med, rate_hz) * s[j];
    fc[j] = c->best_fc;
  }
}
