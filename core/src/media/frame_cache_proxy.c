/* frame_cache_proxy.c — the frame cache's intra proxy (media.h,
 * AdFrameCacheOptions.proxy_dir): a thread of its own makes it from a
 * reader of its own, frame by frame, at a lower scheduling priority when
 * asked (proxy_nice; the digitiser's 19 leaves it only the CPU that the
 * reads and the read-ahead leave: stepping while the read-ahead worker
 * itself made the proxy cost 100 ms a step at 1080p); once it is complete, a frame
 * the source's decoder would have to seek to is decoded from the proxy
 * instead (one frame rather than a group of pictures, same pixels). A
 * large video's proxy has a reduced companion at half size, from which a
 * frame not cached is read when it is asked for at a size it covers (a
 * view's: a quarter of the pixels to decode; not the same pixels, but the
 * same frame; frame_cache_reduced.c reads it). Where it sits: under
 * frame_cache.c, over video_proxy.c. */
#include "frame_cache_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

/* Frame `index` decoded (dec_lock held) from the source when its decoder
 * can go on to it, else from the proxy when there is one; *from (may be
 * NULL) receives the reader whose picture is in ->frame. */
AdStatus ad_fc_decode(AdFrameCache *c, long index, long keep_from, AdVideo **from,
                      AdError *err)
{
  AdVideo *v = c->v, *r = v;
  if (c->proxy && v->dec_of[index] >= 0) {
    if (!ad_media_can_go_on(v, index) && v->key_of[index] != v->dec_of[index])
      r = c->proxy;
  }
  if (from)
    *from = r;
  return ad_media_decode(r, index, r == v ? keep_from : index, ad_fc_keep_frame, c, err);
}

/* One more frame of the proxy (lock held on entry and exit); when it is
 * complete, open it for reading. Any failure just leaves no proxy. */
static void proxy_step(AdFrameCache *c)
{
  AdVideoProxy *pw = c->pw;
  pthread_mutex_unlock(&c->lock);
  int done = 0;
  AdStatus s = ad_video_proxy_step(pw, &done, NULL);
  AdVideo *px = NULL;
  AdVideoOptions vo = c->opt.video;
  vo.decoder_threads = 1;
  if (s == AD_OK && done && (ad_video_open(c->proxy_path, &vo, &px, NULL) != AD_OK ||
                             px->info.n_frames != c->v->info.n_frames)) {
    ad_video_free(px);
    px = NULL, s = AD_ERR_PARSE;
  }
  AdVideo *red = NULL;
  if (px && c->reduced_path && (ad_video_open(c->reduced_path, &vo, &red, NULL) != AD_OK ||
                                red->info.n_frames != c->v->info.n_frames)) {
    ad_video_free(red);
    red = NULL;
  }
  AdVideo *red2 = NULL; /* the read-ahead worker's own reader of it */
  if (red && ad_video_open(c->reduced_path, &vo, &red2, NULL) != AD_OK)
    red2 = NULL;
  if (s != AD_OK || done) {
    pthread_mutex_lock(&c->dec_lock);
    c->proxy = px;
    pthread_mutex_unlock(&c->dec_lock);
    pthread_mutex_lock(&c->red_lock);
    c->reduced = red;
    pthread_mutex_unlock(&c->red_lock);
    ad_fc_reduced_open(c, red2);
    ad_video_proxy_free(pw);
    ad_video_free(c->psrc);
    if (!px)
      remove(c->proxy_path);
  }
  pthread_mutex_lock(&c->lock);
  if (s != AD_OK || done)
    c->pw = NULL, c->psrc = NULL;
}

static void *proxy_thread(void *arg)
{
  AdFrameCache *c = arg;
  /* Linux: the calling thread only (not the process); elsewhere it may
   * lower the whole process, which is harmless. */
  if (c->opt.proxy_nice > 0)
    (void)setpriority(PRIO_PROCESS, 0, getpriority(PRIO_PROCESS, 0) + c->opt.proxy_nice);
  pthread_mutex_lock(&c->lock);
  while (!c->stop && c->pw)
    proxy_step(c);
  pthread_cond_broadcast(&c->idle);
  pthread_mutex_unlock(&c->lock);
  return NULL;
}

void ad_fc_join_proxy(AdFrameCache *c)
{
  if (c->proxy_started)
    pthread_join(c->proxy_thread, NULL);
  c->proxy_started = 0;
}

/* A proxy is worth it for a file with groups of pictures; it is made in
 * proxy_dir from a reader of its own. Without one the cache works as ever. */
void ad_fc_start_proxy(AdFrameCache *c, const char *path, const char *dir)
{
  const AdVideoInfo *in = &c->v->info;
  long keys = 0;
  for (long i = 0; i < in->n_frames; i++)
    keys += ad_video_frame_is_key(c->v, i);
  if (in->is_sequence || in->n_missing > 0 || keys == in->n_frames)
    return;
  size_t n = strlen(dir) + 32;
  if (!(c->proxy_path = malloc(n)))
    return;
  snprintf(c->proxy_path, n, "%s/armdyn-proxy-XXXXXX", dir);
  int fd = mkstemp(c->proxy_path);
  if (fd < 0) {
    free(c->proxy_path);
    c->proxy_path = NULL;
    return;
  }
  close(fd);
  AdVideoOptions vo = c->opt.video;
  vo.decoder_threads = 1;
  if (ad_video_open(path, &vo, &c->psrc, NULL) != AD_OK ||
      ad_video_proxy_begin(c->psrc, c->proxy_path, &c->pw, NULL) != AD_OK) {
    ad_video_free(c->psrc);
    c->psrc = NULL;
    return;
  }
  /* A large video also gets a reduced proxy at half size (none if it cannot
   * be made: frames are then scaled from the full-size pictures). */
  if (in->width >= AD_FC_REDUCED_MIN_W && (c->reduced_path = malloc(n))) {
    snprintf(c->reduced_path, n, "%s/armdyn-proxy-XXXXXX", dir);
    fd = mkstemp(c->reduced_path);
    if (fd >= 0)
      close(fd);
    if (fd < 0 || ad_video_proxy_add_reduced(c->pw, c->reduced_path, (in->width + 1) / 2,
                                             (in->height + 1) / 2, NULL) != AD_OK) {
      if (fd >= 0)
        remove(c->reduced_path);
      free(c->reduced_path);
      c->reduced_path = NULL;
    }
  }
  if (pthread_create(&c->proxy_thread, NULL, proxy_thread, c) == 0)
    c->proxy_started = 1;
  else { /* no thread: no proxy */
    ad_video_proxy_free(c->pw);
    ad_video_free(c->psrc);
    c->pw = NULL, c->psrc = NULL;
  }
}

int ad_frame_cache_has_proxy(AdFrameCache *c)
{
  pthread_mutex_lock(&c->dec_lock);
  int has = c->proxy != NULL;
  pthread_mutex_unlock(&c->dec_lock);
  return has;
}
