/* track.h — marker blobs on decoded video frames: detection near a
 * position ("snap to blob"), automatic tracking forwards or backwards from
 * seeded positions, and the epipolar help a second calibrated camera gives.
 *
 * Where it sits: between the video (media.h decodes frames into AdImage8
 * grey images; the tracker never reads files) and reconstruction
 * (reconstruct.h turns the tracks of ≥ 2 cameras into 3D markers). Used by
 * `armdyn-cli track` and by the GUI digitiser, which steps the tracker one
 * frame at a time in a worker thread.
 *
 * Pixels: origin at the top-left corner of the full-resolution frame,
 * u right, v down; pixel column i covers u ∈ [i, i + 1), so u = 0.5 is the
 * centre of the first column (the convention of image.h, dlt.h and the
 * virtual lab's renderer).
 *
 * Trust before coverage: a wrong confident position is worse than a gap.
 * Every reported position has a state: TRACKED (one clean blob where the
 * prediction expected it), UNCERTAIN (a position is given, but something
 * was wrong: two blobs in the gate, a blob shared by two markers, a
 * quality or size drop, a jump — the GUI shows it for review and the
 * filter is not updated from it), LOST (no position: occluded, outside the
 * image, or stopped; the tracker coasts on its prediction for a few frames
 * and re-acquires only a clean blob, the first frames after it UNCERTAIN;
 * a marker of a rigid cluster that stops is SEARCHING, and comes back by
 * itself once one blob has stayed at its cluster's prediction).
 *
 * Thread-safety: an AdTracker is one thread's state; blob detection and the
 * epipolar helpers keep no state and are thread-safe.
 */
#ifndef ARMDYN_TRACK_H
#define ARMDYN_TRACK_H

#include <stddef.h>

#include "armdyn/dlt.h"
#include "armdyn/image.h"
#include "armdyn/protocol.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- blob detection ------------------------------------------------------ */

typedef enum {
  AD_BLOB_BRIGHT = 0, /* bright on darker ground (retro-reflective markers, the default) */
  AD_BLOB_DARK        /* dark on lighter ground (black stickers) */
} AdBlobPolarity;

typedef struct {
  AdBlobPolarity polarity;
  double min_radius_px;   /* px, smallest marker radius accepted (default 1.0) */
  double max_radius_px;   /* px, largest (default 20) */
  double min_contrast;    /* grey levels between a blob's peak and its local
                             background (default 25) */
} AdBlobOptions;

/* Bright blobs of radius 1 … 20 px with at least 25 grey levels of contrast. */
AdBlobOptions ad_blob_default_options(void);

/* One detected blob. */
typedef struct {
  double u_px, v_px;  /* px, sub-pixel centre: centroid weighted by the
                         intensity above the local background */
  double radius_px;   /* px, radius of the flat disc with the same integrated contrast */
  double contrast;    /* grey levels, peak − local background (> 0 for both polarities) */
  double background;  /* grey level around the blob */
  double circularity; /* √(λmin/λmax) of the second moments, 1 for a disc */
  double quality;     /* [0, 1]: circularity, contrast and completeness
                         (not cut by the image border) combined; a clean
                         round marker is ≥ 0.8 */
} AdBlob;

/* All blobs whose centre lies within radius_px of (u, v) in img, best
 * first (by quality, then by distance to (u, v)). out: room for max_out
 * blobs (may be NULL when max_out is 0); *n_found (may be NULL) receives
 * how many there are (possibly more than max_out).
 * AD_ERR_BAD_INPUT for a non-finite or far-outside position, a radius not
 * in (0, 500] or bad options; AD_ERR_NOMEM. No blob is AD_OK, *n_found 0. */
AdStatus ad_blob_find(AdBlob *out, size_t max_out, size_t *n_found, const AdImage8 *img,
                      double u_px, double v_px, double radius_px, const AdBlobOptions *options,
                      AdError *err);

/* Snap to blob for a click: the blob nearest to (u, v) among those within
 * radius_px. *found = 1 and *out set when there is one, else *found = 0 and
 * *out untouched. Same statuses as ad_blob_find. */
AdStatus ad_blob_snap(AdBlob *out, int *found, const AdImage8 *img, double u_px, double v_px,
                      double radius_px, const AdBlobOptions *options, AdError *err);

