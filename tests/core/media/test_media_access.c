/* Frame-exact random access (media.h) over a matrix of containers and
 * codecs written by the writer: MP4, MKV and MOV with H.264 and B-frames,
 * MOV and MKV with MPEG-4 part 2 (B-frames too), AVI with MJPEG and with
 * MPEG-4, a start offset (MP4/MOV get an edit list). Every frame carries its
 * own index as a block code; every frame read forwards, backwards and in
 * random order must decode to its own index. The metadata is checked
 * against what was written, and the B-frame files are checked to really
 * reorder (presentation order ≠ decode order) so the test covers it. */
#include "ad_test.h"
#include "media_test_util.h"
#include "media_private.h"

typedef struct {
  const char *name;
  AdVideoCodec codec;
  const char *codec_name; /* as the decoder reports it */
  int b_frames, gop;
  long start_frames;
  double rate_hz;
  int memcheck; /* also read under the memory checker (see test_matrix) */
} Case;

static const Case cases[] = {
  {"h264-bf3.mp4", AD_VIDEO_CODEC_H264, "h264", 3, 12, 0, 25.0, 1},
  {"h264-bf2.mkv", AD_VIDEO_CODEC_H264, "h264", 2, 10, 0, 30.0, 0},
  {"h264-bf3.mov", AD_VIDEO_CODEC_H264, "h264", 3, 15, 0, 25.0, 0},
  {"h264-nob.mp4", AD_VIDEO_CODEC_H264, "h264", 0, 30, 0, 60.0, 0},
  {"mpeg4-bf2.mov", AD_VIDEO_CODEC_MPEG4, "mpeg4", 2, 12, 0, 25.0, 0},
  {"mpeg4-bf1.mkv", AD_VIDEO_CODEC_MPEG4, "mpeg4", 1, 8, 0, 50.0, 1},
  {"mjpeg.avi", AD_VIDEO_CODEC_MJPEG, "mjpeg", 0, 1, 0, 25.0, 1},
  {"mpeg4.avi", AD_VIDEO_CODEC_MPEG4, "mpeg4", 0, 12, 0, 30.0, 0},
  {"mjpeg.mkv", AD_VIDEO_CODEC_MJPEG, "mjpeg", 0, 1, 0, 24.0, 0},
  {"h264-start.mp4", AD_VIDEO_CODEC_H264, "h264", 2, 12, 7, 25.0, 0},
  {"h264-start.mov", AD_VIDEO_CODEC_H264, "h264", 3, 12, 12, 30.0, 1},
  {"h264-start.mkv", AD_VIDEO_CODEC_H264, "h264", 3, 12, 5, 25.0, 1},
};

#define N_FRAMES 60
#define W 160
#define H 120

/* 1 when some packet is decoded before a frame shown earlier. */
static int reorders(const AdVideo *v)
{
  for (long d = 1; d < v->n_pk; d++)
    if (v->pk[d].ts < v->pk[d - 1].ts)
      return 1;
  return 0;
}

