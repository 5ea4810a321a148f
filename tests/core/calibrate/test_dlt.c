/* DLT calibration and reconstruction against the virtual lab's known
 * cameras: exact recovery without noise, errors within what the pixel
 * noise allows (compared with triangulating through the true cameras),
 * distortion terms that cut the 3D error of a distorted lens, the camera
 * centre, principal point and epipolar line against the truth, and every
 * degenerate input getting its own error. */
#include "ad_test.h"
#include "armdyn/dlt.h"
#include "armdyn/reconstruct.h"
#include "armdyn/vlab_cameras.h"

#define NC AD_VLAB_CUBE_POINTS

static void cube(AdVec3 X[NC])
{
  int ids[NC];
  ad_vlab_cube_points(X, ids, 1.0);
}

/* Calibrates both default cameras from the cube seen with sigma px noise. */
static void calibrate_pair(AdDltCamera dlt[2], AdDltReport rep[2], const AdVlabCamera cams[2],
                           double sigma, AdRng *rng, const AdDltOptions *opt)
{
  AdVec3 X[NC];
  cube(X);
  for (int c = 0; c < 2; c++) {
    double uv[2 * NC];
    AD_CHECK(ad_vlab_observe(&cams[c], X, NC, sigma, rng, uv) == NC);
    AdError err;
    AD_CHECK_MSG(ad_dlt_calibrate(&dlt[c], &rep[c], NULL, X, uv, NC, opt, &err) == AD_OK, "%s",
                 err.message);
  }
}

/* 3D RMS error (m) of n random points in the cube volume, observed by both
 * cameras with sigma px of noise and reconstructed through `dlt`; with
 * truth = 1, through the true cameras instead, after undoing the true lens
 * exactly (the physical limit). The same seed gives the same noise. */
static double volume_error(const AdVlabCamera cams[2], const AdDltCamera dlt[2], int truth,
                           double sigma, uint64_t seed, int n)
{
  AdRng rng;
  ad_rng_seed(&rng, seed);
  AdDltCamera tcam[2];
  for (int c = 0; c < 2; c++)
    AD_CHECK(ad_vlab_camera_dlt(&cams[c], &tcam[c]) == AD_OK);
  double s2 = 0;
  int used = 0;
  for (int i = 0; i < n; i++) {
    AdVec3 P = ad_v3(ad_rng_uniform(&rng), ad_rng_uniform(&rng), ad_rng_uniform(&rng));
    double uv[4];
    for (int c = 0; c < 2; c++) {
      ad_vlab_observe(&cams[c], &P, 1, sigma, &rng, uv + 2 * c);
      if (truth)
        AD_CHECK(ad_vlab_undistort(&cams[c], uv[2 * c], uv[2 * c + 1], &uv[2 * c], &uv[2 * c + 1]) == 0);
    }
    AdVec3 Q;
    int views = 0;
    AD_CHECK(ad_recon_point(&Q, NULL, &views, truth ? tcam : dlt, 2, uv, NULL) == AD_OK);
    if (views == 2) {
      AdVec3 d = ad_v3_sub(Q, P);
      s2 += ad_v3_dot(d, d);
      used++;
    }
  }
  AD_CHECK(used == n);
  return sqrt(s2 / used);
}

