/* smooth_run.h — private to core/src/smooth: one run of present samples
 * handed from ad_smooth_many (smooth.c) to the smoothers of smooth_run.c. */
#ifndef ARMDYN_SMOOTH_RUN_H
#define ARMDYN_SMOOTH_RUN_H

#include "smoother.h"

#include <stddef.h>

/* One run (frames first..last) of n_sig signals; the knots are in w->t
 * (np of them) and knot_of[f − first] gives the knot of a present frame or
 * −1. Outputs go to s, sd, sdd (n_sig × n). */
typedef struct {
  const AdSmoothOptions *opt;
  double rate_hz;
  size_t n, n_sig;
  const double *y;
  double *s, *sd, *sdd;
  AdSmoothReport *rep; /* n_sig entries, never NULL here */
  double *score;       /* n_sig × SM_GCV_GRID (NaN: not evaluated) */
  int *cur;            /* n_sig: the grid point GCV chose */
  double *alpha;       /* 2 n_sig: the α GCV chose, then tr(I − A) there */
  long *knot_of;       /* n entries */
  const double *fixed_hz; /* NULL, or each signal's cut-off (ad_smooth_many_at) */
} SmJob;

/* Smooth every signal of the run first..last (np knots in w->t) into
 * job->s, sd, sdd; `longest`: the run whose figures go to job->rep.
 * AD_OK or the status of a system that does not factor. */
AdStatus sm_run_butterworth(AdSmoother *w, const SmJob *job, size_t first, size_t last,
                            size_t np, int longest);
AdStatus sm_run_spline(AdSmoother *w, const SmJob *job, size_t first, size_t last, size_t np,
                       int longest);

#endif
