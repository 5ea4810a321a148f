/* video_writer.c — encoding RGB frames into a video file (media.h), or
 * copying another file's video packets (video_join.c): the virtual lab's
 * demo videos and the test videos of core/media; the optional mono audio
 * track is video_writer_audio.c's. The container follows the extension; the codec is
 * H.264 (libx264) when this libav has it, else MPEG-4 part 2, or MJPEG on
 * request. A start offset in frames makes the first timestamp ≠ 0 (MP4
 * and MOV then carry an edit list), as phones write. */
#include "media_private.h"
#include "video_writer_private.h"

#include <libavutil/opt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

AdVideoWriterOptions ad_video_writer_default_options(void)
{
  AdVideoWriterOptions o = {25.0, AD_VIDEO_CODEC_AUTO, 0, 12, 0, 0, 0, 0};
  return o;
}

static const AVCodec *find_encoder(AdVideoCodec c)
{
  switch (c) {
  case AD_VIDEO_CODEC_AUTO: {
    const AVCodec *h = find_encoder(AD_VIDEO_CODEC_H264);
    return h ? h : find_encoder(AD_VIDEO_CODEC_MPEG4);
  }
  case AD_VIDEO_CODEC_H264: return avcodec_find_encoder_by_name("libx264");
  case AD_VIDEO_CODEC_MPEG4: return avcodec_find_encoder_by_name("mpeg4");
  case AD_VIDEO_CODEC_MJPEG: return avcodec_find_encoder_by_name("mjpeg");
  }
  return NULL;
}

int ad_video_codec_available(AdVideoCodec codec)
{
  return find_encoder(codec) != NULL;
}

void ad_video_writer_free(AdVideoWriter *w)
{
  if (!w)
    return;
  if (w->fmt && w->fmt->pb && !(w->fmt->oformat->flags & AVFMT_NOFILE))
    avio_closep(&w->fmt->pb);
  avformat_free_context(w->fmt);
  avcodec_free_context(&w->venc);
  avcodec_free_context(&w->aenc);
  av_frame_free(&w->vframe);
  av_frame_free(&w->aframe);
  av_frame_free(&w->rgb);
  av_packet_free(&w->pkt);
  sws_freeContext(w->sws);
  free(w->abuf);
  free(w->path);
  free(w);
}

AdStatus ad_writer_averr(const AdVideoWriter *w, AdStatus s, const char *what, int rc,
                         AdError *err)
{
  char buf[128];
  return ad_error_set(err, s, "%s: %s: %s", w->path, what, ad_media_strerror(rc, buf, sizeof buf));
}

static AdStatus open_video(AdVideoWriter *w, AdError *err)
{
  const AVCodec *codec = find_encoder(w->opt.codec);
  if (!codec)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: this FFmpeg has no encoder for the codec "
                        "asked for", w->path);
  if (avformat_query_codec(w->fmt->oformat, codec->id, FF_COMPLIANCE_NORMAL) != 1)
    return ad_error_set(err, AD_ERR_PARSE, "%s: the %s container cannot hold %s video",
                        w->path, w->fmt->oformat->name, codec->name);
  int mjpeg = codec->id == AV_CODEC_ID_MJPEG;
  if (!mjpeg && (w->width % 2 || w->height % 2))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: %s needs an even width and height, not "
                        "%d × %d", w->path, codec->name, w->width, w->height);
  int avi = strcmp(w->fmt->oformat->name, "avi") == 0;
  if (avi && w->opt.start_frames > 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: AVI has no start time; use MP4, MKV or "
                        "MOV for a start offset", w->path);
  if (avi && w->opt.max_b_frames > 0 && !mjpeg)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: AVI cannot store B-frame timestamps; use "
                        "MP4, MKV or MOV", w->path);
  w->vst = avformat_new_stream(w->fmt, NULL);
  w->venc = avcodec_alloc_context3(codec);
  if (!w->vst || !w->venc)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  AVCodecContext *c = w->venc;
  c->width = w->width;
  c->height = w->height;
  c->time_base = av_d2q(1.0 / w->opt.rate_hz, 1 << 20);
  c->framerate = av_inv_q(c->time_base);
  c->pix_fmt = mjpeg ? AV_PIX_FMT_YUVJ420P : AV_PIX_FMT_YUV420P;
  c->color_range = mjpeg ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
  c->colorspace = AVCOL_SPC_BT470BG; /* BT.601: what libswscale converts RGB with */
  c->gop_size = mjpeg ? 1 : w->opt.gop;
  c->max_b_frames = mjpeg ? 0 : w->opt.max_b_frames;
  c->thread_count = w->opt.threads;
  if (codec->id == AV_CODEC_ID_H264) {
    av_opt_set(c->priv_data, "preset", "veryfast", 0);
    av_opt_set_double(c->priv_data, "crf", w->opt.quality > 0 ? w->opt.quality : 20, 0);
    av_opt_set_int(c->priv_data, "keyint_min", c->gop_size, 0); /* a fixed GOP */
    av_opt_set(c->priv_data, "x264-params", "scenecut=0", 0);
  } else {
    c->flags |= AV_CODEC_FLAG_QSCALE;
    c->global_quality = FF_QP2LAMBDA * (w->opt.quality > 0 ? w->opt.quality : 3);
  }
  if (w->fmt->oformat->flags & AVFMT_GLOBALHEADER)
    c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  int rc = avcodec_open2(c, codec, NULL);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_PARSE, "cannot open the video encoder", rc, err);
  rc = avcodec_parameters_from_context(w->vst->codecpar, c);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_PARSE, "cannot set up the video stream", rc, err);
  w->vst->time_base = c->time_base;
  w->vst->avg_frame_rate = c->framerate;
  w->vframe = av_frame_alloc();
  if (!w->vframe)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  w->vframe->format = c->pix_fmt;
  w->vframe->width = c->width;
  w->vframe->height = c->height;
  w->vframe->color_range = c->color_range;
  w->vframe->colorspace = c->colorspace;
  w->rgb = av_frame_alloc();
  if (!w->rgb || av_frame_get_buffer(w->vframe, 0) < 0)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  w->rgb->format = AV_PIX_FMT_RGB24;
  w->rgb->width = w->width;
  w->rgb->height = w->height;
  if (av_frame_get_buffer(w->rgb, 0) < 0)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  w->sws = sws_getContext(w->width, w->height, AV_PIX_FMT_RGB24, w->width, w->height,
                          c->pix_fmt, SWS_BILINEAR, NULL, NULL, NULL);
  if (!w->sws)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot set up the RGB conversion", w->path);
  w->next_pts = w->opt.start_frames;
  return AD_OK;
}

