/* ad-bar-chart.c — grouped bars (ui/render, no GTK): per category (a
 * joint) one bar per series (the demand of a car control, the peak the
 * patient produced, the norm), each series with its own fill pattern as
 * well as its colour; whiskers for a spread; a dashed reference line; a
 * missing value is written "n/a", never drawn as zero.
 */
#include "ad-plot-private.h"

#include <math.h>
#include <string.h>

AdBarChart ad_bar_chart_default(void)
{
  AdBarChart b;
  memset(&b, 0, sizeof b);
  b.reference_y = NAN;
  b.legend = true;
  return b;
}

static void bar_fill(cairo_t *cr, const AdBarSeries *s, double x, double y, double w, double h)
{
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_rectangle(cr, x, y, w, h);
  switch (s->fill) {
  case AD_FILL_SOLID:
    ad_set_color(cr, s->color, 1);
    cairo_fill(cr);
    break;
  case AD_FILL_OUTLINE:
    ad_set_color(cr, s->color, 0.12);
    cairo_fill(cr);
    break;
  case AD_FILL_HATCHED:
  case AD_FILL_DOTS:
  default:
    ad_set_color(cr, s->color, 0.18);
    cairo_fill_preserve(cr);
    cairo_save(cr);
    cairo_clip(cr);
    ad_set_color(cr, s->color, 1);
    if (s->fill == AD_FILL_DOTS) {
      for (double yy = y + 2.5; yy < y + h; yy += 5)
        for (double xx = x + 2.5 + fmod(yy, 10) / 2; xx < x + w; xx += 5) {
          cairo_new_sub_path(cr);
          cairo_arc(cr, xx, yy, 1.1, 0, 2 * AD_RENDER_PI);
        }
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, 1.2);
      for (double d = -h; d < w; d += 5) {
        cairo_move_to(cr, x + d, y + h);
        cairo_line_to(cr, x + d + h, y);
      }
      cairo_stroke(cr);
    }
    cairo_restore(cr);
    break;
  }
  cairo_rectangle(cr, x, y, w, h);
  ad_set_color(cr, s->color, 1);
  cairo_set_line_width(cr, s->fill == AD_FILL_OUTLINE ? 2 : 1);
  cairo_stroke(cr);
}

