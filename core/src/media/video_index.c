/* video_index.c — the packet index of a video file (media.h): one pass over
 * the container reading every video packet (no decoding) gives the exact
 * frame count, each frame's timestamp in presentation order, its packet in
 * decode order and the key frame to start decoding from. It also yields the
 * frame rate, the variable-rate flag, the duration and the start time, and
 * refuses a file whose packets stop short of what its header declares
 * (truncated). Used by video_open.c; video_decode.c seeks with it. */
#include "media_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  int64_t ts;
  long dec;
} TsDec;

static int cmp_tsdec(const void *a, const void *b)
{
  const TsDec *x = a, *y = b;
  return (x->ts > y->ts) - (x->ts < y->ts);
}

static int cmp_i64(const void *a, const void *b)
{
  const int64_t *x = a, *y = b;
  return (*x > *y) - (*x < *y);
}

/* What kind of start an H.264 key packet is (h264_keys.c); AD_H264_IDR for
 * any other codec and for packets that are not key frames. A key frame of
 * H.264 that is not an IDR may be a recovery point (x264's open-gop,
 * camcorder and broadcast streams: its leading pictures refer to the group
 * before, the pictures shown from it on do not) or no start at all (a key
 * flag on a P-slice intra refresh). */
static AdH264Key h264_key(const AdVideo *v, const AVPacket *pkt)
{
  const AVCodecParameters *par = v->fmt->streams[v->stream]->codecpar;
  if (!(pkt->flags & AV_PKT_FLAG_KEY) || par->codec_id != AV_CODEC_ID_H264)
    return AD_H264_IDR;
  /* an avcC record (version 1) says length-prefixed units and their size */
  int len_size = par->extradata_size > 4 && par->extradata[0] == 1 ? (par->extradata[4] & 3) + 1
                                                                    : 0;
  return ad_h264_key_kind(pkt->data, pkt->size, len_size);
}

