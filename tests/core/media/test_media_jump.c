/* The frame cache's reduced window (media.h, AdFrameCacheOptions
 * .view_idle_ms; frame_cache_reduced.c): after a view's read of a large
 * video at a size ≤ half (a jump), the read-ahead worker fills the window
 * around it from the reduced proxy first and reads the full-size pictures
 * only once no frame was asked for during view_idle_ms. Checked against
 * independent truths: the code each frame carries (media_test_util.h) says
 * which frame a picture is; the packets the decoders were sent say who
 * decoded what (the caller's reduced reader, the full-size readers); the
 * clock says when the full-size window came; full-size pixels equal those
 * of a reader of the source of its own, byte for byte. A full-size read
 * (a click, tracking) ends the view mode: its window comes at full size at
 * once and nothing more from the reduced proxy. After a jump the
 * neighbours wait AD_FC_JUMP_SETTLE_MS (the frame asked for is drawn
 * first), and the jump's own frame comes at full size at once after them
 * (a click's snap reads it). Bad values are refused. */
#include "ad_test.h"
#include "frame_cache_private.h"
#include "media_test_util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define N 40
#define W 1280
#define H 96
#define IDLE_MS 400
#define R 3 /* ahead and behind */

static void sleep_10ms(void)
{
  struct timespec t = {0, 10000000};
  nanosleep(&t, NULL);
}

/* How many of frames lo … hi (not `skip`) are in reduced slots, and in
 * full-size slots. */
static void count_window(AdFrameCache *c, long lo, long hi, long skip, int *red, int *full)
{
  *red = *full = 0;
  pthread_mutex_lock(&c->lock);
  for (long i = lo; i <= hi; i++) {
    if (i == skip)
      continue;
    *red += ad_fc_find_rslot(c, i) != NULL;
    *full += ad_fc_find_slot(c, i) != NULL;
  }
  pthread_mutex_unlock(&c->lock);
}

/* Packets sent to the full-size readers (the source and its proxy). */
static long full_sent(AdFrameCache *c)
{
  pthread_mutex_lock(&c->dec_lock);
  long n = c->v->n_sent + (c->proxy ? c->proxy->n_sent : 0);
  pthread_mutex_unlock(&c->dec_lock);
  return n;
}

static void test_bad_options(void)
{
  char path[600];
  mt_path(path, sizeof path, "view-narrow.avi");
  AdVideoWriterOptions o = ad_video_writer_default_options();
  AD_CHECK(mt_write_video(path, 64, 48, 4, &o) == 0);
  AdFrameCacheOptions co = ad_frame_cache_default_options();
  AD_CHECK(co.view_idle_ms == 0);
  AdFrameCache *c = NULL;
  AdError err;
  co.view_idle_ms = -1;
  AD_CHECK(ad_frame_cache_open(path, &co, &c, &err) == AD_ERR_BAD_INPUT && !c);
  AD_CHECK(strstr(err.message, "view-narrow.avi") != NULL);
  co.view_idle_ms = 60001;
  AD_CHECK(ad_frame_cache_open(path, &co, &c, &err) == AD_ERR_BAD_INPUT && !c);
}

