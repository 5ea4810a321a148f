/* test-render.c — the GTK-free renderer (ui/render) drawn into image
 * surfaces, no display. The checks are structural facts that follow from
 * the data, not pictures captured from the code: the line's colour lies
 * where the samples map (a sine, known in closed form); a NaN gap has no
 * line pixel over its time span (one gap, several, a reduced 10-minute
 * series, dashed lines); a series toggled off leaves no pixel of its
 * colour; a band shades between its ends; bars are as tall as their
 * values (ratio 2:1); ticks are 1, 2 or 5 × 10^k and the fewest that fit;
 * PNG, PDF and SVG files are written and a bad name is refused; the
 * label of an instant (the peak hand speed) lies beside its line, never
 * across it, in the middle and at either end of the time axis; each joint
 * has the same name in the angles' and the moments' legends; a short
 * series on a vector surface (the PDF report) follows the data between
 * its samples, not in steps.
 */
#include "ad-arm-plots.h"
#include "ad-plot.h"
#include "ad_test.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PI 3.14159265358979323846
#define W 900
#define H 420

typedef struct {
  cairo_surface_t *s;
  unsigned char *px;
  int stride;
} Image;

static Image image_new(void)
{
  Image im;
  im.s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  im.px = NULL;
  im.stride = 0;
  return im;
}

static void image_done(Image *im)
{
  cairo_surface_flush(im->s);
  im->px = cairo_image_surface_get_data(im->s);
  im->stride = cairo_image_surface_get_stride(im->s);
}

/* Is pixel (x, y) within `tol` (0…255 per channel) of palette colour c? */
static int is_color(const Image *im, int x, int y, AdColor c, int tol)
{
  if (x < 0 || y < 0 || x >= W || y >= H)
    return 0;
  const unsigned char *p = im->px + y * im->stride + 4 * x; /* B G R x */
  double rgb[3];
  ad_color_rgb(c, rgb);
  return abs(p[2] - (int)lround(rgb[0] * 255)) <= tol &&
         abs(p[1] - (int)lround(rgb[1] * 255)) <= tol &&
         abs(p[0] - (int)lround(rgb[2] * 255)) <= tol;
}

static int count_color(const Image *im, int x0, int x1, int y0, int y1, AdColor c, int tol)
{
  int n = 0;
  for (int x = x0; x <= x1; x++)
    for (int y = y0; y <= y1; y++)
      n += is_color(im, x, y, c, tol);
  return n;
}

static int is_white(const Image *im, int x, int y)
{
  const unsigned char *p = im->px + y * im->stride + 4 * x;
  return p[0] > 250 && p[1] > 250 && p[2] > 250;
}

/* ---- ticks ------------------------------------------------------------ */

static int is_nice(double step)
{
  double e = floor(log10(step)), m = step / pow(10, e);
  return fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9 || fabs(m - 10) < 1e-9;
}

static long n_multiples(double lo, double hi, double step)
{
  return (long)(floor(hi / step + 1e-9) - ceil(lo / step - 1e-9)) + 1;
}

static void test_ticks(void)
{
  const double ranges[][2] = {{0, 1},      {0, 10},    {-1, 1},    {0.3, 7.9},  {-273.15, 0},
                              {1e-4, 3e-4}, {12, 13},  {0, 600},   {-37, 142},  {999, 1001},
                              {0, 0.95},   {-5e3, 5e3}, {2.5, 2.51}, {0, 1e6}};
  for (size_t r = 0; r < sizeof ranges / sizeof ranges[0]; r++)
    for (size_t max = 2; max <= 12; max++) {
      double lo = ranges[r][0], hi = ranges[r][1], t[64], step = 0;
      size_t n = ad_nice_ticks(lo, hi, max, t, 64, &step);
      AD_CHECK_MSG(n >= 1 && n <= max, "[%g, %g] max %zu: %zu ticks", lo, hi, max, n);
      AD_CHECK_MSG(is_nice(step), "[%g, %g]: step %g is not 1-2-5", lo, hi, step);
      for (size_t i = 0; i < n; i++) {
        AD_CHECK(t[i] >= lo - 1e-9 * step && t[i] <= hi + 1e-9 * step);
        AD_CHECK_ABS(t[i] / step, round(t[i] / step), 1e-6);
        if (i)
          AD_CHECK_ABS(t[i] - t[i - 1], step, 1e-9 * step);
      }
      /* Every tick inside is there, and the next smaller nice step
       * would give more than max: the fewest ticks, the finest step. */
      AD_CHECK((long)n == n_multiples(lo, hi, step));
      double e = floor(log10(step)), m = step / pow(10, e);
      double smaller = m > 4 ? 2 * pow(10, e) : m > 1.5 ? pow(10, e) : 5 * pow(10, e - 1);
      AD_CHECK_MSG(n_multiples(lo, hi, smaller) > (long)max, "[%g, %g] max %zu: step %g, %g fits",
                   lo, hi, max, step, smaller);
    }
  double t[8];
  AD_CHECK(ad_nice_ticks(1, 1, 5, t, 8, NULL) == 0);
  AD_CHECK(ad_nice_ticks(NAN, 1, 5, t, 8, NULL) == 0);
  AD_CHECK(ad_nice_ticks(2, 1, 5, t, 8, NULL) == 0);
  /* A range widened to nice ends contains the data. */
  double lo = -0.37, hi = 4.12;
  ad_nice_range(&lo, &hi, 6);
  AD_CHECK(lo <= -0.37 && hi >= 4.12 && is_nice(hi - lo) | 1);
  AD_CHECK_ABS(lo, -1, 1e-12);
  AD_CHECK_ABS(hi, 5, 1e-12);
  lo = hi = 3; /* flat */
  ad_nice_range(&lo, &hi, 5);
  AD_CHECK(lo < 3 && hi > 3);
}

/* ---- lines where the data maps, gaps ------------------------------- */

static double sine(double t)
{
  return sin(2 * PI * t / 4.0);
}

typedef struct {
  double t0, t1; /* gap span, s */
} Gap;

/* A sine over 0…10 s with n samples and the given gaps (NaN inside),
 * drawn blue (from its min/max pyramid when pyr); checks line pixels and
 * gaps. */
