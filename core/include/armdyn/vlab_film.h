/* vlab_film.h — the virtual lab's recordings: what the two default
 * cameras film of a take (the calibration cube, the static trial or the
 * dynamic trial of a vlab_trial.h trial), frame by frame, with the truth of
 * every marker in every frame, and the timeline that makes the two videos
 * realistic to synchronise (issue 11):
 *
 *   scene frame s = camera 1's video frame; camera 2 started delay_frames
 *   later, so its frame k shows scene frame k + delay_frames;
 *   trial frame f is scene frame lead_frames + f (before it the subject
 *   holds the first pose, after the end the last one, for tail_frames);
 *   the clap is heard at the start of scene frame clap_frame.
 *
 * So in the sense of `armdyn-cli sync` (an event at frame n of A is at
 * frame n − d of B) d = delay_frames, and the store's sync offset of a video
 * (its frame that shows trial frame 0) is lead_frames for camera 1 and
 * lead_frames − delay_frames for camera 2. Both videos have
 * lead_frames + n + tail_frames frames (n: the trial's frames, or
 * cube_frames for the cube). Plain C; rendering only — encoding is
 * vlab_video.h (it links media). Thread-safe (no shared state).
 */
#ifndef ARMDYN_VLAB_FILM_H
#define ARMDYN_VLAB_FILM_H

#include <stddef.h>

#include "armdyn/image_rgb.h"
#include "armdyn/protocol.h"
#include "armdyn/status.h"
#include "armdyn/vlab_scene.h"
#include "armdyn/vlab_trial.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  AD_VLAB_TAKE_CUBE = 0, /* the calibration cube, no subject: 26 balls */
  AD_VLAB_TAKE_STATIC,   /* the static trial: 16 markers (protocol order) */
  AD_VLAB_TAKE_DYNAMIC   /* the dynamic trial: the 9 dynamic markers */
} AdVlabTake;

typedef struct {
  int lead_frames;       /* scene frames before trial frame 0 (≥ delay_frames) */
  int clap_frame;        /* scene frame of the clap (delay_frames … lead_frames − 1) */
  int delay_frames;      /* camera 2's late start, frames (≥ 0) */
  int tail_frames;       /* frames after the trial's last one (≥ 0) */
  int cube_frames;       /* length of the cube take before lead and tail (≥ 1) */
  double noise_sigma;    /* sensor noise, grey levels */
  double shutter;        /* exposure / frame interval (motion blur), 0 … 1 */
  uint64_t seed;         /* background layout and noise */
} AdVlabFilmOptions;

/* lead 30, clap 15, delay 7, tail 10, cube 30 frames, noise 2, shutter
 * 0.3, seed 1. */
AdVlabFilmOptions ad_vlab_film_default_options(void);

/* Frames of each camera's video, and balls per frame, of a take (trial may
 * be NULL for the cube). */
long ad_vlab_film_frames(AdVlabTake take, const AdVlabTrial *trial, const AdVlabFilmOptions *opt);
int ad_vlab_film_markers(AdVlabTake take);

/* Receives each rendered frame: camera 0 or 1, its video frame index (in
 * order, the two cameras interleaved). A status other than AD_OK stops the
 * filming and is returned. */
typedef AdStatus (*AdVlabFilmSink)(void *user, int camera, long frame, const AdImageRGB *img,
                                   AdError *err);

/* Films a take with the two cameras cams (their image size). truth, if
 * not NULL, receives 2 × frames × markers entries, camera-major then frame
 * then ball ([c][k][m]), with the cameras' own video frame numbers. The
 * trial's subject sits in the scene for the static and dynamic takes.
 * AD_ERR_BAD_INPUT (options or a missing trial), AD_ERR_NOMEM, the sink's
 * errors. */
AdStatus ad_vlab_film(AdVlabTake take, const AdVlabTrial *trial, const AdVlabCamera cams[2],
                      const AdVlabFilmOptions *opt, AdVlabFilmSink sink, void *user,
                      AdVlabBallTruth *truth, AdError *err);

/* A ball counts as visible in the truth files when at least this fraction
 * of its disc is seen (inside the image, not hidden). */
#define AD_VLAB_VISIBLE_FRACTION 0.95

/* Writes one camera's truth as CSV: frame,marker,u,v,visible (video frame,
 * marker name, projected centre in px, 1 or 0), for frames × markers
 * entries (truth of that camera), names[m] the markers' names.
 * AD_ERR_IO naming the file. */
AdStatus ad_vlab_truth_write_csv(const char *path, const AdVlabBallTruth *truth, long frames,
                                 int markers, const char *const *names, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
