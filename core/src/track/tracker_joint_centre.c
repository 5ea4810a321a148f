/* tracker_joint_centre.c — the joint between two neighbouring segments,
 * learnt from their markers seen in both views, for the two views' joint
 * search of a segment lost in both (tracker_pair_joint.c).
 *
 * Why: a segment lost in both views has no 3D point of its own, and the
 * neighbour's 2D offsets (tracker_rigid.c) or 3D frame (tracker_next3d.c)
 * predict it only while the joint between them holds still. A joint that
 * turns still keeps one point of the two segments together: the joint
 * centre C, fixed in the neighbour's frame, at a constant distance r_j
 * from each of the segment's balls. So a lost ball lies on the sphere
 * |X − C| = r_j whatever the joint did: the two views' joint search
 * (tracker_pair_joint.c) searches there, and the other camera's ray of a
 * ball lost here meets that sphere (ad_trk_stereo_predict) where no mate
 * of the ball is seen in both views.
 *
 * The fit (the functional joint centre's sphere fit, written linearly):
 * in the neighbour's frame (o, e_1..3 of ad_trk_segment_frame, its first
 * three markers seen in both views) ball j's point x = E (X_j − o)
 * satisfies |x − c|² = r_j², i.e.
 *     2 x·c + k_j = |x|²,   k_j = r_j² − |c|²,
 * linear in (c, k_1..3). Every frame (after each pair step, in each
 * camera's tracker) with the neighbour's three markers seen in both views
 * adds a row for each of the segment's balls seen in both views to the
 * normal equations (kept as sums per ball: Σ x xᵀ, Σ x, Σ |x|² x, Σ |x|²,
 * Σ |x|⁴, n); the 6 × 6 system is solved with a ridge of 10⁻⁶ n (a hinge
 * leaves c free along its axis, a joint held still leaves it free: any
 * such point keeps the distances, the ridge picks the one nearest o).
 * Ball j's algebraic residual |x|² − 2 x·c − k_j is about 2 r_j δ_j, δ_j
 * its distance error, so σ_j = √(SSE_j / n_j) / (2 r_j) from the sums;
 * σ_r,j, the spread of r_j from M⁻¹ and the rows' residual variance, is
 * large where the balls covered little of their spheres. Ball j's sphere
 * is used after JC_FRAMES frames with σ_j and σ_r,j ≤ JC_MAX_SIGMA, its
 * tolerance max(2 mm, 3 σ_j, 3 σ_r,j). Measured (track15): on the virtual
 * lab's 3D truth the elbow and the wrist fit to 0.1 mm; in the random
 * runs the forearm is seen in both views for ≈ 25 frames before it is
 * lost, its ball's fitted r 142 mm against 131 mm true, σ_r 3.5 mm: not
 * used (a ±0.6 rad turn of the test's segment gives σ_r ≈ 0.3 mm). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/linalg.h"
#include "tracker_internal.h"

#define JC_FRAMES 20      /* frames of both segments seen in both views */
#define JC_MAX_SIGMA 3e-3 /* m: the balls' distance error at the fitted centre */
#define JC_RIDGE 1e-6
#define JC_TOL_MIN 2e-3   /* m: the least tolerance of a ball's distance */

struct AdTrkJointFit {
  double xx[3][3][3], x[3][3], bx[3][3], b[3], bb[3], n[3];
};

