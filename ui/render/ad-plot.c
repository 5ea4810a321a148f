/* ad-plot.c — time series on a cairo_t (ui/render, no GTK): axes with
 * 1-2-5 ticks, a legend, uncertainty and normative bands, movement phases
 * and a time cursor. A NaN sample is a gap: the path is broken there, so
 * no line is ever drawn across frames that were not analysed. A series
 * with more samples than pixel columns is reduced per column to the span
 * (lowest to highest) of its samples there, filled as the line's
 * envelope: the same picture at a cost set by the plot's width.
 */
#include "ad-plot-private.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

AdPlot ad_plot_default(void)
{
  AdPlot p;
  memset(&p, 0, sizeof p);
  p.cursor_t_s = NAN;
  p.t_min_s = p.t_max_s = p.y_min = p.y_max = NAN;
  p.legend = true;
  return p;
}

static double series_t(const AdPlotSeries *s, size_t i)
{
  return s->t_s ? s->t_s[i] : s->t0_s + (double)i / (s->rate_hz > 0 ? s->rate_hz : 1.0);
}

static size_t n_series(const AdPlot *p)
{
  return p->n_series < AD_PLOT_MAX_SERIES ? p->n_series : AD_PLOT_MAX_SERIES;
}

/* A range is counted in the automatic axis only while the data keep at
 * least this share of the height; one further out is marked at the edge
 * (draw_far_ranges). A norm of 25.4 N·m beside a −0.5 N·m peak squashed
 * the curves into a third of the plot. One rule for the window and the
 * report: both draw with ad_plot_render. */
#define AD_PLOT_DATA_SHARE 0.5

static bool range_near(const AdPlotRange *r, double d0, double d1, double y0, double y1)
{
  double lo = fmin(y0, r->y_lo), hi = fmax(y1, r->y_hi);
  return !(d1 > d0) || d1 - d0 >= AD_PLOT_DATA_SHARE * (hi - lo) - 1e-12 * fabs(hi - lo);
}

/* Time from every series (so that toggling one does not move the axis),
 * values from the visible ones, their bands and the ranges near them
 * (range_near; bit r of *far set for a shown range r < 64 left out). */
static bool data_limits(const AdPlot *p, double *t0, double *t1, double *y0, double *y1,
                        uint64_t *far)
{
  *far = 0;
  *t0 = INFINITY, *t1 = -INFINITY, *y0 = INFINITY, *y1 = -INFINITY;
  for (size_t k = 0; k < n_series(p); k++) {
    const AdPlotSeries *s = &p->series[k];
    if (!s->y || s->n == 0)
      continue;
    *t0 = fmin(*t0, series_t(s, 0));
    *t1 = fmax(*t1, series_t(s, s->n - 1));
    if (s->hidden)
      continue;
    double a, b;
    if (s->pyramid && ad_plot_pyramid_matches(s->pyramid, s)) { /* no pass over the samples */
      if (ad_plot_pyramid_extent(s->pyramid, false, &a, &b))
        *y0 = fmin(*y0, a), *y1 = fmax(*y1, b);
      if (s->lo && s->hi && ad_plot_pyramid_extent(s->pyramid, true, &a, &b))
        *y0 = fmin(*y0, a), *y1 = fmax(*y1, b);
      continue;
    }
    for (size_t i = 0; i < s->n; i++) {
      if (!isfinite(s->y[i]))
        continue;
      double lo = s->y[i], hi = s->y[i];
      if (s->lo && s->hi && isfinite(s->lo[i]) && isfinite(s->hi[i]))
        lo = fmin(lo, s->lo[i]), hi = fmax(hi, s->hi[i]);
      *y0 = fmin(*y0, lo), *y1 = fmax(*y1, hi);
    }
  }
  bool any = isfinite(*y0);
  double d0 = *y0, d1 = *y1;
  for (size_t r = 0; r < p->n_ranges; r++)
    if (isfinite(p->ranges[r].y_lo) && isfinite(p->ranges[r].y_hi) && any &&
        ad_plot_range_shown(p, &p->ranges[r])) {
      if (r < 64 && !range_near(&p->ranges[r], d0, d1, *y0, *y1)) {
        *far |= UINT64_C(1) << r;
        continue;
      }
      *y0 = fmin(*y0, p->ranges[r].y_lo);
      *y1 = fmax(*y1, p->ranges[r].y_hi);
    }
  return any;
}

