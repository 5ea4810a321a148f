/* ad-digitiser-track.h — track forward / backward for the digitiser: the
 * core tracker (track.h) stepped frame by frame over both cameras' videos
 * in a worker thread (GTask), cancellable between frames.
 *
 * Where it sits: started by the Digitiser screen with the positions the
 * markers have in the current frame (the seeds) and a snapshot of which
 * cells already hold a point (taken on the main thread: the run never
 * reads the model). Results come back to the MAIN thread in
 * chunks (every AD_DIG_TRACK_CHUNK frames, and at the end): the screen
 * saves each chunk in one transaction (ad_digitiser_model_apply) before it
 * shows it, so a chunk shown is a chunk stored.
 *
 * Trust before coverage: frames the tracker is sure of are saved as
 * tracked; a frame it is not sure of (UNCERTAIN) gets a cell to review
 * (shown, not stored). Where the marker may have taken the wrong blob (two
 * blobs in the gate, a blob shared with another marker, a jump) it stops
 * there; found again after a gap, or partly hidden, it goes on. Frames
 * with no clean blob (LOST) stay gaps while the tracker coasts; when it
 * gives up (STOPPED) the marker stops with its predicted position to
 * review. A marker the tracker put on another marker's stored point (the
 * ball that marker was found on) stops there too, its position to review
 * being its last one moved as that marker's point moved (it rides the
 * ball it is merged with or hidden by). Without stereo (one camera
 * alone), a tracked point within 1 px of another marker's stored one is to
 * review and stops too (ad-digitiser-track-step.c); one within the two
 * balls' radii of another marker's point of the frame the tracker itself
 * makes UNCERTAIN, SHARED (core/src/track/tracker_alone.c). A marker also stops before a frame
 * that already holds a stored point (manual, tracked, accepted, occluded):
 * a run fills up to what is there and never replaces it. The run ends when every
 * marker has stopped, at the end of the trial, or on Cancel.
 *
 * With both cameras calibrated and clusters, a position to review is the
 * marker's 3D point from the other camera's point of it and its segment's
 * markers, projected (ad-digitiser-rigid.h), refined on a blob it shares
 * with a neighbour or snapped onto its own clean ball (ad-digitiser-
 * parts.h); a marker going on from an unsure frame stops there when that
 * position is more than 2.5 px from the tracker's (it is on another ball).
 * job->offers FALSE (ARMDYN_DIG_OFFER=0) leaves the tracker's positions.
 */
#ifndef AD_DIGITISER_TRACK_H
#define AD_DIGITISER_TRACK_H

#include "ad-digitiser-model.h"

#include "armdyn/dlt.h"

#include <gio/gio.h>

G_BEGIN_DECLS

#define AD_DIG_TRACK_CHUNK 30 /* frames per saved chunk */

/* A position offered for review (a tracking stop, or a frame shown for
 * review as the marker goes on), as the run made it: for benchmarks and
 * tests (AdDigTrackJob's offer_func, called in the run's thread). */
typedef struct {
  int camera, marker, frame;  /* 0-based */
  int state;                  /* the tracker's AdTrackState of the frame */
  unsigned flags;             /* its AD_TRACK_FLAG_* (why it is uncertain or stopped) */
  int on_marker;              /* the marker whose stored point it lay on (it stops), −1: none */
  gboolean stopped;           /* the marker stopped there */
  double tracker_uv[2];       /* px, the tracker's position (NaN when lost) */
  double offered_uv[2];       /* px, the position offered */
  const char *how;            /* "tracker", "prediction", "riding", "cluster", "fitted",
                                 "cluster, fitted", "cluster, snapped"
                                 (ad-digitiser-track-step.c) */
} AdDigOffer;
typedef void (*AdDigOfferFunc)(const AdDigOffer *offer, gpointer user);

