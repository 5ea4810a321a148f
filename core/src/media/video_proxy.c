/* video_proxy.c — an intra-frame proxy of a video (media.h,
 * AdVideoProxy): every frame re-encoded on its own, losslessly (FFmpeg's
 * Huffyuv variant, ffvhuff, in Matroska), in the picture's own pixel
 * format, so that any frame decodes in one step instead of from its key
 * frame — random access without a GOP to decode — and to the same pixels:
 * the proxy's planes are the original decoder's planes bit for bit, with
 * the colour matrix and range tagged alike, so the conversion gives the
 * same RGB and grey.
 *
 * A reduced companion (ad_video_proxy_add_reduced) is the same at a smaller
 * size, scaled (bilinear) from the same decoded pictures: a view shows a
 * frame at its size from a quarter of the pixels to decode.
 *
 * Where it sits: the frame cache (frame_cache.c) builds one in its worker
 * when asked (AdFrameCacheOptions.proxy_dir) and serves frames from it once
 * it is complete; a caller may also build one itself frame by frame
 * (ad_video_proxy_step) and open it with ad_video_open. Frame i of the
 * proxy is frame i of the source. */
#include "media_private.h"

#include <libavutil/pixdesc.h>
#include <stdlib.h>
#include <string.h>

struct AdVideoProxy {
  AdVideo *src;      /* read sequentially, owned by the caller */
  char *path;
  AVFormatContext *fmt;
  AVStream *st;
  AVCodecContext *enc;
  AVPacket *pkt;
  long next;         /* next source frame to write */
  int header_written, finished;
  int rw, rh;        /* a reduced companion's size (0: the source's) */
  struct SwsContext *sws; /* a reduced companion's scaling, and its picture */
  AVFrame *scaled;
  AdVideoProxy *reduced; /* the companion at reduced size, or NULL */
};

void ad_video_proxy_free(AdVideoProxy *p)
{
  if (!p)
    return;
  ad_video_proxy_free(p->reduced);
  sws_freeContext(p->sws);
  av_frame_free(&p->scaled);
  if (p->fmt) {
    if (p->fmt->pb)
      avio_closep(&p->fmt->pb);
    avformat_free_context(p->fmt);
  }
  avcodec_free_context(&p->enc);
  av_packet_free(&p->pkt);
  if (!p->finished && p->path)
    remove(p->path); /* an unfinished proxy is of no use */
  free(p->path);
  free(p);
}

AdStatus ad_video_proxy_begin(AdVideo *src, const char *path, AdVideoProxy **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  if (!src || !path)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "A proxy needs a video and a path.");
  if (src->info.is_sequence || src->info.n_missing > 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%s: no proxy for an image sequence or a file with missing frames",
                        src->path);
  if (!avcodec_find_encoder(AV_CODEC_ID_FFVHUFF))
    return ad_error_set(err, AD_ERR_PARSE, "%s: this FFmpeg has no ffvhuff encoder for a proxy",
                        src->path);
  AdVideoProxy *p = calloc(1, sizeof *p);
  if (!p || !(p->path = malloc(strlen(path) + 1)) || !(p->pkt = av_packet_alloc())) {
    ad_video_proxy_free(p);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  }
  strcpy(p->path, path);
  p->src = src;
  *out = p;
  return AD_OK;
}

/* The format a picture is stored in: the "J" (full range) YUV formats are
 * the plain ones with the range tag set. */
static enum AVPixelFormat stored_format(const AVFrame *f, enum AVColorRange *range)
{
  *range = f->color_range;
  switch ((enum AVPixelFormat)f->format) {
  case AV_PIX_FMT_YUVJ420P: *range = AVCOL_RANGE_JPEG; return AV_PIX_FMT_YUV420P;
  case AV_PIX_FMT_YUVJ422P: *range = AVCOL_RANGE_JPEG; return AV_PIX_FMT_YUV422P;
  case AV_PIX_FMT_YUVJ444P: *range = AVCOL_RANGE_JPEG; return AV_PIX_FMT_YUV444P;
  case AV_PIX_FMT_YUVJ440P: *range = AVCOL_RANGE_JPEG; return AV_PIX_FMT_YUV440P;
  default: return (enum AVPixelFormat)f->format;
  }
}

