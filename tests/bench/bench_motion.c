/* bench_motion.c — the motion-analysis benchmark (issue 4; DESIGN §6):
 *  1. the accuracy table: torque RMS error as % of each component's true
 *     range, virtual-lab trials (640×480 cameras calibrated from the
 *     cube's noisy views, markers reconstructed from noisy 2D tracks),
 *     0, 0.5, 1, 2 px, consistent vs raw kinematics, automatic (GCV
 *     quintic spline) vs fixed smoothing (the paper's 15 Hz spline; and
 *     the "plain pipeline": raw path with the best fixed Butterworth),
 *     mean over noise seeds, frames 0.5 s from either end;
 *  2. the time of a whole analysis of a 10 s, 60 Hz trial: reconstruction
 *     of 9 markers, then static trial → smoothing → poses → eq. 30 →
 *     derived kinematics (goal ≤ 2 ms, DESIGN §6).
 * The matrix of conditions (issue 9) is bench_kinematics_matrix.c.
 * Not a test: it prints figures. Run: build/tests/bench/bench-motion
 * [--quick | --timing]. */
#include "armdyn/analysis.h"
#include "armdyn/reconstruct.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char *const tnames[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                      "T21x2", "T32y2", "T32z2"};

/* CPU time of this process: the machine is shared, wall time is not a
 * measure of the code. */
static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
  AdDltCamera dlt[2];
  AdTrc *st, *dy;
  double *uv; /* dynamic 2D tracks */
} Lab;

static void make_lab(Lab *lab, const AdVlabTrial *t, double noise, unsigned seed)
{
  AdVlabCamera cams[2];
  ml_cameras(cams);
  AdRng rng;
  ad_rng_seed(&rng, seed);
  ml_calibrate(lab->dlt, cams, noise, &rng);
  lab->st = ml_reconstruct(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, lab->dlt, cams,
                           noise, &rng, 60.0, NULL);
  lab->dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, lab->dlt, cams, noise,
                           &rng, 60.0, &lab->uv);
}

static void free_lab(Lab *lab)
{
  ad_trc_free(lab->st);
  ad_trc_free(lab->dy);
  free(lab->uv);
}

/* Per-component RMS error, % of range; returns 0 when the analysis failed. */
static int errors(double pct[7], const AdVlabTrial *t, const Lab *lab, AdKinPath path,
                  AdSmoothOptions so)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = path;
  o.smooth = so;
  AdAnalysis *a = NULL;
  AdError err;
  if (ad_analysis_run(&a, lab->st, lab->dy, &o, &err) != AD_OK) {
    fprintf(stderr, "analysis failed: %s\n", err.message);
    return 0;
  }
  ml_torque_error(pct, a, t);
  ad_analysis_free(a);
  return 1;
}

typedef struct {
  const char *name;
  AdKinPath path;
  AdSmoothMethod method;
  int m;
  double fc; /* 0: search the best fixed cut-off (Butterworth) */
} Variant;

static void accuracy_table(const char *motion_name, const AdVlabTrial *t, int seeds)
{
  static const double noises[] = {0.0, 0.5, 1.0, 2.0};
  static const Variant variants[] = {
      {"consistent, GCV quintic (default)", AD_KIN_CONSISTENT, AD_SMOOTH_SPLINE_GCV, 3, 0},
      {"angle smoothing, GCV quintic (default before issue 9)", AD_KIN_ANGLE_SMOOTHING,
       AD_SMOOTH_SPLINE_GCV, 3, 0},
      {"consistent, GCV cubic", AD_KIN_CONSISTENT, AD_SMOOTH_SPLINE_GCV, 2, 0},
      {"consistent, fixed 15 Hz spline", AD_KIN_CONSISTENT, AD_SMOOTH_SPLINE_CUTOFF, 3, 15},
      {"consistent, fixed 6 Hz spline", AD_KIN_CONSISTENT, AD_SMOOTH_SPLINE_CUTOFF, 3, 6},
      {"raw, GCV quintic", AD_KIN_RAW, AD_SMOOTH_SPLINE_GCV, 3, 0},
      {"raw, fixed 15 Hz spline (paper)", AD_KIN_RAW, AD_SMOOTH_SPLINE_CUTOFF, 3, 15},
      {"raw, best fixed Butterworth", AD_KIN_RAW, AD_SMOOTH_BUTTERWORTH, 2, 0},
  };
  printf("\n## %s, %.0f s at 60 Hz, 640x480, mean of %d noise seeds\n\n", motion_name,
         (double)t->n_frames / 60.0, seeds);
  printf("| noise px | kinematics, smoothing |");
  for (int j = 0; j < 7; j++)
    printf(" %s |", tnames[j]);
  printf("\n|---|---|");
  for (int j = 0; j < 7; j++)
    printf("---|");
  printf("\n");
  for (size_t ni = 0; ni < sizeof noises / sizeof noises[0]; ni++) {
    Lab labs[8];
    int ns = noises[ni] == 0.0 ? 1 : seeds;
    for (int s = 0; s < ns; s++)
      make_lab(&labs[s], t, noises[ni], 1000u + (unsigned)s);
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
      const Variant *var = &variants[v];
      double best_fc = var->fc, mean[7] = {0};
      /* The plain pipeline is given its best cut-off (by hindsight, as in
       * DESIGN §6: mean error over components minimal). */
      double fcs[] = {1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12, 15};
      int nfc = var->fc > 0 ? 1 : (int)(sizeof fcs / sizeof fcs[0]);
      double best_score = HUGE_VAL;
      for (int k = 0; k < nfc; k++) {
        double fc = var->fc > 0 ? var->fc : fcs[k];
        AdSmoothOptions so = ad_smooth_default_options();
        so.method = var->method;
        so.spline_m = var->m;
        so.cutoff_hz = fc;
        double acc[7] = {0}, pct[7];
        int ok = 1;
        for (int s = 0; s < ns && ok; s++) {
          ok = errors(pct, t, &labs[s], var->path, so);
          for (int j = 0; j < 7; j++)
            acc[j] += pct[j] / ns;
        }
        double score = 0;
        for (int j = 0; j < 7; j++)
          score += acc[j];
        if (ok && score < best_score) {
          best_score = score;
          best_fc = fc;
          memcpy(mean, acc, sizeof mean);
        }
      }
      printf("| %.1f | %s", noises[ni], var->name);
      if (var->fc == 0 && var->method == AD_SMOOTH_BUTTERWORTH)
        printf(" (%.0f Hz)", best_fc);
      printf(" |");
      for (int j = 0; j < 7; j++)
        printf(" %.2f |", mean[j]);
      printf("\n");
      fflush(stdout);
    }
    for (int s = 0; s < ns; s++)
      free_lab(&labs[s]);
  }
}

