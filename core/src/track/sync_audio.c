/* sync_audio.c — the frame offset of two cameras from their audio tracks
 * (sync.h): onset envelopes, their cross-correlation by FFT summed over a
 * few ms, the peak refined by a parabola, and how much it stands out.
 *
 * Where it sits: `armdyn-cli sync --method audio` and the digitiser's
 * sync step feed it the decoded mono tracks (media.h).
 *
 * The envelope is the rise of the log energy from one hop to the next,
 * half-wave rectified, less the track's own flicker: a clap is a rise of tens of dB within a hop in
 * both tracks whatever the two microphones' gains, and steady noise or
 * speech rises little. Hops are placed by time, so tracks at different
 * sample rates give envelopes on the same grid.
 */
#include <math.h>
#include <stdlib.h>

#include "armdyn/sync.h"

AdSyncOptions ad_sync_default_options(void)
{
  AdSyncOptions o = {.max_offset_s = 10.0, .hop_s = 0.001};
  return o;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y ? 1 : 0;
}

/* The onset envelope of x (n samples at rate) on hops of hop_s: env gets
 * n_env values; returns 0, or -1 when out of memory. */
static int envelope(double **env, size_t *n_env, const float *x, size_t n, double rate,
                    double hop_s)
{
  double hop = rate * hop_s;
  size_t m = (size_t)floor((double)n / hop);
  double *e = calloc(m > 0 ? m : 1, sizeof *e);
  if (!e)
    return -1;
  size_t i = 0;
  double prev = 0.0;
  for (size_t h = 0; h < m; h++) {
    size_t end = (size_t)floor((double)(h + 1) * hop);
    double s = 0.0;
    size_t c = 0;
    for (; i < end && i < n; i++, c++)
      s += (double)x[i] * (double)x[i];
    double level = 10.0 * log10(s / (double)(c ? c : 1) + 1e-12); /* dB */
    e[h] = h > 0 && level > prev ? level - prev : 0.0;
    prev = level;
  }
  /* Keep only rises that stand out of the track's own noise (median + 3
   * robust deviations of the rises): a steady noise's hop-to-hop flicker
   * of ~1 dB would otherwise give every lag the same large correlation. */
  double *tmp = malloc((m > 0 ? m : 1) * sizeof *tmp);
  if (!tmp) {
    free(e);
    return -1;
  }
  size_t np = 0;
  for (size_t h = 0; h < m; h++)
    if (e[h] > 0)
      tmp[np++] = e[h];
  qsort(tmp, np, sizeof *tmp, cmp_double);
  double med = np ? tmp[np / 2] : 0.0;
  for (size_t h = 0; h < np; h++)
    tmp[h] = fabs(tmp[h] - med);
  qsort(tmp, np, sizeof *tmp, cmp_double);
  double cut = med + 3.0 * 1.4826 * (np ? tmp[np / 2] : 0.0);
  free(tmp);
  for (size_t h = 0; h < m; h++)
    e[h] = e[h] > cut ? e[h] - cut : 0.0;
  *env = e;
  *n_env = m;
  return 0;
}

/* In-place radix-2 FFT of n (a power of 2) complex values; inverse
 * (unscaled) when sign = +1. */
static void fft(double *re, double *im, size_t n, int sign)
{
  for (size_t i = 1, j = 0; i < n; i++) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i]; re[i] = re[j]; re[j] = t;
      t = im[i]; im[i] = im[j]; im[j] = t;
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    double ang = sign * 2.0 * 3.14159265358979323846 / (double)len;
    double wr = cos(ang), wi = sin(ang);
    for (size_t i = 0; i < n; i += len) {
      double cr = 1.0, ci = 0.0;
      for (size_t k = 0; k < len / 2; k++) {
        size_t a = i + k, b = i + k + len / 2;
        double xr = re[b] * cr - im[b] * ci, xi = re[b] * ci + im[b] * cr;
        re[b] = re[a] - xr, im[b] = im[a] - xi;
        re[a] += xr, im[a] += xi;
        double t = cr * wr - ci * wi;
        ci = cr * wi + ci * wr;
        cr = t;
      }
    }
  }
}

static AdStatus check_track(const float *x, size_t n, double rate, const char *name,
                            AdError *err)
{
  if (!x || !(rate >= 1000 && rate <= 1e6))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Audio track %s: no samples or a rate of %g Hz "
                                               "(1 kHz … 1 MHz expected).", name, rate);
  if ((double)n < 0.1 * rate)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Audio track %s is shorter than 0.1 s.", name);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return ad_error_set(err, AD_ERR_BAD_INPUT, "Audio track %s: sample %zu is not finite.",
                          name, i);
  return AD_OK;
}