static void test_zero_noise_is_exact(void)
{
  for (int res = 0; res < 2; res++)
    for (int method = 0; method < 2; method++) {
      AdVlabCamera cams[2];
      AdDltCamera dlt[2], truth[2];
      AdDltReport rep[2];
      AdDltOptions opt = ad_dlt_default_options();
      opt.method = method ? AD_DLT_PLAIN : AD_DLT_NORMALISED;
      for (int c = 0; c < 2; c++) {
        ad_vlab_camera_default(&cams[c], c, (AdVlabResolution)res, 0);
        AD_CHECK(ad_vlab_camera_dlt(&cams[c], &truth[c]) == AD_OK);
      }
      calibrate_pair(dlt, rep, cams, 0.0, NULL, &opt);
      for (int c = 0; c < 2; c++) {
        AD_CHECK_MSG(rep[c].rms_px < 1e-8, "rms %g px", rep[c].rms_px);
        for (int k = 0; k < 11; k++)
          AD_CHECK_REL(dlt[c].L[k], truth[c].L[k], 1e-8, 1e-6 * fabs(truth[c].L[0]));
        AdVec3 C;
        AD_CHECK(ad_dlt_camera_centre(&dlt[c], &C) == AD_OK);
        AD_CHECK(ad_v3_norm(ad_v3_sub(C, cams[c].centre_m)) < 1e-8);
        double u0, v0;
        ad_dlt_principal_point(&dlt[c], &u0, &v0);
        AD_CHECK_ABS(u0, cams[c].cx_px, 1e-6);
        AD_CHECK_ABS(v0, cams[c].cy_px, 1e-6);
      }
      /* The control points themselves come back exactly. */
      AdVec3 X[NC];
      cube(X);
      double uv[NC * 2 * 2];
      for (int i = 0; i < NC; i++)
        for (int c = 0; c < 2; c++)
          ad_vlab_observe(&cams[c], &X[i], 1, 0, NULL, uv + (i * 2 + c) * 2);
      AdControlError ce;
      AdError err;
      AD_CHECK(ad_recon_control_error(&ce, NULL, dlt, 2, X, uv, NC, NULL, &err) == AD_OK);
      AD_CHECK(ce.n_points == NC);
      AD_CHECK_MSG(ce.max_m < 1e-9, "max %g m", ce.max_m);
      AD_CHECK(volume_error(cams, dlt, 0, 0.0, 7, 50) < 1e-9);
    }
}

static void test_noise_within_what_it_allows(void)
{
  for (int res = 0; res < 2; res++) {
    AdVlabCamera cams[2];
    for (int c = 0; c < 2; c++)
      ad_vlab_camera_default(&cams[c], c, (AdVlabResolution)res, 0);
    const double sigma = 0.5;
    double rms2 = 0, ratio_sum = 0;
    const int trials = 20;
    for (int t = 0; t < trials; t++) {
      AdRng rng;
      ad_rng_seed(&rng, 1000 + (uint64_t)t);
      AdDltCamera dlt[2];
      AdDltReport rep[2];
      calibrate_pair(dlt, rep, cams, sigma, &rng, NULL);
      rms2 += 0.5 * (rep[0].rms_px * rep[0].rms_px + rep[1].rms_px * rep[1].rms_px);
      double e = volume_error(cams, dlt, 0, sigma, 50 + (uint64_t)t, 200);
      double e0 = volume_error(cams, dlt, 1, sigma, 50 + (uint64_t)t, 200);
      ratio_sum += e / e0;
    }
    /* E[Σ residual²] = σ² (2n − 11): RMS distance² = σ² (2n − 11) / n. */
    double expect = sigma * sqrt((2.0 * NC - 11.0) / NC);
    AD_CHECK_REL(sqrt(rms2 / trials), expect, 0.1, 0);
    /* The calibrated cameras lose little against the true ones: DESIGN §6
     * asks for at most 1.1 × the true cameras' error. */
    double ratio = ratio_sum / trials;
    printf("resolution %d: RMS %.3f px (expected %.3f), 3D error ratio DLT/true %.3f\n", res,
           sqrt(rms2 / trials), expect, ratio);
    AD_CHECK_MSG(ratio < 1.1 && ratio > 0.95, "ratio %.3f", ratio);
  }
}

