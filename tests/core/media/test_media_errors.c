/* Bad files and bad calls (media.h): a missing file, an empty one, random
 * bytes, a text file named .mp4, files truncated at several points in each
 * container, damaged frame data in the middle of a file, frame indices out
 * of range, images of the wrong size, and the writer's refusals. Every
 * error must name the file (and the frame where there is one); a damaged
 * file may lose frames but must never return a wrong one. */
#include "ad_test.h"
#include "media_test_util.h"

#include <stdio.h>

#define W 160
#define H 120
#define N 60

static void write_bytes(const char *path, const unsigned char *data, size_t n)
{
  FILE *f = fopen(path, "wb");
  if (!f)
    return;
  if (n > 0)
    fwrite(data, 1, n, f);
  fclose(f);
}

static unsigned char *read_bytes(const char *path, size_t *n)
{
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char *b = malloc((size_t)size);
  *n = fread(b, 1, (size_t)size, f);
  fclose(f);
  return b;
}

static void expect_open_error(const char *path, AdStatus want)
{
  AdVideo *v = (AdVideo *)1;
  AdError err;
  AdStatus s = ad_video_open(path, NULL, &v, &err);
  AD_CHECK_MSG(s == want, "%s: status %s, %s expected (%s)", path, ad_status_str(s),
               ad_status_str(want), err.message);
  AD_CHECK(v == NULL);
  AD_CHECK_MSG(strstr(err.message, path) != NULL, "the message names the file: %s", err.message);
}

static void test_unreadable(void)
{
  char p[600];
  expect_open_error(mt_path(p, sizeof p, "missing.mp4"), AD_ERR_IO);
  write_bytes(mt_path(p, sizeof p, "empty.mp4"), NULL, 0);
  expect_open_error(p, AD_ERR_PARSE);
  unsigned char junk[20000];
  unsigned s = 12345;
  for (size_t i = 0; i < sizeof junk; i++) {
    s = s * 1103515245u + 12345u;
    junk[i] = (unsigned char)(s >> 16);
  }
  write_bytes(mt_path(p, sizeof p, "junk.mkv"), junk, sizeof junk);
  expect_open_error(p, AD_ERR_PARSE);
  write_bytes(mt_path(p, sizeof p, "junk.avi"), junk, sizeof junk);
  expect_open_error(p, AD_ERR_PARSE);
  const char *text = "time,u,v\n0,1,2\n1,2,3\n";
  write_bytes(mt_path(p, sizeof p, "text.mp4"), (const unsigned char *)text, strlen(text));
  expect_open_error(p, AD_ERR_PARSE);
  /* a folder without images, and a pattern matching nothing */
  expect_open_error(mt_scratch(), AD_ERR_PARSE);
  expect_open_error(mt_path(p, sizeof p, "none%04d.png"), AD_ERR_IO);
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK(ad_video_open("", NULL, &v, &err) == AD_ERR_BAD_INPUT);
  AdVideoOptions o = ad_video_default_options();
  o.sequence_rate_hz = -1.0;
  AD_CHECK(ad_video_open(p, &o, &v, &err) == AD_ERR_BAD_INPUT);
}

/* Reads every frame of a damaged file: each read must give the frame's own
 * code or an error naming the file and frame. Returns the errors seen
 * (opening refused counts as N). */
static long read_damaged(const char *path, long *wrong)
{
  AdVideo *v = NULL;
  AdError err;
  *wrong = 0;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK) {
    AD_CHECK_MSG(strstr(err.message, path) != NULL, "%s", err.message);
    return N;
  }
  long n = ad_video_info(v)->n_frames, errors = 0;
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  long order[N];
  mt_shuffle(order, N, 3);
  for (long k = 0; k < N; k++) {
    long i = order[k];
    if (i >= n)
      continue;
    AdStatus s = ad_video_read_rgb(v, i, img, &err);
    if (s != AD_OK) {
      errors++;
      AD_CHECK_MSG(strstr(err.message, path) && err.frame == i, "frame %ld: %s", i,
                   err.message);
    } else if (mt_read_rgb(img) != i) {
      (*wrong)++;
      fprintf(stderr, "%s: frame %ld read as %ld\n", path, i, mt_read_rgb(img));
    }
  }
  ad_image_rgb_free(img);
  ad_video_free(v);
  return errors + (N - n);
}

