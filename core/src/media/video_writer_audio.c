/* video_writer_audio.c — the video writer's mono audio track
 * (video_writer_private.h): AAC (PCM in AVI), samples buffered until the
 * encoder has a whole frame, timestamps from the writer's start offset. */
#include "video_writer_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

AdStatus ad_writer_open_audio(AdVideoWriter *w, AdError *err)
{
  int pcm = strcmp(w->fmt->oformat->name, "avi") == 0;
  const AVCodec *codec = avcodec_find_encoder(pcm ? AV_CODEC_ID_PCM_S16LE : AV_CODEC_ID_AAC);
  if (!codec)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: no audio encoder", w->path);
  w->ast = avformat_new_stream(w->fmt, NULL);
  w->aenc = avcodec_alloc_context3(codec);
  w->aframe = av_frame_alloc();
  if (!w->ast || !w->aenc || !w->aframe)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  AVCodecContext *c = w->aenc;
  c->sample_rate = w->opt.audio_rate_hz;
  c->sample_fmt = pcm ? AV_SAMPLE_FMT_S16 : AV_SAMPLE_FMT_FLTP;
  av_channel_layout_default(&c->ch_layout, 1);
  c->time_base = (AVRational){1, c->sample_rate};
  c->bit_rate = pcm ? 0 : 128000;
  if (w->fmt->oformat->flags & AVFMT_GLOBALHEADER)
    c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  int rc = avcodec_open2(c, codec, NULL);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_PARSE, "cannot open the audio encoder", rc, err);
  rc = avcodec_parameters_from_context(w->ast->codecpar, c);
  if (rc < 0)
    return ad_writer_averr(w, AD_ERR_PARSE, "cannot set up the audio stream", rc, err);
  w->ast->time_base = c->time_base;
  w->next_apts = llround((double)w->opt.start_frames / w->opt.rate_hz * c->sample_rate);
  return AD_OK;
}

/* Encodes `n` buffered samples (n ≤ the encoder's frame size). */
static AdStatus encode_audio(AdVideoWriter *w, int n, AdError *err)
{
  AVFrame *f = w->aframe;
  av_frame_unref(f);
  f->format = w->aenc->sample_fmt;
  f->nb_samples = n;
  f->sample_rate = w->aenc->sample_rate;
  if (av_channel_layout_copy(&f->ch_layout, &w->aenc->ch_layout) < 0 ||
      av_frame_get_buffer(f, 0) < 0)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
  for (int i = 0; i < n; i++) {
    float x = w->abuf[i];
    x = x > 1.0f ? 1.0f : (x < -1.0f ? -1.0f : x);
    if (f->format == AV_SAMPLE_FMT_S16)
      ((int16_t *)(void *)f->data[0])[i] = (int16_t)lrintf(x * 32767.0f);
    else
      ((float *)(void *)f->data[0])[i] = x;
  }
  f->pts = w->next_apts;
  w->next_apts += n;
  w->an -= n;
  memmove(w->abuf, w->abuf + n, (size_t)w->an * sizeof *w->abuf);
  return ad_writer_encode(w, w->aenc, w->ast, f, err);
}

static int audio_frame_size(const AdVideoWriter *w)
{
  return w->aenc->frame_size > 0 ? w->aenc->frame_size : 1024;
}

AdStatus ad_video_writer_add_audio(AdVideoWriter *w, const float *samples, long n, AdError *err)
{
  ad_error_clear(err);
  if (!w->aenc || w->closed || n < 0 || (n > 0 && !samples))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: no audio track to add samples to", w->path);
  if (w->an + n > w->acap) {
    long cap = w->acap ? w->acap : 8192;
    while (cap < w->an + n)
      cap *= 2;
    float *nb = realloc(w->abuf, (size_t)cap * sizeof *nb);
    if (!nb)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", w->path);
    w->abuf = nb;
    w->acap = cap;
  }
  memcpy(w->abuf + w->an, samples, (size_t)n * sizeof *samples);
  w->an += n;
  int fs = audio_frame_size(w);
  while (w->an >= fs) {
    AdStatus s = encode_audio(w, fs, err);
    if (s != AD_OK)
      return s;
  }
  return AD_OK;
}

AdStatus ad_writer_audio_flush(AdVideoWriter *w, AdError *err)
{
  AdStatus s = AD_OK;
  int fs = audio_frame_size(w);
  int small = (w->aenc->codec->capabilities &
               (AV_CODEC_CAP_SMALL_LAST_FRAME | AV_CODEC_CAP_VARIABLE_FRAME_SIZE)) != 0;
  if (w->an > 0 && !small) { /* pad the last frame with silence */
    float zero = 0.0f;
    while (s == AD_OK && w->an < fs)
      s = ad_video_writer_add_audio(w, &zero, 1, err);
  }
  if (s == AD_OK && w->an > 0)
    s = encode_audio(w, (int)w->an, err);
  if (s == AD_OK)
    s = ad_writer_encode(w, w->aenc, w->ast, NULL, err);
  return s;
}
