/* Conformance of the DLT and the reconstruction on real data nobody here
 * made (shared/data/dlt, see its README): vailá's 8-camera calibration
 * (published coefficients, the 25 surveyed points' 3D error) and the
 * textbook 4-view cube and 2-camera room (upstream figures). Skips when
 * ARMDYN_CONFORMANCE_DATA is unset. */
#include "ad_test.h"
#include "armdyn/csv.h"
#include "armdyn/dlt.h"
#include "armdyn/reconstruct.h"

static int conformance_missing;

static AdCsv *read_csv(const char *rel)
{
  char path[4096];
  if (!ad_test_conformance_path(path, sizeof path, rel)) {
    conformance_missing = 1;
    return NULL;
  }
  AdCsv *csv = NULL;
  AdError err;
  AD_CHECK_MSG(ad_csv_read(path, &csv, &err) == AD_OK, "%s", err.message);
  return csv;
}

static double cell(const AdCsv *csv, size_t row, const char *col)
{
  int c = ad_csv_find(csv, col);
  AD_CHECK_MSG(c >= 0, "column %s missing", col);
  double v = NAN;
  AdError err;
  if (c >= 0)
    AD_CHECK_MSG(ad_csv_double(csv, row, (size_t)c, &v, &err) == AD_OK, "%s", err.message);
  return v;
}