void ad_bar_chart_render(cairo_t *cr, const AdBarChart *b, double w, double h)
{
  AdText t;
  ad_chart_begin(cr, &t, w, h, b->font_family, b->font_size);
  double fs = t.size, pad = 0.6 * fs;
  size_t ns = b->n_series < AD_BAR_MAX_SERIES ? b->n_series : AD_BAR_MAX_SERIES;
  size_t nvis = 0;
  double y0 = 0, y1 = -INFINITY;
  for (size_t s = 0; s < ns; s++) {
    if (b->series[s].hidden)
      continue;
    nvis++;
    for (size_t c = 0; c < b->n_categories; c++) {
      size_t i = c * b->n_series + s;
      double v = b->values[i];
      if (!isfinite(v))
        continue;
      double hi = b->err_hi && isfinite(b->err_hi[i]) ? fmax(v, b->err_hi[i]) : v;
      double lo = b->err_lo && isfinite(b->err_lo[i]) ? fmin(v, b->err_lo[i]) : v;
      y1 = fmax(y1, hi), y0 = fmin(y0, lo);
    }
  }
  if (isfinite(b->reference_y))
    y1 = fmax(y1, b->reference_y), y0 = fmin(y0, b->reference_y);
  if (!isfinite(y1) || y1 <= y0)
    y1 = y0 + 1;

  double title_h = 0;
  if (b->title && *b->title)
    ad_text_measure(&t, b->title, 1.1, true, NULL, &title_h);
  double top = pad + (title_h > 0 ? title_h + 0.5 * fs : 0.5 * fs);
  double legend_h = b->legend && ns ? 1.8 * fs : 0;
  /* Room for the tallest category label, wrapped to its group's width
   * (at most three lines); the group width estimated before the y labels
   * fix the left margin. */
  double cat_h = 1.4 * fs, gw_est = (w - 6 * fs) / (double)(b->n_categories ? b->n_categories : 1);
  ad_text_set_width(&t, gw_est - 0.2 * fs);
  for (size_t c = 0; c < b->n_categories; c++) {
    double ch;
    ad_text_measure(&t, b->categories[c], 0.85, false, NULL, &ch);
    cat_h = fmax(cat_h, ch + 0.6 * fs);
  }
  ad_text_set_width(&t, 0);
  double area_h = fmax(2 * fs, h - top - pad - legend_h - cat_h);
  size_t max_y = (size_t)fmax(2, floor(area_h / (2.2 * fs)));
  ad_nice_range(&y0, &y1, max_y);
  double yt[64], ystep = 1;
  size_t ny = ad_nice_ticks(y0, y1, max_y < 64 ? max_y : 64, yt, 64, &ystep);
  double ytw = 0, tw, yl_h = 0;
  char buf[64];
  for (size_t i = 0; i < ny; i++) {
    ad_format_tick(buf, sizeof buf, yt[i], ystep);
    ad_text_measure(&t, buf, 0.9, false, &tw, NULL);
    ytw = fmax(ytw, tw);
  }
  if (b->y_label)
    ad_text_measure(&t, b->y_label, 0.9, false, NULL, &yl_h);
  double ax = pad + yl_h + 0.4 * fs + ytw + 0.5 * fs, ay = top;
  double aw = fmax(2 * fs, w - ax - pad);
#define Y_OF(v) (ay + (y1 - (v)) / (y1 - y0) * area_h)

  if (title_h > 0) {
    ad_set_grey(cr, 0.1, 1);
    ad_text_draw(&t, b->title, 1.1, true, ax, pad, 0, 0, 0);
  }
  cairo_set_line_width(cr, 1);
  ad_set_grey(cr, 0.88, 1);
  for (size_t i = 0; i < ny; i++) {
    cairo_move_to(cr, ax, round(Y_OF(yt[i])) + 0.5);
    cairo_line_to(cr, ax + aw, round(Y_OF(yt[i])) + 0.5);
  }
  cairo_stroke(cr);
  ad_set_grey(cr, 0.25, 1);
  for (size_t i = 0; i < ny; i++) {
    ad_format_tick(buf, sizeof buf, yt[i], ystep);
    ad_text_draw(&t, buf, 0.9, false, ax - 0.4 * fs, Y_OF(yt[i]), 1, 0.5, 0);
  }
  if (b->y_label)
    ad_text_draw(&t, b->y_label, 0.9, false, pad, ay + area_h / 2, 0.5, 0, AD_RENDER_PI / 2);

  double gw = b->n_categories ? aw / (double)b->n_categories : aw;
  double bw = nvis ? fmin(3 * fs, 0.8 * gw / (double)nvis) : 0;
  for (size_t c = 0; c < b->n_categories; c++) {
    double gx = ax + gw * (double)c + (gw - bw * (double)nvis) / 2;
    size_t slot = 0;
    for (size_t s = 0; s < ns; s++) {
      if (b->series[s].hidden)
        continue;
      size_t i = c * b->n_series + s;
      double v = b->values[i], x = gx + bw * (double)slot++;
      if (!isfinite(v)) {
        ad_set_grey(cr, 0.45, 1);
        ad_text_draw(&t, b->na_text ? b->na_text : "n/a", 0.7, false, x + bw / 2,
                     Y_OF(0) - 0.2 * fs, 0, 0.5, AD_RENDER_PI / 2);
        continue;
      }
      double ya = Y_OF(fmax(v, 0)), yb = Y_OF(fmin(v, 0));
      bar_fill(cr, &b->series[s], x + 0.5, ya, bw - 1, yb - ya);
      if (b->err_lo && b->err_hi && isfinite(b->err_lo[i]) && isfinite(b->err_hi[i])) {
        ad_set_grey(cr, 0.1, 1);
        cairo_set_line_width(cr, 1);
        double xm = x + bw / 2, e0 = Y_OF(b->err_lo[i]), e1 = Y_OF(b->err_hi[i]);
        cairo_move_to(cr, xm, e0);
        cairo_line_to(cr, xm, e1);
        cairo_move_to(cr, xm - bw / 4, e0);
        cairo_rel_line_to(cr, bw / 2, 0);
        cairo_move_to(cr, xm - bw / 4, e1);
        cairo_rel_line_to(cr, bw / 2, 0);
        cairo_stroke(cr);
      }
    }
    ad_set_grey(cr, 0.15, 1);
    ad_text_set_width(&t, gw - 0.2 * fs);
    ad_text_draw(&t, b->categories[c], 0.85, false, ax + gw * ((double)c + 0.5),
                 ay + area_h + 0.3 * fs, 0.5, 0, 0);
    ad_text_set_width(&t, 0);
  }
  if (isfinite(b->reference_y)) {
    ad_set_grey(cr, 0.1, 1);
    ad_set_line_style(cr, AD_LINE_DASHED, 1.2);
    cairo_move_to(cr, ax, Y_OF(b->reference_y));
    cairo_line_to(cr, ax + aw, Y_OF(b->reference_y));
    cairo_stroke(cr);
    if (b->reference_label)
      ad_text_draw(&t, b->reference_label, 0.8, false, ax + aw - 0.2 * fs,
                   Y_OF(b->reference_y) - 0.15 * fs, 1, 1, 0);
  }
  cairo_set_dash(cr, NULL, 0, 0);
  ad_set_grey(cr, 0.35, 1);
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, ax, ay);
  cairo_line_to(cr, ax, ay + area_h);
  cairo_move_to(cr, ax, round(Y_OF(0)) + 0.5);
  cairo_line_to(cr, ax + aw, round(Y_OF(0)) + 0.5);
  cairo_stroke(cr);
  if (legend_h > 0) {
    double lx = ax, ly = h - pad - 1.2 * fs;
    for (size_t s = 0; s < ns; s++) {
      const AdBarSeries *se = &b->series[s];
      if (se->hidden)
        continue;
      bar_fill(cr, se, lx, ly, 1.6 * fs, 1.0 * fs);
      ad_set_grey(cr, 0.1, 1);
      ad_text_draw(&t, se->label, 0.9, false, lx + 2.0 * fs, ly + 0.5 * fs, 0, 0.5, 0);
      ad_text_measure(&t, se->label, 0.9, false, &tw, NULL);
      lx += 2.0 * fs + tw + 1.2 * fs;
    }
  }
#undef Y_OF
  ad_text_clear(&t);
  cairo_restore(cr);
}