static void test_distortion_terms_cut_the_error(void)
{
  AdVlabCamera cams[2];
  for (int c = 0; c < 2; c++)
    ad_vlab_camera_default(&cams[c], c, AD_VLAB_VGA, 1);
  const double sigma = 0.1;
  AdRng rng;
  ad_rng_seed(&rng, 99);
  AdDltCamera plain[2], dist[2];
  AdDltReport rp[2], rd[2];
  calibrate_pair(plain, rp, cams, sigma, &rng, NULL);
  ad_rng_seed(&rng, 99);
  AdDltOptions opt = ad_dlt_default_options();
  opt.n_radial = 2;
  opt.decentring = 1;
  calibrate_pair(dist, rd, cams, sigma, &rng, &opt);
  double e_plain = volume_error(cams, plain, 0, sigma, 5, 400);
  double e_dist = volume_error(cams, dist, 0, sigma, 5, 400);
  double e_true = volume_error(cams, dist, 1, sigma, 5, 400);
  printf("distorted lens: 3D RMS %.3f mm (11 terms), %.3f mm (16 terms), %.3f mm (true cameras); "
         "reprojection %.3f → %.3f px\n", 1e3 * e_plain, 1e3 * e_dist, 1e3 * e_true, rp[0].rms_px,
         rd[0].rms_px);
  AD_CHECK(e_dist < 0.5 * e_plain);
  AD_CHECK(e_dist < 1.3 * e_true);
  AD_CHECK(rd[0].rms_px < 0.5 * rp[0].rms_px && rd[1].rms_px < 0.5 * rp[1].rms_px);
  AD_CHECK(rd[0].iterations > 0 && rd[0].n_params == 15);
  /* Projection inverts correction, with the estimated lens. */
  AdVec3 P = ad_v3(0.2, 0.7, 0.9);
  double u, v, uc, vc, ul, vl;
  AD_CHECK(ad_dlt_project(&dist[0], P, &u, &v) == 0);
  ad_dlt_correct(&dist[0], u, v, &uc, &vc);
  AD_CHECK(ad_dlt_project_linear(&dist[0], P, &ul, &vl) == 0);
  AD_CHECK_ABS(uc, ul, 1e-8);
  AD_CHECK_ABS(vc, vl, 1e-8);
  double ub, vb;
  AD_CHECK(ad_dlt_uncorrect(&dist[0], uc, vc, &ub, &vb) == 0);
  AD_CHECK_ABS(ub, u, 1e-8);
  AD_CHECK_ABS(vb, v, 1e-8);
  /* The epipolar line of a point seen in camera 0, drawn through camera
   * 1's lens, passes through the point's observed pixel in camera 1. */
  double l[3], u1, v1, c1u, c1v, ou, ov;
  AD_CHECK(ad_dlt_project(&dist[0], P, &ou, &ov) == 0);
  AD_CHECK(ad_dlt_epipolar_line(l, &dist[0], &dist[1], ou, ov) == AD_OK);
  AD_CHECK(ad_dlt_project(&dist[1], P, &u1, &v1) == 0);
  ad_dlt_correct(&dist[1], u1, v1, &c1u, &c1v);
  AD_CHECK_ABS(l[0] * c1u + l[1] * c1v + l[2], 0.0, 1e-6);
  /* And the estimated lens is close to the true one where the cube is:
   * observed pixel of P vs the truth, no noise. */
  double ut, vt;
  AD_CHECK(ad_vlab_project(&cams[0], P, &ut, &vt) == 0);
  AD_CHECK_MSG(hypot(u - ut, v - vt) < 0.2, "%.3f px", hypot(u - ut, v - vt));
}

/* With the cube's 26 points the distortion centre is barely determined by
 * the data. Held at the linear principal point (dlt.h), the refinement
 * converges in a few iterations for every noise draw; letting it follow
 * the refined L1..L11, as REFERENCE §1 reads, it crawls (several times the
 * iterations) to centres farther from the true principal point, for the
 * same 3D accuracy (measured once: 4.45 against 4.46 mm at 640×480 and
 * 0.5 px, 1.968 against 1.968 mm at 1920×1080). */
