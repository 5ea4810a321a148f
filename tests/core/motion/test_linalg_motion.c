/* The linear-algebra entry points added for motion analysis
 * (core/src/common/linalg.c): band Cholesky factor/solve and the small
 * SPD solve, against the dense LU solve of the same systems (an
 * independent LAPACK path), and their refusal of indefinite matrices. */
#include "ad_test.h"
#include "armdyn/linalg.h"

#include <math.h>

static double rng_state = 99.0;
static double uniform(void)
{
  rng_state = fmod(rng_state * 16807.0, 2147483647.0);
  return rng_state / 2147483647.0 - 0.5;
}

static void test_band(void)
{
  enum { N = 40 };
  for (int kd = 0; kd <= 5; kd += 1) {
    double dense[N * N] = {0}, ab[N * (6)], b[N], x[N];
    int ipiv[N];
    /* Diagonally dominant symmetric band matrix. */
    for (int j = 0; j < N; j++)
      for (int o = 0; o <= kd; o++) {
        double v = o == 0 ? 2.0 * kd + 1.5 + uniform() : uniform();
        if (j + o < N) {
          dense[(j + o) * N + j] = dense[j * N + j + o] = v;
          ab[j * (kd + 1) + o] = v;
        } else {
          ab[j * (kd + 1) + o] = 0.0;
        }
      }
    for (int i = 0; i < N; i++)
      b[i] = x[i] = uniform();
    AD_CHECK(ad_la_band_chol_factor(ab, N, kd) == AD_OK);
    AD_CHECK(ad_la_band_chol_solve(ab, N, kd, x) == AD_OK);
    AD_CHECK(ad_la_lu_factor(dense, N, ipiv, NULL) == AD_OK);
    AD_CHECK(ad_la_lu_solve(dense, N, ipiv, b, 1) == AD_OK);
    double e = 0;
    for (int i = 0; i < N; i++)
      e = fmax(e, fabs(x[i] - b[i]));
    AD_CHECK_MSG(e < 1e-12, "kd %d: %g", kd, e);
  }
  double ab[2 * 3] = {1.0, 2.0, 1.0, 0.0, 1.0, 0.0}; /* [[1,2,0],[2,1,0],[0,0,1]]: indefinite */
  AD_CHECK(ad_la_band_chol_factor(ab, 3, 1) == AD_ERR_SINGULAR);
}

static void test_small_spd(void)
{
  for (int n = 1; n <= 10; n++) {
    double m[100], a[100], lu[100], b[20], x[20];
    int ipiv[10];
    for (int i = 0; i < n * n; i++)
      m[i] = uniform();
    for (int i = 0; i < n; i++) /* A = M Mᵀ + I */
      for (int j = 0; j < n; j++) {
        double v = i == j ? 1.0 : 0.0;
        for (int k = 0; k < n; k++)
          v += m[i * n + k] * m[j * n + k];
        a[i * n + j] = lu[i * n + j] = v;
      }
    for (int i = 0; i < 2 * n; i++)
      b[i] = x[i] = uniform();
    AD_CHECK(ad_la_spd_solve(a, n, x, 2) == AD_OK);
    AD_CHECK(ad_la_lu_factor(lu, n, ipiv, NULL) == AD_OK);
    AD_CHECK(ad_la_lu_solve(lu, n, ipiv, b, 2) == AD_OK);
    double e = 0;
    for (int i = 0; i < 2 * n; i++)
      e = fmax(e, fabs(x[i] - b[i]));
    AD_CHECK_MSG(e < 1e-12, "n %d: %g", n, e);
  }
  double a[4] = {1.0, 2.0, 2.0, 1.0}, b[2] = {1.0, 1.0};
  AD_CHECK(ad_la_spd_solve(a, 2, b, 1) == AD_ERR_SINGULAR);
}

int main(void)
{
  AD_TEST_RUN(test_band);
  AD_TEST_RUN(test_small_spd);
  return ad_test_finish();
}
