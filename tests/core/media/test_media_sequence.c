/* Image sequences as videos (media.h): a folder of numbered PNG files
 * (with gaps in the numbering and unrelated files beside them), a printf
 * pattern starting at 1, PPM and PGM sequences, JPEG made by ffmpeg; the
 * pixel convention (origin top-left, u right, v down) checked exactly on
 * lossless frames; the still writers read back; an image of the wrong size
 * or a damaged image is an error naming that file and frame. */
#include "ad_test.h"
#include "media_test_util.h"

#include <sys/stat.h>

#define W 96
#define H 64

static void write_seq(const char *dir, const char *fmt, long first, long step, long n,
                      const char *ext)
{
  mkdir(dir, 0755);
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  for (long i = 0; i < n; i++) {
    char name[64], path[700];
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    snprintf(name, sizeof name, fmt, (int)(first + i * step));
#pragma GCC diagnostic pop
    snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext);
    mt_paint(img, i);
    AdError err;
    AD_CHECK_MSG(ad_still_write_rgb(path, img, &err) == AD_OK, "%s", err.message);
  }
  ad_image_rgb_free(img);
}

static void check_seq(const char *path, long n, const char *codec)
{
  AdVideoOptions o = ad_video_default_options();
  o.sequence_rate_hz = 50.0;
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(path, &o, &v, &err) == AD_OK, "%s", err.message);
  if (!v)
    return;
  const AdVideoInfo *in = ad_video_info(v);
  AD_CHECK_MSG(in->n_frames == n && in->is_sequence && in->width == W && in->height == H,
               "%s: %ld frames %d × %d", path, in->n_frames, in->width, in->height);
  AD_CHECK_MSG(strcmp(in->codec, codec) == 0, "%s: codec %s", path, in->codec);
  AD_CHECK_ABS(in->rate_hz, 50.0, 0.0);
  AD_CHECK_ABS(in->duration_s, (double)n / 50.0, 1e-12);
  AD_CHECK_ABS(ad_video_frame_time_s(v, 3), 3 / 50.0, 1e-12);
  AD_CHECK(!in->has_audio && !in->variable_rate && ad_video_frame_is_key(v, n - 1));
  ad_video_free(v);
  AD_CHECK_MSG(mt_check_all_frames(path, n, 0) == 0, "%s", path);
}

static void test_folders_and_patterns(void)
{
  char dir[600], p[700];
  /* numbers with gaps (10, 13, 16 …) and no padding: numeric order, not
   * alphabetical (img10 before img100) */
  mt_path(dir, sizeof dir, "png");
  write_seq(dir, "img%d", 10, 3, 40, "png");
  snprintf(p, sizeof p, "%s/notes.txt", dir);
  FILE *f = fopen(p, "w");
  fputs("not an image\n", f);
  fclose(f);
  snprintf(p, sizeof p, "%s/thumbnail.png", dir); /* no number: ignored */
  AdImageRGB *t = ad_image_rgb_new(8, 8, 9);
  ad_still_write_rgb(p, t, NULL);
  ad_image_rgb_free(t);
  check_seq(dir, 40, "png");

  mt_path(dir, sizeof dir, "pat");
  write_seq(dir, "f%04d", 1, 1, 25, "ppm");
  snprintf(p, sizeof p, "%s/f%%04d.ppm", dir);
  check_seq(p, 25, "ppm");
  check_seq(dir, 25, "ppm");

  mt_path(dir, sizeof dir, "pgm");
  write_seq(dir, "g_%03d", 0, 1, 12, "pgm");
  check_seq(dir, 12, "pgm");

  if (mt_ffmpeg()) {
    char args[1600];
    mt_path(dir, sizeof dir, "jpg");
    mkdir(dir, 0755);
    snprintf(args, sizeof args, "-i '%s/pat/f%%04d.ppm' -q:v 2 '%s/j%%05d.jpg'", mt_scratch(),
             dir);
    AD_CHECK(mt_run_ffmpeg(args) == 0);
    check_seq(dir, 25, "mjpeg");
  }
}

/* Pixel (u, v) = (i + 0.5, j + 0.5) is pixels[3 (j w + i)]: one marked
 * pixel near the top-left and one near the bottom-right, read back
 * exactly from a lossless sequence, in RGB and grey. */