/* A video stream copied from another file's (video_join.c): its packets
 * come through ad_media_writer_copy_packet instead of an encoder. */
static AdStatus open_copy(AdVideoWriter *w, const AVStream *src, AdError *err)
{
  if (avformat_query_codec(w->fmt->oformat, src->codecpar->codec_id, FF_COMPLIANCE_NORMAL) != 1)
    return ad_error_set(err, AD_ERR_PARSE, "%s: the %s container cannot hold %s video",
                        w->path, w->fmt->oformat->name, avcodec_get_name(src->codecpar->codec_id));
  if (strcmp(w->fmt->oformat->name, "avi") == 0 && src->codecpar->video_delay > 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: AVI cannot store B-frame timestamps; use "
                        "MP4, MKV or MOV", w->path);
  w->vst = avformat_new_stream(w->fmt, NULL);
  if (!w->vst)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  int rc = avcodec_parameters_copy(w->vst->codecpar, src->codecpar);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_NOMEM, "cannot copy the video stream", rc, err);
  w->vst->codecpar->codec_tag = 0;
  w->vst->time_base = src->time_base;
  w->vst->avg_frame_rate = src->avg_frame_rate;
  return AD_OK;
}

static AdStatus writer_open(const char *path, int width, int height,
                            const AdVideoWriterOptions *opt, const AVStream *copy,
                            AdVideoWriter **out, AdError *err)
{
  *out = NULL;
  AdVideoWriterOptions o = opt ? *opt : ad_video_writer_default_options();
  const char *dot = path ? strrchr(path, '.') : NULL;
  if (!dot || (strcasecmp(dot, ".mp4") && strcasecmp(dot, ".mkv") && strcasecmp(dot, ".avi") &&
               strcasecmp(dot, ".mov")))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: unknown video extension (.mp4, .mkv, .avi "
                        "or .mov)", path ? path : "(null)");
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384 || !isfinite(o.rate_hz) ||
      o.rate_hz <= 0.0 || o.rate_hz > 1000.0 || o.max_b_frames < 0 || o.max_b_frames > 16 ||
      o.gop < 1 || o.quality < 0 || o.quality > 51 || o.start_frames < 0 ||
      o.audio_rate_hz < 0 || o.audio_rate_hz > 384000 || o.threads < 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: bad writer options or frame size", path);
  ad_media_quiet();
  AdVideoWriter *w = calloc(1, sizeof *w);
  if (!w || !(w->path = strdup(path))) {
    free(w);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  }
  w->opt = o;
  w->width = width;
  w->height = height;
  AdStatus s = AD_OK;
  int rc = avformat_alloc_output_context2(&w->fmt, NULL, NULL, path);
  if (rc < 0 || !w->fmt)
    s = ad_writer_averr(w, AD_ERR_BAD_INPUT, "unknown container", rc, err);
  if (s == AD_OK)
    s = copy ? open_copy(w, copy, err) : open_video(w, err);
  if (s == AD_OK && o.audio_rate_hz > 0)
    s = ad_writer_open_audio(w, err);
  if (s == AD_OK && !(w->pkt = av_packet_alloc()))
    s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  if (s == AD_OK && (rc = avio_open(&w->fmt->pb, path, AVIO_FLAG_WRITE)) < 0)
    s = ad_writer_averr(w, AD_ERR_IO, "cannot create", rc, err);
  if (s == AD_OK && (rc = avformat_write_header(w->fmt, NULL)) < 0)
    s = ad_writer_averr(w, AD_ERR_IO, "cannot write the header", rc, err);
  if (s != AD_OK) {
    ad_video_writer_free(w);
    return s;
  }
  w->header_written = 1;
  *out = w;
  return AD_OK;
}