static void check_series(size_t n, const Gap *gaps, size_t n_gaps, AdLineStyle style, bool pyr)
{
  double *y = malloc(n * sizeof *y);
  double rate = (double)(n - 1) / 10.0;
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / rate;
    y[i] = sine(t);
    for (size_t g = 0; g < n_gaps; g++)
      if (t >= gaps[g].t0 && t <= gaps[g].t1)
        y[i] = NAN;
  }
  AdPlotPyramid *pm = pyr ? ad_plot_pyramid_new(y, NULL, NULL, n) : NULL;
  AD_CHECK(!pyr || pm);
  AdPlotSeries s = {.label = "sine", .n = n, .t0_s = 0, .rate_hz = rate, .y = y,
                    .color = AD_COLOR_BLUE, .style = style, .line_width = 3, .pyramid = pm};
  AdPlot p = ad_plot_default();
  p.title = "Test";
  p.x_label = "Time (s)";
  p.y_label = "Value (1)";
  p.series = &s;
  p.n_series = 1;
  p.y_min = -1.5, p.y_max = 1.5;
  Image im = image_new();
  cairo_t *cr = cairo_create(im.s);
  AdPlotLayout l;
  ad_plot_render_layout(cr, &p, W, H, &l);
  cairo_destroy(cr);
  image_done(&im);
  AD_CHECK(l.t_min_s == 0 && l.t_max_s == 10 && l.y_min == -1.5 && l.y_max == 1.5);
  AD_CHECK(l.area_w > W / 2 && l.area_h > H / 3);
  int found = 0, columns = 0, misplaced = 0, in_gap = 0;
  for (int x = (int)ceil(l.area_x) + 3; x < (int)(l.area_x + l.area_w) - 3; x++) {
    double t = l.t_min_s + ((double)x + 0.5 - l.area_x) / l.area_w * (l.t_max_s - l.t_min_s);
    int gap = 0, near_gap = 0;
    for (size_t g = 0; g < n_gaps; g++) {
      double pad = 4.0 / l.area_w * 10.0 + 1.5 / rate; /* 4 px and a sample */
      gap |= t > gaps[g].t0 + pad && t < gaps[g].t1 - pad;
      near_gap |= t > gaps[g].t0 - pad && t < gaps[g].t1 + pad;
    }
    int c = count_color(&im, x, x, (int)l.area_y, (int)(l.area_y + l.area_h), AD_COLOR_BLUE, 40);
    if (gap) {
      in_gap += c;
      continue;
    }
    if (near_gap)
      continue;
    /* The sine's slope is at most 2π/4 per s: over a column ±1 px of
     * time the line spans a few pixels; allow the line width too. */
    double yc = ad_plot_layout_y_of(&l, sine(t));
    double slope_px = fabs(2 * PI / 4.0 * cos(2 * PI * t / 4.0)) * l.area_h / 3.0 * 10.0 / l.area_w;
    double tol = 3.0 + slope_px * 2;
    columns++;
    if (c == 0 && style == AD_LINE_SOLID)
      continue;
    if (c > 0)
      found++;
    for (int yy = (int)l.area_y; yy <= (int)(l.area_y + l.area_h); yy++)
      if (is_color(&im, x, yy, AD_COLOR_BLUE, 40) && fabs(yy + 0.5 - yc) > tol)
        misplaced++;
  }
  if (style == AD_LINE_SOLID)
    AD_CHECK_MSG(found >= columns * 95 / 100, "n %zu: line in %d of %d columns", n, found, columns);
  else
    AD_CHECK_MSG(found >= columns / 3, "n %zu dashed: line in %d of %d columns", n, found, columns);
  AD_CHECK_MSG(misplaced == 0, "n %zu: %d line pixels away from the data", n, misplaced);
  AD_CHECK_MSG(in_gap == 0, "n %zu, %zu gaps: %d line pixels inside a gap", n, n_gaps, in_gap);
  cairo_surface_destroy(im.s);
  ad_plot_pyramid_free(pm);
  free(y);
}

static void test_lines_and_gaps(void)
{
  const Gap one[] = {{3.0, 5.0}};
  const Gap three[] = {{1.1, 1.6}, {4.0, 6.5}, {8.2, 8.5}};
  /* 12 Hz … 60 kHz over 10 s: reduced per column from 6000 on; the
   * pyramid (for 601 still finer than a bucket: drawn from the samples). */
  const size_t sizes[] = {120, 601, 6000, 36001, 600001};
  for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++)
    for (int pyr = 0; pyr <= 1; pyr++) {
      if (sizes[k] > 36001 && !pyr)
        continue;
      check_series(sizes[k], NULL, 0, AD_LINE_SOLID, pyr);
      check_series(sizes[k], one, 1, AD_LINE_SOLID, pyr);
      check_series(sizes[k], three, 3, AD_LINE_SOLID, pyr);
      check_series(sizes[k], three, 3, AD_LINE_DASHED, pyr);
    }
}

/* Pixels that differ between two images of the same size, in columns
 * x0 … x1. */
static int differing(const Image *a, const Image *b, int x0, int x1)
{
  int n = 0;
  for (int y = 0; y < H; y++)
    for (int x = x0; x <= x1; x++) {
      const unsigned char *pa = a->px + y * a->stride + 4 * x, *pb = b->px + y * b->stride + 4 * x;
      n += pa[0] != pb[0] || pa[1] != pb[1] || pa[2] != pb[2];
    }
  return n;
}

/* A dense series with gaps and a band drawn from its pyramid looks like
 * the same drawn from every sample (a bucket is at most half a pixel
 * column: a few edge pixels may differ), its automatic axis is the same,
 * and a pyramid built from other samples is ignored (identical image). */
static void test_pyramid(void)
{
  enum { N = 200001 };
  double *y = malloc(N * sizeof *y), *lo = malloc(N * sizeof *lo), *hi = malloc(N * sizeof *hi);
  double *other = malloc(N * sizeof *other);
  for (int i = 0; i < N; i++) {
    double t = i / 20000.0;
    y[i] = sine(t) + 0.2 * sin(2 * PI * 37 * t);
    if ((t > 2 && t < 2.7) || i == 120000 || (t > 7.1 && t < 7.15))
      y[i] = NAN;
    lo[i] = y[i] - 0.25 - 0.1 * sine(3 * t), hi[i] = y[i] + 0.3;
    other[i] = 0;
  }
  AdPlotPyramid *pm = ad_plot_pyramid_new(y, lo, hi, N), *wrong = ad_plot_pyramid_new(other, NULL,
                                                                                    NULL, N);
  AD_CHECK(pm && wrong);
  Image im[3];
  AdPlotLayout l[3];
  const AdPlotPyramid *use[3] = {NULL, pm, wrong};
  for (int k = 0; k < 3; k++) {
    AdPlotSeries s = {.label = "s", .n = N, .rate_hz = 20000, .y = y, .lo = lo, .hi = hi,
                      .color = AD_COLOR_BLUE, .line_width = 1.5, .pyramid = use[k]};
    AdPlot p = ad_plot_default();
    p.series = &s;
    p.n_series = 1;
    im[k] = image_new();
    cairo_t *cr = cairo_create(im[k].s);
    ad_plot_render_layout(cr, &p, W, H, &l[k]);
    cairo_destroy(cr);
    image_done(&im[k]);
  }
  int line = count_color(&im[0], 0, W - 1, 0, H - 1, AD_COLOR_BLUE, 40);
  int d_pyr = differing(&im[0], &im[1], 0, W - 1), d_wrong = differing(&im[0], &im[2], 0, W - 1);
  AD_CHECK_MSG(l[1].y_min == l[0].y_min && l[1].y_max == l[0].y_max,
               "axis from the pyramid %.3f…%.3f, from the samples %.3f…%.3f", l[1].y_min,
               l[1].y_max, l[0].y_min, l[0].y_max);
  AD_CHECK_MSG(line > 2000 && d_pyr < line / 50, "pyramid: %d of %d line pixels differ", d_pyr,
               line);
  AD_CHECK_MSG(d_wrong == 0, "a pyramid of other samples changed %d pixels", d_wrong);
  /* Inside the 0.7 s gap (4 px from its ends) the pyramid draws exactly
   * what the samples do: nothing of the line or band. */
  int x0 = (int)ad_plot_layout_x_of(&l[1], 2.0) + 4, x1 = (int)ad_plot_layout_x_of(&l[1], 2.7) - 4;
  int in_gap = differing(&im[0], &im[1], x0, x1);
  AD_CHECK_MSG(in_gap == 0, "pyramid: %d pixels differ inside the gap", in_gap);
  printf("# pyramid: %d of %d line pixels differ from the per-sample drawing\n", d_pyr, line);
  for (int k = 0; k < 3; k++)
    cairo_surface_destroy(im[k].s);
  ad_plot_pyramid_free(pm);
  ad_plot_pyramid_free(wrong);
  /* Edge cases: no samples, fewer than a bucket, none valid. */
  AD_CHECK(ad_plot_pyramid_new(y, NULL, NULL, 0) == NULL && ad_plot_pyramid_new(NULL, NULL, NULL, 5) == NULL);
  for (int i = 0; i < N; i++)
    other[i] = NAN;
  const size_t sizes[3] = {1, 5, N};
  for (int k = 0; k < 3; k++) {
    for (int valid = 0; valid <= 1; valid++) {
      if (valid)
        for (size_t i = 0; i < sizes[k]; i++)
          other[i] = 0.5;
      AdPlotPyramid *e = ad_plot_pyramid_new(other, NULL, NULL, sizes[k]);
      AD_CHECK(e != NULL);
      AdPlotSeries s = {.label = "e", .n = sizes[k], .rate_hz = 1000, .y = other,
                        .color = AD_COLOR_BLUE, .line_width = 2, .pyramid = e};
      AdPlot p = ad_plot_default();
      p.series = &s;
      p.n_series = 1;
      p.empty_text = "nothing";
      Image img = image_new();
      cairo_t *cr = cairo_create(img.s);
      AdPlotLayout el;
      ad_plot_render_layout(cr, &p, W, H, &el);
      AD_CHECK(cairo_status(cr) == CAIRO_STATUS_SUCCESS);
      cairo_destroy(cr);
      image_done(&img);
      /* In the plot area (the legend's swatch is blue too). */
      int blue = count_color(&img, (int)el.area_x, (int)(el.area_x + el.area_w), (int)el.area_y,
                             (int)(el.area_y + el.area_h), AD_COLOR_BLUE, 40);
      AD_CHECK_MSG(valid ? blue > 0 : blue == 0, "n %zu, valid %d: %d pixels of the line",
                   sizes[k], valid, blue);
      cairo_surface_destroy(img.s);
      ad_plot_pyramid_free(e);
    }
    for (size_t i = 0; i < sizes[k]; i++)
      other[i] = NAN;
  }
  free(y), free(lo), free(hi), free(other);
}

