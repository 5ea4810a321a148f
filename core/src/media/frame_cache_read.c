/* frame_cache_read.c — the frame cache's reads (media.h): a frame asked
 * for by the digitiser or a view, from the cache when the read-ahead
 * worker of frame_cache.c has it, else decoded in the caller's thread,
 * then converted to the layout asked for (RGB24, cairo's 32-bit layout at
 * a view's size, or grey) outside the decoder's lock.
 *
 * Pipeline position: between the decoder (video_decode.c, through
 * frame_cache_proxy.c) and the callers; every read moves the read-ahead
 * window to the frame asked for. Locks as in frame_cache.c: dec_lock
 * before lock, never waiting for dec_lock while holding lock;
 * conversions under conv_lock alone. */
#include "frame_cache_private.h"

#include <pthread.h>

/* A reference to a cached picture in `ref` (lock held); 1 when it was there. */
static int take_cached(AdFrameCache *c, long index, AVFrame *ref)
{
  Slot *sl = ad_fc_find_slot(c, index);
  if (!sl || av_frame_ref(ref, sl->pic) < 0)
    return 0;
  sl->stamp = ++c->clock;
  return 1;
}

static AdStatus out_of_range(AdFrameCache *c, long index, AdError *err)
{
  AdStatus s = ad_error_set(err, AD_ERR_RANGE, "%s: frame %ld outside 0 … %ld", c->v->path,
                            index, c->v->info.n_frames - 1);
  if (err)
    err->frame = index;
  return s;
}

/* Frame `index` as a reference to its decoded picture in `ref`: from the
 * cache, else decoded in the caller's thread (the worker gives the decoder
 * up at its next picture). Either way the window moves to `index`; the
 * read is for width × height (0 × 0: full size; the view mode). */
static AdStatus get_picture(AdFrameCache *c, long index, int width, int height, AVFrame *ref,
                            AdError *err)
{
  if (index < 0 || index >= c->v->info.n_frames)
    return out_of_range(c, index, err);
  pthread_mutex_lock(&c->lock);
  ad_fc_note_read(c, index, width, height);
  ad_fc_set_want(c, index);
  int hit = take_cached(c, index, ref);
  pthread_cond_broadcast(&c->wake);
  if (hit) {
    pthread_mutex_unlock(&c->lock);
    return AD_OK;
  }
  c->waiting++; /* the worker stops at its next picture */
  pthread_mutex_unlock(&c->lock);
  pthread_mutex_lock(&c->dec_lock);
  pthread_mutex_lock(&c->lock);
  c->waiting--;
  hit = take_cached(c, index, ref);
  c->target = index;
  pthread_mutex_unlock(&c->lock);
  AdStatus s = AD_OK;
  if (!hit) {
    AdVideo *from = c->v;
    s = ad_fc_decode(c, index, index - c->opt.behind, &from, err);
    pthread_mutex_lock(&c->lock);
    /* no slot could be had: the decoder's picture itself */
    if (s == AD_OK && !take_cached(c, index, ref) && av_frame_ref(ref, from->frame) < 0)
      s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", c->v->path);
    pthread_mutex_unlock(&c->lock);
  }
  pthread_mutex_lock(&c->lock);
  c->target = -1;
  pthread_cond_broadcast(&c->wake);
  pthread_mutex_unlock(&c->lock);
  pthread_mutex_unlock(&c->dec_lock);
  return s;
}

AdStatus ad_frame_cache_get_rgb(AdFrameCache *c, long index, AdImageRGB *out, AdError *err)
{
  ad_error_clear(err);
  const AdVideoInfo *in = &c->v->info;
  if (!out || !out->pixels || out->width != in->width || out->height != in->height)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: a %d × %d image is needed", c->v->path,
                        in->width, in->height);
  AVFrame *pic = av_frame_alloc();
  if (!pic)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", c->v->path);
  AdStatus s = get_picture(c, index, 0, 0, pic, err);
  if (s == AD_OK) {
    pthread_mutex_lock(&c->conv_lock);
    s = ad_media_convert_rgb_with(c->v->path, &c->conv_rgb, pic, out, err);
    pthread_mutex_unlock(&c->conv_lock);
  }
  av_frame_free(&pic);
  return s;
}

