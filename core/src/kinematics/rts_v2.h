/* rts_v2.h — private: two doubles at a time for the joint-space RTS
 * filter (rts_filter_step.c, rts_filter.c's backward pass): GCC's and Clang's vector extension (SSE2 on
 * x86-64), plain C elsewhere. Not installed.
 */
#ifndef ARMDYN_RTS_V2_H
#define ARMDYN_RTS_V2_H

#include <string.h>

/* Two doubles at a time (SSE2 with GCC and Clang; plain C elsewhere).
 * Every element's arithmetic is the scalar loop's, in the same order, so
 * the results are the same to the bit (bench-rts-check); v2_vmadd and
 * v2_hsum make a dot product two partial sums, summed at the end (a
 * different order from one scalar sum). */
#if defined(__GNUC__)
typedef double V2 __attribute__((vector_size(16)));
static inline V2 v2_ld(const double *p)
{
  V2 v;
  memcpy(&v, p, sizeof v);
  return v;
}
static inline void v2_st(double *p, V2 v)
{
  memcpy(p, &v, sizeof v);
}
static inline V2 v2_zero(void)
{
  return (V2){0.0, 0.0};
}
static inline V2 v2_madd(V2 acc, double s, V2 v) /* acc + s v */
{
  return acc + s * v;
}
static inline V2 v2_msub(V2 acc, double s, V2 v) /* acc − s v */
{
  return acc - s * v;
}
static inline V2 v2_add(V2 a, V2 b)
{
  return a + b;
}
static inline V2 v2_lo(V2 a, V2 b) /* (a0, b0) */
{
  return (V2){a[0], b[0]};
}
static inline V2 v2_hi(V2 a, V2 b) /* (a1, b1) */
{
  return (V2){a[1], b[1]};
}
static inline V2 v2_sub(V2 a, V2 b)
{
  return a - b;
}
static inline V2 v2_scale(V2 v, double s)
{
  return v * s;
}
static inline V2 v2_vmadd(V2 acc, V2 a, V2 b) /* acc + a b, element by element */
{
  return acc + a * b;
}
static inline double v2_hsum(V2 v) /* v0 + v1 */
{
  return v[0] + v[1];
}
#else
typedef struct {
  double e[2];
} V2;
static inline V2 v2_ld(const double *p)
{
  return (V2){{p[0], p[1]}};
}
static inline void v2_st(double *p, V2 v)
{
  p[0] = v.e[0], p[1] = v.e[1];
}
static inline V2 v2_zero(void)
{
  return (V2){{0.0, 0.0}};
}
static inline V2 v2_madd(V2 acc, double s, V2 v)
{
  return (V2){{acc.e[0] + s * v.e[0], acc.e[1] + s * v.e[1]}};
}
static inline V2 v2_msub(V2 acc, double s, V2 v)
{
  return (V2){{acc.e[0] - s * v.e[0], acc.e[1] - s * v.e[1]}};
}
static inline V2 v2_add(V2 a, V2 b)
{
  return (V2){{a.e[0] + b.e[0], a.e[1] + b.e[1]}};
}
static inline V2 v2_lo(V2 a, V2 b)
{
  return (V2){{a.e[0], b.e[0]}};
}
static inline V2 v2_hi(V2 a, V2 b)
{
  return (V2){{a.e[1], b.e[1]}};
}
static inline V2 v2_sub(V2 a, V2 b)
{
  return (V2){{a.e[0] - b.e[0], a.e[1] - b.e[1]}};
}
static inline V2 v2_scale(V2 v, double s)
{
  return (V2){{v.e[0] * s, v.e[1] * s}};
}
static inline V2 v2_vmadd(V2 acc, V2 a, V2 b)
{
  return (V2){{acc.e[0] + a.e[0] * b.e[0], acc.e[1] + a.e[1] * b.e[1]}};
}
static inline double v2_hsum(V2 v)
{
  return v.e[0] + v.e[1];
}
#endif

#endif
