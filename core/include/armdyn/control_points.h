/* control_points.h — pairing a camera's clicked view with the cube's
 * control points by id, before ad_dlt_calibrate().
 *
 * Where it sits: between reading the cube and view tables (points_io.h)
 * and the DLT (dlt.h). A view point whose id is not in the cube is an
 * error naming the view file and line (a mis-typed or mis-ordered click
 * must not be calibrated silently); ids the technician excluded are
 * skipped. Thread-safe. */
#ifndef ARMDYN_CONTROL_POINTS_H
#define ARMDYN_CONTROL_POINTS_H

#include <stddef.h>

#include "armdyn/points_io.h"
#include "armdyn/status.h"
#include "armdyn/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* For each view point not excluded, in view order: X (m, lab frame) from
 * the cube, uv (px) from the view, cube_index its row in the cube (may be
 * NULL). Buffers hold view->n entries (uv: 2 per point). *n receives the
 * number of pairs. exclude: n_exclude ids (NULL if none), each of which
 * must be a cube id. Statuses: AD_ERR_BAD_INPUT (a view id not in the cube,
 * an excluded id not in the cube, wrong table dimensions). */
AdStatus ad_control_match(AdVec3 *X, double *uv, size_t *cube_index, size_t *n,
                          const AdPointTable *cube, const AdPointTable *view,
                          const char *const *exclude, size_t n_exclude, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
