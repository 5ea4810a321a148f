/* ad-analysis.h — analyses of a trial (DESIGN §1 step 6) and their
 * results: time series (torques, angles, speeds…) and peak values. An
 * analysis is saved whole, with all its results, in one transaction, and
 * never edited afterwards: a new run is a new analysis.
 */
#ifndef AD_ANALYSIS_H
#define AD_ANALYSIS_H

#include "ad-db.h"

G_BEGIN_DECLS

typedef struct {
  gchar *name;       /* unique within the analysis, e.g. "T12y1" */
  gchar *unit;       /* SI unit of the samples, e.g. "N.m", "rad", "m/s" */
  double t0_s;       /* time of the first sample, s (trial time) */
  double rate_hz;    /* samples per second, > 0 */
  gsize n_samples;
  double *samples;   /* n_samples values in `unit`; NAN marks a gap */
} AdSeries;

typedef struct {
  gchar *name;       /* e.g. "peak elbow flexion torque" */
  gchar *unit;       /* e.g. "N.m" */
  double value;      /* in `unit`, finite */
  double at_s;       /* trial time of the peak, s; NAN when not a moment */
} AdPeak;

/* The 95 % band of one of the analysis' scalar results (issue 16): named
 * "max <series>", "min <series>" (a banded series' largest and smallest
 * value over the analysed frames) or "workspace volume"
 * (ad_analysis_record_add_bands names them). */
typedef struct {
  gchar *name;
  gchar *unit;       /* SI, e.g. "N.m", "m/s", "m3" */
  double value;      /* the nominal figure, finite */
  double lo, hi;     /* its band, finite, lo ≤ hi */
} AdBand;

typedef struct {
  gint64 id;             /* row id; 0 before ad_analysis_add() */
  gint64 trial_id;
  gchar *parameters;     /* "key=value" lines (cut-off, model, options…) */
  gchar *engine_version; /* version of the engine that computed it */
  gchar *created_at;     /* read-only, UTC */
  GPtrArray *series;     /* of AdSeries* (owned) */
  GArray *peaks;         /* of AdPeak (strings owned) */
  GArray *bands;         /* of AdBand (strings owned); empty without uncertainty (schema 11) */
} AdAnalysisRecord;

AdAnalysisRecord *ad_analysis_record_new(void);
void ad_analysis_record_free(AdAnalysisRecord *a); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdAnalysisRecord, ad_analysis_record_free)

/* Appends a series (name, unit and samples copied). */
void ad_analysis_record_add_series(AdAnalysisRecord *a, const char *name, const char *unit, double t0_s,
                            double rate_hz, const double *samples, gsize n_samples);
/* Appends a peak (strings copied). */
void ad_analysis_record_add_peak(AdAnalysisRecord *a, const char *name, const char *unit, double value,
                          double at_s);

/* Appends a scalar band (strings copied). */
void ad_analysis_record_add_band(AdAnalysisRecord *a, const char *name, const char *unit,
                                 double value, double lo, double hi);
/* The band named `name`, NULL when the record has none. */
const AdBand *ad_analysis_record_band(const AdAnalysisRecord *a, const char *name);
/* The band of series `series`' largest value (sign ≥ 0: "max <series>")
 * or smallest ("min <series>"), when the record holds it and its nominal
 * is `value` (within 1e-6 relative: the figure shown was read from the
 * same frames); NULL otherwise (an old store, no uncertainty, a series
 * without bands, another figure). */
const AdBand *ad_analysis_record_extreme_band(const AdAnalysisRecord *a, const char *series,
                                              int sign, double value);
/* The band of stored peak p: "peak <series>" (the largest |value|, so the
 * max when ≥ 0, the min otherwise; "peak hand speed": hand_speed's) and
 * "workspace volume", when its nominal is p's value; NULL otherwise. */
const AdBand *ad_analysis_record_peak_band(const AdAnalysisRecord *a, const AdPeak *p);

/* Validates (names unique and non-empty, rate > 0, finite peaks and
 * bands) and saves the analysis with every series, peak and band in one
 * transaction. */
gint64 ad_analysis_add(AdDb *db, AdAnalysisRecord *a, GError **error);

/* The analysis with all its series, peaks and bands. */
AdAnalysisRecord *ad_analysis_get(AdDb *db, gint64 id, GError **error);

/* Analyses of a trial, newest first, without their series and peaks
 * (series and peaks arrays empty): new array of AdAnalysisRecord*. */
GPtrArray *ad_analysis_list(AdDb *db, gint64 trial_id, GError **error);

G_END_DECLS

#endif
