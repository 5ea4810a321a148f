/* media_private.h — what the files of core/src/media share: the AdVideo
 * struct (packet index, decoder state, image-sequence list) and the libav
 * helpers. Never included outside core/src/media. */
#ifndef ARMDYN_MEDIA_PRIVATE_H
#define ARMDYN_MEDIA_PRIVATE_H

#include "armdyn/media.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
#include <stdatomic.h>

/* One video packet, in decode (file) order. */
typedef struct {
  int64_t pos;   /* byte position in the file, −1 unknown */
  int64_t dts;   /* decode timestamp, stream time base, AV_NOPTS_VALUE unknown */
  int64_t ts;    /* presentation timestamp (pts, else dts) */
  int key;       /* 1 for a key frame */
  int empty;     /* 1 for a zero-size packet (an AVI "drop frame": no picture, never sent —
                    libav would take it for the end of the stream) */
  int open;      /* 1 for an H.264 key frame that is no start: not an IDR nor a
                    recovery point (h264_keys.c) */
  int recovery;  /* 1 for an H.264 recovery point (non-IDR intra picture, SEI
                    recovery_frame_cnt 0): a start for the pictures shown from it on */
  long pres;     /* its presentation index, −1 when not numbered (discarded by an edit list) */
} AdPacketEntry;

/* Called for every numbered picture decoded on the way to a target; a
 * nonzero return stops the read there (it returns AD_OK with
 * AdVideo.cancelled set; the decoder state stays valid). */
typedef int (*AdVideoFrameFn)(void *user, long index, const AVFrame *frame);

struct AdVideo {
  char *path;
  AdVideoInfo info;
  AdVideoOptions opt;

  /* a video file */
  AVFormatContext *fmt;
  int stream;                 /* video stream index */
  double time_base_s;         /* s per timestamp tick */
  AdPacketEntry *pk;          /* n_pk packets, decode order */
  long n_pk;
  int pos_sorted;             /* 1 when pk[].pos rises strictly (lookup by position) */
  int64_t *pts;               /* n_frames timestamps, presentation order */
  long *dec_of;               /* n_frames: decode index of each frame's packet */
  long *key_of;               /* n_frames: decode index of the key packet to start from */
  long next_pk;               /* decode index of the next packet to send, −1 after EOF */
  long last_out;              /* presentation index of the last picture returned, −1 */
  long bad_pk;                /* decode index of the last packet that failed or gave a
                                 damaged picture since the last seek, −1 none */
  long skip_hi;               /* highest presentation index of a packet sent with
                                 AVDISCARD_NONREF since the last seek, −1 none: a
                                 frame at or below it may have been dropped, so
                                 reading it again needs a seek */
  long seek_key;              /* decode index of the key packet of the last seek, −1
                                 none: packets after it that show before it (an open
                                 GOP's leading pictures) are not sent */
  long tolerate_to;           /* after a seek to an H.264 recovery point: decode index of
                                 the next key packet; before it, the decoder's complaint
                                 about memory-management commands naming pictures before
                                 the seek ("mmco: unref short failure") is not damage.
                                 −1 none */
  /* libav's complaints about this video's decoders (every thread), counted
   * by the log callback (video_open.c), and the counts already looked at
   * (video_decode.c): errors, of those the "mmco" ones, and H.264 "frame
   * num gap" notes (a reference picture lost). */
  atomic_ulong log_errors, log_mmco, log_gaps;
  int gaps_allowed;           /* H.264 whose SPS allows gaps in frame_num (h264_sps.c):
                                 a frame num gap there is no damage */
  unsigned long seen_errors, seen_mmco, seen_gaps;
  int cancelled;              /* the last read was stopped by its callback */
  long n_sent;                /* packets sent to the decoder so far (tests, benchmarks) */
  long n_seeks;               /* seeks so far */
  AVPacket *pkt;
  AVCodecContext *dec;        /* the decoder in use: dec_mt, or dec_st after a seek to a
                                 recovery point (frame threads stop on the first error
                                 of such a start: every later packet fails) */
  AVCodecContext *dec_mt;     /* opened with opt.decoder_threads */
  AVCodecContext *dec_st;     /* single-threaded, opened at the first such seek */
  AVFrame *frame;

  /* an image sequence */
  char **files;               /* n_frames paths */

  /* conversion */
  struct SwsContext *sws;      /* to RGB24 */
  struct SwsContext *sws_grey; /* to GRAY8 */
};

/* Libav silenced once per process: core never prints. Its error messages
 * are counted per thread instead (ad_media_log_counts). */
void ad_media_quiet(void);
/* This thread's count of libav error messages so far, and of those that are
 * H.264 memory-management complaints ("mmco: …"). A single-threaded
 * decoder logs from the caller's thread. */
