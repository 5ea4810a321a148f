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
#include <unistd.h>

#define W 160
#define H 120
#define RATE 25.0
#define AR 48000
#define CLICK 10 /* the click's frame within each input */

static const long n_in[3] = {30, 45, 20};

/* Frames first … first + n − 1 (their codes), B-frames, with a mono track
 * that is silent but for a 1 ms click at frame CLICK of this input. */
static int write_part(const char *path, long first, long n, int w, int audio)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = RATE;
  o.max_b_frames = 2;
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

static char part[3][600];

static void test_join(void)
{
  long first = 0;
  for (int k = 0; k < 3; k++) {
    char name[32];
    snprintf(name, sizeof name, "part%d.mp4", k);
    mt_path(part[k], sizeof part[k], name);
    AD_CHECK(write_part(part[k], first, n_in[k], W, 1) == 0);
    first += n_in[k];
  }
  char out[600];
  mt_path(out, sizeof out, "session.mp4");
  const char *const in[3] = {part[0], part[1], part[2]};
  AdError err;
  AD_CHECK_MSG(ad_video_join(in, 3, out, &err) == AD_OK, "%s", err.message);
  AdVideo *v = NULL;
  AD_CHECK_MSG(ad_video_open(out, NULL, &v, &err) == AD_OK, "%s", err.message);
  if (!v)
    return;
  const AdVideoInfo *info = ad_video_info(v);
  AD_CHECK_MSG(info->n_frames == first, "%ld frames, not %ld", info->n_frames, first);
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
    AD_CHECK_MSG(fabs(got - want) < 0.002, "input %d: click at %.4f s, its frame at %.4f s", k,
                 got, want);
    base += n_in[k];
  }
  free(a);
  ad_video_free(v);
  AD_CHECK_MSG(mt_check_all_frames(out, first, 0) == 0, "joined file");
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
}

int main(void)
{
  AD_TEST_RUN(test_join);
  AD_TEST_RUN(test_refused);
  mt_cleanup();
  return ad_test_finish();
}
