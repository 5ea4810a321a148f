/* ad-trial-step.h — the Static trial and Dynamic trials steps as the
 * session page shows them: the trial list (ui/trials/ad-trials-screen.h:
 * videos, checks, Add Trial…) and, once a trial's Digitise… is pressed,
 * the Digitiser screen of that trial (ad-digitiser-screen.h) with a way
 * back to the list. An AdStepScreen: loads both, passes on their
 * "store-changed".
 */
#ifndef AD_TRIAL_STEP_H
#define AD_TRIAL_STEP_H

#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_TRIAL_STEP (ad_trial_step_get_type())
G_DECLARE_FINAL_TYPE(AdTrialStep, ad_trial_step, AD, TRIAL_STEP, GtkStack)

GtkWidget *ad_trial_step_new(AdTrialKind kind);
GtkWidget *ad_trial_step_new_static(void);  /* for the session page's steps table */
GtkWidget *ad_trial_step_new_dynamic(void);

/* The digitiser inside (tests). */
GtkWidget *ad_trial_step_get_digitiser(AdTrialStep *self);

G_END_DECLS

#endif