/* One marker of a merged blob (ad_blob_fit_parts). */
typedef struct {
  double u_px, v_px; /* px, in: a guess of its centre (its prediction); out: fitted */
  double radius_px;  /* px, in: its known radius (the running radius of its blobs) */
  double amplitude;  /* grey levels, out: its fitted contrast */
} AdBlobPart;

/* Fits n_parts (1 … 3) blurred discs of the given radii, one per marker,
 * with a shared edge width on a sloping background, to the pixels around
 * them (the box of their guesses grown by the largest radius + 2.5 px),
 * so that markers merged into one blob get each its sub-pixel centre.
 * *quality (may be NULL): 1 − rms residual / smallest fitted amplitude, in
 * [0, 1] (a good fit of noisy markers ≥ 0.85). AD_ERR_BAD_INPUT for bad
 * parts or a box outside the image, AD_ERR_SINGULAR when the fit fails. */
AdStatus ad_blob_fit_parts(AdBlobPart *parts, size_t n_parts, double *quality,
                           const AdImage8 *img, AdBlobPolarity polarity, AdError *err);

/* ---- the tracker --------------------------------------------------------- */

typedef enum {
  AD_TRACK_LOST = 0,  /* no position this frame */
  AD_TRACK_TRACKED,   /* confident position */
  AD_TRACK_UNCERTAIN  /* a position to review */
} AdTrackState;

/* Why a frame is not TRACKED (bits of AdTrackPoint.flags), and seeds. */
enum {
  AD_TRACK_FLAG_SEED = 1 << 0,       /* the position is a seed (snapped when a blob was near) */
  AD_TRACK_FLAG_NO_BLOB = 1 << 1,    /* nothing in the search window (occluded, outside) */
  AD_TRACK_FLAG_AMBIGUOUS = 1 << 2,  /* another blob also fits the prediction */
  AD_TRACK_FLAG_SHARED = 1 << 3,     /* the blob is also the best one of another marker
                                        (markers crossing or merged) */
  AD_TRACK_FLAG_QUALITY = 1 << 4,    /* quality below min_quality, the blob's size or contrast
                                        changed (partly hidden), or another blob touches it */
  AD_TRACK_FLAG_JUMP = 1 << 5,       /* the blob is at the edge of the prediction's gate (after
                                        a gap: beyond half of it), or outside it */
  AD_TRACK_FLAG_EPIPOLAR = 1 << 6,   /* the blob is off the other camera's epipolar line */
  AD_TRACK_FLAG_REACQUIRED = 1 << 7, /* found again after lost frames: not yet trusted */
  AD_TRACK_FLAG_STOPPED = 1 << 8,    /* lost too long: needs a new seed */
  AD_TRACK_FLAG_RIGID = 1 << 9,      /* its cluster mates' prediction settled this frame's
                                        match (one unmistakable blob there), or carries the
                                        marker while it is unresolved (not stopped) */
  AD_TRACK_FLAG_SPLIT = 1 << 10,     /* the blob held several markers: this one's centre is
                                        its disc of a fit (ad_blob_fit_parts) */
  AD_TRACK_FLAG_SEARCHING = 1 << 11, /* lost too long, but its cluster mates are seen: it is
                                        no longer followed (LOST) and its predicted place is
                                        watched for it (see relock_frames) */
  AD_TRACK_FLAG_RELOCKED = 1 << 12,  /* TRACKED again after SEARCHING: one blob, no other
                                        marker's, of its size and contrast, stayed at its
                                        cluster's prediction with a steady offset for
                                        relock_frames frames (the frames before are gaps) */
  AD_TRACK_FLAG_CONFIRMED = 1 << 13, /* TRACKED by both cameras together (ad_tracker_pair_step):
                                        UNCERTAIN in this view (the flags above say why), but
                                        its ray meets the other camera's TRACKED position, its
                                        segment's learnt 3D distances hold and no other marker
                                        is near it */
  AD_TRACK_FLAG_CARRIED = 1 << 14    /* TRACKED by both cameras together (ad_tracker_pair_step):
                                        not placed by this view (a blob shared with another
                                        marker, searched for: the flags above say why), its
                                        position the image of its 3D point on the other
                                        camera's ray where its segment's learnt 3D distances
                                        all hold, on a blob here */
};

