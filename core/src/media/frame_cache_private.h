/* frame_cache_private.h — private to core/src/media: the frame cache's
 * state (frame_cache.c: slots, worker) shared with its reads
 * (frame_cache_read.c) and its intra-proxy part (frame_cache_proxy.c:
 * making the proxy in the worker, choosing the reader of a frame). */
#ifndef ARMDYN_MEDIA_FRAME_CACHE_PRIVATE_H
#define ARMDYN_MEDIA_FRAME_CACHE_PRIVATE_H

#include "media_private.h"

#include <pthread.h>
#include <time.h>

typedef struct {
  long index;           /* frame held, −1 none */
  AVFrame *pic;         /* the decoded picture (a reference to the decoder's
                           buffers, not converted: conversion is done for the
                           frames asked for, at the size asked for); allocated
                           on first use */
  unsigned long stamp;  /* last use, for least-recently-used eviction */
} Slot;

struct AdFrameCache {
  AdFrameCacheOptions opt;
  AdVideo *v;
  pthread_mutex_t conv_lock;   /* guards the callers' conversion contexts */
  struct SwsContext *conv_rgb, *conv_xrgb; /* apart from the decoder's (v->sws) */
  pthread_mutex_t dec_lock;
  pthread_mutex_t lock;
  pthread_cond_t wake, idle;
  Slot *slots;
  int n_slots;
  unsigned long clock;
  unsigned char *bad;          /* n_frames: 1 when the frame failed to decode */
  long want;                   /* last frame asked for */
  int dir;                     /* +1 or −1: the direction of the last move of want,
                                  where the read-ahead goes first */
  long target;                 /* frame being decoded, −1 */
  int waiting;                 /* callers waiting for the decoder */
  int in_worker;               /* the worker is decoding */
  int stop, busy, thread_started;
  pthread_t thread;
  /* the intra proxy (options.proxy_dir): built by the worker from its own
   * reader when it has nothing to read ahead, then read instead of
   * seeking in the source (under dec_lock) */
  AdVideo *psrc;
  AdVideoProxy *pw;
  AdVideo *proxy;
  char *proxy_path;
  pthread_t proxy_thread;       /* makes the proxy, at the lowest priority */
  int proxy_started;
  /* the reduced proxy (half size, for videos ≥ AD_FC_REDUCED_MIN_W wide),
   * made with the proxy; a frame asked for at a size it covers and not
   * cached is read from it, under red_lock alone (its own decoder and
   * conversion) */
  char *reduced_path;
  AdVideo *reduced;
  pthread_mutex_t red_lock;
  struct SwsContext *conv_red;
  /* the reduced window (frame_cache_reduced.c), under lock: the worker's
   * own reader of the reduced proxy, once it is made, and the pictures it
   * decoded for the window; view_mode: the last read was a view's at a size
   * the reduced proxy covers (then the window is read from it first, and
   * the full-size pictures once no frame was asked for during view_idle_ms) */
  AdVideo *red_ahead;
  Slot *rslots;
  int n_rslots;
  int red_failed;              /* a reduced decode failed: the full-size window only */
  int view_mode;
  long long last_read_us;      /* ad_fc_now_us() of the last read */
  long long settle_until_us;   /* after a view's jump: no reduced read-ahead before */
  long jump_full;              /* a view's jump's frame: decoded at full size right after
                                  the reduced window (a click's snap needs it), −1 none */
};

#define AD_FC_REDUCED_MIN_W 1280 /* px: smaller videos get no reduced proxy */
#define AD_FC_JUMP_SETTLE_MS 80  /* after a view's jump (with view_idle_ms > 0): the
                                    neighbours wait this long, so that the frame asked
                                    for is read and drawn first */

/* Decoder callback (dec_lock held): keeps pictures in the window (frame_cache.c). */
int ad_fc_keep_frame(void *user, long index, const AVFrame *f);

/* frame_cache.c, lock held: a request for frame `index` moves the window;
 * the slot holding frame i, NULL when none does (used by the reads of
 * frame_cache_read.c). */
void ad_fc_set_want(AdFrameCache *c, long index);
Slot *ad_fc_find_slot(AdFrameCache *c, long i);
/* frame_cache.c, lock held: 1 when frame i is in the read-ahead window. */
int ad_fc_in_window(const AdFrameCache *c, long i);

/* frame_cache_reduced.c. The monotonic clock in µs; (lock held, before
 * the window moves to it) a read of frame `index` at width × height (0 × 0:
 * full size) sets the view mode, and a view's jump out of the window the
 * settling time; the reduced slot holding frame i, or NULL; 1 when the
 * full-size read-ahead must wait (the view mode, the last read less than
 * view_idle_ms ago), or the reduced one (settling after a jump), until
 * *until (CLOCK_MONOTONIC); decodes frame `index` into a reduced slot
 * (lock held on entry and exit, not while decoding). */
long long ad_fc_now_us(void);
void ad_fc_note_read(AdFrameCache *c, long index, int width, int height);
int ad_fc_reduced_settling(AdFrameCache *c, struct timespec *until);
Slot *ad_fc_find_rslot(AdFrameCache *c, long i);
int ad_fc_full_deferred(AdFrameCache *c, struct timespec *until);
void ad_fc_reduced_step(AdFrameCache *c, long index);
/* frame_cache_reduced.c: gives the worker its reader of the reduced proxy
 * (taken; NULL: none) and makes the reduced slots (lock not held); frees
 * them (the worker stopped). */
void ad_fc_reduced_open(AdFrameCache *c, AdVideo *worker_reader);
void ad_fc_reduced_free(AdFrameCache *c);

/* frame_cache_proxy.c: starts making a proxy in dir (when worth it) in a
 * thread of its own; stops that thread (c->stop set, lock not held);
 * frame `index` decoded, dec_lock held, from the source or the proxy
 * (*from: which). */
void ad_fc_start_proxy(AdFrameCache *c, const char *path, const char *dir);
void ad_fc_join_proxy(AdFrameCache *c);
AdStatus ad_fc_decode(AdFrameCache *c, long index, long keep_from, AdVideo **from, AdError *err);
/* frame_cache_reduced.c: frame `index` at width × height from the reduced
 * proxy (its window's picture, else decoded in the caller's thread), when
 * there is one and it is at least that size; AD_ERR_RANGE (nothing set in
 * err) when there is none to use, any error otherwise. */
AdStatus ad_fc_read_reduced(AdFrameCache *c, long index, unsigned char *dst, int stride,
                            int width, int height, AdError *err);

#endif
