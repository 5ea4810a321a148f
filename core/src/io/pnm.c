/* pnm.c — binary PGM (P5) and PPM (P6) files, one reader and one writer
 * for both (pnm.h): the stills of the virtual lab, of `video frame` and of
 * the tracking tests. */
#include "pnm.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *format_name(int magic) { return magic == 5 ? "PGM" : "PPM"; }

AdStatus ad_pnm_write(const char *path, int magic, int width, int height,
                      const unsigned char *pixels, AdError *err)
{
  ad_error_clear(err);
  FILE *f = fopen(path, "wb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
  fprintf(f, "P%d\n%d %d\n255\n", magic, width, height);
  size_t n = (size_t)width * (size_t)height * (magic == 5 ? 1u : 3u);
  size_t w = fwrite(pixels, 1, n, f);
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

AdStatus ad_pnm_read(const char *path, int magic, int *width, int *height,
                     unsigned char **pixels, AdError *err)
{
  ad_error_clear(err);
  *pixels = NULL;
  const char *name = format_name(magic);
  FILE *f = fopen(path, "rb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  char m[2];
  if (fread(m, 1, 2, f) != 2 || m[0] != 'P' || m[1] != '0' + magic) {
    fclose(f);
    return ad_error_set(err, AD_ERR_PARSE, "%s: not a binary %s (P%d) image", path, name, magic);
  }
  long w = header_int(f), h = header_int(f), maxval = header_int(f);
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || maxval != 255) {
    fclose(f);
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: bad %s header (width and height from 1 to 65536 and maxval 255 "
                        "expected)", path, name);
  }
  size_t n = (size_t)w * (size_t)h * (magic == 5 ? 1u : 3u);
  unsigned char *px = malloc(n);
  if (!px) {
    fclose(f);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory for a %ld × %ld image", path, w, h);
  }
  if (fread(px, 1, n, f) != n) {
    fclose(f);
    free(px);
    return ad_error_set(err, AD_ERR_PARSE, "%s: truncated %s data (%zu bytes expected)", path,
                        name, n);
  }
  fclose(f);
  *width = (int)w;
  *height = (int)h;
  *pixels = px;
  return AD_OK;
}
