/* test_calib_solve.c — ad_calib_solve (calib_solve.h), the one path from
 * clicks to a calibration for the CLI and the application: with the true
 * projections of the 1 m cube by the virtual lab's two cameras (VGA and
 * 1080p, no lens distortion) every residual and 3D error is ~0 (the DLT is
 * exact for a pinhole camera) and each camera's L reprojects the cube
 * points onto the truth; a point left out in one camera has no residual
 * there and no 3D error (seen by one camera only) while the others keep
 * theirs; fewer than 6 points in a camera is refused naming that camera;
 * one camera alone gives no 3D error; the verdict's thresholds are UI.md's.
 * Truth: the virtual lab's projections, never the solver's own output. */
#include "ad_test.h"
#include "armdyn/calib_solve.h"
#include "armdyn/vlab_cameras.h"

#include <math.h>

#define NP AD_VLAB_CUBE_POINTS

static void test_exact(void)
{
  for (int res = 0; res < 2; res++) {
    AdVec3 X[NP];
    int ids[NP];
    ad_vlab_cube_points(X, ids, 1.0);
    double xyz[NP * 3], uv[NP * 2 * 2], one[NP * 2];
    for (int i = 0; i < NP; i++) {
      xyz[3 * i] = X[i].x;
      xyz[3 * i + 1] = X[i].y;
      xyz[3 * i + 2] = X[i].z;
    }
    AdVlabCamera cam[2];
    for (int c = 0; c < 2; c++) {
      ad_vlab_camera_default(&cam[c], c, (AdVlabResolution)res, 0);
      AD_CHECK(ad_vlab_observe(&cam[c], X, NP, 0, NULL, one) == NP);
      for (int i = 0; i < NP; i++) {
        uv[(i * 2 + c) * 2] = one[2 * i];
        uv[(i * 2 + c) * 2 + 1] = one[2 * i + 1];
      }
    }
    /* Point 4 left out in camera 1. */
    uv[(4 * 2 + 0) * 2] = uv[(4 * 2 + 0) * 2 + 1] = NAN;
    AdCalib calib;
    ad_calib_init(&calib);
    AdCalibSolveReport rep;
    double res_px[NP * 2], e3d[NP];
    AdError err;
    AD_CHECK(ad_calib_solve(&calib, res_px, e3d, &rep, xyz, NP, uv, 2, NULL, &err) == AD_OK);
    AD_CHECK(calib.n_cameras == 2 && rep.has_3d && rep.n_3d == NP - 1);
    AD_CHECK(rep.n_used[0] == NP - 1 && rep.n_used[1] == NP);
    AD_CHECK(isnan(res_px[4 * 2 + 0]) && isfinite(res_px[4 * 2 + 1]) && isnan(e3d[4]));
    double worst_px = 0, worst_mm = 0, worst_reproj = 0;
    for (int i = 0; i < NP; i++) {
      for (int c = 0; c < 2; c++) {
        if (isfinite(res_px[i * 2 + c]))
          worst_px = fmax(worst_px, res_px[i * 2 + c]);
        double u, v;
        AD_CHECK(ad_dlt_project(&calib.cameras[c], X[i], &u, &v) == 0);
        ad_vlab_observe(&cam[c], &X[i], 1, 0, NULL, one);
        worst_reproj = fmax(worst_reproj, hypot(u - one[0], v - one[1]));
      }
      if (i != 4)
        worst_mm = fmax(worst_mm, 1e3 * e3d[i]);
    }
    AD_CHECK_MSG(worst_px < 1e-6, "largest residual %.3g px", worst_px);
    AD_CHECK_MSG(worst_reproj < 1e-6, "largest reprojection off the truth %.3g px", worst_reproj);
    AD_CHECK_MSG(worst_mm < 1e-6, "largest 3D error %.3g mm", worst_mm);
    AD_CHECK(calib.rms_3d_m < 1e-9 && rep.rms_3d_m == calib.rms_3d_m);

    /* Camera 2 with 5 points: refused, naming camera 2 (index 1). */
    for (int i = 5; i < NP; i++)
      uv[(i * 2 + 1) * 2] = NAN;
    AD_CHECK(ad_calib_solve(&calib, res_px, e3d, &rep, xyz, NP, uv, 2, NULL, &err) ==
             AD_ERR_BAD_INPUT);
    AD_CHECK(rep.failed_camera == 1);

    /* One camera: calibrated, no 3D error. */
    double uv1[NP * 2];
    ad_vlab_observe(&cam[0], X, NP, 0, NULL, uv1);
    AD_CHECK(ad_calib_solve(&calib, res_px, e3d, &rep, xyz, NP, uv1, 1, NULL, &err) == AD_OK);
    AD_CHECK(!rep.has_3d && isnan(calib.rms_3d_m) && isnan(e3d[0]));
  }
}

static void test_verdict(void)
{
  AD_CHECK(ad_calib_verdict(0.0) == AD_CALIB_GOOD && ad_calib_verdict(2.0) == AD_CALIB_GOOD);
  AD_CHECK(ad_calib_verdict(2.0001) == AD_CALIB_ACCEPTABLE);
  AD_CHECK(ad_calib_verdict(5.0) == AD_CALIB_ACCEPTABLE);
  AD_CHECK(ad_calib_verdict(5.0001) == AD_CALIB_RECALIBRATE);
}

int main(void)
{
  AD_TEST_RUN(test_exact);
  AD_TEST_RUN(test_verdict);
  return ad_test_finish();
}
