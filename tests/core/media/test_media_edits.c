/* Files as other programs write them (made with the ffmpeg program from a
 * coded video of the writer): an MP4/MOV cut by stream copy at a non-key
 * frame (an edit list: the pictures before the cut are decoded but must
 * not be numbered), a start time ≠ 0 (-itsoffset), variable frame rate
 * (flagged, real timestamps), and a rotation tag (checked against ffmpeg's
 * own auto-rotated picture). Skipped when ffmpeg is not installed. */
#include "ad_test.h"
#include "media_test_util.h"
#include "media_private.h"

#define W 160
#define H 120
#define N 60
#define RATE 25.0

static char src_mp4[600], src_mkv[600];

static int make_sources(void)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = RATE;
  o.max_b_frames = 3;
  o.gop = 12;
  o.threads = 1;
  mt_path(src_mp4, sizeof src_mp4, "src.mp4");
  mt_path(src_mkv, sizeof src_mkv, "src.mkv");
  return mt_write_video(src_mp4, W, H, N, &o) || mt_write_video(src_mkv, W, H, N, &o);
}

/* ffmpeg -ss T -i src -c copy: frame 0 of the cut is frame T·rate of the
 * source, though decoding starts at the key frame before. */
static void test_edit_list_cut(void)
{
  const char *ext[] = {"mp4", "mov"};
  const double cut_s[] = {1.0, 0.52}; /* frames 25 and 13: neither is a key frame */
  for (int e = 0; e < 2; e++)
    for (int c = 0; c < 2; c++) {
      char out[600], name[64], args[1400];
      snprintf(name, sizeof name, "cut-%d.%s", c, ext[e]);
      mt_path(out, sizeof out, name);
      snprintf(args, sizeof args, "-ss %.2f -i '%s' -c copy '%s'", cut_s[c], src_mp4, out);
      AD_CHECK(mt_run_ffmpeg(args) == 0);
      long first = (long)(cut_s[c] * RATE + 0.5);
      AdVideo *v = NULL;
      AdError err;
      AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
      if (!v)
        continue;
      /* the edit list is there: packets before the cut are in the file */
      AD_CHECK_MSG(v->n_pk > ad_video_info(v)->n_frames, "%s: %ld packets, %ld frames", name,
                   v->n_pk, ad_video_info(v)->n_frames);
      AD_CHECK(!ad_video_info(v)->variable_rate);
      AD_CHECK_ABS(ad_video_info(v)->rate_hz, RATE, 1e-6);
      ad_video_free(v);
      long wrong = mt_check_all_frames(out, N - first, first);
      AD_CHECK_MSG(wrong == 0, "%s: %ld wrong", name, wrong);
    }
}

/* -itsoffset: the first timestamp is 2 s; frame numbers are unchanged. */
static void test_start_offset(void)
{
  const char *src[] = {src_mp4, src_mkv};
  const char *names[] = {"offset.mp4", "offset.mkv"};
  for (int k = 0; k < 2; k++) {
    char out[600], args[1400];
    mt_path(out, sizeof out, names[k]);
    snprintf(args, sizeof args, "-itsoffset 2 -i '%s' -c copy '%s'", src[k], out);
    AD_CHECK(mt_run_ffmpeg(args) == 0);
    AdVideo *v = NULL;
    AdError err;
    AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
    if (!v)
      continue;
    AD_CHECK_ABS(ad_video_info(v)->start_time_s, 2.0, 0.002);
    AD_CHECK_ABS(ad_video_frame_time_s(v, 10), 10 / RATE, 0.001);
    AD_CHECK(ad_video_info(v)->n_frames == N);
    ad_video_free(v);
    AD_CHECK_MSG(mt_check_all_frames(out, N, 0) == 0, "%s", names[k]);
  }
}