typedef enum {
  AD_TRACK_PREDICT_ACCELERATION = 0, /* Kalman filter on position, velocity, acceleration
                                        (white jerk; DLTdv8's autotrack model), the default */
  AD_TRACK_PREDICT_VELOCITY          /* Kalman filter on position, velocity (white acceleration) */
} AdTrackPredictor;

typedef struct {
  AdBlobOptions blob;
  AdTrackPredictor predictor;
  double process_noise_px;     /* px per frame³ (jerk) or per frame² (acceleration):
                                  how fast the motion may change (default 0.3, arm
                                  motions at 60 Hz filmed at 640 × 480) */
  double measurement_noise_px; /* px, standard deviation of a blob centre (default 0.3) */
  double gate_sigma;           /* a blob matches when its Mahalanobis distance to the
                                  prediction is below this (default 4) */
  double ambiguity_margin;     /* another explanation of the blobs (another blob for this
                                  marker, markers swapped) whose cost — Mahalanobis distance²
                                  + ln det of the innovation covariance, summed — is within
                                  this of the best makes the frame UNCERTAIN (default 6,
                                  a likelihood ratio of e³ ≈ 20) */
  double min_search_px;        /* px, smallest search radius around the prediction (default 6) */
  double max_search_px;        /* px, largest (default 60) */
  double seed_search_px;       /* px, radius in which a seed snaps to a blob (default 8) */
  double seed_velocity_px;     /* px per frame, prior standard deviation of a seed's
                                  velocity (default 3) */
  double min_quality;          /* blob quality below which a match is UNCERTAIN (default 0.5:
                                  the virtual lab's 1.3–2 px hand balls, smeared by motion,
                                  score 0.6–0.7 and are right) */
  double max_size_change;      /* ratio of a blob's radius to the marker's running radius
                                  outside [1/x, x] is UNCERTAIN (default 1.2), as is a blob
                                  touched by another (its centroid pulled) */
  int max_lost_frames;         /* frames without a confident match (coasting on the
                                  prediction) before the marker stops (default 8) */
  int max_blind_frames;        /* of those, frames with no blob at all (hidden) before it
                                  stops (default 3); with the other camera's prediction
                                  (stereo) neither limit applies */
  int reacquire_frames;        /* frames UNCERTAIN after a re-acquisition, i.e. a match
                                  after frames without one (default 2) */
  double epipolar_tolerance_px;/* px, largest distance of a match from the other camera's
                                  epipolar line (stereo only, default 3) */
  int relock_frames;           /* a marker of a rigid cluster that stops is SEARCHING, not
                                  STOPPED, and is TRACKED again once one blob has stayed at
                                  its cluster's prediction for this many frames (default 4;
                                  0: it stops for good, as a marker without a cluster does) */
} AdTrackerOptions;

/* Defaults, in pixels of a 640 × 480 frame. */
AdTrackerOptions ad_tracker_default_options(void);

/* The defaults scaled to a frame of width × height px (motion, search
 * radii and the largest marker grow with max(width / 640, height / 480);
 * smaller frames keep the VGA values). */
AdTrackerOptions ad_tracker_options_for_frame(int width_px, int height_px);

/* One marker in one frame. */
typedef struct {
  AdTrackState state;
  unsigned flags;     /* AD_TRACK_FLAG_* */
  double u_px, v_px;  /* px; NaN when LOST */
  double radius_px;   /* px, of the matched blob (NaN when LOST) */
  double quality;     /* [0, 1], the blob's quality (0 when LOST) */
  double predicted_u_px, predicted_v_px; /* px, where the prediction looked (NaN: none) */
} AdTrackPoint;

typedef struct AdTracker AdTracker;

/* A tracker for n_markers markers (1 … 4096), all unseeded (LOST). The
 * options are copied. NULL when out of memory or the options are bad
 * (ad_tracker_check_options tells why). Free with ad_tracker_free (NULL
 * accepted). */