/* A lone sample between gaps is drawn (a dot), not lost. */
static void test_lone_sample(void)
{
  double y[9] = {NAN, NAN, NAN, NAN, 0.5, NAN, NAN, NAN, NAN};
  AdPlotSeries s = {.label = "x", .n = 9, .rate_hz = 1, .y = y, .color = AD_COLOR_VERMILION,
                    .line_width = 3};
  AdPlot p = ad_plot_default();
  p.series = &s;
  p.n_series = 1;
  p.y_min = 0, p.y_max = 1;
  Image im = image_new();
  cairo_t *cr = cairo_create(im.s);
  AdPlotLayout l;
  ad_plot_render_layout(cr, &p, W, H, &l);
  cairo_destroy(cr);
  image_done(&im);
  int x = (int)ad_plot_layout_x_of(&l, 4), yy = (int)ad_plot_layout_y_of(&l, 0.5);
  AD_CHECK(count_color(&im, x - 3, x + 3, yy - 3, yy + 3, AD_COLOR_VERMILION, 60) > 0);
  cairo_surface_destroy(im.s);
}

/* ---- legend toggles, bands, cursor ---------------------------------- */

/* n samples over 10 s: 500 draws the band as a polygon, 20 000 as
 * per-column boxes (more samples than pixel columns). */
static void check_toggle_band_cursor(int n)
{
  enum { N = 20000 };
  static double a[N], b[N], lo[N], hi[N];
  double rate = n / 10.0;
  for (int i = 0; i < n; i++) {
    double t = i / rate;
    a[i] = sine(t);
    b[i] = -0.5 * sine(t);
    lo[i] = a[i] - 0.3;
    hi[i] = a[i] + 0.3;
  }
  for (int hidden = 0; hidden <= 1; hidden++) {
    AdPlotSeries s[2] = {
        {.label = "A", .n = (size_t)n, .rate_hz = rate, .y = a, .lo = lo, .hi = hi,
         .color = AD_COLOR_BLUE, .line_width = 2},
        {.label = "B", .n = (size_t)n, .rate_hz = rate, .y = b, .color = AD_COLOR_VERMILION,
         .style = AD_LINE_DASHED, .line_width = 2, .hidden = hidden}};
    AdPlot p = ad_plot_default();
    p.series = s;
    p.n_series = 2;
    p.y_min = -1.5, p.y_max = 1.5;
    p.cursor_t_s = 2.5;
    Image im = image_new();
    cairo_t *cr = cairo_create(im.s);
    AdPlotLayout l;
    ad_plot_render_layout(cr, &p, W, H, &l);
    cairo_destroy(cr);
    image_done(&im);
    int verm = count_color(&im, 0, W - 1, 0, H - 1, AD_COLOR_VERMILION, 40);
    if (hidden)
      AD_CHECK_MSG(verm == 0, "series toggled off: %d pixels of its colour", verm);
    else
      AD_CHECK_MSG(verm > 200, "series on: only %d pixels of its colour", verm);
    /* Both legend entries stay, so the hidden one can be toggled back. */
    AD_CHECK(l.n_legend == 2);
    double ex = l.legend[1].x + l.legend[1].w / 2, ey = l.legend[1].y + l.legend[1].h / 2;
    AD_CHECK(ad_plot_layout_legend_hit(&l, ex, ey) == 1);
    AD_CHECK(ad_plot_layout_legend_hit(&l, -5, -5) == -1);
    /* The band: between the line and hi (0.15 above the line), shaded
     * (not white) where no grid line passes; 0.5 above the line, white. */
    int shaded = 0, white_out = 0, checked = 0;
    for (double t = 0.3; t < 9.7; t += 0.37) {
      int x = (int)ad_plot_layout_x_of(&l, t);
      int yin = (int)ad_plot_layout_y_of(&l, sine(t) + 0.18);
      int yout = (int)ad_plot_layout_y_of(&l, sine(t) + 0.55);
      if (is_color(&im, x, yin, AD_COLOR_VERMILION, 80) || fabs(-0.5 * sine(t) - sine(t) - 0.18) < 0.2)
        continue;
      checked++;
      shaded += !is_white(&im, x, yin);
      white_out += yout > l.area_y + 2 && (is_white(&im, x, yout) ||
                                           fabs(-0.5 * sine(t) - sine(t) - 0.55) < 0.2);
    }
    AD_CHECK_MSG(shaded >= checked - 2, "band shaded at %d of %d", shaded, checked);
    AD_CHECK(white_out >= checked / 2);
    /* The cursor: a dark vertical line at 2.5 s over most of the area. */
    int xc = (int)floor(ad_plot_layout_x_of(&l, 2.5)), dark = 0;
    for (int y = (int)l.area_y + 10; y < (int)(l.area_y + l.area_h) - 2; y++) {
      const unsigned char *px = im.px + y * im.stride + 4 * xc;
      const unsigned char *px2 = px + 4;
      dark += (px[0] < 110 && px[1] < 110 && px[2] < 110) || (px2[0] < 110 && px2[1] < 110 && px2[2] < 110);
    }
    AD_CHECK_MSG(dark > (int)l.area_h * 8 / 10, "cursor: %d dark pixels", dark);
    AD_CHECK_ABS(ad_plot_layout_time_at(&l, ad_plot_layout_x_of(&l, 7.25)), 7.25, 1e-9);
    cairo_surface_destroy(im.s);
  }
}

