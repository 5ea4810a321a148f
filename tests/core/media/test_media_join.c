/* ad_video_join (video_join.c): three recordings of one camera joined end
 * to end by stream copy. The frames carry their index as a block code, the
 * three inputs continuing one count, so the joined file must read as one
 * continuous video (every frame its own, forwards, backwards and at random;
 * a constant rate), and a click written into each input's sound at a known
 * frame must come back at that frame's time in the joined file (what audio
 * sync relies on). Inputs whose streams differ are refused naming the file,
 * and a failed join leaves no output behind and no other file touched. */
#include "ad_test.h"
#include "media_test_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define W 160
#define H 120
#define RATE 25.0
#define AR 48000
#define CLICK 10 /* the click's frame within each input */

static const long n_in[3] = {16, 26, 14};

/* How the inputs are written: container, codec, start offset (an edit
 * list in MP4), B-frames. */
typedef struct {
  const char *ext;
  AdVideoCodec codec;
  long start_frames;
  int b_frames;
} Kind;

static const Kind kinds[] = {
    {"mp4", AD_VIDEO_CODEC_AUTO, 0, 2},  /* H.264 with B-frames, as the virtual lab writes */
    {"mp4", AD_VIDEO_CODEC_AUTO, 7, 2},  /* a phone's start time ≠ 0 */
    {"mkv", AD_VIDEO_CODEC_AUTO, 0, 0},  /* (with B-frames Matroska has no decode times: refused) */
    {"mov", AD_VIDEO_CODEC_MPEG4, 0, 2},
    {"avi", AD_VIDEO_CODEC_MJPEG, 0, 0}, /* PCM sound */
};

/* Frames first … first + n − 1 (their codes), with a mono track that is
 * silent but for a 1 ms click at frame CLICK of this input. */
static int write_kind(const char *path, long first, long n, int w, int audio, const Kind *k)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = RATE;
  o.codec = k->codec;
  o.start_frames = k->start_frames;
  o.max_b_frames = k->b_frames;
  o.gop = 12;
  o.threads = 1;
  o.audio_rate_hz = audio ? AR : 0;
  AdVideoWriter *wr = NULL;
  AdError err;
  if (ad_video_writer_open(path, w, H, &o, &wr, &err) != AD_OK) {
    fprintf(stderr, "%s\n", err.message);
    return -1;
  }
  AdImageRGB *img = ad_image_rgb_new(w, H, 0);
  long per_frame = (long)(AR / RATE);
  float *a = calloc((size_t)per_frame, sizeof *a);
  int rc = img && a ? 0 : -1;
  for (long i = 0; i < n && rc == 0; i++) {
    mt_paint(img, first + i);
    for (long s = 0; s < per_frame; s++)
      a[s] = i == CLICK && s < AR / 1000 ? 0.9f : 0.0f;
    if (ad_video_writer_add_rgb(wr, img, &err) != AD_OK ||
        (audio && ad_video_writer_add_audio(wr, a, per_frame, &err) != AD_OK))
      rc = -1;
  }
  if (rc == 0 && ad_video_writer_close(wr, &err) != AD_OK)
    rc = -1;
  if (rc)
    fprintf(stderr, "%s: %s\n", path, err.message);
  ad_video_writer_free(wr);
  ad_image_rgb_free(img);
  free(a);
  return rc;
}

static int write_part(const char *path, long first, long n, int w, int audio)
{
  return write_kind(path, first, n, w, audio, &kinds[0]);
}

static char part[3][600];

static void join_kind(const Kind *kind, char (*in_path)[600])
{
  long first = 0;
  for (int k = 0; k < 3; k++) {
    char name[32];
    snprintf(name, sizeof name, "part%d-%ld.%s", k, kind->start_frames, kind->ext);
    mt_path(in_path[k], 600, name);
    AD_CHECK(write_kind(in_path[k], first, n_in[k], W, 1, kind) == 0);
    first += n_in[k];
  }
  char out[600], name[32];
  snprintf(name, sizeof name, "session-%ld.%s", kind->start_frames, kind->ext);
  mt_path(out, sizeof out, name);
  const char *const in[3] = {in_path[0], in_path[1], in_path[2]};
  AdError err;
  AD_CHECK_MSG(ad_video_join(in, 3, out, &err) == AD_OK, "%s: %s", name, err.message);
  AdVideo *v = NULL;
  AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
  if (!v)
    return;
  const AdVideoInfo *info = ad_video_info(v);
  AD_CHECK_MSG(info->n_frames == first, "%s: %ld frames, not %ld", name, info->n_frames, first);
  AD_CHECK(!info->variable_rate);
  AD_CHECK_ABS(info->rate_hz, RATE, 1e-6);
  AD_CHECK(info->has_audio && info->audio_rate_hz == AR);
  /* the clicks at their frames' times: frame CLICK of each input */
  float *a = NULL;
  long n = 0;
  int rate = 0;
  double start = 0.0;
  AD_CHECK_MSG(ad_video_read_audio(v, &a, &n, &rate, &start, &err) == AD_OK, "%s", err.message);
  AD_CHECK_MSG(fabs((double)n / AR - (double)first / RATE) < 0.1, "%ld samples for %.2f s", n,
               (double)first / RATE);
  long from = 0, base = 0;
  for (int k = 0; k < 3 && a; k++) {
    double want = info->start_time_s + ad_video_frame_time_s(v, base + CLICK);
    double got = -1.0;
    for (long i = from; i < n; i++)
      if (a[i] > 0.6f) {
        got = start + (double)i / rate;
        from = i + AR / 100;
        break;
      }
    AD_CHECK_MSG(fabs(got - want) < 0.002, "%s, input %d: click at %.4f s, its frame at %.4f s",
                 name, k, got, want);
    base += n_in[k];
  }
  free(a);
  ad_video_free(v);
  AD_CHECK_MSG(mt_check_all_frames(out, first, 0) == 0, "%s", name);
}

