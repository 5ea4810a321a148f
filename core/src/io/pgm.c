/* pgm.c — 8-bit grey images and binary PGM files (see image.h): the frames
 * the virtual lab renders for tracking tests and demo videos. */
#include "armdyn/image.h"

#include "pnm.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

AdImage8 *ad_image8_new(int width, int height, unsigned char fill)
{
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    return NULL;
  AdImage8 *img = malloc(sizeof *img);
  if (!img)
    return NULL;
  img->width = width;
  img->height = height;
  img->pixels = malloc((size_t)width * (size_t)height);
  if (!img->pixels) {
    free(img);
    return NULL;
  }
  memset(img->pixels, fill, (size_t)width * (size_t)height);
  return img;
}

void ad_image8_free(AdImage8 *img)
{
  if (!img)
    return;
  free(img->pixels);
  free(img);
}

AdStatus ad_pgm_write(const char *path, const AdImage8 *img, AdError *err)
{
  return ad_pnm_write(path, 5, img->width, img->height, img->pixels, err);
}

AdStatus ad_pgm_read(const char *path, AdImage8 **out, AdError *err)
{
  *out = NULL;
  AdImage8 *img = malloc(sizeof *img);
  if (!img)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  AdStatus st = ad_pnm_read(path, 5, &img->width, &img->height, &img->pixels, err);
  if (st != AD_OK) {
    free(img);
    return st;
  }
  *out = img;
  return AD_OK;
}
