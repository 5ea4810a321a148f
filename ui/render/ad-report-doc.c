/* ad-report-doc.c — the report's pages: header and footer around the
 * flow of sections, and the PDF file (ad-report-doc.h).
 *
 * Page frame (points, A4 portrait): 48 pt side margins; the header (logo,
 * workshop, patient, session date, page n of N) from 34 pt to its rule at
 * 96 pt; the sections from 110 pt; the footer's rule 50 pt above the bottom
 * edge with the versions, the analysis' options and the date printed.
 */
#include "config.h"

#include "ad-report-doc.h"

#include "ad-report-flow.h"
#include "ad-report-format.h"
#include "ad-report-sections.h"

#include <cairo-pdf.h>
#include <gdk-pixbuf/gdk-pixbuf.h>
#include <glib/gi18n.h>
#include <pango/pangocairo.h>
#include <string.h>

#define MARGIN_X 48.0
#define HEADER_TOP 34.0
#define HEADER_RULE 96.0
#define BODY_TOP 110.0
#define FOOTER_RULE (AD_REPORT_PAGE_HEIGHT - 50.0)
#define BODY_BOTTOM (FOOTER_RULE - 14.0)
#define LOGO_MAX_W 112.0
#define LOGO_MAX_H 50.0
#define LOGO_DPI 300.0

struct _AdReportDoc {
  AdReportModel *model;
  AdFlow *flow;
  GPtrArray *warnings; /* of gchar* */
  gchar *title;
  gchar *workshop, *address; /* markup-escaped, NULL when none */
  gchar *author;             /* the PDF's author: the workshop, NULL when none */
  gchar *patient_line, *record_line, *session_line;
  gchar *footer_left, *footer_right;
  gchar *printed_iso; /* "YYYY-MM-DDTHH:MM:SSZ" */
  cairo_surface_t *logo; /* NULL when none */
  double logo_w, logo_h; /* points */
};

G_DEFINE_QUARK(ad-report-error-quark, ad_report_error)

/* The logo as a cairo image at LOGO_DPI, fitted in the header's box. */
static void load_logo(AdReportDoc *doc, const char *path)
{
  if (!path || !*path)
    return;
  GError *err = NULL;
  int max_w = (int)(LOGO_MAX_W / 72.0 * LOGO_DPI), max_h = (int)(LOGO_MAX_H / 72.0 * LOGO_DPI);
  GdkPixbuf *pb = gdk_pixbuf_new_from_file_at_scale(path, max_w, max_h, TRUE, &err);
  if (!pb) {
    g_ptr_array_add(doc->warnings,
                    /* Translators: %s is a file name, then the reason */
                    g_strdup_printf(_("The logo %s could not be read (%s): the report is made "
                                      "without it."),
                                    path, err->message));
    g_error_free(err);
    return;
  }
  int w = gdk_pixbuf_get_width(pb), h = gdk_pixbuf_get_height(pb);
  int nch = gdk_pixbuf_get_n_channels(pb), stride = gdk_pixbuf_get_rowstride(pb);
  gboolean alpha = gdk_pixbuf_get_has_alpha(pb);
  const guchar *src = gdk_pixbuf_read_pixels(pb);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  unsigned char *dst = cairo_image_surface_get_data(s);
  int dstride = cairo_image_surface_get_stride(s);
  cairo_surface_flush(s);
  for (int y = 0; y < h; y++) {
    const guchar *p = src + (gsize)y * (gsize)stride;
    guint32 *q = (guint32 *)(void *)(dst + (gsize)y * (gsize)dstride);
    for (int x = 0; x < w; x++, p += nch) {
      guint a = alpha ? p[3] : 255;
      guint r = (p[0] * a + 127) / 255, g = (p[1] * a + 127) / 255, b = (p[2] * a + 127) / 255;
      q[x] = (a << 24) | (r << 16) | (g << 8) | b;
    }
  }
  cairo_surface_mark_dirty(s);
  g_object_unref(pb);
  doc->logo = s;
  double scale = 72.0 / LOGO_DPI;
  doc->logo_w = w * scale;
  doc->logo_h = h * scale;
}

static gchar *iso_utc(gint64 unix_s)
{
  /* Reproducible builds' convention: SOURCE_DATE_EPOCH stands for now. */
  const char *epoch = g_getenv("SOURCE_DATE_EPOCH");
  char *end = NULL;
  gint64 e = epoch && *epoch ? g_ascii_strtoll(epoch, &end, 10) : -1;
  if (unix_s < 0 && end && !*end && e >= 0)
    unix_s = e;
  g_autoptr(GDateTime) t = unix_s >= 0 ? g_date_time_new_from_unix_utc(unix_s)
                                       : g_date_time_new_now_utc();
  return g_date_time_format(t, "%Y-%m-%dT%H:%M:%SZ");
}

