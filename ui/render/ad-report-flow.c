/* ad-report-flow.c — blocks laid out with pango and broken into pages
 * (ad-report-flow.h). Two passes: paginate() lays out every block at the
 * column's width and records, page by page, which lines of which
 * paragraph and which rows of which table go where; draw_page() only
 * draws those placements, so a page can be drawn any number of times, in
 * any order, on any surface.
 */
#include "ad-report-flow.h"

#include <pango/pangocairo.h>

typedef enum { B_TEXT, B_SPACE, B_BREAK, B_NEED, B_FIGURE, B_TABLE } BlockKind;

struct _AdFlowTable {
  int n;
  double *widths;   /* points, after ad_flow_table() */
  AdFlowAlign *align;
  char **header;    /* n markup cells, or NULL */
  GPtrArray *rows;  /* of char** (n markup cells) */
  PangoLayout **header_cells;
  PangoLayout **cells; /* rows->len × n */
  double header_h;
  double *row_h;
};

typedef struct {
  BlockKind kind;
  AdFlowStyle style;
  char *markup;
  double space;        /* B_SPACE: points */
  PangoLayout *layout; /* B_TEXT */
  int n_lines;
  double *line_top, *line_bottom, *baseline; /* B_TEXT: points from the layout's top */
  double height;       /* B_FIGURE */
  AdFlowDrawFn draw;
  gpointer data;
  GDestroyNotify free_data;
  AdFlowTable *table;
} Block;

typedef struct {
  guint block;
  int first, last; /* lines (text) or rows (table), last exclusive */
  double y;        /* top of the placement on the page, points */
} Place;

struct _AdFlow {
  double width, height;
  PangoFontMap *fontmap;
  PangoContext *context;
  PangoFontDescription *fonts[AD_FLOW_NOTE + 1];
  PangoFontDescription *table_font, *table_bold;
  GPtrArray *blocks; /* of Block* */
  GPtrArray *pages;  /* of GArray of Place */
};

/* Spacing of the styles, points. */
static const struct {
  const char *font;
  double before, after;
} style_info[] = {
    [AD_FLOW_TITLE] = {"DejaVu Sans Bold 17", 0, 8},
    [AD_FLOW_H1] = {"DejaVu Sans Bold 12.5", 16, 7},
    [AD_FLOW_H2] = {"DejaVu Sans Bold 10", 10, 4},
    [AD_FLOW_BODY] = {"DejaVu Sans 9.2", 0, 5},
    [AD_FLOW_SMALL] = {"DejaVu Sans 7.6", 0, 5},
    [AD_FLOW_WARNING] = {"DejaVu Sans 9.2", 4, 8},
    [AD_FLOW_NOTE] = {"DejaVu Sans 9.2", 4, 8},
};
#define BOX_PAD 7.0     /* inside warning and note boxes, points */
#define BOX_BAR 3.5     /* the coloured bar at the left of a box */
#define CELL_PAD_X 4.0
#define CELL_PAD_Y 2.6
#define TABLE_AFTER 7.0
#define FIGURE_AFTER 6.0
#define RULE_GAP 3.0    /* between a section heading and its rule */

void ad_flow_set_ink(cairo_t *cr) { cairo_set_source_rgb(cr, 0.13, 0.14, 0.16); }
void ad_flow_set_accent(cairo_t *cr) { cairo_set_source_rgb(cr, 0.09, 0.25, 0.45); }
void ad_flow_set_muted(cairo_t *cr) { cairo_set_source_rgb(cr, 0.42, 0.44, 0.47); }

static gboolean boxed(AdFlowStyle s) { return s == AD_FLOW_WARNING || s == AD_FLOW_NOTE; }
static gboolean heading(AdFlowStyle s) { return s <= AD_FLOW_H2; }

void ad_flow_table_free(AdFlowTable *t)
{
  if (!t)
    return;
  guint nc = t->rows->len * (guint)t->n;
  for (guint i = 0; t->cells && i < nc; i++)
    g_clear_object(&t->cells[i]);
  for (int i = 0; t->header_cells && i < t->n; i++)
    g_clear_object(&t->header_cells[i]);
  g_free(t->cells);
  g_free(t->header_cells);
  g_free(t->row_h);
  g_free(t->widths);
  g_free(t->align);
  g_strfreev(t->header);
  g_ptr_array_unref(t->rows);
  g_free(t);
}

