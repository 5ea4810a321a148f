/* workspace.h — where the hand went: the convex hull of the hand path
 * (Qhull, reentrant libqhull_r), its volume and area, the reach from the
 * shoulder by direction, the projections on the anatomical planes, and a
 * reach envelope assembled from several trials of a session.
 *
 * Pipeline position: metrics (after the analysis), beside metrics.h; the
 * car-control check (controls.h) asks the hull how far a control is.
 *
 * Frame: every position here is RELATIVE TO THE SHOULDER CENTRE with the
 * lab's axes (DESIGN §3: X anterior, Y = Z × X to the subject's left, Z
 * up), m. A left arm's hand path is in the lab (not mirrored), so a point
 * lateral to a left shoulder has Y > 0. Each trial brings its own
 * shoulder, so trials of a session with different static trials combine.
 * Planes (2D coordinates (u, v)): sagittal (X, Z), frontal (Y, Z),
 * transverse (X, Y).
 *
 * Reach by direction: the 26 directions of the 3×3×3 grid around the
 * shoulder (each component −1, 0 or +1, not all 0, normalised); a hand
 * point counts for the direction its unit vector from the shoulder is
 * closest to (largest cosine); the reach in a direction is the largest
 * distance |p − shoulder| among its points (NaN when none).
 *
 * Threads: AdHull is immutable after it is built; Qhull runs in its own
 * qhT context per call, so builds may run in parallel. Qhull's messages go
 * into err, never to a stream.
 */
#ifndef ARMDYN_WORKSPACE_H
#define ARMDYN_WORKSPACE_H

#include <stddef.h>

#include "armdyn/status.h"
#include "armdyn/vec.h"

#define AD_WS_N_DIRECTIONS 26
#define AD_WS_MAX_POLYGON 256 /* vertices kept of a plane's hull outline */

enum { AD_PLANE_SAGITTAL = 0, AD_PLANE_FRONTAL, AD_PLANE_TRANSVERSE, AD_N_PLANES };

/* A convex hull in 3D, triangulated (Qhull's Qt). Owned by the caller:
 * ad_hull_build → ad_hull_free. */
typedef struct {
  size_t n_vertices;
  AdVec3 *vertex;      /* n_vertices, m (the frame of the input points) */
  size_t n_facets;
  int (*facet)[3];     /* n_facets triangles, indices into vertex, counter-clockwise seen
                          from outside */
  AdVec3 *normal;      /* n_facets outward unit normals */
  double *offset;      /* n_facets: normal · x + offset = 0 on the facet plane (m) */
  double volume_m3;    /* m³ */
  double area_m2;      /* m² */
  AdVec3 centroid;     /* m, mean of the vertices */
} AdHull;

/* Hull of the points pts[i] with valid[i] (NULL = all) and finite
 * coordinates. AD_ERR_DEGENERATE (err says why: fewer than 4 points, all
 * on a plane or a line) — the caller may report a zero volume;
 * AD_ERR_NOMEM. */
AdStatus ad_hull_build(AdHull **out, const AdVec3 *pts, const unsigned char *valid, size_t n,
                       AdError *err);
void ad_hull_free(AdHull *h); /* NULL accepted */

/* Signed depth of p in the hull, m: > 0 inside (distance to the nearest
 * facet plane), < 0 outside (minus the Euclidean distance to the hull's
 * surface, closest point on a facet, edge or vertex), 0 on it. */
double ad_hull_margin(const AdHull *h, AdVec3 p);

/* 2D hull of n points xy[2 i], xy[2 i + 1] (Andrew's monotone chain; NaN
 * points skipped): writes up to cap vertices counter-clockwise to poly
 * (2 doubles each), returns their number (a longer outline is cut at cap;
 * *area always the full hull's). scratch: caller's 4 n + 4 doubles. */
size_t ad_hull2d(double *poly, size_t cap, double *area, const double *xy, size_t n,
                 double *scratch);

/* One trial's contribution: its hand path (lab, m) and shoulder (lab, m). */
typedef struct {
  const AdVec3 *hand;          /* n */
  const unsigned char *valid;  /* n, NULL = all */
  size_t n;
  AdVec3 shoulder;
} AdWorkspaceTrial;

typedef struct {
  double xy_min[2], xy_max[2];        /* m, extent of the points in (u, v) */
  double area_m2;                     /* m², area of the projected hull */
  size_t n_polygon;                   /* vertices of its outline */
  double polygon[AD_WS_MAX_POLYGON][2]; /* m, counter-clockwise in (u, v) */
} AdPlaneProjection;

typedef struct {
  size_t n_points;                    /* points used (valid, finite) */
  double volume_m3;                   /* m³, 0 when the hull is degenerate */
  double area_m2;                     /* m², 0 likewise */
  double reach_max_m;                 /* m, largest |p − shoulder| */
  AdVec3 reach_max_point;             /* m, shoulder-relative */
  AdVec3 direction[AD_WS_N_DIRECTIONS]; /* unit vectors (lab axes) */
  double reach_m[AD_WS_N_DIRECTIONS]; /* m, NaN where no point lies */
  AdVec3 min, max;                    /* m, shoulder-relative bounding box */
  AdPlaneProjection plane[AD_N_PLANES];
} AdWorkspaceMetrics;

/* Workspace of one or several trials (a reach envelope), points relative
 * to each trial's shoulder. hull_out (may be NULL) receives the 3D hull
 * in shoulder-relative coordinates (ad_hull_free), NULL when degenerate.
 * AD_ERR_BAD_INPUT when no trial has a usable point; AD_ERR_NOMEM.
 * A degenerate hull is NOT an error here: volume and area are 0, the
 * other figures are computed. */
AdStatus ad_workspace_metrics(AdWorkspaceMetrics *out, AdHull **hull_out,
                              const AdWorkspaceTrial *trials, size_t n_trials, AdError *err);

/* "anterior", "posterior-superior-left", …: a stable English name of
 * direction k (lab axes: anterior/posterior, left/right, superior/inferior),
 * NULL out of range. */
const char *ad_workspace_direction_name(int k);

#endif
