/* video_decode.c — frame-exact reading (media.h). Frame N: unless the
 * decoder can simply continue (N after the last frame returned, no key
 * frame to skip to), seek to the key packet the index names for N, flush
 * the decoder, send packets from there and take each picture's timestamp
 * back to its frame number; the picture whose number is N is the answer.
 * A picture past N before N came out, a damaged picture, or the end of the
 * stream first are errors naming the frame — never another frame.
 * Damage is what the decoder returns or flags, what it logs about this
 * video (a missing reference: H.264's frame num gap, HEVC's "could not find
 * ref"), and packets that break the byte rules of H.264 / HEVC
 * (nal_check.c): libav's decoders show such pictures without a word. */
#include "media_private.h"

#include <stdlib.h>

/* Decode index of a packet just read, -1 when it is not in the index. */
static long find_packet(const AdVideo *v, const AVPacket *p, long hint)
{
  if (v->pos_sorted && p->pos >= 0) {
    long lo = 0, hi = v->n_pk - 1;
    while (lo <= hi) {
      long mid = lo + (hi - lo) / 2;
      if (v->pk[mid].pos == p->pos)
        return mid;
      if (v->pk[mid].pos < p->pos)
        lo = mid + 1;
      else
        hi = mid - 1;
    }
    return -1;
  }
  int64_t ts = p->pts != AV_NOPTS_VALUE ? p->pts : p->dts;
  if (hint >= 0 && hint < v->n_pk && v->pk[hint].ts == ts && v->pk[hint].dts == p->dts)
    return hint;
  for (long d = 0; d < v->n_pk; d++)
    if (v->pk[d].ts == ts && v->pk[d].dts == p->dts)
      return d;
  return -1;
}

/* Frame number of a picture's timestamp, -1 when not numbered. */
static long find_frame(const AdVideo *v, int64_t ts)
{
  long lo = 0, hi = v->info.n_frames - 1;
  while (lo <= hi) {
    long mid = lo + (hi - lo) / 2;
    if (v->pts[mid] == ts)
      return mid;
    if (v->pts[mid] < ts)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return -1;
}

/* Reads the next packet of the video stream into v->pkt; 0, or AVERROR_EOF. */
static int next_video_packet(AdVideo *v)
{
  for (;;) {
    int rc = av_read_frame(v->fmt, v->pkt);
    if (rc < 0)
      return rc;
    if (v->pkt->stream_index == v->stream)
      return 0;
    av_packet_unref(v->pkt);
  }
}

/* Positions the demuxer so that v->pkt holds key packet k; next_pk = k. */
static AdStatus seek_to(AdVideo *v, long k, long frame, AdError *err)
{
  /* A recovery point: its first pictures draw the decoder's complaints
   * about pictures before it (tolerate_to), which stop frame threads for
   * good: such a start is decoded single-threaded.
   * The decoder in use is flushed first (its frame threads finish what
   * they were decoding, and may still complain): complaints from before the
   * seek are about pictures no longer wanted. */
  avcodec_flush_buffers(v->dec);
  v->dec = v->dec_mt;
  v->tolerate_to = -1;
  if (v->pk[k].recovery) {
    AdStatus s = ad_media_open_single_decoder(v, err);
    if (s != AD_OK)
      return s;
    v->dec = v->dec_st;
    v->tolerate_to = k + 1;
    while (v->tolerate_to < v->n_pk && !v->pk[v->tolerate_to].key)
      v->tolerate_to++;
  }
  avcodec_flush_buffers(v->dec);
  v->seen_errors = atomic_load(&v->log_errors);
  v->seen_mmco = atomic_load(&v->log_mmco);
  v->seen_gaps = atomic_load(&v->log_gaps);
  v->n_seeks++;
  v->last_out = -1;
  v->bad_pk = -1;
  v->skip_hi = -1;
  v->seek_key = k;
  int64_t target[3];
  int n_try = 0;
  target[n_try++] = v->pk[k].dts != AV_NOPTS_VALUE ? v->pk[k].dts : v->pk[k].ts;
  for (long j = k - 1; j >= 0; j--)
    if (v->pk[j].key) {
      target[n_try++] = v->pk[j].dts != AV_NOPTS_VALUE ? v->pk[j].dts : v->pk[j].ts;
      break;
    }
  target[n_try++] = INT64_MIN;
  for (int t = 0; t < n_try; t++) {
    int rc = target[t] == INT64_MIN
                 ? avformat_seek_file(v->fmt, -1, INT64_MIN, INT64_MIN, INT64_MIN, 0)
                 : av_seek_frame(v->fmt, v->stream, target[t], AVSEEK_FLAG_BACKWARD);
    if (rc < 0)
      continue;
    long d = -1;
    while ((rc = next_video_packet(v)) == 0) {
      d = find_packet(v, v->pkt, -1);
      if (d >= k)
        break;
      av_packet_unref(v->pkt);
    }
    if (rc == 0 && d == k) {
      v->next_pk = k;
      return AD_OK;
    }
    if (rc == 0)
      av_packet_unref(v->pkt);
  }
  v->next_pk = -1;
  return ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld: cannot seek to its key frame",
                      v->path, frame);
}