static void block_free(gpointer data)
{
  Block *b = data;
  g_free(b->markup);
  g_clear_object(&b->layout);
  g_free(b->line_top);
  g_free(b->line_bottom);
  g_free(b->baseline);
  if (b->free_data)
    b->free_data(b->data);
  ad_flow_table_free(b->table);
  g_free(b);
}

AdFlow *ad_flow_new(double width, double height)
{
  AdFlow *f = g_new0(AdFlow, 1);
  f->width = width;
  f->height = height;
  /* A font map of our own: the same fonts whoever else uses pango. */
  f->fontmap = pango_cairo_font_map_new();
  f->context = pango_font_map_create_context(f->fontmap);
  pango_cairo_context_set_resolution(f->context, 72.0);
  cairo_font_options_t *fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(f->context, fo);
  cairo_font_options_destroy(fo);
  pango_context_set_round_glyph_positions(f->context, FALSE);
  for (int s = 0; s <= AD_FLOW_NOTE; s++)
    f->fonts[s] = pango_font_description_from_string(style_info[s].font);
  f->table_font = pango_font_description_from_string("DejaVu Sans 8.2");
  f->table_bold = pango_font_description_from_string("DejaVu Sans Bold 8.2");
  f->blocks = g_ptr_array_new_with_free_func(block_free);
  f->pages = g_ptr_array_new_with_free_func((GDestroyNotify)g_array_unref);
  return f;
}

void ad_flow_free(AdFlow *f)
{
  if (!f)
    return;
  g_ptr_array_unref(f->blocks);
  g_ptr_array_unref(f->pages);
  for (int s = 0; s <= AD_FLOW_NOTE; s++)
    pango_font_description_free(f->fonts[s]);
  pango_font_description_free(f->table_font);
  pango_font_description_free(f->table_bold);
  g_object_unref(f->context);
  g_object_unref(f->fontmap);
  g_free(f);
}

PangoContext *ad_flow_get_context(AdFlow *f) { return f->context; }
const PangoFontDescription *ad_flow_font(AdFlow *f, AdFlowStyle style) { return f->fonts[style]; }

static Block *append(AdFlow *f, BlockKind kind)
{
  Block *b = g_new0(Block, 1);
  b->kind = kind;
  g_ptr_array_add(f->blocks, b);
  return b;
}

void ad_flow_text(AdFlow *f, AdFlowStyle style, const char *markup)
{
  Block *b = append(f, B_TEXT);
  b->style = style;
  b->markup = g_strdup(markup);
}

void ad_flow_space(AdFlow *f, double points) { append(f, B_SPACE)->space = points; }
void ad_flow_page_break(AdFlow *f) { append(f, B_BREAK); }
void ad_flow_need(AdFlow *f, double points) { append(f, B_NEED)->space = points; }

void ad_flow_figure(AdFlow *f, double height, AdFlowDrawFn draw, gpointer data,
                    GDestroyNotify free_data)
{
  Block *b = append(f, B_FIGURE);
  b->height = height;
  b->draw = draw;
  b->data = data;
  b->free_data = free_data;
}

AdFlowTable *ad_flow_table_new(int n_columns, const double *widths, const AdFlowAlign *align)
{
  AdFlowTable *t = g_new0(AdFlowTable, 1);
  t->n = n_columns;
  t->widths = g_memdup2(widths, sizeof(double) * (gsize)n_columns);
  t->align = g_new0(AdFlowAlign, n_columns);
  for (int i = 0; align && i < n_columns; i++)
    t->align[i] = align[i];
  t->rows = g_ptr_array_new_with_free_func((GDestroyNotify)g_strfreev);
  return t;
}

static char **copy_cells(int n, const char *const *cells)
{
  char **c = g_new0(char *, n + 1);
  for (int i = 0; i < n; i++)
    c[i] = g_strdup(cells[i] ? cells[i] : "");
  return c;
}

void ad_flow_table_header(AdFlowTable *t, const char *const *cells)
{
  g_strfreev(t->header);
  t->header = copy_cells(t->n, cells);
}

void ad_flow_table_row(AdFlowTable *t, const char *const *cells)
{
  g_ptr_array_add(t->rows, copy_cells(t->n, cells));
}

void ad_flow_table(AdFlow *f, AdFlowTable *t) { append(f, B_TABLE)->table = t; }

/* ---- layout ------------------------------------------------------------ */

