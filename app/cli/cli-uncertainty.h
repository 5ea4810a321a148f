/* cli-uncertainty.h — `analyse --uncertainty N [--seed S] [--sources LIST]
 * [--marker-noise MM] [--uncertainty-method mc|linear]` (issue 16): the options, the run with what it
 * prints (noise levels, the sensitivity table), the `<name>_lo` and
 * `<name>_hi` columns of torques.csv and the "uncertainty" member of
 * --summary's JSON. The work itself is core's uncertainty.h.
 */
#ifndef ARMDYN_CLI_UNCERTAINTY_H
#define ARMDYN_CLI_UNCERTAINTY_H

#include "armdyn/uncertainty.h"

#include <json-glib/json-glib.h>
#include <stdio.h>

typedef struct {
  int n_samples;          /* --uncertainty N, 0 = none */
  guint64 seed;           /* --seed S, default 1 */
  const char *sources;    /* --sources LIST, NULL = all the input allows */
  double marker_noise_mm; /* --marker-noise MM, NaN = estimate from the data */
  AdUncMethod method;     /* --uncertainty-method mc|linear; default AD_UNC_METHOD_MC */
  int method_given;       /* 1 when --uncertainty-method was given */
} AdCliUncOptions;

void ad_cli_unc_options_init(AdCliUncOptions *u);

/* The options' lines of `analyse --help`. */
void ad_cli_unc_usage(FILE *f);

/* Handles option opt with value v when it is one of the five above:
 * returns 1 (and *ok 0 for a bad value), else 0. */
int ad_cli_unc_parse(const char *opt, const char *v, AdCliUncOptions *u, int *ok);

/* The core's options from the CLI's; `video` 1 for digitised trials (the
 * calibration source allowed and on by default, no --marker-noise).
 * Exit status: 0, or 2 (bad option printed). */
int ad_cli_unc_options(const char *cmd, const AdCliUncOptions *u, int video, AdUncOptions *uo);
/* Prints what the Monte Carlo used (noise levels) and the sensitivity table. */
void ad_cli_unc_print(const AdUncResult *r, const AdCliUncOptions *u);

/* Runs the Monte Carlo and prints what it used and the sensitivity table.
 * Exit status: 0, 1 (error printed), 2 (bad option printed). */
int ad_cli_unc_run(AdUncResult **out, const char *cmd, const AdCliUncOptions *u,
                   const AdAnalysis *a, const AdTrc *st, const AdTrc *dy,
                   const AdAnalysisOptions *o);

/* torques.csv: the header's band columns (after the last column) and one
 * row's cells, empty where the frame has no band. */
void ad_cli_unc_csv_header(FILE *f);
void ad_cli_unc_csv_row(FILE *f, const AdUncResult *u, size_t frame);

/* The "uncertainty" member of S.json. */
void ad_cli_unc_json(JsonBuilder *b, const AdUncResult *u, const AdCliUncOptions *opt);

#endif
