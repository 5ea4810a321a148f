/* workspace.c — the workspace of the hand: its 3D hull (hull.c), the reach
 * from the shoulder by direction, the projections on the sagittal, frontal
 * and transverse planes (2D hulls, Andrew's monotone chain), and the
 * envelope of several trials.
 *
 * Pipeline position: metrics (workspace.h has the frame and definitions).
 */
#include "armdyn/workspace.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_xy(const void *pa, const void *pb)
{
  const double *a = pa, *b = pb;
  if (a[0] != b[0])
    return a[0] < b[0] ? -1 : 1;
  return (a[1] > b[1]) - (a[1] < b[1]);
}

static double cross2(const double *o, const double *a, const double *b)
{
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

size_t ad_hull2d(double *poly, size_t cap, double *area, const double *xy, size_t n,
                 double *scratch)
{
  double *p = scratch, *h = scratch + 2 * n;
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(xy[2 * i]) && isfinite(xy[2 * i + 1])) {
      p[2 * m] = xy[2 * i];
      p[2 * m + 1] = xy[2 * i + 1];
      m++;
    }
  *area = 0.0;
  if (m == 0)
    return 0;
  qsort(p, m, 2 * sizeof(double), cmp_xy);
  size_t k = 0;
  for (size_t i = 0; i < m; i++) { /* lower hull */
    while (k >= 2 && cross2(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0)
      k--;
    h[2 * k] = p[2 * i];
    h[2 * k + 1] = p[2 * i + 1];
    k++;
  }
  for (size_t i = m - 1, lo = k + 1; i-- > 0;) { /* upper hull */
    while (k >= lo && cross2(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0)
      k--;
    h[2 * k] = p[2 * i];
    h[2 * k + 1] = p[2 * i + 1];
    k++;
  }
  if (k > 1)
    k--; /* the last point repeats the first */
  double a2 = 0.0;
  for (size_t i = 0; i < k; i++) {
    size_t j = (i + 1) % k;
    a2 += h[2 * i] * h[2 * j + 1] - h[2 * j] * h[2 * i + 1];
  }
  *area = 0.5 * fabs(a2);
  size_t out = k < cap ? k : cap;
  memcpy(poly, h, sizeof(double) * 2 * out);
  return out;
}

static const char *const dir_names[AD_WS_N_DIRECTIONS] = {
    /* the order of the 3×3×3 grid, x slowest, skipping the centre */
    "posterior-right-inferior", "posterior-right", "posterior-right-superior",
    "posterior-inferior",       "posterior",       "posterior-superior",
    "posterior-left-inferior",  "posterior-left",  "posterior-left-superior",
    "right-inferior",           "right",           "right-superior",
    "inferior",                 "superior",        "left-inferior",
    "left",                     "left-superior",   "anterior-right-inferior",
    "anterior-right",           "anterior-right-superior", "anterior-inferior",
    "anterior",                 "anterior-superior",       "anterior-left-inferior",
    "anterior-left",            "anterior-left-superior"};

const char *ad_workspace_direction_name(int k)
{
  return k >= 0 && k < AD_WS_N_DIRECTIONS ? dir_names[k] : NULL;
}

static void directions(AdVec3 dir[AD_WS_N_DIRECTIONS])
{
  int k = 0;
  for (int x = -1; x <= 1; x++)
    for (int y = -1; y <= 1; y++)
      for (int z = -1; z <= 1; z++)
        if (x || y || z)
          dir[k++] = ad_v3_unit(ad_v3(x, y, z));
}

/* Plane (u, v) coordinates of a shoulder-relative point. */
static void plane_uv(int plane, AdVec3 p, double *u, double *v)
{
  switch (plane) {
  case AD_PLANE_SAGITTAL:
    *u = p.x;
    *v = p.z;
    break;
  case AD_PLANE_FRONTAL:
    *u = p.y;
    *v = p.z;
    break;
  default:
    *u = p.x;
    *v = p.y;
    break;
  }
}

AdStatus ad_workspace_metrics(AdWorkspaceMetrics *out, AdHull **hull_out,
                              const AdWorkspaceTrial *trials, size_t n_trials, AdError *err)
{
  memset(out, 0, sizeof *out);
  if (hull_out)
    *hull_out = NULL;
  size_t total = 0;
  for (size_t t = 0; t < n_trials; t++)
    total += trials[t].n;
  AdVec3 *pts = malloc(sizeof(AdVec3) * (total ? total : 1));
  double *xy = malloc(sizeof(double) * (6 * total + 4));
  if (!pts || !xy) {
    free(pts);
    free(xy);
    return ad_error_set(err, AD_ERR_NOMEM, "workspace: out of memory for %zu points", total);
  }
  size_t m = 0;
  for (size_t t = 0; t < n_trials; t++)
    for (size_t i = 0; i < trials[t].n; i++) {
      const AdWorkspaceTrial *tr = &trials[t];
      if ((tr->valid && !tr->valid[i]) || !ad_v3_isfinite(tr->hand[i]) ||
          !ad_v3_isfinite(tr->shoulder))
        continue;
      pts[m++] = ad_v3_sub(tr->hand[i], tr->shoulder);
    }
  if (m == 0) {
    free(pts);
    free(xy);
    return ad_error_set(err, AD_ERR_BAD_INPUT, "workspace: no valid hand position");
  }
  out->n_points = m;
  directions(out->direction);
  for (int k = 0; k < AD_WS_N_DIRECTIONS; k++)
    out->reach_m[k] = NAN;
  out->min = out->max = pts[0];
  out->reach_max_m = -1.0;
  for (size_t i = 0; i < m; i++) {
    AdVec3 p = pts[i];
    double r = ad_v3_norm(p);
    if (r > out->reach_max_m) {
      out->reach_max_m = r;
      out->reach_max_point = p;
    }
    out->min = ad_v3(fmin(out->min.x, p.x), fmin(out->min.y, p.y), fmin(out->min.z, p.z));
    out->max = ad_v3(fmax(out->max.x, p.x), fmax(out->max.y, p.y), fmax(out->max.z, p.z));
    if (r == 0.0)
      continue;
    int best = 0;
    double bc = -2.0;
    for (int k = 0; k < AD_WS_N_DIRECTIONS; k++) {
      double c = ad_v3_dot(out->direction[k], p);
      if (c > bc) {
        bc = c;
        best = k;
      }
    }
    if (!(r <= out->reach_m[best]))
      out->reach_m[best] = r;
  }
  for (int pl = 0; pl < AD_N_PLANES; pl++) {
    AdPlaneProjection *pp = &out->plane[pl];
    for (size_t i = 0; i < m; i++)
      plane_uv(pl, pts[i], &xy[2 * i], &xy[2 * i + 1]);
    pp->xy_min[0] = pp->xy_max[0] = xy[0];
    pp->xy_min[1] = pp->xy_max[1] = xy[1];
    for (size_t i = 1; i < m; i++)
      for (int c = 0; c < 2; c++) {
        pp->xy_min[c] = fmin(pp->xy_min[c], xy[2 * i + c]);
        pp->xy_max[c] = fmax(pp->xy_max[c], xy[2 * i + c]);
      }
    pp->n_polygon = ad_hull2d(&pp->polygon[0][0], AD_WS_MAX_POLYGON, &pp->area_m2, xy, m,
                              xy + 2 * m);
  }
  AdHull *h = NULL;
  AdError herr;
  if (ad_hull_build(&h, pts, NULL, m, &herr) == AD_OK) {
    out->volume_m3 = h->volume_m3;
    out->area_m2 = h->area_m2;
  } else if (herr.status == AD_ERR_NOMEM) {
    free(pts);
    free(xy);
    return ad_error_set(err, AD_ERR_NOMEM, "%s", herr.message);
  }
  if (hull_out)
    *hull_out = h;
  else
    ad_hull_free(h);
  free(pts);
  free(xy);
  return AD_OK;
}