static PangoLayout *new_layout(AdFlow *f, const PangoFontDescription *font, const char *markup,
                               double width, AdFlowAlign align)
{
  PangoLayout *l = pango_layout_new(f->context);
  pango_layout_set_font_description(l, font);
  pango_layout_set_width(l, (int)(width * PANGO_SCALE));
  pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
  pango_layout_set_alignment(l, align == AD_FLOW_ALIGN_RIGHT    ? PANGO_ALIGN_RIGHT
                                : align == AD_FLOW_ALIGN_CENTER ? PANGO_ALIGN_CENTER
                                                                : PANGO_ALIGN_LEFT);
  pango_layout_set_markup(l, markup, -1);
  return l;
}

static double text_width(const Block *b, double width)
{
  return boxed(b->style) ? width - 2 * BOX_PAD - BOX_BAR : width;
}

static void layout_text(AdFlow *f, Block *b)
{
  b->layout = new_layout(f, f->fonts[b->style], b->markup, text_width(b, f->width),
                         AD_FLOW_ALIGN_LEFT);
  if (b->style == AD_FLOW_BODY || boxed(b->style))
    pango_layout_set_spacing(b->layout, (int)(1.6 * PANGO_SCALE));
  b->n_lines = pango_layout_get_line_count(b->layout);
  b->line_top = g_new(double, b->n_lines);
  b->line_bottom = g_new(double, b->n_lines);
  b->baseline = g_new(double, b->n_lines);
  PangoLayoutIter *it = pango_layout_get_iter(b->layout);
  int k = 0;
  do {
    PangoRectangle logical;
    pango_layout_iter_get_line_extents(it, NULL, &logical);
    b->line_top[k] = (double)logical.y / PANGO_SCALE;
    b->line_bottom[k] = (double)(logical.y + logical.height) / PANGO_SCALE;
    b->baseline[k] = (double)pango_layout_iter_get_baseline(it) / PANGO_SCALE;
    k++;
  } while (k < b->n_lines && pango_layout_iter_next_line(it));
  pango_layout_iter_free(it);
}

static void layout_table(AdFlow *f, AdFlowTable *t)
{
  double sum = 0;
  for (int c = 0; c < t->n; c++)
    sum += t->widths[c];
  for (int c = 0; c < t->n; c++)
    t->widths[c] = f->width * t->widths[c] / sum;
  guint nr = t->rows->len;
  t->cells = g_new0(PangoLayout *, (gsize)nr * (gsize)t->n + 1);
  t->row_h = g_new0(double, nr + 1);
  if (t->header) {
    t->header_cells = g_new0(PangoLayout *, t->n);
    for (int c = 0; c < t->n; c++) {
      t->header_cells[c] = new_layout(f, f->table_bold, t->header[c],
                                      t->widths[c] - 2 * CELL_PAD_X, t->align[c]);
      int h;
      pango_layout_get_size(t->header_cells[c], NULL, &h);
      t->header_h = MAX(t->header_h, (double)h / PANGO_SCALE + 2 * CELL_PAD_Y);
    }
  }
  for (guint r = 0; r < nr; r++) {
    char **cells = t->rows->pdata[r];
    for (int c = 0; c < t->n; c++) {
      PangoLayout *l = new_layout(f, f->table_font, cells[c], t->widths[c] - 2 * CELL_PAD_X,
                                  t->align[c]);
      t->cells[r * (guint)t->n + (guint)c] = l;
      int h;
      pango_layout_get_size(l, NULL, &h);
      t->row_h[r] = MAX(t->row_h[r], (double)h / PANGO_SCALE + 2 * CELL_PAD_Y);
    }
  }
}

/* Height of lines [first, last) of a text block with its box padding. */
static double lines_height(const Block *b, int first, int last)
{
  double h = b->line_bottom[last - 1] - b->line_top[first];
  return boxed(b->style) ? h + 2 * BOX_PAD : h;
}

static double rows_height(const AdFlowTable *t, int first, int last)
{
  double h = t->header_h;
  for (int r = first; r < last; r++)
    h += t->row_h[r];
  return h;
}

/* What must fit on a page for a block to start there. */
static double start_height(const Block *b)
{
  switch (b->kind) {
  case B_TEXT:
    return style_info[b->style].before + lines_height(b, 0, MIN(2, b->n_lines));
  case B_FIGURE:
    return b->height;
  case B_TABLE:
    return rows_height(b->table, 0, MIN(1, (int)b->table->rows->len));
  default:
    return 0;
  }
}

typedef struct {
  AdFlow *f;
  GArray *page;
  double y;
} Cursor;

