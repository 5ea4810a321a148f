/* The scalar filters' prediction and adjoint in Taylor units
 * (core/src/kinematics/rts_taylor.h, private: rts_pascal_predict and
 * rts_pascal_adjoint, the Ruffini–Horner shift with additions only, used
 * by the likelihood search and the varying process noise) against the
 * products written out here with explicit matrices: the model of
 * rts_noise.c's header (F_ab = 1/(b − a)!, Q1_ab = 1/((B−1−a)! (B−1−b)!
 * (2B−1−a−b))) taken to Taylor units by D = diag(1/a!) (F_T = D F D⁻¹,
 * Q1_T = D Q1 D), then x' = F_T x, P' = F_T P F_Tᵀ + q Q1_T and
 * λ' = F_Tᵀ λ by plain loops. Random x, symmetric positive definite P and
 * q per lane (and rts_pascal_shift and rts_pascal_shift_t, the coupled
 * filter's F v and Fᵀ v on one coordinate), for 1, 2, 4 and 8 lanes (the lanes must not mix), with q Q1
 * given as q and Q1 or as the products; rts_taylor_model's F, Q1 and start
 * variances against the same matrices. Within 1e-13 of each result's
 * largest value (measured: a few 1e-16). A few milliseconds. */
#include "ad_test.h"
#include "armdyn/rng.h"
#include "rts_taylor.h"

#include <math.h>
#include <stdio.h>

enum { B = RTS_B, L = RTS_LANES };

static double fact(int a)
{
  return a < 2 ? 1.0 : a * fact(a - 1);
}

/* F_T and Q1_T from the formulas. */
static void reference_model(double ft[B][B], double q1t[B][B])
{
  for (int a = 0; a < B; a++)
    for (int b = 0; b < B; b++) {
      double f = b >= a ? 1.0 / fact(b - a) : 0.0;
      double q = 1.0 / (fact(B - 1 - a) * fact(B - 1 - b) * (2 * B - 1 - a - b));
      ft[a][b] = f * fact(b) / fact(a); /* (D F D⁻¹)_ab = F_ab b! / a! */
      q1t[a][b] = q / (fact(a) * fact(b));
    }
}

/* Largest |difference| over the largest |reference|. */
static double rel(const double *a, const double *r, int n)
{
  double d = 0.0, m = 0.0;
  for (int i = 0; i < n; i++) {
    double e = fabs(a[i] - r[i]);
    d = e > d || e != e ? e : d; /* NaN counts as infinite */
    m = fmax(m, fabs(r[i]));
  }
  return d != d ? HUGE_VAL : d / m;
}

