/* cli-real-trial.h — `analyse`'s options for real marker trials (issue 10):
 * --shoulder moving|fixed, --hand-load F.csv, --hand-mass KG,
 * --up/--forward ±x|±y|±z, --from S, --to S; and the summary lines and
 * warnings they lead to (moving_base.h, hand_load.h, lab_axes.h). */
#ifndef ARMDYN_CLI_REAL_TRIAL_H
#define ARMDYN_CLI_REAL_TRIAL_H

#include <json-glib/json-glib.h>
#include <stdio.h>

#include "armdyn/analysis.h"

typedef struct {
  const char *hand_load_path; /* --hand-load */
  AdHandLoad *hand_load;      /* read by ad_cli_real_trial_load */
} AdCliRealTrial;

/* Handles opt (with its value v) when it is one of the options above:
 * returns 1 and sets *ok (0 for an invalid value); 0 when opt is not one
 * of them. */
int ad_cli_real_trial_option(const char *opt, const char *v, AdAnalysisOptions *o,
                             AdCliRealTrial *rt, int *ok);

/* Reads --hand-load (if given) into rt and o->hand_series; 0 on success,
 * 1 after printing an error naming the file and line. */
int ad_cli_real_trial_load(const char *cmd, AdCliRealTrial *rt, AdAnalysisOptions *o);
void ad_cli_real_trial_clear(AdCliRealTrial *rt);

/* The summary lines (shoulder, lab axes, load) on out and the warnings on
 * stderr and, as "warning: …" lines, on out too. */
void ad_cli_real_trial_report(FILE *out, const char *cmd, const AdAnalysis *a,
                              const AdAnalysisOptions *o, const AdCliRealTrial *rt);

/* What S.json says about them (cli-summary.h keeps one). */
typedef struct {
  AdShoulderMode shoulder;  /* the model used */
  int marker_missing;       /* moving asked, the marker not followed */
  double excursion_m;       /* largest distance from the static centre */
  double peak_speed_m_s;    /* of the shoulder centre, valid frames */
  double arm_from_up_deg;   /* the static arm's axis from up */
  int arm_not_hanging, medial_wrong;
  size_t n_load_outside;    /* frames outside the hand-load file's span */
  double static_s;          /* the static trial's frames averaged, s */
  int static_short;         /* static_s < AD_STATIC_MIN_S */
} AdCliRealTrialInfo;

void ad_cli_real_trial_info(AdCliRealTrialInfo *out, const AdAnalysis *a);
/* Members "shoulder", "lab_checks" and "warnings" (codes: "arm_not_hanging",
 * "medial_contradicts_side", "load_outside_span", "static_trial_short") of the open JSON
 * object. */
void ad_cli_real_trial_json(JsonBuilder *b, const AdCliRealTrialInfo *r);

/* The usage lines of these options. */
const char *ad_cli_real_trial_usage(void);

#endif
