/* ad-report-norms.h — the report's use of the core metrics (norms.h,
 * workspace.h, controls.h): % of norm of a stored peak, and the car
 * controls evaluated for the reported trials. Private to the report
 * renderer (ad-plot.h's planes are AD_WS_PLANE_*, core workspace.h's
 * AD_PLANE_*: both headers can be included together).
 *
 * Data files: the folder named by ARMDYN_DATA_DIR, else the installed
 * data folder, else the source tree's data/ (a build that is not
 * installed): norms/isometric.csv, norms/factors.csv,
 * controls/compact-car.csv.
 */
#ifndef AD_REPORT_NORMS_H
#define AD_REPORT_NORMS_H

#include "ad-report-model.h"

G_BEGIN_DECLS

typedef struct {
  gboolean found;      /* a norm applies */
  double percent;      /* 100 |peak| / norm, % (NAN when not found) */
  double mean_Nm;      /* the norm, N·m, for the patient's sex and age */
  double sd_Nm;        /* its spread, N·m; NAN when the source gives none */
  gchar source[600];   /* the norm's source (found) */
  const char *reason;  /* why there is none (not found), translated, static */
  gboolean below_floor; /* found, but |peak| is under core's counting floor (controls.h's
                           min_demand_Nm, 0.05 N·m): percent is NAN, say
                           ad_report_floor_text() instead */
} AdReportNorm;

/* The norm of the stored peak `peak_name` ("peak elbow_flexion_moment",
 * "peak T10y1"…) of signed value `value` (N·m) for a patient of `sex`
 * and `age_years` (< 0 unknown). */
void ad_report_norm_for_peak(AdReportNorm *out, const char *peak_name, double value, AdSex sex,
                             int age_years);

/* What is said instead of a % of norm for a peak below the floor
 * (AdReportNorm.below_floor): translated, static; the window's peak
 * table and the report's print it. */
const char *ad_report_floor_text(void);

/* The normative band of a moment whose trial peak is `peak` (N·m, signed)
 * and whose norm is n (ad_report_norm_for_peak of that peak): mean ± SD
 * in the direction of the peak, or the mean ± 1.5 % when the source gives
 * no SD (*has_sd FALSE; may be NULL). FALSE, no band, when there is no
 * norm or the peak is under core's counting floor (controls.h's
 * min_demand_Nm, 0.05 N·m): the sign of a noise-level peak says nothing
 * of the direction. The window's moments plot and the report's draw it. */
gboolean ad_report_norm_band(const AdReportNorm *n, double peak, double *lo, double *hi,
                             gboolean *has_sd);

/* The legend of a moment's normative band on a plot, `label` the moment
 * ("norm: Shoulder abduction"): one wording whether the source gives an SD
 * or a mean alone (the peak table says which). Newly allocated. */
gchar *ad_report_norm_legend(const char *label);

#define AD_REPORT_N_MOMENTS 7

typedef struct {
  gchar *label;          /* the control's name for people (as in the library) */
  gboolean reachable;
  gboolean in_arm_range; /* the arm's joint ranges could reach it (controls.h) */
  double target_cm[3];   /* cm, from the shoulder, lab axes (the workspace views' frame) */
  double margin_mm;      /* > 0 inside the workspace, < 0 outside; NAN without a hull */
  int limiting;          /* AD_MOM_* of the largest demand/capacity, -1 for none */
  double ratio;          /* that demand / capacity (INFINITY: never produced), NAN none */
  double ratio_lo, ratio_hi; /* its 95 % band (issue 16; ad-report-control-band.c): NAN
                                when the trials hold no band, ratio_hi INFINITY unbounded */
  double demand_Nm;      /* |demand| of the limiting moment, N·m */
  double capacity_Nm;    /* what the patient produced in that direction, N·m */
  gboolean failed;       /* the posture could not be found: no demand */
  gboolean other_arm;    /* for the hand of the arm NOT analysed (the library's "arm"):
                            not measured, nothing else is set */
  gboolean left;         /* with other_arm: that arm is the left (else the right) */
} AdReportControl;

/* The car controls of the library evaluated for the model and trials of
 * m: a new array of AdReportControl* (g_ptr_array_unref), or NULL with
 * `why` (translated, static) when they cannot be: no analysis holds its
 * subject model, or the library is missing. `library` receives the file
 * used (g_free). */
GPtrArray *ad_report_controls_evaluate(const AdReportModel *m, gchar **library, const char **why);

/* The controls of `controls` for the arm not analysed (other_arm), said
 * once as the report and the Results screen say it ("4 controls are for
 * the left hand: the left arm was not measured…"; translated, g_free), or
 * NULL when there is none. */
gchar *ad_report_controls_other_arm(GPtrArray *controls);

/* The shoulder centre of an analysis' subject model in the lab frame, m
 * (mirrored back for a left arm); FALSE when the analysis does not hold
 * its model. */
gboolean ad_report_shoulder_lab(const AdAnalysisRecord *a, double xyz[3]);

/* `text` (a car control's label, a norm's source: the shipped data files'
 * English) in the report's language where the catalogue has it, else as
 * written, without the files' citations of the project's REFERENCE
 * document; g_free (ad-report-data-texts.c). */
gchar *ad_report_data_text(const char *text);

/* The translated name of clinical moment k (AD_MOM_* order). */
const char *ad_report_moment_label(int k);

G_END_DECLS

#endif
