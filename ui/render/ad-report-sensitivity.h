/* ad-report-sensitivity.h — the sensitivity table of the uncertainty
 * bands (issue 16): which input's error dominates each result, read from
 * the "uncertainty-share-<series>" lines that the store keeps in an
 * analysis' parameters (ad_analysis_record_describe_bands). Used by the
 * report (ad-report-results.c) and the Results screen
 * (ui/results/ad-results-sensitivity.c). GTK-free.
 */
#ifndef AD_REPORT_SENSITIVITY_H
#define AD_REPORT_SENSITIVITY_H

#include "ad-analysis.h"
#include "ad-report-flow.h"

G_BEGIN_DECLS

/* The four sources in the stored order (markers, calibration, static
 * trial, anthropometry). */
#define AD_SENSITIVITY_N_SOURCES 4

/* The translated name of source s (0 … 3) for a table's heading. */
const char *ad_sensitivity_source_label(int s);

/* The series shown in the table (clinical moments, joint angles, hand
 * speed), *n of them: store names (static storage). */
const char *const *ad_sensitivity_series(size_t *n);

/* The shares of series `name` in a (each 0 … 1, NaN for a source not
 * propagated); FALSE when a holds no table for it. */
gboolean ad_sensitivity_get(const AdAnalysisRecord *a, const char *name,
                            double share[AD_SENSITIVITY_N_SOURCES]);

/* The index of the largest share, −1 when none is finite. */
int ad_sensitivity_dominant(const double share[AD_SENSITIVITY_N_SOURCES]);

/* The report's table (a heading, the table and a note); nothing when a
 * holds no sensitivity. */
void ad_report_sensitivity_table(AdFlow *f, const AdAnalysisRecord *a);

G_END_DECLS

#endif
