/* ad-results-data.h — what the Results screen shows, read from the store
 * (ui/results): the trials that have a stored analysis (the newest one of
 * each), for one session or for every session of the patient, and the
 * plots and peak values made of their series. No widget here: the screen
 * (ad-results-screen.c) only lays these out.
 */
#ifndef AD_RESULTS_DATA_H
#define AD_RESULTS_DATA_H

#include "ad-arm-plots.h"
#include "ad-plot-view.h"
#include "armdyn-db.h"

G_BEGIN_DECLS

typedef struct {
  gint64 trial_id;
  gint64 session_id;
  char *session_date;     /* ISO "YYYY-MM-DD" */
  char *label;            /* the trial's label, or "Trial N" (translated) */
  char *kind_key;         /* the label without trailing digits, folded: same kind */
  AdAnalysisRecord *rec;  /* the newest analysis, with its series and peaks */
} AdResultsTrial;

void ad_results_trial_free(AdResultsTrial *t);

/* Dynamic trials of session_id (or of every session of the patient when
 * whole_patient) with an analysis, in session date then creation order:
 * new array of AdResultsTrial* (owned). */
GPtrArray *ad_results_load(AdDb *db, gint64 session_id, gboolean whole_patient,
                           GError **error);

/* What the screen shows of a session, in a word: each dynamic trial with
 * its newest analysis id. Equal strings, nothing new to show; NULL when
 * the store cannot be read. g_free. */
char *ad_results_signature(AdDb *db, gint64 session_id);

/* The series called `name`, or NULL. */
const AdSeries *ad_results_series(const AdAnalysisRecord *r, const char *name);

/* Fills a plot view with plot k of one analysis (display units). For
 * moments, falls back to the torque components when the store has no
 * clinical moments. A series "<name>" stored with "<name>_lo" and
 * "<name>_hi" (the uncertainty band, same unit and length) is drawn with
 * that band shaded. Returns the kind actually drawn. */
AdArmPlotKind ad_results_fill_plot(AdPlotView *v, AdArmPlotKind k, const AdAnalysisRecord *r);

/* The normative bands of the moments plot v (filled by
 * ad_results_fill_plot with AD_ARM_PLOT_MOMENTS) for a patient of sex and
 * age (years, < 0 unknown): per moment with a norm, mean ± SD (norms.h,
 * scaled for sex and age) in the direction of its peak, in the moment's
 * colour and hidden with it, as a bar in its own lane right of the plot
 * (AdPlotRange.norm); a norm published without SD as its mean (a band
 * ±1.5 % of it, labelled "norm (mean)"). No norm, or a peak under core's
 * counting floor (ad_report_norm_band), no band. */
void ad_results_add_norm_bands(AdPlotView *v, const AdAnalysisRecord *r, AdSex sex,
                               int age_years);

/* The session's car controls (AdReportControl*, ad-report-norms.h) on
 * the workspace view v of analysis r, with their verdict: ● reachable,
 * ○ not reached in the trials, ✕ out of reach (as the report and the
 * control table say). Nothing when r's view is not from the shoulder. */
void ad_results_add_controls(AdPlotView *v, const AdAnalysisRecord *r, GPtrArray *controls);

/* One quantity of several trials, one series per trial, labelled
 * "date · trial"; `q` from ad_arm_plot_quantities(). */
void ad_results_fill_compare(AdPlotView *v, AdArmPlotKind k, const AdArmQuantity *q,
                             GPtrArray *trials);

/* A row of the peak table: the largest |value| of a quantity. */
typedef struct {
  const char *series; /* stored series name, static */
  char *quantity;   /* translated label */
  double value;     /* display unit */
  double at_s;      /* s */
  const char *unit; /* display unit symbol, static */
  double lo, hi;    /* its 95 % band, display unit; NaN when not stored (issue 16) */
  double percent_of_norm; /* NaN when no norm */
  char *norm_source;      /* NULL when no norm */
} AdResultsPeak;

void ad_results_peak_clear(AdResultsPeak *p);
/* Peaks of the clinical moments (or torques) and of the hand speed:
 * new GArray of AdResultsPeak (clear func set). */
GArray *ad_results_peaks(const AdAnalysisRecord *r);
/* Peak |value| of series `name` scaled by `scale`; FALSE without a
 * finite sample. */
gboolean ad_results_series_peak(const AdAnalysisRecord *r, const char *name, double scale,
                                double *value, double *at_s);

G_END_DECLS

#endif