/* "armdyn 0.1.0 (sex: female, right arm)" for each distinct analysis:
 * its settings in words (the options themselves are in the quality
 * section, for whoever re-runs it). */
static gchar *analyses_line(const AdReportModel *m)
{
  g_autoptr(GPtrArray) seen = g_ptr_array_new_with_free_func(g_free);
  for (guint i = 0; i < m->trials->len; i++) {
    const AdReportTrial *t = m->trials->pdata[i];
    gchar *s = t->settings && *t->settings
                   ? g_strdup_printf("%s (%s)", t->analysis->engine_version, t->settings)
                   /* Translators: the engine version of an analysis run with default options */
                   : g_strdup_printf(_("%s (default options)"), t->analysis->engine_version);
    gboolean dup = FALSE;
    for (guint k = 0; k < seen->len && !dup; k++)
      dup = strcmp(seen->pdata[k], s) == 0;
    if (dup)
      g_free(s);
    else
      g_ptr_array_add(seen, s);
  }
  g_ptr_array_add(seen, NULL);
  return g_strjoinv("; ", (char **)seen->pdata);
}

static void make_texts(AdReportDoc *doc, const AdReportOptions *opt)
{
  const AdReportModel *m = doc->model;
  g_autofree gchar *date = ad_report_date(m->session->date);
  /* Translators: the PDF's title: patient name, session date */
  doc->title = g_strdup_printf(_("Arm function report — %s — %s"), m->patient->name, date);
  /* The workshop of Preferences (or --workshop), else the session's. */
  const char *author = opt->workshop_name && *opt->workshop_name ? opt->workshop_name
                                                                  : m->session->workshop;
  doc->author = author && *author ? g_strdup(author) : NULL;
  if (doc->author)
    doc->workshop = g_markup_escape_text(doc->author, -1);
  if (opt->workshop_address && *opt->workshop_address)
    doc->address = g_markup_escape_text(opt->workshop_address, -1);
  doc->patient_line = g_markup_escape_text(m->patient->name, -1);
  if (m->patient->code && *m->patient->code) {
    g_autofree gchar *code = g_markup_escape_text(m->patient->code, -1);
    /* Translators: the patient's record number in the page header */
    doc->record_line = g_strdup_printf(_("Record number %s"), code);
  }
  /* Translators: %s is the session's date, in the page header */
  doc->session_line = g_strdup_printf(C_("report", "Session of %s"), date);
  g_autofree gchar *engines = analyses_line(m);
  g_autofree gchar *engines_esc = g_markup_escape_text(engines, -1);
  /* Translators: the page footer: ArmDyn's version, then the engine
   * version and options of the analyses in the report */
  doc->footer_left = g_strdup_printf(_("ArmDyn %s · analysis: %s"), PACKAGE_VERSION, engines_esc);
  g_autofree gchar *printed_day = g_strndup(doc->printed_iso, 10);
  g_autofree gchar *printed = ad_report_date(printed_day);
  /* Translators: %s is the date the report was printed */
  doc->footer_right = g_strdup_printf(_("Printed on %s"), printed);
}

AdReportDoc *ad_report_doc_new(AdReportModel *model, const AdReportOptions *options)
{
  static const AdReportOptions none = {NULL, NULL, NULL, -1};
  const AdReportOptions *opt = options ? options : &none;
  AdReportDoc *doc = g_new0(AdReportDoc, 1);
  doc->model = model;
  doc->warnings = g_ptr_array_new_with_free_func(g_free);
  doc->printed_iso = iso_utc(opt->printed_at_unix);
  load_logo(doc, opt->logo_path);
  make_texts(doc, opt);
  doc->flow = ad_flow_new(AD_REPORT_PAGE_WIDTH - 2 * MARGIN_X, BODY_BOTTOM - BODY_TOP);
  ad_report_sections_build(doc->flow, model, doc->printed_iso);
  ad_flow_paginate(doc->flow);
  return doc;
}

AdReportDoc *ad_report_doc_load(AdDb *db, gint64 session_id, const gint64 *trial_ids,
                                gsize n_trial_ids, const AdReportOptions *options,
                                GError **error)
{
  AdReportModel *m = ad_report_model_load(db, session_id, trial_ids, n_trial_ids, error);
  return m ? ad_report_doc_new(m, options) : NULL;
}