int ad_trk_segment_frame(const AdTracker *t, int c, AdVec3 *o, AdVec3 e[3])
{
  AdVec3 Y[3];
  int n = 0;
  if (c < 0) /* the unclustered markers' "cluster" (tracker.c): no segment */
    return 0;
  for (size_t j = 0; j < t->n && n < 3; j++)
    if (t->m[j].cluster == c) {
      if (!t->m[j].X_ok)
        return 0;
      Y[n++] = t->m[j].X_now;
    }
  if (n < 3)
    return 0;
  AdVec3 a = ad_v3_sub(Y[1], Y[0]), b = ad_v3_sub(Y[2], Y[0]);
  AdVec3 n3 = ad_v3_cross(a, b);
  double la = ad_v3_norm(a), lb = ad_v3_norm(b), ln = ad_v3_norm(n3);
  if (!(la > 0) || !(lb > 0) || !(ln >= 0.2 * la * lb))
    return 0;
  e[0] = ad_v3_scale(a, 1.0 / la);
  e[2] = ad_v3_scale(n3, 1.0 / ln);
  e[1] = ad_v3_cross(e[2], e[0]);
  *o = Y[0];
  return 1;
}

/* The first three markers of cluster c (idx), 0 when it has fewer. */
static int three_of(const AdTracker *t, int c, size_t idx[3])
{
  int n = 0;
  for (size_t j = 0; j < t->n && n < 3; j++)
    if (t->m[j].cluster == c)
      idx[n++] = j;
  return n == 3;
}

static void local(AdVec3 o, const AdVec3 e[3], AdVec3 X, double x[3])
{
  AdVec3 d = ad_v3_sub(X, o);
  for (int k = 0; k < 3; k++)
    x[k] = ad_v3_dot(e[k], d);
}

void ad_trk_joint_learn(AdTracker *t)
{
  if (!t->stereo || !t->clusters)
    return;
  if (!t->joint && !(t->joint = calloc(2 * t->n, sizeof *t->joint)))
    return;
  for (size_t c = 0; c < t->n; c++) {
    size_t idx[3];
    if (!three_of(t, (int)c, idx) ||
        !(t->m[idx[0]].X_ok || t->m[idx[1]].X_ok || t->m[idx[2]].X_ok))
      continue;
    for (int s = 0; s < 2; s++) {
      AdVec3 o, e[3];
      if (!ad_trk_segment_frame(t, (int)c + (s ? 1 : -1), &o, e))
        continue;
      AdTrkJointFit *f = &t->joint[2 * c + (size_t)s];
      for (int j = 0; j < 3; j++) {
        if (!t->m[idx[j]].X_ok)
          continue;
        double x[3];
        local(o, e, t->m[idx[j]].X_now, x);
        double b = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        for (int a = 0; a < 3; a++) {
          for (int k = 0; k < 3; k++)
            f->xx[j][a][k] += x[a] * x[k];
          f->x[j][a] += x[a];
          f->bx[j][a] += b * x[a];
        }
        f->b[j] += b, f->bb[j] += b * b, f->n[j] += 1.0;
      }
    }
  }
}

/* The fit of cluster c's joint on side `side` now: C (lab), each ball's
 * distance r and tolerance tol, ok[j] = 1 where ball j's distance is known
 * (JC_FRAMES frames, σ_j and σ_r,j ≤ JC_MAX_SIGMA); 0 when none is. */
