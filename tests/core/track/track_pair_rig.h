/* track_pair_rig.h — the two cameras of the pair tests and their
 * trackers (test_tracker_carry.c, test_tracker_doubt.c,
 * test_tracker_lone.c).
 *
 * Two virtual cameras 90° apart, 2 m from the lab's origin at height z
 * (camera 1 on −Y looking along +Y, camera 2 on +X looking along −X; Z
 * up), w × h px, focal length f px; their DLTs (refit: moved to another
 * lab frame, NULL: as they are); one tracker each with the default
 * options, the markers' clusters and the other camera's DLT; the pair.
 * No AD_CHECK here (tests/ad_test.h counts per unit): 0 on failure, the
 * caller checks; tp_rig_close frees what was made. */
#ifndef ARMDYN_TESTS_TRACK_PAIR_RIG_H
#define ARMDYN_TESTS_TRACK_PAIR_RIG_H

#include "armdyn/track.h"
#include "armdyn/vlab_cameras.h"

typedef struct {
  AdTracker *t[2];
  AdTrackerPair *pair;
} TpRig;

static void tp_rig_close(TpRig *r)
{
  ad_tracker_pair_free(r->pair);
  for (int k = 0; k < 2; k++)
    ad_tracker_free(r->t[k]);
  *r = (TpRig){0};
}

static int tp_rig_open(TpRig *r, AdVlabCamera cam[2], AdDltCamera dlt[2], int w, int h,
                       double f_px, double z, size_t n, const int *cluster,
                       void (*refit)(AdDltCamera *))
{
  *r = (TpRig){0};
  const AdVec3 eye[2] = {{0, -2, z}, {2, 0, z}};
  AdTrackerOptions o = ad_tracker_default_options();
  for (int k = 0; k < 2; k++) {
    if (ad_vlab_camera_look_at(&cam[k], w, h, f_px, f_px, eye[k], (AdVec3){0, 0, z},
                               (AdVec3){0, 0, 1}) != AD_OK ||
        ad_vlab_camera_dlt(&cam[k], &dlt[k]) != AD_OK)
      return 0;
    if (refit)
      refit(&dlt[k]);
    if (!(r->t[k] = ad_tracker_new(n, &o)) ||
        ad_tracker_set_clusters(r->t[k], cluster, NULL) != AD_OK)
      return tp_rig_close(r), 0;
  }
  for (int k = 0; k < 2; k++)
    if (ad_tracker_set_stereo(r->t[k], &dlt[k], &dlt[1 - k], NULL) != AD_OK)
      return tp_rig_close(r), 0;
  if (!(r->pair = ad_tracker_pair_new(r->t[0], r->t[1])))
    return tp_rig_close(r), 0;
  return 1;
}

#endif
