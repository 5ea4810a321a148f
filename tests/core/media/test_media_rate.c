/* Frame rates that change mid-file and gaps in the timestamps (media.h,
 * video_index.c): what a phone writes when it goes from 60 to 30 Hz (or 30
 * to 15 in low light) in one recording, and when it drops frames. Files
 * made by ffmpeg from frames that carry their index (block code), their
 * presentation times set by an expression — the truth for every frame.
 *  - A rate change (60 → 30, 30 → 15, 30 → 60 Hz; MP4 at 1/6000 s, MKV at
 *    1 ms): flagged variable_rate, every picture one frame (no invented
 *    missing frames: 60 → 30 was taken for 60 Hz with 149 frames missing),
 *    frame i carries code i read in any order, its time the set one.
 *  - A gap (0.2 s at 30 Hz, 6 frames) and a burst of 5 dropped frames one
 *    apart: constant rate, frames numbered by time, the missing ones errors
 *    naming the frame, the others their code at slot = time × rate. */
#include "ad_test.h"
#include "media_test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define W 160
#define H 120
#define N 120

typedef struct {
  const char *name;
  const char *pts;   /* setpts expression in seconds of picture N */
  const char *extra; /* container options */
  int variable;
  double rate_hz;    /* constant cases: the rate; variable: 0 */
  long missing;
  double (*time_of)(long code); /* truth: time of picture `code`, s */
} Case;

static double t_60_30(long c) { return c < 60 ? c / 60.0 : 1.0 + (c - 60) / 30.0; }
static double t_30_15(long c) { return c < 60 ? c / 30.0 : 2.0 + (c - 60) / 15.0; }
static double t_30_60(long c) { return c < 60 ? c / 30.0 : 2.0 + (c - 60) / 60.0; }
static double t_gap(long c) { return c / 30.0 + (c >= 50 ? 0.2 : 0.0); }
/* pictures 41, 43, 45, 47, 49 dropped (codes renumbered: picture c is
 * frame c for c ≤ 40, then 40 + 2 (c − 40) up to 50, then c + 5) */
static double t_burst(long c)
{
  long slot = c <= 40 ? c : c <= 45 ? 40 + 2 * (c - 40) : c + 5;
  return slot / 30.0;
}

#define P6030 "if(lt(N\\,60)\\,N/60\\,1+(N-60)/30)"
#define P3015 "if(lt(N\\,60)\\,N/30\\,2+(N-60)/15)"
#define P3060 "if(lt(N\\,60)\\,N/30\\,2+(N-60)/60)"
#define PGAP "N/30+gte(N\\,50)*0.2"
#define PBURST "if(lte(N\\,40)\\,N\\,if(lte(N\\,45)\\,40+2*(N-40)\\,N+5))/30"

static const Case cases[] = {
  {"r60to30.mp4", P6030, "-video_track_timescale 6000", 1, 0, 0, t_60_30},
  {"r60to30.mkv", P6030, "", 1, 0, 0, t_60_30},
  {"r30to15.mp4", P3015, "-video_track_timescale 6000", 1, 0, 0, t_30_15},
  {"r30to60.mkv", P3060, "", 1, 0, 0, t_30_60},
  {"gap.mp4", PGAP, "-video_track_timescale 6000", 0, 30.0, 6, t_gap},
  {"gap.mkv", PGAP, "", 0, 30.0, 6, t_gap},
  {"burst.mp4", PBURST, "-video_track_timescale 6000", 0, 30.0, 5, t_burst},
};

