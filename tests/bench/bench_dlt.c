/* bench_dlt — the DLT's 3D error in the 1 m cube volume against pixel
 * noise, at 640×480 and 1920×1080, with and without lens distortion,
 * compared with the physical limit: the same noisy pixels triangulated
 * through the true cameras (their exact lens inverse and projection
 * matrices). DESIGN §6 goal: DLT ≤ 1.1 × true (≤ 1.3 × with distortion).
 * Also the time of one calibration and of reconstructing 10 minutes of
 * 9 markers at 60 Hz. Not a test: prints figures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "armdyn/dlt.h"
#include "armdyn/reconstruct.h"
#include "armdyn/vlab_cameras.h"

#define NC AD_VLAB_CUBE_POINTS
#define TRIALS 40  /* calibrations per configuration (different noise) */
#define POINTS 500 /* random test points per calibration */

static double now_s(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* One calibration of both cameras from the cube; returns 0 on success. */
static int calibrate(AdDltCamera dlt[2], const AdVlabCamera cams[2], double sigma, AdRng *rng,
                     const AdDltOptions *opt)
{
  AdVec3 X[NC];
  int ids[NC];
  ad_vlab_cube_points(X, ids, 1.0);
  for (int c = 0; c < 2; c++) {
    double uv[2 * NC];
    ad_vlab_observe(&cams[c], X, NC, sigma, rng, uv);
    if (ad_dlt_calibrate(&dlt[c], NULL, NULL, X, uv, NC, opt, NULL) != AD_OK)
      return -1;
  }
  return 0;
}

int main(void)
{
  const double noises[4] = {0.0, 0.5, 1.0, 2.0};
  printf("3D RMS error in the 1 m cube volume (%d calibrations x %d random points each)\n", TRIALS,
         POINTS);
  printf("%-10s %-11s %-8s %12s %12s %8s\n", "image", "lens", "noise px", "DLT mm", "true mm",
         "ratio");
  for (int res = 0; res < 2; res++)
    for (int distorted = 0; distorted < 2; distorted++)
      for (int k = 0; k < 4; k++) {
        AdVlabCamera cams[2];
        AdDltCamera truth[2];
        for (int c = 0; c < 2; c++) {
          ad_vlab_camera_default(&cams[c], c, (AdVlabResolution)res, distorted);
          ad_vlab_camera_dlt(&cams[c], &truth[c]);
        }
        AdDltOptions opt = ad_dlt_default_options();
        if (distorted) {
          opt.n_radial = 2;
          opt.decentring = 1;
        }
        AdRng rng;
        ad_rng_seed(&rng, 12345 + (uint64_t)k);
        double s_dlt = 0, s_true = 0;
        long n = 0;
        for (int t = 0; t < TRIALS; t++) {
          AdDltCamera dlt[2];
          if (calibrate(dlt, cams, noises[k], &rng, &opt) != 0) {
            printf("calibration failed\n");
            return 1;
          }
          for (int i = 0; i < POINTS; i++) {
            AdVec3 P = ad_v3(ad_rng_uniform(&rng), ad_rng_uniform(&rng), ad_rng_uniform(&rng));
            double uv[4], ut[4];
            int ok = 1;
            for (int c = 0; c < 2; c++) {
              ok &= ad_vlab_observe(&cams[c], &P, 1, noises[k], &rng, uv + 2 * c) == 1;
              ok &= ad_vlab_undistort(&cams[c], uv[2 * c], uv[2 * c + 1], &ut[2 * c],
                                      &ut[2 * c + 1]) == 0;
            }
            AdVec3 Q, R;
            int views_q = 0, views_r = 0;
            ok = ok && ad_recon_point(&Q, NULL, &views_q, dlt, 2, uv, NULL) == AD_OK &&
                 ad_recon_point(&R, NULL, &views_r, truth, 2, ut, NULL) == AD_OK &&
                 views_q == 2 && views_r == 2;
            if (!ok) {
              /* Every test point must count for both, or the two figures
               * would not compare the same points. */
              printf("point (%.3f, %.3f, %.3f) m not observed or reconstructed\n", P.x, P.y, P.z);
              return 1;
            }
            AdVec3 dq = ad_v3_sub(Q, P), dr = ad_v3_sub(R, P);
            s_dlt += ad_v3_dot(dq, dq);
            s_true += ad_v3_dot(dr, dr);
            n++;
          }
        }
        double e_dlt = 1e3 * sqrt(s_dlt / (double)n), e_true = 1e3 * sqrt(s_true / (double)n);
        char ratio[32];
        if (e_true > 1e-6)
          snprintf(ratio, sizeof ratio, "%.3f", e_dlt / e_true);
        else
          snprintf(ratio, sizeof ratio, "-");
        printf("%-10s %-11s %-8.1f %12.4f %12.4f %8s\n", res ? "1920x1080" : "640x480",
               distorted ? "distorted" : "pinhole", noises[k], e_dlt, e_true, ratio);
      }

  /* Timing: one camera calibration from the 26 cube points. */
  AdVlabCamera cams[2];
  for (int c = 0; c < 2; c++)
    ad_vlab_camera_default(&cams[c], c, AD_VLAB_VGA, 1);
  AdVec3 X[NC];
  int ids[NC];
  ad_vlab_cube_points(X, ids, 1.0);
  AdRng rng;
  ad_rng_seed(&rng, 1);
  double uv[2 * NC];
  ad_vlab_observe(&cams[0], X, NC, 0.5, &rng, uv);
  for (int d = 0; d < 2; d++) {
    AdDltOptions opt = ad_dlt_default_options();
    if (d) {
      opt.n_radial = 2;
      opt.decentring = 1;
    }
    int reps = d ? 200 : 2000;
    AdDltCamera cam;
    AdDltReport rep;
    double t0 = now_s();
    for (int r = 0; r < reps; r++)
      ad_dlt_calibrate(&cam, &rep, NULL, X, uv, NC, &opt, NULL);
    double dt = (now_s() - t0) / reps;
    printf("calibration of one camera, 26 points, %s: %.1f us (%d LM iterations)\n",
           d ? "with 4 distortion terms" : "linear (11 parameters)", 1e6 * dt, rep.iterations);
  }

  /* Timing: 10 min of 9 markers at 60 Hz from 2 cameras. */
  const size_t nf = 600 * 60, nm = 9;
  AdDltCamera dlt[2];
  AdDltOptions opt = ad_dlt_default_options();
  opt.n_radial = 2;
  opt.decentring = 1;
  calibrate(dlt, cams, 0.5, &rng, &opt);
  AdTrc *trc = ad_trc_new(nf, nm, 60.0);
  double *obs = malloc(nf * nm * 2 * 2 * sizeof *obs);
  if (!trc || !obs)
    return 1;
  for (size_t f = 0; f < nf; f++)
    for (size_t m = 0; m < nm; m++) {
      double t = (double)f / 60.0;
      AdVec3 P = ad_v3(0.5 + 0.3 * sin(t + (double)m), 0.5 + 0.3 * cos(0.7 * t + (double)m),
                       0.5 + 0.2 * sin(1.3 * t));
      for (int c = 0; c < 2; c++)
        ad_vlab_observe(&cams[c], &P, 1, 0.5, &rng, obs + ((f * nm + m) * 2 + (size_t)c) * 2);
    }
  double *res = malloc(nf * nm * sizeof *res);
  for (int d = 0; d < 2; d++) {
    AdDltCamera use[2] = {dlt[0], dlt[1]};
    if (!d)
      for (int c = 0; c < 2; c++)
        for (int i = 0; i < 5; i++)
          use[c].dist[i] = 0.0;
    double t0 = now_s();
    size_t gaps = 0;
    ad_recon_trial(trc, res, &gaps, use, 2, obs, NULL, NULL);
    double dt = now_s() - t0;
    printf("reconstruction of 10 min x 9 markers at 60 Hz (%zu points, 2 cameras, %s): %.1f ms "
           "(%.2f us per point), %zu gaps\n", nf * nm, d ? "lens correction" : "no lens terms",
           1e3 * dt, 1e6 * dt / (double)(nf * nm), gaps);
  }
  free(res);
  free(obs);
  ad_trc_free(trc);
  return 0;
}
