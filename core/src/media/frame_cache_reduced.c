/* frame_cache_reduced.c — the frame cache's reduced window (media.h,
 * AdFrameCacheOptions.view_idle_ms). After a view asked for a frame at a
 * size the reduced proxy covers (frame_cache_proxy.c makes it, half size,
 * for a large video), the read-ahead worker of frame_cache.c decodes the
 * frames of the window from the reduced proxy first, with a reader of its
 * own (a quarter of the pixels, one packet each), into slots of their own
 * (after a jump out of the window, only once AD_FC_JUMP_SETTLE_MS have
 * passed: the frame asked for, its conversion and its drawing first; then
 * the jump's own frame at full size, which a click's snap reads);
 * the full-size pictures of the window come after those, and only once no
 * frame has been asked for during view_idle_ms. A random jump then costs
 * its neighbours a quarter of the decoding, and the view's read of a frame
 * of that window is a conversion only. Full-size reads (clicks, snap,
 * tracking, the loupe: ad_frame_cache_get_rgb and the like) never use these
 * pictures and turn the view mode off: the full-size window is then read
 * at once, as without a reduced proxy; same pixels as ever.
 *
 * Also the read of one frame at a view's size from the reduced proxy: from
 * this window when it holds the frame, else decoded in the caller's thread
 * (frame_cache_read.c asks, when no full-size picture is cached).
 *
 * Where it sits: under frame_cache.c and frame_cache_read.c, over
 * video_decode.c and video_convert.c. Locks as in frame_cache.c; the
 * worker's reader is the worker's alone; conversions under red_lock. */
#include "frame_cache_private.h"

#include <pthread.h>
#include <stdlib.h>
#include <time.h>

long long ad_fc_now_us(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (long long)t.tv_sec * 1000000 + t.tv_nsec / 1000;
}

void ad_fc_note_read(AdFrameCache *c, long index, int width, int height)
{
  AdVideo *r = c->red_ahead;
  c->view_mode = r && width > 0 && width <= r->info.width && height <= r->info.height;
  c->last_read_us = ad_fc_now_us();
  /* a view's jump (not a step within the window): the window waits */
  if (c->view_mode && c->opt.view_idle_ms > 0 && !ad_fc_in_window(c, index)) {
    c->settle_until_us = c->last_read_us + AD_FC_JUMP_SETTLE_MS * 1000;
    c->jump_full = index;
  }
}

int ad_fc_reduced_settling(AdFrameCache *c, struct timespec *until)
{
  if (!c->view_mode || ad_fc_now_us() >= c->settle_until_us)
    return 0;
  until->tv_sec = (time_t)(c->settle_until_us / 1000000);
  until->tv_nsec = (long)(c->settle_until_us % 1000000) * 1000;
  return 1;
}

Slot *ad_fc_find_rslot(AdFrameCache *c, long i)
{
  for (int s = 0; s < c->n_rslots; s++)
    if (c->rslots[s].index == i)
      return &c->rslots[s];
  return NULL;
}

int ad_fc_full_deferred(AdFrameCache *c, struct timespec *until)
{
  if (!c->view_mode || !c->red_ahead || c->red_failed || c->opt.view_idle_ms <= 0)
    return 0;
  long long end = c->last_read_us + (long long)c->opt.view_idle_ms * 1000;
  if (ad_fc_now_us() >= end)
    return 0;
  until->tv_sec = (time_t)(end / 1000000);
  until->tv_nsec = (long)(end % 1000000) * 1000;
  return 1;
}

/* A reduced slot to overwrite: empty, else the oldest outside the window,
 * else the oldest. */
static Slot *rvictim(AdFrameCache *c)
{
  Slot *best = NULL;
  for (int s = 0; s < c->n_rslots; s++) {
    Slot *sl = &c->rslots[s];
    if (sl->index < 0)
      return sl;
    int out = !ad_fc_in_window(c, sl->index);
    int best_out = best ? !ad_fc_in_window(c, best->index) : -1;
    if (!best || out > best_out || (out == best_out && sl->stamp < best->stamp))
      best = sl;
  }
  return best;
}

void ad_fc_reduced_step(AdFrameCache *c, long index)
{
  AdVideo *r = c->red_ahead;
  pthread_mutex_unlock(&c->lock);
  AdStatus s = ad_media_decode(r, index, index, NULL, NULL, NULL);
  pthread_mutex_lock(&c->lock);
  if (s != AD_OK) {
    c->red_failed = 1; /* the full-size window then, as without it */
    return;
  }
  Slot *sl = rvictim(c);
  if (!sl)
    return;
  if (!sl->pic)
    sl->pic = av_frame_alloc();
  else
    av_frame_unref(sl->pic);
  sl->index = -1;
  if (sl->pic && av_frame_ref(sl->pic, r->frame) >= 0) {
    sl->index = index;
    sl->stamp = ++c->clock;
  }
}

AdStatus ad_fc_read_reduced(AdFrameCache *c, long index, unsigned char *dst, int stride,
                            int width, int height, AdError *err)
{
  AVFrame *pic = av_frame_alloc();
  if (!pic)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", c->v->path);
  pthread_mutex_lock(&c->lock);
  Slot *sl = ad_fc_find_rslot(c, index);
  int hit = sl && av_frame_ref(pic, sl->pic) >= 0;
  if (hit)
    sl->stamp = ++c->clock;
  pthread_mutex_unlock(&c->lock);
  pthread_mutex_lock(&c->red_lock);
  AdVideo *r = c->reduced;
  AdStatus s = AD_ERR_RANGE;
  if (r && width <= r->info.width && height <= r->info.height) {
    if (!hit && (s = ad_media_decode(r, index, index, NULL, NULL, err)) == AD_OK)
      hit = av_frame_ref(pic, r->frame) >= 0;
    if (hit)
      s = ad_media_convert_xrgb(c->v->path, &c->conv_red, pic, dst, stride, width, height,
                                err);
    else if (s == AD_OK)
      s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", c->v->path);
  }
  pthread_mutex_unlock(&c->red_lock);
  av_frame_free(&pic);
  return s;
}

void ad_fc_reduced_open(AdFrameCache *c, AdVideo *worker_reader)
{
  int n = c->opt.ahead + c->opt.behind + 2;
  Slot *sl = worker_reader ? calloc((size_t)n, sizeof *sl) : NULL;
  if (!sl) {
    ad_video_free(worker_reader);
    return;
  }
  for (int i = 0; i < n; i++)
    sl[i].index = -1;
  pthread_mutex_lock(&c->lock);
  c->rslots = sl;
  c->n_rslots = n;
  c->red_ahead = worker_reader;
  pthread_cond_broadcast(&c->wake);
  pthread_mutex_unlock(&c->lock);
}

void ad_fc_reduced_free(AdFrameCache *c)
{
  for (int s = 0; c->rslots && s < c->n_rslots; s++)
    av_frame_free(&c->rslots[s].pic);
  free(c->rslots);
  c->rslots = NULL;
  c->n_rslots = 0;
  ad_video_free(c->red_ahead);
  c->red_ahead = NULL;
}