/* Encoder and file, from the first decoded picture (format and colour tags). */
static AdStatus open_output(AdVideoProxy *p, const AVFrame *f, AdError *err)
{
  const AVCodec *codec = avcodec_find_encoder(AV_CODEC_ID_FFVHUFF);
  char buf[128];
  int rc = avformat_alloc_output_context2(&p->fmt, NULL, "matroska", p->path);
  if (rc < 0 || !p->fmt)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create the proxy (%s)", p->path,
                        ad_media_strerror(rc, buf, sizeof buf));
  p->enc = avcodec_alloc_context3(codec);
  p->st = avformat_new_stream(p->fmt, NULL);
  if (!p->enc || !p->st)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  AVCodecContext *c = p->enc;
  c->width = p->rw ? p->rw : f->width, c->height = p->rh ? p->rh : f->height;
  c->pix_fmt = stored_format(f, &c->color_range);
  c->colorspace = f->colorspace;
  c->color_primaries = f->color_primaries;
  c->color_trc = f->color_trc;
  c->chroma_sample_location = f->chroma_location;
  c->sample_aspect_ratio = f->sample_aspect_ratio;
  c->time_base = (AVRational){1, 1000};
  c->thread_count = 1;
  if (p->fmt->oformat->flags & AVFMT_GLOBALHEADER)
    c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if ((rc = avcodec_open2(c, codec, NULL)) < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: no lossless proxy for pixel format %s (%s)",
                        p->src->path, av_get_pix_fmt_name(c->pix_fmt),
                        ad_media_strerror(rc, buf, sizeof buf));
  if ((rc = avcodec_parameters_from_context(p->st->codecpar, c)) < 0)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  p->st->time_base = c->time_base;
  if ((rc = avio_open(&p->fmt->pb, p->path, AVIO_FLAG_WRITE)) < 0 ||
      (rc = avformat_write_header(p->fmt, NULL)) < 0)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot be written (%s)", p->path,
                        ad_media_strerror(rc, buf, sizeof buf));
  p->header_written = 1;
  return AD_OK;
}

static AdStatus drain(AdVideoProxy *p, AdError *err)
{
  char buf[128];
  int rc;
  while ((rc = avcodec_receive_packet(p->enc, p->pkt)) >= 0) {
    p->pkt->stream_index = p->st->index;
    av_packet_rescale_ts(p->pkt, p->enc->time_base, p->st->time_base);
    rc = av_interleaved_write_frame(p->fmt, p->pkt);
    av_packet_unref(p->pkt);
    if (rc < 0)
      return ad_error_set(err, AD_ERR_IO, "%s: cannot be written (%s)", p->path,
                          ad_media_strerror(rc, buf, sizeof buf));
  }
  if (rc != AVERROR(EAGAIN) && rc != AVERROR_EOF)
    return ad_error_set(err, AD_ERR_PARSE, "%s: proxy encoder failed (%s)", p->path,
                        ad_media_strerror(rc, buf, sizeof buf));
  return AD_OK;
}

/* Picture f (frame `index` of the source, format fmt) into p's file, scaled
 * first for a reduced companion. */
static AdStatus encode(AdVideoProxy *p, AVFrame *f, long index, enum AVPixelFormat fmt,
                       AdError *err)
{
  char buf[128];
  AdStatus s = p->header_written ? AD_OK : open_output(p, f, err);
  if (s != AD_OK)
    return s;
  if (p->rw) {
    if (!p->scaled) {
      p->scaled = av_frame_alloc();
      if (!p->scaled)
        return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
      p->scaled->format = fmt, p->scaled->width = p->rw, p->scaled->height = p->rh;
      if (av_frame_get_buffer(p->scaled, 0) < 0)
        return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
    }
    p->sws = sws_getCachedContext(p->sws, f->width, f->height, fmt, p->rw, p->rh, fmt,
                                  SWS_BILINEAR, NULL, NULL, NULL);
    if (!p->sws || av_frame_make_writable(p->scaled) < 0)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: cannot scale the proxy", p->path);
    sws_scale(p->sws, (const uint8_t *const *)f->data, f->linesize, 0, f->height,
              p->scaled->data, p->scaled->linesize);
    av_frame_copy_props(p->scaled, f);
    f = p->scaled;
  }
  /* Timestamps: the frame number in ms at 1 kHz, i.e. just increasing:
   * only the order matters (frame i of the proxy is frame i here). */
  f->pts = index;
  f->pict_type = AV_PICTURE_TYPE_NONE;
  int rc = avcodec_send_frame(p->enc, f);
  if (rc < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: proxy encoder failed at frame %ld (%s)",
                        p->path, index, ad_media_strerror(rc, buf, sizeof buf));
  return drain(p, err);
}