static int check_lanes(AdRng *rng, int G, int given)
{
  double ft[B][B], q1t[B][B];
  reference_model(ft, q1t);
  double x[B][L], P[B][B][L], q[L], lq[B][B][L], lam[B][L];
  double xr[L][B], pr[L][B][B], lr[L][B];
  for (int g = 0; g < L; g++) {
    double a[B][B], pf[B][B];
    for (int i = 0; i < B; i++)
      for (int c = 0; c < B; c++)
        a[i][c] = ad_rng_gauss(rng) * pow(0.3, i);
    for (int i = 0; i < B; i++) /* P = A Aᵀ + 0.1 I: symmetric positive definite */
      for (int c = 0; c < B; c++) {
        double s = i == c ? 0.1 : 0.0;
        for (int k = 0; k < B; k++)
          s += a[i][k] * a[c][k];
        pf[i][c] = s;
      }
    q[g] = exp(ad_rng_gauss(rng));
    for (int i = 0; i < B; i++) {
      x[i][g] = ad_rng_gauss(rng);
      lam[i][g] = ad_rng_gauss(rng);
      for (int c = 0; c < B; c++) {
        P[i][c][g] = c >= i ? pf[i][c] : -1e300; /* the lower triangle must not be read */
        lq[i][c][g] = q[g] * q1t[i][c];
      }
    }
    for (int i = 0; i < B; i++) { /* the reference: plain products */
      double s = 0.0, t = 0.0;
      for (int k = 0; k < B; k++)
        s += ft[i][k] * x[k][g], t += ft[k][i] * lam[k][g];
      xr[g][i] = s, lr[g][i] = t;
      for (int c = 0; c < B; c++) {
        double v = q[g] * q1t[i][c];
        for (int k = 0; k < B; k++)
          for (int m = 0; m < B; m++)
            v += ft[i][k] * pf[k][m] * ft[c][m];
        pr[g][i][c] = v;
      }
    }
  }
  RtsTaylorModel tm;
  rts_taylor_model(&tm);
  switch (G) { /* G a constant at each call, as in rts_noise.c */
  case 1:
    rts_pascal_predict(x, P, q, tm.q1, given ? lq : NULL, 1), rts_pascal_adjoint(lam, 1);
    break;
  case 2:
    rts_pascal_predict(x, P, q, tm.q1, given ? lq : NULL, 2), rts_pascal_adjoint(lam, 2);
    break;
  case 4:
    rts_pascal_predict(x, P, q, tm.q1, given ? lq : NULL, 4), rts_pascal_adjoint(lam, 4);
    break;
  default:
    rts_pascal_predict(x, P, q, tm.q1, given ? lq : NULL, L), rts_pascal_adjoint(lam, L);
  }
  int ok = 1;
  for (int g = 0; g < G; g++) {
    double xa[B], la[B], pa[B * B], pu[B * B];
    for (int i = 0; i < B; i++) {
      xa[i] = x[i][g], la[i] = lam[i][g];
      for (int c = 0; c < B; c++) { /* the upper triangle, mirrored */
        pa[i * B + c] = c >= i ? P[i][c][g] : P[c][i][g];
        pu[i * B + c] = pr[g][i][c];
      }
    }
    double ex = rel(xa, xr[g], B), el = rel(la, lr[g], B), ep = rel(pa, pu, B * B);
    if (!(ex < 1e-13 && el < 1e-13 && ep < 1e-13)) {
      printf("# %d lanes (q Q1 %s), lane %d: x %.2e, P %.2e, lambda %.2e\n", G,
             given ? "given" : "from q", g, ex, ep, el);
      ok = 0;
    }
  }
  return ok;
}

int main(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 20261218);
  double ft[B][B], q1t[B][B];
  reference_model(ft, q1t);
  RtsTaylorModel tm;
  rts_taylor_model(&tm);
  AD_CHECK_MSG(rel(&tm.F[0][0], &ft[0][0], B * B) < 1e-15, "rts_taylor_model's F");
  AD_CHECK_MSG(rel(&tm.q1[0][0], &q1t[0][0], B * B) < 1e-15, "rts_taylor_model's Q1");
  for (int a = 1; a < B; a++)
    AD_CHECK_MSG(fabs(tm.p0[a] * fact(a) * fact(a) / RTS_P0_RATE - 1.0) < 1e-15,
                 "start variance %d", a);
  for (int rep = 0; rep < 20; rep++) { /* the coupled filter's: one coordinate's values */
    double v[B], w[B], vr[B] = {0}, wr[B] = {0};
    for (int i = 0; i < B; i++)
      v[i] = ad_rng_gauss(&rng), w[i] = ad_rng_gauss(&rng);
    for (int i = 0; i < B; i++)
      for (int k = 0; k < B; k++)
        vr[i] += ft[i][k] * v[k], wr[i] += ft[k][i] * w[k];
    rts_pascal_shift(v);
    rts_pascal_shift_t(w);
    AD_CHECK_MSG(rel(v, vr, B) < 1e-13, "rep %d: F v %.2e", rep, rel(v, vr, B));
    AD_CHECK_MSG(rel(w, wr, B) < 1e-13, "rep %d: F' v %.2e", rep, rel(w, wr, B));
  }
  static const int lanes[] = {1, 2, 4, L};
  for (int rep = 0; rep < 20; rep++)
    for (int k = 0; k < 4; k++)
      for (int given = 0; given < 2; given++)
        AD_CHECK_MSG(check_lanes(&rng, lanes[k], given), "rep %d, %d lanes", rep, lanes[k]);
  return ad_test_finish();
}
