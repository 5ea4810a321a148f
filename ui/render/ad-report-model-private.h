/* ad-report-model-private.h — what ad-report-model.c (gathering the
 * report's material) and ad-report-quality.c (the counts and words about
 * the measurement quality) share. Never included outside these two. */
#ifndef AD_REPORT_MODEL_PRIVATE_H
#define AD_REPORT_MODEL_PRIVATE_H

#include "ad-report-model.h"

G_BEGIN_DECLS

/* The smoothing in words and the options that change the numbers, from
 * the options the analysis was run with (cli-db-store.c keeps them). */
void ad_report_describe_options(AdReportTrial *t);
/* Frames without a result and frames flagged near-singular, from the
 * analysis' series (excluded frames are NAN in every torque). */
void ad_report_count_frames(AdReportTrial *t);
/* The trial's points by source over the cameras, the markers expected and
 * missing, and a static trial's fewest frames seen by two views. */
gboolean ad_report_count_points(AdDb *db, AdReportTrial *t, const GPtrArray *cameras,
                                GError **error);

G_END_DECLS

#endif
