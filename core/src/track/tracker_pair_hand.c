/* tracker_pair_hand.c — the handedness of a segment's three markers,
 * learnt against references while they are seen in both views: step 4 of
 * the two views' joint search (tracker_pair_joint.c, its top comment).
 *
 * h = n̂·(R − X̄)/|R − X̄|, n = (X_2 − X_1) × (X_3 − X_1), X̄ their
 * centroid, against each reference R: camera 1's centre, camera 2's, a
 * neighbour's centroid (the previous segment's; the next one's for the
 * first segment; its markers all seen in both views), and the
 * segment's joint centres with the previous and the next segment
 * (tracker_joint_centre.c). A joint centre is a point fixed in the
 * segment's own frame, so h against it does not change however the
 * segment moves (against a camera's centre it may flip): it tells the
 * segment's balls found on their spheres about that centre from their
 * mirror image through a plane containing it, which keeps every distance.
 * A sign is learnt every frame the cluster is all seen in both views and
 * settled after ≥ 10 frames with never the other sign and |h| ≥ 0.2 (the
 * centre must lie off the plane of the segment's balls). */
#include <math.h>
#include <stdlib.h>

#include "stereo_help.h"
#include "tracker_internal.h"

#define CHIR_FRAMES 10.0

double ad_trk_handedness(AdVec3 X0, AdVec3 X1, AdVec3 X2, AdVec3 R)
{
  AdVec3 nrm = ad_v3_cross(ad_v3_sub(X1, X0), ad_v3_sub(X2, X0));
  AdVec3 c = ad_v3_scale(ad_v3_add(ad_v3_add(X0, X1), X2), 1.0 / 3.0), w = ad_v3_sub(R, c);
  double a = ad_v3_norm(nrm), b = ad_v3_norm(w);
  return a > 0 && b > 0 ? ad_v3_dot(nrm, w) / (a * b) : (double)NAN;
}

/* The centroid of cluster c's markers, all seen in both views (X_ok). */
static int centroid(const AdTracker *t, int c, AdVec3 *R)
{
  AdVec3 sum = {0, 0, 0};
  int n = 0;
  for (size_t j = 0; j < t->n; j++)
    if (t->m[j].cluster == c) {
      if (!t->m[j].X_ok)
        return 0;
      sum = ad_v3_add(sum, t->m[j].X_now);
      n++;
    }
  if (n == 0)
    return 0;
  *R = ad_v3_scale(sum, 1.0 / n);
  return 1;
}

/* The sign against reference r (R, NULL when not available this frame);
 * 0 while not settled. */
static double learn_sign(AdTracker *t0, const size_t *idx, int r, const AdVec3 *R)
{
  double *ch = &t0->chir[(AD_TRK_N_REF * idx[0] + (size_t)r) * 3];
  int all = R != NULL;
  for (int k = 0; k < 3 && all; k++)
    all = t0->m[idx[k]].X_ok;
  if (all) {
    double h =
        ad_trk_handedness(t0->m[idx[0]].X_now, t0->m[idx[1]].X_now, t0->m[idx[2]].X_now, *R);
    if (isfinite(h)) {
      ch[h > 0 ? 0 : 1] += 1.0;
      ch[2] = fmin(ch[2], fabs(h));
    }
  }
  if (R && ch[0] >= CHIR_FRAMES && ch[1] == 0 && ch[2] >= 0.2)
    return 1.0;
  if (R && ch[1] >= CHIR_FRAMES && ch[0] == 0 && ch[2] >= 0.2)
    return -1.0;
  return 0.0;
}

int ad_trk_pair_hand(AdTracker *t0, int c, const size_t idx[3], AdVec3 R[AD_TRK_N_REF],
                     double sign[AD_TRK_N_REF])
{
  if (!t0->chir) {
    t0->chir = malloc(AD_TRK_N_REF * 3 * t0->n * sizeof *t0->chir);
    if (!t0->chir)
      return 0;
    for (size_t i = 0; i < AD_TRK_N_REF * t0->n; i++)
      t0->chir[3 * i] = t0->chir[3 * i + 1] = 0.0, t0->chir[3 * i + 2] = INFINITY;
  }
  double rad[3], tol[3];
  for (int r = 0; r < AD_TRK_N_REF; r++)
    R[r] = (AdVec3){0, 0, 0};
  int ref[AD_TRK_N_REF] = {ad_dlt_camera_centre(&t0->self, &R[0]) == AD_OK,
                           ad_dlt_camera_centre(&t0->other, &R[1]) == AD_OK,
                           centroid(t0, c > 0 ? c - 1 : c + 1, &R[2]),
                           ad_trk_joint_centre(t0, c, 0, &R[3], rad, tol),
                           ad_trk_joint_centre(t0, c, 1, &R[4], rad, tol)};
  int settled = 0;
  for (int r = 0; r < AD_TRK_N_REF; r++) {
    sign[r] = learn_sign(t0, idx, r, ref[r] ? &R[r] : NULL);
    settled += sign[r] != 0.0;
  }
  return settled;
}
