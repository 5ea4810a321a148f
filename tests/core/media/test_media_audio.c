/* The audio track (media.h): the writer's mono track in MP4, MKV, MOV
 * (AAC) and AVI (PCM), with and without a start offset, read back as mono
 * float samples at its rate; a click written at a known frame's time must
 * come back at that time (what audio sync of two cameras relies on), and a
 * tone keeps its level and frequency. Stereo from ffmpeg is down-mixed. */
#include "ad_test.h"
#include "media_test_util.h"

#define W 160
#define H 120
#define N 50
#define RATE 25.0
#define AR 48000
#define CLICK_FRAME 30
#define PI 3.14159265358979323846

/* Writes N coded frames and N/RATE s of a 440 Hz tone (amplitude 0.25)
 * with a click (+0.9 for 1 ms) at frame CLICK_FRAME's time. */
static int write_av(const char *path, long start_frames)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = RATE;
  o.audio_rate_hz = AR;
  o.start_frames = start_frames;
  o.threads = 1;
  AdVideoWriter *w = NULL;
  AdError err;
  if (ad_video_writer_open(path, W, H, &o, &w, &err) != AD_OK) {
    fprintf(stderr, "%s\n", err.message);
    return -1;
  }
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  long per_frame = (long)(AR / RATE);
  float *a = malloc((size_t)per_frame * sizeof *a);
  int rc = 0;
  for (long i = 0; i < N && rc == 0; i++) {
    mt_paint(img, i);
    for (long s = 0; s < per_frame; s++) {
      long t = i * per_frame + s;
      a[s] = 0.25f * (float)sin(2.0 * PI * 440.0 * (double)t / AR);
      if (i == CLICK_FRAME && s < AR / 1000)
        a[s] = 0.9f;
    }
    if (ad_video_writer_add_rgb(w, img, &err) != AD_OK ||
        ad_video_writer_add_audio(w, a, per_frame, &err) != AD_OK)
      rc = -1;
  }
  if (rc == 0 && ad_video_writer_close(w, &err) != AD_OK)
    rc = -1;
  if (rc)
    fprintf(stderr, "%s\n", err.message);
  ad_video_writer_free(w);
  ad_image_rgb_free(img);
  free(a);
  return rc;
}

/* Time (s, file clock) of the first sample above 0.6. */
static double click_time(const float *a, long n, int rate, double start_s)
{
  for (long i = 0; i < n; i++)
    if (a[i] > 0.6f)
      return start_s + (double)i / rate;
  return -1.0;
}

static void test_tracks(void)
{
  const char *names[] = {"a.mp4", "a.mkv", "a.mov", "a.avi", "a-start.mp4", "a-start.mkv"};
  const long starts[] = {0, 0, 0, 0, 10, 10};
  for (int k = 0; k < 6; k++) {
    char p[600];
    mt_path(p, sizeof p, names[k]);
    AD_CHECK(write_av(p, starts[k]) == 0);
    AdVideo *v = NULL;
    AdError err;
    AD_CHECK_MSG(ad_video_open(p, NULL, &v, &err) == AD_OK, "%s", err.message);
    if (!v)
      continue;
    const AdVideoInfo *in = ad_video_info(v);
    AD_CHECK(in->has_audio && in->audio_rate_hz == AR && in->n_frames == N);
    float *a = NULL;
    long n = 0;
    int rate = 0;
    double start = -1.0;
    AD_CHECK_MSG(ad_video_read_audio(v, &a, &n, &rate, &start, &err) == AD_OK, "%s",
                 err.message);
    AD_CHECK(rate == AR);
    /* all the samples written, give or take one encoder frame of padding */
    AD_CHECK_MSG(labs(n - (long)(N / RATE * AR)) <= 2048, "%s: %ld samples", names[k], n);
    /* the click at frame 30's time on the video's clock */
    double frame_t = in->start_time_s + ad_video_frame_time_s(v, CLICK_FRAME);
    double t = click_time(a, n, rate, start);
    AD_CHECK_MSG(fabs(t - frame_t) < 0.002, "%s: click at %.4f s, frame %d at %.4f s",
                 names[k], t, CLICK_FRAME, frame_t);
    /* tone level: RMS of 0.25 sin = 0.177, over frames 5-25 */
    double ss = 0.0;
    long a0 = (long)((in->start_time_s + 0.2 - start) * AR), a1 = a0 + AR * 4 / 5;
    for (long i = a0; i < a1 && i < n; i++)
      ss += (double)a[i] * (double)a[i];
    AD_CHECK_ABS(sqrt(ss / (double)(a1 - a0)), 0.25 / sqrt(2.0), 0.01);
    free(a);
    ad_video_free(v);
    AD_CHECK_MSG(mt_check_all_frames(p, N, 0) == 0, "%s", names[k]);
  }
}

/* Stereo with opposite channels of different levels: the mono track is
 * their mean. */
static void test_stereo_downmix(void)
{
  if (!mt_ffmpeg()) {
    printf("SKIP: no ffmpeg program\n");
    return;
  }
  char p[600], args[1400];
  mt_path(p, sizeof p, "stereo.mkv");
  snprintf(args, sizeof args,
           "-f lavfi -i color=c=black:s=64x48:r=25:d=1 -f lavfi "
           "-i \"aevalsrc=0.4*sin(2*PI*300*t)|0.2*sin(2*PI*300*t):s=44100:d=1\" "
           "-c:v mjpeg -c:a pcm_s16le -shortest '%s'", p);
  AD_CHECK(mt_run_ffmpeg(args) == 0);
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(p, NULL, &v, &err) == AD_OK, "%s", err.message);
  if (!v)
    return;
  float *a = NULL;
  long n = 0;
  int rate = 0;
  AD_CHECK(ad_video_read_audio(v, &a, &n, &rate, NULL, &err) == AD_OK);
  AD_CHECK(rate == 44100 && labs(n - 44100) < 2048);
  double ss = 0.0;
  for (long i = 0; i < 44100 && i < n; i++)
    ss += (double)a[i] * (double)a[i];
  AD_CHECK_ABS(sqrt(ss / 44100.0), 0.3 / sqrt(2.0), 0.005);
  free(a);
  ad_video_free(v);
}

int main(void)
{
  AD_TEST_RUN(test_tracks);
  AD_TEST_RUN(test_stereo_downmix);
  mt_cleanup();
  return ad_test_finish();
}
