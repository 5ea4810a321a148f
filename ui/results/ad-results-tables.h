/* ad-results-tables.h — the Results screen's tables (ui/results): peak
 * values with % of norm, car controls (reachable, margin, demand against
 * capacity, limiting joint) and the peaks of a comparison across trials.
 * Part of the screen, not a widget of its own.
 */
#ifndef AD_RESULTS_TABLES_H
#define AD_RESULTS_TABLES_H

#include "ad-results-data.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

typedef struct {
  GtkListStore *peaks;
  GtkListStore *controls;
  GtkListStore *compare;
  GtkListStore *exclusions; /* issue 10: per excluded stretch, from/to, segment, cause */
  GtkWidget *peak_widget, *control_widget, *compare_widget;
  GtkStack *exclusion_stack; /* "none" | "table" */
  GtkWidget *exclusion_widget;
  GtkStack *control_stack; /* "none" | "table" */
  GtkLabel *control_none;   /* why there is no table */
  GtkLabel *control_other;  /* the controls for the arm not analysed, said once */
  GtkWidget *demand_chart;  /* drawing area: demand against capacity (ad_bar_chart_render) */
  GPtrArray *demand_names;  /* of char*: the controls charted */
  GArray *demand_values;    /* of double: (demand, produced) per control, N·m */
} AdResultsTables;

void ad_results_tables_init(AdResultsTables *t);
void ad_results_tables_free(AdResultsTables *t); /* the chart's data */
GtkWidget *ad_results_tables_peak_widget(AdResultsTables *t);
GtkWidget *ad_results_tables_control_widget(AdResultsTables *t);
GtkWidget *ad_results_tables_compare_widget(AdResultsTables *t);
GtkWidget *ad_results_tables_exclusion_widget(AdResultsTables *t);
/* The frames analysis r left out, per stretch (store, schema v9): from,
 * to, segment, the cause in words (db ad_stored_exclusion_describe); "every
 * frame analysed" when none. db NULL: cleared. */
void ad_results_tables_fill_exclusions(AdResultsTables *t, AdDb *db, const AdAnalysisRecord *r);
void ad_results_tables_clear(AdResultsTables *t);
/* The peak table of one analysis, with % of norm for a patient of sex
 * and age (years, < 0 unknown). */
void ad_results_tables_fill(AdResultsTables *t, const AdAnalysisRecord *r, AdSex sex,
                            int age_years);
/* The car-control table: controls (of AdReportControl*, ad-report-norms.h;
 * those for the arm not analysed are said in one line under it), or NULL
 * with `why` (translated) shown instead. */
void ad_results_tables_fill_controls(AdResultsTables *t, GPtrArray *controls, const char *why);
/* Peak of quantity q in each trial. */
void ad_results_tables_fill_compare(AdResultsTables *t, const AdArmQuantity *q,
                                    GPtrArray *trials);

G_END_DECLS

#endif