/* Intervals alternating 40 and 60 ms: flagged variable, true times kept. */
static void test_variable_rate(void)
{
  const char *names[] = {"vfr.mkv", "vfr.mp4"};
  for (int k = 0; k < 2; k++) {
    char out[600], args[1400];
    mt_path(out, sizeof out, names[k]);
    snprintf(args, sizeof args,
             "-i '%s' -vf \"settb=1/1000,setpts=(N+0.5*floor(N/2))/25/TB\" -fps_mode passthrough -enc_time_base 1:1000 "
             "-c:v libx264 -preset veryfast -crf 18 -bf 2 -g 12 '%s'", src_mkv, out);
    AD_CHECK(mt_run_ffmpeg(args) == 0);
    AdVideo *v = NULL;
    AdError err;
    AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
    if (!v)
      continue;
    const AdVideoInfo *in = ad_video_info(v);
    AD_CHECK_MSG(in->variable_rate, "%s not flagged variable", names[k]);
    AD_CHECK(in->n_frames == N);
    for (long i = 0; i < N; i++)
      AD_CHECK_ABS(ad_video_frame_time_s(v, i), ((double)i + 0.5 * (double)(i / 2)) / RATE,
                   0.0015);
    /* mean rate: 59 intervals over the span */
    double span = ((N - 1) + 0.5 * ((N - 1) / 2)) / RATE;
    AD_CHECK_ABS(in->rate_hz, (N - 1) / span, 0.05);
    ad_video_free(v);
    AD_CHECK_MSG(mt_check_all_frames(out, N, 0) == 0, "%s", names[k]);
  }
}

/* Frames 20-24 dropped from a constant-rate file (a camera dropping
 * frames): the others keep their numbers (= time × rate), the missing ones
 * are errors naming the frame; the file is not flagged variable. */
static void test_dropped_frames(void)
{
  /* AVI has no timestamps: the gap is in its chunk count (ffmpeg's AVI
   * reader turns the empty "drop frame" chunks into a timestamp gap) */
  const char *names[] = {"drop.mkv", "drop.mp4", "drop.avi"};
  const char *codec[] = {"-enc_time_base 1:1000 -c:v libx264 -preset veryfast -crf 18 -bf 2 -g 12",
                         "-enc_time_base 1:1000 -c:v libx264 -preset veryfast -crf 18 -bf 2 -g 12",
                         "-c:v mjpeg -q:v 3"};
  for (int k = 0; k < 3; k++) {
    char out[600], args[1400];
    mt_path(out, sizeof out, names[k]);
    snprintf(args, sizeof args,
             "-i '%s' -vf \"select='not(between(n,20,24))'\" -fps_mode passthrough %s '%s'",
             src_mkv, codec[k], out);
    AD_CHECK(mt_run_ffmpeg(args) == 0);
    AdVideo *v = NULL;
    AdError err;
    AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
    if (!v)
      continue;
    const AdVideoInfo *in = ad_video_info(v);
    AD_CHECK_MSG(in->n_frames == N && in->n_missing == 5 && !in->variable_rate,
                 "%s: %ld frames, %ld missing, variable %d", names[k], in->n_frames,
                 in->n_missing, in->variable_rate);
    AD_CHECK_ABS(in->rate_hz, RATE, 1e-6);
    AD_CHECK_MSG(v->n_pk == N - 5, "%s: %ld packets", names[k], v->n_pk);
    AdImageRGB *img = ad_image_rgb_new(W, H, 0);
    long order[N];
    mt_shuffle(order, N, 5);
    for (long j = 0; j < N && in->n_frames == N; j++) {
      long i = order[j];
      AdStatus s = ad_video_read_rgb(v, i, img, &err);
      if (i >= 20 && i <= 24)
        AD_CHECK_MSG(s == AD_ERR_PARSE && err.frame == i && strstr(err.message, "missing"),
                     "%s: frame %ld: %s", names[k], i, ad_status_str(s));
      else
        AD_CHECK_MSG(s == AD_OK && mt_read_rgb(img) == i, "%s: frame %ld read as %ld",
                     names[k], i, mt_read_rgb(img));
      AD_CHECK_ABS(ad_video_frame_time_s(v, i), i / RATE, 0.001);
    }
    ad_image_rgb_free(img);
    ad_video_free(v);
  }
}

/* Codecs the writer does not make but cameras and phones do: HEVC in MOV
 * with B-frames (an iPhone's), VP9 in WebM with hidden alt-ref frames
 * (packets that show nothing on their own). */
