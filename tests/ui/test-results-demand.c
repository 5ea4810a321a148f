/* test-results-demand.c — the Results screen's demand chart agrees with
 * its car-control table (look6, 2026-12-17): a control whose table cell
 * says "never produced" (ratio ∞: the patient's capacity in that direction
 * is under core's counting floor, control_demand.c) has no "produced" bar,
 * so the chart writes "never produced" there too; before, a capacity of a
 * few hundredths of N·m drew a sliver of a bar and no words, beside a
 * table that said "never produced". A matrix of controls built here:
 * never produced with a tiny and with a zero capacity, a finite ratio
 * (its bar kept, the capacity given), a failed posture (not charted) and
 * no limiting joint (not charted).
 */
#include "config.h"

#include "ad-report-norms.h"
#include "ad-results-tables.h"
#include "ad_test.h"

#include <gtk/gtk.h>
#include <math.h>

static AdReportControl *control(const char *label, int limiting, double ratio, double demand,
                                double capacity, gboolean failed)
{
  AdReportControl *c = g_new0(AdReportControl, 1);
  c->label = g_strdup(label);
  c->in_arm_range = TRUE;
  c->margin_mm = -10;
  c->limiting = limiting;
  c->ratio = ratio;
  c->demand_Nm = demand;
  c->capacity_Nm = capacity;
  c->failed = failed;
  return c;
}

static void control_free(gpointer p)
{
  AdReportControl *c = p;
  g_free(c->label);
  g_free(c);
}

static void test_demand_chart(void)
{
  AdResultsTables t;
  ad_results_tables_init(&t);
  GtkWidget *w = ad_results_tables_control_widget(&t);
  g_object_ref_sink(w);
  GPtrArray *cs = g_ptr_array_new_with_free_func(control_free);
  g_ptr_array_add(cs, control("tiny", 0, INFINITY, 3.4, 0.03, FALSE));
  g_ptr_array_add(cs, control("zero", 1, INFINITY, 1.2, 0.0, FALSE));
  g_ptr_array_add(cs, control("half", 2, 0.5, 2.0, 4.0, FALSE));
  g_ptr_array_add(cs, control("failed", -1, NAN, NAN, NAN, TRUE));
  g_ptr_array_add(cs, control("none", -1, NAN, NAN, NAN, FALSE));
  ad_results_tables_fill_controls(&t, cs, NULL);
  AD_CHECK_MSG(t.demand_names->len == 3, "%u controls charted", t.demand_names->len);
  AD_CHECK(gtk_tree_model_iter_n_children(GTK_TREE_MODEL(t.controls), NULL) == 5);
  if (t.demand_names->len == 3 && t.demand_values->len == 6) {
    const double *v = (const double *)(void *)t.demand_values->data;
    static const char *const names[3] = {"tiny", "zero", "half"};
    for (int i = 0; i < 3; i++)
      AD_CHECK_MSG(g_strcmp0(t.demand_names->pdata[i], names[i]) == 0, "%s",
                   (const char *)t.demand_names->pdata[i]);
    AD_CHECK(v[0] == 3.4 && v[2] == 1.2 && v[4] == 2.0);
    AD_CHECK_MSG(isnan(v[1]), "never produced (capacity 0.03 N·m) charted as %g N·m", v[1]);
    AD_CHECK_MSG(isnan(v[3]), "never produced (capacity 0) charted as %g N·m", v[3]);
    AD_CHECK_MSG(v[5] == 4.0, "the produced 4 N·m charted as %g", v[5]);
  }
  g_ptr_array_unref(cs);
  ad_results_tables_free(&t);
  g_object_unref(w);
}

int main(int argc, char **argv)
{
  if (!g_getenv("DISPLAY")) {
    printf("SKIP: no X display (run under xvfb-run)\n");
    return 77;
  }
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_demand_chart);
  return ad_test_finish();
}