static void test_distortion_refinement_converges(void)
{
  AdVec3 X[NC];
  cube(X);
  int worst[2] = {0, 0}, failed[2] = {0, 0};
  double mean[2] = {0, 0}, off2[2] = {0, 0}, worst_off = 0;
  int n = 0;
  for (int follow = 0; follow < 2; follow++) {
    n = 0;
    for (int res = 0; res < 2; res++) {
      AdVlabCamera cams[2];
      for (int c = 0; c < 2; c++)
        ad_vlab_camera_default(&cams[c], c, (AdVlabResolution)res, 1);
      AdRng rng;
      ad_rng_seed(&rng, 12346);
      AdDltOptions opt = ad_dlt_default_options();
      opt.n_radial = 3;
      opt.decentring = 1;
      opt.centre_follows_L = follow;
      for (int t = 0; t < 40; t++)
        for (int c = 0; c < 2; c++) {
          double uv[2 * NC];
          ad_vlab_observe(&cams[c], X, NC, 0.5, &rng, uv);
          AdDltCamera d;
          AdDltReport r;
          if (ad_dlt_calibrate(&d, &r, NULL, X, uv, NC, &opt, NULL) != AD_OK) {
            failed[follow]++;
            continue;
          }
          worst[follow] = r.iterations > worst[follow] ? r.iterations : worst[follow];
          mean[follow] += r.iterations;
          AD_CHECK(d.has_centre == !follow);
          double u0, v0;
          ad_dlt_distortion_centre(&d, &u0, &v0);
          double off = hypot(u0 - cams[c].cx_px, v0 - cams[c].cy_px);
          off2[follow] += off * off;
          if (!follow)
            worst_off = fmax(worst_off, off / cams[c].width_px);
          n++;
        }
    }
    mean[follow] /= n;
    off2[follow] = sqrt(off2[follow] / n);
  }
  printf("distortion refinement, fixed centre: %.1f iterations (at most %d), centre %.1f px RMS "
         "off; following L: %.1f (at most %d), %.1f px\n", mean[0], worst[0], off2[0], mean[1],
         worst[1], off2[1]);
  AD_CHECK_MSG(failed[0] == 0 && worst[0] <= 12, "%d failed, up to %d iterations", failed[0], worst[0]);
  /* A DLT's principal point is uncertain by several px with 26 points:
   * the centre only needs to be near the true one. */
  AD_CHECK_MSG(worst_off < 0.06, "distortion centre up to %.3f image widths off", worst_off);
  AD_CHECK(mean[1] > 2.0 * mean[0] && off2[1] > 1.5 * off2[0]);
}

static void test_epipolar_line(void)
{
  AdVlabCamera cams[2];
  AdDltCamera dlt[2];
  for (int c = 0; c < 2; c++) {
    ad_vlab_camera_default(&cams[c], c, AD_VLAB_HD, 0);
    AD_CHECK(ad_vlab_camera_dlt(&cams[c], &dlt[c]) == AD_OK);
  }
  AdRng rng;
  ad_rng_seed(&rng, 3);
  for (int i = 0; i < 20; i++) {
    AdVec3 P = ad_v3(ad_rng_uniform(&rng), ad_rng_uniform(&rng), ad_rng_uniform(&rng));
    double ua, va, ub, vb;
    AD_CHECK(ad_vlab_project(&cams[0], P, &ua, &va) == 0);
    AD_CHECK(ad_vlab_project(&cams[1], P, &ub, &vb) == 0);
    double l[3];
    AD_CHECK(ad_dlt_epipolar_line(l, &dlt[0], &dlt[1], ua, va) == AD_OK);
    AD_CHECK_ABS(hypot(l[0], l[1]), 1.0, 1e-12);
    AD_CHECK_ABS(l[0] * ub + l[1] * vb + l[2], 0.0, 1e-7);
    /* A point 10 px off the true match is 0…10 px off the line, and a
     * point off along the line's normal exactly 10 px. */
    AD_CHECK_ABS(l[0] * (ub + 10 * l[0]) + l[1] * (vb + 10 * l[1]) + l[2], 10.0, 1e-7);
    /* And back: the line in view a of the match in b passes through ua. */
    AD_CHECK(ad_dlt_epipolar_line(l, &dlt[1], &dlt[0], ub, vb) == AD_OK);
    AD_CHECK_ABS(l[0] * ua + l[1] * va + l[2], 0.0, 1e-7);
  }
  AD_CHECK(ad_dlt_epipolar_line((double[3]){0}, &dlt[0], &dlt[0], 100, 100) == AD_ERR_DEGENERATE);
}

