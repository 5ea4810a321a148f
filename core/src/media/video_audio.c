/* video_audio.c — the audio track of a video as mono float samples
 * (media.h), for camera synchronisation by cross-correlation (a clap heard
 * by both cameras). Decoded from its own demuxer so the video reading
 * position is untouched; libswresample converts any sample format to
 * planar float, the channels are then averaged. */
#include "media_private.h"

#include <libswresample/swresample.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  AVFormatContext *fmt;
  AVCodecContext *dec;
  SwrContext *swr;
  AVPacket *pkt;
  AVFrame *frame;
  float *out;       /* mono samples so far */
  long n, cap;
  float *planes;    /* scratch: channels × max_in */
  int max_in;
  double first_s;   /* time of the first sample, s, NaN before */
} AudioJob;

static void job_free(AudioJob *j)
{
  free(j->out);
  free(j->planes);
  swr_free(&j->swr);
  av_packet_free(&j->pkt);
  av_frame_free(&j->frame);
  avcodec_free_context(&j->dec);
  avformat_close_input(&j->fmt);
}

/* Converts and appends one decoded frame. */
static AdStatus append(AudioJob *j, const AdVideo *v, const AVStream *st, AdError *err)
{
  const AVFrame *f = j->frame;
  int ch = j->dec->ch_layout.nb_channels;
  if (isnan(j->first_s)) {
    int64_t ts = f->best_effort_timestamp != AV_NOPTS_VALUE ? f->best_effort_timestamp : 0;
    j->first_s = (double)ts * av_q2d(st->time_base);
  }
  if (f->nb_samples > j->max_in) {
    free(j->planes);
    j->max_in = f->nb_samples;
    j->planes = malloc((size_t)ch * (size_t)j->max_in * sizeof *j->planes);
    if (!j->planes)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory for the audio", v->path);
  }
  uint8_t *dst[AV_NUM_DATA_POINTERS] = {0};
  for (int c = 0; c < ch && c < AV_NUM_DATA_POINTERS; c++)
    dst[c] = (uint8_t *)(j->planes + (size_t)c * (size_t)j->max_in);
  int got = swr_convert(j->swr, dst, j->max_in, (const uint8_t **)f->extended_data,
                        f->nb_samples);
  if (got < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot convert the audio samples", v->path);
  if (j->n + got > j->cap) {
    long cap = j->cap ? 2 * j->cap : 65536;
    while (cap < j->n + got)
      cap *= 2;
    float *no = realloc(j->out, (size_t)cap * sizeof *no);
    if (!no)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory for the audio", v->path);
    j->out = no;
    j->cap = cap;
  }
  for (int s = 0; s < got; s++) {
    float sum = 0.0f;
    for (int c = 0; c < ch; c++)
      sum += j->planes[(size_t)c * (size_t)j->max_in + (size_t)s];
    j->out[j->n + s] = sum / (float)ch;
  }
  j->n += got;
  return AD_OK;
}

static AdStatus setup(AudioJob *j, const AdVideo *v, int *stream, AdError *err)
{
  char buf[128];
  int rc = avformat_open_input(&j->fmt, v->path, NULL, NULL);
  if (rc >= 0)
    rc = avformat_find_stream_info(j->fmt, NULL);
  if (rc < 0)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot open for the audio: %s", v->path,
                        ad_media_strerror(rc, buf, sizeof buf));
  const AVCodec *codec = NULL;
  *stream = av_find_best_stream(j->fmt, AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
  if (*stream < 0 || !codec)
    return ad_error_set(err, AD_ERR_PARSE, "%s: no audio track", v->path);
  for (unsigned i = 0; i < j->fmt->nb_streams; i++)
    if ((int)i != *stream)
      j->fmt->streams[i]->discard = AVDISCARD_ALL;
  j->dec = avcodec_alloc_context3(codec);
  j->pkt = av_packet_alloc();
  j->frame = av_frame_alloc();
  if (!j->dec || !j->pkt || !j->frame)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory for the audio", v->path);
  AVStream *st = j->fmt->streams[*stream];
  rc = avcodec_parameters_to_context(j->dec, st->codecpar);
  if (rc >= 0) {
    j->dec->pkt_timebase = st->time_base;
    rc = avcodec_open2(j->dec, codec, NULL);
  }
  if (rc < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot open the %s audio decoder: %s",
                        v->path, codec->name, ad_media_strerror(rc, buf, sizeof buf));
  if (j->dec->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC)
    av_channel_layout_default(&j->dec->ch_layout, j->dec->ch_layout.nb_channels);
  if (j->dec->ch_layout.nb_channels <= 0 || j->dec->sample_rate <= 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: the audio track has no channels or rate",
                        v->path);
  rc = swr_alloc_set_opts2(&j->swr, &j->dec->ch_layout, AV_SAMPLE_FMT_FLTP,
                           j->dec->sample_rate, &j->dec->ch_layout, j->dec->sample_fmt,
                           j->dec->sample_rate, 0, NULL);
  if (rc < 0 || swr_init(j->swr) < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot convert the audio format", v->path);
  return AD_OK;
}

AdStatus ad_video_read_audio(AdVideo *v, float **samples, long *n_samples, int *rate_hz,
                             double *start_s, AdError *err)
{
  ad_error_clear(err);
  *samples = NULL;
  *n_samples = 0;
  if (v->info.is_sequence || !v->info.has_audio)
    return ad_error_set(err, AD_ERR_PARSE, "%s: no audio track", v->path);
  AudioJob j = {0};
  j.first_s = NAN;
  int stream = -1;
  AdStatus s = setup(&j, v, &stream, err);
  char buf[128];
  int draining = 0;
  while (s == AD_OK) {
    int rc;
    if (!draining) {
      rc = av_read_frame(j.fmt, j.pkt);
      if (rc == AVERROR_EOF) {
        draining = 1;
        rc = avcodec_send_packet(j.dec, NULL);
      } else if (rc < 0) {
        s = ad_error_set(err, AD_ERR_PARSE, "%s: the audio track is damaged or truncated: %s",
                         v->path, ad_media_strerror(rc, buf, sizeof buf));
        break;
      } else {
        if (j.pkt->stream_index == stream)
          rc = avcodec_send_packet(j.dec, j.pkt);
        av_packet_unref(j.pkt);
        /* A damaged audio packet loses its samples, not the whole track. */
        if (rc == AVERROR_INVALIDDATA)
          rc = 0;
      }
      if (rc < 0 && rc != AVERROR_EOF) {
        s = ad_error_set(err, AD_ERR_PARSE, "%s: cannot decode the audio: %s", v->path,
                         ad_media_strerror(rc, buf, sizeof buf));
        break;
      }
    }
    while (s == AD_OK && (rc = avcodec_receive_frame(j.dec, j.frame)) >= 0)
      s = append(&j, v, j.fmt->streams[stream], err);
    if (s == AD_OK && draining)
      break;
  }
  if (s == AD_OK && j.n == 0)
    s = ad_error_set(err, AD_ERR_PARSE, "%s: the audio track has no samples", v->path);
  if (s == AD_OK) {
    *samples = j.out;
    *n_samples = j.n;
    if (rate_hz)
      *rate_hz = j.dec->sample_rate;
    if (start_s)
      *start_s = j.first_s;
    j.out = NULL;
  }
  job_free(&j);
  return s;
}