/* A range beyond the axis: an arrow at the top or bottom edge, in its
 * colour, pointing to where it lies, with its middle value, signed as the
 * axis is (the legend names it): "−25.4 ▼" for a norm plotted at −25.4
 * N·m, where the magnitude alone read as a positive value (look15). */
static void draw_far_ranges(AdText *t, const AdPlot *p, const AdPlotLayout *l, uint64_t far)
{
  cairo_t *cr = t->cr;
  double fs = t->size, x = l->area_x + l->area_w - 0.6 * fs;
  for (size_t r = 0; r < p->n_ranges && r < 64; r++) {
    const AdPlotRange *rg = &p->ranges[r];
    double mid = 0.5 * (rg->y_lo + rg->y_hi);
    bool above = mid > l->y_max;
    if (!(far & (UINT64_C(1) << r)) || (!above && !(mid < l->y_min)))
      continue;
    double tip = above ? l->area_y + 0.2 * fs : l->area_y + l->area_h - 0.2 * fs;
    double base = above ? tip + 0.7 * fs : tip - 0.7 * fs;
    ad_set_color(cr, rg->color, 1);
    cairo_move_to(cr, x, tip);
    cairo_line_to(cr, x - 0.4 * fs, base);
    cairo_line_to(cr, x + 0.4 * fs, base);
    cairo_close_path(cr);
    cairo_fill(cr);
    char buf[64];
    ad_format_tick(buf, sizeof buf, mid, 0.1);
    ad_text_draw(t, buf, 0.85, false, x - 0.7 * fs, 0.5 * (tip + base), 1, 0.5, 0);
    x -= 5 * fs; /* the next one beside it */
  }
}

/* ---- axes ------------------------------------------------------------- */

#define MAX_TICKS 64

static void draw_axes(AdText *t, const AdPlotLayout *l, const double *xt, size_t nx,
                      double xstep, const double *yt, size_t ny, double ystep)
{
  cairo_t *cr = t->cr;
  char buf[64];
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_width(cr, 1);
  ad_set_grey(cr, 0.88, 1);
  for (size_t i = 0; i < nx; i++) {
    double x = round(ad_plot_layout_x_of(l, xt[i])) + 0.5;
    cairo_move_to(cr, x, l->area_y);
    cairo_line_to(cr, x, l->area_y + l->area_h);
  }
  for (size_t i = 0; i < ny; i++) {
    double y = round(ad_plot_layout_y_of(l, yt[i])) + 0.5;
    cairo_move_to(cr, l->area_x, y);
    cairo_line_to(cr, l->area_x + l->area_w, y);
  }
  cairo_stroke(cr);
  ad_set_grey(cr, 0.25, 1);
  for (size_t i = 0; i < nx; i++) {
    ad_format_tick(buf, sizeof buf, xt[i], xstep);
    ad_text_draw(t, buf, 0.9, false, ad_plot_layout_x_of(l, xt[i]),
                 l->area_y + l->area_h + 0.3 * t->size, 0.5, 0, 0);
  }
  for (size_t i = 0; i < ny; i++) {
    ad_format_tick(buf, sizeof buf, yt[i], ystep);
    ad_text_draw(t, buf, 0.9, false, l->area_x - 0.4 * t->size, ad_plot_layout_y_of(l, yt[i]),
                 1, 0.5, 0);
  }
}