static void test_matrix(void)
{
  /* Under the memory checker (ARMDYN_TRACK_QUICK=1, scripts/test.sh) the
   * files marked memcheck: each container (MP4, MKV, MOV, AVI), codec,
   * B-frames or none and a start offset with and without an edit list,
   * once; the normal and sanitizer builds read all of them. */
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    const Case *k = &cases[c];
    if (quick && !k->memcheck)
      continue;
    if (!ad_video_codec_available(k->codec)) {
      printf("SKIP %s: no encoder\n", k->name);
      continue;
    }
    char path[600];
    mt_path(path, sizeof path, k->name);
    AdVideoWriterOptions o = ad_video_writer_default_options();
    o.codec = k->codec;
    o.max_b_frames = k->b_frames;
    o.gop = k->gop;
    o.rate_hz = k->rate_hz;
    o.start_frames = k->start_frames;
    o.threads = 1;
    AD_CHECK_MSG(mt_write_video(path, W, H, N_FRAMES, &o) == 0, "%s", k->name);

    AdVideo *v = NULL;
    AdError err;
    AdVideoOptions vo = ad_video_default_options();
    vo.decoder_threads = 1; /* frame threads add their own delay to the packet counts */
    AD_CHECK_MSG(ad_video_open(path, &vo, &v, &err) == AD_OK, "%s", err.message);
    if (!v)
      continue;
    const AdVideoInfo *in = ad_video_info(v);
    AD_CHECK_MSG(in->n_frames == N_FRAMES, "%s: %ld frames", k->name, in->n_frames);
    AD_CHECK_MSG(in->width == W && in->height == H, "%s: %d × %d", k->name, in->width,
                 in->height);
    AD_CHECK_MSG(strcmp(in->codec, k->codec_name) == 0, "%s: codec %s", k->name, in->codec);
    AD_CHECK_ABS(in->rate_hz, k->rate_hz, 1e-6 * k->rate_hz);
    AD_CHECK_ABS(in->duration_s, N_FRAMES / k->rate_hz, 1e-3);
    AD_CHECK_MSG(!in->variable_rate, "%s flagged variable rate", k->name);
    AD_CHECK_MSG(!in->has_audio && in->audio_rate_hz == 0, "%s: audio", k->name);
    AD_CHECK_MSG(!in->is_sequence && in->rotation_deg == 0, "%s", k->name);
    AD_CHECK_ABS(in->start_time_s, (double)k->start_frames / k->rate_hz, 2e-3);
    for (long i = 0; i < N_FRAMES; i += 7)
      AD_CHECK_ABS(ad_video_frame_time_s(v, i), (double)i / k->rate_hz, 1e-3);
    AD_CHECK(isnan(ad_video_frame_time_s(v, N_FRAMES)) && isnan(ad_video_frame_time_s(v, -1)));
    AD_CHECK(ad_video_frame_is_key(v, 0));
    if (k->b_frames > 0 && k->codec != AD_VIDEO_CODEC_MJPEG)
      AD_CHECK_MSG(reorders(v), "%s: written with B-frames but no reordering", k->name);
    long keys = 0;
    for (long i = 0; i < N_FRAMES; i++)
      keys += ad_video_frame_is_key(v, i);
    /* x264 and MJPEG keep the GOP exactly; MPEG-4 part 2 may close one early */
    long expect_keys = k->gop == 1 ? N_FRAMES : (N_FRAMES + k->gop - 1) / k->gop;
    AD_CHECK_MSG(k->codec == AD_VIDEO_CODEC_MPEG4 ? keys >= expect_keys && keys <= expect_keys + 2
                                                  : keys == expect_keys,
                 "%s: %ld key frames, %ld expected", k->name, keys, expect_keys);
    /* cost: a random read decodes from its key frame (or from up to 2
     * packets before it, decoding on), not from the start; the decoder's
     * reorder delay adds up to 6 packets. Reading on sequentially never
     * seeks. */
    long order[N_FRAMES];
    mt_shuffle(order, N_FRAMES, 17);
    AdImageRGB *img = ad_image_rgb_new(W, H, 0);
    AdImage8 *g = ad_image8_new(W, H, 0), *g2 = ad_image8_new(W, H, 0);
    long too_many = 0;
    for (long j = 0; j < N_FRAMES; j++) {
      long i = order[j], sent = v->n_sent;
      ad_video_read_rgb(v, i, img, &err);
      too_many += v->n_sent - sent > v->dec_of[i] - v->key_of[i] + 1 + 2 + 6;
    }
    AD_CHECK_MSG(too_many == 0, "%s: %ld random reads decoded more than their GOP", k->name,
                 too_many);
    long seeks = v->n_seeks;
    for (long i = 0; i < N_FRAMES; i++)
      ad_video_read_grey(v, i, g, &err);
    AD_CHECK_MSG(v->n_seeks - seeks <= 1, "%s: %ld seeks reading in order", k->name,
                 v->n_seeks - seeks);
    /* grey (from the luma plane) agrees with the grey of the RGB picture */
    ad_video_read_rgb(v, 20, img, &err);
    ad_video_read_grey(v, 20, g, &err);
    ad_image_rgb_to_grey(g2, img, &err);
    double mad = 0.0;
    for (size_t p = 0; p < (size_t)W * H; p++)
      mad += fabs((double)g->pixels[p] - (double)g2->pixels[p]);
    AD_CHECK_MSG(mad / (W * H) < 3.0, "%s: grey and RGB differ by %.2f on average", k->name,
                 mad / (W * H));
    ad_image_rgb_free(img);
    ad_image8_free(g);
    ad_image8_free(g2);
    ad_video_free(v);

    long wrong = mt_check_all_frames(path, N_FRAMES, 0);
    AD_CHECK_MSG(wrong == 0, "%s: %ld frames read wrong", k->name, wrong);
    printf("  %-16s %ld wrong\n", k->name, wrong);
  }
}

/* The code reader itself: it must reject what is not a clean frame (or the
 * test would prove nothing). */
static void test_code_reader(void)
{
  AdImageRGB *a = ad_image_rgb_new(W, H, 0), *b = ad_image_rgb_new(W, H, 0);
  for (long i = 0; i <= MT_MAX_INDEX; i += 97) {
    mt_paint(a, i);
    AD_CHECK(mt_read_rgb(a) == i);
  }
  /* a 50/50 blend of two frames (what a wrong reference gives) is refused */
  mt_paint(a, 5);
  mt_paint(b, 6);
  for (size_t p = 0; p < (size_t)W * H * 3; p++)
    a->pixels[p] = (unsigned char)((a->pixels[p] + b->pixels[p]) / 2);
  AD_CHECK(mt_read_rgb(a) == -1);
  /* one flipped block breaks the check bits */
  long flips = 0;
  for (long i = 0; i < 64; i++) {
    mt_paint(a, i);
    for (int y = 0; y < H / 4; y++)
      for (int x = 0; x < W / 4; x++)
        for (int ch = 0; ch < 3; ch++)
          a->pixels[3 * (y * W + x) + ch] = (unsigned char)(255 - a->pixels[3 * (y * W + x) + ch]);
    flips += mt_read_rgb(a) == -1;
  }
  AD_CHECK_MSG(flips >= 60, "%ld of 64 single-block flips detected", flips);
  ad_image_rgb_free(a);
  ad_image_rgb_free(b);
}

/* Sizes: odd, tiny, wide; the read is exact whatever the size. */
static void test_sizes(void)
{
  static const int sizes[][2] = {{64, 48}, {322, 180}, {96, 96}};
  for (int s = 0; s < 3; s++) {
    char path[600], name[64];
    snprintf(name, sizeof name, "size-%dx%d.mkv", sizes[s][0], sizes[s][1]);
    mt_path(path, sizeof path, name);
    AdVideoWriterOptions o = ad_video_writer_default_options();
    o.max_b_frames = 2;
    o.threads = 1;
    AD_CHECK(mt_write_video(path, sizes[s][0], sizes[s][1], 20, &o) == 0);
    AD_CHECK_MSG(mt_check_all_frames(path, 20, 0) == 0, "%s", name);
  }
}

int main(void)
{
  AD_TEST_RUN(test_code_reader);
  AD_TEST_RUN(test_matrix);
  AD_TEST_RUN(test_sizes);
  mt_cleanup();
  return ad_test_finish();
}