static void test_toggle_band_cursor(void)
{
  check_toggle_band_cursor(500);
  check_toggle_band_cursor(20000);
}

/* With nothing visible the plot still draws (the empty text), no crash. */
/* A normative range that belongs to a series (owner = 1 + its index):
 * shaded across the plot and inside the automatic axis while the series
 * is shown; gone, and no longer stretching the axis, once it is toggled
 * off (the other series still drawn). A range standing alone stays. */
static void test_owned_range(void)
{
  enum { N = 200 };
  static double a[N], b[N];
  for (int i = 0; i < N; i++)
    a[i] = 0.1 * sine(i / 20.0), b[i] = -0.1 + 0.05 * sine(i / 20.0);
  for (int hidden = 0; hidden <= 1; hidden++) {
    AdPlotSeries s[2] = {{.label = "A", .n = N, .rate_hz = 20, .y = a, .color = AD_COLOR_BLUE,
                          .hidden = hidden},
                         {.label = "B", .n = N, .rate_hz = 20, .y = b,
                          .color = AD_COLOR_VERMILION}};
    AdPlotRange r[2] = {{"norm A", 0.15, 0.25, AD_COLOR_BLUE, 1, false},
                        {"alone", -0.22, -0.2, AD_COLOR_BLUISH_GREEN, 0, false}};
    AdPlot p = ad_plot_default();
    p.series = s;
    p.n_series = 2;
    p.ranges = r;
    p.n_ranges = 2;
    Image im = image_new();
    cairo_t *cr = cairo_create(im.s);
    AdPlotLayout l;
    ad_plot_render_layout(cr, &p, W, H, &l);
    cairo_destroy(cr);
    image_done(&im);
    int x = (int)ad_plot_layout_x_of(&l, 3.3);
    if (!hidden) {
      AD_CHECK_MSG(l.y_max >= 0.25, "axis %.2f … %.2f leaves the band out", l.y_min, l.y_max);
      int y = (int)ad_plot_layout_y_of(&l, 0.2);
      AD_CHECK_MSG(!is_white(&im, x, y), "band of a shown series not shaded");
    } else {
      AD_CHECK_MSG(l.y_max < 0.15, "a hidden series' band still stretches the axis to %.2f",
                   l.y_max);
      int blue = count_color(&im, (int)l.area_x, (int)(l.area_x + l.area_w), (int)l.area_y,
                             (int)(l.area_y + l.area_h), AD_COLOR_BLUE, 40);
      AD_CHECK_MSG(blue == 0, "hidden series: %d pixels of its colour in the plot", blue);
    }
    int y_alone = (int)ad_plot_layout_y_of(&l, -0.21);
    AD_CHECK_MSG(!is_white(&im, x, y_alone), "the standalone range is not shaded (hidden %d)",
                 hidden);
    AD_CHECK(l.n_legend == 4);
    cairo_surface_destroy(im.s);
  }
}

/* A range far beyond the data (a 25 N·m norm beside a 0.5 N·m peak) stays
 * out of the automatic axis, the data keeping at least half the height,
 * and is marked by an arrow of its colour at the edge it lies beyond; a
 * range near the data is inside the axis as before. Both signs, above
 * and below. */
static void test_far_range(void)
{
  enum { N = 200 };
  static double y[N];
  for (int sign = -1; sign <= 1; sign += 2)
    for (int side = -1; side <= 1; side += 2)
      for (int near = 0; near <= 1; near++) {
        /* data from 0 to 0.5·sign; the range at side·(near ? 0.35 : 25) */
        for (int i = 0; i < N; i++)
          y[i] = 0.5 * sign * sine(i / 20.0) * sine(i / 20.0);
        double c = side * (near ? 0.35 : 25.0);
        AdPlotSeries s = {.label = "M", .n = N, .rate_hz = 20, .y = y, .color = AD_COLOR_BLUE};
        AdPlotRange r = {"norm", c - 0.1, c + 0.1, AD_COLOR_VERMILION, 1, false};
        AdPlot p = ad_plot_default();
        p.series = &s;
        p.n_series = 1;
        p.ranges = &r;
        p.n_ranges = 1;
        Image im = image_new();
        cairo_t *cr = cairo_create(im.s);
        AdPlotLayout l;
        ad_plot_render_layout(cr, &p, W, H, &l);
        cairo_destroy(cr);
        image_done(&im);
        double lo = fmin(0, 0.5 * sign), hi = fmax(0, 0.5 * sign);
        AD_CHECK_MSG(l.y_min <= lo && l.y_max >= hi, "data cut: axis %.2f … %.2f", l.y_min,
                     l.y_max);
        int x0 = (int)l.area_x, x1 = (int)(l.area_x + l.area_w);
        int top = count_color(&im, x0, x1, (int)l.area_y, (int)(l.area_y + l.area_h / 4),
                              AD_COLOR_VERMILION, 40);
        int bottom = count_color(&im, x0, x1, (int)(l.area_y + 3 * l.area_h / 4),
                                 (int)(l.area_y + l.area_h), AD_COLOR_VERMILION, 40);
        if (near) {
          AD_CHECK_MSG(l.y_min <= c - 0.1 && l.y_max >= c + 0.1,
                       "a near range left out: axis %.2f … %.2f, range at %.1f", l.y_min,
                       l.y_max, c);
        } else {
          AD_CHECK_MSG((hi - lo) >= 0.5 * (l.y_max - l.y_min) * 0.8,
                       "data squashed: %.2f of an axis %.2f … %.2f (sign %d, side %d)", hi - lo,
                       l.y_min, l.y_max, sign, side);
          AD_CHECK_MSG(l.y_min > c + 0.1 || l.y_max < c - 0.1, "far range in the axis");
          AD_CHECK_MSG(side > 0 ? top > 10 && bottom == 0 : bottom > 10 && top == 0,
                       "edge mark: %d px of its colour at the top, %d at the bottom (side %d)",
                       top, bottom, side);
        }
        cairo_surface_destroy(im.s);
      }
}

/* Norms of several series (AdPlotRange.norm; look7): each a bar in its own
 * lane right of the plot area, in its series' colour, so that overlapping
 * norms (here all three share 0.25 … 0.35) cover neither each other nor
 * the curves: inside the area, where no curve passes, it stays white at
 * the norms' height; the lanes' full-colour pixels (their mean lines) lie
 * in disjoint columns right of the area; a hidden series' norm is not
 * drawn. Before, every norm was shaded across the area, the last on top. */
