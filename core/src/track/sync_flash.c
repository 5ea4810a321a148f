/* sync_flash.c — the frame offset of two cameras from a flash both saw
 * (sync.h): per frame the mean brightness, in each series the onset of
 * the largest rise, the offset their difference.
 *
 * Onset model: a frame exposed over [n, n + 1) frames that the flash
 * lights from time τ on is brighter by H · (n + 1 − τ) while τ falls in
 * it, by H after. So the first frame above the background by a fraction
 * f of H gives τ = n + 1 − f: a sub-frame onset that two cameras with
 * different phases still agree on.
 */
#include <math.h>
#include <stdlib.h>

#include "armdyn/sync.h"

double ad_sync_frame_brightness(const AdImage8 *img)
{
  if (!img || !img->pixels || img->width <= 0 || img->height <= 0)
    return NAN;
  size_t n = (size_t)img->width * (size_t)img->height;
  unsigned long long s = 0;
  for (size_t i = 0; i < n; i++)
    s += img->pixels[i];
  return (double)s / (double)n;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y ? 1 : 0;
}

/* Median of x[0 … n) (n ≤ 8), copied. */
static double median_small(const double *x, size_t n)
{
  double t[8];
  for (size_t i = 0; i < n; i++)
    t[i] = x[i];
  qsort(t, n, sizeof *t, cmp_double);
  return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

AdStatus ad_sync_flash_find(double *frame, double *confidence, const double *b, size_t n,
                            AdError *err)
{
  if (!b || n < 3)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "A flash needs a brightness series of ≥ 3 frames.");
  for (size_t i = 0; i < n; i++)
    if (!isfinite(b[i]))
      return ad_error_set(err, AD_ERR_BAD_INPUT, "The brightness of frame %zu is not finite.", i);
  size_t peak = 1;
  for (size_t i = 2; i < n; i++)
    if (b[i] - b[i - 1] > b[peak] - b[peak - 1])
      peak = i;
  double rise = b[peak] - b[peak - 1];
  if (!(rise > 0))
    return ad_error_set(err, AD_ERR_DEGENERATE, "No frame is brighter than the one before it.");
  /* Background before, level after (robust to one partly lit frame). */
  size_t b0 = peak >= 6 ? peak - 6 : 0, b1 = peak >= 2 ? peak - 1 : peak; /* [b0, b1) */
  double bg = b1 > b0 ? median_small(b + b0, b1 - b0) : b[peak - 1];
  double top = b[peak];
  if (peak + 1 < n && b[peak + 1] > top)
    top = b[peak + 1];
  double h = top - bg;
  if (!(h > 0))
    return ad_error_set(err, AD_ERR_DEGENERATE, "No rise in brightness stands out.");
  size_t j = peak;
  if (peak >= 2 && b[peak - 1] - bg > 0.1 * h)
    j = peak - 1; /* the flash began during frame peak − 1 */
  else if (b[peak] - bg < 0.9 * h)
    j = peak;     /* began during frame peak */
  double f = (b[j] - bg) / h;
  f = f < 0 ? 0 : f > 1 ? 1 : f;
  *frame = (double)j + 1.0 - f;
  /* Confidence: the rise against frame-to-frame noise and the next rise. */
  double *d = malloc((n - 1) * sizeof *d);
  if (!d)
    return ad_error_set(err, AD_ERR_NOMEM, "Out of memory finding a flash.");
  double second = 0.0;
  for (size_t i = 1; i < n; i++) {
    d[i - 1] = fabs(b[i] - b[i - 1]);
    if ((i + 2 < peak || i > peak + 2) && b[i] - b[i - 1] > second)
      second = b[i] - b[i - 1];
  }
  qsort(d, n - 1, sizeof *d, cmp_double);
  double noise = 1.4826 * d[(n - 1) / 2];
  free(d);
  double c = 1.0 - fmax(second, 3.0 * noise) / h;
  *confidence = c < 0 ? 0 : c > 1 ? 1 : c;
  return AD_OK;
}

AdStatus ad_sync_flash(AdSyncResult *out, const double *brightness_a, size_t n_a,
                       const double *brightness_b, size_t n_b, double frame_rate_hz,
                       AdError *err)
{
  if (!(frame_rate_hz > 0 && frame_rate_hz <= 10000))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Frame rate %g Hz is not valid.", frame_rate_hz);
  double fa, fb, ca, cb;
  AdStatus st = ad_sync_flash_find(&fa, &ca, brightness_a, n_a, err);
  if (st != AD_OK)
    return st;
  st = ad_sync_flash_find(&fb, &cb, brightness_b, n_b, err);
  if (st != AD_OK)
    return st;
  out->offset_frames = fa - fb;
  out->offset_s = out->offset_frames / frame_rate_hz;
  out->offset_frames_rounded = lround(out->offset_frames);
  out->confidence = fmin(ca, cb);
  out->correlation = NAN;
  return AD_OK;
}