AdStatus ad_video_writer_open(const char *path, int width, int height,
                              const AdVideoWriterOptions *opt, AdVideoWriter **out,
                              AdError *err)
{
  ad_error_clear(err);
  return writer_open(path, width, height, opt, NULL, out, err);
}

AdStatus ad_media_writer_open_copy(const char *path, const AVStream *video, int audio_rate_hz,
                                   AdVideoWriter **out, AdError *err)
{
  ad_error_clear(err);
  AdVideoWriterOptions o = ad_video_writer_default_options();
  if (video->avg_frame_rate.num > 0 && video->avg_frame_rate.den > 0)
    o.rate_hz = av_q2d(video->avg_frame_rate);
  o.audio_rate_hz = audio_rate_hz;
  return writer_open(path, video->codecpar->width, video->codecpar->height, &o, video, out, err);
}

AdStatus ad_media_writer_copy_packet(AdVideoWriter *w, AVPacket *pkt, AVRational tb, AdError *err)
{
  if (w->venc || w->closed)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: not a writer of copied packets", w->path);
  av_packet_rescale_ts(pkt, tb, w->vst->time_base);
  pkt->stream_index = w->vst->index;
  pkt->pos = -1;
  int rc = av_interleaved_write_frame(w->fmt, pkt);
  return rc < 0 ? ad_writer_averr(w, AD_ERR_IO, "write error", rc, err) : AD_OK;
}

/* Sends `frame` (NULL flushes) and writes every packet that comes out. */
AdStatus ad_writer_encode(AdVideoWriter *w, AVCodecContext *c, AVStream *st, AVFrame *frame,
                          AdError *err)
{
  int rc = avcodec_send_frame(c, frame);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_PARSE, "cannot encode", rc, err);
  for (;;) {
    rc = avcodec_receive_packet(c, w->pkt);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF)
      return AD_OK;
    if (rc < 0)
      return ad_writer_averr(w, AD_ERR_PARSE, "cannot encode", rc, err);
    av_packet_rescale_ts(w->pkt, c->time_base, st->time_base);
    w->pkt->stream_index = st->index;
    rc = av_interleaved_write_frame(w->fmt, w->pkt);
    if (rc < 0)
      return ad_writer_averr(w, AD_ERR_IO, "write error", rc, err);
  }
}

AdStatus ad_video_writer_add_rgb(AdVideoWriter *w, const AdImageRGB *frame, AdError *err)
{
  ad_error_clear(err);
  if (w->closed || !w->venc || !frame || frame->width != w->width ||
      frame->height != w->height)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: a %d × %d frame expected", w->path,
                        w->width, w->height);
  if (av_frame_make_writable(w->vframe) < 0)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  /* libswscale reads whole SIMD vectors, past the end of an unpadded
   * buffer: the caller's rows go through a padded libav frame first. */
  if (av_frame_make_writable(w->rgb) < 0)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  for (int y = 0; y < w->height; y++)
    memcpy(w->rgb->data[0] + (size_t)y * (size_t)w->rgb->linesize[0],
           frame->pixels + (size_t)y * 3 * (size_t)w->width, 3 * (size_t)w->width);
  sws_scale(w->sws, (const uint8_t *const *)w->rgb->data, w->rgb->linesize, 0, w->height,
            w->vframe->data, w->vframe->linesize);
  w->vframe->pts = w->next_pts++;
  return ad_writer_encode(w, w->venc, w->vst, w->vframe, err);
}

AdStatus ad_video_writer_close(AdVideoWriter *w, AdError *err)
{
  ad_error_clear(err);
  if (w->closed)
    return AD_OK;
  AdStatus s = w->venc ? ad_writer_encode(w, w->venc, w->vst, NULL, err) : AD_OK;
  if (s == AD_OK && w->aenc)
    s = ad_writer_audio_flush(w, err);
  w->closed = 1;
  if (s != AD_OK)
    return s;
  int rc = av_write_trailer(w->fmt);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_IO, "cannot finish the file", rc, err);
  rc = avio_closep(&w->fmt->pb);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_IO, "cannot close", rc, err);
  return AD_OK;
}