static void test_view_window(void)
{
  if (!ad_video_codec_available(AD_VIDEO_CODEC_H264))
    return;
  char path[600];
  mt_path(path, sizeof path, "view-wide.mp4");
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.codec = AD_VIDEO_CODEC_H264;
  o.max_b_frames = 2;
  o.gop = N;
  o.threads = 1;
  AD_CHECK(mt_write_video(path, W, H, N, &o) == 0);
  AdFrameCacheOptions co = ad_frame_cache_default_options();
  co.proxy_dir = mt_scratch();
  co.max_bytes = 12 * (size_t)W * H * 3;
  co.ahead = co.behind = R;
  co.ahead_nice = 5;
  co.view_idle_ms = IDLE_MS;
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK_MSG(ad_frame_cache_open(path, &co, &c, &err) == AD_OK, "%s", err.message);
  if (!c)
    return;
  ad_frame_cache_wait_idle(c); /* the proxies made, the window at frame 0 read */
  AD_CHECK(c->reduced && c->red_ahead && c->n_rslots >= 2 * R + 1);
  AdVideo *truth = NULL; /* the source read on its own */
  AD_CHECK(ad_video_open(path, NULL, &truth, &err) == AD_OK);
  const int w = 560, h = 42; /* a view's size: under half */
  unsigned char *buf = malloc((size_t)w * h * 4), *ref = malloc((size_t)w * h * 4);
  AdImageRGB *a = ad_image_rgb_new(W, H, 0), *b = ad_image_rgb_new(W, H, 0);
  if (!c->red_ahead || !truth || !buf || !ref || !a || !b)
    goto out;

  /* A jump to 20 at a view's size: its neighbours come from the reduced
   * proxy, the full-size window waits for the views to be idle. */
  long t0 = (long)(ad_fc_now_us() / 1000);
  AD_CHECK(ad_frame_cache_get_xrgb(c, 20, buf, 4 * w, w, h, &err) == AD_OK);
  AD_CHECK(mt_read_xrgb(buf, 4 * w, w, h) == 20);
  int red = 0, full = 0;
  /* settling: the frame asked for is drawn before its neighbours are read */
  count_window(c, 20 - R, 20 + R, 20, &red, &full);
  long ts = (long)(ad_fc_now_us() / 1000) - t0;
  if (ts < AD_FC_JUMP_SETTLE_MS - 20)
    AD_CHECK_MSG(red == 0 && full == 0, "%d reduced, %d full neighbours read %ld ms after "
                 "the jump", red, full, ts);
  int own = 0; /* the jump's own frame at full size (a click's snap reads it) */
  for (int k = 0; k < 300 && (red < 2 * R || !own); k++) {
    sleep_10ms();
    count_window(c, 20 - R, 20 + R, 20, &red, &full);
    own = ad_frame_cache_has(c, 20);
  }
  long t1 = (long)(ad_fc_now_us() / 1000);
  printf("  jump to 20 at %dx%d: %d of %d neighbours from the reduced proxy and the frame "
         "itself at full size (%s) after %ld ms, %d neighbours at full size (on the way)\n",
         w, h, red, 2 * R, own ? "yes" : "no", t1 - t0, full);
  AD_CHECK_MSG(red == 2 * R, "%d of %d neighbours in the reduced window", red, 2 * R);
  AD_CHECK_MSG(own, "the jump's frame not decoded at full size");
  int timely = t1 - t0 < IDLE_MS - 50; /* else a slow machine: the views were idle already */
  /* (frames before 20 may be kept on the way to it: the decoder went past
   * them; those after it only come from the full-size read-ahead) */
  int red_ahead = 0, full_ahead = 0;
  count_window(c, 21, 20 + R, -1, &red_ahead, &full_ahead);
  if (timely)
    AD_CHECK_MSG(full_ahead == 0, "%d full-size frames ahead read before the views were idle",
                 full_ahead);
  else
    printf("  (too slow here to check that the full-size window waited)\n");
  /* Stepping to them: no decoding at all, each its own frame, close to the
   * same frame scaled from full size (checked below). */
  long red_sent = c->reduced->n_sent, fsent = full_sent(c);
  double worst = 0;
  unsigned char *step[R];
  for (int d = 1; d <= R; d++) {
    step[d - 1] = malloc((size_t)w * h * 4);
    AD_CHECK(step[d - 1] &&
             ad_frame_cache_get_xrgb(c, 20 + d, step[d - 1], 4 * w, w, h, &err) == AD_OK);
    AD_CHECK(step[d - 1] && mt_read_xrgb(step[d - 1], 4 * w, w, h) == 20 + d);
  }
  long stepped = (long)(ad_fc_now_us() / 1000);
  AD_CHECK_MSG(c->reduced->n_sent == red_sent && (!timely || full_sent(c) == fsent),
               "steps decoded %ld reduced and %ld full-size packets",
               c->reduced->n_sent - red_sent, full_sent(c) - fsent);
  /* Idle: the full-size window comes, not before IDLE_MS after the last read. */
  ad_frame_cache_wait_idle(c);
  long t2 = (long)(ad_fc_now_us() / 1000);
  count_window(c, 23 - R, 23 + R, -1, &red, &full);
  printf("  idle: the full-size window (%d of %d) came %ld ms after the last read\n", full,
         2 * R + 1, t2 - stepped);
  AD_CHECK(full == 2 * R + 1);
  AD_CHECK_MSG(t2 - stepped >= IDLE_MS - 5, "full-size window after %ld ms", t2 - stepped);
  for (int d = 1; d <= R; d++) {
    /* now from the full-size picture: the same frame, a few levels apart */
    AD_CHECK(ad_frame_cache_get_xrgb(c, 20 + d, ref, 4 * w, w, h, &err) == AD_OK);
    AD_CHECK(mt_read_xrgb(ref, 4 * w, w, h) == 20 + d);
    double s = 0;
    for (size_t k = 0; step[d - 1] && k < (size_t)w * h * 4; k++)
      if (k % 4 != 3)
        s += abs((int)step[d - 1][k] - (int)ref[k]);
    worst = fmax(worst, s / (3.0 * w * h));
    free(step[d - 1]);
  }
  printf("  reduced window against full size: worst mean difference %.2f levels\n", worst);
  AD_CHECK_MSG(worst < 6.0, "%.2f levels", worst);
  /* full size: the source's pixels, byte for byte */
  for (long i = 17; i <= 23; i += 3) {
    AD_CHECK(ad_frame_cache_get_rgb(c, i, a, &err) == AD_OK);
    AD_CHECK(ad_video_read_rgb(truth, i, b, &err) == AD_OK);
    AD_CHECK_MSG(memcmp(a->pixels, b->pixels, (size_t)W * H * 3) == 0,
                 "frame %ld at full size differs from the source", i);
  }

  /* A full-size read ends the view mode: its window at full size at once,
   * nothing from the reduced proxy. */
  AD_CHECK(ad_frame_cache_get_rgb(c, 32, a, &err) == AD_OK && mt_read_rgb(a) == 32);
  full = 0;
  for (int k = 0; k < 300 && full < 2 * R; k++) {
    sleep_10ms();
    count_window(c, 32 - R, 32 + R, 32, &red, &full);
  }
  printf("  full-size read of 32: %d of %d neighbours at full size, %d reduced\n", full, 2 * R,
         red);
  AD_CHECK(full == 2 * R && red == 0);
out:
  ad_image_rgb_free(a);
  ad_image_rgb_free(b);
  free(buf);
  free(ref);
  ad_video_free(truth);
  ad_frame_cache_free(c);
}

int main(void)
{
  AD_TEST_RUN(test_bad_options);
  AD_TEST_RUN(test_view_window);
  mt_cleanup();
  return ad_test_finish();
}