void ad_media_log_counts(unsigned long *errors, unsigned long *mmco);

/* The kind of start an H.264 key packet is (h264_keys.c); `len_size` 0 for
 * Annex B start codes, else the bytes of each unit's length (avcC). */
typedef enum { AD_H264_IDR, AD_H264_RECOVERY, AD_H264_UNCLEAN } AdH264Key;
AdH264Key ad_h264_key_kind(const uint8_t *p, int size, int len_size);
/* 1 when an H.264 or HEVC packet breaks the byte rules of every valid
 * stream (a zero-filled block, a cut unit; nal_check.c); 0 for other codecs. */
int ad_media_nal_damaged(const AVCodecParameters *par, const uint8_t *p, int size);
/* gaps_in_frame_num_value_allowed_flag of the H.264 SPS in a stream's
 * extradata (avcC or Annex B): 1, 0, or −1 when not found (h264_sps.c). */
int ad_h264_gaps_allowed(const uint8_t *extradata, int size);
/* Opens v->dec_st (single-threaded, and showing the pictures libav's H.264
 * decoder counts as not recovered) when absent (video_open.c). */
AdStatus ad_media_open_single_decoder(AdVideo *v, AdError *err);
/* A libav error code as text. */
const char *ad_media_strerror(int averr, char *buf, size_t size);
/* A writer whose video stream is a copy of `video`'s (codec parameters,
 * time base, rate) and whose packets come from ad_media_writer_copy_packet,
 * with a mono audio track encoded as usual when audio_rate_hz > 0
 * (video_writer.c; what video_join.c writes with). */
AdStatus ad_media_writer_open_copy(const char *path, const AVStream *video, int audio_rate_hz,
                                   AdVideoWriter **out, AdError *err);
/* Writes one video packet whose timestamps are in `tb` (rescaled in place). */
AdStatus ad_media_writer_copy_packet(AdVideoWriter *w, AVPacket *pkt, AVRational tb,
                                     AdError *err);

/* Lists an image sequence (folder or printf pattern) into v->files and
 * sets info.n_frames; AD_ERR_IO when `path` is neither. */
AdStatus ad_media_sequence_list(AdVideo *v, AdError *err);
/* Decodes image `index` of a sequence into v->frame. */
AdStatus ad_media_sequence_decode(AdVideo *v, long index, AdError *err);

/* Builds the packet index of a file opened in v->fmt (video_index.c). */
AdStatus ad_media_index(AdVideo *v, AdError *err);

/* Decodes frame `index` into v->frame (video_decode.c), calling fn (may be
 * NULL) for every numbered picture on the way, the target included.
 * Pictures before `keep_from` (≤ index) are not wanted: those no other
 * picture refers to (most B-frames) are skipped, not decoded. */
AdStatus ad_media_decode(AdVideo *v, long index, long keep_from, AdVideoFrameFn fn,
                         void *user, AdError *err);

/* What counts as damage (video_damage.c). 1 for packet d when it is a
 * leading picture of the last seek's key packet (after it in decode order,
 * shown before it); the same after a seek to an H.264 recovery point. */
int ad_media_leading(const AdVideo *v, long d);
int ad_media_leading_after_recovery(const AdVideo *v, long d);
/* 1 when packet d's failure is the one expected after a seek to a recovery
 * point; errors0 / mmco0: this thread's counts before sending it. */
int ad_media_expected_failure(const AdVideo *v, long d, unsigned long errors0,
                              unsigned long mmco0);
/* 1 when the complaints logged about this video since the last look mean
 * damage in packet d (the last sent) or before. */
int ad_media_new_complaints(AdVideo *v, long d);

/* 1 when frame `index` is read by decoding on from the decoder's position,
 * without a seek (video_decode.c). */
int ad_media_can_go_on(const AdVideo *v, long index);

/* Converts a decoded picture (video_convert.c). Sizes must match. */
AdStatus ad_media_convert_rgb(AdVideo *v, const AVFrame *f, AdImageRGB *out, AdError *err);
AdStatus ad_media_convert_grey(AdVideo *v, const AVFrame *f, AdImage8 *out, AdError *err);
/* The same RGB with a conversion context of the caller's (*ctx, may be NULL
 * at first; free with sws_freeContext); `path` names the file in errors. */
AdStatus ad_media_convert_rgb_with(const char *path, struct SwsContext **ctx, const AVFrame *f,
                                   AdImageRGB *out, AdError *err);
/* To w × h pixels of 32-bit native-endian 0xffRRGGBB (cairo RGB24), `stride`
 * bytes per row, scaled (bilinear) when the size differs from the picture's. */
AdStatus ad_media_convert_xrgb(const char *path, struct SwsContext **ctx, const AVFrame *f,
                               unsigned char *dst, int stride, int w, int h, AdError *err);

#endif
