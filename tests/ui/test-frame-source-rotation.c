/* test-frame-source-rotation.c — the digitiser's frames of a phone video
 * with a rotation tag are in the stored orientation, as `video frame` and
 * `track` (README "A phone's rotation tag"; cli-video-rotation checks
 * those two). A video of one anti-aliased disc at known positions (pixel
 * column i covers u ∈ [i, i + 1)) is encoded by the ffmpeg program and
 * tagged rotate=90 and 270 by stream copy; the digitiser's frame source
 * (ad_frame_source_new_for_video_with_proxy, what its views read) must give
 * the stored 160 × 120 picture: the disc's centroid within 0.3 px of its
 * stored position at full size and at half size (the views' scaled reads),
 * and the full-size pixels those of core/media's reader of the untagged
 * file, byte for byte. Skipped without ffmpeg. */
#include "ad_test.h"
#include "ad-frame-source.h"
#include "armdyn/media.h"

#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define W 160
#define H 120
#define N 12

static void truth(long f, double *u, double *v)
{
  *u = 40.3 + 1.5 * (double)f;
  *v = 30.7 + 0.5 * (double)f;
}

/* Frame f as grey bytes: a disc of radius 3.5 px at truth(f), 4 × 4 supersampled. */
static void draw(long f, unsigned char *img)
{
  double cu, cv;
  truth(f, &cu, &cv);
  for (int j = 0; j < H; j++)
    for (int i = 0; i < W; i++) {
      int cov = 0;
      for (int b = 0; b < 4; b++)
        for (int a = 0; a < 4; a++)
          cov += hypot(i + (a + 0.5) / 4 - cu, j + (b + 0.5) / 4 - cv) <= 3.5;
      img[j * W + i] = (unsigned char)lround(40 + cov / 16.0 * 200);
    }
}

/* Centroid (u, v) of the bright pixels of a 0xXXRRGGBB image, in its pixels. */
static void centroid(const guint8 *px, int w, int h, int stride, double *u, double *v)
{
  double su = 0, sv = 0, sw = 0;
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      guint32 p = *(const guint32 *)(const void *)(px + (size_t)j * (size_t)stride + 4 * (size_t)i);
      double x = (double)((p >> 8) & 0xff) - 60.0; /* green */
      if (x > 0) {
        su += x * (i + 0.5);
        sv += x * (j + 0.5);
        sw += x;
      }
    }
  *u = su / sw;
  *v = sv / sw;
}

static int ffmpeg(const char *args)
{
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "'%s' -nostdin -hide_banner -loglevel error -y %s", FFMPEG_PROGRAM,
           args);
  return system(cmd);
}

int main(void)
{
  if (!FFMPEG_PROGRAM[0]) {
    printf("SKIP: the ffmpeg program is not installed\n");
    return AD_TEST_SKIP;
  }
  g_autofree char *dir = g_dir_make_tmp("armdyn-rot-XXXXXX", NULL);
  g_setenv("XDG_CACHE_HOME", dir, TRUE); /* the proxy's folder: nothing of the user's */
  g_autofree char *raw = g_build_filename(dir, "frames.gray", NULL);
  g_autofree char *plain = g_build_filename(dir, "plain.mp4", NULL);
  FILE *f = fopen(raw, "wb");
  unsigned char *img = g_malloc((size_t)W * H);
  for (long k = 0; k < N; k++) {
    draw(k, img);
    fwrite(img, 1, (size_t)W * H, f);
  }
  fclose(f);
  g_free(img);
  char args[2048];
  snprintf(args, sizeof args,
           "-f rawvideo -pix_fmt gray -s %dx%d -framerate 25 -i '%s' -c:v libx264 -crf 8 -bf 2 "
           "-g 6 -pix_fmt yuv420p '%s'", W, H, raw, plain);
  AD_CHECK(ffmpeg(args) == 0);
  AdVideo *ref = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(plain, NULL, &ref, &err) == AD_OK, "%s", err.message);
  const int tags[] = {90, 270};
  for (int t = 0; t < 2 && ref; t++) {
    char name[32];
    snprintf(name, sizeof name, "rot%d.mov", tags[t]);
    g_autofree char *mov = g_build_filename(dir, name, NULL);
    snprintf(args, sizeof args, "-i '%s' -c copy -metadata:s:v rotate=%d '%s'", plain, tags[t], mov);
    AD_CHECK(ffmpeg(args) == 0);
    GError *error = NULL;
    AdFrameSource *s = ad_frame_source_new_for_video_with_proxy(mov, &error);
    AD_CHECK_MSG(s != NULL, "%s", error ? error->message : "");
    if (!s) {
      g_clear_error(&error);
      continue;
    }
    AdVideo *v = NULL;
    AD_CHECK(ad_video_open(mov, NULL, &v, &err) == AD_OK && ad_video_info(v)->rotation_deg != 0);
    ad_video_free(v);
    AD_CHECK_MSG(ad_frame_source_get_width(s) == W && ad_frame_source_get_height(s) == H,
                 "%s: the digitiser's frames are %d × %d", name, ad_frame_source_get_width(s),
                 ad_frame_source_get_height(s));
    guint8 *full = g_malloc((size_t)W * H * 4), *half = g_malloc((size_t)W * H);
    AdImageRGB *rgb = ad_image_rgb_new(W, H, 0);
    double worst = 0.0, worst_half = 0.0;
    long differ = 0;
    for (long k = 0; k < N; k++) {
      double tu, tv, u, v2;
      truth(k, &tu, &tv);
      AD_CHECK(ad_frame_source_read(s, k, full, 4 * W, &error));
      centroid(full, W, H, 4 * W, &u, &v2);
      worst = fmax(worst, hypot(u - tu, v2 - tv));
      AD_CHECK(ad_video_read_rgb(ref, k, rgb, &err) == AD_OK);
      for (size_t p = 0; p < (size_t)W * H; p++) {
        guint32 x = ((const guint32 *)(const void *)full)[p];
        differ += (x >> 16 & 0xff) != rgb->pixels[3 * p] ||
                  (x >> 8 & 0xff) != rgb->pixels[3 * p + 1] || (x & 0xff) != rgb->pixels[3 * p + 2];
      }
      if (ad_frame_source_can_scale(s)) {
        AD_CHECK(ad_frame_source_read_scaled(s, k, half, 4 * (W / 2), W / 2, H / 2, &error));
        centroid(half, W / 2, H / 2, 4 * (W / 2), &u, &v2);
        worst_half = fmax(worst_half, hypot(2 * u - tu, 2 * v2 - tv));
      }
    }
    printf("%s: disc %.3f px from its stored position (half size %.3f px), %ld pixels differ "
           "from the reader's\n", name, worst, worst_half, differ);
    AD_CHECK_MSG(worst < 0.3 && worst_half < 0.6 && differ == 0, "%s", name);
    ad_image_rgb_free(rgb);
    g_free(full);
    g_free(half);
    ad_frame_source_unref(s);
    g_remove(mov);
  }
  ad_video_free(ref);
  g_remove(raw);
  g_remove(plain);
  g_autofree char *cache = g_build_filename(dir, "armdyn", NULL);
  g_rmdir(cache);
  g_rmdir(dir);
  return ad_test_finish();
}
