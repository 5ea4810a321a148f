/* ppm.c — 24-bit RGB images and binary PPM files (see image_rgb.h): the
 * frames a video decodes to and the frames the virtual lab renders for its
 * demo videos. Plain C (no libav), so any core stage can fill one. */
#include "armdyn/image_rgb.h"

#include <ctype.h>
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
  ad_error_clear(err);
  FILE *f = fopen(path, "wb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
  fprintf(f, "P6\n%d %d\n255\n", img->width, img->height);
  size_t n = (size_t)img->width * (size_t)img->height * 3;
  size_t w = fwrite(img->pixels, 1, n, f);
  int bad = ferror(f) || w != n;
  if (fclose(f) != 0 || bad)
    return ad_error_set(err, AD_ERR_IO, "%s: write error (disk full?)", path);
  return AD_OK;
}

/* Next header integer, skipping blanks and '#' comments; -1 on failure. */
static long header_int(FILE *f)
{
  int c = fgetc(f);
  for (;;) {
    while (c != EOF && isspace(c))
      c = fgetc(f);
    if (c != '#')
      break;
    while (c != EOF && c != '\n')
      c = fgetc(f);
  }
  if (c == EOF || !isdigit(c))
    return -1;
  long v = 0;
  while (c != EOF && isdigit(c)) {
    if (v > 1000000)
      return -1;
    v = v * 10 + (c - '0');
    c = fgetc(f);
  }
  if (c == EOF || !isspace(c))
    return -1; /* exactly one blank ends the header's last number */
  return v;
}

AdStatus ad_ppm_read(const char *path, AdImageRGB **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  char magic[2];
  if (fread(magic, 1, 2, f) != 2 || magic[0] != 'P' || magic[1] != '6') {
    fclose(f);
    return ad_error_set(err, AD_ERR_PARSE, "%s: not a binary PPM (P6) image", path);
  }
  long w = header_int(f), h = header_int(f), maxval = header_int(f);
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || maxval != 255) {
    fclose(f);
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: bad PPM header (width and height from 1 to 65536 and maxval 255 "
                        "expected)", path);
  }
  AdImageRGB *img = ad_image_rgb_new((int)w, (int)h, 0);
  if (!img) {
    fclose(f);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory for a %ld × %ld image", path, w, h);
  }
  size_t n = (size_t)w * (size_t)h * 3;
  AdStatus st = AD_OK;
  if (fread(img->pixels, 1, n, f) != n)
    st = ad_error_set(err, AD_ERR_PARSE, "%s: truncated PPM data (%zu bytes expected)", path, n);
  fclose(f);
  if (st != AD_OK) {
    ad_image_rgb_free(img);
    return st;
  }
  *out = img;
  return AD_OK;
}