static void new_page(Cursor *c)
{
  c->page = g_array_new(FALSE, FALSE, sizeof(Place));
  g_ptr_array_add(c->f->pages, c->page);
  c->y = 0;
}

static void place(Cursor *c, guint block, int first, int last, double height)
{
  Place p = {block, first, last, c->y};
  g_array_append_val(c->page, p);
  c->y += height;
}

static void paginate_text(Cursor *c, guint i, const Block *b, const Block *next)
{
  double H = c->f->height;
  double before = c->y > 0 ? style_info[b->style].before : 0;
  if (heading(b->style)) {
    double after = style_info[b->style].after + (b->style == AD_FLOW_H1 ? RULE_GAP : 0);
    double need = before + lines_height(b, 0, b->n_lines) + after + (next ? start_height(next) : 0);
    if (c->y > 0 && c->y + need > H)
      new_page(c), before = 0;
    c->y += before;
    place(c, i, 0, b->n_lines, lines_height(b, 0, b->n_lines));
    c->y += after;
    return;
  }
  c->y += before;
  int first = 0;
  while (first < b->n_lines) {
    int last = first;
    while (last < b->n_lines && c->y + lines_height(b, first, last + 1) <= H)
      last++;
    /* No lone line at the bottom of a page, none at the top of the next. */
    if (last < b->n_lines && last - first < MIN(2, b->n_lines - first))
      last = first;
    else if (last < b->n_lines && b->n_lines - last == 1 && last - first > 2)
      last--;
    if (last == first) {
      if (c->y == 0) /* a line taller than a page: place it anyway */
        last = first + 1;
      else {
        new_page(c);
        continue;
      }
    }
    place(c, i, first, last, lines_height(b, first, last));
    first = last;
    if (first < b->n_lines)
      new_page(c);
  }
  c->y += style_info[b->style].after;
}

static void paginate_table(Cursor *c, guint i, const AdFlowTable *t)
{
  int n = (int)t->rows->len, first = 0;
  do {
    int last = first;
    while (last < n && c->y + rows_height(t, first, last + 1) <= c->f->height)
      last++;
    if (last == first && n > 0 && c->y > 0) {
      new_page(c);
      continue;
    }
    if (last == first)
      last = MIN(first + 1, n);
    place(c, i, first, last, rows_height(t, first, last));
    first = last;
    if (first < n)
      new_page(c);
  } while (first < n);
  c->y += TABLE_AFTER;
}

guint ad_flow_paginate(AdFlow *f)
{
  g_ptr_array_set_size(f->pages, 0);
  Cursor c = {f, NULL, 0};
  new_page(&c);
  for (guint i = 0; i < f->blocks->len; i++) {
    Block *b = f->blocks->pdata[i];
    if (b->kind == B_TEXT && !b->layout)
      layout_text(f, b);
    else if (b->kind == B_TABLE && !b->table->cells)
      layout_table(f, b->table);
  }
  for (guint i = 0; i < f->blocks->len; i++) {
    const Block *b = f->blocks->pdata[i];
    const Block *next = i + 1 < f->blocks->len ? f->blocks->pdata[i + 1] : NULL;
    switch (b->kind) {
    case B_SPACE:
      if (c.y > 0)
        c.y = MIN(c.y + b->space, f->height);
      break;
    case B_BREAK:
      if (c.y > 0)
        new_page(&c);
      break;
    case B_NEED:
      if (c.y > 0 && c.y + b->space > f->height)
        new_page(&c);
      break;
    case B_FIGURE:
      if (c.y > 0 && c.y + b->height > f->height)
        new_page(&c);
      place(&c, i, 0, 1, b->height);
      c.y += FIGURE_AFTER;
      break;
    case B_TEXT:
      paginate_text(&c, i, b, next);
      break;
    case B_TABLE:
      paginate_table(&c, i, b->table);
      break;
    }
  }
  if (f->pages->len > 1 && c.page->len == 0)
    g_ptr_array_set_size(f->pages, f->pages->len - 1);
  return f->pages->len;
}

guint ad_flow_n_pages(const AdFlow *f) { return f->pages->len; }

/* ---- drawing ------------------------------------------------------------ */

