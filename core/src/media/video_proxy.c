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

/* The same format without its alpha plane ("yuva444p12le" → "yuv444p12le",
 * "gbrap" → "gbrp"), AV_PIX_FMT_NONE when it has none. The conversion to
 * RGB and grey never reads alpha. */
static enum AVPixelFormat without_alpha(enum AVPixelFormat fmt)
{
  const AVPixFmtDescriptor *d = av_pix_fmt_desc_get(fmt);
  if (!d || !(d->flags & AV_PIX_FMT_FLAG_ALPHA) || !d->name)
    return AV_PIX_FMT_NONE;
  char name[64];
  const char *a = strstr(d->name, "yuva") ? strstr(d->name, "yuva") + 3
                  : strstr(d->name, "gbra") ? strstr(d->name, "gbra") + 3
                                            : NULL;
  if (!a || strlen(d->name) >= sizeof name)
    return AV_PIX_FMT_NONE;
  snprintf(name, sizeof name, "%.*s%s", (int)(a - d->name), d->name, a + 1);
  return av_get_pix_fmt(name);
}

/* An encoder context for f's picture at c_w × c_h in pixel format fmt, or
 * NULL when this encoder refuses it. */
static AVCodecContext *try_encoder(enum AVCodecID id, const AVFrame *f, int c_w, int c_h,
                                   enum AVPixelFormat fmt, enum AVColorRange range, int global)
{
  const AVCodec *codec = avcodec_find_encoder(id);
  AVCodecContext *c = codec ? avcodec_alloc_context3(codec) : NULL;
  if (!c)
    return NULL;
  c->width = c_w, c->height = c_h;
  c->pix_fmt = fmt;
  c->color_range = range;
  c->colorspace = f->colorspace;
  c->color_primaries = f->color_primaries;
  c->color_trc = f->color_trc;
  c->chroma_sample_location = f->chroma_location;
  c->sample_aspect_ratio = f->sample_aspect_ratio;
  c->time_base = (AVRational){1, 1000};
  c->thread_count = 1;
  c->gop_size = 1; /* FFV1: every frame a key frame (ffvhuff always is) */
  if (global)
    c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (avcodec_open2(c, codec, NULL) < 0)
    avcodec_free_context(&c);
  return c;
}

/* Encoder and file, from the first decoded picture (format and colour tags).
 * ffvhuff when it takes the picture as it is; FFV1 (slower to decode, also
 * lossless and intra) for what ffvhuff lacks — odd widths or heights of
 * subsampled formats, bgr0, … —; the picture without its alpha plane when
 * neither takes the format with it (ProRes 4444's yuva444p12le). */
static AdStatus open_output(AdVideoProxy *p, const AVFrame *f, AdError *err)
{
  char buf[128];
  int rc = avformat_alloc_output_context2(&p->fmt, NULL, "matroska", p->path);
  if (rc < 0 || !p->fmt)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create the proxy (%s)", p->path,
                        ad_media_strerror(rc, buf, sizeof buf));
  p->st = avformat_new_stream(p->fmt, NULL);
  if (!p->st)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  enum AVColorRange range;
  enum AVPixelFormat fmt = stored_format(f, &range);
  enum AVPixelFormat fmts[2] = {fmt, without_alpha(fmt)};
  const enum AVCodecID ids[2] = {AV_CODEC_ID_FFVHUFF, AV_CODEC_ID_FFV1};
  int global = (p->fmt->oformat->flags & AVFMT_GLOBALHEADER) != 0;
  int c_w = p->rw ? p->rw : f->width, c_h = p->rh ? p->rh : f->height;
  for (int k = 0; k < 2 && !p->enc; k++)
    for (int e = 0; e < 2 && !p->enc && fmts[k] != AV_PIX_FMT_NONE; e++)
      p->enc = try_encoder(ids[e], f, c_w, c_h, fmts[k], range, global);
  if (!p->enc)
    return ad_error_set(err, AD_ERR_PARSE, "%s: no lossless proxy for pixel format %s at %d × %d",
                        p->src->path, av_get_pix_fmt_name(fmt), c_w, c_h);
  AVCodecContext *c = p->enc;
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

/* Picture f (frame `index` of the source) into p's file, scaled first for
 * a reduced companion; in the proxy's pixel format (f's, or f's without
 * alpha: the same planes). */
static AdStatus encode(AdVideoProxy *p, AVFrame *f, long index, AdError *err)
{
  char buf[128];
  AdStatus s = p->header_written ? AD_OK : open_output(p, f, err);
  if (s != AD_OK)
    return s;
  enum AVPixelFormat fmt = p->enc->pix_fmt;
  int src_format = f->format;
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
  if (!p->rw)
    f->format = fmt;
  int rc = avcodec_send_frame(p->enc, f);
  if (!p->rw)
    f->format = src_format;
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
                              v->frame->height != p->enc->height ||
                              (fmt != p->enc->pix_fmt && without_alpha(fmt) != p->enc->pix_fmt)))
      return ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld changes size or format", v->path,
                          p->next);
    v->frame->format = fmt, v->frame->color_range = range;
    if ((s = encode(p, v->frame, p->next, err)) != AD_OK ||
        (p->reduced && (s = encode(p->reduced, v->frame, p->next, err)) != AD_OK))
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
