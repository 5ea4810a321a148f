/* test-report-flow.c — the report's page flow (ui/render/ad-report-flow*.c)
 * keeps a heading with what follows it. A filler figure of every height
 * from 0 to a page pushes the heading down the page; wherever the break
 * falls, the heading must be on the page of the first rows of its table
 * (through an introducing paragraph, and through a heading under it), on
 * the page of its figure, or with at least two lines of a long paragraph;
 * and a heading is never moved when everything fits below it. The truth
 * is the page geometry, not the code's output: the test reads where each
 * block was placed and compares the pages.
 */
#include "ad-report-flow-private.h"
#include "ad-report-sections.h"
#include "ad_test.h"

#include <string.h>

#define PAGE_W 480.0
#define PAGE_H 640.0

typedef enum { AFTER_INTRO_TABLE, AFTER_TABLE, AFTER_H2_TABLE, AFTER_INTRO_FIGURE, AFTER_LONG_TEXT } After;

static void noop_draw(cairo_t *cr, double x, double y, double w, double h, gpointer data) {}

/* The first page holding a placement of block `b`, or -1. */
static int first_page_of(const AdFlow *f, guint b)
{
  for (guint p = 0; p < f->pages->len; p++) {
    const GArray *places = f->pages->pdata[p];
    for (guint k = 0; k < places->len; k++)
      if (g_array_index(places, Place, k).block == b)
        return (int)p;
  }
  return -1;
}

/* Lines of block `b` placed on page `p`. */
static int lines_on_page(const AdFlow *f, guint b, guint p)
{
  const GArray *places = f->pages->pdata[p];
  int n = 0;
  for (guint k = 0; k < places->len; k++) {
    const Place *pl = &g_array_index(places, Place, k);
    if (pl->block == b)
      n += pl->last - pl->first;
  }
  return n;
}

static const char *lorem =
    "The hand reached the steering wheel and the indicator stalk in every trial; the shoulder "
    "flexion moment stayed below what the patient produced while reaching forward. ";

/* Builds filler + heading + what follows; returns the index of the block
 * the heading must share its page with. */
static guint build(AdFlow *f, double filler, After after, guint *heading)
{
  guint n = 0;
  if (filler > 0) {
    ad_flow_figure(f, filler, noop_draw, NULL, NULL);
    n++;
  }
  *heading = n;
  ad_flow_text(f, AD_FLOW_H1, "4  Car controls");
  n++;
  if (after == AFTER_H2_TABLE) {
    ad_flow_text(f, AD_FLOW_H2, "Right arm");
    n++;
  }
  if (after == AFTER_INTRO_TABLE || after == AFTER_INTRO_FIGURE) {
    g_autofree char *intro = g_strconcat(lorem, lorem, NULL);
    ad_flow_text(f, AD_FLOW_BODY, intro);
    n++;
  }
  if (after == AFTER_INTRO_FIGURE) {
    ad_flow_figure(f, 180, noop_draw, NULL, NULL);
    return n;
  }
  if (after == AFTER_LONG_TEXT) {
    GString *s = g_string_new(NULL);
    for (int i = 0; i < 12; i++)
      g_string_append(s, lorem);
    ad_flow_text(f, AD_FLOW_BODY, s->str);
    g_string_free(s, TRUE);
    return n;
  }
  static const double w[] = {2, 1, 1};
  AdFlowTable *t = ad_flow_table_new(3, w, NULL);
  const char *head[] = {"Control", "Margin (mm)", "Verdict"};
  ad_flow_table_header(t, head);
  for (int r = 0; r < 8; r++) {
    const char *row[] = {"Indicator stalk", "42", "can be used"};
    ad_flow_table_row(t, row);
  }
  ad_flow_table(f, t);
  return n;
}

static void test_keep_with_next(void)
{
  static const char *names[] = {"intro + table", "table", "H2 + table", "intro + figure",
                                "long paragraph"};
  for (int a = AFTER_INTRO_TABLE; a <= AFTER_LONG_TEXT; a++) {
    int moved = 0, stayed = 0;
    for (double filler = 0; filler <= PAGE_H; filler += 8) {
      g_autoptr(AdFlow) f = ad_flow_new(PAGE_W, PAGE_H);
      guint heading;
      guint next = build(f, filler, (After)a, &heading);
      ad_flow_paginate(f);
      int ph = first_page_of(f, heading), pn = first_page_of(f, next);
      AD_CHECK_MSG(ph >= 0 && ph == pn, "%s, filler %.0f pt: heading on page %d, what follows on %d",
                   names[a], filler, ph + 1, pn + 1);
      if (a == AFTER_LONG_TEXT && ph >= 0)
        AD_CHECK_MSG(lines_on_page(f, next, (guint)ph) >= 2, "%s, filler %.0f pt: %d line(s)",
                     names[a], filler, lines_on_page(f, next, (guint)ph));
      /* The heading leaves the filler's page only when it has to. */
      if (ph == 1)
        moved++;
      else
        stayed++;
    }
    AD_CHECK_MSG(moved > 0 && stayed > 0, "%s: moved %d, stayed %d", names[a], moved, stayed);
  }
}

/* Page 0 with room for the heading, the intro and the whole table: the
 * heading stays (no needless break). Measured on a flow without filler. */
