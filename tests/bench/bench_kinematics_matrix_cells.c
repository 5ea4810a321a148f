/* bench_kinematics_matrix_cells.c — why the accuracy matrix's worst cells
 * (bench_kinematics_matrix.c, issue 9) miss DESIGN §6. For the lift, the
 * forward reach or the sideways reach to 90° of abduction, every cluster
 * radius and length, it prints per torque component the true range (N·m),
 * the RMS error (N·m), the error in % of the component's own range (the
 * matrix's first measure) and of its joint's net-moment range
 * (joint_metric.h), the "leak" — the true net joint moment split along the
 * ESTIMATED axes, minus the truth: what a frame error alone gives — and
 * what is left, and the error in the frames 0.5–1 s from either end; with
 * the markers' 3D error per segment (and per axis for the upper arm), gaps,
 * markers outside the calibrated cube, and the arm frame's error (static
 * trial; mean and SD over the frames). The same trial is analysed with the
 * measurement taken apart: exact cameras, a noisy calibration alone, noisy
 * pixels alone, both (the matrix's draw), 1 mm and 2.3 mm of isotropic 3D
 * noise, 0.5 px with an exact static trial, and with a static trial of 300
 * frames (the others: mc_static_frames, 120 = 2 s; --static-frames N before
 * the other arguments sets it). It also checks the virtual lab's truth: its q̇, q̈ against central
 * differences, its torques against the Newton–Euler oracle.
 * bench_kinematics_matrix_experiments.c adds --ends, --cutoffs, --spread.
 * Not a test. Run: build/tests/bench/bench-kinematics-matrix-cells [motion]
 * (motion 20 lift, 21 reach, 22 sideways reach; default 20 and 22), or
 * build/tests/bench/bench-kinematics-matrix-cells --ends|--cutoffs|--spread|--static [draws]
 * (--static: bench_kinematics_static_length.c), or --rts-oracle | --rts-spread [draws]
 * (bench_kinematics_rts_oracle.c), or --loss-cause [draws]
 * (bench_kinematics_loss_cause.c). */
#include "bench_kinematics_matrix_cells.h"

#include "armdyn/analysis.h"
#include "joint_metric.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static AdVlabTrial *make_trial(const AdVlabSubject *s, int k, double dur)
{
  return mc_trial(s, k, dur, 0.0);
}

/* Largest |central difference of x − dx| over the interior frames, relative
 * to the RMS of dx (x, dx: n × AD_NQ). */
static double fd_check(const double *x, const double *dx, size_t n, double rate)
{
  double worst = 0.0, ss = 0.0;
  for (size_t f = 0; f < n * AD_NQ; f++)
    ss += dx[f] * dx[f];
  double rms = sqrt(ss / (double)(n * AD_NQ));
  for (size_t f = 2; f + 2 < n; f++)
    for (int i = 0; i < AD_NQ; i++) {
      /* 5-point derivative */
      double d = (x[(f - 2) * AD_NQ + i] - 8.0 * x[(f - 1) * AD_NQ + i] +
                  8.0 * x[(f + 1) * AD_NQ + i] - x[(f + 2) * AD_NQ + i]) * rate / 12.0;
      worst = fmax(worst, fabs(d - dx[f * AD_NQ + (size_t)i]));
    }
  return worst / rms;
}

/* RMS 3D error (mm) of segment g's 3 dynamic markers of dy against the
 * truth, and the number of missing marker-frames. */
static double marker_err(const AdTrc *dy, const AdVlabTrial *t, int g, size_t *gaps,
                         double axis[3])
{
  double ss = 0.0, sa[3] = {0, 0, 0};
  size_t k = 0;
  for (size_t f = 0; f < t->n_frames; f++)
    for (int m = 3 * g; m < 3 * g + 3; m++) {
      if (!ad_trc_is_valid(dy, f, (size_t)m)) {
        (*gaps)++;
        continue;
      }
      AdVec3 p = ad_trc_point(dy, f, (size_t)m);
      AdVec3 d = ad_v3_sub(p, t->markers[f * 9 + (size_t)m]);
      ss += ad_v3_dot(d, d);
      sa[0] += d.x * d.x;
      sa[1] += d.y * d.y;
      sa[2] += d.z * d.z;
      k++;
    }
  for (int c = 0; c < 3; c++)
    axis[c] = k ? 1e3 * sqrt(sa[c] / (double)k) : (double)NAN;
  return k ? 1e3 * sqrt(ss / (double)k) : (double)NAN;
}

