/* hull.c — the 3D convex hull of a point set by Qhull (reentrant
 * libqhull_r, options "Qt": triangulated output), its volume and area,
 * and the signed margin of a point from it.
 *
 * Pipeline position: metrics, workspace (workspace.h): the hull of the
 * hand path, and the car-control check (controls.h) that asks how far a
 * control lies from it.
 *
 * Qhull is given its own qhT context (thread-safe) and an in-memory error
 * stream: nothing is printed, its message ends up in err.
 */
#include "armdyn/workspace.h"

#include <libqhull_r/qhull_ra.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ad_hull_free(AdHull *h)
{
  if (!h)
    return;
  free(h->vertex);
  free(h->facet);
  free(h->normal);
  free(h->offset);
  free(h);
}

/* The first line of Qhull's message, for err. */
static void first_line(char *dst, size_t cap, const char *text)
{
  size_t k = 0;
  while (text && text[k] && text[k] != '\n' && k + 1 < cap) {
    dst[k] = text[k];
    k++;
  }
  dst[k] = '\0';
}

static AdStatus copy_result(AdHull *h, qhT *qh, const AdVec3 *pts, size_t n)
{
  int *map = malloc(sizeof(int) * n);
  h->n_facets = (size_t)qh->num_facets;
  h->vertex = malloc(sizeof(AdVec3) * (size_t)qh->num_vertices);
  h->facet = malloc(sizeof(int[3]) * h->n_facets);
  h->normal = malloc(sizeof(AdVec3) * h->n_facets);
  h->offset = malloc(sizeof(double) * h->n_facets);
  if (!map || !h->vertex || !h->facet || !h->normal || !h->offset) {
    free(map);
    return AD_ERR_NOMEM;
  }
  for (size_t i = 0; i < n; i++)
    map[i] = -1;
  AdVec3 sum = ad_v3(0, 0, 0);
  size_t nf = 0;
  facetT *facet;
  vertexT *vertex, **vertexp;
  FORALLfacets {
    int idx[3], k = 0;
    FOREACHvertex_(facet->vertices) {
      int pid = qh_pointid(qh, vertex->point);
      if (pid < 0 || (size_t)pid >= n || k >= 3)
        continue;
      if (map[pid] < 0) {
        map[pid] = (int)h->n_vertices;
        h->vertex[h->n_vertices++] = pts[pid];
        sum = ad_v3_add(sum, pts[pid]);
      }
      idx[k++] = map[pid];
    }
    if (k != 3)
      continue;
    AdVec3 nrm = ad_v3(facet->normal[0], facet->normal[1], facet->normal[2]);
    AdVec3 a = h->vertex[idx[0]], b = h->vertex[idx[1]], c = h->vertex[idx[2]];
    if (ad_v3_dot(ad_v3_cross(ad_v3_sub(b, a), ad_v3_sub(c, a)), nrm) < 0) {
      int t = idx[1];
      idx[1] = idx[2];
      idx[2] = t;
    }
    memcpy(h->facet[nf], idx, sizeof idx);
    h->normal[nf] = nrm;
    h->offset[nf] = facet->offset;
    nf++;
  }
  h->n_facets = nf;
  h->centroid = h->n_vertices ? ad_v3_scale(sum, 1.0 / (double)h->n_vertices) : sum;
  free(map);
  return AD_OK;
}

