/* bench_kinematics_matrix.c — the accuracy matrix of the motion analysis
 * (issue 9; DESIGN §6): torque RMS error in % of each component's true
 * range (frames 0.5 s or more from either end) of three kinematics paths —
 * the default (consistent: smoothed markers, joint-space fit and
 * projection), raw (the paper's) and angle smoothing (the default before
 * issue 9) — over
 *   motions: 10 of ArmDyn's random motions (sines on its Cardan angles),
 *            10 random motions with a rotation-vector shoulder (sines on
 *            the arm's rotation vector: an independent parametrisation),
 *            the paper's lift, a forward reach, a sideways reach to 90°
 *            of abduction (the shoulder's Cardan gimbal lock);
 *   noise:   pixel noise through the two 640×480 cameras (0.5, 1, 2 px;
 *            cube calibration with the same noise), isotropic 3D noise on
 *            the dynamic markers (1, 3 mm; static trial exact);
 *   clusters: radius 2, 3, 5 cm, markers at 25/55/80 % of each segment;
 *   lengths: 2 s and 10 s at 60 Hz.
 * Printed per noise model: worst and median per component and path, how
 * often and by how much the default loses to raw and to the better of the
 * other two, and the DESIGN §6 check at 0.5 px on the worst motion — each
 * with two measures: the RMS error in % of the component's own true range
 * (issue 9's) and in % of the range of its joint's net moment vector
 * (joint_metric.h, the one DESIGN §6's limits apply to: see README); then
 * a summary of the default path (worst with its condition, median) under
 * both. bench_kinematics_matrix_cells.c takes the worst cells apart.
 * Static trials of 120 frames (2 s, the analysis's AD_STATIC_MIN_S; 30 =
 * 0.5 s until 2026-12-17: --static-frames 30 runs with those again; with the
 * fc⁻⁵ acceleration weights of that time it printed the old matrix's bytes).
 * --means DRAWS: bench_kinematics_matrix_means.c (the bar on the
 * means over noise draws).
 * Not a test. Run: build/tests/bench/bench-kinematics-matrix [--quick]
 * [--static-frames N] [--means DRAWS]; with
 * MATRIX_LIST=1 it lists on stderr every condition-component where the
 * default is more than 1.5 × raw (MATRIX_LIST=1.1: more than 1.1 ×); with
 * MATRIX_DIGITS=4 the per-noise tables print 4 decimals (to compare two
 * builds' cells closer than 0.01). */
#include "armdyn/analysis.h"
#include "bench_kinematics_matrix_cells.h"
#include "joint_metric.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NPATH = 4, NMOT = 23 };
static const AdKinPath paths[NPATH] = {AD_KIN_CONSISTENT, AD_KIN_RAW, AD_KIN_ANGLE_SMOOTHING,
                                       AD_KIN_RTS};
static const char *const pname[NPATH] = {"default", "raw", "angle smoothing", "rts"};

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* ml_analyse with both metrics: pct in % of each component's own range,
 * jpct in % of its joint's net-moment range (joint_metric.h). */
static int analyse2(double pct[7], double jpct[7], const AdVlabTrial *t, const AdTrc *st,
                    const AdTrc *dy, AdKinPath path)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = path;
  AdAnalysis *a = NULL;
  if (ad_analysis_run(&a, st, dy, &o, NULL) != AD_OK)
    return 0;
  ml_torque_error(pct, a, t);
  int ok = jm_torque_error(jpct, a, t);
  ad_analysis_free(a);
  return ok;
}

/* The tables' decimals: 2, or MATRIX_DIGITS (1–6) to compare two builds'
 * cells closer than the printed 0.01. */
static int table_digits = 2;

/* One noise level's table: worst and median over the conditions of each
 * path and component, e[((ni·NPATH + path)·cap + condition)·7 + component]. */