static void draw_phases(AdText *t, const AdPlot *p, const AdPlotLayout *l)
{
  cairo_t *cr = t->cr;
  for (size_t k = 0; k < p->n_phases; k++) {
    const AdPlotPhase *ph = &p->phases[k];
    if (!isfinite(ph->t_start_s))
      continue;
    double x0 = ad_plot_layout_x_of(l, ph->t_start_s);
    double x1 = isfinite(ph->t_end_s) ? ad_plot_layout_x_of(l, ph->t_end_s) : x0;
    if (x1 > x0) {
      ad_set_grey(cr, 0.5, 0.07);
      cairo_rectangle(cr, x0, l->area_y, x1 - x0, l->area_h);
      cairo_fill(cr);
    }
    ad_set_grey(cr, 0.45, 1);
    ad_set_line_style(cr, AD_LINE_DASHED, 0.8);
    cairo_move_to(cr, x0, l->area_y);
    cairo_line_to(cr, x0, l->area_y + l->area_h);
    if (x1 > x0) {
      cairo_move_to(cr, x1, l->area_y);
      cairo_line_to(cr, x1, l->area_y + l->area_h);
    }
    cairo_stroke(cr);
    ad_set_grey(cr, 0.3, 1);
    if (x1 > x0) {
      ad_text_draw(t, ph->label, 0.8, false, (x0 + x1) / 2, l->area_y + 0.2 * t->size, 0.5, 0,
                   0);
      continue;
    }
    /* An instant (a peak): the label beside its line, never across it; on
     * the right unless it would leave the plot area. */
    double w, h, gap = 0.3 * t->size;
    ad_text_measure(t, ph->label, 0.8, false, &w, &h);
    bool right = x0 + gap + w <= l->area_x + l->area_w;
    ad_text_draw(t, ph->label, 0.8, false, right ? x0 + gap : x0 - gap,
                 l->area_y + 0.2 * t->size, right ? 0 : 1, 0, 0);
  }
}

static void draw_cursor(cairo_t *cr, const AdPlot *p, const AdPlotLayout *l)
{
  if (!isfinite(p->cursor_t_s) || p->cursor_t_s < l->t_min_s || p->cursor_t_s > l->t_max_s)
    return;
  double x = ad_plot_layout_x_of(l, p->cursor_t_s);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_width(cr, 1.2);
  ad_set_grey(cr, 0.15, 1);
  cairo_move_to(cr, x, l->area_y);
  cairo_line_to(cr, x, l->area_y + l->area_h);
  cairo_stroke(cr);
  double s = 5;
  cairo_move_to(cr, x - s, l->area_y);
  cairo_line_to(cr, x + s, l->area_y);
  cairo_line_to(cr, x, l->area_y + s * 1.3);
  cairo_close_path(cr);
  cairo_fill(cr);
}

/* ---- the plot --------------------------------------------------------- */

void ad_plot_render(cairo_t *cr, const AdPlot *p, double w, double h)
{
  ad_plot_render_layout(cr, p, w, h, NULL);
}