static void test_truncated(void)
{
  const char *names[] = {"t.mp4", "t.mkv", "t.avi", "t.mov", "tm.avi", "tm.mkv"};
  const AdVideoCodec codecs[] = {AD_VIDEO_CODEC_H264, AD_VIDEO_CODEC_H264, AD_VIDEO_CODEC_MPEG4,
                                 AD_VIDEO_CODEC_MPEG4, AD_VIDEO_CODEC_MJPEG,
                                 AD_VIDEO_CODEC_MJPEG};
  for (int k = 0; k < 6; k++) {
    char p[600], q[600];
    mt_path(p, sizeof p, names[k]);
    AdVideoWriterOptions o = ad_video_writer_default_options();
    o.codec = codecs[k];
    o.max_b_frames = strstr(names[k], ".avi") ? 0 : 2;
    o.threads = 1;
    AD_CHECK(mt_write_video(p, W, H, N, &o) == 0);
    size_t n = 0;
    unsigned char *all = read_bytes(p, &n);
    AD_CHECK(all && n > 1000);
    if (!all)
      continue;
    const double cuts[] = {0.97, 0.6, 0.3, 0.05};
    for (int c = 0; c < 4; c++) {
      snprintf(q, sizeof q, "%s/cut%d-%s", mt_scratch(), c, names[k]);
      write_bytes(q, all, (size_t)((double)n * cuts[c]));
      long wrong = 0;
      long errors = read_damaged(q, &wrong);
      AD_CHECK_MSG(wrong == 0, "%s: %ld wrong frames", q, wrong);
      AD_CHECK_MSG(errors > 0, "%s: truncated to %.0f %% and no error", q, 100 * cuts[c]);
    }
    free(all);
  }
}

/* Bytes overwritten in the middle of the file: lost frames are errors,
 * never other frames. MJPEG frames stand alone, so the damaged ones must
 * be reported. */
static void test_damaged_middle(void)
{
  const char *names[] = {"d.avi", "d.mkv", "dh.mkv", "dh.mp4"};
  const AdVideoCodec codecs[] = {AD_VIDEO_CODEC_MJPEG, AD_VIDEO_CODEC_MJPEG, AD_VIDEO_CODEC_H264,
                                 AD_VIDEO_CODEC_H264};
  for (int k = 0; k < 4; k++) {
    char p[600];
    mt_path(p, sizeof p, names[k]);
    AdVideoWriterOptions o = ad_video_writer_default_options();
    o.codec = codecs[k];
    o.max_b_frames = k >= 2 ? 2 : 0;
    o.threads = 1;
    AD_CHECK(mt_write_video(p, W, H, N, &o) == 0);
    size_t n = 0;
    unsigned char *all = read_bytes(p, &n);
    if (!all)
      continue;
    /* random bytes over 3 % of the file, at 40 % (past the headers; the MP4
     * index is at the end) */
    unsigned s = 99;
    for (size_t i = (size_t)(0.40 * (double)n); i < (size_t)(0.43 * (double)n); i++) {
      s = s * 1103515245u + 12345u;
      all[i] = (unsigned char)(s >> 16);
    }
    write_bytes(p, all, n);
    free(all);
    long wrong = 0;
    long errors = read_damaged(p, &wrong);
    AD_CHECK_MSG(wrong == 0, "%s: %ld wrong frames", p, wrong);
    if (codecs[k] == AD_VIDEO_CODEC_MJPEG)
      AD_CHECK_MSG(errors > 0, "%s: damaged MJPEG frames not reported", p);
    printf("  %s: %ld frames reported as not decodable\n", names[k], errors);
  }
}

