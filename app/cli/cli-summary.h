/* cli-summary.h — `analyse --summary S.json`: the metrics of an analysis
 * (core metrics.h, workspace.h, norms.h, controls.h) gathered once and
 * written as JSON with json-glib (cli-summary-json.c). The store keeps the
 * same figures through db ad_analysis_record_from_run (one copy of that
 * computation, shared with the window's Analyse).
 */
#ifndef ARMDYN_CLI_SUMMARY_H
#define ARMDYN_CLI_SUMMARY_H

#include "cli-real-trial.h"

#include "armdyn/analysis.h"
#include "armdyn/controls.h"
#include "armdyn/metrics.h"
#include "armdyn/norms.h"
#include "armdyn/uncertainty.h"
#include "armdyn/workspace.h"

#include <glib.h>

typedef struct {
  const char *controls_path; /* --controls FILE.csv, or NULL */
  const char *norms_dir;     /* --norms DIR, or NULL: the installed/source data/norms */
  AdSex sex;
  double age_years;          /* --age, NaN when not given */
  AdSide side;
} AdCliSummaryOptions;

typedef struct {
  AdTrialMetrics metrics;
  int have_workspace;          /* 0 when no valid hand position */
  AdWorkspaceMetrics workspace;
  double percent_of_norm[AD_N_MOMENTS]; /* of each moment's peak, NaN: no norm */
  AdNormValue norm[AD_N_MOMENTS];       /* the norm in the peak's direction */
  AdControlTable *controls;    /* NULL without --controls */
  AdControlDemand *demand;     /* controls->n entries */
  AdVec3 shoulder_lab;         /* m, lab frame: the workspace's origin */
  char norms_dir[4096];
  AdCliSummaryOptions opt;
  const AdAnalysis *analysis;  /* the analysis summarised (its exclusions go to S.json) */
  AdCliRealTrialInfo real;     /* issue 10: shoulder model and path, lab checks, warnings */
  const AdUncResult *unc;      /* --uncertainty: the bands (cli-uncertainty.h), or NULL */
  const void *unc_opt;         /* its AdCliUncOptions */
} AdCliSummary;

/* Computes everything for analysis a. Returns the exit status (0, or 1
 * after printing "armdyn-cli <cmd>: <file>: <reason>"). */
int ad_cli_summary_compute(AdCliSummary *s, const char *cmd, const AdAnalysis *a,
                           const AdCliSummaryOptions *opt);
void ad_cli_summary_clear(AdCliSummary *s);

/* The band of control i's demand / capacity (core ad_control_band, the
 * run's seed): 1 when computed, 0 without --uncertainty, −1 on an error
 * (err says why). */
int ad_cli_summary_control_band(AdControlBand *out, const AdCliSummary *s, size_t i,
                                AdError *err);

/* Writes S.json. Exit status as above. */
int ad_cli_summary_write_json(const AdCliSummary *s, const char *cmd, const char *path);

#endif