static AdStatus frame_error(AdVideo *v, long index, AdError *err, const char *why)
{
  v->next_pk = -1; /* decoder state unknown: the next read seeks */
  AdStatus s = ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld does not decode (%s)", v->path,
                            index, why);
  if (err)
    err->frame = index;
  return s;
}

/* Takes every picture the decoder has ready; 1 when `index` is in v->frame. */
static int drain_pictures(AdVideo *v, long index, AdVideoFrameFn fn, void *user,
                          int *rc_out, const char **why)
{
  int rc;
  while ((rc = avcodec_receive_frame(v->dec, v->frame)) >= 0) {
    int64_t ts = v->frame->pts != AV_NOPTS_VALUE ? v->frame->pts
                                                 : v->frame->best_effort_timestamp;
    long i = find_frame(v, ts);
    if (i < 0 || v->dec_of[i] < 0 || i <= v->last_out ||
        ad_media_leading_after_recovery(v, v->dec_of[i]))
      continue;
    v->last_out = i;
    /* a complaint from a frame thread since the last look: about a packet
     * sent so far */
    long last = v->next_pk > v->n_pk ? v->n_pk - 1 : v->next_pk - 1;
    if (ad_media_new_complaints(v, last)) {
      if (last > v->bad_pk)
        v->bad_pk = last;
      if (v->bad_pk >= v->key_of[index]) { /* the target may depend on it: stop */
        *why = "damaged data, or a frame it depends on is damaged";
        *rc_out = AVERROR_INVALIDDATA;
        return 0;
      }
    }
    int damaged = v->frame->decode_error_flags != 0 ||
                  (v->frame->flags & AV_FRAME_FLAG_CORRUPT) != 0;
    if (damaged && v->dec_of[i] > v->bad_pk)
      v->bad_pk = v->dec_of[i];
    /* A failure since this picture's key frame may be in its references:
     * refuse it rather than risk a wrong picture. */
    damaged = damaged || (v->bad_pk >= 0 && v->bad_pk >= v->key_of[i]);
    if (i > index) {
      *why = "the decoder skipped it";
      *rc_out = AVERROR_INVALIDDATA;
      return 0;
    }
    if (damaged) {
      if (i == index) {
        *why = "damaged data, or a frame it depends on is damaged";
        *rc_out = AVERROR_INVALIDDATA;
        return 0;
      }
      continue;
    }
    if (fn && fn(user, i, v->frame) && i != index) {
      v->cancelled = 1;
      return 1;
    }
    if (i == index)
      return 1;
  }
  *rc_out = rc;
  return 0;
}

int ad_media_can_go_on(const AdVideo *v, long index)
{
  /* Decoding on from where the decoder is costs the packets up to the
   * target; a seek costs those from the key frame: continue unless the key
   * frame is more than a couple of packets ahead, or the target may have
   * been dropped as a picture nothing refers to (skip_hi). */
  return v->next_pk >= 0 && v->next_pk <= v->n_pk + 1 && index > v->last_out &&
         index > v->skip_hi && v->key_of[index] <= v->next_pk + 2;
}