static void print_table(const double *e, int ni, size_t cap, size_t nc)
{
  mc_table_head("| path | stat |", 2);
  for (int p = 0; p < NPATH; p++)
    for (int stat = 0; stat < 2; stat++) {
      printf("| %s | %s |", pname[p], stat ? "median" : "worst");
      for (int j = 0; j < 7; j++) {
        double col[NMOT * 6];
        for (size_t c = 0; c < nc; c++)
          col[c] = e[((size_t)(ni * NPATH + p) * cap + c) * 7 + (size_t)j];
        qsort(col, nc, sizeof col[0], cmp);
        printf(" %.*f |", table_digits, stat ? col[nc / 2] : col[nc - 1]);
      }
      printf("\n");
    }
}

int main(int argc, char **argv)
{
  const char *digits = getenv("MATRIX_DIGITS");
  if (digits && atoi(digits) >= 1 && atoi(digits) <= 6)
    table_digits = atoi(digits);
  int quick = 0, means = 0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--quick") == 0)
      quick = 1;
    else if (strcmp(argv[i], "--static-frames") == 0 && i + 1 < argc && atoi(argv[i + 1]) > 0)
      mc_static_frames = (size_t)atoi(argv[++i]);
    else if (strcmp(argv[i], "--means") == 0 && i + 1 < argc && atoi(argv[i + 1]) > 0)
      means = atoi(argv[++i]);
    else {
      fprintf(stderr, "usage: %s [--quick] [--static-frames N] [--means DRAWS]\n", argv[0]);
      return 2;
    }
  }
  if (means)
    return mc_means_experiment(means, quick);
  static const double noise[5] = {0.5, 1.0, 2.0, 1.0, 3.0}; /* px ×3, mm ×2 */
  static const double radii[3] = {0.02, 0.03, 0.05};
  static const double lengths[2] = {2.0, 10.0};
  int nmot = quick ? 4 : NMOT;
  static const int quick_mot[4] = {0, 12, 20, 22};
  size_t cap = (size_t)NMOT * 3 * 2;
  double *err = malloc(sizeof(double) * 5 * cap * NPATH * 7);
  double *jerr = malloc(sizeof(double) * 5 * cap * NPATH * 7);
  /* the condition of each (noise, path, component) worst case, both metrics */
  static char worst_own[5][NPATH][7][80], worst_joint[5][NPATH][7][80];
  double wv_own[5][NPATH][7], wv_joint[5][NPATH][7];
  /* the same conditions, short: motion class, radius cm, length s */
  static char wshort[2][5][7][32];
  memset(wv_own, 0, sizeof wv_own);
  memset(wv_joint, 0, sizeof wv_joint);
  double worst_design[7] = {0};
  /* Worst error of the default per motion class (5) and length (2). */
  static const char *const cname[5] = {"random (Cardan)", "random (rotation vector)", "lift",
                                       "reach", "sideways reach to 90 deg"};
  double cls[5][5][2][7], cls_rts[5][5][2][7], cls_joint[5][5][2][7];
  memset(cls_joint, 0, sizeof cls_joint);
  /* default path, per noise model: median of each metric */
  double med[2][5][7];
  memset(cls, 0, sizeof cls);
  memset(cls_rts, 0, sizeof cls_rts);
  const char *worst_design_motion[7] = {0};
  printf("# kinematics accuracy matrix: torque RMS error, %% of the true range; static trials "
         "of %zu frames (%.2f s)\n",
         mc_static_frames, (double)mc_static_frames / 60.0);
  for (int ni = 0; ni < 5; ni++) {
    size_t nc = 0;
    int lose_raw = 0, lose_best = 0, comps = 0, lose_as_j[7] = {0};
    double worst_ratio_raw = 0.0, worst_ratio_best = 0.0;
    /* The RTS path (index 3) against the better of raw and angle smoothing,
     * and against the default. */
    int rts_lose_best = 0, rts_lose_def = 0, rts_win_def = 0;
    double rts_worst_best = 0.0, rts_worst_def = 0.0;
    /* Against raw, only components whose true range is at least floor_nm. */
    static const double floor_nm[3] = {0.5, 1.0, 2.0};
    int lose_floor[2][3] = {{0}}, comps_floor[2][3] = {{0}};
    double worst_floor[2][3] = {{0}};
    for (int mi = 0; mi < nmot; mi++) {
      int k = quick ? quick_mot[mi] : mi;
      for (int ri = 0; ri < 3; ri++)
        for (int li = 0; li < 2; li++) {
          AdVlabSubject s;
          mc_subject(&s, radii[ri]);
          const char *name = "";
          AdVlabTrial *t = mc_matrix_trial(&s, k, lengths[li], &name);
          if (!t) {
            fprintf(stderr, "motion %d: no trial\n", k);
            continue;
          }
          AdRng rng;
          ad_rng_seed(&rng, 1000u + (uint64_t)(100 * ni + 10 * ri + li) + (uint64_t)k * 7919u);
          AdTrc *st, *dy;
          mc_measure(&st, &dy, t, noise[ni], ni < 3, &rng);
          double pct[NPATH][7], jpct[NPATH][7];
          for (int p = 0; p < NPATH; p++)
            if (!analyse2(pct[p], jpct[p], t, st, dy, paths[p]))
              for (int j = 0; j < 7; j++)
                pct[p][j] = jpct[p][j] = HUGE_VAL;
          for (int p = 0; p < NPATH; p++)
            for (int j = 0; j < 7; j++) {
              size_t at = ((size_t)(ni * NPATH + p) * cap + nc) * 7 + (size_t)j;
              err[at] = pct[p][j];
              jerr[at] = jpct[p][j];
              static const char *const sname[5] = {"Cardan", "rot-vec", "lift", "reach",
                                                   "sideways"};
              int cj = k < 10 ? 0 : k < 20 ? 1 : k - 18;
              if (p == 0 && !(pct[p][j] <= wv_own[ni][p][j]))
                snprintf(wshort[0][ni][j], sizeof wshort[0][0][0], "%s %.0f/%.0f", sname[cj],
                         radii[ri] * 100.0, lengths[li]);
              if (p == 0 && !(jpct[p][j] <= wv_joint[ni][p][j]))
                snprintf(wshort[1][ni][j], sizeof wshort[0][0][0], "%s %.0f/%.0f", sname[cj],
                         radii[ri] * 100.0, lengths[li]);
              if (!(pct[p][j] <= wv_own[ni][p][j])) {
                wv_own[ni][p][j] = pct[p][j];
                snprintf(worst_own[ni][p][j], sizeof worst_own[0][0][0], "%s, %.0f cm, %.0f s",
                         name, radii[ri] * 100.0, lengths[li]);
              }
              if (!(jpct[p][j] <= wv_joint[ni][p][j])) {
                wv_joint[ni][p][j] = jpct[p][j];
                snprintf(worst_joint[ni][p][j], sizeof worst_joint[0][0][0],
                         "%s, %.0f cm, %.0f s", name, radii[ri] * 100.0, lengths[li]);
              }
            }
          double range[7];
          ml_torque_range(range, t);
          for (int j = 0; j < 7; j++)
            for (int fl = 0; fl < 3; fl++)
              if (range[j] >= floor_nm[fl]) {
                double rr = pct[0][j] / pct[1][j];
                comps_floor[li][fl]++;
                lose_floor[li][fl] += rr > 1.1;
                worst_floor[li][fl] = fmax(worst_floor[li][fl], rr);
              }
          for (int j = 0; j < 7; j++) {
            double best = fmin(pct[1][j], pct[2][j]);
            double rr = pct[0][j] / pct[1][j], rb = pct[0][j] / best;
            comps++;
            lose_raw += rr > 1.1;
            lose_best += rb > 1.1;
            lose_as_j[j] += pct[0][j] > 1.1 * pct[2][j];
            worst_ratio_raw = fmax(worst_ratio_raw, rr);
            worst_ratio_best = fmax(worst_ratio_best, rb);
            rts_lose_best += pct[3][j] > 1.1 * best;
            rts_worst_best = fmax(rts_worst_best, pct[3][j] / best);
            rts_lose_def += pct[3][j] > 1.1 * pct[0][j];
            rts_win_def += pct[3][j] < pct[0][j];
            rts_worst_def = fmax(rts_worst_def, pct[3][j] / pct[0][j]);
            int ci = k < 10 ? 0 : k < 20 ? 1 : k - 18;
            cls[ni][ci][li][j] = fmax(cls[ni][ci][li][j], pct[0][j]);
            cls_joint[ni][ci][li][j] = fmax(cls_joint[ni][ci][li][j], jpct[0][j]);
            cls_rts[ni][ci][li][j] = fmax(cls_rts[ni][ci][li][j], pct[3][j]);
            if (rr > (getenv("MATRIX_LIST") && atof(getenv("MATRIX_LIST")) > 1.0
                          ? atof(getenv("MATRIX_LIST")) : 1.5) && getenv("MATRIX_LIST"))
              fprintf(stderr,
                      "%s %.1f: %s r=%.0f mm %.0f s %s default %.2f raw %.2f (x%.2f), range "
                      "%.2f N m\n",
                      ni < 3 ? "px" : "mm", noise[ni], name, radii[ri] * 1e3, lengths[li],
                      mc_tnames[j], pct[0][j], pct[1][j], rr, range[j]);
            if (ni == 0 && pct[0][j] > worst_design[j]) {
              worst_design[j] = pct[0][j];
              worst_design_motion[j] = name;
            }
          }
          nc++;
          ad_trc_free(st);
          ad_trc_free(dy);
          ad_vlab_trial_free(t);
        }
    }
    printf("\n## %s %.1f %s: %zu conditions (motions x cluster radii x lengths)\n\n",
           ni < 3 ? "pixel noise" : "3D marker noise", noise[ni], ni < 3 ? "px, 640x480" : "mm",
           nc);
    print_table(err, ni, cap, nc);
    for (int mt = 0; mt < 2; mt++)
      for (int j = 0; j < 7; j++) {
        double col[NMOT * 6];
        for (size_t c = 0; c < nc; c++)
          col[c] = (mt ? jerr : err)[((size_t)(ni * NPATH) * cap + c) * 7 + (size_t)j];
        qsort(col, nc, sizeof col[0], cmp);
        med[mt][ni][j] = col[nc / 2];
      }
    printf("\nthe same, RMS error in %% of the range of the joint's net moment vector "
           "(joint_metric.h; shoulder T10*, elbow T12y1 and T21x2, wrist T32*):\n\n");
    print_table(jerr, ni, cap, nc);
    printf("\nworst condition of the default per component (own range | joint):\n");
    for (int j = 0; j < 7; j++)
      printf("  %s: %.2f %% (%s) | %.2f %% (%s)\n", mc_tnames[j], wv_own[ni][0][j],
             worst_own[ni][0][j], wv_joint[ni][0][j], worst_joint[ni][0][j]);
    printf("\ndefault > 1.1 x raw on %d of %d components (worst ratio %.2f); > 1.1 x the better "
           "of raw and angle smoothing on %d (worst ratio %.2f)\n",
           lose_raw, comps, worst_ratio_raw, lose_best, worst_ratio_best);
    printf("rts > 1.1 x the better of raw and angle smoothing on %d of %d components (worst ratio "
           "%.2f); rts > 1.1 x default on %d, below the default on %d (worst ratio rts/default "
           "%.2f)\n",
           rts_lose_best, comps, rts_worst_best, rts_lose_def, rts_win_def, rts_worst_def);
    for (int li = 0; li < 2; li++)
      for (int fl = 0; fl < 3; fl++)
        printf("%.0f s trials, components with a true range >= %.1f N m: default > 1.1 x raw on "
               "%d of %d (worst ratio %.2f)\n",
               lengths[li], floor_nm[fl], lose_floor[li][fl], comps_floor[li][fl],
               worst_floor[li][fl]);
    printf("default > 1.1 x angle smoothing, per component:");
    for (int j = 0; j < 7; j++)
      printf(" %s %d", mc_tnames[j], lose_as_j[j]);
    printf(" (of %zu)\n", nc);
    printf("\nworst of the default per motion and length:\n\n");
    mc_table_head("| motion | length |", 2);
    for (int ci = 0; ci < 5; ci++)
      for (int li = 0; li < 2; li++) {
        printf("| %s | %.0f s |", cname[ci], lengths[li]);
        for (int j = 0; j < 7; j++)
          printf(" %.2f |", cls[ni][ci][li][j]);
        printf("\n");
      }
    printf("\nworst of rts per motion and length:\n\n");
    for (int ci = 0; ci < 5; ci++)
      for (int li = 0; li < 2; li++) {
        printf("| %s | %.0f s |", cname[ci], lengths[li]);
        for (int j = 0; j < 7; j++)
          printf(" %.2f |", cls_rts[ni][ci][li][j]);
        printf("\n");
      }
    fflush(stdout);
  }
  printf("\nDESIGN §6 at 0.5 px, worst condition of the default (limit 2 %% for T10y1, T12y1; "
         "5 %% for T21x2, T32y2, T32z2):");
  for (int j = 0; j < 7; j++)
    printf(" %s %.2f (%s)", mc_tnames[j], worst_design[j], worst_design_motion[j] ? worst_design_motion[j] : "-");
  /* The summary the README quotes: default path, both metrics. */
  static const char *const noise_name[5] = {"0.5 px", "1 px", "2 px", "1 mm", "3 mm"};
  printf("\n## summary, default path: worst (its condition) and median over the matrix\n\n");
  mc_table_head("| noise | metric | stat |", 3);
  for (int ni = 0; ni < 5; ni++)
    for (int mt = 0; mt < 2; mt++) {
      printf("| %s | %s | worst |", noise_name[ni], mt ? "joint" : "own range");
      for (int j = 0; j < 7; j++)
        printf(" %.2f |", mt ? wv_joint[ni][0][j] : wv_own[ni][0][j]);
      printf("\n| %s | %s | median |", noise_name[ni], mt ? "joint" : "own range");
      for (int j = 0; j < 7; j++)
        printf(" %.2f |", med[mt][ni][j]);
      printf("\n");
    }
  printf("\nworst conditions (motion, cluster radius cm / length s):\n\n");
  mc_table_head("| noise | metric |", 2);
  for (int ni = 0; ni < 5; ni++)
    for (int mt = 0; mt < 2; mt++) {
      printf("| %s | %s |", noise_name[ni], mt ? "joint" : "own range");
      for (int j = 0; j < 7; j++)
        printf(" %s |", wshort[mt][ni][j]);
      printf("\n");
    }
  printf("\nworst of the default over the 10 s trials only (own range | joint):\n");
  for (int ni = 0; ni < 5; ni++) {
    printf("  %s:", noise_name[ni]);
    for (int j = 0; j < 7; j++) {
      double wo = 0.0, wj = 0.0;
      for (int ci = 0; ci < 5; ci++) {
        wo = fmax(wo, cls[ni][ci][1][j]);
        wj = fmax(wj, cls_joint[ni][ci][1][j]);
      }
      printf(" %s %.2f | %.2f;", mc_tnames[j], wo, wj);
    }
    printf("\n");
  }
  printf("\nDESIGN §6 at 0.5 px, per joint (joint_metric.h), worst condition of the default:");
  for (int j = 0; j < 7; j++)
    printf(" %s %.2f (%s)", mc_tnames[j], wv_joint[0][0][j], worst_joint[0][0][j]);
  printf("\n");
  free(err);
  free(jerr);
  return 0;
}