/* The encoder flushed, the trailer written, the file closed. */
static AdStatus finish(AdVideoProxy *p, AdError *err)
{
  char buf[128];
  int rc = avcodec_send_frame(p->enc, NULL);
  AdStatus s = rc < 0 && rc != AVERROR_EOF
                   ? ad_error_set(err, AD_ERR_PARSE, "%s: proxy encoder failed (%s)", p->path,
                                  ad_media_strerror(rc, buf, sizeof buf))
                   : drain(p, err);
  if (s == AD_OK && (rc = av_write_trailer(p->fmt)) < 0)
    s = ad_error_set(err, AD_ERR_IO, "%s: cannot be written (%s)", p->path,
                     ad_media_strerror(rc, buf, sizeof buf));
  if (s == AD_OK && (rc = avio_closep(&p->fmt->pb)) < 0)
    s = ad_error_set(err, AD_ERR_IO, "%s: cannot be written (%s)", p->path,
                     ad_media_strerror(rc, buf, sizeof buf));
  if (s == AD_OK)
    p->finished = 1;
  return s;
}

AdStatus ad_video_proxy_step(AdVideoProxy *p, int *done, AdError *err)
{
  ad_error_clear(err);
  *done = p->finished;
  if (p->finished)
    return AD_OK;
  AdVideo *v = p->src;
  if (p->next < v->info.n_frames) {
    AdStatus s = ad_media_decode(v, p->next, p->next, NULL, NULL, err);
    if (s != AD_OK)
      return s;
    enum AVColorRange range;
    enum AVPixelFormat fmt = stored_format(v->frame, &range);
    if (p->header_written && (v->frame->width != p->enc->width ||
                              v->frame->height != p->enc->height || fmt != p->enc->pix_fmt))
      return ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld changes size or format", v->path,
                          p->next);
    v->frame->format = fmt, v->frame->color_range = range;
    if ((s = encode(p, v->frame, p->next, fmt, err)) != AD_OK ||
        (p->reduced && (s = encode(p->reduced, v->frame, p->next, fmt, err)) != AD_OK))
      return s;
    p->next++;
    return AD_OK;
  }
  AdStatus s = finish(p, err);
  if (s == AD_OK && p->reduced)
    s = finish(p->reduced, err);
  *done = s == AD_OK;
  return s;
}

AdStatus ad_video_proxy_add_reduced(AdVideoProxy *p, const char *path, int width, int height,
                                    AdError *err)
{
  ad_error_clear(err);
  if (!p || !path || p->reduced || p->next > 0 || width < 2 || height < 2 ||
      width > p->src->info.width || height > p->src->info.height)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "A reduced proxy needs a size within the "
                                               "video's, given before the first frame.");
  AdVideoProxy *r = calloc(1, sizeof *r);
  if (!r || !(r->path = malloc(strlen(path) + 1)) || !(r->pkt = av_packet_alloc())) {
    ad_video_proxy_free(r);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  }
  strcpy(r->path, path);
  r->src = p->src;
  r->rw = width & ~1, r->rh = height & ~1; /* even: 4:2:0 chroma */
  p->reduced = r;
  return AD_OK;
}

long ad_video_proxy_progress(const AdVideoProxy *p)
{
  return p->next;
}

AdStatus ad_video_proxy_write(AdVideo *src, const char *path, AdError *err)
{
  AdVideoProxy *p = NULL;
  AdStatus s = ad_video_proxy_begin(src, path, &p, err);
  int done = 0;
  while (s == AD_OK && !done)
    s = ad_video_proxy_step(p, &done, err);
  ad_video_proxy_free(p);
  return s;
}
