/* video_writer_private.h — what video_writer.c (the video, the copy mode)
 * and video_writer_audio.c (the mono audio track) share. Never included
 * outside core/src/media. */
#ifndef ARMDYN_VIDEO_WRITER_PRIVATE_H
#define ARMDYN_VIDEO_WRITER_PRIVATE_H

#include "media_private.h"

struct AdVideoWriter {
  char *path;
  AdVideoWriterOptions opt;
  int width, height;
  AVFormatContext *fmt;
  AVStream *vst, *ast;
  AVCodecContext *venc, *aenc;
  AVFrame *vframe, *aframe;
  AVFrame *rgb;         /* the caller's frame, copied into padded rows */
  AVPacket *pkt;
  struct SwsContext *sws;
  int64_t next_pts;     /* video, encoder time base (frames) */
  int64_t next_apts;    /* audio, samples */
  float *abuf;          /* audio samples waiting for a whole encoder frame */
  long an, acap;
  int header_written, closed;
};

/* An error naming the file, what failed and libav's reason for rc. */
AdStatus ad_writer_averr(const AdVideoWriter *w, AdStatus s, const char *what, int rc,
                         AdError *err);
/* Sends `frame` (NULL flushes) and writes every packet that comes out. */
AdStatus ad_writer_encode(AdVideoWriter *w, AVCodecContext *c, AVStream *st, AVFrame *frame,
                          AdError *err);

/* video_writer_audio.c: the audio stream (AAC, PCM in AVI), and at close
 * the samples still buffered, padded to a whole frame where the encoder
 * needs it, then the encoder's flush. */
AdStatus ad_writer_open_audio(AdVideoWriter *w, AdError *err);
AdStatus ad_writer_audio_flush(AdVideoWriter *w, AdError *err);

#endif
