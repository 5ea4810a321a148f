/* ad-plot-series.c — one series of a time-series plot (ui/render, no
 * GTK): its uncertainty band and its line, gaps kept. A series with at
 * most one sample per pixel column (a quarter point on a vector surface)
 * is stroked through its samples; a denser one is drawn as its per-column envelope (see dense()), from its
 * min/max pyramid when it has one (ad-plot-pyramid.c).
 * Called by ad-plot.c inside the plot area's clip.
 */
#include "ad-plot-private.h"

#include <limits.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>

static double series_t(const AdPlotSeries *s, size_t i)
{
  return s->t_s ? s->t_s[i] : s->t0_s + (double)i / (s->rate_hz > 0 ? s->rate_hz : 1.0);
}

typedef struct {
  const AdPlotLayout *l;
  double col_w; /* user units per reduction column */
  bool reduce;  /* more samples than columns */
  /* The axes as x = x0 + kx t, y = y0 − ky v: no division per sample. */
  double x0, kx, y0, ky;
} Mapper;

static void mapper_init(Mapper *m, const AdPlotLayout *l, double col_w)
{
  m->l = l;
  m->col_w = col_w;
  m->reduce = false;
  m->kx = l->area_w / (l->t_max_s - l->t_min_s);
  m->x0 = l->area_x - l->t_min_s * m->kx;
  m->ky = l->area_h / (l->y_max - l->y_min);
  m->y0 = l->area_y + l->y_max * m->ky;
}

static double mx(const Mapper *m, double t)
{
  return m->x0 + m->kx * t;
}

static double my(const Mapper *m, double v)
{
  return m->y0 - m->ky * v;
}

/* x of sample i of s (uniform sampling without a division). */
static double sx(const Mapper *m, const AdPlotSeries *s, size_t i, double dx)
{
  return s->t_s ? mx(m, s->t_s[i]) : mx(m, s->t0_s) + dx * (double)i;
}

static double sample_dx(const Mapper *m, const AdPlotSeries *s)
{
  return m->kx / (s->rate_hz > 0 ? s->rate_hz : 1.0);
}

/* The line of one series: one sub-path per run of finite samples; a run
 * of one sample is a dot. Within a reduction column the run goes
 * through the column's first, lowest, highest and last values. */
static void series_path(cairo_t *cr, const Mapper *m, const AdPlotSeries *s, double lw)
{
  size_t i = 0;
  while (i < s->n) {
    while (i < s->n && !isfinite(s->y[i]))
      i++;
    if (i >= s->n)
      break;
    size_t start = i;
    while (i < s->n && isfinite(s->y[i]))
      i++;
    size_t end = i; /* run [start, end) */
    if (end - start == 1) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, mx(m, series_t(s, start)), my(m, s->y[start]), 0.9 * lw, 0, 2 * AD_RENDER_PI);
      continue;
    }
    cairo_move_to(cr, mx(m, series_t(s, start)), my(m, s->y[start]));
    for (size_t j = start + 1; j < end; j++)
      cairo_line_to(cr, mx(m, series_t(s, j)), my(m, s->y[j]));
  }
}

/* A dense series (more samples than pixel columns): per column the span
 * of its samples (and of the last sample before, so the line is
 * continuous), widened by half the line width. On a pixel surface (the
 * screen, PNG) each column is a pixel-aligned box, which cairo fills
 * without scan conversion; on a vector surface (PDF, SVG) the columns
 * make one simple polygon per run, upper edge forward and lower edge
 * back. Either looks like the line through every sample at a cost set
 * by the width, where stroking a zigzag of many samples per column makes
 * the tessellation crawl. A dashed style skips the columns of its gaps,
 * so the dashes survive (no information by colour alone). */
typedef struct {
  double x0, x1, top, bottom; /* user units; top < bottom */
  bool on;                    /* inside a dash */
} Column;

