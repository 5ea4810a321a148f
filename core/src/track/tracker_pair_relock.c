/* tracker_pair_relock.c — step 5 of the two views' joint search
 * (tracker_pair_joint.c): a marker placed by the search is re-locked
 * after relock_frames steady frames in a row (track.h:
 * AD_TRACK_FLAG_RELOCKED).
 *
 * Where it sits: ad_trk_pair_joint calls it for each marker of the one
 * assignment found, in each view where the marker is not TRACKED. Split
 * out of tracker_pair_joint.c (the search) so that each file keeps one
 * responsibility. */
#include <math.h>

#include "tracker_internal.h"

/* Step 5 for marker i of camera t on blob b (the partner's blob ob): its
 * offset from the prediction may change by 1.5 px × scale a frame (the
 * blob moves with the segment, not a still spot the prediction passes).
 * Placed on its sphere (ref: C's image here), the segment turns about C:
 * the offset from ref may change by 12 px × scale a frame, and that
 * change by 1.5 px × scale (the blob keeps its pace about the joint). */
int ad_trk_pair_relock(AdTracker *t, size_t i, const AdBlob *b, const AdBlob *ob,
                       const double *ref, AdTrackPoint *p)
{
  Marker *m = &t->m[i];
  int sph = ref != NULL;
  double qu = sph ? ref[0] : m->dormant ? m->qu : m->cu;
  double qv = sph ? ref[1] : m->dormant ? m->qv : m->cv;
  double du = b->u_px - qu, dv = b->v_px - qv, s = t->scale;
  int cont = m->pj_run > 0 && m->pj_step == t->step - 1 && m->pj_sphere == sph;
  double vu = cont ? du - m->pj_du : 0.0, vv = cont ? dv - m->pj_dv : 0.0;
  int steady = cont && (sph ? hypot(vu, vv) <= 12.0 * s &&
                                  (m->pj_run == 1 ||
                                   hypot(vu - m->pj_vu, vv - m->pj_vv) <= 1.5 * s)
                            : hypot(vu, vv) <= 1.5 * s);
  m->pj_run = steady ? m->pj_run + 1 : 1;
  m->pj_sphere = sph;
  m->pj_vu = vu, m->pj_vv = vv;
  if (m->pj_run >= t->o.relock_frames && m->pj_run > 1) {
    double ouv[2] = {ob->u_px, ob->v_px};
    m->relock_u = m->pj_u, m->relock_v = m->pj_v;
    ad_trk_relock(t, i, b, ouv, p);
    m->pj_run = 0;
    return 1;
  }
  m->pj_step = t->step;
  m->pj_u = b->u_px, m->pj_v = b->v_px;
  m->pj_du = du, m->pj_dv = dv;
  return 0;
}
