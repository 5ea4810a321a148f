/* frame_cache.c — decoded frames kept in memory and a read-ahead worker
 * (media.h), so that the digitiser steps forward and back at once. The
 * worker decodes the frames after the last one asked for in the direction
 * of the last move (after it when stepping forwards, before it when
 * stepping back), then those on the other side; every picture decoded on
 * the way (a backward step decodes from the key frame) is kept when it
 * falls in that window. Pictures are kept as the decoder gave them (a
 * reference, no copy) and converted only when asked for, to the format
 * and size asked for (RGB24 at full size, or cairo's 32-bit layout at the
 * size a view shows), outside the decoder's lock. The reads and those
 * conversions are in frame_cache_read.c; this file holds the window, the
 * slots, the worker and the cache's life.
 *
 * Locks: `dec_lock` owns the decoder (AdVideo), `lock` the slots and the
 * worker's state, `conv_lock` the callers' conversion contexts; always
 * dec_lock before lock, and the caller never waits for dec_lock while
 * holding lock; conversions hold no other lock. A view's reads of a
 * large video are served from a reduced window first (frame_cache_reduced.c). */
#include "frame_cache_private.h"

#include <sys/resource.h>

#include <pthread.h>
#include <stdlib.h>
#include <string.h>


AdFrameCacheOptions ad_frame_cache_default_options(void)
{
  AdFrameCacheOptions o = {(size_t)512 << 20, 8, 8, ad_video_default_options(), NULL, 0, 0, 0};
  return o;
}

/* The window: `ahead` frames in the direction of the last move, `behind`
 * on the other side. */
static long window_lo(const AdFrameCache *c)
{
  return c->want - (c->dir >= 0 ? c->opt.behind : c->opt.ahead);
}

int ad_fc_in_window(const AdFrameCache *c, long i)
{
  return i >= window_lo(c) && i <= c->want + (c->dir >= 0 ? c->opt.ahead : c->opt.behind);
}

/* A request for frame `index` moves the window (lock held). */
void ad_fc_set_want(AdFrameCache *c, long index)
{
  if (index != c->want)
    c->dir = index > c->want ? 1 : -1;
  c->want = index;
}

Slot *ad_fc_find_slot(AdFrameCache *c, long i)
{
  for (int s = 0; s < c->n_slots; s++)
    if (c->slots[s].index == i)
      return &c->slots[s];
  return NULL;
}

/* 1 when frame i needs decoding: not cached at full size, nor (for the
 * reduced window) in a reduced slot. */
static int missing(AdFrameCache *c, long i, int reduced)
{
  return !c->bad[i] && !ad_fc_find_slot(c, i) && (!reduced || !ad_fc_find_rslot(c, i));
}

/* Next frame the worker should decode (at full size, or for the reduced
 * window), −1 when that window is full. */
static long pick(AdFrameCache *c, int reduced)
{
  long n = c->v->info.n_frames;
  long dir = c->dir >= 0 ? 1 : -1;
  /* the reduced window leaves out the frame asked for: its caller reads it */
  for (long d = reduced ? 1 : 0; d <= c->opt.ahead; d++) {
    long i = c->want + dir * d;
    if (i >= 0 && i < n && missing(c, i, reduced))
      return i;
  }
  for (long d = 1; d <= c->opt.behind; d++) {
    long i = c->want - dir * d;
    if (i >= 0 && i < n && missing(c, i, reduced))
      return i;
  }
  return -1;
}

static long pick_next(AdFrameCache *c)
{
  return pick(c, 0);
}

/* The reduced window's next frame: in the view mode, with a reader of the
 * reduced proxy (frame_cache_reduced.c); −1 none. */
static long pick_reduced(AdFrameCache *c)
{
  return c->view_mode && c->red_ahead && !c->red_failed ? pick(c, 1) : -1;
}

/* A slot to overwrite: empty, else the oldest outside the window. */
static Slot *victim(AdFrameCache *c)
{
  Slot *best = NULL;
  for (int s = 0; s < c->n_slots; s++) {
    Slot *sl = &c->slots[s];
    if (sl->index < 0)
      return sl;
    if (sl->index == c->target)
      continue;
    int out = !ad_fc_in_window(c, sl->index);
    int best_out = best ? !ad_fc_in_window(c, best->index) : -1;
    if (!best || out > best_out || (out == best_out && sl->stamp < best->stamp))
      best = sl;
  }
  return best;
}

