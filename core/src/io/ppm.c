/* ppm.c — 24-bit RGB images and binary PPM files (see image_rgb.h): the
 * frames a video decodes to and the frames the virtual lab renders for its
 * demo videos. Plain C (no libav), so any core stage can fill one. */
#include "armdyn/image_rgb.h"

#include "pnm.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

AdImageRGB *ad_image_rgb_new(int width, int height, unsigned char fill)
{
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    return NULL;
  AdImageRGB *img = malloc(sizeof *img);
  if (!img)
    return NULL;
  img->width = width;
  img->height = height;
  size_t n = (size_t)width * (size_t)height * 3;
  img->pixels = malloc(n);
  if (!img->pixels) {
    free(img);
    return NULL;
  }
  memset(img->pixels, fill, n);
  return img;
}

void ad_image_rgb_free(AdImageRGB *img)
{
  if (!img)
    return;
  free(img->pixels);
  free(img);
}

AdStatus ad_image_rgb_to_grey(AdImage8 *dst, const AdImageRGB *src, AdError *err)
{
  if (!dst || !src || dst->width != src->width || dst->height != src->height)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "grey image and RGB image differ in size");
  size_t n = (size_t)src->width * (size_t)src->height;
  const unsigned char *p = src->pixels;
  for (size_t i = 0; i < n; i++, p += 3)
    dst->pixels[i] = (unsigned char)((77u * p[0] + 150u * p[1] + 29u * p[2] + 128u) >> 8);
  return AD_OK;
}

AdStatus ad_ppm_write(const char *path, const AdImageRGB *img, AdError *err)
{
  return ad_pnm_write(path, 6, img->width, img->height, img->pixels, err);
}

AdStatus ad_ppm_read(const char *path, AdImageRGB **out, AdError *err)
{
  *out = NULL;
  AdImageRGB *img = malloc(sizeof *img);
  if (!img)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  AdStatus st = ad_pnm_read(path, 6, &img->width, &img->height, &img->pixels, err);
  if (st != AD_OK) {
    free(img);
    return st;
  }
  *out = img;
  return AD_OK;
}