/* vailá: 25 points (5 poles × 5 heights), 8 cameras. */
static void test_vaila_8cam(void)
{
  char path[4096];
  if (!ad_test_conformance_path(path, sizeof path, "dlt/vaila-8cam/ref3d_realworld/ref3d_realworld.csv")) {
    conformance_missing = 1;
    return;
  }
  FILE *f = fopen(path, "r");
  AD_CHECK(f != NULL);
  if (!f)
    return;
  AdVec3 X[25];
  size_t n = 0;
  while (n < 25 && fscanf(f, "%lf,%lf,%lf", &X[n].x, &X[n].y, &X[n].z) == 3)
    n++;
  fclose(f);
  AD_CHECK(n == 25);

  AdDltCamera mine[8], published[8];
  double uv_all[25 * 8 * 2];
  const double rms_readme[8] = {4.99, 6.53, 10.60, 8.19, 6.24, 7.35, 12.09, 7.84};
  for (int c = 0; c < 8; c++) {
    char rel[256];
    snprintf(rel, sizeof rel, "dlt/vaila-8cam/pixelcorrds/c%02d_markers_1_line.csv", c + 1);
    AdCsv *px = read_csv(rel);
    snprintf(rel, sizeof rel, "dlt/vaila-8cam/dlt3d/c%02d_markers_1_line.dlt3d", c + 1);
    AdCsv *dl = read_csv(rel);
    if (!px || !dl) {
      ad_csv_free(px);
      ad_csv_free(dl);
      return;
    }
    double uv[50];
    for (size_t i = 0; i < 25; i++) {
      char name[32];
      snprintf(name, sizeof name, "p%zu_x", i + 1);
      uv[2 * i] = cell(px, 0, name);
      snprintf(name, sizeof name, "p%zu_y", i + 1);
      uv[2 * i + 1] = cell(px, 0, name);
      uv_all[(i * 8 + (size_t)c) * 2] = uv[2 * i];
      uv_all[(i * 8 + (size_t)c) * 2 + 1] = uv[2 * i + 1];
    }
    /* The upstream header mislabels the last three columns: by position. */
    AD_CHECK(ad_csv_n_cols(dl) == 12);
    memset(&published[c], 0, sizeof published[c]);
    AdError err;
    for (size_t k = 0; k < 11; k++)
      AD_CHECK(ad_csv_double(dl, 0, k + 1, &published[c].L[k], &err) == AD_OK);

    AdDltOptions opt = ad_dlt_default_options();
    opt.method = AD_DLT_PLAIN;
    AdDltReport rep;
    AD_CHECK_MSG(ad_dlt_calibrate(&mine[c], &rep, NULL, X, uv, 25, &opt, &err) == AD_OK, "%s",
                 err.message);
    /* Published to 6 decimals: relative 1e-4 plus half the last printed digit. */
    for (int k = 0; k < 11; k++)
      AD_CHECK_ABS(mine[c].L[k], published[c].L[k], 1e-4 * fabs(published[c].L[k]) + 5e-7);
    /* The reprojection RMS of the published coefficients (README). */
    double s = 0;
    for (size_t i = 0; i < 25; i++) {
      double u, v;
      AD_CHECK(ad_dlt_project(&published[c], X[i], &u, &v) == 0);
      s += (u - uv[2 * i]) * (u - uv[2 * i]) + (v - uv[2 * i + 1]) * (v - uv[2 * i + 1]);
    }
    AD_CHECK_ABS(sqrt(s / 25.0), rms_readme[c], 0.005);
    AD_CHECK_ABS(rep.rms_px, rms_readme[c], 0.01);
    printf("camera %d: RMS %.3f px (README %.2f)\n", c + 1, rep.rms_px, rms_readme[c]);
    ad_csv_free(px);
    ad_csv_free(dl);
  }
  /* The 25 points from all 8 cameras and from cameras 1 + 2 (README: mean
   * 0.035 m, max 0.086 m; mean 0.033 m, max 0.082 m). */
  AdReconOptions ro = ad_recon_default_options();
  ro.reweight = 0;
  AdControlError ce;
  AdError err;
  AD_CHECK(ad_recon_control_error(&ce, NULL, published, 8, X, uv_all, 25, &ro, &err) == AD_OK);
  printf("8 cameras: mean %.4f m, max %.4f m\n", ce.mean_m, ce.max_m);
  AD_CHECK_ABS(ce.mean_m, 0.035, 0.0005);
  AD_CHECK_ABS(ce.max_m, 0.086, 0.0005);
  double uv12[25 * 2 * 2];
  for (size_t i = 0; i < 25; i++)
    for (int k = 0; k < 4; k++)
      uv12[i * 4 + (size_t)k] = uv_all[i * 16 + (size_t)k];
  AD_CHECK(ad_recon_control_error(&ce, NULL, published, 2, X, uv12, 25, &ro, &err) == AD_OK);
  printf("cameras 1+2: mean %.4f m, max %.4f m\n", ce.mean_m, ce.max_m);
  AD_CHECK_ABS(ce.mean_m, 0.033, 0.0005);
  AD_CHECK_ABS(ce.max_m, 0.082, 0.0006); /* 0.0815 here: the README rounds to 2 digits */
  /* Our own calibration gives the same figure (it reproduces the coefficients). */
  AD_CHECK(ad_recon_control_error(&ce, NULL, mine, 8, X, uv_all, 25, &ro, &err) == AD_OK);
  AD_CHECK_ABS(ce.mean_m, 0.035, 0.0005);
  AD_CHECK_ABS(ce.max_m, 0.086, 0.0005);
  AD_CHECK(ad_recon_control_error(&ce, NULL, mine, 2, X, uv12, 25, &ro, &err) == AD_OK);
  AD_CHECK_ABS(ce.mean_m, 0.033, 0.0005);
  AD_CHECK_ABS(ce.max_m, 0.082, 0.0006);
}