static void report(const char *what, const AdVlabTrial *t, const AdTrc *st, const AdTrc *dy)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  AdAnalysis *a = NULL;
  size_t gaps = 0;
  double me[3], ax[3][3];
  for (int g = 0; g < 3; g++)
    me[g] = marker_err(dy, t, g, &gaps, ax[g]);
  printf("  %-34s markers %.2f/%.2f/%.2f mm (upper arm X %.2f Y %.2f Z %.2f), %zu gaps", what,
         me[0], me[1], me[2], ax[0][0], ax[0][1], ax[0][2], gaps);
  if (ad_analysis_run(&a, st, dy, &o, NULL) != AD_OK) {
    printf(": analysis failed\n");
    return;
  }
  double rmse[7], ends[7], range[7], leak[7], rest[7], jpct[7], dt;
  ml_torque_range(range, t);
  jm_torque_error(jpct, a, t);
  AdVec3 *net = jm_truth_moments(t, &dt);
  const AdModel *m = &t->subject.model;
  double t_end = (double)(t->n_frames - 1) / t->rate_hz;
  for (int j = 0; j < 7; j++) {
    double ss = 0.0, se = 0.0, sl = 0.0, sr = 0.0;
    int k = 0, ke = 0;
    for (size_t f = 0; f < t->n_frames; f++) {
      double tt = (double)f / t->rate_hz;
      if (tt < 0.5 || tt > t_end - 0.5)
        continue;
      double e = a->valid[f] ? a->torque[f * 7 + (size_t)j] - t->torque[f * 7 + (size_t)j]
                             : HUGE_VAL;
      /* the true net moment split along the ESTIMATED axes: what a perfect
       * moment with a mis-estimated frame would report */
      const double *q = a->kin->q + f * AD_NQ, *qt = t->q + f * AD_NQ;
      AdVec3 ng[3];
      for (int i = 0; i < 3; i++)
        ng[i] = ne_rot(ne_at(qt, i), net[3 * f + (size_t)i]);
      NeQuat e0 = ne_at(q, 0), e1 = ne_at(q, 1), e2 = ne_at(q, 2);
      double T[7], x[3];
      AdVec3 t10 = ne_rot_t(e0, ng[0]);
      T[0] = t10.x;
      T[1] = t10.y;
      T[2] = t10.z;
      AdVec3 g12 = ne_rot(e0, m->g12), f22 = ne_rot(e1, m->f22);
      ne_solve3(x, ad_v3_scale(g12, -1), f22, ne_cross(g12, f22), ng[1]);
      T[3] = x[0];
      T[4] = x[1];
      AdVec3 g23 = ne_rot(e1, m->g23), h23 = ne_rot(e1, m->h23), h33 = ne_rot(e2, m->h33);
      ne_solve3(x, ad_v3_scale(g23, -1), ad_v3_scale(h23, -1), ne_cross(g23, h33), ng[2]);
      T[5] = x[0];
      T[6] = x[1];
      double l = T[j] - t->torque[f * 7 + (size_t)j];
      ss += e * e;
      sl += l * l;
      sr += (e - l) * (e - l);
      k++;
      if (tt < 1.0 || tt > t_end - 1.0) {
        se += e * e;
        ke++;
      }
    }
    rmse[j] = sqrt(ss / k);
    leak[j] = sqrt(sl / k);
    rest[j] = sqrt(sr / k);
    ends[j] = ke ? sqrt(se / ke) : (double)NAN;
  }
  free(net);
  /* the arm's frame error (estimated against true, small-angle rotation
   * vector in arm axes, degrees): the static trial's anatomical frame, and
   * the RMS over the frames evaluated */
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, t->subject.static_angle, sizeof js.angle);
  AdFkResult fk;
  ad_fk_solve(m, &js, &fk, NULL);
  AdMat3 Rr = ad_m3_mul(ad_m3_transpose(fk.R[0]), a->static_trial.R_ground_anat[0]);
  const double deg = 180.0 / AD_PI;
  double sx = 0.0, sy = 0.0, sz = 0.0, mx = 0.0;
  int kf = 0;
  for (size_t f = 0; f < t->n_frames; f++) {
    double tt = (double)f / t->rate_hz;
    if (tt < 0.5 || tt > t_end - 0.5 || !a->valid[f])
      continue;
    NeQuat r = ne_mul(ne_conj(ne_at(t->q + f * AD_NQ, 0)), ne_at(a->kin->q + f * AD_NQ, 0));
    double sg = r.w < 0 ? -2.0 : 2.0;
    sx += sg * r.x * sg * r.x;
    mx += sg * r.x;
    sy += sg * r.y * sg * r.y;
    sz += sg * r.z * sg * r.z;
    kf++;
  }
  mx /= kf;
  printf("\n    arm frame off (x y z, deg): static trial %.2f %.2f %.2f, dynamic RMS %.2f %.2f "
         "%.2f (x: mean %.2f, sd %.2f)",
         deg * 0.5 * (Rr.m[2][1] - Rr.m[1][2]), deg * 0.5 * (Rr.m[0][2] - Rr.m[2][0]),
         deg * 0.5 * (Rr.m[1][0] - Rr.m[0][1]), deg * sqrt(sx / kf), deg * sqrt(sy / kf),
         deg * sqrt(sz / kf), deg * mx, deg * sqrt(fmax(sx / kf - mx * mx, 0.0)));
  printf(" (Newton-Euler vs truth %.1e N m)\n    %-6s %8s %8s %7s %7s %8s %8s %8s\n", dt, "",
         "range", "rms", "%own", "%joint", "leak", "rest", "ends");
  for (int j = 0; j < 7; j++)
    printf("    %-6s %8.4f %8.5f %7.2f %7.3f %8.5f %8.5f %8.5f\n", mc_tnames[j], range[j], rmse[j],
           100.0 * rmse[j] / range[j], jpct[j], leak[j], rest[j], ends[j]);
  ad_analysis_free(a);
}

