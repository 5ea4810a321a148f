/* ad-analysis-exclusions.h — what the application keeps of an analysis
 * of a real trial beyond its series (issue 10, schema v9): per stretch of
 * frames left out, why (core exclusions.h), with the words the Results
 * screen and the report show; and the thorax-relative shoulder angles as
 * series with their peaks.
 *
 * Where it sits: ad_trial_analyse (ad-trial-analyse.c) stores them with
 * the analysis, in its transaction; ui/results and the report read them. */
#ifndef AD_ANALYSIS_EXCLUSIONS_H
#define AD_ANALYSIS_EXCLUSIONS_H

#include "ad-analysis.h"

#include "armdyn/analysis.h"

G_BEGIN_DECLS

typedef struct {
  gint64 first_frame, last_frame; /* frames of the analysis, inclusive */
  double t_first_s, t_last_s;     /* their trial times, s */
  gchar *cause;                   /* core token: "gap", "collinear", "fit_residual",
                                     "short_run", "model_fit", "dynamics" */
  gchar *segment;                 /* "arm", "forearm", "hand" or NULL */
  gchar *missing_markers;         /* gap: the marker labels, space-separated, or NULL */
  int min_seen, n_markers;        /* gap: fewest seen, the segment's markers (−1: none) */
  double value_m;                 /* fit_residual: RMS, model_fit: shoulder distance, m; NAN */
} AdStoredExclusion;

/* The stretches of a run: a new array of AdStoredExclusion (cleared
 * with their strings when freed). */
GArray *ad_analysis_exclusions_from_run(const AdAnalysis *a);
/* Saves them for analysis_id (one transaction, or the caller's). */
gboolean ad_analysis_exclusions_add(AdDb *db, gint64 analysis_id, const GArray *ex,
                                    GError **error);
/* The stored stretches of an analysis in frame order (empty for an
 * analysis without any, or of a store before v9). NULL with error. */
GArray *ad_analysis_exclusions_get(AdDb *db, gint64 analysis_id, GError **error);

/* The stretch's cause in words for people, translated: "forearm: FA2
 * missing (3 of 4 markers seen) for longer than a gap is filled". */
gchar *ad_stored_exclusion_describe(const AdStoredExclusion *e);
/* "upper arm", "forearm", "hand" translated, or "—" for none. */
const char *ad_stored_exclusion_segment_label(const AdStoredExclusion *e);

/* Adds the thorax-relative shoulder angles of a run with a thorax
 * (a->thorax_angle): series shoulder_flexion_thorax,
 * shoulder_abduction_thorax, shoulder_rotation_thorax (rad, NaN where
 * not valid) and their peaks "peak shoulder_flexion_thorax"…; nothing
 * without a thorax. */
void ad_analysis_record_add_thorax(AdAnalysisRecord *r, const AdAnalysis *a);

G_END_DECLS

#endif