static void draw_box(cairo_t *cr, AdFlowStyle style, double x, double y, double w, double h)
{
  if (style == AD_FLOW_WARNING)
    cairo_set_source_rgb(cr, 0.992, 0.935, 0.905);
  else
    cairo_set_source_rgb(cr, 0.93, 0.95, 0.975);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill(cr);
  if (style == AD_FLOW_WARNING)
    cairo_set_source_rgb(cr, 0.835, 0.369, 0.0); /* Okabe–Ito vermilion */
  else
    ad_flow_set_accent(cr);
  cairo_rectangle(cr, x, y, BOX_BAR, h);
  cairo_fill(cr);
}

static void draw_text(AdFlow *f, cairo_t *cr, const Block *b, const Place *p, double x, double y)
{
  double top = y + p->y;
  double tx = x;
  if (boxed(b->style)) {
    draw_box(cr, b->style, x, top, f->width, lines_height(b, p->first, p->last));
    top += BOX_PAD;
    tx += BOX_BAR + BOX_PAD;
  }
  if (heading(b->style))
    ad_flow_set_accent(cr);
  else if (b->style == AD_FLOW_SMALL)
    ad_flow_set_muted(cr);
  else
    ad_flow_set_ink(cr);
  if (b->style == AD_FLOW_H2)
    ad_flow_set_ink(cr);
  PangoLayoutIter *it = pango_layout_get_iter(b->layout);
  int k = 0;
  do {
    if (k >= p->first && k < p->last) {
      PangoRectangle logical;
      pango_layout_iter_get_line_extents(it, NULL, &logical);
      cairo_move_to(cr, tx + (double)logical.x / PANGO_SCALE,
                    top + b->baseline[k] - b->line_top[p->first]);
      pango_cairo_show_layout_line(cr, pango_layout_iter_get_line_readonly(it));
    }
    k++;
  } while (k < p->last && pango_layout_iter_next_line(it));
  pango_layout_iter_free(it);
  if (b->style == AD_FLOW_H1) {
    double ry = top + lines_height(b, p->first, p->last) + RULE_GAP;
    ad_flow_set_accent(cr);
    cairo_set_line_width(cr, 0.8);
    cairo_move_to(cr, x, ry);
    cairo_line_to(cr, x + f->width, ry);
    cairo_stroke(cr);
  }
}

static void draw_row(cairo_t *cr, const AdFlowTable *t, PangoLayout *const *cells, double x,
                     double y, double h)
{
  double cx = x;
  for (int c = 0; c < t->n; c++) {
    cairo_move_to(cr, cx + CELL_PAD_X, y + CELL_PAD_Y);
    pango_cairo_show_layout(cr, cells[c]);
    cx += t->widths[c];
  }
  (void)h;
}

static void draw_table(AdFlow *f, cairo_t *cr, const AdFlowTable *t, const Place *p, double x,
                       double y)
{
  double top = y + p->y;
  if (t->header) {
    cairo_set_source_rgb(cr, 0.89, 0.915, 0.945);
    cairo_rectangle(cr, x, top, f->width, t->header_h);
    cairo_fill(cr);
    ad_flow_set_ink(cr);
    draw_row(cr, t, t->header_cells, x, top, t->header_h);
    top += t->header_h;
  }
  for (int r = p->first; r < p->last; r++) {
    if ((r - p->first) % 2 == 1) {
      cairo_set_source_rgb(cr, 0.965, 0.97, 0.978);
      cairo_rectangle(cr, x, top, f->width, t->row_h[r]);
      cairo_fill(cr);
    }
    ad_flow_set_ink(cr);
    draw_row(cr, t, t->cells + (gsize)r * (gsize)t->n, x, top, t->row_h[r]);
    top += t->row_h[r];
  }
  cairo_set_source_rgb(cr, 0.72, 0.75, 0.8);
  cairo_set_line_width(cr, 0.6);
  cairo_move_to(cr, x, top);
  cairo_line_to(cr, x + f->width, top);
  cairo_stroke(cr);
}

void ad_flow_draw_page(AdFlow *f, cairo_t *cr, guint page, double x, double y)
{
  g_return_if_fail(page < f->pages->len);
  const GArray *places = f->pages->pdata[page];
  for (guint i = 0; i < places->len; i++) {
    const Place *p = &g_array_index(places, Place, i);
    const Block *b = f->blocks->pdata[p->block];
    cairo_save(cr);
    if (b->kind == B_TEXT)
      draw_text(f, cr, b, p, x, y);
    else if (b->kind == B_TABLE)
      draw_table(f, cr, b->table, p, x, y);
    else if (b->kind == B_FIGURE)
      b->draw(cr, x, y + p->y, f->width, b->height, b->data);
    cairo_restore(cr);
  }
}