/* Decoder callback (dec_lock held): keep pictures in the window (a
 * reference to the decoder's picture: no conversion, no copy). The worker
 * gives up its read (returns 1) as soon as a caller waits for the decoder
 * or the frame it reads for has left the window. */
int ad_fc_keep_frame(void *user, long index, const AVFrame *f)
{
  AdFrameCache *c = user;
  pthread_mutex_lock(&c->lock);
  int stop = c->in_worker && (c->waiting > 0 || c->stop || !ad_fc_in_window(c, c->target));
  /* Even when stopping, keep this picture: the decoder has gone past it, and
   * reading it again would cost a seek and a GOP. */
  int wanted = (index == c->target || ad_fc_in_window(c, index)) && !ad_fc_find_slot(c, index);
  Slot *sl = wanted ? victim(c) : NULL;
  if (sl) {
    if (!sl->pic)
      sl->pic = av_frame_alloc();
    else
      av_frame_unref(sl->pic);
    sl->index = -1;
    if (sl->pic && av_frame_ref(sl->pic, f) >= 0) {
      sl->index = index;
      sl->stamp = ++c->clock;
    }
  }
  pthread_mutex_unlock(&c->lock);
  return stop;
}



static void *worker(void *arg)
{
  AdFrameCache *c = arg;
  /* Linux: this thread only (see frame_cache_proxy.c) */
  if (c->opt.ahead_nice > 0)
    (void)setpriority(PRIO_PROCESS, 0, getpriority(PRIO_PROCESS, 0) + c->opt.ahead_nice);
  pthread_mutex_lock(&c->lock);
  while (!c->stop) {
    if (c->waiting > 0) { /* a caller wants the decoder: let it have it */
      pthread_cond_wait(&c->wake, &c->lock);
      continue;
    }
    /* In the view mode: the window from the reduced proxy first, then the
     * full-size pictures once the views have been idle (view_idle_ms). */
    long rnext = pick_reduced(c);
    struct timespec until;
    if (rnext >= 0 && ad_fc_reduced_settling(c, &until)) {
      c->busy = 1;
      pthread_cond_timedwait(&c->wake, &c->lock, &until);
      continue;
    }
    if (rnext >= 0) {
      c->busy = 1;
      ad_fc_reduced_step(c, rnext);
      continue;
    }
    long next = pick_next(c);
    int jump_frame = next >= 0 && next == c->want && next == c->jump_full;
    if (next >= 0 && !jump_frame && ad_fc_full_deferred(c, &until)) {
      c->busy = 1;
      pthread_cond_timedwait(&c->wake, &c->lock, &until);
      continue;
    }
    if (next < 0) {
      c->busy = 0;
      pthread_cond_broadcast(&c->idle);
      pthread_cond_wait(&c->wake, &c->lock);
      continue;
    }
    c->busy = 1;
    pthread_mutex_unlock(&c->lock);
    pthread_mutex_lock(&c->dec_lock);
    pthread_mutex_lock(&c->lock);
    int still = !c->stop && c->waiting == 0 && !ad_fc_find_slot(c, next) &&
                ad_fc_in_window(c, next);
    c->target = next;
    c->in_worker = 1;
    long keep_from = window_lo(c);
    pthread_mutex_unlock(&c->lock);
    AdStatus s = still ? ad_fc_decode(c, next, keep_from, NULL, NULL) : AD_OK;
    pthread_mutex_lock(&c->lock);
    c->target = -1;
    c->in_worker = 0;
    if (s != AD_OK)
      c->bad[next] = 1;
    pthread_mutex_unlock(&c->lock);
    pthread_mutex_unlock(&c->dec_lock);
    pthread_mutex_lock(&c->lock);
  }
  c->busy = 0;
  pthread_cond_broadcast(&c->idle);
  pthread_mutex_unlock(&c->lock);
  return NULL;
}

