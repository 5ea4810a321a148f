/* ad-report-flow-private.h — what the two halves of the page flow share:
 * the blocks and their layout (ad-report-flow.c) and the pagination and
 * drawing (ad-report-flow-page.c). Private to ui/render/ad-report-flow*.c.
 */
#ifndef AD_REPORT_FLOW_PRIVATE_H
#define AD_REPORT_FLOW_PRIVATE_H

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
  gboolean keep_next; /* B_TEXT: its last lines stay with the next block */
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
typedef struct {
  const char *font;
  double before, after;
} AdFlowStyleInfo;
extern const AdFlowStyleInfo ad_flow_style_info[AD_FLOW_NOTE + 1];
#define BOX_PAD 7.0     /* inside warning and note boxes, points */
#define BOX_BAR 3.5     /* the coloured bar at the left of a box */
#define CELL_PAD_X 4.0
#define CELL_PAD_Y 2.6
#define TABLE_AFTER 7.0
#define FIGURE_AFTER 6.0
#define RULE_GAP 3.0    /* between a section heading and its rule */

static inline gboolean ad_flow_boxed(AdFlowStyle s)
{
  return s == AD_FLOW_WARNING || s == AD_FLOW_NOTE;
}
static inline gboolean ad_flow_heading(AdFlowStyle s) { return s <= AD_FLOW_H2; }

/* A copy of `markup` whose spaces between a number and its unit are
 * no-break spaces (free with g_free). */
char *ad_flow_bind_units(const char *markup);

/* Lays out the blocks not laid out yet (pango, at the column's width). */
void ad_flow_layout_blocks(AdFlow *f);

#endif
