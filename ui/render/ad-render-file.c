/* ad-render-file.c — a chart into a file (ui/render, no GTK): the format
 * is the file name's extension (.png, .pdf, .svg); what `armdyn-cli plot`
 * and the tests use. The surface is finished and its status checked, so
 * a full disk or an unwritable folder is reported, not ignored.
 */
#include "ad-plot.h"

#include <cairo-pdf.h>
#include <fontconfig/fontconfig.h>
#include <pango/pangocairo.h>
#include <cairo-svg.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

static bool ends_with(const char *s, const char *suffix)
{
  size_t n = strlen(s), m = strlen(suffix);
  return n > m && strcasecmp(s + n - m, suffix) == 0;
}

static cairo_status_t write_stream(void *closure, const unsigned char *data, unsigned int n)
{
  return fwrite(data, 1, n, closure) == n ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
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
  /* The file first: a folder that does not exist is told by the system's
   * words, before anything is drawn. */
  FILE *f = fopen(path, "wb");
  if (!f) {
    if (msg)
      snprintf(msg, cap, "%s", strerror(errno));
    return AD_RENDER_ERR_CAIRO;
  }
  cairo_surface_t *s;
  if (kind == PNG)
    s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)(w * png_scale + 0.5),
                                   (int)(h * png_scale + 0.5));
  else if (kind == PDF)
    s = cairo_pdf_surface_create_for_stream(write_stream, f, w, h);
  else
    s = cairo_svg_surface_create_for_stream(write_stream, f, w, h);
  cairo_t *cr = cairo_create(s);
  if (kind == PNG)
    cairo_scale(cr, png_scale, png_scale);
  draw(cr, w, h, data);
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  if (st == CAIRO_STATUS_SUCCESS && kind == PNG)
    st = cairo_surface_write_to_png_stream(s, write_stream, f);
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS)
    st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  int closed = fclose(f);
  if (st == CAIRO_STATUS_SUCCESS && closed != 0)
    st = CAIRO_STATUS_WRITE_ERROR;
  if (st != CAIRO_STATUS_SUCCESS) {
    if (msg)
      snprintf(msg, cap, "%s", cairo_status_to_string(st));
    return AD_RENDER_ERR_CAIRO;
  }
  return AD_RENDER_OK;
}

void ad_render_release_fonts(void)
{
  /* In this order: fontconfig asserts if cairo still holds its patterns. */
  pango_cairo_font_map_set_default(NULL);
  cairo_debug_reset_static_data();
  FcFini();
}
