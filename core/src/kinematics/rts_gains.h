/* rts_gains.h — private: the RTS filter's recorded gains (rts_gains.c)
 * for rts_smoother.c. Not installed.
 */
#ifndef ARMDYN_RTS_GAINS_H
#define ARMDYN_RTS_GAINS_H

#include "rts_internal.h"

/* Longest trial whose gains are recorded (frames; about 3.7 kB each and
 * 2.5 kB more with the fits, so 37 MB; 100 s at 60 Hz): a longer one's
 * samples run the whole filter. */
#define RTS_GAINS_MAX_FRAMES 6000

/* The chord's stop (rts_gains_fit.c): a step below RTS_GAINS_FIT_REL of
 * the fit's standard deviation (rts_measure.c's RTS_FIT_REL rule), within
 * RTS_GAINS_ITERS steps. */
#define RTS_GAINS_FIT_REL 0.1
#define RTS_GAINS_ITERS 4

/* One measured frame's fit in the recording run (rts_gains_fit.c). */
typedef struct {
  AdQuat e1;                             /* the arm's orientation */
  double z[RTS_NZ], r[RTS_NZ * RTS_NZ];  /* RtsMeas's */
  double jac[3 * AD_N_DYN_MARKERS * KIN_NV]; /* J at the fit (a missing marker's rows 0) */
  double fac[KIN_NV * KIN_NV];           /* chol7 of JᵀJ */
  unsigned char pr[AD_N_DYN_MARKERS];    /* the markers present */
} RtsGainsFit;

struct AdRtsGains {
  size_t n, first, last, nan; /* frames; the first and last measured; anchors (+ 1) */
  double *w, *l;              /* per frame W (Z × NS) and L (Z × Z) */
  double *pp;                 /* per anchor slot P⁻ (NP); slot nan: the start */
  double *qf;                 /* per frame q qw (Z) */
  unsigned char *have, *upd;  /* per frame: measured; updated */
  RtsGainsFit *fit;           /* per frame (rts_gains_fit.c); NULL: not recorded */
  const AdRtsGains *fits_of;  /* NULL, or the gains whose fits these take (ad_rts_gains_new_sharing) */
  AdQuat e_ref;               /* the recording run's reference orientation */
  double sigma2;              /* and its marker noise variance (m²) */
  long n_fit;                 /* its measured frames */
};

/* Records into g the gains of the filter over z[0..n) with process noise
 * q (times qw's row per frame when qw is not NULL) and measurement scale sc
 * (rts_filter_smooth_tv's arguments). 0 (g left empty) when out of memory,
 * too long, or no frame measured. */
int rts_gains_record(AdRtsGains *g, const RtsMeas *z, size_t n, const double q[RTS_NZ],
                     const double *qw, const double sc[RTS_NZ]);

/* rts_filter_smooth_tv's output (xs, *first, *last) from z with g's gains:
 * the linear recursion only. 0 (nothing written) when g holds another
 * trial's length, z is measured in other frames than g's, or out of memory. */
int rts_gains_smooth(double *xs, size_t *first, size_t *last, const AdRtsGains *g,
                     const RtsMeas *z, size_t n);

/* Records into g (after rts_gains_record) each measured frame's fit of
 * the run: z, e_ref, sigma2 and n_fit as rts_measure gave them, for model
 * m, static trial st and marker trial mt. 0 (no fits kept) when out of memory. */
int rts_gains_record_fit(AdRtsGains *g, const RtsMeas *z, AdQuat e_ref, double sigma2, long n_fit,
                         const AdModel *m, const AdStaticTrial *st, const AdMarkerTrial *mt);

/* rts_measure's output for another trial mt (and model m, static trial
 * st) from g's fits: per frame Gauss–Newton from the recorded pose with the
 * recorded J kept (the chord), until the step is below RTS_GAINS_FIT_REL
 * of the fit's standard deviation; e_ref, sigma2, the measured frames and their r
 * the recorded ones. Returns n_fit; 0 when mt has other markers present or
 * another length, or the chord does not settle within RTS_GAINS_ITERS
 * steps in some frame (then rts_measure: the whole fit). */
long rts_gains_measure(RtsMeas *z, AdQuat *e_ref, double *sigma2, const AdRtsGains *g,
                       const AdModel *m, const AdStaticTrial *st, const AdMarkerTrial *mt);

#endif