void ad_report_doc_free(AdReportDoc *doc)
{
  if (!doc)
    return;
  ad_report_model_free(doc->model);
  ad_flow_free(doc->flow);
  g_ptr_array_unref(doc->warnings);
  g_free(doc->title);
  g_free(doc->workshop);
  g_free(doc->address);
  g_free(doc->author);
  g_free(doc->patient_line);
  g_free(doc->record_line);
  g_free(doc->session_line);
  g_free(doc->footer_left);
  g_free(doc->footer_right);
  g_free(doc->printed_iso);
  if (doc->logo)
    cairo_surface_destroy(doc->logo);
  g_free(doc);
}

const GPtrArray *ad_report_doc_warnings(const AdReportDoc *doc) { return doc->warnings; }
const AdReportModel *ad_report_doc_model(const AdReportDoc *doc) { return doc->model; }
guint ad_report_doc_n_pages(const AdReportDoc *doc) { return ad_flow_n_pages(doc->flow); }
const char *ad_report_doc_title(const AdReportDoc *doc) { return doc->title; }

/* A layout of markup in `font` on the flow's context, `width` wide (≤ 0:
 * no wrapping). */
static PangoLayout *text(AdReportDoc *doc, const char *font, const char *markup, double width,
                         PangoAlignment align)
{
  PangoLayout *l = pango_layout_new(ad_flow_get_context(doc->flow));
  PangoFontDescription *fd = pango_font_description_from_string(font);
  pango_layout_set_font_description(l, fd);
  pango_font_description_free(fd);
  if (width > 0) {
    pango_layout_set_width(l, (int)(width * PANGO_SCALE));
    pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
  }
  pango_layout_set_alignment(l, align);
  pango_layout_set_markup(l, markup, -1);
  return l;
}

static double show(cairo_t *cr, PangoLayout *l, double x, double y)
{
  cairo_move_to(cr, x, y);
  pango_cairo_show_layout(cr, l);
  int h;
  pango_layout_get_size(l, NULL, &h);
  g_object_unref(l);
  return y + (double)h / PANGO_SCALE;
}

static void draw_header(AdReportDoc *doc, cairo_t *cr, guint page, guint n_pages)
{
  double x = MARGIN_X, right = AD_REPORT_PAGE_WIDTH - MARGIN_X;
  if (doc->logo) {
    cairo_save(cr);
    cairo_translate(cr, x, HEADER_TOP);
    cairo_scale(cr, 72.0 / LOGO_DPI, 72.0 / LOGO_DPI);
    cairo_set_source_surface(cr, doc->logo, 0, 0);
    cairo_paint(cr);
    cairo_restore(cr);
    x += doc->logo_w + 10;
  }
  double half = (right - MARGIN_X) * 0.5;
  double y = HEADER_TOP;
  ad_flow_set_accent(cr);
  if (doc->workshop) {
    PangoLayout *l = text(doc, "DejaVu Sans Bold 10.5", doc->workshop, right - half - x, 0);
    pango_layout_set_height(l, -2); /* at most two lines */
    pango_layout_set_ellipsize(l, PANGO_ELLIPSIZE_END);
    y = show(cr, l, x, y);
  }
  else
    y = show(cr, text(doc, "DejaVu Sans Bold 10.5", C_("report", "Arm function report"), right - half - x,
                      0),
             x, y);
  if (doc->address) {
    ad_flow_set_muted(cr);
    y += 1.5;
    PangoLayout *l = text(doc, "DejaVu Sans 7.6", doc->address, right - half - x, 0);
    /* What fits above the rule; the rest is ellipsized. */
    pango_layout_set_height(l, (int)((HEADER_RULE - 4 - y) * PANGO_SCALE));
    pango_layout_set_ellipsize(l, PANGO_ELLIPSIZE_END);
    show(cr, l, x, y);
  }
  /* The patient block, right-aligned. */
  double w = half - 6;
  double px = right - w;
  y = HEADER_TOP;
  ad_flow_set_ink(cr);
  y = show(cr, text(doc, "DejaVu Sans Bold 9.5", doc->patient_line, w, PANGO_ALIGN_RIGHT), px, y);
  ad_flow_set_muted(cr);
  if (doc->record_line)
    y = show(cr, text(doc, "DejaVu Sans 8", doc->record_line, w, PANGO_ALIGN_RIGHT), px, y + 1);
  y = show(cr, text(doc, "DejaVu Sans 8", doc->session_line, w, PANGO_ALIGN_RIGHT), px, y + 1);
  /* Translators: page number and number of pages, in the page header */
  g_autofree gchar *pages = g_strdup_printf(_("Page %u of %u"), page + 1, n_pages);
  ad_flow_set_ink(cr);
  show(cr, text(doc, "DejaVu Sans Bold 8", pages, w, PANGO_ALIGN_RIGHT), px, y + 3);
  ad_flow_set_accent(cr);
  cairo_set_line_width(cr, 1.2);
  cairo_move_to(cr, MARGIN_X, HEADER_RULE);
  cairo_line_to(cr, right, HEADER_RULE);
  cairo_stroke(cr);
}

