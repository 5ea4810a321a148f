/* The frame cache and its read-ahead worker (media.h): frames asked for in
 * random order, stepping forwards and backwards, are each their own frame;
 * after a step the worker has decoded the window ahead and behind; two
 * threads asking at once (the GUI and a tracker) both get exact frames; a
 * cache smaller than its window still works; errors come back. */
#include "ad_test.h"
#include "media_test_util.h"

#include <pthread.h>
#include <time.h>

#define W 160
#define H 120
#define N 60

static char path[600];

static void test_steps(void)
{
  AdFrameCacheOptions o = ad_frame_cache_default_options();
  o.ahead = 6;
  o.behind = 4;
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK_MSG(ad_frame_cache_open(path, &o, &c, &err) == AD_OK, "%s", err.message);
  if (!c)
    return;
  AD_CHECK(ad_frame_cache_info(c)->n_frames == N);
  AD_CHECK_ABS(ad_frame_cache_frame_time_s(c, 5), 0.2, 1e-3);
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  AdImage8 *g = ad_image8_new(W, H, 0);
  /* jump to 30, then the worker fills 24 … 36 */
  AD_CHECK(ad_frame_cache_get_rgb(c, 30, img, &err) == AD_OK && mt_read_rgb(img) == 30);
  ad_frame_cache_wait_idle(c);
  for (long i = 30 - o.behind; i <= 30 + o.ahead; i++)
    AD_CHECK_MSG(ad_frame_cache_has(c, i), "frame %ld not read ahead", i);
  /* stepping forwards and backwards: every frame its own */
  long wrong = 0;
  for (long i = 30; i < N; i++)
    wrong += ad_frame_cache_get_rgb(c, i, img, &err) != AD_OK || mt_read_rgb(img) != i;
  for (long i = N - 1; i >= 0; i--)
    wrong += ad_frame_cache_get_grey(c, i, g, &err) != AD_OK || mt_read_grey(g) != i;
  long order[N];
  mt_shuffle(order, N, 21);
  for (long k = 0; k < N; k++)
    wrong += ad_frame_cache_get_rgb(c, order[k], img, &err) != AD_OK ||
             mt_read_rgb(img) != order[k];
  AD_CHECK_MSG(wrong == 0, "%ld wrong frames from the cache", wrong);
  /* the last frame asked for: its window is read ahead, clipped at the ends */
  AD_CHECK(ad_frame_cache_get_rgb(c, N - 2, img, &err) == AD_OK);
  ad_frame_cache_wait_idle(c);
  AD_CHECK(ad_frame_cache_has(c, N - 1) && ad_frame_cache_has(c, N - 2 - o.behind));
  AD_CHECK(ad_frame_cache_get_rgb(c, N, img, &err) == AD_ERR_RANGE && err.frame == N);
  AdImageRGB *small = ad_image_rgb_new(W, H / 2, 0);
  AD_CHECK(ad_frame_cache_get_rgb(c, 1, small, &err) == AD_ERR_BAD_INPUT);
  ad_image_rgb_free(small);
  ad_image_rgb_free(img);
  ad_image8_free(g);
  ad_frame_cache_free(c);
  ad_frame_cache_free(NULL);
}

/* The GUI's way: peek never blocks; the worker brings the frame. */
static void test_peek(void)
{
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK(ad_frame_cache_open(path, NULL, &c, &err) == AD_OK);
  if (!c)
    return;
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  const long jumps[] = {41, 7, 59, 23};
  for (int k = 0; k < 4; k++) {
    long i = jumps[k];
    int got = ad_frame_cache_peek_rgb(c, i, img);
    for (int tries = 0; !got && tries < 2000; tries++) {
      struct timespec ts = {0, 1000000};
      nanosleep(&ts, NULL);
      got = ad_frame_cache_peek_rgb(c, i, img);
    }
    AD_CHECK_MSG(got && mt_read_rgb(img) == i, "peek %ld: got %d, code %ld", i, got,
                 mt_read_rgb(img));
  }
  AD_CHECK(!ad_frame_cache_peek_rgb(c, N, img) && !ad_frame_cache_peek_rgb(c, -1, img));
  ad_image_rgb_free(img);
  ad_frame_cache_free(c);
}

typedef struct {
  AdFrameCache *c;
  unsigned seed;
  long wrong;
} Job;

static void *reader(void *arg)
{
  Job *j = arg;
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  long order[N];
  mt_shuffle(order, N, j->seed);
  for (int round = 0; round < 2; round++)
    for (long k = 0; k < N; k++) {
      AdError err;
      if (ad_frame_cache_get_rgb(j->c, order[k], img, &err) != AD_OK ||
          mt_read_rgb(img) != order[k])
        j->wrong++;
    }
  ad_image_rgb_free(img);
  return NULL;
}

static void test_threads(void)
{
  AdFrameCacheOptions o = ad_frame_cache_default_options();
  o.max_bytes = (size_t)W * H * 3 * 10; /* 10 frames: evictions all the time */
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK_MSG(ad_frame_cache_open(path, &o, &c, &err) == AD_OK, "%s", err.message);
  if (!c)
    return;
  Job jobs[2] = {{c, 1, 0}, {c, 2, 0}};
  pthread_t t[2];
  for (int i = 0; i < 2; i++)
    pthread_create(&t[i], NULL, reader, &jobs[i]);
  for (int i = 0; i < 2; i++)
    pthread_join(t[i], NULL);
  AD_CHECK_MSG(jobs[0].wrong == 0 && jobs[1].wrong == 0, "%ld and %ld wrong", jobs[0].wrong,
               jobs[1].wrong);
  ad_frame_cache_free(c);
}

/* A cache of 4 frames (the minimum) with a window of 8 + 8: clipped, exact. */
static void test_tiny_cache(void)
{
  AdFrameCacheOptions o = ad_frame_cache_default_options();
  o.max_bytes = 1;
  AdFrameCache *c = NULL;
  AdError err;
  AD_CHECK(ad_frame_cache_open(path, &o, &c, &err) == AD_OK);
  if (!c)
    return;
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  long wrong = 0;
  for (long i = N - 1; i >= 0; i -= 3)
    wrong += ad_frame_cache_get_rgb(c, i, img, &err) != AD_OK || mt_read_rgb(img) != i;
  AD_CHECK(wrong == 0);
  ad_image_rgb_free(img);
  ad_frame_cache_free(c);
  /* opening a bad file fails cleanly */
  char bad[600];
  AD_CHECK(ad_frame_cache_open(mt_path(bad, sizeof bad, "none.mp4"), NULL, &c, &err) ==
           AD_ERR_IO && c == NULL);
}

int main(void)
{
  mt_path(path, sizeof path, "cache.mp4");
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.max_b_frames = 3;
  o.gop = 12;
  o.threads = 1;
  if (mt_write_video(path, W, H, N, &o) != 0)
    return 1;
  AD_TEST_RUN(test_steps);
  AD_TEST_RUN(test_peek);
  AD_TEST_RUN(test_threads);
  AD_TEST_RUN(test_tiny_cache);
  mt_cleanup();
  return ad_test_finish();
}