AdTracker *ad_tracker_new(size_t n_markers, const AdTrackerOptions *options);
void ad_tracker_free(AdTracker *t);
AdStatus ad_tracker_check_options(const AdTrackerOptions *options, AdError *err);
size_t ad_tracker_n_markers(const AdTracker *t);

/* Two calibrated cameras: this tracker's frames come from camera `self`,
 * the other camera's positions of the same markers (ad_tracker_step's
 * other_uv) come from `other`. The prediction then uses the 3D point: the
 * previous frames' triangulated points extrapolated and put on the other
 * camera's current ray, projected into this camera (through its lens), and
 * a match must lie within epipolar_tolerance_px of the epipolar line.
 * Both cameras are copied; NULL, NULL turns stereo off. AD_ERR_SINGULAR /
 * AD_ERR_DEGENERATE when the cameras have no centre or share it. */
AdStatus ad_tracker_set_stereo(AdTracker *t, const AdDltCamera *self, const AdDltCamera *other,
                               AdError *err);

/* Rigid clusters: cluster[i] (n_markers values) ≥ 0 puts marker i on a
 * rigid body with the other markers of the same value (the technical
 * markers of one segment), -1 on none; NULL clears them. A marker the
 * blobs alone leave unresolved (merged with another marker, another blob
 * beside it, hidden) is then predicted from its mates matched cleanly in
 * the same frame: its offset from their mean, extrapolated from the last
 * frames where all were clean. That prediction settles the frame (TRACKED)
 * only when one unmistakable blob of the marker's size lies there;
 * otherwise the marker coasts on it and, as with stereo, does not stop.
 * AD_ERR_BAD_INPUT for a value below -1, AD_ERR_NOMEM. */
AdStatus ad_tracker_set_clusters(AdTracker *t, const int *cluster, AdError *err);

/* One 3D distance between cluster mates i and j measured elsewhere (m:
 * their points triangulated in a frame digitised before, by the caller's
 * calibration): counted with the distances the tracker learns itself from
 * frames where both are TRACKED in both views (the stereo re-acquisition,
 * the confirmation and the carry of ad_tracker_pair_step lean on them
 * once 10 are known). A tracking run that starts beside stored points
 * need not track 10 frames first. Call after ad_tracker_set_clusters (which
 * forgets them). AD_ERR_RANGE when i or j is no marker, AD_ERR_BAD_INPUT
 * when they are not mates or d_m is not a positive finite distance. */
AdStatus ad_tracker_add_distance(AdTracker *t, size_t i, size_t j, double d_m, AdError *err);

/* The rigid clusters of markers named names[0 … n_markers−1] under
 * protocol p, for ad_tracker_set_clusters: cluster[m] = 0, 1, 2 for the
 * upper arm, forearm and hand (a segment's technical markers, and the
 * static landmarks on its bone: ELL/ELM, WRR/WRU, MC2/MC5), -1 for any
 * other name (SHO, thorax, unknown). Returns how many got a cluster. */
int ad_track_clusters_for_names(const AdProtocol *p, const char *const *names, size_t n_markers,
                                int *cluster);

/* Seeds marker (0-based) at (u, v): that is its position in the next frame
 * given to ad_tracker_step (snapped to the nearest blob within
 * seed_search_px that it lies on — within the blob's radius + 1 px at
 * 640 × 480 —, else taken as given), with its motion unknown. A seed
 * replaces whatever the marker had (a correction, a restart after a stop).
 * AD_ERR_RANGE for a bad marker, AD_ERR_BAD_INPUT for a non-finite position. */
AdStatus ad_tracker_seed(AdTracker *t, size_t marker, double u_px, double v_px, AdError *err);

/* Forgets marker (LOST, unseeded). */
void ad_tracker_drop(AdTracker *t, size_t marker);

/* 1 when the marker is being followed: seeded, neither STOPPED nor SEARCHING
 * (a SEARCHING marker may come back by itself: ad_tracker_searching). */
int ad_tracker_active(const AdTracker *t, size_t marker);

/* 1 when the marker is SEARCHING: stopped, its cluster's prediction watched
 * for it (relock_frames). */
int ad_tracker_searching(const AdTracker *t, size_t marker);

