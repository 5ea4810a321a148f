/* bench_speed_trial.h — the trial bench-kinematics and bench-rts-speed time
 * (DESIGN §6: a 10 s, 60 Hz trial): the virtual lab's random motion (seed
 * 3), 10 s at 60 Hz, markers seen by the two 640×480 cameras with 0.5 px
 * of noise (calibration seed 99) and reconstructed once; and the analysis
 * options both use (the paper's anthropometry). Header-only, for the
 * benchmarks. */
#ifndef AD_BENCH_SPEED_TRIAL_H
#define AD_BENCH_SPEED_TRIAL_H

#include "armdyn/analysis.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"

#include <stdio.h>
#include <time.h>

/* CPU time of the process, s. */
static inline double bs_cpu_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* 1 when both TRC contents were made, else 0 with everything freed. */
static inline int bs_trial_made(AdVlabTrial **t, AdTrc **st, AdTrc **dy)
{
  if (!*st || !*dy) {
    fprintf(stderr, "out of memory\n");
    ad_trc_free(*st);
    ad_trc_free(*dy);
    ad_vlab_trial_free(*t);
    return 0;
  }
  return 1;
}

/* The trial and its static and dynamic TRC contents; 0 (message on
 * stderr, nothing to free) when it could not be made. */
static inline int bs_trial(AdVlabTrial **t, AdTrc **st, AdTrc **dy)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion rnd;
  AdError err;
  ad_motion_random(&rnd, 3, 10.0, &err);
  *t = NULL;
  *st = *dy = NULL;
  if (ad_vlab_trial_new(t, &s, &rnd, 60.0, 600, 30, &err) != AD_OK) {
    fprintf(stderr, "virtual trial: %s\n", err.message);
    return 0;
  }
  AdVlabCamera cams[2];
  AdDltCamera dlt[2];
  AdRng rng;
  ml_cameras(cams);
  ad_rng_seed(&rng, 99);
  ml_calibrate(dlt, cams, 0.5, &rng);
  *st = ml_reconstruct((*t)->static_markers, (*t)->n_static, AD_MK_N_ROLES, 0, dlt, cams, 0.5,
                       &rng, 60.0, NULL);
  *dy = ml_reconstruct((*t)->markers, (*t)->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, 0.5, &rng,
                       60.0, NULL);
  return bs_trial_made(t, st, dy);
}

/* The trial bench-uncertainty times (its 3D mode): the virtual lab's random
 * motion of seed 7, 10 s at 60 Hz, the static and dynamic markers with
 * 1 mm of isotropic Gaussian noise per coordinate (seed 5). DESIGN §6's
 * bar is on realistic (noisy) input; 0 as bs_trial. */
static inline int bs_trial_noisy(AdVlabTrial **t, AdTrc **st, AdTrc **dy)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdError err;
  *t = NULL;
  *st = *dy = NULL;
  if (ad_motion_random(&mo, 7, 10.0, &err) != AD_OK ||
      ad_vlab_trial_new(t, &s, &mo, 60.0, 600, 30, &err) != AD_OK) {
    fprintf(stderr, "virtual trial: %s\n", err.message);
    return 0;
  }
  AdRng rng;
  ad_rng_seed(&rng, 5);
  *st = ml_trc_3d((*t)->static_markers, 30, AD_MK_N_ROLES, 0, 1e-3, &rng, 60.0);
  *dy = ml_trc_3d((*t)->markers, 600, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0);
  return bs_trial_made(t, st, dy);
}

static inline AdAnalysisOptions bs_options(AdKinPath path)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = path;
  return o;
}

#endif
