# core/src/track: marker blobs, the tracker, epipolar help, camera sync
# (plain C on decoded frames; never links libav).
core_sources += files(
  'blob.c',
  'blob_find.c',
  'blob_fit.c',
  'tracker.c',
  'tracker_match.c',
  'tracker_merge.c',
  'tracker_outcome.c',
  'tracker_reacquire.c',
  'tracker_rigid.c',
  'tracker_run.c',
  'tracker_stereo_rigid.c',
  'tracker_stereo_joint.c',
  'tracker_pair.c',
  'tracker_pair_joint.c',
  'tracker_confirm.c',
  'tracker_next3d.c',
  'track_clusters.c',
  'epipolar.c',
  'sync_audio.c',
  'sync_flash.c',
)
