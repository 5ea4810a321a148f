/* ad-report-flow.c — the blocks of the page flow and their layout with
 * pango (ad-report-flow.h); the pagination and the drawing of the pages
 * are in ad-report-flow-page.c. Two passes: paginate() lays out every
 * block at the column's width and records, page by page, which lines of
 * which paragraph and which rows of which table go where; draw_page()
 * only draws those placements, so a page can be drawn any number of
 * times, in any order, on any surface.
 */
#include "ad-report-flow-private.h"

#include <string.h>

const AdFlowStyleInfo ad_flow_style_info[AD_FLOW_NOTE + 1] = {
    [AD_FLOW_TITLE] = {"DejaVu Sans Bold 17", 0, 8},
    [AD_FLOW_H1] = {"DejaVu Sans Bold 12.5", 16, 7},
    [AD_FLOW_H2] = {"DejaVu Sans Bold 10", 10, 4},
    [AD_FLOW_BODY] = {"DejaVu Sans 9.2", 0, 5},
    [AD_FLOW_SMALL] = {"DejaVu Sans 7.6", 0, 5},
    [AD_FLOW_WARNING] = {"DejaVu Sans 9.2", 4, 8},
    [AD_FLOW_NOTE] = {"DejaVu Sans 9.2", 4, 8},
};

void ad_flow_set_ink(cairo_t *cr) { cairo_set_source_rgb(cr, 0.13, 0.14, 0.16); }
void ad_flow_set_accent(cairo_t *cr) { cairo_set_source_rgb(cr, 0.09, 0.25, 0.45); }
void ad_flow_set_muted(cairo_t *cr) { cairo_set_source_rgb(cr, 0.42, 0.44, 0.47); }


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
    f->fonts[s] = pango_font_description_from_string(ad_flow_style_info[s].font);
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

void ad_flow_keep_with_next(AdFlow *f)
{
  g_return_if_fail(f->blocks->len > 0);
  Block *b = f->blocks->pdata[f->blocks->len - 1];
  g_return_if_fail(b->kind == B_TEXT);
  b->keep_next = TRUE;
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

/* The units a number is printed with in the report (ad-report-format.c and
 * the translations): a line never breaks between the number and its unit. */
static const char *const units[] = {"%", "mm", "cm", "cm³", "m", "m/s", "N·m", "px",
                                    "s", "ms", "Hz", "kg", "°", "y", "kB"};

/* A word ends at white space, markup, or punctuation other than the
 * units' own ("/", "·", "³"). */
static gboolean word_end(char c)
{
  return c == '\0' || c == ' ' || c == '\n' || c == '<' || c == '&' || strchr(",;:.)]", c) != NULL;
}

/* `markup` with the space between a number and a unit made a no-break
 * space (U+00A0): "above 5 mm" never ends a line with "5" (pdftotext
 * still reads a space there). Tags are left alone: their spaces
 * follow a quote or a letter, never a digit. */
char *ad_flow_bind_units(const char *markup)
{
  GString *out = g_string_sized_new(strlen(markup) + 16);
  for (const char *p = markup; *p; p++) {
    if (*p == ' ' && p > markup && g_ascii_isdigit(p[-1])) {
      const char *w = p + 1;
      const char *e = w;
      while (!word_end(*e))
        e++;
      gboolean unit = FALSE;
      for (gsize k = 0; k < G_N_ELEMENTS(units) && !unit; k++)
        unit = strlen(units[k]) == (gsize)(e - w) && strncmp(w, units[k], (gsize)(e - w)) == 0;
      if (unit) {
        g_string_append(out, "\xc2\xa0"); /* U+00A0 */
        continue;
      }
    }
    g_string_append_c(out, *p);
  }
  return g_string_free(out, FALSE);
}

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
  g_autofree char *bound = ad_flow_bind_units(markup);
  pango_layout_set_markup(l, bound, -1);
  return l;
}

static double text_width(const Block *b, double width)
{
  return ad_flow_boxed(b->style) ? width - 2 * BOX_PAD - BOX_BAR : width;
}

static void layout_text(AdFlow *f, Block *b)
{
  b->layout = new_layout(f, f->fonts[b->style], b->markup, text_width(b, f->width),
                         AD_FLOW_ALIGN_LEFT);
  if (b->style == AD_FLOW_BODY || ad_flow_boxed(b->style))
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

void ad_flow_layout_blocks(AdFlow *f)
{
  for (guint i = 0; i < f->blocks->len; i++) {
    Block *b = f->blocks->pdata[i];
    if (b->kind == B_TEXT && !b->layout)
      layout_text(f, b);
    else if (b->kind == B_TABLE && !b->table->cells)
      layout_table(f, b->table);
  }
}
