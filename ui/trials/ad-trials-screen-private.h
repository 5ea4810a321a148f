/* ad-trials-screen-private.h — what the trials screen's two files share
 * (ad-trials-screen.c: the screen, its loading and the checks;
 * ad-trials-row.c: a trial's row, its buttons and Relink…). Not an API. */
#ifndef AD_TRIALS_SCREEN_PRIVATE_H
#define AD_TRIALS_SCREEN_PRIVATE_H

#include "ad-trials-screen.h"

struct _AdTrialsScreen {
  GtkBox parent_instance;
  AdTrialKind kind;
  AdDb *db;
  gint64 session_id;
  GPtrArray *trials;  /* AdTrial* of this kind */
  GArray *checks;     /* AdVideoCheck per video, or NULL while checking */
  GCancellable *checking;
  GtkListBox *list;
  GtkStack *stack;    /* "list" or "empty" */
  GtkLabel *summary;
};

/* The row of trial t; *check_index is the index of its first video in
 * self->checks, advanced past its videos. */
GtkWidget *ad_trials_screen_row(AdTrialsScreen *self, const AdTrial *t, guint *check_index);

#endif