static AdStatus decode_file(AdVideo *v, long index, long keep_from, AdVideoFrameFn fn,
                            void *user, AdError *err)
{
  long k = v->key_of[index];
  int pending = 0;
  if (!ad_media_can_go_on(v, index)) {
    AdStatus s = seek_to(v, k, index, err);
    if (s != AD_OK)
      return s;
    pending = 1;
  }
  char buf[128];
  for (;;) {
    int rc = 0;
    const char *why = NULL;
    if (drain_pictures(v, index, fn, user, &rc, &why))
      return AD_OK;
    if (why)
      return frame_error(v, index, err, why);
    if (rc == AVERROR_EOF)
      return frame_error(v, index, err, "the stream ended first");
    if (rc != AVERROR(EAGAIN))
      return frame_error(v, index, err, ad_media_strerror(rc, buf, sizeof buf));
    if (v->next_pk >= v->n_pk) {
      rc = avcodec_send_packet(v->dec, NULL);
      v->next_pk = v->n_pk + 1; /* drained: later pictures may still come out */
      if (rc < 0 && rc != AVERROR_EOF)
        return frame_error(v, index, err, ad_media_strerror(rc, buf, sizeof buf));
      continue;
    }
    if (!pending) {
      rc = next_video_packet(v);
      if (rc < 0) {
        v->next_pk = v->n_pk; /* demuxer ended: drain */
        continue;
      }
    }
    pending = 0;
    long d = find_packet(v, v->pkt, v->next_pk);
    if (d < 0 || v->pk[d].empty) {
      if (d >= 0)
        v->next_pk = d + 1;
      av_packet_unref(v->pkt);
      continue;
    }
    v->next_pk = d + 1;
    /* An open GOP's leading pictures (after the seek's key frame in decode
     * order, before it in time: x264's open-gop, HEVC's RASL) refer to the
     * group before, which was not decoded since the seek: they cannot come
     * out right (the decoder flags them damaged, which would taint the
     * frames after them) and no later picture refers to them: not sent.
     * Read on from an earlier group, they are sent and decode.
     * After a seek to an H.264 recovery point they are sent (the reference
     * lists of the pictures after them count them) and never shown. */
    int lead = ad_media_leading(v, d);
    if (lead && v->tolerate_to < 0) {
      if (v->pk[d].pres > v->skip_hi)
        v->skip_hi = v->pk[d].pres;
      av_packet_unref(v->pkt);
      continue;
    }
    /* A picture before the ones wanted that nothing refers to need not be
     * decoded (the decoder knows which: AVDISCARD_NONREF). */
    int unwanted = v->pk[d].pres < keep_from || lead;
    v->dec->skip_frame = unwanted ? AVDISCARD_NONREF : AVDISCARD_DEFAULT;
    if (unwanted && v->pk[d].pres > v->skip_hi)
      v->skip_hi = v->pk[d].pres;
    /* bytes no valid stream has: damage, even where the decoder would
     * show a picture; not sent (what depends on it is refused by bad_pk,
     * and the read stops or seeks below) */
    int broken = !ad_media_leading_after_recovery(v, d) &&
                 ad_media_nal_damaged(v->fmt->streams[v->stream]->codecpar, v->pkt->data,
                                      v->pkt->size);
    /* a complaint from a frame thread since the last look: about a packet
     * before d */
    int before = ad_media_new_complaints(v, d - 1);
    if (before && d - 1 > v->bad_pk)
      v->bad_pk = d - 1;
    int complained = 0, failed = 0;
    if (!broken) {
      unsigned long errors0, mmco0;
      ad_media_log_counts(&errors0, &mmco0);
      rc = avcodec_send_packet(v->dec, v->pkt);
      v->n_sent++;
      complained = ad_media_new_complaints(v, d);
      failed = rc < 0 && rc != AVERROR(EAGAIN) &&
               !ad_media_expected_failure(v, d, errors0, mmco0);
    }
    av_packet_unref(v->pkt);
    if (before && !(broken || complained || failed) && v->key_of[index] <= d - 1)
      return frame_error(v, index, err, "damaged data, or a frame it depends on is damaged");
    if (broken || complained || failed) {
      v->bad_pk = d;
      /* Every picture from the target's key frame on is refused now: stop
       * (libav's HEVC decoder, fed on after such a packet, once crashed).
       * A target in a later group starts again from its own key frame. */
      if (v->pk[d].pres == index)
        return frame_error(v, index, err, failed   ? ad_media_strerror(rc, buf, sizeof buf)
                                          : broken ? "its data hold bytes no valid stream has"
                                                   : "the decoder reports damaged data");
      if (v->key_of[index] <= d)
        return frame_error(v, index, err, "damaged data, or a frame it depends on is damaged");
      AdStatus s = seek_to(v, v->key_of[index], index, err);
      if (s != AD_OK)
        return s;
      pending = 1;
    }
  }
}

AdStatus ad_media_decode(AdVideo *v, long index, long keep_from, AdVideoFrameFn fn,
                         void *user, AdError *err)
{
  if (index < 0 || index >= v->info.n_frames) {
    AdStatus s = ad_error_set(err, AD_ERR_RANGE, "%s: frame %ld outside 0 … %ld", v->path,
                              index, v->info.n_frames - 1);
    if (err)
      err->frame = index;
    return s;
  }
  v->cancelled = 0;
  if (v->info.is_sequence) {
    AdStatus s = ad_media_sequence_decode(v, index, err);
    if (s == AD_OK && fn)
      (void)fn(user, index, v->frame);
    return s;
  }
  if (v->dec_of[index] < 0) {
    AdStatus s = ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld is missing from the file "
                              "(dropped when filming, or damaged)", v->path, index);
    if (err)
      err->frame = index;
    return s;
  }
  return decode_file(v, index, keep_from < index ? keep_from : index, fn, user, err);
}

AdStatus ad_video_read_rgb(AdVideo *v, long index, AdImageRGB *out, AdError *err)
{
  ad_error_clear(err);
  AdStatus s = ad_media_decode(v, index, index, NULL, NULL, err);
  return s != AD_OK ? s : ad_media_convert_rgb(v, v->frame, out, err);
}

AdStatus ad_video_read_grey(AdVideo *v, long index, AdImage8 *out, AdError *err)
{
  ad_error_clear(err);
  AdStatus s = ad_media_decode(v, index, index, NULL, NULL, err);
  return s != AD_OK ? s : ad_media_convert_grey(v, v->frame, out, err);
}
