/* test-report-units.c — a line of the report never breaks between a number
 * and its unit (look11: page 1 printed "above 5" at the end of a line and
 * "mm the cameras…" on the next; §4 "above 100" and "% the control…").
 *
 * The truth is the typographic rule, read on the lines pango made: each
 * paragraph is laid out by the flow, then wrapped again at every width
 * from 60 to 480 pt (1 pt steps; table cells from 50 pt, half-point), and no
 * line may start with a unit when the line before ends with a digit. The words themselves must be unchanged: the
 * laid-out text equals the paragraph's, each no-break space read as a
 * space.
 */
#include "ad-report-flow-private.h"
#include "ad_test.h"

#include <string.h>

static const char *const units[] = {"%", "mm", "cm", "m/s", "N·m", "px", "s", "Hz", "y"};

/* The paragraphs: English and Italian, with markup and a decimal comma. */
static const char *const texts[] = {
    "The 3D error says how far, on average, a point lies from where it really is: up to 2 mm "
    "is good, up to 5 mm acceptable; above 5 mm the cameras must be calibrated again.",
    "What joint moment is needed to hold the hand there and work it (demand / capacity; above "
    "100 % the control is too heavy).",
    "Below the measurable floor: a peak under 0.05 N·m, the level of the noise; the hand moved "
    "at <b>2.20 m/s</b> for 1.07 s; at 75 y 54-89 % of the value at 25.",
    "fino a 2 mm è buono, fino a 5 mm accettabile; oltre il 100 % il comando è troppo pesante; "
    "un picco sotto 0,05 N·m; 640 × 480 px a 60 Hz.",
};

/* Does the text from byte `at` start with a unit followed by the end of
 * the word? */
static gboolean starts_with_unit(const char *s)
{
  for (gsize k = 0; k < G_N_ELEMENTS(units); k++) {
    gsize n = strlen(units[k]);
    if (strncmp(s, units[k], n) == 0 && !g_ascii_isalnum(s[n]))
      return TRUE;
  }
  return FALSE;
}

/* Breaks between a number and its unit in `layout`; 0 when none. */
static int unit_breaks(PangoLayout *layout)
{
  const char *text = pango_layout_get_text(layout);
  int bad = 0;
  GSList *lines = pango_layout_get_lines_readonly(layout);
  for (GSList *l = lines ? lines->next : NULL; l; l = l->next) {
    int start = ((PangoLayoutLine *)l->data)->start_index;
    /* The last character before the break that is not a space. */
    const char *p = text + start;
    while (p > text) {
      const char *q = g_utf8_prev_char(p);
      gunichar c = g_utf8_get_char(q);
      if (!g_unichar_isspace(c) && c != 0x00a0)
        break;
      p = q;
    }
    if (p > text && g_ascii_isdigit(p[-1]) && starts_with_unit(text + start))
      bad++;
  }
  return bad;
}

/* `s` with every U+00A0 made a space. */
static char *plain_spaces(const char *s)
{
  GString *out = g_string_new(NULL);
  for (const char *p = s; *p; p = g_utf8_next_char(p)) {
    gunichar c = g_utf8_get_char(p);
    if (c == 0x00a0)
      g_string_append_c(out, ' ');
    else
      g_string_append_unichar(out, c);
  }
  return g_string_free(out, FALSE);
}

/* The layout re-wrapped at `w` points. */
static void rewrap(PangoLayout *l, double w) { pango_layout_set_width(l, (int)(w * PANGO_SCALE)); }

static void test_paragraphs(void)
{
  int worst = 0, layouts = 0;
  for (gsize t = 0; t < G_N_ELEMENTS(texts); t++) {
    g_autofree char *want = NULL;
    AD_CHECK(pango_parse_markup(texts[t], -1, 0, NULL, &want, NULL, NULL));
    AdFlow *f = ad_flow_new(480, 800);
    ad_flow_text(f, AD_FLOW_BODY, texts[t]);
    ad_flow_paginate(f);
    const Block *b = f->blocks->pdata[0];
    g_autofree char *got = plain_spaces(pango_layout_get_text(b->layout));
    AD_CHECK_MSG(want && strcmp(got, want) == 0, "text %zu: words changed: '%s'", t, got);
    for (double w = 60; w <= 480; w += 1.0) {
      rewrap(b->layout, w);
      int bad = unit_breaks(b->layout);
      AD_CHECK_MSG(bad == 0, "text %zu at %.1f pt: %d line(s) start with a unit", t, w, bad);
      worst = MAX(worst, bad);
      layouts++;
    }
    ad_flow_free(f);
  }
  printf("paragraphs: %d layouts, the most breaks before a unit in one: %d\n", layouts, worst);
}

/* A table cell is laid out by the same rule, at every width that holds
 * the longest number with its unit ("0,05 N·m", about 40 pt). */
static void test_cells(void)
{
  AdFlow *f = ad_flow_new(480, 800);
  static const double widths[] = {1, 1};
  static const AdFlowAlign align[] = {AD_FLOW_ALIGN_LEFT, AD_FLOW_ALIGN_RIGHT};
  AdFlowTable *tab = ad_flow_table_new(2, widths, align);
  const char *row[] = {texts[1], texts[3]};
  ad_flow_table_row(tab, row);
  ad_flow_table(f, tab);
  ad_flow_paginate(f);
  const Block *b = f->blocks->pdata[0];
  int bad = 0, worst_w = 0;
  for (double w = 50; w <= 232; w += 0.5)
    for (int c = 0; c < 2; c++) {
      rewrap(b->table->cells[c], w);
      int n = unit_breaks(b->table->cells[c]);
      bad += n;
      if (n)
        worst_w = (int)w;
    }
  AD_CHECK_MSG(bad == 0, "%d cell lines start with a unit (the widest at %d pt)", bad, worst_w);
  ad_flow_free(f);
}

int main(int argc, char **argv)
{
  AD_TEST_RUN(test_paragraphs);
  AD_TEST_RUN(test_cells);
  return ad_test_finish();
}