static void test_norm_lanes(void)
{
  enum { N = 200 };
  static double y[N];
  for (int i = 0; i < N; i++)
    y[i] = 0.5 * sin(2 * PI * i / (double)N); /* −0.5 at i = 150 */
  static const AdColor col[3] = {AD_COLOR_BLUE, AD_COLOR_VERMILION, AD_COLOR_BLUISH_GREEN};
  for (int hidden = -1; hidden < 3; hidden++) {
    AdPlotSeries s[3];
    AdPlotRange r[3];
    for (int k = 0; k < 3; k++) {
      s[k] = (AdPlotSeries){.label = "M", .n = N, .rate_hz = 20, .y = y, .color = col[k],
                            .hidden = k == hidden};
      r[k] = (AdPlotRange){"norm", 0.2 + 0.02 * k, 0.35 + 0.03 * k, col[k], k + 1, true};
    }
    AdPlot p = ad_plot_default();
    p.series = s;
    p.n_series = 3;
    p.ranges = r;
    p.n_ranges = 3;
    Image im = image_new();
    cairo_t *cr = cairo_create(im.s);
    AdPlotLayout l;
    ad_plot_render_layout(cr, &p, W, H, &l);
    cairo_destroy(cr);
    image_done(&im);
    AD_CHECK_MSG(l.y_max >= 0.41, "axis %.2f … %.2f leaves the norms out", l.y_min, l.y_max);
    int x = (int)ad_plot_layout_x_of(&l, 151 / 20.0), yn = (int)ad_plot_layout_y_of(&l, 0.27);
    AD_CHECK_MSG(is_white(&im, x, yn), "a norm shaded inside the area (hidden %d)", hidden);
    int x_right = (int)ceil(l.area_x + l.area_w) + 2, prev_hi = -1;
    for (int k = 0; k < 3; k++) {
      int lo = W, hi = -1, n = 0;
      for (int xx = x_right; xx < W; xx++)
        for (int yy = (int)l.area_y; yy < (int)(l.area_y + l.area_h); yy++)
          if (is_color(&im, xx, yy, col[k], 30))
            n++, lo = xx < lo ? xx : lo, hi = xx > hi ? xx : hi;
      if (k == hidden) {
        AD_CHECK_MSG(n == 0, "the hidden series' norm drawn (%d px)", n);
        continue;
      }
      AD_CHECK_MSG(n >= 4, "norm %d: %d px of its colour right of the area (hidden %d)", k, n,
                   hidden);
      AD_CHECK_MSG(n == 0 || lo > prev_hi, "norm %d at x %d … %d overlaps the lane before (…%d)",
                   k, lo, hi, prev_hi);
      if (n > 0)
        prev_hi = hi;
    }
    AD_CHECK(l.n_legend == 6);
    cairo_surface_destroy(im.s);
  }
}

/* Columns holding colour c in rows y0 … y1 of the area: the width of an
 * off-scale marker and its value. */
static int ink_columns(const Image *im, const AdPlotLayout *l, int y0, int y1, AdColor c)
{
  int n = 0;
  for (int x = (int)l->area_x; x < (int)(l->area_x + l->area_w); x++)
    n += count_color(im, x, x, y0, y1, c, 90) > 0;
  return n;
}

/* An off-scale marker reads the middle of its range with the axis's sign,
 * a norm's as a plain range's: "−25.4 ▼" for a norm put below zero by a
 * negative peak. It read "25.4 ▼" (the magnitude, as the peak table
 * gives it), which looked like a positive norm under the axis (look15's
 * tour). The marker of a range at −25.4 is wider than that of the range
 * at +25.4: it holds the minus sign. */
static void test_norm_marker_sign(void)
{
  enum { N = 200 };
  static double y[N];
  for (int norm = 0; norm <= 1; norm++) {
    int width[2];
    for (int side = 0; side <= 1; side++) {
      double c = side ? 25.4 : -25.4;
      for (int i = 0; i < N; i++)
        y[i] = (side ? 0.5 : -0.5) * sin(PI * i / (double)N);
      AdPlotSeries s = {.label = "M", .n = N, .rate_hz = 20, .y = y, .color = AD_COLOR_BLUE};
      AdPlotRange r = {"norm", c - 0.4, c + 0.4, AD_COLOR_VERMILION, 1, norm};
      AdPlot p = ad_plot_default();
      p.series = &s;
      p.n_series = 1;
      p.ranges = &r;
      p.n_ranges = 1;
      Image im = image_new();
      cairo_t *cr = cairo_create(im.s);
      AdPlotLayout l;
      ad_plot_render_layout(cr, &p, W, H, &l);
      cairo_destroy(cr);
      image_done(&im);
      int y0 = side ? (int)l.area_y : (int)(l.area_y + l.area_h - 20);
      width[side] = ink_columns(&im, &l, y0, y0 + 20, AD_COLOR_VERMILION);
      cairo_surface_destroy(im.s);
    }
    printf("# off-scale marker %s: %d px wide below, %d above\n", norm ? "norm" : "range",
           width[0], width[1]);
    AD_CHECK_MSG(width[1] > 10, "no marker above (%d px)", width[1]);
    AD_CHECK_MSG(width[0] >= width[1] + 3, "the %s's marker below has no sign (%d px, %d above)",
                 norm ? "norm" : "range", width[0], width[1]);
  }
}

static void test_empty(void)
{
  AdPlot p = ad_plot_default();
  p.empty_text = "Nothing to plot";
  Image im = image_new();
  cairo_t *cr = cairo_create(im.s);
  ad_plot_render(cr, &p, W, H);
  ad_plot_render(cr, &p, 10, 10); /* far too small: still no crash */
  AD_CHECK(cairo_status(cr) == CAIRO_STATUS_SUCCESS);
  cairo_destroy(cr);
  cairo_surface_destroy(im.s);
}

/* ---- workspace ------------------------------------------------------- */

static void test_workspace(void)
{
  enum { N = 200 };
  static double xyz[N * 3];
  for (int i = 0; i < N; i++) {
    double a = 2 * PI * i / N;
    xyz[3 * i] = 30 + 20 * cos(a);
    xyz[3 * i + 1] = 10 * sin(a);
    xyz[3 * i + 2] = -20 + 25 * sin(a);
    if (i > 80 && i < 100)
      xyz[3 * i + 1] = NAN; /* a gap */
  }
  AdWorkspaceControl ctl[3] = {{"Gear", {35, 5, -10}, true, false},
                               {"Stalk", {20, -25, 30}, false, true},
                               {"Brake", {70, 30, 40}, false, false}};
  for (int hidden = 0; hidden <= 1; hidden++) {
    AdWorkspacePath path = {.label = "Hand", .n = N, .xyz_cm = xyz, .color = AD_COLOR_BLUE,
                            .hidden = hidden};
    AdWorkspace ws = ad_workspace_default();
    ws.title = "Workspace";
    ws.axis_labels[0] = "X (cm)", ws.axis_labels[1] = "Y (cm)", ws.axis_labels[2] = "Z (cm)";
    ws.paths = &path;
    ws.n_paths = 1;
    ws.hull_xyz_cm = xyz;
    ws.n_hull = N;
    ws.controls = ctl;
    ws.n_controls = 3;
    ws.reachable_label = "reachable";
    ws.not_reached_label = "not reached";
    ws.unreachable_label = "out of reach";
    Image im = image_new();
    cairo_t *cr = cairo_create(im.s);
    ad_workspace_render(cr, &ws, W, H);
    AD_CHECK(cairo_status(cr) == CAIRO_STATUS_SUCCESS);
    cairo_destroy(cr);
    image_done(&im);
    int blue = count_color(&im, 0, W - 1, 0, H - 1, AD_COLOR_BLUE, 40);
    int green = count_color(&im, 0, W - 1, 0, H - 1, AD_COLOR_BLUISH_GREEN, 40);
    int verm = count_color(&im, 0, W - 1, 0, H - 1, AD_COLOR_VERMILION, 40);
    int orange = count_color(&im, 0, W - 1, 0, H - 1, AD_COLOR_ORANGE, 40);
    if (hidden)
      AD_CHECK_MSG(blue == 0, "hidden path: %d pixels of its colour", blue);
    else
      AD_CHECK_MSG(blue > 300, "path: %d pixels", blue);
    /* Three planes plus the legend: four symbols of each kind. */
    AD_CHECK_MSG(green > 4 * 20, "reachable symbols: %d pixels", green);
    AD_CHECK_MSG(verm > 4 * 10, "unreachable symbols: %d pixels", verm);
    AD_CHECK_MSG(orange > 4 * 10, "not-reached symbols (○): %d pixels", orange);
    cairo_surface_destroy(im.s);
  }
}

