/* ad-results-sensitivity.h — the Results screen's sensitivity table
 * (issue 16): for each clinical moment, joint angle and the hand speed,
 * each input's share of its uncertainty and the dominant input (read
 * from the analysis, ui/render/ad-report-sensitivity.h). Part of the
 * screen, not a widget of its own.
 */
#ifndef AD_RESULTS_SENSITIVITY_H
#define AD_RESULTS_SENSITIVITY_H

#include "ad-analysis.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

typedef struct {
  GtkListStore *rows;
  GtkWidget *widget; /* heading and table, or heading and why there is none */
  GtkStack *stack;   /* "none" | "table" */
} AdResultsSensitivity;

void ad_results_sensitivity_init(AdResultsSensitivity *s);
/* The table of analysis r; the "none" text when r holds no sensitivity. */
void ad_results_sensitivity_fill(AdResultsSensitivity *s, const AdAnalysisRecord *r);

G_END_DECLS

#endif
