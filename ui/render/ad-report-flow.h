/* ad-report-flow.h — the report's page flow: a column of blocks (headings,
 * paragraphs, warning boxes, tables, figures) broken into pages.
 *
 * Where it sits: ui/render (cairo + pango, no GTK), under the report's
 * sections (ad-report-sections.c) and above cairo. Units are points
 * (1/72 in); text is laid out on one pango context at 72 dpi with metric
 * hinting off, so the same lines and the same page breaks come out on a
 * PDF surface, on the screen preview and on a printer.
 *
 * Pagination rules: a paragraph breaks between lines (at least two lines
 * stay together at either end of a break), a table between rows with its
 * header row repeated, a figure never; a heading stays with the start of
 * what follows it: the first two rows of a table, a figure, two lines of
 * a paragraph, and through a short paragraph (≤ 6 lines) that introduces
 * a table or figure, or a heading under it.
 */
#ifndef AD_REPORT_FLOW_H
#define AD_REPORT_FLOW_H

#include <cairo.h>
#include <glib.h>
#include <pango/pango.h>

G_BEGIN_DECLS

typedef enum {
  AD_FLOW_TITLE,   /* the report's title */
  AD_FLOW_H1,      /* a section */
  AD_FLOW_H2,      /* a part of a section (a trial, a table's name) */
  AD_FLOW_BODY,    /* running text */
  AD_FLOW_SMALL,   /* notes under a table or figure */
  AD_FLOW_WARNING, /* a boxed warning: quality below the bars */
  AD_FLOW_NOTE     /* a boxed remark on a light background */
} AdFlowStyle;

/* Draws a figure into the rectangle (x, y, w, h), points. */
typedef void (*AdFlowDrawFn)(cairo_t *cr, double x, double y, double w, double h, gpointer data);

typedef enum {
  AD_FLOW_ALIGN_LEFT,
  AD_FLOW_ALIGN_RIGHT,
  AD_FLOW_ALIGN_CENTER
} AdFlowAlign;

typedef struct _AdFlow AdFlow;
typedef struct _AdFlowTable AdFlowTable;

/* A flow `width` points wide whose pages hold `height` points of blocks. */
AdFlow *ad_flow_new(double width, double height);
void ad_flow_free(AdFlow *f); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdFlow, ad_flow_free)

/* The flow's pango context (72 dpi, no metric hinting): lay out any other
 * text of the pages (header, footer, figures) on it too. */
PangoContext *ad_flow_get_context(AdFlow *f);
/* The font description of a style (owned by the flow). */
const PangoFontDescription *ad_flow_font(AdFlow *f, AdFlowStyle style);

/* Appends a paragraph of pango markup (escape user text with
 * g_markup_escape_text); newlines break lines. */
void ad_flow_text(AdFlow *f, AdFlowStyle style, const char *markup);
/* The paragraph just appended keeps its last two lines on the page of the
 * block after it (through spaces): a signature is never alone on a page
 * after a long text that broke across pages. */
void ad_flow_keep_with_next(AdFlow *f);
/* Appends vertical space, points. */
void ad_flow_space(AdFlow *f, double points);
/* The next block starts on a new page. */
void ad_flow_page_break(AdFlow *f);
/* The next block starts on a new page unless `points` are left on this
 * one (keeps a part's heading, first lines and first table together). */
void ad_flow_need(AdFlow *f, double points);
/* Appends a figure `height` points high drawn by `draw` with `data`
 * (freed with `free_data`, may be NULL, when the flow is freed). */
void ad_flow_figure(AdFlow *f, double height, AdFlowDrawFn draw, gpointer data,
                    GDestroyNotify free_data);

/* A table of n_columns; `widths` are relative column widths. */
AdFlowTable *ad_flow_table_new(int n_columns, const double *widths, const AdFlowAlign *align);
/* The header row, n_columns markup cells. */
void ad_flow_table_header(AdFlowTable *t, const char *const *cells);
/* A row of n_columns markup cells. */
void ad_flow_table_row(AdFlowTable *t, const char *const *cells);
/* Appends the table to the flow, which takes it. */
void ad_flow_table(AdFlow *f, AdFlowTable *t);
/* Frees a table that was not appended (NULL accepted). */
void ad_flow_table_free(AdFlowTable *t);

/* Lays out every block and breaks the flow into pages. Returns the number
 * of pages (at least 1). */
guint ad_flow_paginate(AdFlow *f);
guint ad_flow_n_pages(const AdFlow *f);
/* After paginate(): the sections (AD_FLOW_H1 blocks) in order, with the
 * page and the y (points from the column's top) where each starts. The
 * title is plain text (markup removed), owned by the flow. Returns FALSE
 * past the last one. For the PDF's outline. */
gboolean ad_flow_section(AdFlow *f, guint i, const char **title, guint *page, double *y);
/* Draws the blocks of page `page` (0-based) with the top-left corner of
 * the flow's column at (x, y). */
void ad_flow_draw_page(AdFlow *f, cairo_t *cr, guint page, double x, double y);

/* Colours of the report, shared by the pages and their figures. */
void ad_flow_set_ink(cairo_t *cr);     /* body text */
void ad_flow_set_accent(cairo_t *cr);  /* headings, rules */
void ad_flow_set_muted(cairo_t *cr);   /* grey text and thin rules */

G_END_DECLS

#endif