typedef struct {
  char *video_path[2];    /* the trial's video of each camera */
  int sync_offset[2];     /* video frame showing trial frame 0 */
  int n_frames;           /* trial frames */
  int n_markers;
  int from;               /* trial frame of the seeds */
  int direction;          /* +1 forward, −1 backward */
  double *seed_uv;        /* 2 cameras × n_markers × 2 px; NaN: not tracked */
  guint8 *state;          /* 2 × n_markers × n_frames AdDigState snapshot */
  float *stored_uv;       /* 2 × n_markers × n_frames × 2 px of the stored cells (NaN: none) */
  gboolean stereo;        /* both cameras calibrated: cams holds them */
  AdDltCamera cams[2];
  int *cluster;           /* n_markers rigid clusters (ad_tracker_set_clusters), NULL: none */
  gboolean pair;          /* with stereo, both cameras stepped together (ad_tracker_pair_step) */
  gboolean offers;        /* offer the cluster's / fitted position (ARMDYN_DIG_OFFER=0: off) */
  AdDigOfferFunc offer_func; /* NULL, or told of every position offered */
  gpointer offer_user;
  struct AdDigRigid *rigid; /* during a run: its cluster distances (ad-digitiser-rigid.h) */
} AdDigTrackJob;

/* Called on the main thread with one chunk (edits owned by the caller of
 * the callback, valid during the call) and the last trial frame the run
 * has reached. Returns FALSE to stop the run (the store refused). */
typedef gboolean (*AdDigTrackChunkFunc)(const AdDigEdit *edits, gsize n, int reached,
                                        gpointer user);

/* A job from the model's current contents: seeds are the positions (any
 * state with a position) of the markers in frame `from`, for the markers
 * in `which` (n_markers booleans, NULL: all). */
AdDigTrackJob *ad_dig_track_job_new(const AdDigitiserModel *m, const char *const video_path[2],
                                    const int sync_offset[2], int from, int direction,
                                    const gboolean *which);
void ad_dig_track_job_free(AdDigTrackJob *job); /* NULL accepted */
/* The two calibrated cameras (NULL: none): the trackers then use the
 * stereo prediction and the epipolar check (track.h). With job->pair (set
 * by ad_dig_track_job_new from ARMDYN_DIG_PAIR, read once) both cameras
 * are stepped together (ad_tracker_pair_step, as `armdyn-cli track` with
 * two videos: each camera helped by the other's positions of the same
 * instant, the joint searches of a segment lost in one view or in both);
 * otherwise one after the other, the camera stepped second in a frame
 * getting the first one's confident positions (which one goes first
 * alternates frame by frame). */
void ad_dig_track_job_set_cameras(AdDigTrackJob *job, const AdDltCamera cams[2]);
/* The markers' names (n_markers labels, "UA1"…): markers of one segment
 * of `protocol` (the trial's; NULL: the default protocol, as `armdyn-cli
 * track`) are tracked as a rigid cluster, its extra markers too (UA4 of a
 * 4-marker cluster; ad_track_clusters_for_names). NULL labels: no clusters. */
void ad_dig_track_job_set_markers(AdDigTrackJob *job, const char *const *labels,
                                  const AdProtocol *protocol);
/* Markers seeded in at least one camera. */
int ad_dig_track_job_n_seeded(const AdDigTrackJob *job);

/* Runs `job` (ownership taken) in a worker; chunk() on the main thread;
 * `done` when it ended (g_task_propagate_int gives the last frame reached,
 * or −1 with error: G_IO_ERROR_CANCELLED on Cancel). */
void ad_dig_track_run_async(AdDigTrackJob *job, AdDigTrackChunkFunc chunk, gpointer user,
                            GCancellable *cancellable, GAsyncReadyCallback done,
                            gpointer done_user);

/* The same in the caller's thread (tests, benchmarks): chunk() is called
 * directly. Returns the last frame reached, or −1 with error. */
int ad_dig_track_run_sync(AdDigTrackJob *job, AdDigTrackChunkFunc chunk, gpointer user,
                          GCancellable *cancellable, GError **error);

G_END_DECLS

#endif
