/* The process noise that varies over the trial (core/src/kinematics/
 * rts_local_noise.c, private) on measurements drawn from the very model it
 * assumes, with a known noise intensity per frame: 7 coordinates, 600
 * frames, white noise on the 5th derivative (covariance q_f Q1, drawn
 * through Q1's Cholesky factor), measurement noise of variance s r_f.
 *  - A burst: q 30 × higher in frames 280..310 (a stop). The multipliers'
 *    geometric mean there over that of frames far from it (< 200, > 400)
 *    must be ≥ 4 on every coordinate (the truth 30; measured 9-70 ×).
 *  - One level throughout: at least 80 % of the frames keep a multiplier
 *    within 0.5..2 (the truth 1), every coordinate.
 *  - Each coordinate alone (check_alone): the same multipliers, to the bit.
 *  - Frames without a fit inside the run (have 0, frames 150..155): the
 *    same multipliers, within 1e-9, as that trial with those frames'
 *    measurements made 1e40 times less certain (an update that changes
 *    nothing, to rounding: a different route through the filter); check_gap.
 *  - Several noise draws (seeds 1-3). About 0.05 s. */
#include "ad_test.h"
#include "armdyn/rng.h"
#include "rts_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { NF = 600, Z = RTS_NZ, B = RTS_B };

static const double q0[Z] = {1e-9, 3e-9, 1e-8, 2e-10, 5e-9, 1e-9, 4e-9};
static const double s0[Z] = {1e-6, 2e-6, 1e-6, 0.5e-6, 1e-6, 3e-6, 1e-6};

/* The model's draw; burst: q × 30 in frames 280..310. */
static void simulate(RtsMeas *z, AdRng *rng, int burst)
{
  double F[B][B], q1[B][B], l[B * B];
  rts_model(F, q1);
  for (int a = 0; a < B; a++)
    for (int c = 0; c < B; c++)
      l[a * B + c] = q1[a][c];
  LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', B, l, B);
  double x[Z][B] = {{0}};
  for (size_t f = 0; f < NF; f++) {
    double k = burst && f >= 280 && f < 310 ? 30.0 : 1.0;
    for (int j = 0; j < Z; j++) {
      double e[B], y[B];
      for (int a = 0; a < B; a++)
        e[a] = ad_rng_gauss(rng);
      for (int a = 0; a < B; a++) {
        double v = 0.0;
        for (int c = a; c < B; c++)
          v += F[a][c] * x[j][c];
        y[a] = v;
        for (int c = 0; c <= a; c++)
          y[a] += sqrt(k * q0[j]) * l[a * B + c] * e[c];
      }
      for (int a = 0; a < B; a++)
        x[j][a] = y[a];
    }
    memset(z[f].r, 0, sizeof z[f].r);
    for (int j = 0; j < Z; j++) {
      double r = 1.0 + 0.5 * sin(0.01 * (double)f + j);
      z[f].r[j * Z + j] = r;
      z[f].z[j] = x[j][0] + sqrt(s0[j] * r) * ad_rng_gauss(rng);
    }
    z[f].have = 1;
  }
}

/* Each coordinate's multipliers depend on its own measurements, level and
 * scale alone (the coordinates' processes are independent): a trial whose
 * 7 coordinates are all copies of coordinate j must give every coordinate
 * the multipliers j had in qw, to the bit. Fails when the filters' lanes
 * mix coordinates (a lane given another coordinate's level, say: the
 * tenth speed round packs the last 3 coordinates with a copied 8th lane). */
static void check_alone(const RtsMeas *z, const double *qw, const double q[Z])
{
  RtsMeas *c = malloc(sizeof *c * NF);
  double *cw = malloc(sizeof(double) * NF * Z);
  AD_CHECK(c && cw);
  for (int j = 0; j < Z && c && cw; j++) {
    double qj[Z], sj[Z];
    for (int k = 0; k < Z; k++)
      qj[k] = q[j], sj[k] = s0[j];
    for (size_t f = 0; f < NF; f++) {
      c[f].have = z[f].have;
      memset(c[f].r, 0, sizeof c[f].r);
      for (int k = 0; k < Z; k++) {
        c[f].z[k] = z[f].z[j];
        c[f].r[k * Z + k] = z[f].r[j * Z + j];
      }
    }
    AD_CHECK(rts_local_noise(cw, c, NF, qj, sj, 60.0) == 1);
    int differ = 0;
    for (size_t f = 0; f < NF; f++)
      for (int k = 0; k < Z; k++)
        differ += memcmp(&cw[f * Z + k], &qw[f * Z + j], sizeof(double)) != 0;
    AD_CHECK_MSG(differ == 0, "coordinate %d alone: %d of %d multipliers differ", j, differ,
                 NF * Z);
  }
  free(c);
  free(cw);
}