int main(int argc, char **argv)
{
  int mots[3] = {20, 22, 0}, nm = 2;
  if (argc > 2 && strcmp(argv[1], "--static-frames") == 0 && atoi(argv[2]) > 0) {
    mc_static_frames = (size_t)atoi(argv[2]);
    argc -= 2;
    argv += 2;
  }
  if (argc > 1 && strcmp(argv[1], "--cutoffs") == 0) {
    mc_cutoff_experiment(argc > 2 ? atoi(argv[2]) : 8);
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--spread") == 0) {
    mc_spread_experiment(argc > 2 && atoi(argv[2]) > 0 ? atoi(argv[2]) : 16);
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--rts-spread") == 0) {
    mc_rts_spread_experiment(argc > 2 && atoi(argv[2]) > 0 ? atoi(argv[2]) : 16);
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--rts-oracle") == 0) {
    mc_rts_oracle_experiment();
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--static") == 0) {
    mc_static_experiment(argc > 2 && atoi(argv[2]) > 0 ? atoi(argv[2]) : 3);
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--loss-cause") == 0) {
    mc_loss_cause_experiment(argc > 2 && atoi(argv[2]) > 0 ? atoi(argv[2]) : 8);
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--ends") == 0) {
    mc_ends_experiment(argc > 2 ? atoi(argv[2]) : 8);
    return 0;
  }
  if (argc > 1) {
    mots[0] = atoi(argv[1]);
    nm = 1;
  }
  static const double radii[3] = {0.02, 0.03, 0.05};
  for (int mi = 0; mi < nm; mi++)
    for (int ri = 0; ri < 3; ri++)
      for (int li = 0; li < 2; li++) {
        int k = mots[mi];
        double dur = li ? 10.0 : 2.0;
        AdVlabSubject s;
        mc_subject(&s, radii[ri]);
        AdVlabTrial *t = make_trial(&s, k, dur);
        if (!t)
          continue;
        size_t out = 0;
        AdVec3 lo = ad_v3(HUGE_VAL, HUGE_VAL, HUGE_VAL), hi = ad_v3(-HUGE_VAL, -HUGE_VAL, -HUGE_VAL);
        for (size_t f = 0; f < t->n_frames * 9; f++) {
          AdVec3 p = t->markers[f];
          out += p.x < 0 || p.x > 1 || p.y < 0 || p.y > 1 || p.z < 0 || p.z > 1;
          lo = ad_v3(fmin(lo.x, p.x), fmin(lo.y, p.y), fmin(lo.z, p.z));
          hi = ad_v3(fmax(hi.x, p.x), fmax(hi.y, p.y), fmax(hi.z, p.z));
        }
        printf("\n# motion %d, clusters %.0f mm, %.0f s: truth FD check q' %.1e q'' %.1e; "
               "markers outside the cube %zu of %zu; box x %.2f..%.2f y %.2f..%.2f z "
               "%.2f..%.2f\n",
               k, radii[ri] * 1e3, dur, fd_check(t->q, t->qd, t->n_frames, 60.0),
               fd_check(t->qd, t->qdd, t->n_frames, 60.0), out, t->n_frames * 9, lo.x, hi.x,
               lo.y, hi.y, lo.z, hi.z);
        /* the same seeds as the matrix's 0.5 px (ni = 0) and 1 mm (ni = 3) */
        for (int variant = 0; variant < 8; variant++) {
          int ni = variant == 4 || variant == 5 ? 3 : 0;
          AdRng rng;
          ad_rng_seed(&rng, 1000u + (uint64_t)(100 * ni + 10 * ri + li) + (uint64_t)k * 7919u);
          AdTrc *st, *dy;
          AdVlabCamera cams[2];
          AdDltCamera dlt[2];
          ml_cameras(cams);
          const char *what = "";
          if (variant == 7) {
            /* the matrix's 0.5 px trial with a static trial of 300 frames (5 s) */
            size_t ns = 300;
            AdVec3 *sm = malloc(sizeof(AdVec3) * ns * AD_MK_N_ROLES);
            for (size_t i = 0; sm && i < ns; i++)
              memcpy(sm + i * AD_MK_N_ROLES, t->static_markers, sizeof(AdVec3) * AD_MK_N_ROLES);
            ml_calibrate(dlt, cams, 0.5, &rng);
            st = sm ? ml_reconstruct(sm, ns, AD_MK_N_ROLES, 0, dlt, cams, 0.5, &rng, 60.0, NULL)
                    : NULL;
            dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, 0.5, &rng,
                                60.0, NULL);
            free(sm);
            what = "0.5 px, static trial 300 frames";
            if (!st || !dy) {
              ad_trc_free(st);
              ad_trc_free(dy);
              continue;
            }
          } else if (variant == 6) {
            /* the matrix's 0.5 px trial with an exact static trial */
            ml_calibrate(dlt, cams, 0.5, &rng);
            st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
            dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, 0.5, &rng,
                                60.0, NULL);
            what = "0.5 px, exact static trial";
          } else if (variant >= 4) {
            /* 2.3 mm: the RMS per coordinate of the 0.5 px reconstruction */
            st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
            dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC,
                           variant == 4 ? 1e-3 : 2.3e-3, &rng, 60.0);
            what = variant == 4 ? "1 mm 3D (matrix seed)" : "2.3 mm 3D";
          } else {
            double cal_px = variant == 1 ? 0.0 : 0.5, obs_px = variant >= 2 ? 0.5 : 0.0;
            if (variant == 0)
              cal_px = obs_px = 0.0;
            if (variant == 2)
              cal_px = 0.0;
            if (variant == 1) {
              cal_px = 0.5;
              obs_px = 0.0;
            }
            if (variant == 3)
              cal_px = obs_px = 0.5;
            ml_calibrate(dlt, cams, cal_px, &rng);
            st = ml_reconstruct(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, dlt, cams,
                                obs_px, &rng, 60.0, NULL);
            dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, obs_px,
                                &rng, 60.0, NULL);
            static const char *const names[4] = {
                "exact cameras, 0 px", "0.5 px calibration, 0 px trials",
                "exact calibration, 0.5 px trials", "0.5 px both (matrix seed)"};
            what = names[variant];
          }
          report(what, t, st, dy);
          ad_trc_free(st);
          ad_trc_free(dy);
        }
        ad_vlab_trial_free(t);
      }
  return 0;
}
