/* pgm.c — 8-bit grey images and binary PGM files (see image.h): the frames
 * the virtual lab renders for tracking tests and demo videos. */
#include "armdyn/image.h"

#include <ctype.h>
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
  ad_error_clear(err);
  FILE *f = fopen(path, "wb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
  fprintf(f, "P5\n%d %d\n255\n", img->width, img->height);
  size_t n = (size_t)img->width * (size_t)img->height;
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
    v = v * 10 + (c - '0');
    if (v > 1000000)
      return -1;
    c = fgetc(f);
  }
  if (c == EOF || !isspace(c))
    return -1; /* exactly one blank ends the header's last number */
  return v;
}

AdStatus ad_pgm_read(const char *path, AdImage8 **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  char magic[2];
  AdStatus st = AD_OK;
  if (fread(magic, 1, 2, f) != 2 || magic[0] != 'P' || magic[1] != '5') {
    fclose(f);
    return ad_error_set(err, AD_ERR_PARSE, "%s: not a binary PGM (P5) image", path);
  }
  long w = header_int(f), h = header_int(f), maxval = header_int(f);
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || maxval != 255) {
    fclose(f);
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: bad PGM header (width and height from 1 to 65536 and maxval 255 "
                        "expected)", path);
  }
  AdImage8 *img = ad_image8_new((int)w, (int)h, 0);
  if (!img) {
    fclose(f);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory for a %ld × %ld image", path, w, h);
  }
  size_t n = (size_t)w * (size_t)h;
  if (fread(img->pixels, 1, n, f) != n)
    st = ad_error_set(err, AD_ERR_PARSE, "%s: truncated PGM data (%zu bytes expected)", path, n);
  fclose(f);
  if (st != AD_OK) {
    ad_image8_free(img);
    return st;
  }
  *out = img;
  return AD_OK;
}