/* A 14.5 × 12.3 × 14.5 cm box in 4 photographs (upstream normalised DLT). */
static void test_cube_4views(void)
{
  AdCsv *obj = read_csv("dlt/cube-4views/object_points_cm.csv");
  AdCsv *img = read_csv("dlt/cube-4views/image_points_px.csv");
  if (!obj || !img) {
    ad_csv_free(obj);
    ad_csv_free(img);
    return;
  }
  AdVec3 X[8];
  double uv[8 * 4 * 2];
  for (size_t i = 0; i < 8; i++) {
    X[i] = ad_v3(cell(obj, i, "X_cm") / 100, cell(obj, i, "Y_cm") / 100, cell(obj, i, "Z_cm") / 100);
    for (int c = 0; c < 4; c++) {
      char name[8];
      snprintf(name, sizeof name, "u%d", c + 1);
      uv[(i * 4 + (size_t)c) * 2] = cell(img, i, name);
      snprintf(name, sizeof name, "v%d", c + 1);
      uv[(i * 4 + (size_t)c) * 2 + 1] = cell(img, i, name);
    }
  }
  /* reference_results_blessed.txt: RMS per view, L1..L11 per view (cm,
   * L12 = 1), the 4-view reconstruction of the corners and its mean error. */
  const double rms_norm[4] = {2.57965902006, 3.04214261951, 6.16791729721, 2.79210779319};
  const double rms_plain[4] = {2.581, 3.045, 6.173, 2.791};
  const double L_up[4][11] = {
    {2.95265206e+01, -8.97370130e+00, -6.96531802e-01, 1.30358419e+03, -4.06246400e+00,
     -8.02186056e+00, -2.44358618e+01, 1.14686150e+03, 4.94180751e-03, 6.18568358e-03,
     -1.68242140e-03},
    {3.19407422e+01, 1.26911035e+01, -4.63671185e+00, 1.09701804e+03, 1.86877074e+00,
     -9.99243817e+00, -2.56231471e+01, 1.18695817e+03, 1.43560285e-03, 9.01401595e-03,
     -2.88449313e-03},
    {1.16209215e+01, 2.44307350e+01, -8.06307139e-01, 1.07849968e+03, 5.33446749e+00,
     -5.99924577e+00, -2.22602954e+01, 8.68588147e+02, -4.81341554e-03, 3.71965408e-03,
     3.40587076e-04},
    {3.04486953e+01, 2.06678879e+00, -1.52883726e+01, 1.20481687e+03, -7.87459694e-01,
     -2.66125606e+01, -1.32016005e+01, 1.50953468e+03, 6.16247151e-04, 2.74227353e-03,
     -1.03889378e-02}};
  const double rec_up[8][3] = {{-8.09297218e-02, -7.60766130e-02, 8.18317612e-02},
                               {6.14967987e-02, 1.23308395e+01, -3.34614720e-02},
                               {1.43971386e+01, 1.22842067e+01, -1.01040774e-01},
                               {1.46310434e+01, 6.92701815e-02, 5.15954438e-02},
                               {9.68520833e-03, 6.59756252e-02, 1.44007915e+01},
                               {1.07361971e-02, 1.22785425e+01, 1.45588380e+01},
                               {1.45309228e+01, 1.23050727e+01, 1.45759737e+01},
                               {1.44428869e+01, -6.01772394e-02, 1.44702910e+01}};
  /* Upstream scales both point sets by the standard deviation of all
   * their coordinates pooled (numpy's np.std), we by Hartley's RMS
   * distance √3 / √2 (REFERENCE §1): with 8 points for 11 parameters the
   * algebraic minimum moves a little. (Upstream's scaling, tried outside
   * the project, gives all of its figures to the printed digits.) The
   * tolerances below hold that gap with a margin and are all smaller than
   * the gap of an unnormalised DLT, which fails them (measured: L up to
   * 3e-3 relative against 2e-2 … 0.44, corners 0.025 mm against 0.077 mm,
   * mean error 0.10821 against 0.10793 cm for upstream's 0.10873). */
  for (int method = 0; method < 2; method++) {
    AdDltCamera cams[4];
    for (int c = 0; c < 4; c++) {
      double v[16];
      for (size_t i = 0; i < 8; i++) {
        v[2 * i] = uv[(i * 4 + (size_t)c) * 2];
        v[2 * i + 1] = uv[(i * 4 + (size_t)c) * 2 + 1];
      }
      AdDltOptions opt = ad_dlt_default_options();
      opt.method = method ? AD_DLT_PLAIN : AD_DLT_NORMALISED;
      AdDltReport rep;
      AdError err;
      AD_CHECK_MSG(ad_dlt_calibrate(&cams[c], &rep, NULL, X, v, 8, &opt, &err) == AD_OK, "%s",
                   err.message);
      printf("%s view %d: RMS %.6f px\n", method ? "plain" : "normalised", c + 1, rep.rms_px);
      if (method == 0)
        AD_CHECK_ABS(rep.rms_px, rms_norm[c], 1e-3);
      else
        AD_CHECK_ABS(rep.rms_px, rms_plain[c], 1e-3);
      if (method == 0) {
        /* metres → cm: L1..L3, L5..L7 and L9..L11 scale by 1/100 */
        for (int k = 0; k < 11; k++) {
          double scale = (k == 3 || k == 7) ? 1.0 : 0.01;
          AD_CHECK_REL(cams[c].L[k] * scale, L_up[c][k], 5e-3, 0);
        }
      }
    }
    AdReconOptions ro = ad_recon_default_options();
    ro.reweight = 0;
    AdControlError ce;
    AdError err;
    AD_CHECK(ad_recon_control_error(&ce, NULL, cams, 4, X, uv, 8, &ro, &err) == AD_OK);
    printf("%s: mean 3D error %.6f cm\n", method ? "plain" : "normalised", ce.mean_m * 100);
    AD_CHECK_ABS(ce.mean_m * 100, method ? 0.1079 : 0.10873080, method ? 1e-4 : 6e-4);
    if (method == 0)
      for (size_t i = 0; i < 8; i++) {
        AdVec3 p;
        AD_CHECK(ad_recon_point(&p, NULL, NULL, cams, 4, uv + i * 8, &ro) == AD_OK);
        double d = ad_v3_norm(ad_v3_sub(ad_v3_scale(p, 100.0),
                                        ad_v3(rec_up[i][0], rec_up[i][1], rec_up[i][2])));
        AD_CHECK_MSG(d < 0.004, "corner %zu: %.5f cm from upstream", i + 1, d);
      }
  }
  ad_csv_free(obj);
  ad_csv_free(img);
}

