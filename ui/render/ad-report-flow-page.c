/* ad-report-flow-page.c — the page flow broken into pages and drawn
 * (ad-report-flow.h): paragraphs between lines with no lone line at
 * either end, tables between rows with the header repeated and no lone
 * row, figures whole, headings kept with what follows them.
 */
#include "ad-report-flow-private.h"

/* Height of lines [first, last) of a text block with its box padding. */
static double lines_height(const Block *b, int first, int last)
{
  double h = b->line_bottom[last - 1] - b->line_top[first];
  return ad_flow_boxed(b->style) ? h + 2 * BOX_PAD : h;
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
    return ad_flow_style_info[b->style].before + lines_height(b, 0, MIN(2, b->n_lines));
  case B_FIGURE:
    return b->height;
  case B_TABLE:
    return rows_height(b->table, 0, MIN(1, (int)b->table->rows->len));
  case B_NEED:
    return b->space;
  default:
    return 0;
  }
}

/* A short paragraph between a heading and a table or figure introduces
 * it: the heading keeps the whole of it and the start of what it
 * introduces (look3: "4  Car controls" and its sentence ended page 4, the
 * table started page 5). */
#define INTRO_MAX_LINES 6
#define KEEP_ROWS 2

static const Block *block_at(const AdFlow *f, guint i)
{
  return i < f->blocks->len ? f->blocks->pdata[i] : NULL;
}

/* What must follow heading `i` on its page: the start of the next block,
 * through a heading under it and an introducing paragraph. */
static double keep_height(const AdFlow *f, guint i)
{
  double h = 0;
  guint j = i + 1;
  for (; block_at(f, j) && block_at(f, j)->kind == B_SPACE; j++)
    h += block_at(f, j)->space;
  const Block *b = block_at(f, j);
  if (!b)
    return h;
  if (b->kind == B_TEXT && ad_flow_heading(b->style)) {
    double after = ad_flow_style_info[b->style].after + (b->style == AD_FLOW_H1 ? RULE_GAP : 0);
    return h + ad_flow_style_info[b->style].before + lines_height(b, 0, b->n_lines) + after +
           keep_height(f, j);
  }
  if (b->kind == B_TABLE)
    return h + rows_height(b->table, 0, MIN(KEEP_ROWS, (int)b->table->rows->len));
  if (b->kind == B_TEXT && b->n_lines <= INTRO_MAX_LINES) {
    guint k = j + 1;
    double gap = 0;
    for (; block_at(f, k) && block_at(f, k)->kind == B_SPACE; k++)
      gap += block_at(f, k)->space;
    const Block *n = block_at(f, k);
    if (n && (n->kind == B_TABLE || n->kind == B_FIGURE)) {
      double intro = ad_flow_style_info[b->style].before + lines_height(b, 0, b->n_lines) +
                     ad_flow_style_info[b->style].after + gap;
      double start = n->kind == B_TABLE
                         ? rows_height(n->table, 0, MIN(KEEP_ROWS, (int)n->table->rows->len))
                         : n->height;
      return h + intro + start;
    }
  }
  return h + start_height(b);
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

static void paginate_text(Cursor *c, guint i, const Block *b)
{
  double H = c->f->height;
  double before = c->y > 0 ? ad_flow_style_info[b->style].before : 0;
  if (ad_flow_heading(b->style)) {
    double after = ad_flow_style_info[b->style].after + (b->style == AD_FLOW_H1 ? RULE_GAP : 0);
    double own = before + lines_height(b, 0, b->n_lines) + after;
    double need = own + keep_height(c->f, i);
    /* What cannot fit even on an empty page: the start of the next block. */
    if (need > H) {
      const Block *next = block_at(c->f, i + 1);
      need = own + (next ? start_height(next) : 0);
    }
    if (c->y > 0 && c->y + need > H)
      new_page(c), before = 0;
    c->y += before;
    place(c, i, 0, b->n_lines, lines_height(b, 0, b->n_lines));
    c->y += after;
    return;
  }
  c->y += before;
  /* What must follow the paragraph's end on its page (keep_next). */
  double tail = 0;
  if (b->keep_next) {
    guint j = i + 1;
    tail = ad_flow_style_info[b->style].after;
    for (; block_at(c->f, j) && block_at(c->f, j)->kind == B_SPACE; j++)
      tail += block_at(c->f, j)->space;
    tail = block_at(c->f, j) ? tail + start_height(block_at(c->f, j)) : 0;
  }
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
    /* The end with what follows: the last two lines go over with it. */
    if (last == b->n_lines && tail > 0 && c->y + lines_height(b, first, last) + tail > H) {
      int cut = MAX(b->n_lines - 2, first);
      if (cut - first >= 2)
        last = cut;
      else if (c->y > 0)
        last = first;
    }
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
  c->y += ad_flow_style_info[b->style].after;
}

static void paginate_table(Cursor *c, guint i, const AdFlowTable *t)
{
  int n = (int)t->rows->len, first = 0;
  do {
    int last = first;
    while (last < n && c->y + rows_height(t, first, last + 1) <= c->f->height)
      last++;
    /* No lone row at either end of a break (tables of four rows or more). */
    if (last < n && n >= 4 && last - first < 2 && c->y > 0)
      last = first;
    else if (last < n && n - last == 1 && last - first > 2)
      last--;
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
  ad_flow_layout_blocks(f);
  for (guint i = 0; i < f->blocks->len; i++) {
    const Block *b = f->blocks->pdata[i];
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
      paginate_text(&c, i, b);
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
  if (ad_flow_boxed(b->style)) {
    draw_box(cr, b->style, x, top, f->width, lines_height(b, p->first, p->last));
    top += BOX_PAD;
    tx += BOX_BAR + BOX_PAD;
  }
  if (ad_flow_heading(b->style))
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

gboolean ad_flow_section(AdFlow *f, guint i, const char **title, guint *page, double *y)
{
  guint seen = 0;
  for (guint pg = 0; pg < f->pages->len; pg++) {
    const GArray *places = f->pages->pdata[pg];
    for (guint k = 0; k < places->len; k++) {
      const Place *p = &g_array_index(places, Place, k);
      const Block *b = f->blocks->pdata[p->block];
      if (b->kind != B_TEXT || b->style != AD_FLOW_H1 || seen++ != i)
        continue;
      *title = pango_layout_get_text(b->layout);
      *page = pg;
      *y = p->y;
      return TRUE;
    }
  }
  return FALSE;
}
