/* ad-digitiser-rigid.c — the position offered for review at a tracking
 * stop from the marker's rigid cluster and the other camera (see the
 * header): a 3D point X fitted by Gauss–Newton to
 *   – the other camera's point of the marker (σ RAY_PX),
 *   – |X − M_i| = d_i for each cluster mate i seen in both cameras at that
 *     frame (M_i its point reconstructed from both, REFERENCE §1's DLT,
 *     ad_recon_point; d_i the median of the pair's distance over the
 *     trial's stored frames and the frames the run tracked in both
 *     cameras; σ DIST_M),
 *   – weakly, the tracker's position in this camera (σ PRIOR_PX), which
 *     picks the root when one mate leaves two,
 * then projected into this camera. Refused (the tracker's position stays)
 * when a residual is over its tolerance or the point moved more than
 * MAX_SHIFT_PX from the tracker's. */
#include "config.h"

#include "ad-digitiser-rigid.h"
#include "ad-digitiser-track-step.h"

#include "armdyn/dlt.h"
#include "armdyn/linalg.h"
#include "armdyn/reconstruct.h"

#include <math.h>

#define N_CAMS 2
#define MAX_MATES 16      /* cluster mates used (a segment has 2–5) */
#define RAY_PX 0.5       /* px, a point's noise in the other camera */
#define DIST_M 0.002     /* m, a mate distance's spread */
#define PRIOR_PX 5.0     /* px, how far the tracker's position may be off */
#define MAX_RAY_PX 1.0   /* px, largest fitted distance from the other camera's point */
#define MAX_DIST_M 0.004 /* m, largest mate distance residual */
#define MAX_SHIFT_PX 8.0 /* px, largest move from the tracker's position */
#define MAX_POINT_PX 2.0 /* px, largest 3D residual of a mate's point */
/* Frames a mate distance is measured over (stored, or tracked in both cameras). */
#define MIN_MATE_FRAMES 5

struct AdDigRigid {
  int n;
  double *dist;    /* n × n, m: the median of the samples; NaN: not in one cluster, too few */
  GArray **sample; /* n × n (a < b used): the pair's distances, m, one a frame */
};

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Marker m's 3D point at frame f from two pixel pairs; FALSE if none. */
static gboolean point3(const AdDigTrackJob *j, const double uv0[2], const double uv1[2],
                       double max_px, AdVec3 *X)
{
  double uv[4] = {uv0[0], uv0[1], uv1[0], uv1[1]};
  AdReconOptions o = ad_recon_default_options();
  int nv = 0;
  double res = NAN;
  return ad_recon_point(X, &res, &nv, j->cams, N_CAMS, uv, &o) == AD_OK && nv == N_CAMS &&
         isfinite(X->x) && res <= max_px;
}

static gboolean stored_point3(const AdDigTrackJob *j, int m, int f, AdVec3 *X)
{
  double uv[N_CAMS][2];
  for (int c = 0; c < N_CAMS; c++) {
    const float *p = &j->stored_uv[2 * ad_dig_cell_i(j, c, m, f)];
    if (!isfinite(p[0]))
      return FALSE;
    uv[c][0] = (double)p[0];
    uv[c][1] = (double)p[1];
  }
  return point3(j, uv[0], uv[1], MAX_POINT_PX, X);
}

/* The median of pair (a, b)'s samples into dist once there are enough. */
static void update(AdDigRigid *r, int a, int b)
{
  GArray *g = r->sample[a * r->n + b];
  if (g->len < MIN_MATE_FRAMES)
    return;
  double *d = g_memdup2(g->data, g->len * sizeof(double));
  qsort(d, g->len, sizeof *d, cmp_double);
  r->dist[a * r->n + b] = r->dist[b * r->n + a] = d[g->len / 2];
  g_free(d);
}

static void add_sample(AdDigRigid *r, int a, int b, AdVec3 Xa, AdVec3 Xb)
{
  double d = ad_v3_norm(ad_v3_sub(Xa, Xb));
  g_array_append_val(r->sample[a * r->n + b], d);
  update(r, a, b);
}

