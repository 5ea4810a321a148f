/* video_open.c — opening a video file or an image sequence (media.h): the
 * container and decoder are set up, the packet index built
 * (video_index.c), and frame 0 decoded once to prove the stream decodes.
 * First stage of core/src/media; reading is video_decode.c. */
#include "media_private.h"

#include <libavutil/display.h>
#include <stdarg.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static pthread_once_t quiet_once = PTHREAD_ONCE_INIT;

static _Thread_local unsigned long log_errors, log_mmco;

/* Prints nothing; counts the error messages of the calling thread, and
 * those of a video's decoder in the video (AdVideo.log_errors …: the
 * decoder's opaque, which libav's frame threads copy with the context). */
static void count_log(void *avcl, int level, const char *fmt, va_list vl)
{
  (void)vl;
  if (!fmt)
    return;
  AdVideo *v = NULL;
  if (avcl && *(const AVClass *const *)avcl == avcodec_get_class())
    v = ((const AVCodecContext *)avcl)->opaque;
  /* H.264: a reference picture missing from the stream (a debug note) */
  if (v && strncmp(fmt, "Frame num gap", 13) == 0)
    atomic_fetch_add(&v->log_gaps, 1);
  if (level > AV_LOG_ERROR)
    return;
  int mmco = strncmp(fmt, "mmco", 4) == 0;
  log_errors++;
  log_mmco += (unsigned long)mmco;
  if (v) {
    atomic_fetch_add(&v->log_errors, 1);
    if (mmco)
      atomic_fetch_add(&v->log_mmco, 1);
  }
}

static void quiet_init(void)
{
  av_log_set_level(AV_LOG_QUIET);
  av_log_set_callback(count_log);
}

void ad_media_log_counts(unsigned long *errors, unsigned long *mmco)
{
  *errors = log_errors;
  *mmco = log_mmco;
}

void ad_media_quiet(void)
{
  pthread_once(&quiet_once, quiet_init);
}

const char *ad_media_strerror(int averr, char *buf, size_t size)
{
  if (av_strerror(averr, buf, size) < 0)
    snprintf(buf, size, "libav error %d", averr);
  return buf;
}

AdVideoOptions ad_video_default_options(void)
{
  AdVideoOptions o = {25.0, 0};
  return o;
}

const AdVideoInfo *ad_video_info(const AdVideo *v)
{
  return &v->info;
}

const char *ad_video_path(const AdVideo *v)
{
  return v->path;
}

void ad_video_free(AdVideo *v)
{
  if (!v)
    return;
  if (v->files)
    for (long i = 0; i < v->info.n_frames; i++)
      free(v->files[i]);
  free(v->files);
  free(v->pk);
  free(v->pts);
  free(v->dec_of);
  free(v->key_of);
  av_packet_free(&v->pkt);
  av_frame_free(&v->frame);
  avcodec_free_context(&v->dec_mt);
  avcodec_free_context(&v->dec_st);
  v->dec = NULL;
  avformat_close_input(&v->fmt);
  sws_freeContext(v->sws);
  sws_freeContext(v->sws_grey);
  free(v->path);
  free(v);
}

double ad_video_frame_time_s(const AdVideo *v, long index)
{
  if (index < 0 || index >= v->info.n_frames)
    return NAN;
  if (v->info.is_sequence)
    return (double)index / v->info.rate_hz;
  return (double)(v->pts[index] - v->pts[0]) * v->time_base_s;
}

int ad_video_frame_is_key(const AdVideo *v, long index)
{
  if (index < 0 || index >= v->info.n_frames)
    return 0;
  if (v->info.is_sequence)
    return 1;
  return v->dec_of[index] >= 0 && v->key_of[index] == v->dec_of[index];
}

/* Clockwise display rotation from the stream's display matrix, 0 … 270. */
static int rotation_of(const AVStream *st)
{
  size_t size = 0;
  const uint8_t *m = av_stream_get_side_data(st, AV_PKT_DATA_DISPLAYMATRIX, &size);
  if (!m || size < 9 * sizeof(int32_t))
    return 0;
  double ccw = av_display_rotation_get((const int32_t *)(const void *)m);
  if (!isfinite(ccw))
    return 0;
  long r = lround(-ccw / 90.0) * 90;
  r %= 360;
  if (r < 0)
    r += 360;
  return (int)r;
}

/* A decoder context for the stream with `threads` threads (0: libav's
 * choice) and the AV_CODEC_FLAG_ `flags` into *out. */
