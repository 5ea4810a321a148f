/* The reduced proxy (media.h, ad_video_proxy_add_reduced) and the frame
 * cache serving a view from it: the companion has every frame, each a key
 * frame at the reduced size, and frame i read in random order carries
 * index i (the code every test frame carries, media_test_util.h); bad
 * sizes are refused. Through the cache (a 1280 px wide video: the size
 * from which it makes one), a frame not cached and asked for at a view's
 * size ≤ half is read from the reduced proxy in one packet and is its own
 * frame, close to the same frame scaled from the full-size picture (mean
 * difference of a few levels, against 50+ between neighbouring frames'
 * codes); at full size and above half size the pixels are still those of
 * ad_frame_cache_get_rgb (through the full-size path). The cache runs with
 * the digitiser's read-ahead priority (ahead_nice 5; 20 is refused). */
#include "ad_test.h"
#include "frame_cache_private.h"
#include "media_test_util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#define N 40

/* Mean absolute difference of two 0xffRRGGBB buffers' channels. */
static double mean_diff(const unsigned char *a, const unsigned char *b, int w, int h)
{
  double s = 0;
  for (size_t k = 0; k < (size_t)w * (size_t)h * 4; k++)
    if (k % 4 != 3) /* not the unused byte */
      s += abs((int)a[k] - (int)b[k]);
  return s / (3.0 * w * h);
}

