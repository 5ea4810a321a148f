/* calib.ini: a written calibration reads back to the same doubles, and
 * malformed files get errors naming the line and the reason. */
#include "ad_test.h"
#include "armdyn/calib_io.h"

#include <unistd.h>

static void test_round_trip(void)
{
  AdCalib c;
  ad_calib_init(&c);
  c.n_cameras = 3;
  for (size_t k = 0; k < 3; k++) {
    for (int i = 0; i < 11; i++)
      c.cameras[k].L[i] = (i % 2 ? -1.0 : 1.0) * (1.0 + (double)i) / (3.0 + (double)k) * 123.456789;
    for (int i = 0; i < 5; i++)
      c.cameras[k].dist[i] = k == 1 ? 1e-7 / (double)(i + 1) : 0.0;
    if (k == 1) {
      c.cameras[k].has_centre = 1;
      c.cameras[k].centre_px[0] = 321.123456789;
      c.cameras[k].centre_px[1] = 239.987654321;
    }
    c.rms_px[k] = 0.1 * (double)(k + 1) / 3.0;
    c.n_points[k] = 20 + k;
    snprintf(c.view[k], sizeof c.view[k], "cam%zu view.csv", k + 1);
  }
  snprintf(c.cube, sizeof c.cube, "data/cubes/cube-1m.csv");
  c.rms_3d_m = 0.00084;
  char path[] = "/tmp/armdyn-calib-XXXXXX";
  int fd = mkstemp(path);
  AD_CHECK(fd >= 0);
  close(fd);
  AdError err;
  AD_CHECK_MSG(ad_calib_write(path, &c, &err) == AD_OK, "%s", err.message);
  AdCalib r;
  AD_CHECK_MSG(ad_calib_read(path, &r, &err) == AD_OK, "%s", err.message);
  AD_CHECK(r.n_cameras == 3);
  for (size_t k = 0; k < 3; k++) {
    AD_CHECK(memcmp(r.cameras[k].L, c.cameras[k].L, sizeof c.cameras[k].L) == 0);
    AD_CHECK(memcmp(r.cameras[k].dist, c.cameras[k].dist, sizeof c.cameras[k].dist) == 0);
    AD_CHECK(r.cameras[k].has_centre == (k == 1));
    if (k == 1)
      AD_CHECK(memcmp(r.cameras[k].centre_px, c.cameras[k].centre_px, sizeof c.cameras[k].centre_px) == 0);
    AD_CHECK(r.rms_px[k] == c.rms_px[k] && r.n_points[k] == c.n_points[k]);
    AD_CHECK(strcmp(r.view[k], c.view[k]) == 0);
  }
  AD_CHECK(strcmp(r.cube, c.cube) == 0);
  AD_CHECK_REL(r.rms_3d_m, 0.00084, 1e-15, 0);
  AD_CHECK(isnan(r.mean_3d_m));
  remove(path);
  c.cameras[2].L[4] = NAN;
  AD_CHECK(ad_calib_write(path, &c, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "camera 3: L5 is not finite") != NULL);
  AD_CHECK(ad_calib_read("/nonexistent/calib.ini", &r, &err) == AD_ERR_IO);
}

static const char good_head[] = "[calibration]\ncameras = 1\n[camera 1]\n";

static void expect(const char *text, const char *needle)
{
  AdCalib c;
  AdError err;
  AdStatus st = ad_calib_parse(text, "c.ini", &c, &err);
  AD_CHECK_MSG(st == AD_ERR_PARSE, "status %d for %s", (int)st, text);
  AD_CHECK_MSG(strstr(err.message, needle) != NULL, "'%s' lacks '%s'", err.message, needle);
}

static void test_errors(void)
{
  char buf[2048] = "", ls[1024] = "";
  for (int i = 1; i <= 11; i++) {
    char l[64];
    snprintf(l, sizeof l, "L%d = %d\n", i, i);
    strcat(ls, l);
  }
  /* A minimal valid file, with comments and blanks. */
  snprintf(buf, sizeof buf, "# c\n ; d\n\n%s%s[future]\nx = y\n", good_head, ls);
  AdCalib c;
  AdError err;
  AD_CHECK_MSG(ad_calib_parse(buf, "c.ini", &c, &err) == AD_OK, "%s", err.message);
  AD_CHECK(c.n_cameras == 1 && c.cameras[0].L[10] == 11.0 && c.cameras[0].dist[0] == 0.0);
  AD_CHECK(isnan(c.rms_px[0]));
  expect("", "no [calibration] section");
  expect("cameras = 1\n", "c.ini:1: 'cameras' comes before any [section]");
  expect("[calibration\n", "c.ini:1: malformed section header");
  expect("[calibration]\ncameras = 0\n", "c.ini:2: cameras = '0'");
  expect("[calibration]\ncameras = 1\n", "no [camera 1]");
  expect("[calibration]\ncameras = 1\n[camera 1]\nL1 = 1\n", "c.ini:3: [camera 1] lacks L2");
  snprintf(buf, sizeof buf, "%s%sL3 = 2\n", good_head, ls);
  expect(buf, "c.ini:15: [camera 1]: 'L3' is given twice (also line 6)");
  snprintf(buf, sizeof buf, "%sL1 = abc\n", good_head);
  expect(buf, "c.ini:4: L1 = 'abc' is not a finite number");
  snprintf(buf, sizeof buf, "%s%s[camera 2]\n%s", good_head, ls, ls);
  expect(buf, "c.ini:15: [camera 2] but cameras = 1");
  expect("[calibration]\n[camera 17]\n", "c.ini:2: [camera 17]: cameras are numbered 1 to 16");
  expect("[calibration]\ncameras = 1\nnonsense\n", "c.ini:3: expected 'key = value'");
  expect("[calibration]\nformat = other 2\n", "c.ini:2: format 'other 2'");
  snprintf(buf, sizeof buf, "%s%su0_px = 3\n", good_head, ls);
  expect(buf, "c.ini:3: [camera 1]: u0_px and v0_px go together");
}

int main(void)
{
  AD_TEST_RUN(test_round_trip);
  AD_TEST_RUN(test_errors);
  return ad_test_finish();
}
