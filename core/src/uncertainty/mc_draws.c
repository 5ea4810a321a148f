/* mc_draws.c — the Monte Carlo samples' normal draws, many at a time
 * (issue 16: a sample's 17 000 draws were 3.2 M of its 20.5 M
 * instructions, one glibc log and sincos per pair). The same numbers as n
 * calls of ad_rng_gauss (virtual_lab/rng.c) in a row, to rounding: the
 * same uniforms from the same stream (ad_rng_uniform_fill, in the same order), the
 * same Box–Muller transform (r = √(−2 ln u1), a = 2π u2; r cos a first,
 * r sin a the spare, kept in the AdRng as ad_rng_gauss keeps it), but the
 * logarithm, sine and cosine worked out here four pairs at a time by
 * their series (below), within about an ulp of glibc's
 * (core-unc-draws). So the samples, and the coverage, are those of the
 * scalar draws to rounding; the virtual lab's stream is not touched.
 *
 * No FMA (armdyn/simd.h): the AVX2 and SSE2 versions give the same bits.
 *
 * Pipeline position: the uncertainty stage's samples (mc_samples.c).
 */
#include "unc_internal.h"

#include "armdyn/simd.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

typedef double D4 __attribute__((vector_size(32)));
typedef int64_t I4 __attribute__((vector_size(32)));
typedef uint64_t U4 __attribute__((vector_size(32)));

#if defined(__GNUC__)
#define DRAWS_INLINE __attribute__((always_inline)) inline
#else
#define DRAWS_INLINE inline
#endif

/* Vectors by pointer and constants by macro: a 32-byte vector by value
 * would change the SSE2 build's ABI (as rts_filter_step.c). */
#define d4(x) ((D4){(x), (x), (x), (x)})
#define i4(x) ((I4){(x), (x), (x), (x)})

/* *p = c[0] z^(n−1) + … + c[n−1], by Horner's rule. */
static DRAWS_INLINE void horner(D4 *p, const D4 *z, const double *c, int n)
{
  D4 acc = d4(c[0]);
  for (int i = 1; i < n; i++)
    acc = acc * *z + c[i];
  *p = acc;
}

/* ln u for u in [2⁻⁵³, 1] (normal, positive): u = m 2ᵉ with m in
 * [√½, √2) by the bits (the bits of √½ subtracted, 1024·2⁵² added to
 * keep them positive: e the quotient by 2⁵², less 1024);
 * ln m = ln(1 + f) = 2 atanh s, s = f / (2 + f), |s| ≤ 0.172, written as
 * f − (f²/2 − s (f²/2 + R)) with R = Σ_{k≥1} 2 s²ᵏ / (2k + 1), k ≤ 11
 * (the next term below 2⁻⁶⁰ of the result), so that f, exact, carries the
 * result and the series only its correction; then + e ln 2 with ln 2 in
 * two parts (the first 45 bits, so e·ln2_hi is exact). */
static DRAWS_INLINE void log4(D4 *out, const D4 *up)
{
  D4 u = *up;
  const int64_t sqrt_half = 0x3fe6a09e667f3bcdLL; /* the bits of √½ */
  U4 b = (U4)u;
  I4 e = (I4)((b - (U4)i4(sqrt_half) + ((U4)i4(1024) << 52)) >> 52) - 1024;
  D4 m = (D4)(b - ((U4)e << 52));
  /* e as a double: 1.5·2⁵² + e, less 1.5·2⁵² (exact for |e| < 2⁵¹) */
  D4 ed = (D4)(e + (I4)d4(0x1.8p52)) - d4(0x1.8p52);
  D4 f = m - 1.0;
  D4 s = f / (2.0 + f), z = s * s;
  static const double atanh2[11] = {2.0 / 23.0, 2.0 / 21.0, 2.0 / 19.0, 2.0 / 17.0,
                                    2.0 / 15.0, 2.0 / 13.0, 2.0 / 11.0, 2.0 / 9.0,
                                    2.0 / 7.0,  2.0 / 5.0,  2.0 / 3.0};
  D4 R;
  horner(&R, &z, atanh2, 11);
  R = R * z;
  D4 hfsq = 0.5 * f * f;
  const double ln2_hi = 0x1.62e42fefa3900p-1, ln2_lo = 0x1.de6af278ece60p-46;
  *out = ed * ln2_hi - ((hfsq - (s * (hfsq + R) + ed * ln2_lo)) - f);
}

/* sin a and cos a for a in [0, 2π]: a = k π/2 + r, k the nearest integer
 * (by adding 1.5·2⁵²: its last bits are k mod 4), r by π/2 in three parts
 * (33, 33 and 53 bits: k·p1 and k·p2 exact, a − k·p1 exact), |r| ≲ π/4;
 * sin r and cos r by Taylor's series to r¹⁷ and r¹⁸ (the next terms below
 * 2⁻⁵⁶ of the result at π/4), cos as (1 − r²/2) with its rounding error
 * put back; then the quadrant k mod 4. */