static void test_no_needless_break(void)
{
  g_autoptr(AdFlow) probe = ad_flow_new(PAGE_W, PAGE_H);
  guint heading;
  build(probe, 0, AFTER_INTRO_TABLE, &heading);
  ad_flow_paginate(probe);
  const GArray *places = probe->pages->pdata[0];
  const Place *last = &g_array_index(places, Place, places->len - 1);
  const Block *tb = probe->blocks->pdata[last->block];
  AD_CHECK(tb->kind == B_TABLE && last->last == 8);
  double used = last->y;
  for (int r = 0; r < 8; r++)
    used += tb->table->row_h[r];
  used += tb->table->header_h;
  /* Below a figure, the figure's gap and the heading's space before it. */
  double filler = PAGE_H - used - FIGURE_AFTER - ad_flow_style_info[AD_FLOW_H1].before - 1;
  g_autoptr(AdFlow) f = ad_flow_new(PAGE_W, PAGE_H);
  build(f, filler, AFTER_INTRO_TABLE, &heading);
  AD_CHECK(ad_flow_paginate(f) == 1);
}

/* The last page holding a placement of block `b`, or -1. */
static int last_page_of(const AdFlow *f, guint b)
{
  for (guint p = f->pages->len; p-- > 0;)
    if (lines_on_page(f, b, p) > 0)
      return (int)p;
  return -1;
}

/* A long last paragraph kept with the signature after it
 * (ad_flow_keep_with_next): wherever the paragraph's end falls, the
 * signature is on the page of its last two lines. The same flow without
 * the keep must leave the signature alone on a page for some filler, or
 * the sweep would not test the rule. */
static void test_signature_with_text(void)
{
  int alone_without = 0;
  for (int keep = 0; keep <= 1; keep++)
    for (double filler = 0; filler <= PAGE_H; filler += 4) {
      g_autoptr(AdFlow) f = ad_flow_new(PAGE_W, PAGE_H);
      guint n = 0;
      if (filler > 0)
        ad_flow_figure(f, filler, noop_draw, NULL, NULL), n++;
      GString *s = g_string_new(NULL);
      for (int i = 0; i < 30; i++)
        g_string_append(s, lorem);
      ad_flow_text(f, AD_FLOW_BODY, s->str);
      g_string_free(s, TRUE);
      guint text = n++;
      if (keep)
        ad_flow_keep_with_next(f);
      ad_flow_space(f, 8);
      n++;
      ad_flow_figure(f, 52, noop_draw, NULL, NULL);
      guint sig = n;
      ad_flow_paginate(f);
      int pt = last_page_of(f, text), ps = first_page_of(f, sig);
      if (!keep) {
        alone_without += pt != ps;
        continue;
      }
      AD_CHECK_MSG(pt >= 0 && pt == ps, "filler %.0f pt: text ends on page %d, signature on %d",
                   filler, pt + 1, ps + 1);
      if (pt >= 0)
        AD_CHECK_MSG(lines_on_page(f, text, (guint)pt) >= 2, "filler %.0f pt: %d line(s)", filler,
                     lines_on_page(f, text, (guint)pt));
    }
  AD_CHECK_MSG(alone_without > 0, "the sweep never left the signature alone without the keep");
}

/* The report's recommendations (ad_report_recommendations): heading, a
 * two-line text and the signature lines, below a filler of every height.
 * They stay on the filler's page whenever they fit below it, and never
 * part (the heading, the text's end and the signature on one page). The
 * room they need is measured on a flow holding them alone. A fixed 110 pt
 * asked before the last paragraph moved them to a page of their own with
 * room left (the Italian report's page 6, look15). */
static void check_recommendations(const char *rec)
{
  g_autoptr(AdFlow) probe = ad_flow_new(PAGE_W, PAGE_H);
  ad_report_recommendations(probe, rec, "L. Bianchi");
  AD_CHECK(ad_flow_paginate(probe) == 1);
  const GArray *pl = probe->pages->pdata[0];
  const Place *end = &g_array_index(pl, Place, pl->len - 1);
  const Block *sig_block = probe->blocks->pdata[end->block];
  AD_CHECK(sig_block->kind == B_FIGURE);
  double section = end->y + sig_block->height;
  int stayed = 0, fit = 0;
  for (double filler = 4; filler <= PAGE_H; filler += 2) {
    g_autoptr(AdFlow) f = ad_flow_new(PAGE_W, PAGE_H);
    ad_flow_figure(f, filler, noop_draw, NULL, NULL);
    ad_report_recommendations(f, rec, "L. Bianchi");
    ad_flow_paginate(f);
    guint heading = 1, sig = f->blocks->len - 1;
    int ph = first_page_of(f, heading), ps = first_page_of(f, sig);
    AD_CHECK_MSG(ph >= 0 && ph == ps, "filler %.0f pt: heading on page %d, signature on %d",
                 filler, ph + 1, ps + 1);
    gboolean fits = filler + FIGURE_AFTER + ad_flow_style_info[AD_FLOW_H1].before + section <=
                    PAGE_H - 1;
    fit += fits;
    stayed += fits && ph == 0;
    AD_CHECK_MSG(!fits || ph == 0,
                 "filler %.0f pt: %.0f pt left for the %.0f pt of the recommendations, moved "
                 "to page %d",
                 filler, PAGE_H - filler - FIGURE_AFTER, section, ph + 1);
  }
  printf("# recommendations: %.0f pt; kept below the filler in %d of the %d fillers they fit "
         "under\n", section, stayed, fit);
  AD_CHECK(fit > 0);
}

/* One paragraph of two lines (as in look15's report), and two paragraphs. */
static void test_recommendations_kept(void)
{
  check_recommendations("Power steering and a spinner knob on the left of the wheel. Automatic "
                        "gearbox. Check again in three months, after the physiotherapy.");
  check_recommendations("Power steering and a spinner knob on the left of the wheel.\n"
                        "Automatic gearbox. Check again in three months, after the physiotherapy.");
}

int main(int argc, char **argv)
{
  AD_TEST_RUN(test_keep_with_next);
  AD_TEST_RUN(test_no_needless_break);
  AD_TEST_RUN(test_signature_with_text);
  AD_TEST_RUN(test_recommendations_kept);
  return ad_test_finish();
}
