/* ad-report-model.h — everything the printed report says, gathered from
 * the store in one go (issue 14): the patient, the session, the cameras
 * with their latest calibration, the trials chosen with their newest
 * analysis and the counts of how their markers were digitised, the same
 * kinds of trial in the patient's earlier sessions, and the reports
 * already written.
 *
 * Where it sits: ui/render (no GTK), between the store (db/) and the
 * report's sections (ad-report-sections.c). The model is plain data read
 * once; the pages are laid out from it without touching the store again,
 * so the preview, the print and the PDF are the same pages.
 */
#ifndef AD_REPORT_MODEL_H
#define AD_REPORT_MODEL_H

#include "armdyn-db.h"

G_BEGIN_DECLS

/* 3D RMS error bars of the control points (README, calibration verdicts). */
#define AD_REPORT_CALIB_GOOD_MM 2.0
#define AD_REPORT_CALIB_ACCEPTABLE_MM 5.0
/* Share of marker-frames that may be missing (gaps) before a trial is
 * flagged, and share of frames excluded or near-singular. */
#define AD_REPORT_GAP_SHARE_MAX 0.10
#define AD_REPORT_BAD_FRAME_SHARE_MAX 0.05

typedef enum {
  AD_REPORT_VERDICT_UNKNOWN = 0, /* no calibration, or no 3D error */
  AD_REPORT_VERDICT_GOOD,
  AD_REPORT_VERDICT_ACCEPTABLE,
  AD_REPORT_VERDICT_RECALIBRATE
} AdReportVerdict;

/* The verdict of a calibration's 3D RMS error (mm; NAN: unknown). */
AdReportVerdict ad_report_calibration_verdict(double error_3d_mm);

typedef struct {
  AdCamera *camera;           /* owned */
  AdCalibration *calibration; /* newest, owned; NULL when not calibrated */
} AdReportCamera;

/* How the marker-frames of one trial were obtained, over all cameras. */
typedef struct {
  gint64 expected;  /* frames × markers × cameras (0 when unknown) */
  gint64 manual;    /* clicked */
  gint64 tracked;   /* found by automatic tracking */
  gint64 predicted; /* predicted position accepted */
  gint64 occluded;  /* marked hidden */
  gint64 missing;   /* neither stored nor marked: gaps the analysis filled or left */
} AdReportPointCounts;

typedef struct {
  AdTrial *trial;              /* owned */
  AdAnalysisRecord *analysis;  /* newest analysis with its series and peaks, owned; NULL if none */
  AdReportPointCounts points;
  int n_markers;               /* markers of the trial's protocol (dynamic ones for a dynamic trial) */
  /* From the analysis (0 when there is none): */
  int frames;                  /* frames analysed or not (length of the series) */
  int excluded;                /* frames without a result (gaps, failed fits) */
  int near_singular;           /* frames flagged by eq. 30 */
  gchar *smoothing;            /* the smoothing chosen, in words (translated) */
  gchar *options;              /* the analysis options that change numbers, "key value, …" */
  gchar *settings;             /* those options in words, translated (ad-report-settings.c) */
  gchar *shoulder;             /* the shoulder model the numbers came from, a sentence
                                  (translated); NULL when the analysis does not say */
  GArray *exclusions;          /* of AdStoredExclusion: the analysis's excluded stretches and
                                  why (issue 10, schema v9); NULL without an analysis */
  guint number;                /* its place among the session's trials of its kind, from 1, in
                                  the order the window lists them (creation order) */
  gboolean only_of_kind;       /* the session's only trial of its kind */
  int static_frames;           /* static trial: the fewest frames any marker is seen in by two
                                  cameras or more (what the analysis averages); 0 when none is */
} AdReportTrial;

/* One earlier session's analysis of a trial of the same kind (label). */
typedef struct {
  gchar *session_date;        /* "YYYY-MM-DD" */
  gint64 session_id;
  gchar *trial_label;
  AdAnalysisRecord *analysis; /* owned, with its peaks */
} AdReportEarlier;

typedef struct {
  AdPatient *patient;     /* owned */
  AdSession *session;     /* owned */
  GPtrArray *cameras;     /* of AdReportCamera*, camera order */
  GPtrArray *statics;     /* of AdReportTrial*: the session's static trials */
  GPtrArray *trials;      /* of AdReportTrial*: the dynamic trials reported, each analysed */
  GPtrArray *earlier;     /* of AdReportEarlier*, oldest session first */
  guint earlier_unanalysed; /* earlier sessions' dynamic trials of a reported kind, not analysed */
  GPtrArray *reports;     /* of AdReport*: reports already written, newest first */
} AdReportModel;

/* Reads the session's report material from `db`. `trial_ids` (n_trial_ids
 * of them, may be 0) chooses the dynamic trials to report; with none, every
 * analysed dynamic trial of the session is reported.
 * Errors (AD_DB_ERROR domain, message for a person): the session or a
 * trial does not exist (NOT_FOUND), a trial belongs to another session or
 * is static, a chosen trial has no analysis, the session has no analysed
 * trial at all (INVALID: "Session 3 has no analysis yet…"). */
AdReportModel *ad_report_model_load(AdDb *db, gint64 session_id, const gint64 *trial_ids,
                                    gsize n_trial_ids, GError **error);
void ad_report_model_free(AdReportModel *m); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdReportModel, ad_report_model_free)

/* Issue 9: the warning, in words (new string), when r is a static trial
 * whose frames averaged (static_frames; the trial's frame count when none is
 * digitised) last less than AD_STATIC_MIN_S (analysis.h; its noise then turns
 * the arm's axes); NULL otherwise. name: the trial's name for the message.
 * Used by the report's measurement quality and the Results screen. */
gchar *ad_report_static_warning(const AdReportTrial *r, const char *name);

/* The warnings of the static trial's lab checks that `armdyn-cli analyse`
 * prints (lab_axes.h), from what the analysis stored
 * (lab-check-warnings in its parameters): the arm not hanging in the
 * static trial (its angle from up, more than AD_LAB_HANG_MAX_DEG), and the
 * medial directions contradicting the analysed side. Translated, in that
 * order, each starting "name: "; an empty array when there is none or a is
 * NULL. Used by the report's measurement quality and the Results screen. */
GPtrArray *ad_report_lab_warnings(const AdAnalysisRecord *a, const char *name);

/* The series `name` of an analysis, or NULL. */
const AdSeries *ad_report_find_series(const AdAnalysisRecord *a, const char *name);

/* The movement phases of an analysis' hand speed (core metrics.h, the
 * rule of the trial's metrics: above 5 % of the peak speed, at least
 * 0.02 m/s): up to cap (start, end) times, s; returns how many. The one
 * detection behind the phases of the Results screen's plots and of the
 * report's, and the report's "movement k of n" (ad-report-results-tables.c). */
gsize ad_report_phases(const AdAnalysisRecord *a, double *start_s, double *end_s, gsize cap);

/* The value of `key` in an analysis' parameters ("key=value" lines; ""
 * for a bare key), or NULL; g_free. */
gchar *ad_report_parameter(const char *parameters, const char *key);

/* The options an analysis was run with (its parameters) in words for
 * the reader, translated ("sex: female, right arm"); "" when none of
 * those that change the numbers was given; g_free (ad-report-settings.c). */
gchar *ad_report_settings_words(const char *parameters);

G_END_DECLS

#endif