/* 6 room points, 2 cameras: the upstream reconstruction of point 1. */
static void test_room_2cams(void)
{
  AdCsv *csv = read_csv("dlt/cube-4views/room_2cams_6points.csv");
  if (!csv)
    return;
  AdVec3 X[6];
  double uv[2][12];
  for (size_t i = 0; i < 6; i++) {
    X[i] = ad_v3(cell(csv, i, "X_mm") / 1000, cell(csv, i, "Y_mm") / 1000, cell(csv, i, "Z_mm") / 1000);
    uv[0][2 * i] = cell(csv, i, "u_cam1");
    uv[0][2 * i + 1] = cell(csv, i, "v_cam1");
    uv[1][2 * i] = cell(csv, i, "u_cam2");
    uv[1][2 * i + 1] = cell(csv, i, "v_cam2");
  }
  AdDltCamera cams[2];
  AdError err;
  for (int c = 0; c < 2; c++)
    AD_CHECK_MSG(ad_dlt_calibrate(&cams[c], NULL, NULL, X, uv[c], 6, NULL, &err) == AD_OK, "%s",
                 err.message);
  double q[4] = {1810, 885, 1734, 952};
  AdVec3 p;
  AdReconOptions ro = ad_recon_default_options();
  ro.reweight = 0;
  AD_CHECK(ad_recon_point(&p, NULL, NULL, cams, 2, q, &ro) == AD_OK);
  printf("room point 1: %.4f %.4f %.4f mm\n", p.x * 1e3, p.y * 1e3, p.z * 1e3);
  AD_CHECK_ABS(p.x * 1e3, -0.131704156, 0.01);
  AD_CHECK_ABS(p.y * 1e3, 0.871539661, 0.01);
  AD_CHECK_ABS(p.z * 1e3, 2549.75288, 0.01);
  ad_csv_free(csv);
}

int main(void)
{
  AD_TEST_RUN(test_vaila_8cam);
  AD_TEST_RUN(test_cube_4views);
  AD_TEST_RUN(test_room_2cams);
  if (conformance_missing && ad_test_checks == 0)
    return AD_TEST_SKIP;
  return ad_test_finish();
}
