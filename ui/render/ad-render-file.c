/* ad-render-file.c — a chart into a file (ui/render, no GTK): the format
 * is the file name's extension (.png, .pdf, .svg); what `armdyn-cli plot`
 * and the tests use. The surface is finished and its status checked, so
 * a full disk or an unwritable folder is reported, not ignored.
 */
#include "ad-plot.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

static bool ends_with(const char *s, const char *suffix)
{
  size_t n = strlen(s), m = strlen(suffix);
  return n > m && strcasecmp(s + n - m, suffix) == 0;
}

AdRenderStatus ad_render_to_file(const char *path, double w, double h, double png_scale,
                                 AdRenderFunc draw, const void *data, char *msg, size_t cap)
{
  enum { PNG, PDF, SVG } kind;
  if (ends_with(path, ".png"))
    kind = PNG;
  else if (ends_with(path, ".pdf"))
    kind = PDF;
  else if (ends_with(path, ".svg"))
    kind = SVG;
  else {
    if (msg)
      snprintf(msg, cap, "%s", "the file name must end in .png, .pdf or .svg");
    return AD_RENDER_ERR_FORMAT;
  }
  if (png_scale < 1)
    png_scale = 1;
  cairo_surface_t *s;
  if (kind == PNG)
    s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)(w * png_scale + 0.5),
                                   (int)(h * png_scale + 0.5));
  else if (kind == PDF)
    s = cairo_pdf_surface_create(path, w, h);
  else
    s = cairo_svg_surface_create(path, w, h);
  cairo_t *cr = cairo_create(s);
  if (kind == PNG)
    cairo_scale(cr, png_scale, png_scale);
  draw(cr, w, h, data);
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  if (st == CAIRO_STATUS_SUCCESS && kind == PNG)
    st = cairo_surface_write_to_png(s, path);
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS)
    st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    if (msg)
      snprintf(msg, cap, "%s", cairo_status_to_string(st));
    return AD_RENDER_ERR_CAIRO;
  }
  return AD_RENDER_OK;
}