static void run_case(const Case *k, const char *raw)
{
  char out[600], args[2000];
  mt_path(out, sizeof out, k->name);
  snprintf(args, sizeof args,
           "-f rawvideo -pix_fmt rgb24 -s %dx%d -r 30 -i '%s' -vf \"settb=1/6000,setpts=(%s)/TB\" "
           "-fps_mode vfr -enc_time_base 1:6000 -c:v libx264 -preset veryfast -crf 18 -bf 2 -g 12 "
           "-pix_fmt yuv420p %s '%s'", W, H, raw, k->pts, k->extra, out);
  if (mt_run_ffmpeg(args) != 0) {
    AD_CHECK_MSG(0, "%s: ffmpeg could not make it", k->name);
    return;
  }
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(out, NULL, &v, &err) != AD_OK) {
    AD_CHECK_MSG(0, "%s: %s", k->name, err.message);
    return;
  }
  const AdVideoInfo *in = ad_video_info(v);
  long frames = N + k->missing;
  AD_CHECK_MSG(in->variable_rate == k->variable && in->n_missing == k->missing &&
                   in->n_frames == frames,
               "%s: variable %d, %ld frames, %ld missing (%d, %ld, %ld expected)", k->name,
               in->variable_rate, in->n_frames, in->n_missing, k->variable, frames, k->missing);
  double span = k->time_of(N - 1) - k->time_of(0);
  if (k->variable)
    AD_CHECK_MSG(fabs(in->rate_hz - (N - 1) / span) < 0.02, "%s: mean rate %.4f, %.4f expected",
                 k->name, in->rate_hz, (N - 1) / span);
  else
    AD_CHECK_MSG(fabs(in->rate_hz - k->rate_hz) < 1e-6, "%s: rate %.6f", k->name, in->rate_hz);
  /* every slot: the picture whose time it is, or an error naming it */
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  long order[N + 16], wrong = 0, errors = 0;
  mt_shuffle(order, frames, 9);
  long slot_of[N];
  for (long c = 0; c < N; c++)
    slot_of[c] = k->variable ? c : lround(k->time_of(c) * k->rate_hz);
  for (long j = 0; j < frames && in->n_frames == frames; j++) {
    long f = order[j], want = -1;
    for (long c = 0; c < N; c++)
      if (slot_of[c] == f)
        want = c;
    AdStatus s = ad_video_read_rgb(v, f, img, &err);
    if (want < 0) {
      errors += s != AD_OK;
      AD_CHECK_MSG(s != AD_OK && err.frame == f && strstr(err.message, out),
                   "%s: missing frame %ld read (%s)", k->name, f, s == AD_OK ? "" : err.message);
      continue;
    }
    if (s != AD_OK || mt_read_rgb(img) != want) {
      wrong++;
      fprintf(stderr, "%s: frame %ld: code %ld, %ld expected (%s)\n", k->name, f,
              s == AD_OK ? mt_read_rgb(img) : -1, want, s == AD_OK ? "" : err.message);
    }
    /* MKV stores times in ms */
    double t = ad_video_frame_time_s(v, f), truth = k->time_of(want) - k->time_of(0);
    AD_CHECK_MSG(fabs(t - truth) < 0.0011, "%s: frame %ld at %.4f s, %.4f s expected", k->name,
                 f, t, truth);
  }
  AD_CHECK_MSG(wrong == 0 && errors == k->missing, "%s: %ld wrong, %ld missing reads", k->name,
               wrong, errors);
  printf("  %-12s %s, %ld frames, %ld missing, %.3f Hz\n", k->name,
         in->variable_rate ? "variable" : "constant", in->n_frames, in->n_missing, in->rate_hz);
  ad_image_rgb_free(img);
  ad_video_free(v);
}

static void test_rates(void)
{
  if (!mt_ffmpeg() || !mt_have_encoder("libx264")) {
    printf("SKIP: no ffmpeg with libx264\n");
    return;
  }
  char raw[600];
  AD_CHECK(mt_write_raw(mt_path(raw, sizeof raw, "rate.rgb"), W, H, N, 0) == 0);
  /* under the memory checker (ARMDYN_TRACK_QUICK, scripts/test.sh): the two
   * rate changes that were misread and the burst of drops */
  int memcheck = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
    if (!memcheck || i == 0 || i == 2 || i == 6)
      run_case(&cases[i], raw);
}

int main(void)
{
  AD_TEST_RUN(test_rates);
  mt_cleanup();
  return ad_test_finish();
}
