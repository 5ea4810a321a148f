/* pnm.h — the binary portable-anymap formats shared by pgm.c (P5, grey)
 * and ppm.c (P6, RGB): header parsing, reading and writing of 8-bit
 * samples. Private to core/src/io. */
#ifndef ARMDYN_IO_PNM_H
#define ARMDYN_IO_PNM_H

#include "armdyn/status.h"

/* Writes `path` as binary PNM `magic` (5: grey, 6: RGB) of width × height
 * pixels (row-major, 1 or 3 bytes each, maxval 255). AD_ERR_IO. */
AdStatus ad_pnm_write(const char *path, int magic, int width, int height,
                      const unsigned char *pixels, AdError *err);

/* Reads a binary PNM of `magic` with maxval 255 ('#' comments allowed in
 * the header; sizes 1 … 65536): *pixels is malloc'd (width × height × 1 or
 * 3 bytes; free()). AD_ERR_IO, AD_ERR_PARSE (another format, bad header,
 * truncated data, each naming the file), AD_ERR_NOMEM. */
AdStatus ad_pnm_read(const char *path, int magic, int *width, int *height,
                     unsigned char **pixels, AdError *err);

#endif
