/* tracker_next3d.c — where a searching marker is, from the next segment
 * seen in both views (the re-acquisition's prediction, tracker_reacquire.c).
 *
 * Where it sits: ad_tracker_step calls ad_trk_next3d_record after the
 * frame's 3D points (ad_trk_stereo_now); ad_trk_reacquire asks
 * ad_trk_next3d_predict for a SEARCHING marker none of whose own
 * segment's markers is TRACKED here, before it falls back on the next
 * segment's 2D offset (ad_trk_rigid_predict).
 *
 * Why: measured on the virtual lab's lift, camera 2 lost the hand in the
 * fast part and then searched for it for the last 85 frames (forwards; 90
 * backwards) while the hand was still, its three balls 9.5 px apart and
 * the forearm TRACKED in both views: the forearm's 2D offset and turn
 * predicted the hand 57–82 px off (the lift turns the forearm out of the
 * image plane; a 2D similarity of its three balls does not carry that
 * to a point beyond them), so no blob was ever near the prediction.
 *
 * The prediction: while marker i (3D point X_i) and the first three
 * markers Y_1..3 of the next segment (cluster c ± 1) are all TRACKED here
 * and seen by the other camera, X_i is kept in that segment's own frame
 *     e_1 = (Y_2 − Y_1)/|·|,  e_3 = e_1 × (Y_3 − Y_1)/|·|,  e_2 = e_3 × e_1,
 *     a_k = e_k · (X_i − Y_1);
 * later, with Y_1..3 seen in both views again, X̂_i = Y_1 + Σ a_k e_k is
 * projected into this camera (ad_dlt_project). It holds while the joint
 * between the two segments has not turned since, so it is used only when
 * (a_k) stayed within 3 % of |X_i − Y_1| over the last 10 frames in a row
 * they were seen (a joint held still; measured: without that condition
 * the tests' reach, whose elbow bends, lost the forearm covered in both
 * views for good, 67 → 0 %); where the joint turned after, the
 * prediction is off and the re-lock's own rules (one clean blob within
 * 3 px × scale, its size and contrast, on the other camera's epipolar
 * line, still for relock_frames frames) find nothing: a gap, not a wrong
 * position. A frame whose three points are nearly in line (|e_3| before
 * normalising < 0.2 of |Y_2 − Y_1| |Y_3 − Y_1|) is not used. */
#include <math.h>

#include "armdyn/dlt.h"
#include "tracker_internal.h"

#define N3_SPREAD_PX 1.0 /* the prediction's spread ± (× scale): the gate 2 px */
#define N3_STILL 0.03    /* of its distance from the segment's first marker */
#define N3_FRAMES 10     /* frames in a row it stayed put against the segment */

void ad_trk_next3d_record(AdTracker *t)
{
  if (!t->stereo || !t->clusters)
    return;
  for (size_t i = 0; i < t->n; i++) {
    Marker *m = &t->m[i];
    if (!m->X_ok || m->cluster < 0)
      continue;
    for (int s = 0; s < 2; s++) {
      AdVec3 o, e[3];
      if (!ad_trk_segment_frame(t, m->cluster + (s ? 1 : -1), &o, e))
        continue;
      AdVec3 d = ad_v3_sub(m->X_now, o);
      double *a = m->n3_anchor[s], *r = m->n3_rel[s];
      for (int k = 0; k < 3; k++)
        r[k] = ad_v3_dot(e[k], d);
      /* Still against that segment (the joint between them has not
       * turned) within N3_STILL of its distance from Y_1. */
      double moved = sqrt((r[0] - a[0]) * (r[0] - a[0]) + (r[1] - a[1]) * (r[1] - a[1]) +
                          (r[2] - a[2]) * (r[2] - a[2]));
      if (m->n3_run[s] > 0 && moved <= N3_STILL * ad_v3_norm(d)) {
        m->n3_run[s]++;
      } else {
        m->n3_run[s] = 1;
        for (int k = 0; k < 3; k++)
          a[k] = r[k];
      }
      m->n3_ok[s] = 1;
    }
  }
}

int ad_trk_next3d_predict(const AdTracker *t, size_t i, double *u, double *v, double *s)
{
  const Marker *m = &t->m[i];
  if (!t->stereo || !t->clusters || m->cluster < 0)
    return 0;
  for (int side = 0; side < 2; side++) {
    AdVec3 o, e[3];
    if (!m->n3_ok[side] || m->n3_run[side] < N3_FRAMES ||
        !ad_trk_segment_frame(t, m->cluster + (side ? 1 : -1), &o, e))
      continue;
    AdVec3 X = o;
    for (int k = 0; k < 3; k++)
      X = ad_v3_add(X, ad_v3_scale(e[k], m->n3_rel[side][k]));
    if (ad_dlt_project(&t->self, X, u, v) != 0 || !isfinite(*u) || !isfinite(*v))
      continue;
    *s = N3_SPREAD_PX * t->scale;
    return 1;
  }
  return 0;
}
