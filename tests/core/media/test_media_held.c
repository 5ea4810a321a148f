/* Held stepping through the frame cache (media.h): a held arrow key asks
 * for frame after frame; each one must already be in the cache (read ahead
 * in the direction of the steps, forwards and backwards) and must be its
 * own frame — read from the index each frame carries as a code
 * (media_test_util.h), the independent truth — at full size and at the
 * sizes a view shows (ad_frame_cache_get_xrgb scales while converting).
 * Matrix: H.264 with B-frames, MPEG-4 part 2, MJPEG (all key frames);
 * full size, half size, the digitiser's 0.56 and an enlargement. And the
 * intra proxy made at the lowest priority (proxy_nice 19). */
#include "ad_test.h"
#include "media_test_util.h"

#include <stdint.h>

#define W 160
#define H 120
#define N 32
#define AHEAD 5
#define BEHIND 3

/* Full size: the same pixels as ad_frame_cache_get_rgb, byte for byte. */
static long differences(const unsigned char *buf, int stride, const AdImageRGB *img)
{
  long n = 0;
  for (int y = 0; y < img->height; y++) {
    const uint32_t *row = (const uint32_t *)(const void *)(buf + (size_t)y * (size_t)stride);
    for (int x = 0; x < img->width; x++) {
      const unsigned char *p = img->pixels + 3 * ((size_t)y * (size_t)img->width + (size_t)x);
      uint32_t want = 0xff000000u | ((uint32_t)p[0] << 16) | ((uint32_t)p[1] << 8) | p[2];
      n += row[x] != want;
    }
  }
  return n;
}

/* One held run from `from` by `dir` (+1/−1) at w × h: after each step the
 * worker has the time a key repeat gives it (wait_idle); the AHEAD frames
 * after it in the step direction are then in the cache, and so the next
 * step's frame is served from it. */
static void held_run(const char *path, const char *what, long from, int dir, int w, int h)
{
  AdFrameCacheOptions o = ad_frame_cache_default_options();
  o.ahead = AHEAD;
  o.behind = BEHIND;
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK_MSG(ad_frame_cache_open(path, &o, &c, &err) == AD_OK, "%s", err.message);
  if (!c)
    return;
  int stride = 4 * w + 12;
  unsigned char *buf = calloc((size_t)stride * (size_t)h, 1);
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  long wrong = 0, missed = 0, not_ahead = 0, diff = 0;
  for (long i = from, k = 0; i >= 0 && i < N; i += dir, k++) {
    if (k > 0)
      missed += !ad_frame_cache_has(c, i);
    if (ad_frame_cache_get_xrgb(c, i, buf, stride, w, h, &err) != AD_OK ||
        mt_read_xrgb(buf, stride, w, h) != i)
      wrong++;
    if (w == W && h == H && ad_frame_cache_get_rgb(c, i, img, &err) == AD_OK)
      diff += differences(buf, stride, img);
    ad_frame_cache_wait_idle(c); /* the time until the key repeats */
    for (long d = 1; d <= AHEAD; d++) {
      long j = i + dir * d;
      if (j >= 0 && j < N && k > 0) /* a jump (k = 0) says no direction */
        not_ahead += !ad_frame_cache_has(c, j);
    }
  }
  AD_CHECK_MSG(wrong == 0, "%s, %s at %d × %d: %ld frames not their own", what,
               dir > 0 ? "forwards" : "backwards", w, h, wrong);
  AD_CHECK_MSG(missed == 0, "%s, %s: %ld steps not served from the read-ahead", what,
               dir > 0 ? "forwards" : "backwards", missed);
  AD_CHECK_MSG(not_ahead == 0, "%s, %s: %ld frames missing ahead of the steps", what,
               dir > 0 ? "forwards" : "backwards", not_ahead);
  AD_CHECK_MSG(diff == 0, "%s: %ld pixels differ from ad_frame_cache_get_rgb", what, diff);
  ad_image_rgb_free(img);
  free(buf);
  ad_frame_cache_free(c);
}

/* Steps as fast as they come (no waiting): the worker and the caller race;
 * every frame is still its own, at a scaled size. */