void ad_plot_render_layout(cairo_t *cr, const AdPlot *p, double w, double h,
                           AdPlotLayout *out)
{
  AdPlotLayout lay;
  memset(&lay, 0, sizeof lay);
  AdText t;
  ad_chart_begin(cr, &t, w, h, p->font_family, p->font_size);
  double fs = t.size, pad = 0.6 * fs, lw = p->line_width > 0 ? p->line_width : 1.5;

  double t0, t1, y0, y1;
  uint64_t far;
  bool any = data_limits(p, &t0, &t1, &y0, &y1, &far);
  if (!(t1 > t0))
    t0 = isfinite(t0) ? t0 : 0, t1 = t0 + 1;
  if (!any)
    y0 = 0, y1 = 1;
  if (isfinite(p->t_min_s))
    t0 = p->t_min_s;
  if (isfinite(p->t_max_s))
    t1 = p->t_max_s;
  bool y_fixed = isfinite(p->y_min) && isfinite(p->y_max) && p->y_max > p->y_min;
  if (y_fixed)
    y0 = p->y_min, y1 = p->y_max;

  /* Vertical layout: title, area, x ticks, x label, legend. */
  double top = pad, title_h = 0;
  if (p->title && *p->title)
    ad_text_measure(&t, p->title, 1.1, true, NULL, &title_h);
  top += title_h ? title_h + 0.3 * fs : 0.4 * fs;
  double xl_h = 0;
  if (p->x_label && *p->x_label)
    ad_text_measure(&t, p->x_label, 0.9, false, NULL, &xl_h);
  double yl_w = 0;
  if (p->y_label && *p->y_label)
    ad_text_measure(&t, p->y_label, 0.9, false, NULL, &yl_w); /* rotated: its height */
  double legend_h = p->legend ? ad_plot_legend_place(&t, p, pad, 0, w - 2 * pad, &lay) : 0;
  double bottom = h - pad - legend_h - (legend_h > 0 ? 0.4 * fs : 0) - xl_h - 1.5 * fs;
  double area_h = bottom - top;
  if (area_h < 2 * fs)
    area_h = 2 * fs;

  /* y ticks depend on the area height; their labels set the left margin. */
  size_t max_y = (size_t)fmax(2, floor(area_h / (2.2 * fs)));
  if (!y_fixed)
    ad_nice_range(&y0, &y1, max_y);
  double yt[MAX_TICKS], ystep = 1, xt[MAX_TICKS], xstep = 1;
  size_t ny = ad_nice_ticks(y0, y1, max_y < MAX_TICKS ? max_y : MAX_TICKS, yt, MAX_TICKS, &ystep);
  double ytw = 0;
  char buf[64];
  for (size_t i = 0; i < ny; i++) {
    double tw;
    ad_format_tick(buf, sizeof buf, yt[i], ystep);
    ad_text_measure(&t, buf, 0.9, false, &tw, NULL);
    ytw = fmax(ytw, tw);
  }
  /* Whole units: on a pixel surface the area's clip is then pixel-aligned
   * and cheap. */
  lay.area_x = ceil(pad + (yl_w > 0 ? yl_w + 0.4 * fs : 0) + ytw + 0.5 * fs);
  lay.area_y = ceil(top);
  lay.area_w = floor(fmax(2 * fs, w - lay.area_x - pad - 0.6 * fs - ad_plot_norm_lanes_width(p, fs)));
  lay.area_h = floor(area_h);
  lay.t_min_s = t0, lay.t_max_s = t1, lay.y_min = y0, lay.y_max = y1;
  size_t max_x = (size_t)fmax(2, floor(lay.area_w / (5.0 * fs)));
  size_t nx = ad_nice_ticks(t0, t1, max_x < MAX_TICKS ? max_x : MAX_TICKS, xt, MAX_TICKS, &xstep);
  /* An automatic time axis ends on a tick: a 4 s trial (last sample at
   * 3.983 s) ended at 3.983 with its last tick at 3, and the trial seemed
   * to stop there. Out to the next multiple of the step, again if the
   * wider span takes a coarser step. */
  for (int pass = 0; pass < 4 && nx > 0 && !(isfinite(p->t_min_s) && isfinite(p->t_max_s)); pass++) {
    double a = isfinite(p->t_min_s) ? t0 : floor(t0 / xstep + 1e-9) * xstep;
    double b = isfinite(p->t_max_s) ? t1 : ceil(t1 / xstep - 1e-9) * xstep;
    if (a == t0 && b == t1)
      break;
    t0 = a, t1 = b;
    nx = ad_nice_ticks(t0, t1, max_x < MAX_TICKS ? max_x : MAX_TICKS, xt, MAX_TICKS, &xstep);
  }
  lay.t_min_s = t0, lay.t_max_s = t1;
  /* The legend rows now get their place under the axis label. */
  double legend_y = lay.area_y + lay.area_h + 1.5 * fs + xl_h + 0.4 * fs;
  for (size_t k = 0; k < lay.n_legend; k++)
    lay.legend[k].y += legend_y;

  if (title_h > 0) {
    ad_set_grey(cr, 0.1, 1);
    ad_text_draw(&t, p->title, 1.1, true, lay.area_x, pad, 0, 0, 0);
  }
  draw_axes(&t, &lay, xt, nx, xstep, yt, ny, ystep);
  if (xl_h > 0)
    ad_text_draw(&t, p->x_label, 0.9, false, lay.area_x + lay.area_w / 2,
                 lay.area_y + lay.area_h + 1.5 * fs, 0.5, 0, 0);
  if (yl_w > 0)
    ad_text_draw(&t, p->y_label, 0.9, false, pad, lay.area_y + lay.area_h / 2, 0.5, 0,
                 AD_RENDER_PI / 2);

  cairo_save(cr);
  cairo_rectangle(cr, lay.area_x, lay.area_y, lay.area_w, lay.area_h);
  cairo_clip(cr);
  for (size_t r = 0; r < p->n_ranges; r++) {
    const AdPlotRange *rg = &p->ranges[r];
    if (rg->norm || !isfinite(rg->y_lo) || !isfinite(rg->y_hi) || !ad_plot_range_shown(p, rg))
      continue;
    double ya = ad_plot_layout_y_of(&lay, rg->y_hi), yb = ad_plot_layout_y_of(&lay, rg->y_lo);
    ad_set_color(cr, rg->color, 0.18);
    cairo_rectangle(cr, lay.area_x, ya, lay.area_w, yb - ya);
    cairo_fill(cr);
  }
  draw_phases(&t, p, &lay);
  for (size_t k = 0; k < n_series(p); k++) {
    const AdPlotSeries *s = &p->series[k];
    if (!s->hidden && s->y && s->n > 0)
      ad_plot_draw_series(cr, &lay, s, s->line_width > 0 ? s->line_width : lw);
  }
  draw_cursor(cr, p, &lay);
  if (!y_fixed)
    draw_far_ranges(&t, p, &lay, far);
  cairo_restore(cr);
  ad_plot_draw_norm_lanes(cr, p, &lay, fs, y_fixed ? 0 : far);

  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_width(cr, 1);
  ad_set_grey(cr, 0.35, 1);
  cairo_rectangle(cr, round(lay.area_x) + 0.5, round(lay.area_y) + 0.5, round(lay.area_w),
                  round(lay.area_h));
  cairo_stroke(cr);
  if (!any) {
    ad_set_grey(cr, 0.4, 1);
    ad_text_set_width(&t, lay.area_w * 0.9);
    ad_text_draw(&t, p->empty_text ? p->empty_text : "", 1.0, false,
                 lay.area_x + lay.area_w / 2, lay.area_y + lay.area_h / 2, 0.5, 0.5, 0);
    ad_text_set_width(&t, 0);
  }
  if (p->legend)
    ad_plot_legend_draw(&t, p, &lay, lw);
  ad_text_clear(&t);
  cairo_restore(cr);
  if (out)
    *out = lay;
}

/* ---- layout queries -------------------------------------------------- */

double ad_plot_layout_x_of(const AdPlotLayout *l, double t_s)
{
  return l->area_x + (t_s - l->t_min_s) / (l->t_max_s - l->t_min_s) * l->area_w;
}

double ad_plot_layout_y_of(const AdPlotLayout *l, double y)
{
  return l->area_y + (l->y_max - y) / (l->y_max - l->y_min) * l->area_h;
}

double ad_plot_layout_time_at(const AdPlotLayout *l, double x)
{
  if (!(l->area_w > 0))
    return NAN;
  double u = (x - l->area_x) / l->area_w;
  u = u < 0 ? 0 : u > 1 ? 1 : u;
  return l->t_min_s + u * (l->t_max_s - l->t_min_s);
}

int ad_plot_layout_legend_hit(const AdPlotLayout *l, double x, double y)
{
  for (size_t k = 0; k < l->n_legend; k++)
    if (x >= l->legend[k].x && x <= l->legend[k].x + l->legend[k].w && y >= l->legend[k].y &&
        y <= l->legend[k].y + l->legend[k].h)
      return l->legend[k].series;
  return -1;
}