static void test_reconstruction_gaps_and_residuals(void)
{
  AdVlabCamera cams[3];
  AdDltCamera dlt[3];
  for (int c = 0; c < 2; c++) {
    ad_vlab_camera_default(&cams[c], c, AD_VLAB_VGA, 0);
    AD_CHECK(ad_vlab_camera_dlt(&cams[c], &dlt[c]) == AD_OK);
  }
  AD_CHECK(ad_vlab_camera_look_at(&cams[2], 640, 480, 700, 700, ad_v3(0.5, 4.5, 2.5),
                                  ad_v3(0.5, 0.5, 0.5), ad_v3(0, 0, 1)) == AD_OK);
  AD_CHECK(ad_vlab_camera_dlt(&cams[2], &dlt[2]) == AD_OK);
  AdVec3 P = ad_v3(0.3, 0.6, 0.4), Q;
  double uv[6];
  for (int c = 0; c < 3; c++)
    AD_CHECK(ad_vlab_project(&cams[c], P, &uv[2 * c], &uv[2 * c + 1]) == 0);
  double res;
  int views;
  for (int reweight = 0; reweight < 2; reweight++) {
    AdReconOptions ro = ad_recon_default_options();
    ro.reweight = reweight;
    AD_CHECK(ad_recon_point(&Q, &res, &views, dlt, 3, uv, &ro) == AD_OK);
    AD_CHECK(views == 3 && ad_v3_norm(ad_v3_sub(P, Q)) < 1e-10 && res < 1e-8);
  }
  /* One camera blind: still 2 views. Two blind: a gap, not an error. */
  double uv1[6];
  memcpy(uv1, uv, sizeof uv);
  uv1[0] = NAN;
  AD_CHECK(ad_recon_point(&Q, &res, &views, dlt, 3, uv1, NULL) == AD_OK);
  AD_CHECK(views == 2 && ad_v3_norm(ad_v3_sub(P, Q)) < 1e-10);
  uv1[3] = NAN;
  AD_CHECK(ad_recon_point(&Q, &res, &views, dlt, 3, uv1, NULL) == AD_OK);
  AD_CHECK(views == 1 && isnan(Q.x) && isnan(res));
  /* A mismatched click (8 px off in camera 1, across the epipolar line)
   * shows in the residual: with 2 cameras, the 8 px split over the two
   * views' rays, 2–6 px RMS. */
  double l[3];
  AD_CHECK(ad_dlt_epipolar_line(l, &dlt[0], &dlt[1], uv[0], uv[1]) == AD_OK);
  double bad[4] = {uv[0], uv[1], uv[2] + 8 * l[0], uv[3] + 8 * l[1]};
  AD_CHECK(ad_recon_point(&Q, &res, &views, dlt, 2, bad, NULL) == AD_OK);
  AD_CHECK_MSG(res > 2.0 && res < 6.0, "residual %.3f px", res);
  /* Reweighting minimises pixels: its residual is not larger. */
  double res0;
  AdReconOptions ro = ad_recon_default_options();
  ro.reweight = 0;
  AD_CHECK(ad_recon_point(&Q, &res0, &views, dlt, 2, bad, &ro) == AD_OK);
  AD_CHECK(res <= res0 + 1e-12);
  /* Two identical cameras: parallel rays, refused. */
  AdDltCamera same[2] = {dlt[0], dlt[0]};
  double uvs[4] = {uv[0], uv[1], uv[0], uv[1]};
  AD_CHECK(ad_recon_point(&Q, &res, &views, same, 2, uvs, NULL) == AD_ERR_DEGENERATE);
  AD_CHECK(isnan(Q.x));
}