static AdStatus read_packets(AdVideo *v, long *n_nopts, AdError *err)
{
  long cap = v->n_pk; /* a second pass reuses the list */
  v->n_pk = 0;
  *n_nopts = 0;
  char buf[128];
  for (;;) {
    int rc = av_read_frame(v->fmt, v->pkt);
    if (rc == AVERROR_EOF)
      break;
    if (rc < 0)
      return ad_error_set(err, AD_ERR_PARSE, "%s: damaged or truncated after %ld frames: %s",
                          v->path, v->n_pk, ad_media_strerror(rc, buf, sizeof buf));
    if (v->pkt->stream_index != v->stream) {
      av_packet_unref(v->pkt);
      continue;
    }
    if (v->n_pk == cap) {
      cap = cap ? 2 * cap : 1024;
      AdPacketEntry *n = realloc(v->pk, (size_t)cap * sizeof *n);
      if (!n) {
        av_packet_unref(v->pkt);
        return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
      }
      v->pk = n;
    }
    AdPacketEntry *e = &v->pk[v->n_pk];
    e->pos = v->pkt->pos;
    e->dts = v->pkt->dts;
    e->ts = v->pkt->pts != AV_NOPTS_VALUE ? v->pkt->pts : v->pkt->dts;
    *n_nopts += v->pkt->pts == AV_NOPTS_VALUE && v->pkt->size > 0;
    e->key = (v->pkt->flags & AV_PKT_FLAG_KEY) != 0;
    e->empty = v->pkt->size == 0;
    AdH264Key kind = h264_key(v, v->pkt);
    e->open = kind == AD_H264_UNCLEAN;
    e->recovery = kind == AD_H264_RECOVERY;
    /* discarded by an edit list, or empty: decoded (or skipped) but never numbered */
    e->pres = (v->pkt->flags & AV_PKT_FLAG_DISCARD) || e->empty ? -2 : -1;
    int corrupt = (v->pkt->flags & AV_PKT_FLAG_CORRUPT) != 0;
    av_packet_unref(v->pkt);
    if (corrupt)
      return ad_error_set(err, AD_ERR_PARSE, "%s: frame packet %ld is damaged or truncated",
                          v->path, v->n_pk);
    if (e->ts == AV_NOPTS_VALUE)
      return ad_error_set(err, AD_ERR_PARSE, "%s: frame packet %ld has no timestamp", v->path,
                          v->n_pk);
    v->n_pk++;
  }
  if (v->n_pk == 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: the video stream has no frames", v->path);
  return AD_OK;
}

/* Packets without a presentation time. Some have one (MPEG-PS/TS: B-frames
 * and a few anchors): libavformat's generated times (AVFMT_FLAG_GENPTS, from
 * the parser's picture types: an anchor is shown when the next anchor is
 * decoded) fill in the others, and the index is read again with them; the
 * reads later see the same times. None has one (AVI) and the codec reorders
 * (B-frames: video_delay): the file says nothing of the order in which its
 * pictures are shown, so frames could not be numbered exactly — refused. */
static AdStatus read_all_packets(AdVideo *v, AdError *err)
{
  long n_nopts = 0;
  AdStatus s = read_packets(v, &n_nopts, err);
  if (s != AD_OK || n_nopts == 0)
    return s;
  const AVCodecParameters *par = v->fmt->streams[v->stream]->codecpar;
  long n_pictures = 0;
  for (long d = 0; d < v->n_pk; d++)
    n_pictures += !v->pk[d].empty;
  /* AVI's few times are the demuxer's guesses from its chunk count */
  int avi = strcmp(v->fmt->iformat->name, "avi") == 0;
  if (n_nopts == n_pictures || avi) {
    if (par->video_delay > 0)
      return ad_error_set(err, AD_ERR_PARSE,
                          "%s: B-frames in a file that stores no presentation times (%s, "
                          "%s): frames cannot be numbered exactly; re-encode it without "
                          "B-frames or into MP4/MKV", v->path, v->fmt->iformat->name,
                          avcodec_get_name(par->codec_id));
    if (n_nopts == n_pictures)
      return AD_OK; /* shown in the order stored */
  }
  v->fmt->flags |= AVFMT_FLAG_GENPTS;
  if (avformat_seek_file(v->fmt, -1, INT64_MIN, INT64_MIN, INT64_MIN, 0) < 0 &&
      av_seek_frame(v->fmt, v->stream, INT64_MIN, AVSEEK_FLAG_BACKWARD | AVSEEK_FLAG_BYTE) < 0)
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: some frames have no presentation time, and the file cannot be "
                        "read again from its start", v->path);
  s = read_packets(v, &n_nopts, err);
  if (s == AD_OK && n_nopts > 0)
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: %ld frames have no presentation time; frames cannot be numbered "
                        "exactly", v->path, n_nopts);
  return s;
}

