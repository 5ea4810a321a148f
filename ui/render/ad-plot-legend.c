/* ad-plot-legend.c — the legend of a time-series plot (ui/render, no
 * GTK): one entry per labelled series and range, in rows under the axis;
 * a toggled-off series (and a range that belongs to it) greyed and struck
 * through, so that "off" is not told by colour alone; a norm's swatch is
 * a short bar like its lane (ad-plot.c). Called by ad-plot.c.
 */
#include "ad-plot-private.h"

#include <math.h>

static size_t n_series(const AdPlot *p)
{
  return p->n_series < AD_PLOT_MAX_SERIES ? p->n_series : AD_PLOT_MAX_SERIES;
}

bool ad_plot_range_shown(const AdPlot *p, const AdPlotRange *r)
{
  if (r->owner <= 0)
    return true;
  size_t k = (size_t)r->owner - 1;
  return k < n_series(p) && !p->series[k].hidden;
}

static double swatch_w(const AdText *t)
{
  return 2.6 * t->size;
}

/* Places the legend entries in rows of width w from (x, y); returns the
 * height used. With draw false only the layout is filled. */
double ad_plot_legend_place(AdText *t, const AdPlot *p, double x, double y, double w,
                           AdPlotLayout *l)
{
  double row_h = 1.35 * t->size, gap = 1.2 * t->size, cx = x, cy = y;
  l->n_legend = 0;
  size_t n = n_series(p) + p->n_ranges;
  for (size_t e = 0; e < n && l->n_legend < AD_PLOT_MAX_SERIES * 2; e++) {
    bool is_series = e < n_series(p);
    const char *label = is_series ? p->series[e].label : p->ranges[e - n_series(p)].label;
    if (!label || !*label)
      continue;
    double tw;
    ad_text_measure(t, label, 0.9, false, &tw, NULL);
    double ew = swatch_w(t) + 0.4 * t->size + tw;
    if (cx > x && cx + ew > x + w)
      cx = x, cy += row_h;
    l->legend[l->n_legend].series = is_series ? (int)e : -1;
    l->legend[l->n_legend].x = cx;
    l->legend[l->n_legend].y = cy;
    l->legend[l->n_legend].w = ew;
    l->legend[l->n_legend].h = row_h;
    l->n_legend++;
    cx += ew + gap;
  }
  return l->n_legend ? cy + row_h - y : 0;
}

void ad_plot_legend_draw(AdText *t, const AdPlot *p, const AdPlotLayout *l, double lw)
{
  cairo_t *cr = t->cr;
  size_t range_i = 0;
  for (size_t k = 0; k < l->n_legend; k++) {
    double x = l->legend[k].x, y = l->legend[k].y, h = l->legend[k].h, sw = swatch_w(t);
    const char *label;
    bool hidden = false;
    if (l->legend[k].series >= 0) {
      const AdPlotSeries *s = &p->series[l->legend[k].series];
      label = s->label;
      hidden = s->hidden;
      if (s->lo && s->hi && !hidden) {
        ad_set_color(cr, s->color, 0.22);
        cairo_rectangle(cr, x, y + 0.2 * h, sw, 0.6 * h);
        cairo_fill(cr);
      }
      if (hidden)
        ad_set_grey(cr, 0.72, 1);
      else
        ad_set_color(cr, s->color, 1);
      ad_set_line_style(cr, s->style, s->line_width > 0 ? s->line_width : lw);
      cairo_move_to(cr, x, y + 0.5 * h);
      cairo_line_to(cr, x + sw, y + 0.5 * h);
      cairo_stroke(cr);
    } else {
      while (range_i < p->n_ranges && !(p->ranges[range_i].label && *p->ranges[range_i].label))
        range_i++;
      const AdPlotRange *r = &p->ranges[range_i++];
      label = r->label;
      hidden = !ad_plot_range_shown(p, r);
      if (hidden)
        ad_set_grey(cr, 0.72, 0.3);
      else
        ad_set_color(cr, r->color, r->norm ? 0.45 : 0.18);
      if (r->norm) { /* as its lane: a short bar, its mean marked */
        double bw = 0.55 * t->size, bx = x + 0.5 * (sw - bw);
        cairo_rectangle(cr, bx, y + 0.1 * h, bw, 0.8 * h);
        cairo_fill(cr);
        if (!hidden)
          ad_set_color(cr, r->color, 1);
        cairo_rectangle(cr, bx, y + 0.5 * h - 1, bw, 2);
      } else {
        cairo_rectangle(cr, x, y + 0.2 * h, sw, 0.6 * h);
      }
      cairo_fill(cr);
    }
    if (hidden)
      ad_set_grey(cr, 0.6, 1);
    else
      ad_set_grey(cr, 0.1, 1);
    ad_text_draw(t, label, 0.9, false, x + sw + 0.4 * t->size, y + 0.5 * h, 0, 0.5, 0);
    if (hidden) { /* struck through: off, and not by colour alone */
      double tw;
      ad_text_measure(t, label, 0.9, false, &tw, NULL);
      cairo_set_dash(cr, NULL, 0, 0);
      cairo_set_line_width(cr, 1);
      cairo_move_to(cr, x + sw + 0.4 * t->size, y + 0.55 * h);
      cairo_rel_line_to(cr, tw, 0);
      cairo_stroke(cr);
    }
  }
}