static DRAWS_INLINE void sincos4(D4 *sn, D4 *cs, const D4 *ap)
{
  D4 a = *ap;
  const double p1 = 0x1.921fb54400000p+0, p2 = 0x1.0b4611a600000p-34,
               p3 = 0x1.3198a2e037073p-69;
  D4 t = a * 0x1.45f306dc9c883p-1 + 0x1.8p52; /* a · 2/π, rounded */
  I4 q = (I4)t & 3;
  D4 k = t - 0x1.8p52;
  D4 r = ((a - k * p1) - k * p2) - k * p3;
  D4 z = r * r;
  /* ±1/n!: sin's from 1/17! down to −1/3!, cos's from −1/18! to 1/4! */
  static const double sin_c[8] = {1.0 / 355687428096000.0, -1.0 / 1307674368000.0,
                                  1.0 / 6227020800.0,      -1.0 / 39916800.0,
                                  1.0 / 362880.0,          -1.0 / 5040.0,
                                  1.0 / 120.0,             -1.0 / 6.0};
  static const double cos_c[8] = {-1.0 / 6402373705728000.0, 1.0 / 20922789888000.0,
                                  -1.0 / 87178291200.0,      1.0 / 479001600.0,
                                  -1.0 / 3628800.0,          1.0 / 40320.0,
                                  -1.0 / 720.0,              1.0 / 24.0};
  D4 ps, pc;
  horner(&ps, &z, sin_c, 8);
  horner(&pc, &z, cos_c, 8);
  D4 s = r + r * z * ps;
  D4 hz = 0.5 * z, w = 1.0 - hz;
  D4 c = w + (((1.0 - w) - hz) + z * z * pc);
  /* quadrant q: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s) */
  I4 swap = (q & 1) == 1;
  I4 ss = (I4)s, cc = (I4)c;
  I4 sv = (swap & cc) | (~swap & ss), cv = (swap & ss) | (~swap & cc);
  const I4 sign = i4(INT64_MIN);
  I4 neg_s = ((q & 2) == 2), neg_c = (((q + 1) & 2) == 2);
  *sn = (D4)(sv ^ (neg_s & sign));
  *cs = (D4)(cv ^ (neg_c & sign));
}

/* n pairs (n % 4 == 0): c[i] = r cos a, s[i] = r sin a of u1[i], u2[i]. */
static DRAWS_INLINE void box_muller_body(double *c, double *s, const double *u1, const double *u2,
                                         size_t n)
{
  for (size_t i = 0; i < n; i += 4) {
    D4 a, b;
    memcpy(&a, u1 + i, sizeof a);
    memcpy(&b, u2 + i, sizeof b);
    D4 l, r;
    log4(&l, &a);
    l = -2.0 * l;
    for (int j = 0; j < 4; j++)
      r[j] = sqrt(l[j]);
    D4 sn, cs;
    b = 6.283185307179586476925 * b; /* 2π, as rng.c */
    sincos4(&sn, &cs, &b);
    D4 oc = r * cs, os = r * sn;
    memcpy(c + i, &oc, sizeof oc);
    memcpy(s + i, &os, sizeof os);
  }
}

#if AD_AVX2
AD_TARGET_AVX2 static void box_muller_avx2(double *c, double *s, const double *u1,
                                           const double *u2, size_t n)
{
  box_muller_body(c, s, u1, u2, n);
}
#endif

static void box_muller_sse2(double *c, double *s, const double *u1, const double *u2, size_t n)
{
  box_muller_body(c, s, u1, u2, n);
}

void ad_unc_box_muller(double *c, double *s, const double *u1, const double *u2, size_t n)
{
#if AD_AVX2
  if (ad_avx2()) {
    box_muller_avx2(c, s, u1, u2, n);
    return;
  }
#endif
  box_muller_sse2(c, s, u1, u2, n);
}

/* Pairs per batch (a multiple of 4). */
enum { DRAWS_BATCH = 64 };

void ad_unc_gauss_fill(double *out, size_t n, AdRng *rng)
{
  size_t i = 0;
  if (n > 0 && rng->has_spare) {
    out[i++] = rng->spare;
    rng->has_spare = 0;
  }
  double u[2 * DRAWS_BATCH], u1[DRAWS_BATCH], u2[DRAWS_BATCH], c[DRAWS_BATCH], s[DRAWS_BATCH];
  while (i < n) {
    size_t pairs = (n - i + 1) / 2;
    size_t m = pairs < DRAWS_BATCH ? pairs : DRAWS_BATCH;
    ad_rng_uniform_fill(rng, u, 2 * m); /* ad_rng_gauss's order: u1, u2, u1, … */
    for (size_t j = 0; j < m; j++) {
      u1[j] = 1.0 - u[2 * j]; /* (0, 1]: as rng.c */
      u2[j] = u[2 * j + 1];
    }
    size_t m4 = (m + 3) & ~(size_t)3;
    for (size_t j = m; j < m4; j++)
      u1[j] = 1.0, u2[j] = 0.0; /* padding, not used */
    ad_unc_box_muller(c, s, u1, u2, m4);
    for (size_t j = 0; j < m; j++) {
      out[i++] = c[j];
      if (i < n)
        out[i++] = s[j];
      else { /* an odd count: the pair's second is the stream's spare */
        rng->spare = s[j];
        rng->has_spare = 1;
      }
    }
  }
}
