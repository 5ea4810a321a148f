/* ad-report-sections.h — what the report says, section by section
 * (issue 14 §2–7), as blocks of the page flow (ad-report-flow.h).
 * Private to the report renderer (ui/render/ad-report-*.c).
 */
#ifndef AD_REPORT_SECTIONS_H
#define AD_REPORT_SECTIONS_H

#include "ad-report-flow.h"
#include "ad-report-model.h"

G_BEGIN_DECLS

/* Appends every section of the report of m. printed_iso: when it is
 * printed ("YYYY-MM-DDTHH:MM:SSZ"). */
void ad_report_sections_build(AdFlow *f, const AdReportModel *m, const char *printed_iso);

/* §3: results of one trial: angle ranges, plots, peak table
 * (ad-report-results.c). n: the trial's number in the report. */
void ad_report_results_trial(AdFlow *f, const AdReportModel *m, const AdReportTrial *t, guint n);
/* §3's tables (ad-report-results-tables.c): the joint angle ranges; the
 * peaks with % of norm, the reach figures and the torque components. */
void ad_report_angles_table(AdFlow *f, const AdReportTrial *t);
void ad_report_peaks_table(AdFlow *f, const AdReportModel *m, const AdReportTrial *t);
/* §4: the car controls (ad-report-controls.c). */
void ad_report_results_controls(AdFlow *f, const AdReportModel *m);

/* §5: the comparison with earlier sessions (ad-report-compare.c). */
void ad_report_comparison(AdFlow *f, const AdReportModel *m);

/* §6: the recommendations (may be NULL or blank) and the signature lines
 * of `technician` (may be NULL). */
void ad_report_recommendations(AdFlow *f, const char *recommendations, const char *technician);

/* A trial as the window shows it, by kind and place in the session, with
 * its name: "Dynamic trial 2: lift forward", "Static trial" (markup-escaped),
 * g_free. */
gchar *ad_report_trial_name(const AdReportTrial *r);

/* A table row of up to 8 cells given as arguments (NULL-terminated). */
void ad_report_row(AdFlowTable *t, const char *first, ...) G_GNUC_NULL_TERMINATED;

G_END_DECLS

#endif
