/* The Monte Carlo samples' batched normal draws (mc_draws.c) against the
 * scalar ones they replace (ad_rng_gauss, glibc's log and sincos):
 *  1. ad_unc_gauss_fill(n) on a stream = n ad_rng_gauss calls on a copy of
 *     it, to rounding (each within 8·2⁻⁵³ of max(1, |x|), a few ulps), over counts odd
 *     and even and a spare waiting or not; the two streams' states equal
 *     after (the generator, the spare flag, the spare to rounding), so the
 *     draws that follow (the anthropometry's) are the same;
 *  2. the transform at its ends and across (0, 1]²: u1 = 1 (r = 0),
 *     u1 = 2⁻⁵³ (the largest r), u2 at the quadrants' edges, against
 *     log, sqrt, cos and sin from libm;
 *  3. the SSE2 version gives the AVX2 version's bits (no FMA).
 * Cheap (about 10⁵ draws). */
#include "ad_test.h"
#include "armdyn/simd.h"
#include "unc_internal.h"

#include <math.h>
#include <string.h>

/* |a − b| over max(1, |b|), in units of 2⁻⁵³. */
static double ulps(double a, double b)
{
  return fabs(a - b) / fmax(1.0, fabs(b)) * 0x1.0p53;
}

static void test_fill(void)
{
  static const size_t counts[] = {0, 1, 2, 3, 7, 8, 9, 127, 128, 129, 1001, 16201};
  double worst = 0.0;
  static double out[16202];
  for (int seed = 1; seed <= 4; seed++)
    for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++)
      for (int spare = 0; spare < 2; spare++) {
        AdRng a, b;
        ad_rng_seed(&a, (uint64_t)seed * 7919u + k);
        if (spare)
          (void)ad_rng_gauss(&a); /* leaves a spare */
        b = a;
        size_t n = counts[k];
        ad_unc_gauss_fill(out, n, &a);
        int same = 1;
        for (size_t i = 0; i < n; i++) {
          double x = ad_rng_gauss(&b);
          worst = fmax(worst, ulps(out[i], x));
          same = same && ulps(out[i], x) <= 8.0;
        }
        AD_CHECK_MSG(same, "seed %d, %zu draws, spare %d: not ad_rng_gauss's", seed, n, spare);
        AD_CHECK_MSG(memcmp(a.s, b.s, sizeof a.s) == 0 && a.has_spare == b.has_spare,
                     "seed %d, %zu draws, spare %d: the stream left elsewhere", seed, n, spare);
        AD_CHECK(!a.has_spare || ulps(a.spare, b.spare) <= 8.0);
        /* the draws after it: the same stream */
        AD_CHECK(ulps(ad_rng_gauss(&a), ad_rng_gauss(&b)) <= 8.0);
      }
  printf("1. batched against ad_rng_gauss: worst %.2f × 2^-53 of max(1, |x|)\n", worst);
}

static void test_transform(void)
{
  enum { NP = 4096 };
  static double u1[NP], u2[NP], c[NP], s[NP];
  AdRng rng;
  ad_rng_seed(&rng, 99);
  for (int i = 0; i < NP; i++) {
    u1[i] = 1.0 - ad_rng_uniform(&rng);
    u2[i] = ad_rng_uniform(&rng);
  }
  /* the ends: r = 0 and the largest r; a at multiples of π/4 */
  u1[0] = 1.0, u1[1] = 0x1.0p-53, u1[2] = 0x1.0p-53, u1[3] = 1.0 - 0x1.0p-53;
  for (int q = 0; q < 8; q++) {
    u2[4 + 2 * q] = q / 8.0;
    u2[5 + 2 * q] = nextafter(q / 8.0, 0.0);
  }
  u2[1] = 0.0, u2[2] = 0.25;
  ad_unc_box_muller(c, s, u1, u2, NP);
  double worst = 0.0;
  for (int i = 0; i < NP; i++) {
    double r = sqrt(-2.0 * log(u1[i])), a = 6.283185307179586476925 * u2[i];
    worst = fmax(worst, fmax(ulps(c[i], r * cos(a)), ulps(s[i], r * sin(a))));
  }
  AD_CHECK_MSG(worst <= 8.0, "the transform is %.2f × 2^-53 from libm's", worst);
  AD_CHECK(c[0] == 0.0 && s[0] == 0.0);
  AD_CHECK_REL(c[1], sqrt(106.0 * log(2.0)), 1e-15, 0.0);
  printf("2. the transform against libm: worst %.2f × 2^-53 of max(1, |x|)\n", worst);

  /* 3. SSE2 against AVX2 */
  static double c2[NP], s2[NP];
  ad_avx2_allow(0);
  ad_unc_box_muller(c2, s2, u1, u2, NP);
  ad_avx2_allow(1);
  AD_CHECK(memcmp(c, c2, sizeof c) == 0 && memcmp(s, s2, sizeof s) == 0);
}

int main(void)
{
  AD_TEST_RUN(test_fill);
  AD_TEST_RUN(test_transform);
  return ad_test_finish();
}
