/* ad-results-screen-private.h — what the files of AdResultsScreen share
 * (not installed): ad-results-screen.c (loading, the trial shown, the
 * cursor) and ad-results-screen-build.c (its widgets).
 */
#ifndef AD_RESULTS_SCREEN_PRIVATE_H
#define AD_RESULTS_SCREEN_PRIVATE_H

#include "ad-results-screen.h"

#include "ad-results-compare.h"
#include "ad-results-data.h"
#include "ad-results-sensitivity.h"
#include "ad-results-tables.h"

enum { PLOT_ANGLES, PLOT_MOMENTS, PLOT_SPEED, PLOT_WORKSPACE, PLOT_THORAX, N_PLOTS };

struct _AdResultsScreen {
  GtkBox parent_instance;
  GtkStack *stack;          /* "empty" | "results" */
  GtkLabel *empty_text;     /* what to do next: digitise, or press Analyse */
  GtkStack *views;          /* "trial" | "compare" */
  GtkComboBoxText *trial_combo;
  AdPlotView *plot[N_PLOTS];
  AdResultsCompare compare;
  AdResultsTables tables;
  AdResultsSensitivity sensitivity;
  GtkLabel *static_warning;  /* issue 9: the session's static trial is short (hidden if not) */
  GtkLabel *lab_warning;     /* the shown analysis's lab checks: arm not hanging, medial
                               directions against the side (ad_report_lab_warnings; hidden
                               if none) */
  AdDb *db;                 /* transfer none, between load and unload */
  gint64 session_id;
  GPtrArray *trials;        /* of AdResultsTrial*: this session's */
  GPtrArray *patient_trials;/* of AdResultsTrial*: every session's, loaded on demand */
  GPtrArray *controls;      /* of AdReportControl*: the session's car controls, or NULL */
  gint64 trial_id;
  AdSex sex;                /* the patient's, for the norms */
  int age_years;            /* at the session, < 0 unknown */
  double cursor_t_s;
  gboolean filling;         /* the trial list is being refilled */
  char *signature;          /* ad_results_signature() at the last load */
};

/* Makes the screen's widgets (ad-results-screen-build.c). */
void ad_results_screen_build(AdResultsScreen *self);

/* The empty state says what is left: digitising, or only Analyse
 * (ad-results-screen-build.c). */
void ad_results_screen_update_empty_text(AdResultsScreen *self);

/* The trial list's and the comparison's choices changed (ad-results-screen.c). */
void ad_results_screen_on_trial_changed(GtkComboBox *combo, AdResultsScreen *self);
void ad_results_screen_on_compare_changed(GtkComboBox *combo, AdResultsScreen *self);

#endif /* AD_RESULTS_SCREEN_PRIVATE_H */