/* Processes the next frame (forwards or backwards alike: the caller feeds
 * frames in the order it wants; the motion model is time-symmetric).
 * frame_index is only for messages. other_uv: NULL, or n_markers × 2 px of
 * the other camera in the same frame (NaN where it has none), used when
 * stereo is set. out: n_markers points. Takes ≈ 30 µs per marker at VGA
 * (bounded windows, no allocation): a GUI worker steps frame by frame and
 * checks its cancel flag between steps.
 * AD_ERR_BAD_INPUT when the image is empty or its size changed since the
 * first frame (message names frame_index). */
AdStatus ad_tracker_step(AdTracker *t, const AdImage8 *frame, long frame_index,
                         const double *other_uv, AdTrackPoint *out, AdError *err);

/* A whole run for callers without their own loop: frames from `from` to
 * `to` inclusive (backwards when to < from). get_frame gives frame f
 * (owned by the caller, valid until the next call); seeds (may be NULL)
 * fills marker seeds due at frame f by calling ad_tracker_seed; other
 * (may be NULL) fills other_uv for frame f and returns 1 when it did;
 * result receives each frame's points; cancelled (may be NULL) is asked
 * before every frame. A callback's non-AD_OK status stops the run and is
 * returned. AD_ERR_RANGE when the run was cancelled. */
typedef struct {
  AdStatus (*get_frame)(void *user, long frame, const AdImage8 **img, AdError *err);
  AdStatus (*seeds)(void *user, AdTracker *t, long frame, AdError *err);
  int (*other)(void *user, long frame, double *other_uv);
  AdStatus (*result)(void *user, long frame, const AdTrackPoint *points, AdError *err);
  int (*cancelled)(void *user);
  void *user;
} AdTrackerRun;

AdStatus ad_tracker_run(AdTracker *t, long from, long to, const AdTrackerRun *run, AdError *err);

/* The two calibrated cameras of a trial tracked together: each camera's
 * tracker gets the other camera's TRACKED positions of the same frame
 * (camera 0 and camera 1 each set up with ad_tracker_set_stereo, and
 * clusters for the 3D re-acquisition of a searching marker). The pair
 * borrows both trackers (free the pair first); NULL when they are not two
 * trackers of the same markers, or out of memory. */
typedef struct AdTrackerPair AdTrackerPair;
AdTrackerPair *ad_tracker_pair_new(AdTracker *camera0, AdTracker *camera1);
void ad_tracker_pair_free(AdTrackerPair *p);

/* One frame of both cameras (frame[c]: camera c's frame, NULL when its
 * video has none: the other is then stepped alone), as ad_tracker_step.
 * out[c]: n_markers points each. Each frame one camera is stepped twice
 * (once alone, then again from the same state with the other's positions),
 * so a pair step costs about three camera steps. */
AdStatus ad_tracker_pair_step(AdTrackerPair *p, const AdImage8 *const frame[2],
                              const long frame_index[2], AdTrackPoint *const out[2],
                              AdError *err);

/* "tracked", "uncertain", "lost" (the T.csv state column). */
const char *ad_track_state_name(AdTrackState state);
/* Inverse of ad_track_state_name; -1 for an unknown name. */
int ad_track_state_from_name(const char *name);

/* ---- epipolar help for drawing ------------------------------------------- */

/* The epipolar line in camera b's image of the pixel (ua, va) observed by
 * camera a, as the curve b's lens makes of it: up to max_points points
 * (uv: max_points × 2, observed px of b) spaced evenly along the line
 * across the image of width × height px (the part inside it, with half a
 * frame of margin). *n_points receives how many were written (0 when the
 * line misses the image). Errors of ad_dlt_epipolar_line; AD_ERR_BAD_INPUT
 * for max_points < 2, a size not positive, a non-finite pixel. */
AdStatus ad_epipolar_curve(double *uv, size_t max_points, size_t *n_points,
                           const AdDltCamera *a, const AdDltCamera *b, double ua_px, double va_px,
                           int width_px, int height_px, AdError *err);

/* Distance (px, ≥ 0) of b's observed pixel (u, v) from line, an epipolar
 * line of ad_dlt_epipolar_line (corrected pixel coordinates of b). */
double ad_epipolar_distance(const double line[3], const AdDltCamera *b, double u_px, double v_px);

#ifdef __cplusplus
}
#endif
#endif
