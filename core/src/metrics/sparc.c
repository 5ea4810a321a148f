/* sparc.c — SPARC, the spectral arc length smoothness of a speed profile
 * (Balasubramanian, Melendez-Calderon, Roby-Brami & Burdet 2015, J
 * NeuroEng Rehabil 12:112), with its FFT.
 *
 * Pipeline position: metrics (metrics.h has the definition: zero padding
 * to 2^(ceil(log2 n) + pad_level), magnitude normalised at 0 Hz, adaptive
 * cut-off = the last line ≤ 10 Hz with magnitude ≥ 0.05, arc length with
 * the frequency axis normalised by that cut-off).
 *
 * The signal is real: its N-point spectrum comes from one N/2-point
 * complex FFT of z[k] = x[2k] + i x[2k+1] (X[k] = (Z[k] + Z*[N/2−k])/2
 * − (i/2) e^(−2πik/N) (Z[k] − Z*[N/2−k])), and only the lines up to the
 * cut-off are unpacked. Iterative radix-2 FFT, twiddles by the stable
 * trigonometric recurrence (one sin/cos pair per stage).
 */
#include "armdyn/metrics.h"

#include <math.h>
#include <string.h>

static size_t padded_length(size_t n, int pad_level)
{
  size_t p = 1;
  while (p < n)
    p <<= 1;
  for (int k = 0; k < pad_level; k++)
    p <<= 1;
  return p < 4 ? 4 : p;
}

size_t ad_sparc_work_size(size_t n, int pad_level)
{
  /* N/2 complex values = N doubles, then up to N/2 + 1 magnitudes. */
  size_t N = padded_length(n, pad_level < 0 ? 0 : pad_level);
  return N + N / 2 + 1;
}

/* In-place forward FFT of m complex values (interleaved re, im), m a power
 * of 2. */
static void fft(double *z, size_t m)
{
  for (size_t i = 1, j = 0; i < m; i++) {
    size_t bit = m >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j |= bit;
    if (i < j) {
      double tr = z[2 * i], ti = z[2 * i + 1];
      z[2 * i] = z[2 * j];
      z[2 * i + 1] = z[2 * j + 1];
      z[2 * j] = tr;
      z[2 * j + 1] = ti;
    }
  }
  for (size_t len = 2; len <= m; len <<= 1) {
    double theta = -2.0 * AD_PI / (double)len;
    double s = sin(0.5 * theta);
    double alpha = -2.0 * s * s, beta = sin(theta); /* w ← w + w (alpha + i beta) */
    double wr = 1.0, wi = 0.0;
    size_t half = len >> 1;
    for (size_t j = 0; j < half; j++) {
      for (size_t i = j; i < m; i += len) {
        size_t k = i + half;
        double xr = z[2 * k] * wr - z[2 * k + 1] * wi;
        double xi = z[2 * k] * wi + z[2 * k + 1] * wr;
        z[2 * k] = z[2 * i] - xr;
        z[2 * k + 1] = z[2 * i + 1] - xi;
        z[2 * i] += xr;
        z[2 * i + 1] += xi;
      }
      double t = wr;
      wr += t * alpha - wi * beta;
      wi += wi * alpha + t * beta;
    }
  }
}

/* |X[k]| for k = 0..kmax of the real N-point signal from its packed
 * half-length FFT z: X[k] = E[k] − (i/2) W^k D[k], E = (Z[k] + Z*[N/2−k])/2,
 * D = Z[k] − Z*[N/2−k], W = e^(−2πi/N) (powers by recurrence, reseeded
 * every 64 lines). */
static void magnitudes(double *mag, const double *z, size_t N, size_t kmax)
{
  size_t h = N / 2;
  double wr = 1.0, wi = 0.0, c1 = cos(-2.0 * AD_PI / (double)N), s1 = sin(-2.0 * AD_PI / (double)N);
  for (size_t k = 0; k <= kmax; k++) {
    if (k % 64 == 0) {
      double ang = -2.0 * AD_PI * (double)k / (double)N;
      wr = cos(ang);
      wi = sin(ang);
    }
    size_t a = k % h, b = (h - k % h) % h;
    double zr = z[2 * a], zi = z[2 * a + 1];
    double cr = z[2 * b], ci = -z[2 * b + 1]; /* conj Z[N/2 − k] */
    double er = 0.5 * (zr + cr), ei = 0.5 * (zi + ci);
    double dr = zr - cr, di = zi - ci;
    double pr = wr * dr - wi * di, pi = wr * di + wi * dr; /* W^k D */
    double xr = er + 0.5 * pi, xi = ei - 0.5 * pr;
    mag[k] = sqrt(xr * xr + xi * xi);
    double t = wr;
    wr = t * c1 - wi * s1;
    wi = t * s1 + wi * c1;
  }
}

double ad_sparc(const double *speed, size_t n, double rate_hz, double fmax_hz,
                double threshold, int pad_level, double *work)
{
  if (n < 8 || !(rate_hz > 0))
    return NAN;
  size_t N = padded_length(n, pad_level < 0 ? 0 : pad_level);
  memset(work, 0, sizeof(double) * N);
  for (size_t i = 0; i < n; i++)
    work[i] = speed[i]; /* z[k] = x[2k] + i x[2k+1], zero padded */
  fft(work, N / 2);
  double df = rate_hz / (double)N;
  size_t kmax = (size_t)floor(fmax_hz / df + 1e-9);
  if (kmax > N / 2)
    kmax = N / 2;
  double *mag = work + N;
  magnitudes(mag, work, N, kmax);
  double m0 = mag[0];
  if (!(m0 > 0.0))
    return NAN;
  /* Adaptive cut-off: the last line up to fmax above the threshold. */
  size_t kc = 0;
  for (size_t k = 1; k <= kmax; k++)
    if (mag[k] / m0 >= threshold)
      kc = k;
  if (kc == 0)
    return NAN;
  double fc = (double)kc * df, len = 0.0, prev = 1.0, a = df / fc;
  for (size_t k = 1; k <= kc; k++) {
    double v = mag[k] / m0, b = v - prev;
    len += sqrt(a * a + b * b);
    prev = v;
  }
  return -len;
}