AdDigRigid *ad_dig_rigid_new(const AdDigTrackJob *j)
{
  if (!j->stereo || !j->cluster)
    return NULL;
  int n = j->n_markers;
  AdDigRigid *r = g_new(AdDigRigid, 1);
  r->n = n;
  r->dist = g_new(double, (gsize)n * (gsize)n);
  r->sample = g_new0(GArray *, (gsize)n * (gsize)n);
  for (int i = 0; i < n * n; i++)
    r->dist[i] = NAN;
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++)
      if (j->cluster[a] >= 0 && j->cluster[a] == j->cluster[b])
        r->sample[a * n + b] = g_array_new(FALSE, FALSE, sizeof(double));
  AdVec3 *X = g_new(AdVec3, (gsize)n);
  gboolean *has = g_new0(gboolean, (gsize)n);
  for (int f = 0; f < j->n_frames; f++) {
    for (int m = 0; m < n; m++)
      has[m] = j->cluster[m] >= 0 && stored_point3(j, m, f, &X[m]);
    for (int a = 0; a < n; a++)
      for (int b = a + 1; b < n; b++)
        if (r->sample[a * n + b] && has[a] && has[b]) {
          double d = ad_v3_norm(ad_v3_sub(X[a], X[b]));
          g_array_append_val(r->sample[a * n + b], d);
        }
  }
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++)
      if (r->sample[a * n + b])
        update(r, a, b);
  g_free(X);
  g_free(has);
  return r;
}

/* 1 when marker m has a stored point at frame f in both cameras. */
static gboolean stored_both(const AdDigTrackJob *j, int m, int f)
{
  for (int c = 0; c < N_CAMS; c++)
    if (!isfinite(j->stored_uv[2 * ad_dig_cell_i(j, c, m, f)]))
      return FALSE;
  return TRUE;
}

void ad_dig_rigid_add_frame(AdDigRigid *r, const AdDigTrackJob *j,
                            const AdTrackPoint *const pts[2], AdDigKnownFunc known, int f)
{
  if (!r || !pts[0] || !pts[1])
    return;
  int n = r->n;
  AdVec3 *X = g_new(AdVec3, (gsize)n);
  gboolean *has = g_new0(gboolean, (gsize)n);
  for (int m = 0; m < n; m++) {
    double uv[N_CAMS][2];
    has[m] = j->cluster[m] >= 0 && known(j, pts, 0, m, f, uv[0]) &&
             known(j, pts, 1, m, f, uv[1]) && point3(j, uv[0], uv[1], MAX_POINT_PX, &X[m]);
  }
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++)
      if (r->sample[a * n + b] && has[a] && has[b] &&
          !(stored_both(j, a, f) && stored_both(j, b, f)))
        add_sample(r, a, b, X[a], X[b]); /* (a frame all stored was counted by _new) */
  g_free(X);
  g_free(has);
}

/* Only the samples near the pair's median are taught: the tracker keeps a
 * mean and spread that never forget, so one stored frame with two labels
 * swapped (a 100 mm sample among 50 mm ones) would loosen every rigid check
 * of the run; the median is what this file's own fits use. */
#define TEACH_TOL_REL 0.03 /* of the median */
#define TEACH_TOL_M 0.002  /* m, at least */
void ad_dig_rigid_teach(const AdDigRigid *r, AdTracker *t)
{
  for (int a = 0; r && t && a < r->n; a++)
    for (int b = a + 1; b < r->n; b++) {
      const GArray *g = r->sample[a * r->n + b];
      double med = r->dist[a * r->n + b];
      if (!g || !isfinite(med))
        continue;
      for (guint k = 0; k < g->len; k++) {
        double d = g_array_index(g, double, k);
        if (fabs(d - med) <= fmax(TEACH_TOL_REL * med, TEACH_TOL_M))
          ad_tracker_add_distance(t, (size_t)a, (size_t)b, d, NULL);
      }
    }
}

void ad_dig_rigid_free(AdDigRigid *r)
{
  if (!r)
    return;
  for (int i = 0; i < r->n * r->n; i++)
    if (r->sample[i])
      g_array_unref(r->sample[i]);
  g_free(r->sample);
  g_free(r->dist);
  g_free(r);
}

typedef struct {
  const AdDltCamera *cam_c, *cam_o; /* this camera, the other */
  double prior[2], ray[2];          /* px: the tracker's here, the marker's there */
  AdVec3 M[MAX_MATES];
  double d[MAX_MATES];
  int n_mates;
} Fit;

#define MAX_RES (4 + MAX_MATES)