static AdStatus make_decoder(AdVideo *v, const AVCodecParameters *par, int threads, int flags,
                             AVCodecContext **out, AdError *err)
{
  const AVCodec *codec = avcodec_find_decoder(par->codec_id);
  if (!codec)
    return ad_error_set(err, AD_ERR_PARSE, "%s: unsupported video codec '%s'", v->path,
                        avcodec_get_name(par->codec_id));
  AVCodecContext *c = *out = avcodec_alloc_context3(codec);
  if (!c)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
  char buf[128];
  int rc = avcodec_parameters_to_context(c, par);
  /* libav 5.1's MPEG-4 part 2 decoder with frame threads aborts the
   * process (an assertion in decode.c) on some damaged pictures when a
   * detected error fails the picture (AV_EF_EXPLODE); ffmpeg itself does.
   * Single-threaded it reports them: that decoder is light. */
  if (par->codec_id == AV_CODEC_ID_MPEG4)
    threads = 1;
  if (rc >= 0) {
    c->thread_count = threads;
    c->flags |= flags;
    c->opaque = v; /* count_log's key to the video */
    /* a detected bitstream error fails the picture instead of being hidden */
    c->err_recognition |= AV_EF_EXPLODE | AV_EF_CRCCHECK | AV_EF_BITSTREAM | AV_EF_BUFFER;
    /* libav 5.1's HEVC decoder with frame threads, failing a picture whose
     * MD5 picture hash does not match (explode), crashes on the next packet
     * (a reference without its buffer): for HEVC such errors are logged
     * only, and the log is the damage (count_log, video_decode.c) */
    if (par->codec_id == AV_CODEC_ID_HEVC)
      c->err_recognition &= ~AV_EF_EXPLODE;
    if (v->fmt)
      c->pkt_timebase = v->fmt->streams[v->stream]->time_base;
    rc = avcodec_open2(c, codec, NULL);
  }
  if (rc < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot open the %s decoder: %s", v->path,
                        codec->name, ad_media_strerror(rc, buf, sizeof buf));
  return AD_OK;
}

static AdStatus open_decoder(AdVideo *v, const AVCodecParameters *par, AdError *err)
{
  AdStatus s = make_decoder(v, par, v->opt.decoder_threads, 0, &v->dec_mt, err);
  v->dec = v->dec_mt;
  if (s != AD_OK)
    return s;
  /* the codec's name, not the decoder's ("av1", not "libdav1d") */
  snprintf(v->info.codec, sizeof v->info.codec, "%s", avcodec_get_name(par->codec_id));
  return AD_OK;
}

AdStatus ad_media_open_single_decoder(AdVideo *v, AdError *err)
{
  if (v->dec_st)
    return AD_OK;
  /* Output corrupt: libav's H.264 decoder counts a picture decoded before
   * the recovery point was shown as not recovered, and at the end of the
   * stream drops such pictures instead of showing them (the last frames of a
   * file read after a seek to its last recovery point). The pictures before
   * the recovery point (its leading pictures) come out flagged corrupt, and
   * video_decode.c never shows them. */
  AdStatus s = make_decoder(v, v->fmt->streams[v->stream]->codecpar, 1,
                            AV_CODEC_FLAG_OUTPUT_CORRUPT, &v->dec_st, err);
  if (s != AD_OK)
    avcodec_free_context(&v->dec_st);
  return s;
}

static int has_audio_stream(const AVFormatContext *fmt, int *rate_hz)
{
  for (unsigned i = 0; i < fmt->nb_streams; i++) {
    const AVCodecParameters *p = fmt->streams[i]->codecpar;
    if (p->codec_type == AVMEDIA_TYPE_AUDIO && avcodec_find_decoder(p->codec_id)) {
      *rate_hz = p->sample_rate;
      return 1;
    }
  }
  return 0;
}

/* The camera's picture among the file's video streams: not a cover or
 * thumbnail picture (attached_pic), one libav decodes, the largest frame
 * (a phone's or a recorder's preview track is smaller), then the first.
 * -1 when there is none. Audio, subtitle and data streams before it do not
 * matter. */
static int video_stream_of(const AVFormatContext *fmt)
{
  int best = -1;
  long long best_area = -1;
  for (unsigned i = 0; i < fmt->nb_streams; i++) {
    const AVStream *st = fmt->streams[i];
    const AVCodecParameters *p = st->codecpar;
    if (p->codec_type != AVMEDIA_TYPE_VIDEO || (st->disposition & AV_DISPOSITION_ATTACHED_PIC) ||
        !avcodec_find_decoder(p->codec_id))
      continue;
    long long area = (long long)p->width * p->height;
    if (area > best_area) {
      best = (int)i;
      best_area = area;
    }
  }
  return best;
}

