/* video_join.c — one camera's recordings joined end to end into one file
 * (media.h). The video is copied packet by packet (nothing decoded or
 * encoded again: the joined file's pictures are the inputs' bit for bit);
 * the sound is decoded and encoded again, so that it stays on the video's
 * clock across the joints. The virtual lab writes each camera's whole
 * session this way (the cube, the static and the dynamic take in one
 * file, as a camera left recording would), from its per-take files.
 *
 * The video sets the timeline: input k starts where input k − 1's last
 * picture ends (its presentation time + duration), so a constant rate stays
 * constant. The sound of input k is its mono mix (ad_video_read_audio) over
 * exactly the span of its pictures, silence where it has none; a stream copy
 * of the sound would carry each input's encoder priming and end padding into
 * the middle of the file and shift every later sample by them (≈ 16–30 ms a
 * joint at 48 kHz AAC, as measured here). The inputs must hold the same video
 * stream parameters (codec, size, pixel format, encoder headers) and time
 * base — only then is the copy one valid stream — every packet a picture
 * shown (a file cut by stream copy holds pictures its edit list hides: refused)
 * and, if the first has sound, sound at the same rate.
 *
 * Nothing is lost on failure: the output is written under a temporary name
 * beside it and renamed over it only when complete, and an output that is one
 * of the inputs (by device and inode, so also through another path or a link)
 * is refused before anything is opened for writing. */
#include "media_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct {
  AVFormatContext *in;
  AVCodecParameters *first;  /* the first input's video parameters */
  AVRational tb;             /* the timeline's time base: the first input's video's */
  AdVideoWriter *w;
  AVPacket *pkt;
  int audio_rate;            /* 0: no sound */
  int64_t base;              /* the current input's start on the timeline (tb) */
  int64_t last_dts;          /* the last video dts written (tb), AV_NOPTS_VALUE none */
  long copied;               /* the current input's video packets written */
  long samples;              /* sound samples written so far */
} Joiner;

static AdStatus fail(AdError *err, AdStatus s, const char *path, const char *what, int rc)
{
  char buf[128];
  return ad_error_set(err, s, "%s: %s: %s", path, what, ad_media_strerror(rc, buf, sizeof buf));
}

static int same_video(const AVCodecParameters *a, const AVCodecParameters *b)
{
  return a->codec_id == b->codec_id && a->format == b->format && a->width == b->width &&
         a->height == b->height && a->extradata_size == b->extradata_size &&
         (a->extradata_size == 0 || memcmp(a->extradata, b->extradata, (size_t)a->extradata_size) == 0);
}

/* The packets of the input's video stream `vs`, shifted onto the timeline;
 * *end gets where its last picture ends (tb, relative to its start). */
static AdStatus copy_video(Joiner *j, const char *path, int vs, int64_t *end, AdError *err)
{
  const AVStream *st = j->in->streams[vs];
  int64_t start = st->start_time != AV_NOPTS_VALUE ? av_rescale_q(st->start_time, st->time_base, j->tb) : 0;
  int64_t frame = st->avg_frame_rate.num > 0 ? av_rescale_q(1, av_inv_q(st->avg_frame_rate), j->tb) : 0;
  *end = 0;
  for (;;) {
    int rc = av_read_frame(j->in, j->pkt);
    if (rc == AVERROR_EOF)
      return AD_OK;
    if (rc < 0)
      return fail(err, AD_ERR_PARSE, path, "cannot read a packet", rc);
    if (j->pkt->stream_index != vs) {
      av_packet_unref(j->pkt);
      continue;
    }
    av_packet_rescale_ts(j->pkt, st->time_base, j->tb);
    if (j->pkt->pts == AV_NOPTS_VALUE || j->pkt->dts == AV_NOPTS_VALUE) {
      av_packet_unref(j->pkt);
      return ad_error_set(err, AD_ERR_PARSE, "%s: a video packet without %s: cannot be joined "
                          "(Matroska with B-frames stores no decode times: join MP4 or MOV "
                          "files)", path, j->pkt->pts == AV_NOPTS_VALUE ? "a presentation time"
                                                                          : "a decode time");
    }
    int64_t dur = j->pkt->duration > 0 ? j->pkt->duration : frame;
    if (j->pkt->pts - start + dur > *end)
      *end = j->pkt->pts - start + dur;
    j->pkt->pts += j->base - start;
    j->pkt->dts += j->base - start;
    if (j->last_dts != AV_NOPTS_VALUE && j->pkt->dts <= j->last_dts) {
      av_packet_unref(j->pkt);
      return ad_error_set(err, AD_ERR_PARSE, "%s: its video timestamps overlap the file's "
                          "before: cannot be joined", path);
    }
    j->last_dts = j->pkt->dts;
    j->copied++;
    AdStatus s = ad_media_writer_copy_packet(j->w, j->pkt, j->tb, err);
    av_packet_unref(j->pkt);
    if (s != AD_OK)
      return s;
  }
}

/* The input's sound over [0, span_s) of its pictures' clock, appended so
 * that the sound written ends at the timeline's `until_s`. */
