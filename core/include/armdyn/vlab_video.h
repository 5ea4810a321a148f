/* vlab_video.h — the virtual lab's recordings as video files: a take of
 * vlab_film.h (cube, static or dynamic trial) filmed by the two default
 * cameras and encoded by media.h's writer — H.264 when this FFmpeg has
 * libx264, else MPEG-4 part 2, else MJPEG — with a mono sound track that
 * carries the clap (camera 2's heard delay_frames later in scene time,
 * i.e. earlier in its own file). Links media_dep (library
 * armdyn-vlab-video). Thread-safe (no shared state).
 */
#ifndef ARMDYN_VLAB_VIDEO_H
#define ARMDYN_VLAB_VIDEO_H

#include "armdyn/media.h"
#include "armdyn/vlab_film.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  AdVideoCodec codec;   /* AD_VIDEO_CODEC_AUTO: the best available (H.264, MPEG-4, MJPEG) */
  int quality;          /* 0: 16 for H.264 (CRF), 3 for MPEG-4 and MJPEG (qscale) */
  int gop;              /* frames between key frames (default 30) */
  int max_b_frames;     /* default 2 (as camcorders write) */
  int audio_rate_hz;    /* default 48000; 0: no sound track */
} AdVlabVideoOptions;

AdVlabVideoOptions ad_vlab_video_default_options(void);

/* The codec AUTO resolves to here, or -1 when no encoder is available. */
int ad_vlab_video_codec(void);
/* "H.264", "MPEG-4 part 2", "MJPEG". */
const char *ad_vlab_video_codec_name(AdVideoCodec codec);

/* Films `take` and writes camera c's video to paths[c] (container by
 * extension: .mp4, .mkv, .avi, .mov). truth as ad_vlab_film (may be NULL).
 * AD_ERR_BAD_INPUT (no encoder at all: the message says so), the errors of
 * ad_vlab_film and of the writer (naming the file). On failure the files
 * may be incomplete. */
AdStatus ad_vlab_video_write(const char *const paths[2], AdVlabTake take,
                             const AdVlabTrial *trial, const AdVlabCamera cams[2],
                             const AdVlabFilmOptions *film, const AdVlabVideoOptions *opt,
                             AdVlabBallTruth *truth, AdError *err);

/* Joins each camera's takes in folder `dir` — cube-camK.mp4,
 * static-camK.mp4, dynamic-camK.mp4, as the virtual lab names them — into
 * camK.mp4 (K = 1, 2): the camera's whole session in one recording
 * (ad_video_join). The errors of ad_video_join, naming the file. */
AdStatus ad_vlab_video_join_sessions(const char *dir, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