AdStatus ad_sync_audio(AdSyncResult *out, const float *a, size_t n_a, double rate_a_hz,
                       const float *b, size_t n_b, double rate_b_hz, double frame_rate_hz,
                       const AdSyncOptions *options, AdError *err)
{
  AdSyncOptions o = options ? *options : ad_sync_default_options();
  if (!(o.hop_s >= 1e-4 && o.hop_s <= 0.05 && o.max_offset_s > 0 && o.max_offset_s <= 3600))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Sync options out of range (hop 0.1 … 50 ms, "
                                               "offset up to 1 h).");
  if (!(frame_rate_hz > 0 && frame_rate_hz <= 10000))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Frame rate %g Hz is not valid.", frame_rate_hz);
  AdStatus st = check_track(a, n_a, rate_a_hz, "A", err);
  if (st == AD_OK)
    st = check_track(b, n_b, rate_b_hz, "B", err);
  if (st != AD_OK)
    return st;
  double *ea = NULL, *eb = NULL, *re = NULL, *im = NULL, *re2 = NULL, *im2 = NULL;
  size_t na = 0, nb = 0;
  st = AD_ERR_NOMEM;
  if (envelope(&ea, &na, a, n_a, rate_a_hz, o.hop_s) != 0 ||
      envelope(&eb, &nb, b, n_b, rate_b_hz, o.hop_s) != 0)
    goto done;
  size_t n = 1;
  while (n < na + nb)
    n <<= 1;
  re = calloc(n, sizeof *re), im = calloc(n, sizeof *im);
  re2 = calloc(n, sizeof *re2), im2 = calloc(n, sizeof *im2);
  if (!re || !im || !re2 || !im2)
    goto done;
  double saa = 0, sbb = 0;
  for (size_t i = 0; i < na; i++)
    re[i] = ea[i], saa += ea[i] * ea[i];
  for (size_t i = 0; i < nb; i++)
    re2[i] = eb[i], sbb += eb[i] * eb[i];
  if (!(saa > 0) || !(sbb > 0)) {
    st = ad_error_set(err, AD_ERR_DEGENERATE, "Audio track %s has no sound onset to align.",
                      saa > 0 ? "B" : "A");
    goto done;
  }
  /* r[k] = Σ a[i] b[i − k] = IFFT(A · conj(B))[k]: peak at k = i_A − i_B. */
  fft(re, im, n, -1);
  fft(re2, im2, n, -1);
  for (size_t i = 0; i < n; i++) {
    double xr = re[i] * re2[i] + im[i] * im2[i], xi = im[i] * re2[i] - re[i] * im2[i];
    re[i] = xr, im[i] = xi;
  }
  fft(re, im, n, +1);
  long kmax = (long)floor(o.max_offset_s / o.hop_s);
  long lo = -(long)nb + 1, hi = (long)na - 1;
  lo = lo < -kmax ? -kmax : lo;
  hi = hi > kmax ? kmax : hi;
#define R(k) (re[(size_t)((k) < 0 ? (long)n + (k) : (k))] / (double)n)
  /* The correlation summed over ±tol with triangular weights: one session
   * file's takes each carry a clap, and their pairs' lags scatter by a few
   * ms (each joined take's sound re-encoded, video_join.c), so at the hop
   * resolution they fall in different bins, where one pairing of two loud
   * claps at a wrong lag could outweigh each of them. 6 ms stays well
   * inside a frame (16.7 ms at 60 Hz). */
  long tol = (long)floor(0.006 / o.hop_s); /* 0 for hops over 6 ms: no sum */
  long ns = hi - lo + 1;
  double *sm = calloc((size_t)(ns > 0 ? ns : 1), sizeof *sm);
  if (!sm)
    goto done;
  for (long k = lo; k <= hi; k++) {
    double acc = 0.0;
    for (long j = -tol; j <= tol; j++)
      if (k + j >= lo && k + j <= hi)
        acc += (1.0 - (double)labs(j) / (double)(tol + 1)) * R(k + j);
    sm[k - lo] = acc;
  }
#define S(k) (sm[(k) - lo])
  long best = lo;
  for (long k = lo; k <= hi; k++)
    if (S(k) > S(best))
      best = k;
  double peak = S(best);
  if (!(peak > 0)) {
    free(sm);
    st = ad_error_set(err, AD_ERR_DEGENERATE, "The audio tracks have no onset in common.");
    goto done;
  }
  double frac = 0.0;
  if (best > lo && best < hi) {
    double ym = S(best - 1), yp = S(best + 1), den = ym - 2.0 * peak + yp;
    if (den < 0)
      frac = 0.5 * (ym - yp) / den;
  }
  long away = (long)ceil(0.05 / o.hop_s);
  double second = 0.0;
  for (long k = lo; k <= hi; k++)
    if (labs(k - best) > away && S(k) > second)
      second = S(k);
  double raw_peak = 0.0; /* the correlation's own largest value within ±tol */
  for (long k = best - tol; k <= best + tol; k++)
    if (k >= lo && k <= hi && R(k) > raw_peak)
      raw_peak = R(k);
  free(sm);
#undef S
#undef R
  out->offset_s = ((double)best + frac) * o.hop_s;
  out->offset_frames = out->offset_s * frame_rate_hz;
  out->offset_frames_rounded = lround(out->offset_frames);
  out->confidence = fmax(0.0, fmin(1.0, 1.0 - second / peak));
  out->correlation = raw_peak / sqrt(saa * sbb);
  st = AD_OK;
done:
  if (st == AD_ERR_NOMEM)
    ad_error_set(err, st, "Out of memory aligning the audio tracks.");
  free(ea), free(eb), free(re), free(im), free(re2), free(im2);
  return st;
}