void ad_frame_cache_free(AdFrameCache *c)
{
  if (!c)
    return;
  if (c->thread_started) {
    pthread_mutex_lock(&c->lock);
    c->stop = 1;
    pthread_cond_broadcast(&c->wake);
    pthread_mutex_unlock(&c->lock);
    pthread_join(c->thread, NULL);
  }
  if (c->proxy_started) {
    pthread_mutex_lock(&c->lock);
    c->stop = 1;
    pthread_mutex_unlock(&c->lock);
    ad_fc_join_proxy(c);
  }
  for (int s = 0; c->slots && s < c->n_slots; s++)
    av_frame_free(&c->slots[s].pic);
  ad_fc_reduced_free(c);
  free(c->slots);
  free(c->bad);
  sws_freeContext(c->conv_rgb);
  sws_freeContext(c->conv_xrgb);
  ad_video_free(c->v);
  ad_video_proxy_free(c->pw);
  ad_video_free(c->psrc);
  ad_video_free(c->proxy);
  if (c->proxy_path)
    remove(c->proxy_path);
  free(c->proxy_path);
  ad_video_free(c->reduced);
  if (c->reduced_path)
    remove(c->reduced_path);
  free(c->reduced_path);
  sws_freeContext(c->conv_red);
  pthread_mutex_destroy(&c->red_lock);
  pthread_cond_destroy(&c->wake);
  pthread_cond_destroy(&c->idle);
  pthread_mutex_destroy(&c->lock);
  pthread_mutex_destroy(&c->dec_lock);
  pthread_mutex_destroy(&c->conv_lock);
  free(c);
}


AdStatus ad_frame_cache_open(const char *path, const AdFrameCacheOptions *opt,
                             AdFrameCache **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  AdFrameCacheOptions o = opt ? *opt : ad_frame_cache_default_options();
  if (o.ahead < 0 || o.behind < 0 || o.proxy_nice < 0 || o.proxy_nice > 19 ||
      o.ahead_nice < 0 || o.ahead_nice > 19 || o.view_idle_ms < 0 || o.view_idle_ms > 60000)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: bad cache options", path ? path : "(null)");
  AdFrameCache *c = calloc(1, sizeof *c);
  if (!c)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  pthread_mutex_init(&c->dec_lock, NULL);
  pthread_mutex_init(&c->lock, NULL);
  pthread_mutex_init(&c->conv_lock, NULL);
  pthread_mutex_init(&c->red_lock, NULL);
  pthread_condattr_t ca; /* the worker's timed waits: on the monotonic clock */
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  pthread_cond_init(&c->wake, &ca);
  pthread_condattr_destroy(&ca);
  pthread_cond_init(&c->idle, NULL);
  c->target = -1;
  c->jump_full = -1;
  AdStatus s = ad_video_open(path, &o.video, &c->v, err);
  if (s != AD_OK) {
    ad_frame_cache_free(c);
    return s;
  }
  const AdVideoInfo *in = &c->v->info;
  size_t frame_bytes = (size_t)in->width * (size_t)in->height * 3;
  size_t n = o.max_bytes / frame_bytes;
  if (n < 4)
    n = 4;
  if (n > (size_t)in->n_frames)
    n = (size_t)in->n_frames;
  c->n_slots = (int)(n > 100000 ? 100000 : n);
  /* The window must fit in the slots, or the worker would evict what it
   * just decoded. */
  while (o.ahead + o.behind + 2 > c->n_slots && (o.ahead > 0 || o.behind > 0)) {
    if (o.behind > 0)
      o.behind--;
    else
      o.ahead--;
  }
  c->opt = o;
  c->slots = calloc((size_t)c->n_slots, sizeof *c->slots);
  c->bad = calloc((size_t)in->n_frames, 1);
  if (!c->slots || !c->bad) {
    ad_frame_cache_free(c);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory for the frame cache", path);
  }
  for (int i = 0; i < c->n_slots; i++)
    c->slots[i].index = -1;
  c->want = 0;
  c->dir = 1;
  if (o.proxy_dir)
    ad_fc_start_proxy(c, path, o.proxy_dir);
  if (pthread_create(&c->thread, NULL, worker, c) != 0) {
    ad_frame_cache_free(c);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: cannot start the read-ahead thread", path);
  }
  c->thread_started = 1;
  *out = c;
  return AD_OK;
}

const AdVideoInfo *ad_frame_cache_info(const AdFrameCache *c)
{
  return &c->v->info;
}

double ad_frame_cache_frame_time_s(const AdFrameCache *c, long index)
{
  return ad_video_frame_time_s(c->v, index);
}

void ad_frame_cache_wait_idle(AdFrameCache *c)
{
  pthread_mutex_lock(&c->lock);
  while (c->busy || (!c->stop && (pick_next(c) >= 0 || pick_reduced(c) >= 0 || c->pw))) {
    pthread_cond_broadcast(&c->wake);
    pthread_cond_wait(&c->idle, &c->lock);
  }
  pthread_mutex_unlock(&c->lock);
}