AdStatus ad_frame_cache_get_xrgb(AdFrameCache *c, long index, unsigned char *dst, int stride,
                                 int width, int height, AdError *err)
{
  ad_error_clear(err);
  if (!dst || width < 1 || height < 1 || stride < 4 * width)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: bad image for frame %ld", c->v->path,
                        index);
  if (index >= 0 && index < c->v->info.n_frames && width < c->v->info.width) {
    /* Not cached at full size: from the reduced proxy when it covers this
     * size, its window's picture or decoded here (the window moves to
     * `index` all the same). */
    pthread_mutex_lock(&c->lock);
    ad_fc_note_read(c, index, width, height); /* the view mode, when it covers the size */
    ad_fc_set_want(c, index);
    int hit = ad_fc_find_slot(c, index) != NULL;
    pthread_cond_broadcast(&c->wake);
    pthread_mutex_unlock(&c->lock);
    if (!hit && ad_fc_read_reduced(c, index, dst, stride, width, height, err) == AD_OK)
      return AD_OK;
    ad_error_clear(err); /* none to use, or it failed: the full-size picture */
  }
  AVFrame *pic = av_frame_alloc();
  if (!pic)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", c->v->path);
  AdStatus s = get_picture(c, index, width, height, pic, err);
  if (s == AD_OK) {
    pthread_mutex_lock(&c->conv_lock);
    s = ad_media_convert_xrgb(c->v->path, &c->conv_xrgb, pic, dst, stride, width, height, err);
    pthread_mutex_unlock(&c->conv_lock);
  }
  av_frame_free(&pic);
  return s;
}

AdStatus ad_frame_cache_get_grey(AdFrameCache *c, long index, AdImage8 *out, AdError *err)
{
  ad_error_clear(err);
  const AdVideoInfo *in = &c->v->info;
  if (!out || !out->pixels || out->width != in->width || out->height != in->height)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: a %d × %d image is needed", c->v->path,
                        in->width, in->height);
  AdImageRGB *rgb = ad_image_rgb_new(in->width, in->height, 0);
  if (!rgb)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", c->v->path);
  AdStatus s = ad_frame_cache_get_rgb(c, index, rgb, err);
  if (s == AD_OK)
    s = ad_image_rgb_to_grey(out, rgb, err);
  ad_image_rgb_free(rgb);
  return s;
}

int ad_frame_cache_peek_rgb(AdFrameCache *c, long index, AdImageRGB *out)
{
  const AdVideoInfo *in = &c->v->info;
  if (!out || !out->pixels || out->width != in->width || out->height != in->height ||
      index < 0 || index >= in->n_frames)
    return 0;
  AVFrame *pic = av_frame_alloc();
  if (!pic)
    return 0;
  pthread_mutex_lock(&c->lock);
  ad_fc_note_read(c, index, 0, 0);
  ad_fc_set_want(c, index);
  int hit = take_cached(c, index, pic);
  pthread_cond_broadcast(&c->wake);
  pthread_mutex_unlock(&c->lock);
  if (hit) {
    pthread_mutex_lock(&c->conv_lock);
    hit = ad_media_convert_rgb_with(c->v->path, &c->conv_rgb, pic, out, NULL) == AD_OK;
    pthread_mutex_unlock(&c->conv_lock);
  }
  av_frame_free(&pic);
  return hit;
}

int ad_frame_cache_has(AdFrameCache *c, long index)
{
  pthread_mutex_lock(&c->lock);
  int h = ad_fc_find_slot(c, index) != NULL;
  pthread_mutex_unlock(&c->lock);
  return h;
}