static void timing(const AdVlabTrial *t)
{
  Lab lab;
  make_lab(&lab, t, 0.5, 99);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  const char *label[3] = {"consistent (default)", "raw", "angle smoothing (before issue 9)"};
  const AdKinPath pth[3] = {AD_KIN_CONSISTENT, AD_KIN_RAW, AD_KIN_ANGLE_SMOOTHING};
  for (int p = 0; p < 3; p++) {
    o.path = pth[p];
    double best = HUGE_VAL, best_rec = HUGE_VAL;
    for (int rep = 0; rep < 40; rep++) {
      AdTrc *tr = ad_trc_new(t->n_frames, 9, 60.0);
      AdProtocol pr = ad_protocol_default();
      for (size_t k = 0; k < 9; k++)
        ad_trc_set_name(tr, k, pr.name[AD_MK_DYNAMIC + (int)k]);
      AdReconOptions ro = ad_recon_default_options();
      double t0 = now_s();
      ad_recon_trial(tr, NULL, NULL, lab.dlt, 2, lab.uv, &ro, NULL);
      double t1 = now_s();
      AdAnalysis *a = NULL;
      AdError err;
      if (ad_analysis_run(&a, lab.st, tr, &o, &err) != AD_OK)
        fprintf(stderr, "analysis failed: %s\n", err.message);
      double t2 = now_s();
      ad_analysis_free(a);
      ad_trc_free(tr);
      best_rec = fmin(best_rec, t1 - t0);
      best = fmin(best, t2 - t0);
    }
    printf("whole analysis of a %.0f s, 60 Hz trial, %s: %.2f ms (reconstruction %.2f ms; "
           "CPU time, best of 40; goal <= 2 ms)\n",
           (double)t->n_frames / 60.0, label[p], best * 1e3, best_rec * 1e3);
  }
  free_lab(&lab);
}

int main(int argc, char **argv)
{
  int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
  int timing_only = argc > 1 && strcmp(argv[1], "--timing") == 0;
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion lift, rnd;
  AdError err;
  ad_motion_lift(&lift, s.model.alpha, 6.0, &err);
  ad_motion_random(&rnd, 3, 10.0, &err);
  AdVlabTrial *tl = NULL, *tr = NULL;
  if (ad_vlab_trial_new(&tl, &s, &lift, 60.0, 360, 30, &err) != AD_OK ||
      ad_vlab_trial_new(&tr, &s, &rnd, 60.0, 600, 30, &err) != AD_OK) {
    fprintf(stderr, "virtual trial: %s\n", err.message);
    return 1;
  }
  printf("# motion-analysis benchmark: torque RMS error, %% of the true range\n");
  timing(tr);
  if (timing_only) {
    ad_vlab_trial_free(tl);
    ad_vlab_trial_free(tr);
    return 0;
  }
  accuracy_table("lift-and-lower (paper, sagittal)", tl, quick ? 1 : 3);
  accuracy_table("random 3D motion", tr, quick ? 1 : 3);
  ad_vlab_trial_free(tl);
  ad_vlab_trial_free(tr);
  return 0;
}