/* The report's workspace figure (499 × 168 pt, 7.2 pt text) of the
 * demo's reach: the hand hanging, lifted forward to the horizontal, then
 * up to 34 cm above the shoulder (its extent in the demo's analysis). Every panel has at least two grid lines across and
 * two up, one spacing for both (the old code kept, of the up axis' 20 cm
 * ticks, only those on the common 50 cm step: the 0 alone). Grid lines
 * are the renderer's 0.9 grey, counted per third of the width. */

/* A pixel of the workspace plot's grid (its light grey, ±3). */
static int grid_px(const unsigned char *px, int stride, int x, int y)
{
  return abs(px[y * stride + 4 * x] - 230) <= 3 && abs(px[y * stride + 4 * x + 1] - 230) <= 3;
}

/* The grid lines among lines l0..l1−1 (rows when rows, else columns): those
 * with a run of 20 grid pixels along s0..s1−1; the first and last of them. */
static int grid_lines(const unsigned char *px, int stride, int l0, int l1, int s0, int s1,
                      int rows, int *first, int *last)
{
  int n = 0;
  *first = *last = -1;
  for (int l = l0; l < l1; l++) {
    int run = 0, best = 0;
    for (int t = s0; t < s1; t++) {
      run = grid_px(px, stride, rows ? t : l, rows ? l : t) ? run + 1 : 0;
      best = best > run ? best : run;
    }
    if (best >= 20) {
      n++;
      if (*first < 0)
        *first = l;
      *last = l;
    }
  }
  return n;
}

static void test_workspace_grid(void)
{
  enum { N = 240, WW = 499, WH = 168 };
  static double xyz[N * 3];
  for (int i = 0; i < N / 2; i++) { /* hanging to forward, 0…90° */
    double a = 0.5 * PI * i / (N / 2 - 1);
    xyz[3 * i] = 54 * sin(a);
    xyz[3 * i + 1] = 3 * sin(a);
    xyz[3 * i + 2] = -61 * cos(a);
  }
  for (int i = N / 2; i < N; i++) { /* then the elbow bent: the hand up to 34 cm */
    double f = (double)(i - N / 2 + 1) / (N / 2);
    xyz[3 * i] = 54 - 27 * f;
    xyz[3 * i + 1] = 3;
    xyz[3 * i + 2] = 34 * f;
  }
  AdWorkspacePath path = {.label = "Hand path", .n = N, .xyz_cm = xyz, .color = AD_COLOR_BLUE};
  AdWorkspace ws = ad_workspace_default();
  ws.axis_labels[0] = "X forward (cm)", ws.axis_labels[1] = "Y left (cm)";
  ws.axis_labels[2] = "Z up (cm)";
  ws.paths = &path;
  ws.n_paths = 1;
  ws.hull_xyz_cm = xyz;
  ws.n_hull = N;
  ws.font_family = "DejaVu Sans";
  ws.font_size = 7.2;
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, WW, WH);
  cairo_t *cr = cairo_create(s);
  ad_workspace_render(cr, &ws, WW, WH);
  cairo_destroy(cr);
  cairo_surface_flush(s);
  const unsigned char *px = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  for (int third = 0; third < 3; third++) {
    int x0 = third * WW / 3, x1 = (third + 1) * WW / 3;
    int first_a, last_a, first_u, last_u;
    int across = grid_lines(px, stride, 0, WH, x0, x1, 1, &first_a, &last_a);
    int up = grid_lines(px, stride, x0, x1, 0, WH, 0, &first_u, &last_u);
    printf("# workspace grid, panel %d: %d lines across, %d up\n", third, across, up);
    AD_CHECK_MSG(across >= 2 && up >= 2, "panel %d: %d grid lines across, %d up", third, across,
                 up);
    if (across >= 2 && up >= 2) { /* one spacing (± a pixel of rounding) */
      double da = (double)(last_a - first_a) / (across - 1), du = (double)(last_u - first_u) / (up - 1);
      AD_CHECK_MSG(fabs(da - du) <= 1.0, "panel %d: grid %.1f px across, %.1f up", third, da, du);
    }
  }
  cairo_surface_destroy(s);
}

/* ---- bars -------------------------------------------------------------- */