static bool dash_on(AdLineStyle st, double lw, double x)
{
  double d[4];
  int n = 0;
  switch (st) {
  case AD_LINE_DASHED:
    d[0] = 5 * lw, d[1] = 3 * lw, n = 2;
    break;
  case AD_LINE_DOTTED:
    d[0] = 1.5 * lw, d[1] = 2 * lw, n = 2;
    break;
  case AD_LINE_DASH_DOT:
    d[0] = 6 * lw, d[1] = 2 * lw, d[2] = 1.5 * lw, d[3] = 2 * lw, n = 4;
    break;
  default:
    return true;
  }
  double period = 0;
  for (int k = 0; k < n; k++)
    period += d[k];
  double u = fmod(fmax(x, 0), period);
  for (int k = 0; k < n; k++) {
    if (u < d[k])
      return k % 2 == 0;
    u -= d[k];
  }
  return true;
}

static void emit_columns(cairo_t *cr, const Column *c, size_t nc, double lw, bool boxes)
{
  if (boxes) {
    cairo_matrix_t user;
    cairo_get_matrix(cr, &user);
    for (size_t k = 0; k < nc; k++) {
      if (!c[k].on)
        continue;
      double x0 = c[k].x0, y0 = c[k].top - lw / 2, x1 = c[k].x1, y1 = c[k].bottom + lw / 2;
      cairo_user_to_device(cr, &x0, &y0);
      cairo_user_to_device(cr, &x1, &y1);
      cairo_identity_matrix(cr);
      double bx = round(x0), by = floor(y0 + 0.25);
      cairo_rectangle(cr, bx, by, fmax(1, round(x1) - bx), fmax(1, ceil(y1 - 0.25) - by));
      cairo_set_matrix(cr, &user);
    }
    return;
  }
  size_t k = 0;
  while (k < nc) {
    while (k < nc && !c[k].on)
      k++;
    size_t a = k;
    while (k < nc && c[k].on)
      k++;
    if (k == a)
      continue;
    cairo_move_to(cr, c[a].x0, c[a].top - lw / 2);
    for (size_t j = a; j < k; j++) {
      cairo_line_to(cr, c[j].x0, c[j].top - lw / 2);
      cairo_line_to(cr, c[j].x1, c[j].top - lw / 2);
    }
    for (size_t j = k; j-- > a;) {
      cairo_line_to(cr, c[j].x1, c[j].bottom + lw / 2);
      cairo_line_to(cr, c[j].x0, c[j].bottom + lw / 2);
    }
    cairo_close_path(cr);
  }
}

/* Reduction columns per device unit on a vector surface. */
#define VECTOR_COLUMNS_PER_UNIT 4.0

static bool pixel_surface(cairo_t *cr)
{
  switch (cairo_surface_get_type(cairo_get_target(cr))) {
  case CAIRO_SURFACE_TYPE_IMAGE:
  case CAIRO_SURFACE_TYPE_XLIB:
  case CAIRO_SURFACE_TYPE_XCB:
    return true;
  default:
    return false;
  }
}

/* Columns of a dense line or band, filled from spans of samples (one
 * sample, or a bucket of the series' pyramid) in index order; a gap ends
 * the run (its columns are emitted). The line's first span in a column
 * also covers the last sample before it, so the line is continuous. */
typedef struct {
  const Mapper *m;
  const AdPlotSeries *s;
  cairo_t *cr;
  Column *cols;
  size_t cap, nc;
  long col;
  double lw, dx, inv_col, prev; /* prev: y (user units) of the line's last sample, or NaN */
  bool line, boxes;
} Acc;

static void acc_gap(void *ctx)
{
  Acc *a = ctx;
  if (a->nc)
    emit_columns(a->cr, a->cols, a->nc, a->line ? a->lw : 0, a->boxes);
  a->nc = 0;
  a->col = LONG_MIN;
  a->prev = NAN;
}