/* Presentation order, and the key packet each frame's decoding starts at. */
static AdStatus number_frames(AdVideo *v, AdError *err)
{
  long n = 0;
  TsDec *t = malloc((size_t)v->n_pk * sizeof *t);
  long *prev_key = malloc((size_t)v->n_pk * sizeof *prev_key);
  if (!t || !prev_key) {
    free(t);
    free(prev_key);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
  }
  long last_key = -1;
  for (long d = 0; d < v->n_pk; d++) {
    prev_key[d] = last_key; /* the key packet before d (not d itself) */
    if (v->pk[d].key)
      last_key = d;
    if (v->pk[d].pres != -2)
      t[n++] = (TsDec){v->pk[d].ts, d};
  }
  AdStatus s = AD_OK;
  if (n == 0) {
    s = ad_error_set(err, AD_ERR_PARSE, "%s: the video stream has no frames to show", v->path);
    goto out;
  }
  qsort(t, (size_t)n, sizeof *t, cmp_tsdec);
  for (long i = 1; i < n; i++)
    if (t[i].ts == t[i - 1].ts) {
      s = ad_error_set(err, AD_ERR_PARSE,
                       "%s: frames %ld and %ld have the same timestamp; frames cannot be "
                       "numbered exactly", v->path, i - 1, i);
      goto out;
    }
  v->pts = malloc((size_t)n * sizeof *v->pts);
  v->dec_of = malloc((size_t)n * sizeof *v->dec_of);
  v->key_of = malloc((size_t)n * sizeof *v->key_of);
  if (!v->pts || !v->dec_of || !v->key_of) {
    s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
    goto out;
  }
  for (long i = 0; i < n; i++) {
    long d = t[i].dec;
    v->pts[i] = t[i].ts;
    v->dec_of[i] = d;
    v->pk[d].pres = i;
    /* The latest key packet at or before d in decode order whose own time is
     * not after the frame's (an open GOP's leading B-frames need the key
     * frame before), and that is a start (h264_key: an IDR or a recovery
     * point, whose pictures from it on decode alone). */
    long k = v->pk[d].key ? d : prev_key[d];
    while (k >= 0 && (v->pk[k].ts > t[i].ts || v->pk[k].open))
      k = prev_key[k];
    v->key_of[i] = k >= 0 ? k : 0;
  }
  v->info.n_frames = n;
  v->pos_sorted = v->pk[0].pos >= 0;
  for (long d = 1; d < v->n_pk && v->pos_sorted; d++)
    v->pos_sorted = v->pk[d].pos > v->pk[d - 1].pos;
out:
  free(t);
  free(prev_key);
  return s;
}

/* Consecutive intervals that are all whole multiples k ≥ 2 of the median
 * from which on the camera filmed at a lower rate (a phone going from 60 to
 * 30 Hz, or 30 to 15 in low light) rather than dropped frames: dropped
 * frames leave single gaps or short bursts. */
#define RATE_CHANGE_RUN 8

/* A constant rate with frames missing: every interval a whole multiple k
 * of one interval, some k ≥ 2, never RATE_CHANGE_RUN of them in a row. The
 * frames are then numbered by time (slot = elapsed / interval), so that
 * frame numbers stay frame times — what synchronising with the other
 * camera needs — and the missing ones are known. Returns 0 when the file
 * has no gaps or changes its rate, 1 when renumbered, -1 out of memory.
 * `m` is the median interval (ticks). */
static int number_by_time(AdVideo *v, double m)
{
  long n = v->info.n_frames;
  double tol = 1.0 + 0.01 * m, sum_dt = 0.0;
  long sum_k = 0, gaps = 0, run = 0;
  for (long i = 1; i < n; i++) {
    double dt = (double)(v->pts[i] - v->pts[i - 1]);
    long k = lround(dt / m);
    if (k < 1 || fabs(dt - (double)k * m) > tol * (double)k)
      return 0;
    run = k > 1 ? run + 1 : 0;
    if (run >= RATE_CHANGE_RUN)
      return 0;
    gaps += k > 1;
    sum_dt += dt;
    sum_k += k;
  }
  if (gaps == 0 || sum_k > 4 * n)
    return 0;
  double step = sum_dt / (double)sum_k; /* the exact interval, ticks */
  long slots = sum_k + 1;
  int64_t *pts = malloc((size_t)slots * sizeof *pts);
  long *dec_of = malloc((size_t)slots * sizeof *dec_of);
  long *key_of = malloc((size_t)slots * sizeof *key_of);
  if (!pts || !dec_of || !key_of) {
    free(pts);
    free(dec_of);
    free(key_of);
    return -1;
  }
  for (long j = 0; j < slots; j++) {
    pts[j] = v->pts[0] + llround((double)j * step);
    dec_of[j] = key_of[j] = -1;
  }
  for (long i = 0; i < n; i++) {
    long j = lround((double)(v->pts[i] - v->pts[0]) / step);
    pts[j] = v->pts[i];
    dec_of[j] = v->dec_of[i];
    key_of[j] = v->key_of[i];
    v->pk[dec_of[j]].pres = j;
  }
  free(v->pts);
  free(v->dec_of);
  free(v->key_of);
  v->pts = pts;
  v->dec_of = dec_of;
  v->key_of = key_of;
  v->info.n_missing = slots - n;
  v->info.n_frames = slots;
  return 1;
}