static AdStatus open_file(AdVideo *v, AdError *err)
{
  char buf[128];
  int rc = avformat_open_input(&v->fmt, v->path, NULL, NULL);
  if (rc < 0) {
    AdStatus st = (rc == AVERROR(ENOENT) || rc == AVERROR(EACCES)) ? AD_ERR_IO : AD_ERR_PARSE;
    return ad_error_set(err, st, "%s: cannot open as a video: %s", v->path,
                        ad_media_strerror(rc, buf, sizeof buf));
  }
  rc = avformat_find_stream_info(v->fmt, NULL);
  if (rc < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot read the streams: %s", v->path,
                        ad_media_strerror(rc, buf, sizeof buf));
  rc = video_stream_of(v->fmt);
  if (rc < 0) {
    rc = av_find_best_stream(v->fmt, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0);
    if (rc >= 0 && (v->fmt->streams[rc]->disposition & AV_DISPOSITION_ATTACHED_PIC))
      return ad_error_set(err, AD_ERR_PARSE, "%s: no video stream, only a cover picture",
                          v->path);
    if (rc >= 0)
      return ad_error_set(err, AD_ERR_PARSE, "%s: unsupported video codec '%s'", v->path,
                          avcodec_get_name(v->fmt->streams[rc]->codecpar->codec_id));
    return ad_error_set(err, AD_ERR_PARSE, "%s: no video stream", v->path);
  }
  v->stream = rc;
  AVStream *st = v->fmt->streams[v->stream];
  for (unsigned i = 0; i < v->fmt->nb_streams; i++)
    if ((int)i != v->stream)
      v->fmt->streams[i]->discard = AVDISCARD_ALL;
  if (st->time_base.num <= 0 || st->time_base.den <= 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: the video stream has no time base", v->path);
  v->time_base_s = av_q2d(st->time_base);
  v->info.width = st->codecpar->width;
  v->info.height = st->codecpar->height;
  v->info.rotation_deg = rotation_of(st);
  v->info.has_audio = has_audio_stream(v->fmt, &v->info.audio_rate_hz);
  AdStatus s = open_decoder(v, st->codecpar, err);
  if (s != AD_OK)
    return s;
  if (st->codecpar->codec_id == AV_CODEC_ID_H264)
    v->gaps_allowed =
        ad_h264_gaps_allowed(st->codecpar->extradata, st->codecpar->extradata_size) == 1;
  return ad_media_index(v, err);
}

static AdStatus open_sequence(AdVideo *v, AdError *err)
{
  AdStatus s = ad_media_sequence_list(v, err);
  if (s != AD_OK)
    return s;
  v->info.is_sequence = 1;
  v->info.rate_hz = v->opt.sequence_rate_hz;
  v->info.duration_s = (double)v->info.n_frames / v->info.rate_hz;
  s = ad_media_sequence_decode(v, 0, err);
  if (s != AD_OK)
    return s;
  v->info.width = v->frame->width;
  v->info.height = v->frame->height;
  return AD_OK;
}

AdStatus ad_video_open(const char *path, const AdVideoOptions *opt, AdVideo **out,
                       AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  if (!path || !path[0])
    return ad_error_set(err, AD_ERR_BAD_INPUT, "no video file given");
  AdVideoOptions o = opt ? *opt : ad_video_default_options();
  if (!(o.sequence_rate_hz > 0.0) || !isfinite(o.sequence_rate_hz) || o.decoder_threads < 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: bad open options", path);
  ad_media_quiet();
  AdVideo *v = calloc(1, sizeof *v);
  if (!v || !(v->path = strdup(path))) {
    free(v);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  }
  v->opt = o;
  atomic_init(&v->log_errors, 0);
  atomic_init(&v->log_mmco, 0);
  atomic_init(&v->log_gaps, 0);
  v->next_pk = 0;
  v->last_out = -1;
  v->skip_hi = -1;
  v->bad_pk = -1;
  v->seek_key = -1;
  v->tolerate_to = -1;
  v->pkt = av_packet_alloc();
  v->frame = av_frame_alloc();
  AdStatus s = AD_OK;
  if (!v->pkt || !v->frame) {
    s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
    goto fail;
  }
  struct stat sb;
  int is_dir = stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
  int exists = stat(path, &sb) == 0;
  if (is_dir || (!exists && strchr(path, '%'))) {
    s = open_sequence(v, err);
  } else if (!exists) {
    s = ad_error_set(err, AD_ERR_IO, "%s: no such file", path);
  } else {
    s = open_file(v, err);
    if (s == AD_OK)
      s = ad_media_decode(v, 0, 0, NULL, NULL, err);
    if (s == AD_OK) { /* the decoded size is the truth (the header may differ) */
      v->info.width = v->frame->width;
      v->info.height = v->frame->height;
    }
  }
  if (s != AD_OK)
    goto fail;
  if (v->info.width <= 0 || v->info.height <= 0) {
    s = ad_error_set(err, AD_ERR_PARSE, "%s: the video has no frame size", path);
    goto fail;
  }
  *out = v;
  return AD_OK;
fail:
  ad_video_free(v);
  return s;
}
