/* vec.h — small fixed-size vectors and matrices, passed by value.
 *
 * AdMat3 is row-major: m[r][c]. A rotation named R_ground_body maps body
 * coordinates to ground coordinates: v_ground = R_ground_body · v_body.
 */
#ifndef ARMDYN_VEC_H
#define ARMDYN_VEC_H

#include <math.h>

typedef struct { double x, y, z; } AdVec3;
typedef struct { double m[3][3]; } AdMat3;

static inline AdVec3 ad_v3(double x, double y, double z) { AdVec3 v = {x, y, z}; return v; }
static inline AdVec3 ad_v3_add(AdVec3 a, AdVec3 b) { return ad_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline AdVec3 ad_v3_sub(AdVec3 a, AdVec3 b) { return ad_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline AdVec3 ad_v3_scale(AdVec3 a, double s) { return ad_v3(a.x * s, a.y * s, a.z * s); }
static inline double ad_v3_dot(AdVec3 a, AdVec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline AdVec3 ad_v3_cross(AdVec3 a, AdVec3 b)
{
  return ad_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline double ad_v3_norm(AdVec3 a) { return sqrt(ad_v3_dot(a, a)); }
/* Unit vector along a; returns a unchanged when |a| is 0. */
static inline AdVec3 ad_v3_unit(AdVec3 a)
{
  double n = ad_v3_norm(a);
  return n > 0.0 ? ad_v3_scale(a, 1.0 / n) : a;
}
static inline int ad_v3_isfinite(AdVec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }

static inline AdMat3 ad_m3_identity(void)
{
  AdMat3 r = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  return r;
}
/* [v×]: the skew-symmetric matrix with [v×] w = v × w. */
static inline AdMat3 ad_m3_skew(AdVec3 v)
{
  AdMat3 r = {{{0, -v.z, v.y}, {v.z, 0, -v.x}, {-v.y, v.x, 0}}};
  return r;
}
static inline AdVec3 ad_m3_mul_v(AdMat3 a, AdVec3 v)
{
  return ad_v3(a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
               a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
               a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z);
}
/* aᵀ v */
static inline AdVec3 ad_m3_tmul_v(AdMat3 a, AdVec3 v)
{
  return ad_v3(a.m[0][0] * v.x + a.m[1][0] * v.y + a.m[2][0] * v.z,
               a.m[0][1] * v.x + a.m[1][1] * v.y + a.m[2][1] * v.z,
               a.m[0][2] * v.x + a.m[1][2] * v.y + a.m[2][2] * v.z);
}
static inline AdMat3 ad_m3_mul(AdMat3 a, AdMat3 b)
{
  AdMat3 r;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
  return r;
}
static inline AdMat3 ad_m3_transpose(AdMat3 a)
{
  AdMat3 r;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r.m[i][j] = a.m[j][i];
  return r;
}
/* Column c of a. */
static inline AdVec3 ad_m3_col(AdMat3 a, int c) { return ad_v3(a.m[0][c], a.m[1][c], a.m[2][c]); }
static inline AdMat3 ad_m3_from_cols(AdVec3 c0, AdVec3 c1, AdVec3 c2)
{
  AdMat3 r = {{{c0.x, c1.x, c2.x}, {c0.y, c1.y, c2.y}, {c0.z, c1.z, c2.z}}};
  return r;
}

#endif
