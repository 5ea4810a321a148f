/* bench_dump.h — the output of bench-speed-check and bench-rts-check: every
 * double of an analysis in C99 hex ("%a"), one value a line, in blocks
 * "# name count", so that two builds' files compare with cmp (the same
 * bits) or block by block (bench-rts-check --compare). Header-only, for
 * the benchmarks. */
#ifndef AD_BENCH_DUMP_H
#define AD_BENCH_DUMP_H

#include "armdyn/analysis.h"

#include <stdio.h>

static inline void bd_dump(FILE *o, const char *what, const double *v, size_t n)
{
  fprintf(o, "# %s %zu\n", what, n);
  for (size_t i = 0; i < n; i++)
    fprintf(o, "%a\n", v[i]);
}

/* Torques, angles, hand path, clinical moments, q, q̇, q̈, cut-offs; with
 * `more` also the hand's speed (after its path) and the fit residuals
 * (after q̈). */
static inline void bd_dump_analysis(FILE *o, const AdAnalysis *a, int more)
{
  size_t n = a->n_frames;
  bd_dump(o, "torque", a->torque, n * AD_NTORQUE);
  bd_dump(o, "angle", a->angle, n * AD_N_JOINT_ANGLES);
  bd_dump(o, "hand_lab", (const double *)a->hand_lab, 3 * n);
  if (more)
    bd_dump(o, "hand_speed", a->hand_speed, n);
  bd_dump(o, "moments", (const double *)a->moments, n * sizeof *a->moments / sizeof(double));
  bd_dump(o, "q", a->kin->q, n * AD_NQ);
  bd_dump(o, "qd", a->kin->qd, n * AD_NQ);
  bd_dump(o, "qdd", a->kin->qdd, n * AD_NQ);
  if (more)
    bd_dump(o, "residual", a->kin->residual_m, 3 * n);
  double c[2] = {a->kin->cutoff_min_hz, a->kin->cutoff_max_hz};
  bd_dump(o, "cutoffs", c, 2);
}

#endif