/* Every kind of input (in quick mode the virtual lab's and the MJPEG AVI). */
static void test_join(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") || getenv("ARMDYN_MEDIA_QUICK_READS");
  char scratch[3][600];
  for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++)
    if (!quick || k == 0 || k == 4)
      join_kind(&kinds[k], k == 0 ? part : scratch);
}

/* A recording of another size is refused, naming it, and leaves no output;
 * a missing first input touches no existing file. */
static void test_refused(void)
{
  char odd[600], out[600], keep[600];
  mt_path(odd, sizeof odd, "wide.mp4");
  mt_path(out, sizeof out, "refused.mp4");
  AD_CHECK(write_part(odd, 0, 12, W + 32, 1) == 0);
  const char *const in[2] = {part[0], odd};
  AdError err;
  AD_CHECK(ad_video_join(in, 2, out, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, odd) != NULL, "%s", err.message);
  AD_CHECK(access(out, F_OK) != 0);
  /* no audio in the second: refused as well */
  char mute[600];
  mt_path(mute, sizeof mute, "mute.mp4");
  AD_CHECK(write_part(mute, 0, 12, W, 0) == 0);
  const char *const in2[2] = {part[0], mute};
  AD_CHECK(ad_video_join(in2, 2, out, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(access(out, F_OK) != 0);
  /* a missing input: named, and the output that was there is kept */
  mt_path(keep, sizeof keep, "keep.mp4");
  FILE *f = fopen(keep, "w");
  AD_CHECK(f && fputs("x", f) >= 0 && fclose(f) == 0);
  char missing[600];
  mt_path(missing, sizeof missing, "nowhere.mp4");
  const char *const in3[2] = {missing, part[1]};
  AD_CHECK(ad_video_join(in3, 2, keep, &err) == AD_ERR_IO);
  AD_CHECK_MSG(strstr(err.message, missing) != NULL, "%s", err.message);
  AD_CHECK(access(keep, F_OK) == 0);
  const char *const in4[1] = {keep};
  AD_CHECK(ad_video_join(in4, 1, keep, &err) == AD_ERR_BAD_INPUT);
  /* the output an input under another name (a link): refused, the input kept whole */
  char alias[600];
  mt_path(alias, sizeof alias, "alias.mp4");
  AD_CHECK(symlink(part[1], alias) == 0);
  struct stat before, after;
  AD_CHECK(stat(part[1], &before) == 0);
  const char *const in5[2] = {part[0], part[1]};
  AD_CHECK(ad_video_join(in5, 2, alias, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(stat(part[1], &after) == 0 && after.st_size == before.st_size && before.st_size > 0);
  /* a file cut by stream copy at a non-key frame (an edit list hides the
   * pictures before the cut): refused, not joined with hidden pictures shown */
  if (mt_ffmpeg()) {
    char cut[600], args[1400];
    mt_path(cut, sizeof cut, "cut.mp4");
    snprintf(args, sizeof args, "-ss 0.52 -i '%s' -c copy '%s'", part[1], cut);
    AD_CHECK(mt_run_ffmpeg(args) == 0);
    const char *const in6[2] = {part[0], cut};
    AD_CHECK(ad_video_join(in6, 2, out, &err) == AD_ERR_BAD_INPUT);
    AD_CHECK_MSG(strstr(err.message, "cut by stream copy") != NULL, "%s", err.message);
    AD_CHECK(access(out, F_OK) != 0);
  } else {
    printf("SKIP: no ffmpeg program: the cut input is not checked\n");
  }
}

int main(void)
{
  AD_TEST_RUN(test_join);
  AD_TEST_RUN(test_refused);
  mt_cleanup();
  return ad_test_finish();
}
