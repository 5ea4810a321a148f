/* ad-plot-common.c — what every chart of the renderer uses: the
 * Okabe–Ito palette, line styles, the 1-2-5 tick rule and text through
 * pango (ui/render, no GTK).
 */
#include "ad-plot-private.h"

#include <glib/gi18n.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const double palette[AD_N_COLORS][3] = {
    [AD_COLOR_BLACK] = {0x00, 0x00, 0x00},          [AD_COLOR_ORANGE] = {0xE6, 0x9F, 0x00},
    [AD_COLOR_SKY_BLUE] = {0x56, 0xB4, 0xE9},       [AD_COLOR_BLUISH_GREEN] = {0x00, 0x9E, 0x73},
    [AD_COLOR_YELLOW] = {0xF0, 0xE4, 0x42},         [AD_COLOR_BLUE] = {0x00, 0x72, 0xB2},
    [AD_COLOR_VERMILION] = {0xD5, 0x5E, 0x00},      [AD_COLOR_REDDISH_PURPLE] = {0xCC, 0x79, 0xA7},
};

void ad_color_rgb(AdColor c, double rgb[3])
{
  if ((int)c < 0 || c >= AD_N_COLORS)
    c = AD_COLOR_BLACK;
  for (int k = 0; k < 3; k++)
    rgb[k] = palette[c][k] / 255.0;
}

/* Yellow is left out: too pale on white for a thin line. */
static const AdColor series_colors[] = {AD_COLOR_BLUE,         AD_COLOR_VERMILION,
                                        AD_COLOR_BLUISH_GREEN, AD_COLOR_REDDISH_PURPLE,
                                        AD_COLOR_ORANGE,       AD_COLOR_SKY_BLUE,
                                        AD_COLOR_BLACK};
#define N_SERIES_COLORS (sizeof series_colors / sizeof series_colors[0])

AdColor ad_color_for_index(size_t i)
{
  return series_colors[i % N_SERIES_COLORS];
}

/* The style changes when the colours come round again, and also between
 * neighbours, so two series never share both. */
AdLineStyle ad_line_style_for_index(size_t i)
{
  return (AdLineStyle)((i + 2 * (i / N_SERIES_COLORS)) % AD_N_LINE_STYLES);
}

void ad_set_color(cairo_t *cr, AdColor c, double alpha)
{
  double rgb[3];
  ad_color_rgb(c, rgb);
  cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], alpha);
}

void ad_set_grey(cairo_t *cr, double level, double alpha)
{
  cairo_set_source_rgba(cr, level, level, level, alpha);
}

void ad_set_line_style(cairo_t *cr, AdLineStyle s, double lw)
{
  double d[4];
  int n = 0;
  switch (s) {
  case AD_LINE_DASHED:
    d[0] = 5 * lw, d[1] = 3 * lw, n = 2;
    break;
  case AD_LINE_DOTTED:
    d[0] = 1.2 * lw, d[1] = 1.8 * lw, n = 2;
    break;
  case AD_LINE_DASH_DOT:
    d[0] = 6 * lw, d[1] = 2 * lw, d[2] = 1.2 * lw, d[3] = 2 * lw, n = 4;
    break;
  default:
    break;
  }
  cairo_set_line_width(cr, lw);
  cairo_set_dash(cr, d, n, 0);
}

/* ---- ticks ------------------------------------------------------------ */

static long tick_count(double lo, double hi, double step)
{
  double eps = step * 1e-9;
  return (long)(floor((hi + eps) / step) - ceil((lo - eps) / step)) + 1;
}

/* The smallest step 1, 2 or 5 × 10^k with at most max_ticks in [lo, hi]. */
static double nice_step(double lo, double hi, size_t max_ticks)
{
  static const double mant[3] = {1, 2, 5};
  double span = hi - lo;
  int k = (int)floor(log10(span / (double)max_ticks)) - 1;
  for (;; k++)
    for (int m = 0; m < 3; m++) {
      double step = mant[m] * pow(10.0, k);
      if (tick_count(lo, hi, step) <= (long)max_ticks)
        return step;
    }
}

size_t ad_nice_ticks(double lo, double hi, size_t max_ticks, double *ticks, size_t cap,
                     double *step_out)
{
  if (!isfinite(lo) || !isfinite(hi) || !(lo < hi) || max_ticks < 2)
    return 0;
  double step = nice_step(lo, hi, max_ticks);
  if (step_out)
    *step_out = step;
  double eps = step * 1e-9;
  long first = (long)ceil((lo - eps) / step), last = (long)floor((hi + eps) / step);
  size_t n = 0;
  for (long i = first; i <= last && n < cap; i++)
    ticks[n++] = (double)i * step; /* i × step, never accumulated */
  return n;
}