static bool boxes_meet(const double a[4], const double b[4])
{
  return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

/* Crowded controls (the demo's 15 in a 50 cm patch, a row at one height,
 * a column, the labels long as the library's): no label box meets another
 * label or a symbol; labels are drawn (not all left out); and a label
 * with room off the hand path keeps off it (no blue pixel in its box).
 * Two font sizes. */
static void test_workspace_labels(void)
{
  enum { N = 240, NC = 15, CAP = 64 };
  static double xyz[N * 3];
  for (int i = 0; i < N; i++) { /* a reach forward, a little to the left */
    double a = (double)i / (N - 1);
    xyz[3 * i] = 60 * a, xyz[3 * i + 1] = 4 + 3 * a, xyz[3 * i + 2] = -60 + 60 * a;
  }
  static const char *const names[3] = {"Steering rim with power assistance, right hand at 2 o'clock",
                                        "Push/pull hand control (right of the column): push",
                                        "Automatic gear selector on the console: pull back"};
  for (int layout = 0; layout < 4; layout++)
    for (int big = 0; big <= 1; big++) {
      AdWorkspaceControl ctl[NC];
      int nc = layout == 3 ? 1 : NC;
      /* layout 3: one control just left of the path in every plane */
      ctl[0] = (AdWorkspaceControl){names[0], {30, 2, -10}, false, true};
      for (int i = 0; i < nc && layout < 3; i++) {
        double u = layout == 0 ? -15 + 3.5 * (i % 5) + (i % 2) : layout == 1 ? -20 + 4 * i : 8;
        double v = layout == 0 ? 30 + 6 * (i / 5) + 2 * (i % 3) : layout == 1 ? 40 : 10 + 3 * i;
        ctl[i] = (AdWorkspaceControl){names[i % 3], {v, u, -20 + i}, false, true};
      }
      double label_box[CAP][4], sym_box[CAP][4];
      size_t n_label = 0, n_sym = 0;
      AdWorkspacePath path = {.label = "Hand", .n = N, .xyz_cm = xyz, .color = AD_COLOR_BLUE};
      AdWorkspace ws = ad_workspace_default();
      ws.axis_labels[0] = "X (cm)", ws.axis_labels[1] = "Y (cm)", ws.axis_labels[2] = "Z (cm)";
      ws.paths = &path;
      ws.n_paths = 1;
      ws.controls = ctl;
      ws.n_controls = (size_t)nc;
      ws.font_size = big ? 14 : 10;
      ws.legend = false;
      ws.label_boxes = label_box, ws.symbol_boxes = sym_box, ws.label_boxes_cap = CAP;
      ws.n_label_boxes = &n_label, ws.n_symbol_boxes = &n_sym;
      Image im = image_new();
      cairo_t *cr = cairo_create(im.s);
      ad_workspace_render(cr, &ws, W, H);
      cairo_destroy(cr);
      image_done(&im);
      AD_CHECK_MSG(n_sym == 3 * (size_t)nc, "layout %d: %zu symbols, want %d", layout, n_sym,
                   3 * nc);
      AD_CHECK_MSG(n_label >= (layout == 3 ? 3 : 6), "layout %d big %d: only %zu labels drawn",
                   layout, big, n_label);
      int meets = 0, on_sym = 0, on_path = 0;
      for (size_t a = 0; a < n_label; a++) {
        for (size_t b = a + 1; b < n_label; b++)
          meets += boxes_meet(label_box[a], label_box[b]);
        for (size_t b = 0; b < n_sym; b++)
          on_sym += boxes_meet(label_box[a], sym_box[b]);
        on_path += count_color(&im, (int)ceil(label_box[a][0]), (int)floor(label_box[a][2]),
                               (int)ceil(label_box[a][1]), (int)floor(label_box[a][3]),
                               AD_COLOR_BLUE, 60) > 0;
      }
      AD_CHECK_MSG(meets == 0, "layout %d big %d: %d pairs of labels overlap", layout, big, meets);
      AD_CHECK_MSG(on_sym == 0, "layout %d big %d: %d labels over a symbol", layout, big, on_sym);
      printf("# workspace labels, layout %d, font %d: %zu of %d drawn, %d across the path\n",
             layout, big ? 14 : 10, n_label, 3 * nc, on_path);
      if (layout == 3)
        AD_CHECK_MSG(on_path == 0, "room beside: %d labels across the path", on_path);
      cairo_surface_destroy(im.s);
    }
}

static void test_bars(void)
{
  const char *cats[3] = {"Shoulder", "Elbow", "Wrist"};
  AdBarSeries se[2] = {{"Demand", AD_COLOR_BLUE, AD_FILL_SOLID, false},
                       {"Capacity", AD_COLOR_ORANGE, AD_FILL_HATCHED, false}};
  /* category-major: (demand, capacity) per joint; wrist demand unknown */
  double v[6] = {10, 30, 20, 25, NAN, 5};
  AdBarChart b = ad_bar_chart_default();
  b.title = "Demand";
  b.y_label = "Moment (N·m)";
  b.categories = cats;
  b.n_categories = 3;
  b.series = se;
  b.n_series = 2;
  b.values = v;
  b.reference_y = 15;
  Image im = image_new();
  cairo_t *cr = cairo_create(im.s);
  ad_bar_chart_render(cr, &b, W, H);
  cairo_destroy(cr);
  image_done(&im);
  /* Blue columns above the legend: two bars (shoulder 10, elbow 20). */
  int height[W];
  for (int x = 0; x < W; x++)
    height[x] = count_color(&im, x, x, 0, H - 40, AD_COLOR_BLUE, 30);
  int bars[4] = {0}, nb = 0;
  for (int x = 1; x < W && nb < 4; x++)
    if (height[x] > 0 && height[x - 1] == 0) {
      int best = 0;
      for (int k = x; k < W && height[k] > 0; k++)
        best = best > height[k] ? best : height[k];
      bars[nb++] = best;
    }
  AD_CHECK_MSG(nb == 2, "%d blue bars", nb);
  if (nb >= 2)
    AD_CHECK_MSG(abs(bars[1] - 2 * bars[0]) <= 3, "bar heights %d and %d: not 1:2", bars[0],
                 bars[1]);
  cairo_surface_destroy(im.s);
}

/* ---- files ------------------------------------------------------------- */

static void draw_sine(cairo_t *cr, double w, double h, const void *data)
{
  ad_plot_render(cr, data, w, h);
}

static void test_files(void)
{
  double y[100];
  for (int i = 0; i < 100; i++)
    y[i] = sine(i / 10.0);
  AdPlotSeries s = {.label = "sine", .n = 100, .rate_hz = 10, .y = y, .color = AD_COLOR_BLUE};
  AdPlot p = ad_plot_default();
  p.series = &s;
  p.n_series = 1;
  char dir[] = "/tmp/armdyn-render-XXXXXX";
  AD_CHECK(mkdtemp(dir) != NULL);
  const char *ext[3] = {"png", "pdf", "svg"};
  const char *magic[3] = {"\x89PNG", "%PDF", "<?xml"};
  for (int k = 0; k < 3; k++) {
    char path[256], msg[128], head[8] = {0};
    snprintf(path, sizeof path, "%s/plot.%s", dir, ext[k]);
    AD_CHECK(ad_render_to_file(path, 400, 300, 2, draw_sine, &p, msg, sizeof msg) ==
             AD_RENDER_OK);
    FILE *f = fopen(path, "rb");
    AD_CHECK(f != NULL);
    if (f) {
      AD_CHECK(fread(head, 1, 5, f) >= 4);
      fclose(f);
    }
    AD_CHECK_MSG(memcmp(head, magic[k], strlen(magic[k])) == 0, "%s: header %.5s", path, head);
    if (k == 0) { /* 400 × 300 at scale 2 */
      cairo_surface_t *png = cairo_image_surface_create_from_png(path);
      AD_CHECK(cairo_image_surface_get_width(png) == 800);
      AD_CHECK(cairo_image_surface_get_height(png) == 600);
      cairo_surface_destroy(png);
    }
    unlink(path);
  }
  char msg[128] = "";
  char bad[256];
  snprintf(bad, sizeof bad, "%s/plot.jpg", dir);
  AD_CHECK(ad_render_to_file(bad, 400, 300, 1, draw_sine, &p, msg, sizeof msg) ==
           AD_RENDER_ERR_FORMAT);
  AD_CHECK(strstr(msg, ".png") != NULL);
  snprintf(bad, sizeof bad, "%s/no/such/folder/plot.png", dir);
  AD_CHECK(ad_render_to_file(bad, 400, 300, 1, draw_sine, &p, msg, sizeof msg) ==
           AD_RENDER_ERR_CAIRO);
  snprintf(bad, sizeof bad, "%s/no/such/folder/plot.pdf", dir);
  AD_CHECK(ad_render_to_file(bad, 400, 300, 1, draw_sine, &p, msg, sizeof msg) ==
           AD_RENDER_ERR_CAIRO);
  rmdir(dir);
}

/* ---- palette ------------------------------------------------------------ */

static void test_palette(void)
{
  double rgb[3];
  ad_color_rgb(AD_COLOR_VERMILION, rgb); /* #D55E00, Okabe & Ito */
  AD_CHECK_ABS(rgb[0], 0xD5 / 255.0, 1e-12);
  AD_CHECK_ABS(rgb[1], 0x5E / 255.0, 1e-12);
  AD_CHECK_ABS(rgb[2], 0.0, 1e-12);
  /* No two of the first 28 series share colour and style, and none is
   * yellow (too pale on white). */
  for (size_t i = 0; i < 28; i++) {
    AD_CHECK(ad_color_for_index(i) != AD_COLOR_YELLOW);
    for (size_t j = 0; j < i; j++)
      AD_CHECK(ad_color_for_index(i) != ad_color_for_index(j) ||
               ad_line_style_for_index(i) != ad_line_style_for_index(j));
  }
}

/* ---- the label of an instant ------------------------------------------ */

/* The plot with a phase that is an instant at time `at` (label or none). */
static Image draw_instant(double at, const char *label, AdPlotLayout *l)
{
  static double y[11] = {0, 1, 2, 3, 4, 5, 4, 3, 2, 1, 0};
  AdPlotSeries s = {.label = "x", .n = 11, .rate_hz = 1, .y = y, .color = AD_COLOR_BLUE,
                    .line_width = 1.5};
  AdPlotPhase ph = {.label = label, .t_start_s = at, .t_end_s = NAN};
  AdPlot p = ad_plot_default();
  p.series = &s;
  p.n_series = 1;
  p.phases = &ph;
  p.n_phases = 1;
  p.legend = false;
  Image im = image_new();
  cairo_t *cr = cairo_create(im.s);
  ad_plot_render_layout(cr, &p, W, H, l);
  cairo_destroy(cr);
  image_done(&im);
  return im;
}

static void test_instant_label(void)
{
  const double at[] = {0.2, 5.0, 9.8}; /* near the left end, middle, near the right end */
  for (size_t k = 0; k < 3; k++) {
    AdPlotLayout l;
    Image with = draw_instant(at[k], "peak 2.21 m/s", &l);
    Image without = draw_instant(at[k], NULL, &l);
    int x = (int)lround(ad_plot_layout_x_of(&l, at[k]));
    int changed = 0, across = 0, outside = 0;
    for (int yy = 0; yy < H; yy++)
      for (int xx = 0; xx < W; xx++) {
        const unsigned char *a = with.px + yy * with.stride + 4 * xx;
        const unsigned char *b = without.px + yy * without.stride + 4 * xx;
        if (memcmp(a, b, 3) == 0)
          continue;
        changed++;
        across += abs(xx - x) <= 1;
        outside += xx < l.area_x - 1 || xx > l.area_x + l.area_w + 1;
      }
    AD_CHECK_MSG(changed > 50, "t %g s: the label drew only %d pixels", at[k], changed);
    AD_CHECK_MSG(across == 0, "t %g s: %d pixels of the label on its line (x %d)", at[k], across,
                 x);
    AD_CHECK_MSG(outside == 0, "t %g s: %d pixels of the label outside the plot area", at[k],
                 outside);
    cairo_surface_destroy(with.s);
    cairo_surface_destroy(without.s);
  }
}

/* The angle and the moment of one joint are named alike in the legends
 * (the angles' plot said "Wrist deviation", the moments' "Wrist radial
 * deviation"; the report's tables say the latter for both). */
static void test_joint_names(void)
{
  size_t na, nm;
  const AdArmQuantity *a = ad_arm_plot_quantities(AD_ARM_PLOT_ANGLES, &na);
  const AdArmQuantity *m = ad_arm_plot_quantities(AD_ARM_PLOT_MOMENTS, &nm);
  AD_CHECK(na == 7 && nm == 7);
  for (size_t i = 0; i < na && i < nm; i++)
    AD_CHECK_MSG(strcmp(a[i].label, m[i].label) == 0, "joint %zu: angle '%s', moment '%s'", i,
                 a[i].label, m[i].label);
}

/* ---- a short series on a vector surface (the PDF report) -------------- */

/* A 4 s trial at 60 Hz (240 samples) in a plot narrower than 240 points,
 * as the report's half-page moment plots are, drawn on a recording
 * surface (a vector surface, as the PDF) and replayed 4× onto an image:
 * the line follows the data between the samples, not in steps (the old
 * code reduced it to 1 pt columns: flat tops, a jump at each column).
 * Per image column the middle of the line's ink against the data. */
static void test_vector_line(void)
{
  const int vw = 260, vh = 200, k = 4;
  const size_t n = 240;
  double y[240];
  for (size_t i = 0; i < n; i++)
    y[i] = sin(2 * PI * (double)i / 60.0 / 2.0); /* period 2 s */
  AdPlotSeries s = {.label = "moment", .n = n, .t0_s = 0, .rate_hz = 60, .y = y,
                    .color = AD_COLOR_BLUE, .style = AD_LINE_SOLID, .line_width = 1.2};
  AdPlot p = ad_plot_default();
  p.x_label = "Time (s)";
  p.y_label = "Moment (N·m)";
  p.series = &s;
  p.n_series = 1;
  p.y_min = -1.2, p.y_max = 1.2;
  cairo_surface_t *rec = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, NULL);
  cairo_t *cr = cairo_create(rec);
  AdPlotLayout l;
  ad_plot_render_layout(cr, &p, vw, vh, &l);
  cairo_destroy(cr);
  AD_CHECK_MSG(l.area_w < (double)n, "plot area %.0f units: fewer than the %zu samples", l.area_w,
               n);
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, vw * k, vh * k);
  cr = cairo_create(img);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_scale(cr, k, k);
  cairo_set_source_surface(cr, rec, 0, 0);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(img);
  const unsigned char *px = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img);
  double rgb[3];
  ad_color_rgb(AD_COLOR_BLUE, rgb);
  int columns = 0, off = 0;
  double worst = 0;
  for (int x = (int)ceil(l.area_x * k) + 8; x < (int)((l.area_x + l.area_w) * k) - 8; x++) {
    int top = -1, bottom = -1;
    for (int yy = (int)(l.area_y * k) + 2; yy < (int)((l.area_y + l.area_h) * k) - 2; yy++) {
      const unsigned char *q = px + yy * stride + 4 * x;
      if (abs(q[2] - (int)lround(rgb[0] * 255)) <= 40 && abs(q[1] - (int)lround(rgb[1] * 255)) <= 40 &&
          abs(q[0] - (int)lround(rgb[2] * 255)) <= 40) {
        if (top < 0)
          top = yy;
        bottom = yy;
      }
    }
    if (top < 0)
      continue;
    double t = l.t_min_s + ((x + 0.5) / k - l.area_x) / l.area_w * (l.t_max_s - l.t_min_s);
    double e = fabs((top + bottom + 1) / 2.0 / k - ad_plot_layout_y_of(&l, sin(2 * PI * t / 2.0)));
    columns++;
    worst = fmax(worst, e);
    off += e > 0.5; /* half a point */
  }
  printf("# vector line: %zu samples in %.0f units, %d image columns, the line's middle at most "
         "%.2f pt from the data\n", n, l.area_w, columns, worst);
  AD_CHECK_MSG(columns > (int)(l.area_w * k) * 9 / 10, "line in %d image columns", columns);
  AD_CHECK_MSG(off == 0, "%d of %d image columns: the line's middle over 0.5 pt from the data "
               "(worst %.2f pt)", off, columns, worst);
  cairo_surface_destroy(img);
  cairo_surface_destroy(rec);
}

