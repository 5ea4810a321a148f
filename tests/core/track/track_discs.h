/* track_discs.h — test images of round markers for the track tests
 * (test_blob_fit.c, test_tracker_merge.c): discs drawn by 8 × 8
 * supersampling and a separable Gaussian blur (not the blob fit's erfc edge
 * model), on a sloping grey background with Gaussian noise, 8-bit.
 * Header-only, for tests. */
#ifndef TRACK_DISCS_H
#define TRACK_DISCS_H

#include <math.h>
#include <stdlib.h>

#include "armdyn/rng.h"

typedef struct {
  int w, h;
  double bg0, bgu, bgv; /* background grey: bg0 + bgu·x + bgv·y */
  double amp;           /* a disc's brightness above it */
  double blur;          /* Gaussian edge blur, px (≤ 5) */
  double noise;         /* SD of the Gaussian noise, grey levels */
  int front;            /* 1: where discs overlap a pixel is lit once; 0: added */
} TdScene;

/* Draws n discs (centres uv[2k], uv[2k+1], radii r[k]) into px (w × h). */
static inline void td_draw(unsigned char *px, const TdScene *sc, size_t n, const double *uv,
                           const double *r, AdRng *rng)
{
  enum { SS = 8 };
  const int W = sc->w, H = sc->h;
  double *cov = calloc((size_t)W * H, sizeof *cov), *tmp = calloc((size_t)W * H, sizeof *tmp);
  if (!cov || !tmp) {
    free(cov);
    free(tmp);
    return;
  }
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++)
      for (size_t k = 0; k < n; k++) {
        if (hypot(x + 0.5 - uv[2 * k], y + 0.5 - uv[2 * k + 1]) > r[k] + 1.0)
          continue;
        int in = 0;
        for (int sy = 0; sy < SS; sy++)
          for (int sx = 0; sx < SS; sx++)
            in += hypot(x + (sx + 0.5) / SS - uv[2 * k], y + (sy + 0.5) / SS - uv[2 * k + 1]) <=
                  r[k];
        double c = (double)in / (SS * SS);
        cov[y * W + x] = sc->front ? fmax(cov[y * W + x], c) : cov[y * W + x] + c;
      }
  int hw = (int)ceil(3 * sc->blur);
  double ker[16], ks = 0;
  for (int i = -hw; i <= hw; i++)
    ks += ker[i + hw] = exp(-0.5 * i * i / (sc->blur * sc->blur));
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      double s = 0;
      for (int i = -hw; i <= hw; i++)
        if (x + i >= 0 && x + i < W)
          s += ker[i + hw] * cov[y * W + x + i];
      tmp[y * W + x] = s / ks;
    }
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      double s = 0;
      for (int i = -hw; i <= hw; i++)
        if (y + i >= 0 && y + i < H)
          s += ker[i + hw] * tmp[(y + i) * W + x];
      double l = sc->bg0 + sc->bgu * x + sc->bgv * y + sc->amp * s / ks +
                 sc->noise * ad_rng_gauss(rng);
      px[y * W + x] = (unsigned char)(l < 0 ? 0 : l > 255 ? 255 : lround(l));
    }
  free(cov);
  free(tmp);
}

#endif