static void test_other_codecs(void)
{
  static const struct {
    const char *name, *args, *codec;
  } k[] = {
    {"hevc.mov", "-c:v libx265 -preset ultrafast -x265-params bframes=3:keyint=12:log-level=0 "
                 "-tag:v hvc1 -pix_fmt yuv420p", "hevc"},
    {"vp9.webm", "-c:v libvpx-vp9 -deadline good -cpu-used 8 -g 12 -lag-in-frames 12 "
                 "-auto-alt-ref 1 -b:v 400k", "vp9"},
  };
  for (int i = 0; i < 2; i++) {
    char out[600], args[1400];
    mt_path(out, sizeof out, k[i].name);
    snprintf(args, sizeof args, "-i '%s' %s '%s'", src_mkv, k[i].args, out);
    if (mt_run_ffmpeg(args) != 0) {
      printf("SKIP %s: this ffmpeg cannot make it\n", k[i].name);
      continue;
    }
    AdVideo *v = NULL;
    AdError err;
    AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
    if (!v)
      continue;
    AD_CHECK_MSG(strcmp(ad_video_info(v)->codec, k[i].codec) == 0, "%s: %s", k[i].name,
                 ad_video_info(v)->codec);
    AD_CHECK_ABS(ad_video_info(v)->rate_hz, RATE, 1e-3);
    AD_CHECK(!ad_video_info(v)->variable_rate);
    ad_video_free(v);
    long wrong = mt_check_all_frames(out, N, 0);
    AD_CHECK_MSG(wrong == 0, "%s: %ld wrong", k[i].name, wrong);
  }
}

/* The rotation tag: our frame turned by rotation_deg clockwise must be
 * what ffmpeg shows (it applies the tag itself). */
static void test_rotation(void)
{
  const char *names[] = {"rot90.mp4", "rot180.mov", "rot270.mp4"};
  const int tags[] = {90, 180, 270};
  for (int k = 0; k < 3; k++) {
    char out[600], shown[600], args[1400];
    mt_path(out, sizeof out, names[k]);
    snprintf(args, sizeof args, "-i '%s' -c copy -metadata:s:v rotate=%d '%s'", src_mp4, tags[k],
             out);
    AD_CHECK(mt_run_ffmpeg(args) == 0);
    mt_path(shown, sizeof shown, "shown.pgm");
    snprintf(args, sizeof args, "-i '%s' -frames:v 1 -pix_fmt gray '%s'", out, shown);
    AD_CHECK(mt_run_ffmpeg(args) == 0);
    AdVideo *v = NULL;
    AdError err;
    AdImage8 *ref = NULL;
    AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
    AD_CHECK_MSG(ad_pgm_read(shown, &ref, &err) == AD_OK, "%s", err.message);
    if (!v || !ref) {
      ad_video_free(v);
      ad_image8_free(ref);
      continue;
    }
    int rot = ad_video_info(v)->rotation_deg;
    AD_CHECK_MSG(rot != 0 && rot % 90 == 0, "%s: rotation %d", names[k], rot);
    AdImage8 *g = ad_image8_new(W, H, 0);
    AD_CHECK(ad_video_read_grey(v, 0, g, &err) == AD_OK);
    AdImage8 *t = mt_turn_grey(g, rot);
    int same = t->width == ref->width && t->height == ref->height;
    double mad = 0.0;
    for (size_t p = 0; same && p < (size_t)t->width * (size_t)t->height; p++)
      mad += fabs((double)t->pixels[p] - (double)ref->pixels[p]);
    mad /= (double)W * H;
    AD_CHECK_MSG(same && mad < 3.0, "%s: tag %d, rotation_deg %d, shown %d × %d, mean diff %.1f",
                 names[k], tags[k], rot, ref->width, ref->height, mad);
    ad_image8_free(t);
    ad_image8_free(g);
    ad_image8_free(ref);
    ad_video_free(v);
  }
}

int main(void)
{
  if (!mt_ffmpeg()) {
    printf("SKIP: the ffmpeg program is not installed\n");
    return AD_TEST_SKIP;
  }
  if (make_sources() != 0)
    return 1;
  AD_TEST_RUN(test_edit_list_cut);
  AD_TEST_RUN(test_start_offset);
  AD_TEST_RUN(test_variable_rate);
  AD_TEST_RUN(test_dropped_frames);
  AD_TEST_RUN(test_rotation);
  AD_TEST_RUN(test_other_codecs);
  mt_cleanup();
  return ad_test_finish();
}
