/* blob_find.c — the public blob search (track.h): "snap to blob" in the
 * digitiser and ad_blob_find. The options and the call are checked (a
 * clear message for each bad value), a scratch is allocated for the one
 * search, the detection of blob.c runs, and the blobs come back sorted:
 * best quality first for ad_blob_find, nearest first for ad_blob_snap.
 *
 * Pipeline position: over blob.c's ad_blob_detect (blob_detect.h); the
 * tracker calls ad_blob_detect itself with a scratch kept across frames.
 */
#include <math.h>
#include <stdlib.h>

#include "blob_detect.h"

AdBlobOptions ad_blob_default_options(void)
{
  AdBlobOptions o;
  o.polarity = AD_BLOB_BRIGHT;
  o.min_radius_px = 1.0;
  o.max_radius_px = 20.0;
  o.min_contrast = 25.0;
  return o;
}

AdStatus ad_blob_check_options(const AdBlobOptions *o, AdError *err)
{
  if (!o)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "No blob options were given.");
  if (o->polarity != AD_BLOB_BRIGHT && o->polarity != AD_BLOB_DARK)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Blob polarity %d is neither bright nor dark.",
                        (int)o->polarity);
  if (!(o->min_radius_px > 0 && o->min_radius_px <= o->max_radius_px && o->max_radius_px <= 100))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "Blob radius limits %g … %g px are not 0 < min ≤ max ≤ 100.",
                        o->min_radius_px, o->max_radius_px);
  if (!(o->min_contrast >= 1 && o->min_contrast <= 254))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Blob contrast %g is not within 1 … 254.",
                        o->min_contrast);
  return AD_OK;
}

static AdStatus check_call(const AdImage8 *img, double u, double v, double radius_px,
                           const AdBlobOptions *o, AdError *err)
{
  if (!img || !img->pixels || img->width <= 0 || img->height <= 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "The image to search for blobs is empty.");
  if (!isfinite(u) || !isfinite(v) || u < -1000 || v < -1000 || u > img->width + 1000.0 ||
      v > img->height + 1000.0)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "The blob search position (%g, %g) px is not near the image.", u, v);
  if (!(radius_px > 0 && radius_px <= 500))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "The blob search radius %g px is not in (0, 500].",
                        radius_px);
  return ad_blob_check_options(o, err);
}

/* a before b: best quality first (ties by distance), or nearest first. */
static int blob_before(const AdBlob *a, const AdBlob *b, double u, double v, int by_distance)
{
  if (!by_distance && a->quality != b->quality)
    return a->quality > b->quality;
  return hypot(a->u_px - u, a->v_px - v) < hypot(b->u_px - u, b->v_px - v);
}

/* Insertion sort: a handful of blobs, and qsort has no user pointer. */
static void sort_blobs(AdBlob *b, size_t n, double u, double v, int by_distance)
{
  for (size_t i = 1; i < n; i++) {
    AdBlob x = b[i];
    size_t j = i;
    for (; j > 0 && blob_before(&x, &b[j - 1], u, v, by_distance); j--)
      b[j] = b[j - 1];
    b[j] = x;
  }
}

static AdStatus find_sorted(AdBlob **blobs, size_t *n, const AdImage8 *img, double u, double v,
                            double radius_px, const AdBlobOptions *o, int by_distance,
                            AdError *err)
{
  AdStatus st = check_call(img, u, v, radius_px, o, err);
  if (st != AD_OK)
    return st;
  AdBlobScratch s;
  if (ad_blob_scratch_init(&s, ad_blob_region_pixels(radius_px, o)) != AD_OK)
    return ad_error_set(err, AD_ERR_NOMEM, "Out of memory searching for blobs.");
  size_t cap = 64;
  AdBlob *b = NULL;
  size_t found = 0;
  for (;;) {
    free(b);
    b = malloc(cap * sizeof *b);
    if (!b) {
      ad_blob_scratch_release(&s);
      return ad_error_set(err, AD_ERR_NOMEM, "Out of memory searching for blobs.");
    }
    found = ad_blob_detect(b, cap, img, u, v, radius_px, o, &s);
    if (found <= cap)
      break;
    cap = found;
  }
  ad_blob_scratch_release(&s);
  sort_blobs(b, found, u, v, by_distance);
  *blobs = b;
  *n = found;
  return AD_OK;
}

AdStatus ad_blob_find(AdBlob *out, size_t max_out, size_t *n_found, const AdImage8 *img,
                      double u_px, double v_px, double radius_px, const AdBlobOptions *options,
                      AdError *err)
{
  AdBlob *b = NULL;
  size_t n = 0;
  AdStatus st = find_sorted(&b, &n, img, u_px, v_px, radius_px, options, 0, err);
  if (st != AD_OK)
    return st;
  for (size_t k = 0; k < n && k < max_out; k++)
    out[k] = b[k];
  if (n_found)
    *n_found = n;
  free(b);
  return AD_OK;
}

AdStatus ad_blob_snap(AdBlob *out, int *found, const AdImage8 *img, double u_px, double v_px,
                      double radius_px, const AdBlobOptions *options, AdError *err)
{
  AdBlob *b = NULL;
  size_t n = 0;
  AdStatus st = find_sorted(&b, &n, img, u_px, v_px, radius_px, options, 1, err);
  if (st != AD_OK)
    return st;
  *found = n > 0;
  if (n > 0)
    *out = b[0];
  free(b);
  return AD_OK;
}
