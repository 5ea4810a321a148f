/* linear_internal.h — private: what the two files of the first-order
 * method share (linear_steps.c: the finite-difference steps and the
 * pronation step's nominal signals; linear_bands.c: the draws through the
 * linearised model and the entry point, ad_unc_linear_marker_var). The
 * model is described at the top of linear_bands.c. */
#ifndef ARMDYN_LINEAR_INTERNAL_H
#define ARMDYN_LINEAR_INTERNAL_H

#include "unc_internal.h"

#include <stdatomic.h>

/* Half-amplitude of the difference steps, m or rad (0.2 mm: far below the
 * noise, far above the pose fit's tolerance). */
#define LIN_EPS 2e-4
/* The cut-off steps, in ln cut-off (±0.2: the bulk of a marker
 * coordinate's GCV choice spreads by 0.06–0.4 between samples, with a
 * tail to +2). */
#define LIN_DLOGF 0.5
/* Step units: 9 markers (18 analyses each), the pronation (6), then the 27
 * marker coordinates' cut-offs (2 each), taken in that order by whichever
 * thread is free. */
#define LIN_UNITS 37
/* Draws per partial sum (the sums are added in draw order: the result does
 * not depend on the thread count). */
#define LIN_BLOCK 25

typedef struct {
  const AdUncBlock *proto;
  size_t n, nf;          /* trial frames, series frames */
  int mk[9];             /* TRC index of dynamic marker k, −1 when not linearised */
  double fc[27];         /* the cut-offs linearised about, kinematics order: the
                            nominal's, then the median of the draws' GCV choices */
  double *g;             /* 27 × nf × 3 × NS: gx, gv, ga per coordinate (solve_g) */
  double *hp;            /* nf × 3 × NS: the same for the smoothed pronation */
  double *ga, *gb;       /* 27 × n: a_c, b_c (rad/m, TRC frame) */
  double *gf;            /* 27 × nf × NS: the response a of each series to coordinate
                            c's cut-off (linear_steps.c); NULL: none */
  double *gfb;           /* 27 × nf: its b, one per frame */
  double *gfs;           /* 27 × n: the a of the per-frame pronation refit */
  double *lfc;           /* n_draws × 27: ln of each draw's GCV choice (linear_choice.c) */
  double *s0;            /* nf × NS: the base's series at the cut-offs fc */
  double *sigs0;         /* n: its per-frame pronation refit */
  unsigned char *bad;    /* nf × NS: a step's analysis had no value */
  double *sig0;          /* n: the nominal's per-frame pronation; NULL: none */
  double *sigb;          /* n: the same refitted to the smoothed markers (the samples' base) */
  unsigned char *ppres;  /* n: its present frames */
  double fp;             /* Hz: its cut-off */
  int n_draws, n_blocks;
  double *part;          /* n_blocks × nf × NS × 2 partial sums of δs and δs² */
  atomic_int next_unit;  /* the steps' next unit (ad_unc_lin_steps) */
} LinCtx;

typedef struct {
  LinCtx *cx;
  int t, n_threads;
  int failed_marker; /* −1, or the TRC marker whose step failed */
  AdStatus status;
} LinJob;

/* Thread body of the steps: each job takes the next unit until none is
 * left: unit k < 9 marker k's coordinates (g, b), unit 9 the pronation
 * (h), unit 10 + c coordinate c's cut-off (gf, gfs). Every unit writes its
 * own part of cx: the result does not depend on the thread count. */
int ad_unc_lin_steps(void *arg);

/* The nominal's pronation signal (cx->sig0), the base's (cx->sigb), its
 * cut-off (cx->fp) and the refit's gains a_c (cx->ga, TRC frame). 0 when
 * the kinematics has no such step. */
int ad_unc_lin_nominal_pronation(LinCtx *cx, AdError *err);

/* n_threads jobs of fn (job t on thread t, the first on this one); the
 * first status that is not AD_OK. */
AdStatus ad_unc_lin_run_threads(LinJob *jobs, int nt, int (*fn)(void *));

/* Draw d's raw noise y (27 × n, coordinate 3k + c) and the present flags
 * of its markers pk (9 × n): the same for a given seed and d. */
void ad_unc_lin_noise(const LinCtx *cx, int d, double *y, unsigned char *pk);

/* The GCV choice of every draw (cx->lfc), and cx->fc set to their median
 * per coordinate (linear_choice.c). AD_ERR_DEGENERATE, AD_ERR_NOMEM. */
AdStatus ad_unc_lin_choices(LinCtx *cx, LinJob *jobs, int nt);

/* The origin of the cut-off steps (cx->s0, cx->sigs0): the base analysed
 * at the cut-offs fc, its pronation frozen at the base's. */
AdStatus ad_unc_lin_cut_origin(LinCtx *cx);

#endif