static void test_bad_calls(void)
{
  char p[600];
  mt_path(p, sizeof p, "ok.mkv");
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.threads = 1;
  AD_CHECK(mt_write_video(p, W, H, 10, &o) == 0);
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK(ad_video_open(p, NULL, &v, &err) == AD_OK);
  if (!v)
    return;
  AdImageRGB *img = ad_image_rgb_new(W, H, 0), *small = ad_image_rgb_new(W / 2, H, 0);
  AD_CHECK(ad_video_read_rgb(v, 10, img, &err) == AD_ERR_RANGE && err.frame == 10);
  AD_CHECK(strstr(err.message, p) != NULL);
  AD_CHECK(ad_video_read_rgb(v, -1, img, &err) == AD_ERR_RANGE);
  AD_CHECK(ad_video_read_rgb(v, 3, small, &err) == AD_ERR_BAD_INPUT);
  /* after errors the reader still gives the right frames */
  AD_CHECK(ad_video_read_rgb(v, 3, img, &err) == AD_OK && mt_read_rgb(img) == 3);
  AD_CHECK(ad_video_read_rgb(v, 9, img, &err) == AD_OK && mt_read_rgb(img) == 9);
  float *a = NULL;
  long na = 0;
  int rate = 0;
  AD_CHECK(ad_video_read_audio(v, &a, &na, &rate, NULL, &err) == AD_ERR_PARSE && a == NULL);
  ad_image_rgb_free(img);
  ad_image_rgb_free(small);
  ad_video_free(v);
  ad_video_free(NULL);

  /* writer refusals */
  AdVideoWriter *w = NULL;
  AD_CHECK(ad_video_writer_open(mt_path(p, sizeof p, "x.webp"), W, H, &o, &w, &err) ==
           AD_ERR_BAD_INPUT && w == NULL);
  AD_CHECK(ad_video_writer_open(mt_path(p, sizeof p, "odd.mp4"), 161, 120, &o, &w, &err) ==
           AD_ERR_BAD_INPUT);
  AdVideoWriterOptions b = o;
  b.max_b_frames = 2;
  AD_CHECK(ad_video_writer_open(mt_path(p, sizeof p, "b.avi"), W, H, &b, &w, &err) ==
           AD_ERR_BAD_INPUT);
  b = o;
  b.start_frames = 3;
  AD_CHECK(ad_video_writer_open(mt_path(p, sizeof p, "s.avi"), W, H, &b, &w, &err) ==
           AD_ERR_BAD_INPUT);
  b = o;
  b.rate_hz = 0.0;
  AD_CHECK(ad_video_writer_open(mt_path(p, sizeof p, "r.mkv"), W, H, &b, &w, &err) ==
           AD_ERR_BAD_INPUT);
  AD_CHECK(ad_video_writer_open(mt_path(p, sizeof p, "nodir/x.mkv"), W, H, &o, &w, &err) ==
           AD_ERR_IO);
  AD_CHECK(ad_video_writer_open(mt_path(p, sizeof p, "w.mkv"), W, H, &o, &w, &err) == AD_OK);
  if (w) {
    AdImageRGB *wrong = ad_image_rgb_new(W, H / 2, 0);
    AD_CHECK(ad_video_writer_add_rgb(w, wrong, &err) == AD_ERR_BAD_INPUT);
    float x = 0.0f;
    AD_CHECK(ad_video_writer_add_audio(w, &x, 1, &err) == AD_ERR_BAD_INPUT);
    ad_image_rgb_free(wrong);
    ad_video_writer_free(w); /* without close: no leak, no crash */
  }
  AdImageRGB *s = ad_image_rgb_new(4, 4, 0);
  AD_CHECK(ad_still_write_rgb(mt_path(p, sizeof p, "x.gif"), s, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_still_write_rgb(mt_path(p, sizeof p, "nodir/x.png"), s, &err) == AD_ERR_IO);
  ad_image_rgb_free(s);
}

int main(void)
{
  AD_TEST_RUN(test_unreadable);
  AD_TEST_RUN(test_truncated);
  AD_TEST_RUN(test_damaged_middle);
  AD_TEST_RUN(test_bad_calls);
  mt_cleanup();
  return ad_test_finish();
}
