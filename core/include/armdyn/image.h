/* image.h — 8-bit grey-level images and the PGM (portable grey map) file
 * format, for the virtual lab's rendered frames (cube, marker blobs) and
 * for tracking tests. Row-major, 0 black … 255 white, pixel (i, j) covers
 * u ∈ [i, i + 1), v ∈ [j, j + 1) (origin at the top-left corner). */
#ifndef ARMDYN_IMAGE_H
#define ARMDYN_IMAGE_H

#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int width, height;       /* px, > 0 */
  unsigned char *pixels;   /* width × height grey levels, row-major, owned */
} AdImage8;

/* A width × height image filled with `fill`; NULL when out of memory or a
 * size is not positive (or absurdly large). Free with ad_image8_free. */
AdImage8 *ad_image8_new(int width, int height, unsigned char fill);
void ad_image8_free(AdImage8 *img);

/* Writes a binary PGM (P5, maxval 255). AD_ERR_IO on failure. */
AdStatus ad_pgm_write(const char *path, const AdImage8 *img, AdError *err);

/* Reads a binary PGM with maxval 255 (comments allowed in the header).
 * AD_ERR_IO, AD_ERR_PARSE (not P5, bad header — sizes 1 … 65536 —, truncated
 * data), AD_ERR_NOMEM. */
AdStatus ad_pgm_read(const char *path, AdImage8 **out, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
