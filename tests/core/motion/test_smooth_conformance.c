/* Smoothing against real data nobody here produced (conformance, reads
 * ARMDYN_CONFORMANCE_DATA/smoothing, skips when it is not set):
 *  - Pezzack, Norman & Winter (1977) as reprinted by Vint & Hinrichs
 *    (1996): a lever's filmed angle and its accelerometer-measured angular
 *    acceleration. The RMS error of each smoother's second derivative
 *    against the accelerometer is printed and bounded.
 *  - a filmed ball toss at 30 Hz: the vertical acceleration is g.
 */
#include "ad_test.h"
#include "armdyn/smooth.h"

#include <math.h>

enum { MAX_ROWS = 400 };

/* Rows of `ncol` numbers; other lines (titles, headers) are skipped. */
static int read_table(const char *path, int ncol, double rows[][4])
{
  FILE *f = fopen(path, "r");
  if (!f)
    return -1;
  char line[512];
  int n = 0;
  while (n < MAX_ROWS && fgets(line, sizeof line, f)) {
    double v[4];
    int got = sscanf(line, "%lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]);
    if (got == ncol) {
      for (int k = 0; k < ncol; k++)
        rows[n][k] = v[k];
      n++;
    }
  }
  fclose(f);
  return n;
}

static double rows_[MAX_ROWS][4];

/* RMS of a − b over [from, to). */
static double rms(const double *a, const double *b, int from, int to)
{
  double s = 0.0;
  for (int i = from; i < to; i++)
    s += (a[i] - b[i]) * (a[i] - b[i]);
  return sqrt(s / (to - from));
}

static void test_pezzack(void)
{
  char path[1024];
  if (!ad_test_conformance_path(path, sizeof path, "smoothing/Pezzack.txt"))
    exit(AD_TEST_SKIP);
  int n = read_table(path, 4, rows_);
  AD_CHECK_MSG(n == 142, "%s: %d samples, expected 142", path, n);
  if (n < 100)
    return;
  double rate = 1.0 / (rows_[1][0] - rows_[0][0]);
  double angle[MAX_ROWS], acc[MAX_ROWS], s[MAX_ROWS], sdd[MAX_ROWS];
  for (int i = 0; i < n; i++)
    acc[i] = rows_[i][3];
  struct {
    const char *name;
    AdSmoothMethod method;
    int m;
    double fc;
    double bound_all, bound_mid; /* rad/s², RMS over all / middle samples */
  } cases[] = {
      {"GCV quintic spline", AD_SMOOTH_SPLINE_GCV, 3, 0.0, 5.0, 5.0},
      {"GCV cubic spline", AD_SMOOTH_SPLINE_GCV, 2, 0.0, 8.0, 8.5},
      {"quintic spline, 5 Hz", AD_SMOOTH_SPLINE_CUTOFF, 3, 5.0, 5.0, 5.0},
      {"cubic spline, 5 Hz", AD_SMOOTH_SPLINE_CUTOFF, 2, 5.0, 5.5, 5.5},
      {"Butterworth, 5 Hz", AD_SMOOTH_BUTTERWORTH, 2, 5.0, 5.0, 5.5},
  };
  const char *col_name[] = {"", "raw", "noisy"};
  for (int col = 1; col <= 2; col++) {
    for (int i = 0; i < n; i++)
      angle[i] = rows_[i][col];
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
      AdSmoother *w = ad_smoother_new((size_t)n);
      AdSmoothOptions o = ad_smooth_default_options();
      o.method = cases[c].method;
      o.spline_m = cases[c].m;
      o.cutoff_hz = cases[c].fc > 0 ? cases[c].fc : o.cutoff_hz;
      AdSmoothReport rep;
      AdError err;
      AD_CHECK(ad_smooth(w, &o, rate, (size_t)n, angle, NULL, s, NULL, sdd, NULL, &rep, &err) ==
               AD_OK);
      double e_all = rms(sdd, acc, 0, n), e_mid = rms(sdd, acc, 10, n - 10);
      printf("Pezzack %-5s %-20s cut-off %5.2f Hz: RMS error of the angular acceleration "
             "%6.2f rad/s^2 (all), %6.2f rad/s^2 (without 10 samples at each end)\n",
             col_name[col], cases[c].name, rep.cutoff_hz, e_all, e_mid);
      AD_CHECK_MSG(e_all < cases[c].bound_all && e_mid < cases[c].bound_mid,
                   "%s %s: %g, %g", col_name[col], cases[c].name, e_all, e_mid);
      ad_smoother_free(w);
    }
  }
}

static void test_balltoss(void)
{
  char path[1024];
  if (!ad_test_conformance_path(path, sizeof path, "smoothing/balltoss.txt"))
    exit(AD_TEST_SKIP);
  int n = read_table(path, 3, rows_);
  AD_CHECK_MSG(n >= 20, "%s: %d samples", path, n);
  if (n < 20)
    return;
  double rate = 1.0 / (rows_[1][0] - rows_[0][0]);
  double y[MAX_ROWS], s[MAX_ROWS], sdd[MAX_ROWS];
  for (int i = 0; i < n; i++)
    y[i] = rows_[i][2];
  AdSmoother *w = ad_smoother_new((size_t)n);
  for (int m = 2; m <= 3; m++) {
    AdSmoothOptions o = ad_smooth_default_options();
    o.spline_m = m;
    AdSmoothReport rep;
    AD_CHECK(ad_smooth(w, &o, rate, (size_t)n, y, NULL, s, NULL, sdd, NULL, &rep, NULL) ==
             AD_OK);
    /* The cubic's acceleration is 0 at the ends: average the middle. */
    double g = 0.0;
    int k = 0;
    for (int i = 4; i < n - 4; i++, k++)
      g += sdd[i];
    g /= k;
    printf("ball toss: GCV spline M = %d, cut-off %.2f Hz, vertical acceleration %.3f m/s^2\n",
           m, rep.cutoff_hz, g);
    AD_CHECK_ABS(g, -9.81, 0.3);
  }
  ad_smoother_free(w);
}

int main(void)
{
  AD_TEST_RUN(test_pezzack);
  AD_TEST_RUN(test_balltoss);
  return ad_test_finish();
}
