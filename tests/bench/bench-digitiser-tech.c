/* bench-digitiser-tech.c — the simulated technician's hand in
 * bench-digitiser's clicks (see bench-digitiser.h): where a click lands.
 *
 * The exact technician (the default) clicks the reference position itself,
 * unsnapped. BENCH_CLICK_ERROR="A-B" (px, e.g. "1-2") makes a noisy one:
 * each click lands A … B px (uniform) from the reference in a random
 * direction (BENCH_SEED, default 1: the same clicks every run), and is then
 * snapped to the blob under it as the window's click is (ad_dig_snap_blob,
 * 12 screen px at a view scale of 1, the demo's 640 × 480 videos in a
 * 1600 px window); BENCH_NO_SNAP=1 leaves the noisy click where it lands,
 * BENCH_OLD_SNAP=1 snaps it the old way (the nearest clean blob within 12
 * px); BENCH_DEBUG=1 prints each click (stderr). */
#include "config.h"

#include "ad-digitiser-geometry.h"
#include "bench-digitiser.h"

#include "armdyn/track.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define SLACK_PX 2.0 /* the window's 2 screen px at a view scale of 1 (ad-digitiser-actions.c) */

/* The snap before issue 12's noisy clicks (BENCH_OLD_SNAP=1): the nearest
 * clean blob within 12 px. */
static gboolean old_snap;
static gboolean old_snap_blob(const AdImage8 *g, double *u, double *v)
{
  AdBlobOptions opt = ad_blob_default_options();
  AdBlob b;
  int found = 0;
  if (ad_blob_snap(&b, &found, g, *u, *v, 12.0, &opt, NULL) != AD_OK || !found ||
      b.quality < AD_DIG_SNAP_MIN_QUALITY)
    return FALSE;
  *u = b.u_px;
  *v = b.v_px;
  return TRUE;
}

static double err_lo, err_hi; /* px; 0, 0: exact */
static gboolean snap = TRUE;
static GRand *rng;

void bench_tech_init(void)
{
  const char *e = g_getenv("BENCH_CLICK_ERROR");
  err_lo = err_hi = 0;
  if (e && sscanf(e, "%lf-%lf", &err_lo, &err_hi) < 2)
    err_hi = err_lo;
  if (!(err_lo >= 0 && err_hi >= err_lo))
    err_lo = err_hi = 0;
  snap = g_getenv("BENCH_NO_SNAP") == NULL;
  old_snap = g_getenv("BENCH_OLD_SNAP") != NULL;
  const char *s = g_getenv("BENCH_SEED");
  if (rng)
    g_rand_free(rng);
  rng = g_rand_new_with_seed(s ? (guint32)strtoul(s, NULL, 10) : 1u);
}

gboolean bench_tech_noisy(void)
{
  return err_hi > 0;
}

void bench_tech_describe(void)
{
  if (err_hi > 0)
    printf("clicks %.1f-%.1f px from the reference, %s\n", err_lo, err_hi,
           snap ? "snapped to the blob as in the window" : "not snapped (BENCH_NO_SNAP)");
  else
    printf("clicks on the reference (exact, not snapped)\n");
}

void bench_tech_click(const AdDigitiserModel *m, AdFrameCache *cache, int sync_offset, int c,
                      int k, int frame, double ref_u, double ref_v, double *u, double *v)
{
  *u = ref_u;
  *v = ref_v;
  if (err_hi <= 0)
    return;
  double r = g_rand_double_range(rng, err_lo, err_hi + 1e-12);
  double a = g_rand_double_range(rng, 0, 2 * G_PI);
  *u += r * cos(a);
  *v += r * sin(a);
  if (!snap || !cache)
    return;
  const AdVideoInfo *info = ad_frame_cache_info(cache);
  AdImage8 *img = ad_image8_new(info->width, info->height, 0);
  int n = 0;
  double *taken = ad_dig_taken_points(m, c, k, frame, &n);
  AdError err;
  if (img && ad_frame_cache_get_grey(cache, (long)frame + sync_offset, img, &err) == AD_OK) {
    double u0 = *u, v0 = *v;
    gboolean moved =
        old_snap ? old_snap_blob(img, u, v) : ad_dig_snap_blob(img, SLACK_PX, taken, n, u, v);
    if (g_getenv("BENCH_DEBUG"))
      fprintf(stderr, "click f%d ref %.2f,%.2f landed %.2f,%.2f -> %s %.2f,%.2f (%.2f px off)\n",
              frame + 1, ref_u, ref_v, u0, v0, moved ? "snapped" : "kept", *u, *v,
              hypot(*u - ref_u, *v - ref_v));
  }
  g_free(taken);
  ad_image8_free(img);
}
