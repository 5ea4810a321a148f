/* ad-results-compare.h — the Compare view of the Results screen
 * (ui/results): one quantity across the trials of the session, or across
 * the same trial in every session of the patient, with each one's peak.
 * Part of the screen (ad-results-screen.c), not a widget of its own.
 */
#ifndef AD_RESULTS_COMPARE_H
#define AD_RESULTS_COMPARE_H

#include "ad-results-data.h"
#include "ad-results-tables.h"

G_BEGIN_DECLS

typedef struct {
  GtkComboBoxText *quantity; /* ids "kind:index" (ad-arm-plots.h) */
  GtkComboBoxText *scope;    /* "session" | "patient" */
  AdPlotView *plot;
} AdResultsCompare;

/* The view around `plot` (the screen made it, its cursor bound):
 * quantity and scope choosers, the plot, the table of peaks. */
GtkWidget *ad_results_compare_build(AdResultsCompare *c, AdPlotView *plot,
                                    AdResultsTables *tables);
/* TRUE when the scope asks for every session of the patient. */
gboolean ad_results_compare_wants_patient(const AdResultsCompare *c);
/* Draws the chosen quantity for the trials the scope picks around
 * `current`: the session's, or those of the same kind among the
 * patient's (NULL while not loaded). */
void ad_results_compare_refresh(AdResultsCompare *c, AdResultsTables *tables,
                                const AdResultsTrial *current, GPtrArray *session_trials,
                                GPtrArray *patient_trials);

/* A mnemonic label before `w`, which takes the label's text as its
 * accessible name. */
GtkWidget *ad_results_labelled(const char *label, GtkWidget *w);

G_END_DECLS

#endif