void ad_nice_range(double *lo, double *hi, size_t n_ticks)
{
  if (!isfinite(*lo) || !isfinite(*hi)) {
    *lo = 0, *hi = 1;
  } else if (*hi - *lo <= 1e-12 * fmax(1.0, fabs(*lo))) {
    double d = *lo == 0 ? 1.0 : 0.1 * fabs(*lo);
    *lo -= d, *hi += d;
  }
  if (n_ticks < 2)
    n_ticks = 2;
  double step = nice_step(*lo, *hi, n_ticks);
  /* The widened ends may ask for one more step; that is the point. */
  *lo = floor(*lo / step + 1e-9) * step;
  *hi = ceil(*hi / step - 1e-9) * step;
}

void ad_format_tick(char *buf, size_t cap, double v, double step)
{
  int decimals = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
  if (decimals > 9)
    decimals = 9;
  if (fabs(v) < step * 1e-6)
    v = 0; /* no "-0" */
  /* The language's decimal separator, as the report's numbers
   * (ad_report_number), whatever LC_NUMERIC. */
  char num[64], fmt[16];
  snprintf(fmt, sizeof fmt, "%%.%df", decimals);
  g_ascii_formatd(num, sizeof num, fmt, fabs(v));
  const char *sep = C_("decimal separator", ".");
  GString *s = g_string_new(v < 0 ? "\u2212" : "");
  for (const char *p = num; *p; p++) {
    if (*p == '.')
      g_string_append(s, sep);
    else
      g_string_append_c(s, *p);
  }
  g_strlcpy(buf, s->str, cap);
  g_string_free(s, TRUE);
}

double ad_device_scale(cairo_t *cr)
{
  double dx = 1, dy = 0;
  cairo_user_to_device_distance(cr, &dx, &dy);
  double s = hypot(dx, dy);
  return s > 1e-6 ? s : 1e-6;
}

/* ---- text ------------------------------------------------------------- */

void ad_text_init(AdText *t, cairo_t *cr, const char *family, double size)
{
  t->cr = cr;
  t->size = size > 0 ? size : 10;
  t->layout = pango_cairo_create_layout(cr);
  t->font = pango_font_description_new();
  pango_font_description_set_family(t->font, family ? family : "Sans");
  /* Absolute size: user units whatever the resolution of the surface. */
  pango_font_description_set_absolute_size(t->font, t->size * PANGO_SCALE);
}

void ad_chart_begin(cairo_t *cr, AdText *t, double w, double h, const char *family, double size)
{
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  ad_text_init(t, cr, family, size);
}

void ad_text_clear(AdText *t)
{
  if (t->layout)
    g_object_unref(t->layout);
  if (t->font)
    pango_font_description_free(t->font);
  t->layout = NULL;
  t->font = NULL;
}

void ad_text_set_width(AdText *t, double width)
{
  pango_layout_set_width(t->layout, width > 0 ? (int)(width * PANGO_SCALE) : -1);
  pango_layout_set_wrap(t->layout, PANGO_WRAP_WORD_CHAR);
  pango_layout_set_alignment(t->layout, PANGO_ALIGN_CENTER);
  /* At most three lines, the last one cut with an ellipsis. */
  pango_layout_set_height(t->layout, width > 0 ? -3 : -1);
  pango_layout_set_ellipsize(t->layout, width > 0 ? PANGO_ELLIPSIZE_END : PANGO_ELLIPSIZE_NONE);
}

static void text_prepare(AdText *t, const char *s, double scale, bool bold)
{
  pango_font_description_set_absolute_size(t->font, t->size * scale * PANGO_SCALE);
  pango_font_description_set_weight(t->font, bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
  pango_layout_set_font_description(t->layout, t->font);
  pango_layout_set_text(t->layout, s ? s : "", -1);
}

void ad_text_measure(AdText *t, const char *s, double scale, bool bold, double *w, double *h)
{
  text_prepare(t, s, scale, bold);
  PangoRectangle log;
  pango_layout_get_extents(t->layout, NULL, &log);
  if (w)
    *w = (double)log.width / PANGO_SCALE;
  if (h)
    *h = (double)log.height / PANGO_SCALE;
}

void ad_text_draw(AdText *t, const char *s, double scale, bool bold, double x, double y,
                  double ax, double ay, double angle)
{
  if (!s || !*s)
    return;
  double w, h;
  ad_text_measure(t, s, scale, bold, &w, &h);
  double lw = pango_layout_get_width(t->layout);
  if (lw > 0)
    w = lw / PANGO_SCALE; /* a wrapped block is as wide as its width */
  cairo_save(t->cr);
  cairo_translate(t->cr, x, y);
  if (angle != 0)
    cairo_rotate(t->cr, -angle);
  cairo_move_to(t->cr, -ax * w, -ay * h);
  pango_cairo_update_layout(t->cr, t->layout);
  pango_cairo_show_layout(t->cr, t->layout);
  cairo_restore(t->cr);
}