/* A gap of frames without a fit against the same frames measured with an
 * infinite variance (1e40 × theirs): without a measurement the backward
 * pass must take λ̃ = λ there (the frame's K and ν / S 0), as the huge
 * variance gives to rounding. Fails when those frames' stores keep what a
 * previous pass left in them (issue 9, thirteenth speed round). */
static void check_gap(const RtsMeas *z, const double q[Z])
{
  RtsMeas *g = malloc(sizeof *g * NF), *h = malloc(sizeof *h * NF);
  double *wg = malloc(sizeof(double) * NF * Z), *wh = malloc(sizeof(double) * NF * Z);
  AD_CHECK(g && h && wg && wh);
  if (g && h && wg && wh) {
    memcpy(g, z, sizeof *g * NF);
    memcpy(h, z, sizeof *h * NF);
    for (size_t f = 150; f <= 155; f++) {
      g[f].have = 0;
      for (int k = 0; k < Z * Z; k++)
        h[f].r[k] *= 1e40;
    }
    /* The trial itself first, then the gap: its working memory, taken again
     * (the same sizes), holds the stores of frames 150..155 updated. */
    AD_CHECK(rts_local_noise(wh, z, NF, q, s0, 60.0) == 1);
    AD_CHECK(rts_local_noise(wg, g, NF, q, s0, 60.0) == 1);
    AD_CHECK(rts_local_noise(wh, h, NF, q, s0, 60.0) == 1);
    double worst = 0.0;
    for (size_t i = 0; i < NF * Z; i++)
      worst = fmax(worst, fabs(wg[i] - wh[i]) / wh[i]);
    printf("gap of 6 frames without a fit against them at 1e40 x the variance: %.3g\n", worst);
    AD_CHECK_MSG(worst <= 1e-9, "gap: multipliers differ by %.3g relative", worst);
  }
  free(g), free(h), free(wg), free(wh);
}

int main(void)
{
  RtsMeas *z = malloc(sizeof *z * NF);
  double *qw = malloc(sizeof(double) * NF * Z);
  AD_CHECK(z && qw);
  if (!z || !qw)
    return ad_test_finish();
  for (uint64_t seed = 1; seed <= 3; seed++) {
    AdRng rng;
    ad_rng_seed(&rng, seed);
    simulate(z, &rng, 1);
    double qm[Z]; /* the trial's mean level, what the likelihood would choose */
    for (int j = 0; j < Z; j++)
      qm[j] = q0[j] * (1.0 + 29.0 * 30.0 / NF);
    AD_CHECK(rts_local_noise(qw, z, NF, qm, s0, 60.0) == 1);
    for (int j = 0; j < Z; j++) {
      double in = 0.0, out = 0.0;
      int ni = 0, no = 0;
      for (size_t f = 0; f < NF; f++) {
        if (f >= 280 && f < 310)
          in += log(qw[f * Z + j]), ni++;
        else if (f < 200 || f > 400)
          out += log(qw[f * Z + j]), no++;
      }
      double ratio = exp(in / ni - out / no);
      printf("seed %d, coordinate %d: burst/elsewhere %.1f (truth 30)\n", (int)seed, j, ratio);
      AD_CHECK_MSG(ratio >= 4.0, "seed %d coordinate %d: burst/elsewhere %.2f < 4", (int)seed, j,
                   ratio);
    }
    if (seed == 1) {
      check_alone(z, qw, qm);
      check_gap(z, qm);
    }
    simulate(z, &rng, 0);
    AD_CHECK(rts_local_noise(qw, z, NF, q0, s0, 60.0) == 1);
    for (int j = 0; j < Z; j++) {
      int near1 = 0;
      for (size_t f = 0; f < NF; f++)
        near1 += qw[f * Z + j] >= 0.5 && qw[f * Z + j] <= 2.0;
      printf("seed %d, coordinate %d, one level: %d of %d frames within 0.5..2\n", (int)seed, j,
             near1, NF);
      AD_CHECK_MSG(near1 >= 0.8 * NF, "seed %d coordinate %d: %d of %d frames within 0.5..2",
                   (int)seed, j, near1, NF);
    }
  }
  free(z);
  free(qw);
  return ad_test_finish();
}