static void test_trial_to_trc(void)
{
  AdVlabCamera cams[2];
  AdDltCamera dlt[2];
  for (int c = 0; c < 2; c++) {
    ad_vlab_camera_default(&cams[c], c, AD_VLAB_VGA, 0);
    AD_CHECK(ad_vlab_camera_dlt(&cams[c], &dlt[c]) == AD_OK);
  }
  const size_t nf = 30, nm = 2;
  AdTrc *trc = ad_trc_new(nf, nm, 60.0);
  AD_CHECK(trc != NULL);
  if (!trc)
    return;
  double *uv = malloc(nf * nm * 2 * 2 * sizeof *uv);
  AdVec3 truth[30][2];
  for (size_t f = 0; f < nf; f++)
    for (size_t k = 0; k < nm; k++) {
      double t = (double)f / 60.0;
      truth[f][k] = ad_v3(0.5 + 0.3 * cos(3 * t + (double)k), 0.5 + 0.3 * sin(3 * t), 0.2 + 0.6 * t);
      for (int c = 0; c < 2; c++)
        ad_vlab_observe(&cams[c], &truth[f][k], 1, 0, NULL, uv + ((f * nm + k) * 2 + (size_t)c) * 2);
    }
  /* Marker 1 hidden from camera 1 in frames 10–14. */
  for (size_t f = 10; f < 15; f++)
    uv[((f * nm + 1) * 2 + 1) * 2] = NAN;
  double res[60];
  size_t gaps = 99;
  AdError err;
  AD_CHECK(ad_recon_trial(trc, res, &gaps, dlt, 2, uv, NULL, &err) == AD_OK);
  AD_CHECK(gaps == 5);
  for (size_t f = 0; f < nf; f++)
    for (size_t k = 0; k < nm; k++) {
      int hidden = k == 1 && f >= 10 && f < 15;
      AD_CHECK(ad_trc_is_valid(trc, f, k) == !hidden);
      if (!hidden)
        AD_CHECK(ad_v3_norm(ad_v3_sub(ad_trc_point(trc, f, k), truth[f][k])) < 1e-10);
      else
        AD_CHECK(isnan(res[f * nm + k]));
    }
  AD_CHECK(ad_recon_trial(trc, NULL, NULL, dlt, 1, uv, NULL, &err) == AD_ERR_BAD_INPUT);
  free(uv);
  ad_trc_free(trc);
}

static void expect_calib_error(const AdVec3 *X, const double *uv, size_t n,
                               const AdDltOptions *opt, AdStatus want, const char *needle)
{
  AdDltCamera cam;
  memset(&cam, 0x5a, sizeof cam);
  AdDltCamera before = cam;
  AdError err;
  AdStatus st = ad_dlt_calibrate(&cam, NULL, NULL, X, uv, n, opt, &err);
  AD_CHECK_MSG(st == want, "status %s, want %s (%s)", ad_status_str(st), ad_status_str(want),
               err.message);
  AD_CHECK_MSG(strstr(err.message, needle) != NULL, "'%s' lacks '%s'", err.message, needle);
  AD_CHECK(memcmp(&cam, &before, sizeof cam) == 0);
}

