/* ad-report-control-band.h — the band of a car control's demand /
 * capacity in the report (ad-report-control-band.c). Private to the
 * report renderer. */
#ifndef AD_REPORT_CONTROL_BAND_H
#define AD_REPORT_CONTROL_BAND_H

#include "ad-report-norms.h"

#include "armdyn/controls.h"

G_BEGIN_DECLS

/* Sets c->ratio_lo and c->ratio_hi (NAN: no band; ratio_hi INFINITY when
 * the capacity's lower end is under the counting floor) for control ctl,
 * evaluated as d with model and opt on m's trials; series is the stored
 * name of d's limiting moment. */
void ad_report_control_band(AdReportControl *c, const AdReportModel *m, const char *series,
                            const AdControlDemand *d, const AdModel *model, const AdControl *ctl,
                            const AdControlOptions *opt);

/* Whether the band holds 100 % while the ratio is finite: the verdict
 * then depends on the measurement's noise ("borderline"). */
gboolean ad_report_control_borderline(const AdReportControl *c);

/* "(30–40)": the band in % (NULL when there is none). */
gchar *ad_report_control_band_text(const AdReportControl *c);

G_END_DECLS

#endif