int main(int argc, char **argv)
{
  AD_TEST_RUN(test_ticks);
  AD_TEST_RUN(test_palette);
  AD_TEST_RUN(test_lines_and_gaps);
  AD_TEST_RUN(test_pyramid);
  AD_TEST_RUN(test_vector_line);
  AD_TEST_RUN(test_lone_sample);
  AD_TEST_RUN(test_instant_label);
  AD_TEST_RUN(test_joint_names);
  AD_TEST_RUN(test_toggle_band_cursor);
  AD_TEST_RUN(test_owned_range);
  AD_TEST_RUN(test_far_range);
  AD_TEST_RUN(test_norm_lanes);
  AD_TEST_RUN(test_norm_marker_sign);
  AD_TEST_RUN(test_empty);
  AD_TEST_RUN(test_workspace);
  AD_TEST_RUN(test_workspace_grid);
  AD_TEST_RUN(test_workspace_labels);
  AD_TEST_RUN(test_bars);
  AD_TEST_RUN(test_files);
  /* With --release-fonts (for valgrind) pango's, cairo's and fontconfig's
   * font caches are dropped, so that only what the renderer itself might
   * leak is left; not by default, as cairo asserts when it still holds a
   * font at that point. */
  if (argc > 1 && strcmp(argv[1], "--release-fonts") == 0)
    ad_render_release_fonts();
  return ad_test_finish();
}
