/* ad-report-compare.c — §5 of the report: the patient's earlier sessions
 * with trials of the same kind (the same name), peak by peak beside this
 * session's, with the change against the first one listed.
 */
#include "config.h"

#include "ad-report-sections.h"

#include "ad-report-format.h"

#include <glib/gi18n.h>
#include <math.h>

/* The value of peak `name` of an analysis, NAN when absent. */
static double peak_of(const AdAnalysisRecord *a, const char *name, const char **unit)
{
  for (guint i = 0; i < a->peaks->len; i++) {
    const AdPeak *p = &g_array_index(a->peaks, AdPeak, i);
    if (g_strcmp0(p->name, name) == 0) {
      if (unit)
        *unit = p->unit;
      return p->value;
    }
  }
  return NAN;
}

void ad_report_comparison(AdFlow *f, const AdReportModel *m)
{
  ad_flow_text(f, AD_FLOW_H1, _("5  Comparison with earlier sessions"));
  gboolean any = FALSE;
  for (guint i = 0; i < m->trials->len; i++) {
    const AdReportTrial *r = m->trials->pdata[i];
    g_autoptr(GPtrArray) before = g_ptr_array_new();
    for (guint k = 0; k < m->earlier->len; k++) {
      const AdReportEarlier *e = m->earlier->pdata[k];
      if (r->trial->label && g_utf8_collate(e->trial_label, r->trial->label) == 0)
        g_ptr_array_add(before, (gpointer)e);
    }
    if (before->len == 0)
      continue;
    any = TRUE;
    guint nb = MIN(before->len, 4u); /* the latest four earlier sessions */
    guint skip = before->len - nb;
    int nc = (int)nb + 3;
    double w[8];
    AdFlowAlign a[8];
    const char *head[8];
    g_autoptr(GPtrArray) owned = g_ptr_array_new_with_free_func(g_free);
    w[0] = 2.6, a[0] = AD_FLOW_ALIGN_LEFT, head[0] = C_("report", "Peak");
    for (guint k = 0; k < nb; k++) {
      const AdReportEarlier *e = before->pdata[skip + k];
      w[k + 1] = 1.0, a[k + 1] = AD_FLOW_ALIGN_RIGHT;
      gchar *d = ad_report_date(e->session_date);
      g_ptr_array_add(owned, d);
      head[k + 1] = d;
    }
    w[nb + 1] = 1.0, a[nb + 1] = AD_FLOW_ALIGN_RIGHT, head[nb + 1] = C_("report", "This session");
    w[nb + 2] = 0.9, a[nb + 2] = AD_FLOW_ALIGN_RIGHT, head[nb + 2] = C_("report", "Change");
    g_autofree gchar *title = ad_report_trial_name(r);
    ad_flow_text(f, AD_FLOW_H2, title);
    AdFlowTable *t = ad_flow_table_new(nc, w, a);
    ad_flow_table_header(t, head);
    for (guint p = 0; p < r->analysis->peaks->len; p++) {
      const AdPeak *pk = &g_array_index(r->analysis->peaks, AdPeak, p);
      if (!g_str_has_prefix(pk->name, "peak ") || g_strcmp0(pk->unit, "%") == 0)
        continue; /* strengths and speed only */
      const char *label = ad_report_quantity_label(pk->name);
      g_autofree gchar *name = label ? g_markup_escape_text(label, -1)
                                     : g_markup_escape_text(pk->name, -1);
      const char *cells[8];
      g_autoptr(GPtrArray) vals = g_ptr_array_new_with_free_func(g_free);
      cells[0] = name;
      double first = NAN;
      for (guint k = 0; k < nb; k++) {
        const AdReportEarlier *e = before->pdata[skip + k];
        double v = peak_of(e->analysis, pk->name, NULL);
        if (!isfinite(first))
          first = v;
        AdPeak then = *pk;
        then.value = v;
        gchar *cell = isfinite(v) ? ad_report_peak_value(&then) : g_strdup("—");
        g_ptr_array_add(vals, cell);
        cells[k + 1] = cell;
      }
      g_autofree gchar *now_n = ad_report_peak_value(pk);
      g_autofree gchar *now = g_strdup_printf("<b>%s</b>", now_n);
      cells[nb + 1] = now;
      g_autofree gchar *change = NULL;
      if (isfinite(first) && fabs(first) > 1e-9) {
        double pct = 100.0 * (fabs(pk->value) - fabs(first)) / fabs(first);
        g_autofree gchar *n = ad_report_number(pct, 0);
        change = g_strdup_printf(pct > 0 ? "+%s %%" : "%s %%", n);
      } else {
        change = g_strdup("—");
      }
      cells[nb + 2] = change;
      ad_flow_table_row(t, cells);
    }
    ad_flow_table(f, t);
  }
  if (any)
    ad_flow_text(f, AD_FLOW_SMALL,
                 _("Change: the size of this session's peak against the first session listed, "
                   "in per cent; trials are compared when they carry the same name."));
  else if (m->earlier_unanalysed > 0)
    /* an earlier trial of the same kind is there but not analysed: "none"
     * was wrong (look18) */
    ad_flow_text(f, AD_FLOW_BODY,
                 _("An earlier session of this patient has a trial of the same kind, not analysed "
                   "yet: analyse it to compare with."));
  else
    ad_flow_text(f, AD_FLOW_BODY,
                 _("There is no earlier session of this patient with a trial of the same kind "
                   "to compare with."));
}