AdStatus ad_hull_build(AdHull **out, const AdVec3 *pts, const unsigned char *valid, size_t n,
                       AdError *err)
{
  *out = NULL;
  AdVec3 *use = malloc(sizeof(AdVec3) * (n ? n : 1));
  double *coord = malloc(sizeof(double) * 3 * (n ? n : 1));
  AdHull *h = calloc(1, sizeof *h);
  if (!use || !coord || !h) {
    free(use);
    free(coord);
    free(h);
    return ad_error_set(err, AD_ERR_NOMEM, "workspace hull: out of memory for %zu points", n);
  }
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if ((!valid || valid[i]) && ad_v3_isfinite(pts[i])) {
      use[m] = pts[i];
      coord[3 * m] = pts[i].x;
      coord[3 * m + 1] = pts[i].y;
      coord[3 * m + 2] = pts[i].z;
      m++;
    }
  if (m < 4) {
    free(use);
    free(coord);
    free(h);
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "workspace hull: %zu usable points, at least 4 not on a plane are needed",
                        m);
  }
  char *msg = NULL;
  size_t msg_len = 0;
  FILE *errf = open_memstream(&msg, &msg_len);
  qhT qh_qh;
  qhT *qh = &qh_qh;
  qh_zero(qh, errf);
  char flags[] = "qhull Qt";
  int code = qh_new_qhull(qh, 3, (int)m, coord, False, flags, NULL, errf);
  AdStatus st = AD_OK;
  if (code == 0) {
    qh_getarea(qh, qh->facet_list);
    h->volume_m3 = qh->totvol;
    h->area_m2 = qh->totarea;
    st = copy_result(h, qh, use, m);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (errf)
    fclose(errf);
  if (code != 0) {
    char line[200];
    first_line(line, sizeof line, msg);
    st = ad_error_set(err, AD_ERR_DEGENERATE,
                      "workspace hull: the %zu points span no volume (on a plane or a line): %s",
                      m, line);
  } else if (st == AD_OK && h->n_facets < 4) {
    st = ad_error_set(err, AD_ERR_DEGENERATE, "workspace hull: the points span no volume");
  } else if (st != AD_OK) {
    st = ad_error_set(err, st, "workspace hull: out of memory");
  }
  free(msg);
  free(coord);
  free(use);
  if (st != AD_OK) {
    ad_hull_free(h);
    return st;
  }
  *out = h;
  return AD_OK;
}

/* Distance from p to the triangle abc (closest point by regions, after
 * Ericson, Real-Time Collision Detection §5.1.5). */
static double triangle_distance(AdVec3 p, AdVec3 a, AdVec3 b, AdVec3 c)
{
  AdVec3 ab = ad_v3_sub(b, a), ac = ad_v3_sub(c, a), ap = ad_v3_sub(p, a);
  double d1 = ad_v3_dot(ab, ap), d2 = ad_v3_dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return ad_v3_norm(ap);
  AdVec3 bp = ad_v3_sub(p, b);
  double d3 = ad_v3_dot(ab, bp), d4 = ad_v3_dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return ad_v3_norm(bp);
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    return ad_v3_norm(ad_v3_sub(p, ad_v3_add(a, ad_v3_scale(ab, v))));
  }
  AdVec3 cp = ad_v3_sub(p, c);
  double d5 = ad_v3_dot(ab, cp), d6 = ad_v3_dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return ad_v3_norm(cp);
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    return ad_v3_norm(ad_v3_sub(p, ad_v3_add(a, ad_v3_scale(ac, w))));
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return ad_v3_norm(ad_v3_sub(p, ad_v3_add(b, ad_v3_scale(ad_v3_sub(c, b), w))));
  }
  double den = 1.0 / (va + vb + vc);
  double v = vb * den, w = vc * den;
  AdVec3 q = ad_v3_add(a, ad_v3_add(ad_v3_scale(ab, v), ad_v3_scale(ac, w)));
  return ad_v3_norm(ad_v3_sub(p, q));
}

double ad_hull_margin(const AdHull *h, AdVec3 p)
{
  if (!h || h->n_facets == 0 || !ad_v3_isfinite(p))
    return NAN;
  double worst = -INFINITY;
  for (size_t f = 0; f < h->n_facets; f++)
    worst = fmax(worst, ad_v3_dot(h->normal[f], p) + h->offset[f]);
  if (worst <= 0.0)
    return -worst;
  double best = INFINITY;
  for (size_t f = 0; f < h->n_facets; f++) {
    if (ad_v3_dot(h->normal[f], p) + h->offset[f] < 0.0)
      continue; /* the closest point of a convex body is on a facet facing p */
    const int *t = h->facet[f];
    best = fmin(best, triangle_distance(p, h->vertex[t[0]], h->vertex[t[1]], h->vertex[t[2]]));
  }
  return -best;
}