static void draw_footer(AdReportDoc *doc, cairo_t *cr)
{
  double right = AD_REPORT_PAGE_WIDTH - MARGIN_X, width = right - MARGIN_X;
  ad_flow_set_muted(cr);
  cairo_set_line_width(cr, 0.5);
  cairo_move_to(cr, MARGIN_X, FOOTER_RULE);
  cairo_line_to(cr, right, FOOTER_RULE);
  cairo_stroke(cr);
  PangoLayout *r = text(doc, "DejaVu Sans 6.8", doc->footer_right, -1, PANGO_ALIGN_LEFT);
  int rw;
  pango_layout_get_size(r, &rw, NULL);
  double right_w = (double)rw / PANGO_SCALE;
  show(cr, r, right - right_w, FOOTER_RULE + 5);
  PangoLayout *l = text(doc, "DejaVu Sans 6.8", doc->footer_left, width - right_w - 16,
                        PANGO_ALIGN_LEFT);
  pango_layout_set_height(l, -3);
  pango_layout_set_ellipsize(l, PANGO_ELLIPSIZE_END);
  show(cr, l, MARGIN_X, FOOTER_RULE + 5);
}

void ad_report_doc_draw_page(AdReportDoc *doc, cairo_t *cr, guint page)
{
  guint n = ad_report_doc_n_pages(doc);
  g_return_if_fail(page < n);
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, AD_REPORT_PAGE_WIDTH, AD_REPORT_PAGE_HEIGHT);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  draw_header(doc, cr, page, n);
  ad_flow_draw_page(doc->flow, cr, page, MARGIN_X, BODY_TOP);
  draw_footer(doc, cr);
  cairo_restore(cr);
}

static cairo_status_t append_bytes(void *closure, const unsigned char *data, unsigned int length)
{
  g_byte_array_append(closure, data, length);
  return CAIRO_STATUS_SUCCESS;
}

GBytes *ad_report_doc_pdf_bytes(AdReportDoc *doc, GError **error)
{
  GByteArray *buf = g_byte_array_new();
  cairo_surface_t *s = cairo_pdf_surface_create_for_stream(append_bytes, buf, AD_REPORT_PAGE_WIDTH,
                                                           AD_REPORT_PAGE_HEIGHT);
  cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, doc->title);
  if (doc->author)
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_AUTHOR, doc->author);
  cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "ArmDyn " PACKAGE_VERSION);
  cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_SUBJECT, C_("report", "Arm function report"));
  cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, doc->printed_iso);
  cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_MOD_DATE, doc->printed_iso);
  /* The outline (bookmarks): one entry per section, at its heading. */
  const char *title;
  guint page;
  double y;
  for (guint i = 0; ad_flow_section(doc->flow, i, &title, &page, &y); i++) {
    g_autofree gchar *dest = g_strdup_printf("page=%u pos=[%.0f %.0f]", page + 1, MARGIN_X,
                                             BODY_TOP + y);
    cairo_pdf_surface_add_outline(s, CAIRO_PDF_OUTLINE_ROOT, title, dest, 0);
  }
  cairo_t *cr = cairo_create(s);
  guint n = ad_report_doc_n_pages(doc);
  for (guint p = 0; p < n; p++) {
    ad_report_doc_draw_page(doc, cr, p);
    cairo_show_page(cr);
  }
  cairo_destroy(cr);
  cairo_surface_finish(s);
  cairo_status_t st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    g_byte_array_unref(buf);
    g_set_error(error, AD_REPORT_ERROR, AD_REPORT_ERROR_WRITE,
                /* Translators: %s is cairo's reason */
                _("The PDF could not be made: %s."), cairo_status_to_string(st));
    return NULL;
  }
  return g_byte_array_free_to_bytes(buf);
}

gboolean ad_report_doc_write_pdf(AdReportDoc *doc, const char *path, GError **error)
{
  g_autoptr(GBytes) pdf = ad_report_doc_pdf_bytes(doc, error);
  if (!pdf)
    return FALSE;
  gsize n;
  const char *data = g_bytes_get_data(pdf, &n);
  GError *local = NULL;
  if (!g_file_set_contents(path, data, (gssize)n, &local)) {
    g_set_error(error, AD_REPORT_ERROR, AD_REPORT_ERROR_WRITE,
                /* Translators: file name, reason */
                _("%s could not be written: %s"), path, local->message);
    g_error_free(local);
    return FALSE;
  }
  return TRUE;
}
