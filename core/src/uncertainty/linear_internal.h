/* linear_internal.h — private: what the two files of the first-order
 * method share (linear_steps.c: the finite-difference steps and the
 * pronation step's nominal signals; linear_bands.c: the draws through the
 * linearised model and the entry point, ad_unc_linear_marker_var). The
 * model is described at the top of linear_bands.c. */
#ifndef ARMDYN_LINEAR_INTERNAL_H
#define ARMDYN_LINEAR_INTERNAL_H

#include "unc_internal.h"

/* Half-amplitude of the difference steps, m or rad (0.2 mm: far below the
 * noise, far above the pose fit's tolerance). */
#define LIN_EPS 2e-4
/* Draws per partial sum (the sums are added in draw order: the result does
 * not depend on the thread count). */
#define LIN_BLOCK 25

typedef struct {
  const AdUncBlock *proto;
  size_t n, nf;          /* trial frames, series frames */
  int mk[9];             /* TRC index of dynamic marker k, −1 when not linearised */
  double fc[27];         /* the nominal's cut-offs, kinematics order */
  double *g;             /* 27 × nf × 3 × NS: gx, gv, ga per coordinate (solve_g) */
  double *hp;            /* nf × 3 × NS: the same for the smoothed pronation */
  double *ga, *gb;       /* 27 × n: a_c, b_c (rad/m, TRC frame) */
  unsigned char *bad;    /* nf × NS: a step's analysis had no value */
  double *sig0;          /* n: the nominal's per-frame pronation; NULL: none */
  double *sigb;          /* n: the same refitted to the smoothed markers (the samples' base) */
  unsigned char *ppres;  /* n: its present frames */
  double fp;             /* Hz: its cut-off */
  int n_draws, n_blocks;
  double *part;          /* n_blocks × nf × NS × 2 partial sums of δs and δs² */
} LinCtx;

typedef struct {
  LinCtx *cx;
  int t, n_threads;
  int failed_marker; /* −1, or the TRC marker whose step failed */
  AdStatus status;
} LinJob;

/* Thread body of the steps: job t runs units k ≡ t (mod n_threads), unit
 * k < 9 marker k's coordinates (g, b), unit 9 the pronation (h). */
int ad_unc_lin_steps(void *arg);

/* The nominal's pronation signal (cx->sig0), the base's (cx->sigb), its
 * cut-off (cx->fp) and the refit's gains a_c (cx->ga, TRC frame). 0 when
 * the kinematics has no such step. */
int ad_unc_lin_nominal_pronation(LinCtx *cx, AdError *err);

#endif