static void fast_run(const char *path, const char *what)
{
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK(ad_frame_cache_open(path, NULL, &c, &err) == AD_OK);
  if (!c)
    return;
  int w = 90, h = 68;
  unsigned char *buf = malloc((size_t)w * (size_t)h * 4);
  long wrong = 0;
  for (long i = 0; i < N; i++)
    wrong += ad_frame_cache_get_xrgb(c, i, buf, 4 * w, w, h, &err) != AD_OK ||
             mt_read_xrgb(buf, 4 * w, w, h) != i;
  for (long i = N - 1; i >= 0; i -= 2)
    wrong += ad_frame_cache_get_xrgb(c, i, buf, 4 * w, w, h, &err) != AD_OK ||
             mt_read_xrgb(buf, 4 * w, w, h) != i;
  AD_CHECK_MSG(wrong == 0, "%s: %ld frames not their own without waiting", what, wrong);
  /* bad arguments */
  AD_CHECK(ad_frame_cache_get_xrgb(c, N, buf, 4 * w, w, h, &err) == AD_ERR_RANGE &&
           err.frame == N);
  AD_CHECK(ad_frame_cache_get_xrgb(c, 0, buf, 4 * w - 1, w, h, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_frame_cache_get_xrgb(c, 0, NULL, 4 * w, w, h, &err) == AD_ERR_BAD_INPUT);
  free(buf);
  ad_frame_cache_free(c);
}

static void test_codec(AdVideoCodec codec, const char *name, int b_frames, int gop)
{
  if (!ad_video_codec_available(codec)) {
    printf("  %s: no encoder, skipped\n", name);
    return;
  }
  char path[600], leaf[64];
  snprintf(leaf, sizeof leaf, "held-%s.%s", name, codec == AD_VIDEO_CODEC_MJPEG ? "avi" : "mp4");
  mt_path(path, sizeof path, leaf);
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.codec = codec;
  o.max_b_frames = b_frames;
  o.gop = gop;
  o.threads = 1;
  if (mt_write_video(path, W, H, N, &o) != 0) {
    AD_CHECK_MSG(0, "%s: cannot write the test video", name);
    return;
  }
  /* both ways at full size and at the digitiser's scale; forwards at half
   * size and enlarged */
  static const int sizes[][3] = {{W, H, 2}, {90, 68, 2}, {W / 2, H / 2, 1}, {240, 180, 1}};
  for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
    held_run(path, name, 0, +1, sizes[s][0], sizes[s][1]);
    if (sizes[s][2] == 2)
      held_run(path, name, N - 1, -1, sizes[s][0], sizes[s][1]);
  }
  held_run(path, name, N / 2, -1, W, H); /* back from the middle of a group */
  fast_run(path, name);
}

/* The proxy made by a thread at the lowest priority (the digitiser's
 * proxy_nice 19) is still made, and frames read through it are their own;
 * a nice level outside 0 … 19 is refused. */
static void test_low_priority_proxy(void)
{
  if (!ad_video_codec_available(AD_VIDEO_CODEC_H264))
    return;
  char path[600];
  mt_path(path, sizeof path, "held-h264.mp4"); /* written by test_h264 */
  AdFrameCacheOptions o = ad_frame_cache_default_options();
  o.proxy_dir = mt_scratch();
  o.proxy_nice = 20;
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK(ad_frame_cache_open(path, &o, &c, &err) == AD_ERR_BAD_INPUT && !c);
  o.proxy_nice = 19;
  AD_CHECK_MSG(ad_frame_cache_open(path, &o, &c, &err) == AD_OK, "%s", err.message);
  if (!c)
    return;
  ad_frame_cache_wait_idle(c);
  AD_CHECK(ad_frame_cache_has_proxy(c));
  unsigned char *buf = malloc((size_t)W * H * 4);
  long wrong = 0;
  static const long jumps[] = {29, 3, 22, 11, 30, 0, 31, 17};
  for (int k = 0; k < 8; k++)
    wrong += ad_frame_cache_get_xrgb(c, jumps[k], buf, 4 * W, W, H, &err) != AD_OK ||
             mt_read_xrgb(buf, 4 * W, W, H) != jumps[k];
  AD_CHECK_MSG(wrong == 0, "%ld jumps through the proxy not their own frame", wrong);
  free(buf);
  ad_frame_cache_free(c);
}

static void test_h264(void)
{
  test_codec(AD_VIDEO_CODEC_H264, "h264", 3, 12);
}

static void test_mpeg4(void)
{
  test_codec(AD_VIDEO_CODEC_MPEG4, "mpeg4", 0, 15);
}

static void test_mjpeg(void)
{
  test_codec(AD_VIDEO_CODEC_MJPEG, "mjpeg", 0, 1);
}

int main(void)
{
  AD_TEST_RUN(test_h264);
  AD_TEST_RUN(test_mpeg4);
  AD_TEST_RUN(test_mjpeg);
  AD_TEST_RUN(test_low_priority_proxy);
  mt_cleanup();
  return ad_test_finish();
}
