/* sync.h — the frame offset between two cameras' videos, from their audio
 * tracks (a hand clap heard by both) or from a visual event (a flash seen
 * by both).
 *
 * Where it sits: before digitising a dynamic trial; the offset pairs frame
 * n of camera A with frame n − d of camera B in reconstruction.
 *
 * Convention (the `sync` command's): an event at frame n of A is at frame
 * n − d of B, so d > 0 when B started recording later. In seconds,
 * d_s = t_A − t_B where t_A, t_B are the event's times from the start of
 * each recording; d = d_s × frame rate.
 *
 * Audio: each track is reduced to an onset envelope (the rise of the log
 * energy in 1 ms hops, half-wave rectified, above the track's median rise
 * + 3 robust deviations), the two envelopes are
 * cross-correlated by FFT over the allowed lags, and the peak is refined
 * to a fraction of a hop by a parabola. Confidence, as Argus reports one
 * for its audio sync: how much the peak stands out, 1 − (second highest
 * peak more than 50 ms away) / (highest peak), in [0, 1]; below ~0.3 the
 * offset should be checked by eye.
 *
 * Thread-safe: no state; the functions allocate their scratch.
 */
#ifndef ARMDYN_SYNC_H
#define ARMDYN_SYNC_H

#include <stddef.h>

#include "armdyn/image.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double offset_s;      /* s, d_s = t_A − t_B */
  double offset_frames; /* frames, d = offset_s × frame rate (sub-frame) */
  long offset_frames_rounded; /* nearest whole frame */
  double confidence;    /* [0, 1], see above */
  double correlation;   /* normalised cross-correlation of the envelopes at the peak */
} AdSyncResult;

typedef struct {
  double max_offset_s;  /* s, largest |d_s| searched (default 10) */
  double hop_s;         /* s, envelope hop (default 0.001) */
} AdSyncOptions;

AdSyncOptions ad_sync_default_options(void);

/* Offset from two mono audio tracks (samples in [-1, 1], any rates ≥
 * 1 kHz, e.g. the decoded audio of media.h) for videos at frame_rate_hz.
 * AD_ERR_BAD_INPUT for a track shorter than 0.1 s, a bad rate or a
 * non-finite sample (the message names the track and sample),
 * AD_ERR_DEGENERATE when a track is silent (no onset), AD_ERR_NOMEM. */
AdStatus ad_sync_audio(AdSyncResult *out, const float *a, size_t n_a, double rate_a_hz,
                       const float *b, size_t n_b, double rate_b_hz, double frame_rate_hz,
                       const AdSyncOptions *options, AdError *err);

/* Mean grey level of a frame (the brightness series of the flash method). */
double ad_sync_frame_brightness(const AdImage8 *img);

/* The flash in one per-frame brightness series (n ≥ 3 frames): the
 * sub-frame time (in frames, from 0) where the largest rise in brightness
 * crosses half its height, and a confidence in [0, 1] (how much that rise
 * stands out from the frame-to-frame noise and from the next largest
 * rise). AD_ERR_BAD_INPUT for n < 3 or a non-finite value (naming the
 * frame), AD_ERR_DEGENERATE when nothing rises. */
AdStatus ad_sync_flash_find(double *frame, double *confidence, const double *brightness,
                            size_t n, AdError *err);

/* Offset from the flash found in both series: d = frame_A − frame_B
 * (offset_s = d / frame_rate_hz), confidence the smaller of the two. */
AdStatus ad_sync_flash(AdSyncResult *out, const double *brightness_a, size_t n_a,
                       const double *brightness_b, size_t n_b, double frame_rate_hz,
                       AdError *err);

#ifdef __cplusplus
}
#endif
#endif