static void test_degenerate_inputs(void)
{
  AdVlabCamera cam;
  ad_vlab_camera_default(&cam, 0, AD_VLAB_VGA, 0);
  AdVec3 X[NC];
  double uv[2 * NC];
  cube(X);
  ad_vlab_observe(&cam, X, NC, 0, NULL, uv);
  expect_calib_error(X, uv, 5, NULL, AD_ERR_BAD_INPUT, "5 control points: the DLT needs at least 6");
  /* The 9 points of the bottom face: coplanar. */
  expect_calib_error(X, uv, 9, NULL, AD_ERR_DEGENERATE, "coplanar");
  /* The cube's vertical edge x = y = 0 (ids 1, 10, 18) and more points on it. */
  AdVec3 line[7];
  double uvl[14];
  for (int i = 0; i < 7; i++)
    line[i] = ad_v3(0.1 * i, 0.2 * i, 0.15 * i);
  ad_vlab_observe(&cam, line, 7, 0, NULL, uvl);
  expect_calib_error(line, uvl, 7, NULL, AD_ERR_DEGENERATE, "collinear");
  /* Nearly coplanar: 1 mm out of plane over a metre. */
  AdVec3 flat[NC];
  for (int i = 0; i < NC; i++)
    flat[i] = ad_v3(X[i].x, X[i].y, 0.001 * X[i].z);
  double uvf[2 * NC];
  ad_vlab_observe(&cam, flat, NC, 0, NULL, uvf);
  expect_calib_error(flat, uvf, NC, NULL, AD_ERR_DEGENERATE, "coplanar (RMS 0.4 mm off their plane");
  /* All at one place. */
  AdVec3 same[6] = {X[3], X[3], X[3], X[3], X[3], X[3]};
  expect_calib_error(same, uv, 6, NULL, AD_ERR_DEGENERATE, "at the same place");
  /* Not finite. */
  AdVec3 Xn[NC];
  memcpy(Xn, X, sizeof Xn);
  Xn[4].y = NAN;
  expect_calib_error(Xn, uv, NC, NULL, AD_ERR_BAD_INPUT, "control point 5 has a non-finite");
  double uvn[2 * NC];
  memcpy(uvn, uv, sizeof uvn);
  uvn[2 * 7 + 1] = INFINITY;
  expect_calib_error(X, uvn, NC, NULL, AD_ERR_BAD_INPUT, "image point 8 is not a finite pixel");
  /* Every click at the same pixel: the image does not determine a camera. */
  double uvc[2 * NC];
  for (int i = 0; i < NC; i++) {
    uvc[2 * i] = 100;
    uvc[2 * i + 1] = 200;
  }
  expect_calib_error(X, uvc, NC, NULL, AD_ERR_DEGENERATE, "do not determine the camera");
  /* A view whose clicks do not belong to these ids: the technician started
   * at the wrong corner (every click one id late), or swapped two points.
   * Eleven parameters fit anything somehow; the fit's residual (hundreds
   * of px, more than the points' own spread) says it is no camera. */
  double uvs[2 * NC];
  for (int i = 0; i < NC; i++) {
    uvs[2 * i] = uv[2 * ((i + 1) % NC)];
    uvs[2 * i + 1] = uv[2 * ((i + 1) % NC) + 1];
  }
  expect_calib_error(X, uvs, NC, NULL, AD_ERR_DEGENERATE,
                     "the image points do not fit a view of these control points");
  memcpy(uvs, uv, sizeof uvs);
  uvs[2 * 2] = uv[2 * 19];
  uvs[2 * 2 + 1] = uv[2 * 19 + 1];
  uvs[2 * 19] = uv[2 * 2];
  uvs[2 * 19 + 1] = uv[2 * 2 + 1];
  expect_calib_error(X, uvs, NC, NULL, AD_ERR_DEGENERATE, "in the order of the control points?");
  /* Distortion terms need more points than the 11 parameters do. */
  AdDltOptions opt = ad_dlt_default_options();
  opt.n_radial = 3;
  opt.decentring = 1;
  AdVec3 X8[8] = {X[0], X[2], X[6], X[8], X[17], X[19], X[23], X[25]}; /* the corners */
  double uv8[16];
  ad_vlab_observe(&cam, X8, 8, 0, NULL, uv8);
  expect_calib_error(X8, uv8, 8, &opt, AD_ERR_BAD_INPUT, "too few for 16 parameters");
  opt.n_radial = 4;
  expect_calib_error(X, uv, NC, &opt, AD_ERR_BAD_INPUT, "invalid calibration options");
  /* The corners alone are enough for the 11 parameters. */
  AdDltCamera c8;
  AdError err;
  AD_CHECK(ad_dlt_calibrate(&c8, NULL, NULL, X8, uv8, 8, NULL, &err) == AD_OK);
}

int main(void)
{
  AD_TEST_RUN(test_zero_noise_is_exact);
  AD_TEST_RUN(test_noise_within_what_it_allows);
  AD_TEST_RUN(test_distortion_terms_cut_the_error);
  AD_TEST_RUN(test_distortion_refinement_converges);
  AD_TEST_RUN(test_epipolar_line);
  AD_TEST_RUN(test_reconstruction_gaps_and_residuals);
  AD_TEST_RUN(test_trial_to_trc);
  AD_TEST_RUN(test_degenerate_inputs);
  return ad_test_finish();
}