static AdStatus add_sound(Joiner *j, AdVideo *v, double until_s, AdError *err)
{
  float *a = NULL;
  long n = 0;
  int rate = 0;
  double start_s = 0.0;
  AdStatus s = ad_video_read_audio(v, &a, &n, &rate, &start_s, err);
  if (s != AD_OK)
    return s;
  if (rate != j->audio_rate) {
    free(a);
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: its sound is at %d Hz, the first file's "
                        "at %d Hz: cannot be joined", v->path, rate, j->audio_rate);
  }
  long want = lround(until_s * j->audio_rate) - j->samples;
  /* sample i of this input's sound is at its clock's start_s + i / rate;
   * its first picture at start_time_s + the frame's time */
  double t0 = ad_video_info(v)->start_time_s + ad_video_frame_time_s(v, 0);
  long from = lround((t0 - start_s) * rate);
  float *out = calloc(want > 0 ? (size_t)want : 1, sizeof *out);
  if (!out) {
    free(a);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
  }
  for (long i = 0; i < want; i++)
    if (from + i >= 0 && from + i < n)
      out[i] = a[from + i];
  free(a);
  s = want > 0 ? ad_video_writer_add_audio(j->w, out, want, err) : AD_OK;
  free(out);
  if (s == AD_OK && want > 0)
    j->samples += want;
  return s;
}

static AdStatus join_one(Joiner *j, const char *path, const char *output, int k, AdError *err)
{
  AdVideo *v = NULL;
  AdStatus s = ad_video_open(path, NULL, &v, err);
  if (s != AD_OK)
    return s;
  int rc = avformat_open_input(&j->in, path, NULL, NULL);
  if (rc >= 0)
    rc = avformat_find_stream_info(j->in, NULL);
  if (rc < 0)
    s = fail(err, AD_ERR_PARSE, path, "cannot read the streams", rc);
  int vs = s == AD_OK ? v->stream : -1;
  if (s == AD_OK && (!v->fmt || vs < 0 || vs >= (int)j->in->nb_streams))
    s = ad_error_set(err, AD_ERR_BAD_INPUT, "%s: not a video file (an image sequence cannot "
                     "be joined)", path);
  const AdVideoInfo *info = ad_video_info(v);
  if (s == AD_OK && info->n_frames != v->n_pk)
    s = ad_error_set(err, AD_ERR_BAD_INPUT, "%s: %ld packets for %ld pictures shown (cut by "
                     "stream copy, or frames dropped): cannot be joined", path, v->n_pk,
                     info->n_frames);
  if (s == AD_OK && k > 0 && av_cmp_q(j->in->streams[vs]->time_base, j->tb) != 0)
    s = ad_error_set(err, AD_ERR_BAD_INPUT, "%s: cannot be joined to the files before: its "
                     "video's time base differs", path);
  if (s == AD_OK && k == 0) {
    j->tb = j->in->streams[vs]->time_base;
    j->audio_rate = info->has_audio ? info->audio_rate_hz : 0;
    j->first = avcodec_parameters_alloc();
    if (!j->first || avcodec_parameters_copy(j->first, j->in->streams[vs]->codecpar) < 0)
      s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
    if (s == AD_OK)
      s = ad_media_writer_open_copy(output, j->in->streams[vs], j->audio_rate, &j->w, err);
  } else if (s == AD_OK) {
    if (!same_video(j->in->streams[vs]->codecpar, j->first))
      s = ad_error_set(err, AD_ERR_BAD_INPUT, "%s: cannot be joined to the files before: its "
                       "video differs (codec, size, pixel format or encoder headers)", path);
    else if (j->audio_rate && !info->has_audio)
      s = ad_error_set(err, AD_ERR_BAD_INPUT, "%s: has no sound, the first file has: cannot "
                       "be joined", path);
  }
  int64_t end = 0;
  j->copied = 0;
  if (s == AD_OK)
    s = copy_video(j, path, vs, &end, err);
  if (s == AD_OK && j->copied != v->n_pk)
    s = ad_error_set(err, AD_ERR_PARSE, "%s: %ld of its %ld video packets read: cannot be "
                     "joined", path, j->copied, v->n_pk);
  if (s == AD_OK && j->audio_rate)
    s = add_sound(j, v, (double)(j->base + end) * av_q2d(j->tb), err);
  j->base += end;
  avformat_close_input(&j->in);
  ad_video_free(v);
  return s;
}

/* 1 when a and b name one existing file (device and inode). */
static int same_file(const char *a, const char *b)
{
  struct stat sa, sb;
  return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

AdStatus ad_video_join(const char *const *inputs, int n, const char *output, AdError *err)
{
  ad_error_clear(err);
  if (!inputs || n < 1 || !output)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "join: no input files or no output file");
  for (int k = 0; k < n; k++)
    if (!inputs[k] || strcmp(inputs[k], output) == 0 || same_file(inputs[k], output))
      return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: the output cannot be one of the inputs",
                          output);
  /* "<name>.joining.<ext>": the writer takes the container from the extension */
  const char *dot = strrchr(output, '.');
  const char *slash = strrchr(output, '/');
  if (!dot || (slash && dot < slash))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: unknown video extension (.mp4, .mkv, .avi "
                        "or .mov)", output);
  size_t stem = (size_t)(dot - output), len = strlen(output) + sizeof ".joining";
  char *part = malloc(len);
  if (!part)
    return ad_error_set(err, AD_ERR_NOMEM, "join: out of memory");
  snprintf(part, len, "%.*s.joining%s", (int)stem, output, dot);
  Joiner j = {0};
  j.last_dts = AV_NOPTS_VALUE;
  AdStatus s = (j.pkt = av_packet_alloc()) ? AD_OK
                                           : ad_error_set(err, AD_ERR_NOMEM, "join: out of memory");
  for (int k = 0; k < n && s == AD_OK; k++)
    s = join_one(&j, inputs[k], part, k, err);
  if (s == AD_OK)
    s = ad_video_writer_close(j.w, err);
  ad_video_writer_free(j.w);
  avcodec_parameters_free(&j.first);
  av_packet_free(&j.pkt);
  if (s == AD_OK && rename(part, output) != 0)
    s = ad_error_set(err, AD_ERR_IO, "%s: cannot write the file", output);
  if (s != AD_OK)
    remove(part); /* our own temporary file, whatever stage failed */
  free(part);
  return s;
}