static void test_pixel_convention(void)
{
  char dir[600], p[700];
  mt_path(dir, sizeof dir, "conv");
  mkdir(dir, 0755);
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  const int pts[2][2] = {{3, 1}, {W - 2, H - 5}};
  for (int k = 0; k < 2; k++) {
    unsigned char *px = img->pixels + 3 * (pts[k][1] * W + pts[k][0]);
    px[0] = 250;
    px[1] = (unsigned char)(100 + k);
    px[2] = 7;
  }
  snprintf(p, sizeof p, "%s/c1.png", dir);
  AD_CHECK(ad_still_write_rgb(p, img, NULL) == AD_OK);
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(dir, NULL, &v, &err) == AD_OK, "%s", err.message);
  if (v) {
    AdImageRGB *out = ad_image_rgb_new(W, H, 1);
    AdImage8 *g = ad_image8_new(W, H, 1);
    AD_CHECK(ad_video_read_rgb(v, 0, out, &err) == AD_OK);
    AD_CHECK(memcmp(out->pixels, img->pixels, (size_t)W * H * 3) == 0);
    AD_CHECK(ad_video_read_grey(v, 0, g, &err) == AD_OK);
    for (int k = 0; k < 2; k++) {
      const unsigned char *q = out->pixels + 3 * (pts[k][1] * W + pts[k][0]);
      AD_CHECK(q[0] == 250 && q[1] == 100 + k && q[2] == 7);
      /* grey = BT.601 luma of (250, 100, 7) ≈ 134 */
      AD_CHECK_ABS(g->pixels[pts[k][1] * W + pts[k][0]], 0.299 * 250 + 0.587 * (100 + k) +
                   0.114 * 7, 1.5);
      AD_CHECK(g->pixels[pts[k][1] * W + pts[k][0] + 1] == 0);
    }
    ad_image_rgb_free(out);
    ad_image8_free(g);
    ad_video_free(v);
  }
  /* the PPM writer and reader agree byte for byte */
  snprintf(p, sizeof p, "%s/c.ppm", mt_scratch());
  AD_CHECK(ad_still_write_rgb(p, img, NULL) == AD_OK);
  AdImageRGB *back = NULL;
  AD_CHECK(ad_ppm_read(p, &back, &err) == AD_OK);
  AD_CHECK(back && memcmp(back->pixels, img->pixels, (size_t)W * H * 3) == 0);
  ad_image_rgb_free(back);
  ad_image_rgb_free(img);
}

static void test_bad_images(void)
{
  char dir[600], p[700];
  mt_path(dir, sizeof dir, "bad");
  write_seq(dir, "b%02d", 0, 1, 10, "png");
  /* frame 6 a different size */
  snprintf(p, sizeof p, "%s/b06.png", dir);
  AdImageRGB *s = ad_image_rgb_new(W / 2, H, 0);
  ad_still_write_rgb(p, s, NULL);
  ad_image_rgb_free(s);
  /* frame 3 damaged */
  snprintf(p, sizeof p, "%s/b03.png", dir);
  FILE *f = fopen(p, "r+b");
  fseek(f, 60, SEEK_SET);
  for (int i = 0; i < 200; i++)
    fputc(i * 37, f);
  fclose(f);
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(dir, NULL, &v, &err) == AD_OK, "%s", err.message);
  if (!v)
    return;
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  for (long i = 9; i >= 0; i--) {
    AdStatus st = ad_video_read_rgb(v, i, img, &err);
    if (i == 3 || i == 6) {
      char name[16];
      snprintf(name, sizeof name, "b%02ld.png", i);
      AD_CHECK_MSG(st == AD_ERR_PARSE && err.frame == i && strstr(err.message, name),
                   "frame %ld: %s", i, err.message);
    } else {
      AD_CHECK_MSG(st == AD_OK && mt_read_rgb(img) == i, "frame %ld", i);
    }
  }
  ad_image_rgb_free(img);
  ad_video_free(v);
  /* a bad pattern */
  snprintf(p, sizeof p, "%s/x%%d%%d.png", dir);
  AD_CHECK(ad_video_open(p, NULL, &v, &err) == AD_ERR_IO && v == NULL);
  snprintf(p, sizeof p, "%s/x%%s.png", dir);
  AD_CHECK(ad_video_open(p, NULL, &v, &err) == AD_ERR_IO && v == NULL);
}

int main(void)
{
  AD_TEST_RUN(test_folders_and_patterns);
  AD_TEST_RUN(test_pixel_convention);
  AD_TEST_RUN(test_bad_images);
  mt_cleanup();
  return ad_test_finish();
}
