/* vlab_render.h — rendered grey-level frames of the virtual lab: the
 * calibration cube (edges and control-point markers) and marker blobs, as
 * a camera of vlab_cameras.h sees them through its lens. For tracking
 * tests (blob centres are known to sub-pixel accuracy) and demo videos.
 * Drawing adds to an existing image (draw the background first). */
#ifndef ARMDYN_VLAB_RENDER_H
#define ARMDYN_VLAB_RENDER_H

#include <stddef.h>

#include "armdyn/image.h"
#include "armdyn/vec.h"
#include "armdyn/vlab_cameras.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Grey levels of the default scene. */
#define AD_VLAB_BACKGROUND 40
#define AD_VLAB_EDGE 140
#define AD_VLAB_MARKER 250

/* A disc of radius_px centred at (u, v) px, blended towards `level` by the
 * fraction of each pixel it covers (anti-aliased edge, so the intensity
 * centroid is the centre to a few hundredths of a pixel). */
void ad_vlab_draw_disc(AdImage8 *img, double u, double v, double radius_px, unsigned char level);

/* The cube of side side_m seen by cam: its 12 edges as lines (curved by the
 * lens) and its AD_VLAB_CUBE_POINTS control points as spherical markers of
 * marker_radius_m (their image radius follows their depth). */
void ad_vlab_render_cube(AdImage8 *img, const AdVlabCamera *cam, double side_m,
                         double marker_radius_m);

/* n markers (m, ground; NaN skipped) as blobs of marker_radius_m. Returns
 * the number drawn (in front of the camera and in the image). */
size_t ad_vlab_render_markers(AdImage8 *img, const AdVlabCamera *cam, const AdVec3 *X, size_t n,
                              double marker_radius_m);

#ifdef __cplusplus
}
#endif
#endif
