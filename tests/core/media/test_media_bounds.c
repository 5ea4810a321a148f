/* Conversions stay inside the caller's image (found by the conformance
 * matrix: DV's half-size companion, 360 px wide, had libswscale write 16
 * pixels past the end of an exactly sized RGB image — heap corruption).
 * libswscale's SIMD YUV → RGB converters write blocks of 16 pixels, so any
 * width that is not a multiple of 16 (a phone's 1080-wide portrait frame, a
 * view's size) overran the last row. Frames of H.264 4:2:0 at widths
 * around multiples of 16 are read into images with a guard zone after
 * them, by the reader (RGB, grey) and the cache (RGB, and 0xffRRGGBB at
 * full size and at view sizes with a tight stride): the guard must be
 * untouched and every frame its own (block code). */
#include "ad_test.h"
#include "media_test_util.h"

#include <stdlib.h>

#define GUARD 256
#define N 6

static unsigned char *guarded(size_t bytes)
{
  unsigned char *b = malloc(bytes + GUARD);
  memset(b + bytes, 0xA5, GUARD);
  return b;
}

static int intact(const unsigned char *b, size_t bytes)
{
  for (size_t k = 0; k < GUARD; k++)
    if (b[bytes + k] != 0xA5)
      return 0;
  return 1;
}

static void test_widths(void)
{
  if (!ad_video_codec_available(AD_VIDEO_CODEC_H264))
    return;
  const int widths[] = {40, 90, 122, 168, 176, 178, 360};
  const int h = 36;
  for (size_t k = 0; k < sizeof widths / sizeof widths[0]; k++) {
    int w = widths[k];
    char path[600], name[64];
    snprintf(name, sizeof name, "w%d.mp4", w);
    mt_path(path, sizeof path, name);
    AdVideoWriterOptions o = ad_video_writer_default_options();
    o.codec = AD_VIDEO_CODEC_H264;
    o.max_b_frames = 1;
    o.gop = 3;
    o.threads = 1;
    if (mt_write_video(path, w, h, N, &o) != 0) {
      AD_CHECK(0);
      continue;
    }
    AdVideo *v = NULL;
    AdFrameCache *c = NULL;
    AdError err;
    AD_CHECK_MSG(ad_video_open(path, NULL, &v, &err) == AD_OK, "%s", err.message);
    AD_CHECK_MSG(ad_frame_cache_open(path, NULL, &c, &err) == AD_OK, "%s", err.message);
    if (!v || !c) {
      ad_video_free(v);
      ad_frame_cache_free(c);
      continue;
    }
    size_t rgb_bytes = (size_t)w * h * 3, grey_bytes = (size_t)w * h;
    AdImageRGB rgb = {w, h, guarded(rgb_bytes)};
    AdImage8 grey = {w, h, guarded(grey_bytes)};
    int vw = w * 2 / 3 + 1, vh = h / 2 + 1; /* a view's size, not a multiple of 16 */
    size_t xfull = (size_t)w * h * 4, xview = (size_t)vw * vh * 4;
    unsigned char *x1 = guarded(xfull), *x2 = guarded(xview);
    int bad = 0, wrong = 0;
    for (long i = 0; i < N; i++) {
      memset(rgb.pixels, 0, rgb_bytes);
      bad += ad_video_read_rgb(v, i, &rgb, &err) != AD_OK || !intact(rgb.pixels, rgb_bytes);
      wrong += mt_read_rgb(&rgb) != i;
      bad += ad_video_read_grey(v, i, &grey, &err) != AD_OK || !intact(grey.pixels, grey_bytes);
      wrong += mt_read_grey(&grey) != i;
      bad += ad_frame_cache_get_rgb(c, i, &rgb, &err) != AD_OK || !intact(rgb.pixels, rgb_bytes);
      bad += ad_frame_cache_get_xrgb(c, i, x1, 4 * w, w, h, &err) != AD_OK || !intact(x1, xfull);
      wrong += mt_read_xrgb(x1, 4 * w, w, h) != i;
      bad += ad_frame_cache_get_xrgb(c, i, x2, 4 * vw, vw, vh, &err) != AD_OK ||
             !intact(x2, xview);
    }
    printf("  %3d × %d px (view %d × %d): %d reads past the image or failed, %d not their "
           "frame\n", w, h, vw, vh, bad, wrong);
    AD_CHECK_MSG(bad == 0 && wrong == 0, "width %d: %d bad, %d wrong", w, bad, wrong);
    free(rgb.pixels);
    free(grey.pixels);
    free(x1);
    free(x2);
    ad_frame_cache_free(c);
    ad_video_free(v);
  }
}

int main(void)
{
  AD_TEST_RUN(test_widths);
  mt_cleanup();
  return ad_test_finish();
}