static int fit(const AdTracker *t, int c, int side, AdVec3 *C, double r[3], double tol[3],
               int ok[3])
{
  if (!t->joint || c < 0 || (size_t)c >= t->n || side < 0 || side > 1)
    return 0;
  const AdTrkJointFit *f = &t->joint[2 * (size_t)c + (size_t)side];
  AdVec3 o, e[3];
  if (fmax(fmax(f->n[0], f->n[1]), f->n[2]) < JC_FRAMES ||
      !ad_trk_segment_frame(t, c + (side ? 1 : -1), &o, e))
    return 0;
  /* The normal equations of the rows (2 xᵀ, 1 at k_j) · (c, k) = |x|²; the
   * ridge also keeps a ball never seen (k_j = 0) out of the solve. */
  double M[36] = {0}, y[6] = {0}, n = f->n[0] + f->n[1] + f->n[2];
  for (int j = 0; j < 3; j++) {
    for (int a = 0; a < 3; a++) {
      for (int k = 0; k < 3; k++)
        M[6 * a + k] += 4.0 * f->xx[j][a][k];
      M[6 * a + 3 + j] = M[6 * (3 + j) + a] = 2.0 * f->x[j][a];
      y[a] += 2.0 * f->bx[j][a];
    }
    M[6 * (3 + j) + 3 + j] = f->n[j];
    y[3 + j] = f->b[j];
  }
  for (int a = 0; a < 6; a++)
    M[7 * a] += JC_RIDGE * n;
  double Mc[36], Minv[36] = {0};
  memcpy(Mc, M, sizeof Mc);
  for (int a = 0; a < 6; a++)
    Minv[7 * a] = 1.0;
  if (ad_la_spd_solve(M, 6, y, 1) != AD_OK || ad_la_spd_solve(Mc, 6, Minv, 6) != AD_OK)
    return 0;
  double cc = y[0] * y[0] + y[1] * y[1] + y[2] * y[2], sse[3], sse_all = 0.0;
  for (int j = 0; j < 3; j++) {
    double k = y[3 + j], r2 = k + cc, cxx = 0, cx = 0, cbx = 0;
    for (int a = 0; a < 3; a++) {
      cx += y[a] * f->x[j][a];
      cbx += y[a] * f->bx[j][a];
      for (int l = 0; l < 3; l++)
        cxx += y[a] * f->xx[j][a][l] * y[l];
    }
    /* Σ (|x|² − 2 x·c − k)² from the sums. */
    sse[j] = fmax(f->bb[j] - 4.0 * cbx - 2.0 * k * f->b[j] + 4.0 * cxx + 4.0 * k * cx +
                      k * k * f->n[j],
                  0.0);
    sse_all += sse[j];
    r[j] = r2 > 0 ? sqrt(r2) : 0.0;
  }
  /* r_j² = k_j + |c|²: its variance gᵀ M⁻¹ g s², g = (2 c, e_j), s² the
   * rows' residual variance — large where the balls covered little of
   * their spheres (the centre is then not fixed by them). */
  double s2 = sse_all / fmax(n - 6.0, 1.0);
  int any = 0;
  for (int j = 0; j < 3; j++) {
    double g[6] = {2.0 * y[0], 2.0 * y[1], 2.0 * y[2], 0, 0, 0}, var = 0.0;
    g[3 + j] = 1.0;
    for (int a = 0; a < 6; a++)
      for (int b = 0; b < 6; b++)
        var += g[a] * Minv[6 * a + b] * g[b];
    double sigma = r[j] > 0 ? sqrt(sse[j] / f->n[j]) / (2.0 * r[j]) : (double)NAN;
    double sigma_r = r[j] > 0 ? sqrt(fmax(var * s2, 0.0)) / (2.0 * r[j]) : (double)NAN;
    ok[j] = f->n[j] >= JC_FRAMES && sigma <= JC_MAX_SIGMA && sigma_r <= JC_MAX_SIGMA;
    tol[j] = fmax(JC_TOL_MIN, 3.0 * fmax(sigma, sigma_r));
    any = any || ok[j];
  }
  *C = o;
  for (int k = 0; k < 3; k++)
    *C = ad_v3_add(*C, ad_v3_scale(e[k], y[k]));
  return any;
}

int ad_trk_joint_centre(const AdTracker *t, int c, int side, AdVec3 *C, double r[3],
                        double tol[3])
{
  int ok[3];
  return fit(t, c, side, C, r, tol, ok) && ok[0] && ok[1] && ok[2];
}

int ad_trk_joint_sphere(const AdTracker *t, size_t i, int side, AdVec3 *C, double *r,
                        double *tol)
{
  size_t idx[3];
  int c = t->m[i].cluster, ok[3];
  double rr[3], tt[3];
  if (c < 0 || !three_of(t, c, idx) || !fit(t, c, side, C, rr, tt, ok))
    return 0;
  for (int j = 0; j < 3; j++)
    if (idx[j] == i && ok[j]) {
      *r = rr[j], *tol = tt[j];
      return 1;
    }
  return 0;
}