/* The companion written beside a proxy, read back on its own. */
static void test_companion(void)
{
  if (!ad_video_codec_available(AD_VIDEO_CODEC_H264))
    return;
  char path[600], ppath[640], rpath[640];
  mt_path(path, sizeof path, "reduced-h264.mp4");
  snprintf(ppath, sizeof ppath, "%s.proxy.mkv", path);
  snprintf(rpath, sizeof rpath, "%s.half.mkv", path);
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.codec = AD_VIDEO_CODEC_H264;
  o.max_b_frames = 2;
  o.gop = 20;
  o.threads = 1;
  AD_CHECK(mt_write_video(path, 160, 120, N, &o) == 0);
  AdVideo *src = NULL, *r = NULL;
  AdVideoProxy *p = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(path, NULL, &src, &err) == AD_OK, "%s", err.message);
  AD_CHECK(ad_video_proxy_begin(src, ppath, &p, &err) == AD_OK);
  /* sizes outside the video's, or after the first frame: refused */
  AD_CHECK(ad_video_proxy_add_reduced(p, rpath, 161, 60, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_video_proxy_add_reduced(p, rpath, 80, 1, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_video_proxy_add_reduced(p, rpath, 81, 61, &err) == AD_OK); /* made even */
  AD_CHECK(ad_video_proxy_add_reduced(p, rpath, 80, 60, &err) == AD_ERR_BAD_INPUT);
  int done = 0;
  while (!done && ad_video_proxy_step(p, &done, &err) == AD_OK)
    ;
  AD_CHECK_MSG(done, "proxy not finished: %s", err.message);
  ad_video_proxy_free(p);
  ad_video_free(src);
  AD_CHECK_MSG(ad_video_open(rpath, NULL, &r, &err) == AD_OK, "%s", err.message);
  if (!r)
    return;
  const AdVideoInfo *in = ad_video_info(r);
  AD_CHECK_MSG(in->n_frames == N && in->width == 80 && in->height == 60,
               "companion %ld frames of %d × %d", in->n_frames, in->width, in->height);
  long keys = 0, wrong = 0, order[N];
  for (long i = 0; i < in->n_frames; i++)
    keys += ad_video_frame_is_key(r, i);
  AdImageRGB *img = ad_image_rgb_new(80, 60, 0);
  mt_shuffle(order, N, 3);
  for (long j = 0; j < N && in->n_frames == N; j++) {
    AD_CHECK(ad_video_read_rgb(r, order[j], img, &err) == AD_OK);
    wrong += mt_read_rgb(img) != order[j];
  }
  printf("  companion 80x60: %ld of %d key frames, %ld of %d random reads not their frame\n",
         keys, N, wrong, N);
  AD_CHECK(keys == N && wrong == 0);
  ad_image_rgb_free(img);
  ad_video_free(r);
  remove(ppath);
  remove(rpath);
}

/* Through the cache: a wide video (1280 × 96) gets a reduced proxy. */
static void test_cache_reduced(void)
{
  if (!ad_video_codec_available(AD_VIDEO_CODEC_H264))
    return;
  const int W = 1280, H = 96;
  char path[600];
  mt_path(path, sizeof path, "reduced-wide.mp4");
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.codec = AD_VIDEO_CODEC_H264;
  o.max_b_frames = 2;
  o.gop = N;
  o.threads = 1;
  AD_CHECK(mt_write_video(path, W, H, N, &o) == 0);
  AdFrameCacheOptions co = ad_frame_cache_default_options();
  co.proxy_dir = mt_scratch();
  co.max_bytes = 6 * (size_t)W * H * 3; /* few slots: most jumps miss */
  co.ahead = co.behind = 1;
  AdFrameCache *c = NULL;
  AdError err;
  co.ahead_nice = 20; /* 0 … 19 */
  AD_CHECK(ad_frame_cache_open(path, &co, &c, &err) == AD_ERR_BAD_INPUT && !c);
  co.ahead_nice = 5; /* the digitiser's: the read-ahead worker at a lower priority */
  AD_CHECK_MSG(ad_frame_cache_open(path, &co, &c, &err) == AD_OK, "%s", err.message);
  if (!c)
    return;
  ad_frame_cache_wait_idle(c);
  AD_CHECK(ad_frame_cache_has_proxy(c) && c->reduced);
  if (!c->reduced) {
    ad_frame_cache_free(c);
    return;
  }
  AD_CHECK(c->reduced->info.width == W / 2 && c->reduced->info.height == H / 2);
  const int w = 560, h = 42; /* a view's size: under half */
  unsigned char *buf = malloc((size_t)w * h * 4), *ref = malloc((size_t)w * h * 4);
  unsigned char *full = malloc((size_t)W * H * 4);
  AdImageRGB *rgb = ad_image_rgb_new(W, H, 0);
  long order[N], wrong = 0, served = 0, many = 0, differ = 0;
  double worst = 0;
  mt_shuffle(order, N, 7);
  for (long j = 0; j < N && buf && ref && full && rgb; j++) {
    long i = order[j];
    int cached = ad_frame_cache_has(c, i);
    long sent = c->reduced->n_sent;
    AD_CHECK(ad_frame_cache_get_xrgb(c, i, buf, 4 * w, w, h, &err) == AD_OK);
    long d = c->reduced->n_sent - sent;
    served += d > 0;
    many += d > 1 + 2; /* one packet, plus the decoder's delay */
    wrong += mt_read_xrgb(buf, 4 * w, w, h) != i;
    if (!cached && d == 0)
      printf("  frame %ld not cached but not read from the reduced proxy\n", i);
    /* the same frame scaled from the full-size picture */
    AD_CHECK(ad_frame_cache_get_rgb(c, i, rgb, &err) == AD_OK); /* now cached */
    AD_CHECK(ad_frame_cache_get_xrgb(c, i, ref, 4 * w, w, h, &err) == AD_OK);
    worst = fmax(worst, mean_diff(buf, ref, w, h));
    /* full size: get_rgb's pixels, byte for byte */
    AD_CHECK(ad_frame_cache_get_xrgb(c, i, full, 4 * W, W, H, &err) == AD_OK);
    for (int k = 0; k < W * H; k++) {
      const unsigned char *p = rgb->pixels + 3 * (size_t)k;
      uint32_t want = 0xff000000u | ((uint32_t)p[0] << 16) | ((uint32_t)p[1] << 8) | p[2];
      differ += ((const uint32_t *)(const void *)full)[k] != want;
    }
  }
  printf("  cache 1280x96, %d random reads at %dx%d: %ld from the reduced proxy (%ld sent > 3 "
         "packets), %ld not their frame, worst mean difference to the frame scaled from "
         "full size %.2f levels; full size: %ld pixels differ from get_rgb\n",
         N, w, h, served, many, wrong, worst, differ);
  AD_CHECK(wrong == 0 && many == 0 && differ == 0);
  AD_CHECK_MSG(served >= N / 2, "only %ld of %d reads from the reduced proxy", served, N);
  AD_CHECK_MSG(worst < 6.0, "reduced frames %.2f levels off the full-size frame", worst);
  /* above half size: never from the reduced proxy */
  long sent = c->reduced->n_sent;
  unsigned char *big = malloc((size_t)700 * 53 * 4);
  for (long i = 0; big && i < N; i += 7) {
    AD_CHECK(ad_frame_cache_get_xrgb(c, i, big, 4 * 700, 700, 53, &err) == AD_OK);
    AD_CHECK(mt_read_xrgb(big, 4 * 700, 700, 53) == i);
  }
  AD_CHECK_MSG(c->reduced->n_sent == sent, "a read above half size used the reduced proxy");
  free(big);
  free(buf);
  free(ref);
  free(full);
  ad_image_rgb_free(rgb);
  ad_frame_cache_free(c);
}

int main(void)
{
  AD_TEST_RUN(test_companion);
  AD_TEST_RUN(test_cache_reduced);
  mt_cleanup();
  return ad_test_finish();
}
