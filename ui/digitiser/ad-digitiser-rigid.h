/* ad-digitiser-rigid.h — internal to the digitiser's tracking run
 * (ad-digitiser-track.c, -track-step.c): the position offered for review
 * at a stop, from the marker's rigid cluster and the other camera.
 *
 * Where a marker's ball is merged with a neighbour's or hidden in one
 * camera (the demo's hand: HA3 on HA1's or HA2's ball), the tracker's
 * position there is the merged blob's, 1.5–5 px off. The same marker is
 * often seen in the other camera at that frame, and its segment's other
 * markers in both: its 3D point then lies on the other camera's ray through
 * it, at the distances from those markers the trial's stored frames give
 * (a rigid segment). That point, projected into this camera, is what is
 * offered (ad-digitiser-rigid.c). */
#ifndef AD_DIGITISER_RIGID_H
#define AD_DIGITISER_RIGID_H

#include "ad-digitiser-track.h"

#include "armdyn/track.h"

G_BEGIN_DECLS

/* A point of marker m in camera c at trial frame f the offer may build on:
 * its stored point, else this frame's confident one (pts[c], NULL: none).
 * FALSE when neither. */
typedef gboolean (*AdDigKnownFunc)(const AdDigTrackJob *j, const AdTrackPoint *const pts[2], int c,
                                   int m, int f, double uv[2]);

/* The distances of the job's cluster mates (the median over the frames
 * where both are seen in both cameras): from its stored frames, then from
 * each frame the run tracks (ad_dig_rigid_add_frame). NULL without stereo
 * or clusters. */
typedef struct AdDigRigid AdDigRigid;
AdDigRigid *ad_dig_rigid_new(const AdDigTrackJob *j);
void ad_dig_rigid_free(AdDigRigid *r); /* NULL accepted */
/* The stored frames' mate distances (ad_dig_rigid_new) taught to tracker t
 * (ad_tracker_add_distance), so that a run that starts beside stored points
 * carries a marker through a blob it shares at once (NULL accepted). */
void ad_dig_rigid_teach(const AdDigRigid *r, AdTracker *t);

/* Frame f's pairs of markers known (known()) in both cameras (pts: both
 * cameras' points of the frame) added to the distances. */
void ad_dig_rigid_add_frame(AdDigRigid *r, const AdDigTrackJob *j,
                            const AdTrackPoint *const pts[2], AdDigKnownFunc known, int f);

/* The position of marker k in camera c at frame f from its cluster (see
 * above), starting from (and pulled weakly towards) the tracker's (u, v);
 * TRUE with (u, v) replaced when the other camera's point of k and at
 * least one cluster mate's 3D point fit within tolerance. */
gboolean ad_dig_rigid_offer(const AdDigRigid *r, const AdDigTrackJob *j,
                            const AdTrackPoint *const pts[2], AdDigKnownFunc known, int c, int k,
                            int f, double *u, double *v);

G_END_DECLS
#endif
