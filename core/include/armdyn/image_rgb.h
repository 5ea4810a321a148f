/* image_rgb.h — 24-bit RGB images (8 bits per channel) and the binary PPM
 * file format: the frames a video decodes to (media.h) and the frames the
 * virtual lab renders for its demo videos. Plain C, part of core proper (no
 * libav), so that any stage can fill one.
 *
 * Pixel convention (as image.h): row-major, origin at the top-left corner,
 * u right, v down; pixel (i, j) covers u ∈ [i, i + 1), v ∈ [j, j + 1), so
 * u = 0.5 is the centre of the first pixel column. Channel c ∈ {0 R, 1 G,
 * 2 B} of pixel (i, j) is pixels[3 * (j * width + i) + c]. */
#ifndef ARMDYN_IMAGE_RGB_H
#define ARMDYN_IMAGE_RGB_H

#include "armdyn/image.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int width, height;       /* px, > 0 */
  unsigned char *pixels;   /* width × height × 3 (R, G, B), row-major, no padding, owned */
} AdImageRGB;

/* A width × height image, every channel set to `fill`; NULL when out of
 * memory or a size is not in 1 … 65536. Free with ad_image_rgb_free. */
AdImageRGB *ad_image_rgb_new(int width, int height, unsigned char fill);
void ad_image_rgb_free(AdImageRGB *img);

/* Grey levels of `src` into `dst` (same size, else AD_ERR_BAD_INPUT):
 * Y = (77 R + 150 G + 29 B + 128) / 256 (the BT.601 luma weights). */
AdStatus ad_image_rgb_to_grey(AdImage8 *dst, const AdImageRGB *src, AdError *err);

/* Writes a binary PPM (P6, maxval 255). AD_ERR_IO on failure. */
AdStatus ad_ppm_write(const char *path, const AdImageRGB *img, AdError *err);

/* Reads a binary PPM with maxval 255 (comments allowed in the header).
 * AD_ERR_IO, AD_ERR_PARSE (not P6, bad header, truncated data), AD_ERR_NOMEM. */
AdStatus ad_ppm_read(const char *path, AdImageRGB **out, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