/* Rate, variable-rate flag, duration, start time. */
static AdStatus timing(AdVideo *v, AdError *err)
{
  const AVStream *st = v->fmt->streams[v->stream];
  long n = v->info.n_frames;
  double tb = v->time_base_s;
  v->info.start_time_s = (double)v->pts[0] * tb;
  AVRational avg = st->avg_frame_rate.num > 0 ? st->avg_frame_rate : st->r_frame_rate;
  double nominal = avg.num > 0 && avg.den > 0 ? av_q2d(avg) : 0.0;
  if (n == 1) {
    v->info.rate_hz = nominal > 0.0 ? nominal : 25.0;
    v->info.duration_s = 1.0 / v->info.rate_hz;
    return AD_OK;
  }
  int64_t *dt = malloc((size_t)(n - 1) * sizeof *dt);
  if (!dt)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
  for (long i = 1; i < n; i++)
    dt[i - 1] = v->pts[i] - v->pts[i - 1];
  qsort(dt, (size_t)(n - 1), sizeof *dt, cmp_i64);
  double median = (double)dt[(n - 1) / 2];
  /* Timestamps are rounded to the time base (MKV: 1 ms, so 30 Hz gives 33
   * and 34 ms): allow one tick beside 1 %. */
  double tol = 1.0 + 0.01 * median;
  v->info.variable_rate = (double)dt[0] < median - tol || (double)dt[n - 2] > median + tol;
  free(dt);
  if (v->info.variable_rate) {
    int r = number_by_time(v, median);
    if (r < 0)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
    if (r > 0) {
      v->info.variable_rate = 0;
      n = v->info.n_frames;
    }
  }
  double span_s = (double)(v->pts[n - 1] - v->pts[0]) * tb;
  double mean_rate = (double)(n - 1) / span_s;
  /* A constant rate close to the container's rational rate (30000/1001 …)
   * is that rate exactly. */
  if (!v->info.variable_rate && nominal > 0.0 && fabs(nominal - mean_rate) < 1e-3 * mean_rate)
    v->info.rate_hz = nominal;
  else
    v->info.rate_hz = mean_rate;
  v->info.duration_s = span_s + median * tb;

  /* Truncation: fewer packets than the header declares, or a video much
   * shorter than the container's duration. */
  if (st->nb_frames > 0 && v->n_pk + v->info.n_missing < st->nb_frames)
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: truncated or damaged: the header declares %lld frames, the "
                        "file holds %ld", v->path, (long long)st->nb_frames, v->n_pk);
  if (v->fmt->duration != AV_NOPTS_VALUE && v->fmt->duration > 0) {
    double declared = (double)v->fmt->duration / AV_TIME_BASE;
    /* the container's duration may count from 0 or from the first frame */
    double end_s = v->info.start_time_s > 0.0 ? v->info.start_time_s + v->info.duration_s
                                              : v->info.duration_s;
    if (end_s < 0.9 * declared - 1.0 / v->info.rate_hz)
      return ad_error_set(err, AD_ERR_PARSE,
                          "%s: truncated: the header declares %.3f s, the frames cover %.3f s",
                          v->path, declared, v->info.duration_s);
  }
  return AD_OK;
}

AdStatus ad_media_index(AdVideo *v, AdError *err)
{
  AdStatus s = read_all_packets(v, err);
  if (s == AD_OK)
    s = number_frames(v, err);
  if (s == AD_OK)
    s = timing(v, err);
  v->next_pk = -1; /* the demuxer is at the end: the first read seeks */
  return s;
}