/* Residuals (already divided by their σ); n returned, −1 if a projection failed. */
static int residuals(const Fit *F, AdVec3 X, double *r)
{
  double u, v;
  int n = 0;
  if (ad_dlt_project(F->cam_o, X, &u, &v) != 0)
    return -1;
  r[n++] = (u - F->ray[0]) / RAY_PX;
  r[n++] = (v - F->ray[1]) / RAY_PX;
  if (ad_dlt_project(F->cam_c, X, &u, &v) != 0)
    return -1;
  r[n++] = (u - F->prior[0]) / PRIOR_PX;
  r[n++] = (v - F->prior[1]) / PRIOR_PX;
  for (int i = 0; i < F->n_mates; i++)
    r[n++] = (ad_v3_norm(ad_v3_sub(X, F->M[i])) - F->d[i]) / DIST_M;
  return n;
}

static gboolean gauss_newton(const Fit *F, AdVec3 *X)
{
  double r[MAX_RES], rp[MAX_RES], J[MAX_RES][3];
  const double h = 1e-6; /* m */
  for (int it = 0; it < 20; it++) {
    int n = residuals(F, *X, r);
    if (n < 0)
      return FALSE;
    for (int a = 0; a < 3; a++) {
      AdVec3 Y = *X;
      double *y = a == 0 ? &Y.x : a == 1 ? &Y.y : &Y.z;
      *y += h;
      if (residuals(F, Y, rp) != n)
        return FALSE;
      for (int i = 0; i < n; i++)
        J[i][a] = (rp[i] - r[i]) / h;
    }
    double A[3][3] = {{0}}, dx[3] = {0};
    for (int i = 0; i < n; i++)
      for (int a = 0; a < 3; a++) {
        dx[a] -= J[i][a] * r[i];
        for (int cc = 0; cc < 3; cc++)
          A[a][cc] += J[i][a] * J[i][cc];
      }
    /* The normal equations (JᵀJ) dx = −Jᵀr, by Cholesky. */
    if (ad_la_spd_solve(&A[0][0], 3, dx, 1) != AD_OK)
      return FALSE;
    *X = ad_v3_add(*X, ad_v3(dx[0], dx[1], dx[2]));
    if (fabs(dx[0]) + fabs(dx[1]) + fabs(dx[2]) < 1e-8)
      break;
  }
  return isfinite(X->x) && isfinite(X->y) && isfinite(X->z);
}

gboolean ad_dig_rigid_offer(const AdDigRigid *r, const AdDigTrackJob *j,
                            const AdTrackPoint *const pts[2], AdDigKnownFunc known, int c, int k,
                            int f, double *u, double *v)
{
  if (!r || !isfinite(*u) || !isfinite(*v))
    return FALSE;
  int o = 1 - c;
  Fit F = {&j->cams[c], &j->cams[o], {*u, *v}, {0, 0}, {{0, 0, 0}}, {0}, 0};
  if (!known(j, pts, o, k, f, F.ray))
    return FALSE;
  for (int m = 0; m < j->n_markers && F.n_mates < MAX_MATES; m++) {
    double uv[N_CAMS][2];
    if (m == k || !isfinite(r->dist[k * r->n + m]) || !known(j, pts, 0, m, f, uv[0]) ||
        !known(j, pts, 1, m, f, uv[1]) || !point3(j, uv[0], uv[1], MAX_POINT_PX, &F.M[F.n_mates]))
      continue;
    F.d[F.n_mates++] = r->dist[k * r->n + m];
  }
  if (F.n_mates < 1)
    return FALSE;
  double uv[N_CAMS][2];
  uv[c][0] = *u;
  uv[c][1] = *v;
  uv[o][0] = F.ray[0];
  uv[o][1] = F.ray[1];
  AdVec3 X;
  if (!point3(j, uv[0], uv[1], INFINITY, &X)) /* the start: the tracker's may be off */
    return FALSE;
  if (!gauss_newton(&F, &X))
    return FALSE;
  double res[MAX_RES];
  if (residuals(&F, X, res) < 0 || hypot(res[0], res[1]) * RAY_PX > MAX_RAY_PX)
    return FALSE;
  for (int i = 0; i < F.n_mates; i++)
    if (fabs(res[4 + i]) * DIST_M > MAX_DIST_M)
      return FALSE;
  double pu, pv;
  if (ad_dlt_project(F.cam_c, X, &pu, &pv) != 0 || hypot(pu - *u, pv - *v) > MAX_SHIFT_PX)
    return FALSE;
  *u = pu;
  *v = pv;
  return TRUE;
}