static void acc_span(void *ctx, size_t first, size_t last, double vmin, double vmax)
{
  Acc *a = ctx;
  const Mapper *m = a->m;
  double x = sx(m, a->s, first, a->dx), top = my(m, vmax), bottom = my(m, vmin);
  long c = (long)floor(x * a->inv_col);
  if (c != a->col && a->nc < a->cap) {
    a->col = c;
    Column *k = &a->cols[a->nc++];
    k->x0 = (double)c * m->col_w;
    k->x1 = k->x0 + m->col_w;
    k->top = top, k->bottom = bottom;
    k->on = a->line ? dash_on(a->s->style, a->lw, k->x0 - m->l->area_x) : true;
    if (isfinite(a->prev)) /* joins the previous column */
      k->top = fmin(k->top, a->prev), k->bottom = fmax(k->bottom, a->prev);
  } else if (a->nc > 0) {
    Column *k = &a->cols[a->nc - 1];
    k->top = fmin(k->top, top), k->bottom = fmax(k->bottom, bottom);
  }
  if (a->line)
    a->prev = my(m, a->s->y[last]);
}

/* The first index whose x (as sx() gives it) is ≥ x (ascending times). */
static size_t first_at(const Mapper *m, const AdPlotSeries *s, double x, double dx)
{
  size_t a = 0, b = s->n;
  if (!s->t_s) { /* a guess from the rate, then settled on sx() itself */
    double g = ceil((x - mx(m, s->t0_s)) / dx);
    size_t i = g <= 0 ? 0 : g >= (double)s->n ? s->n : (size_t)g;
    while (i > 0 && sx(m, s, i - 1, dx) >= x)
      i--;
    while (i < s->n && sx(m, s, i, dx) < x)
      i++;
    return i;
  }
  while (a < b) {
    size_t c = a + (b - a) / 2;
    if (mx(m, s->t_s[c]) < x)
      a = c + 1;
    else
      b = c;
  }
  return a;
}

/* A dense series' line (band false) or band: the samples within the axis
 * (two columns either side) by spans, from its pyramid when it has one
 * (buckets of at most half a column) or sample by sample. */
static void dense(cairo_t *cr, const Mapper *m, const AdPlotSeries *s, double lw, Column *cols,
                  size_t cap, bool band)
{
  double dx = sample_dx(m, s);
  double x_lo = m->l->area_x - 2 * m->col_w, x_hi = m->l->area_x + m->l->area_w + 2 * m->col_w;
  size_t i0 = first_at(m, s, x_lo, dx), i1 = first_at(m, s, x_hi, dx);
  if (i1 >= s->n)
    i1 = s->n;
  if (i0 >= i1)
    return;
  i1--; /* the last index within the axis */
  Acc a = {m, s, cr, cols, cap, 0, LONG_MIN, lw, dx, 1.0 / m->col_w, NAN, !band,
           pixel_surface(cr)};
  if (!band && i0 > 0 && isfinite(s->y[i0 - 1]))
    a.prev = my(m, s->y[i0 - 1]);
  AdPlotVisitor v = {acc_span, acc_gap, &a};
  const AdPlotPyramid *p = s->pyramid && ad_plot_pyramid_matches(s->pyramid, s) ? s->pyramid
                                                                                  : NULL;
  if (p) {
    /* Column by column, each the samples whose x falls in it: the pyramid
     * gives their extremes from O(log n) buckets, exactly as the samples. */
    long c0 = (long)floor(sx(m, s, i0, dx) * a.inv_col);
    long c1 = (long)floor(sx(m, s, i1, dx) * a.inv_col);
    size_t ia = i0;
    for (long c = c0; c <= c1 && ia <= i1; c++) {
      size_t ib = first_at(m, s, (double)(c + 1) * m->col_w, dx);
      if (ib > i1 + 1)
        ib = i1 + 1;
      if (ib > ia)
        ad_plot_pyramid_visit(p, band, ia, ib - 1, ib - ia, &v);
      ia = ib > ia ? ib : ia;
    }
  } else
    for (size_t i = i0; i <= i1; i++) {
      double y = s->y[i];
      bool ok = isfinite(y) && (!band || (isfinite(s->lo[i]) && isfinite(s->hi[i])));
      if (!ok)
        acc_gap(&a);
      else if (band)
        acc_span(&a, i, i, fmin(s->lo[i], s->hi[i]), fmax(s->lo[i], s->hi[i]));
      else
        acc_span(&a, i, i, y, y);
    }
  acc_gap(&a);
}

