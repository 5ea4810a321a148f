/* ad-digitiser-geometry.h — the digitiser's helpers from the two
 * calibrated cameras and the neighbouring frames: the session's cameras as
 * DLT cameras, the live 3D residual of a marker (the gap between the two
 * cameras' rays, mm), and the predicted position of a marker in a frame.
 *
 * Where it sits: called by the Digitiser screen for every frame shown;
 * pure functions on plain data (no state), any thread.
 */
#ifndef AD_DIGITISER_GEOMETRY_H
#define AD_DIGITISER_GEOMETRY_H

#include "ad-digitiser-model.h"

#include "armdyn/dlt.h"
#include "armdyn/image.h"

G_BEGIN_DECLS

/* The latest calibration of the two cameras (camera_id[2]) into cams[2]
 * (L1..L11 and L12..L16). FALSE when either is not calibrated (error set
 * when the store failed otherwise; NOT_FOUND is no error then). */
gboolean ad_dig_load_cameras(AdDb *db, const gint64 camera_id[2], AdDltCamera cams[2],
                             GError **error);

/* The 3D residual of one marker seen at uv[0..1] by camera 0 and uv[2..3]
 * by camera 1 (observed px): the shortest distance between the two rays
 * through the lens-corrected pixels, mm (REFERENCE §1's DLT equations:
 * each pixel gives two planes, their intersection is the ray). A click on
 * the wrong marker in one view gives centimetres. NaN for a non-finite
 * pixel, parallel rays or a camera without a centre. */
double ad_dig_ray_gap_mm(const AdDltCamera cams[2], const double uv[4]);

/* How a 3D residual is shown: 0 plain (≤ 5 mm, the calibration's
 * "acceptable" limit, or unknown), 1 worth a look (⚠, ≤ 10 mm), 2 a
 * mismatched click (✕, over 10 mm). */
int ad_dig_residual_level(double gap_mm);

/* Where marker k is expected in frame f of camera c, from the frames
 * before it (direction +1) or after it (−1): constant velocity from the
 * two previous positions, or the previous position alone. FALSE when
 * frame f − direction has no position. */
gboolean ad_dig_predict(const AdDigitiserModel *m, int camera, int marker, int frame,
                        int direction, double *u_px, double *v_px);

/* A click's snap: (u, v) moved onto the centre of a clean ball (quality ≥
 * AD_DIG_SNAP_MIN_QUALITY) of `grey` that the click lies on — the blob
 * nearest to it among those whose centre is within their radius +
 * slack_px of it (slack: the click's own error, a screen pixel or two) —
 * unless another marker's point of that view and frame lies on the same
 * blob (taken_uv: n_taken (u, v) pairs, NaN skipped; within its radius +
 * 1 px): that ball is the other marker's, or two markers merged, and the
 * click stays where it was put. TRUE when it moved. The screen's click and
 * bench-digitiser's noisy technician use it. (It once took the nearest
 * blob within 12 screen px: a click 1–2 px off a merged or dim marker went
 * onto a neighbour's ball, up to 7.4 px away — 10 of 67 clicks of the
 * noisy technician on the demo's dynamic trial.) */
/* The other markers' points in frame f of camera c: every marker but k
 * with a stored position there (placed, tracked, accepted; a position to
 * review is not one). *n_taken pairs; g_free it. */
double *ad_dig_taken_points(const AdDigitiserModel *m, int c, int k, int f, int *n_taken);
#define AD_DIG_SNAP_MIN_QUALITY 0.5
gboolean ad_dig_snap_blob(const AdImage8 *grey, double slack_px, const double *taken_uv,
                          int n_taken, double *u_px, double *v_px);

G_END_DECLS

#endif