/* The uncertainty band: filled between lo and hi over each run where
 * both are finite (and the series too), reduced per column. */
static void band_path(cairo_t *cr, const Mapper *m, const AdPlotSeries *s)
{
  size_t n = s->n, i = 0;
  while (i < n) {
#define OK(j) (isfinite(s->y[j]) && isfinite(s->lo[j]) && isfinite(s->hi[j]))
    while (i < n && !OK(i))
      i++;
    size_t start = i;
    while (i < n && OK(i))
      i++;
#undef OK
    if (i - start < 2)
      continue;
    size_t len = i - start, step = 1;
    if (m->reduce) {
      double cols = (mx(m, series_t(s, i - 1)) - mx(m, series_t(s, start))) / m->col_w;
      if (cols >= 1 && (double)len > cols)
        step = (size_t)((double)len / cols);
    }
    size_t nb = (len + step - 1) / step;
    /* Upper edge forward, then lower edge back: each block's extreme at
     * the time of its first sample; the run's last sample closes it. */
    for (size_t b = 0; b < nb; b++) {
      size_t j = start + b * step, e = j + step < i ? j + step : i;
      double hi = -INFINITY;
      for (size_t k = j; k < e; k++)
        hi = fmax(hi, s->hi[k]);
      double x = mx(m, series_t(s, j));
      if (b == 0)
        cairo_move_to(cr, x, my(m, hi));
      else
        cairo_line_to(cr, x, my(m, hi));
    }
    cairo_line_to(cr, mx(m, series_t(s, i - 1)), my(m, s->hi[i - 1]));
    cairo_line_to(cr, mx(m, series_t(s, i - 1)), my(m, s->lo[i - 1]));
    for (size_t b = nb; b-- > 0;) {
      size_t j = start + b * step, e = j + step < i ? j + step : i;
      double lo = INFINITY;
      for (size_t k = j; k < e; k++)
        lo = fmin(lo, s->lo[k]);
      cairo_line_to(cr, mx(m, series_t(s, j)), my(m, lo));
    }
    cairo_close_path(cr);
  }
}

void ad_plot_draw_series(cairo_t *cr, const AdPlotLayout *lay, const AdPlotSeries *s, double lw)
{
  Mapper m;
  /* On a vector surface (the PDF report, SVG, printing) a device unit is
   * a point, 0.35 mm: a series of a few samples per point (a 4 s trial in
   * the report's half-page plot) drawn as 1 pt columns showed their steps
   * on paper. There a column is a quarter of a unit, so such a series is
   * stroked through its samples and only a denser one is reduced. */
  double per_unit = pixel_surface(cr) ? 1.0 : VECTOR_COLUMNS_PER_UNIT;
  mapper_init(&m, lay, 1.0 / (ad_device_scale(cr) * per_unit));
  m.reduce = (double)s->n > lay->area_w / m.col_w;
  /* Scratch for a dense series: one entry per pixel column (and a few
   * for the runs' ends). */
  size_t n_cols = (size_t)(lay->area_w / m.col_w) + 8;
  Column *cols = m.reduce ? malloc(n_cols * sizeof *cols) : NULL;
  if (s->lo && s->hi) {
    if (cols)
      dense(cr, &m, s, 0, cols, n_cols, true);
    else
      band_path(cr, &m, s);
    ad_set_color(cr, s->color, 0.22);
    cairo_fill(cr);
  }
  ad_set_color(cr, s->color, 1);
  if (cols) {
    dense(cr, &m, s, lw, cols, n_cols, false);
    cairo_fill(cr);
    free(cols);
    return;
  }
  series_path(cr, &m, s, lw);
  ad_set_line_style(cr, s->style, lw);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
}
