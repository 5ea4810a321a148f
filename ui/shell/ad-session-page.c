/* ad-session-page.c — the session workspace: steps sidebar and step pages.
 *
 * The frame that the calibration, digitising, analysis and report screens
 * plug into. A step's state comes from what the store holds for the
 * session (ad-session-state.c).
 */
#include "config.h"

#include "ad-session-page.h"

#include "ad-calibration-screen.h"
#include "ad-cursor-link.h"
#include "ad-digitiser-screen.h"
#include "ad-format.h"
#include "ad-results-screen.h"
#include "ad-report-screen.h"
#include "ad-session-state.h"
#include "ad-step-screen.h"
#include "ad-trial-step.h"
#include "ad-trials-screen.h"

#include <glib/gi18n.h>

typedef struct {
  const char *id;        /* stack child name */
  const char *name;      /* N_() */
  const char *icon;      /* symbolic icon of the step */
  const char *holds;     /* N_(): what the page will hold */
  const char *todo_reason; /* N_(): why it is to do at the start */
  /* The step's screen (an AdStepScreen), or NULL for a page that says
   * what the screen will hold. */
  GtkWidget *(*screen_new)(void);
} StepInfo;

static const StepInfo steps[AD_N_STEPS] = {
    [AD_STEP_CALIBRATION] = {"calibration", N_("Calibration"), "camera-photo-symbolic",
                             N_("One card per camera: choose a frame of the calibration cube, "
                                "click its control points in the order shown, and read the "
                                "residual of every point in pixels and the 3D error of the "
                                "control points in millimetres, with a verdict: good up to "
                                "2 mm, acceptable up to 5 mm, otherwise recalibrate."),
                             N_("No camera calibrated yet"), ad_calibration_screen_new},
    [AD_STEP_STATIC_TRIAL] = {"static", N_("Static trial"), "find-location-symbolic",
                              N_("The patient at rest with every marker on: the joint centres, "
                                 "the joint axes and the valgus angle of this patient, and the "
                                 "segment masses and inertias scaled to the measured segment "
                                 "lengths from body mass, height and sex."),
                              N_("Waits for the calibration"), ad_trial_step_new_static},
    [AD_STEP_DYNAMIC_TRIALS] = {"dynamic", N_("Dynamic trials"), "camera-video-symbolic",
                                N_("The two videos of each movement, synchronised by a frame "
                                   "offset, and the nine dynamic markers digitised in both "
                                   "views: by hand with the predicted position and the "
                                   "epipolar line, or tracked automatically and corrected."),
                                N_("No trial recorded yet"), ad_trial_step_new_dynamic},
    [AD_STEP_ANALYSIS] = {"analysis", N_("Analysis"), "applications-science-symbolic",
                          N_("3D reconstruction, smoothing, segment poses and inverse dynamics "
                             "of every trial, then the plots of joint angles, torques, hand "
                             "speed and workspace, with the peak values and the percentage "
                             "of normative strength."),
                          N_("Needs a static and a dynamic trial"), ad_results_screen_new},
    [AD_STEP_REPORT] = {"report", N_("Report"), "x-office-document-symbolic",
                        N_("A preview of the printed report for the patient file and for the "
                           "choice of driving aids, your recommendations, Print… and "
                           "Export PDF…."),
                        N_("Needs an analysis"), ad_report_screen_new},
};

typedef struct {
  GtkListBoxRow *row;
  GtkImage *state_icon;
  GtkLabel *reason_label;
  GtkWidget *page; /* the child of the stack */
  AdStepState state;
} Step;

struct _AdSessionPage {
  GtkBox parent_instance;
  GtkListBox *step_list;
  GtkStack *step_stack;
  Step step[AD_N_STEPS];
  AdSession *session; /* owned */
  AdPatient *patient; /* owned */
  AdDb *db;           /* transfer none: the window's store while a session is shown */
};

G_DEFINE_FINAL_TYPE(AdSessionPage, ad_session_page, GTK_TYPE_BOX)

enum { SIG_STATES_CHANGED, N_SIGNALS };
static guint signals[N_SIGNALS];

const char *ad_session_step_name(AdSessionStep step)
{
  g_return_val_if_fail(step < AD_N_STEPS, "");
  return _(steps[step].name);
}

static const char *state_icon_name(AdStepState state)
{
  switch (state) {
  case AD_STEP_STATE_DONE:
    return "emblem-ok-symbolic";
  case AD_STEP_STATE_ATTENTION:
    return "dialog-warning-symbolic";
  case AD_STEP_STATE_TODO:
  default:
    return "radio-symbolic";
  }
}

static const char *state_name(AdStepState state)
{
  switch (state) {
  case AD_STEP_STATE_DONE:
    return _("Done");
  case AD_STEP_STATE_ATTENTION:
    return _("Needs attention");
  case AD_STEP_STATE_TODO:
  default:
    return _("To do");
  }
}

static GtkWidget *make_row(AdSessionPage *self, AdSessionStep i)
{
  Step *s = &self->step[i];
  GtkWidget *row = gtk_list_box_row_new();
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  gtk_style_context_add_class(gtk_widget_get_style_context(box), "ad-step-row");
  GtkWidget *icon = gtk_image_new_from_icon_name(steps[i].icon, GTK_ICON_SIZE_LARGE_TOOLBAR);
  GtkWidget *text = gtk_box_new(GTK_ORIENTATION_VERTICAL, 2);
  gtk_widget_set_hexpand(text, TRUE);
  GtkWidget *name = gtk_label_new(_(steps[i].name));
  gtk_label_set_xalign(GTK_LABEL(name), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(name), "ad-heading");
  GtkWidget *reason = gtk_label_new(NULL);
  gtk_label_set_xalign(GTK_LABEL(reason), 0.0);
  /* Room for the usual reasons in Italian too; longer ones wrap to a
   * second line (Italian's "Richiede una prova statica e una dinamica"
   * was cut to "…dinam…"), then end in "…" with the whole in the tooltip. */
  gtk_label_set_line_wrap(GTK_LABEL(reason), TRUE);
  gtk_label_set_lines(GTK_LABEL(reason), 2);
  gtk_label_set_ellipsize(GTK_LABEL(reason), PANGO_ELLIPSIZE_END);
  gtk_label_set_width_chars(GTK_LABEL(reason), 34);
  gtk_label_set_max_width_chars(GTK_LABEL(reason), 34);
  GtkStyleContext *ctx = gtk_widget_get_style_context(reason);
  gtk_style_context_add_class(ctx, "dim-label");
  gtk_style_context_add_class(ctx, "ad-caption");
  GtkWidget *state = gtk_image_new();
  gtk_box_pack_start(GTK_BOX(text), name, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(text), reason, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), icon, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), text, TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(box), state, FALSE, FALSE, 0);
  gtk_container_add(GTK_CONTAINER(row), box);
  gtk_widget_show_all(row);
  s->row = GTK_LIST_BOX_ROW(row);
  s->state_icon = GTK_IMAGE(state);
  s->reason_label = GTK_LABEL(reason);
  return row;
}

static GtkWidget *make_placeholder(AdSessionStep i)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 12);
  gtk_style_context_add_class(gtk_widget_get_style_context(box), "ad-step-page");
  gtk_widget_set_valign(box, GTK_ALIGN_CENTER);
  gtk_widget_set_halign(box, GTK_ALIGN_CENTER);
  GtkWidget *icon = gtk_image_new_from_icon_name(steps[i].icon, GTK_ICON_SIZE_DIALOG);
  gtk_image_set_pixel_size(GTK_IMAGE(icon), 96);
  gtk_style_context_add_class(gtk_widget_get_style_context(icon), "dim-label");
  GtkWidget *title = gtk_label_new(_(steps[i].name));
  gtk_style_context_add_class(gtk_widget_get_style_context(title), "ad-title");
  GtkWidget *holds = gtk_label_new(_(steps[i].holds));
  gtk_label_set_line_wrap(GTK_LABEL(holds), TRUE);
  gtk_label_set_max_width_chars(GTK_LABEL(holds), 60);
  gtk_label_set_justify(GTK_LABEL(holds), GTK_JUSTIFY_CENTER);
  GtkWidget *coming = gtk_label_new(_("This screen comes with a later version of ArmDyn."));
  gtk_style_context_add_class(gtk_widget_get_style_context(coming), "dim-label");
  gtk_box_pack_start(GTK_BOX(box), icon, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), title, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), holds, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), coming, FALSE, FALSE, 12);
  gtk_widget_show_all(box);
  return box;
}

void ad_session_page_set_step_state(AdSessionPage *self, AdSessionStep step, AdStepState state,
                                    const char *reason)
{
  g_return_if_fail(AD_IS_SESSION_PAGE(self));
  g_return_if_fail(step < AD_N_STEPS);
  Step *s = &self->step[step];
  s->state = state;
  gtk_image_set_from_icon_name(s->state_icon, state_icon_name(state), GTK_ICON_SIZE_BUTTON);
  gtk_widget_set_tooltip_text(GTK_WIDGET(s->state_icon), state_name(state));
  gtk_label_set_text(s->reason_label, reason ? reason : state_name(state));
  gtk_widget_set_tooltip_text(GTK_WIDGET(s->reason_label), reason);
  /* Translators: accessible name of a workflow step: step, state, reason. */
  g_autofree char *acc = g_strdup_printf(_("%s: %s. %s"), _(steps[step].name), state_name(state),
                                         reason ? reason : "");
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(s->row)), acc);
}

AdStepState ad_session_page_get_step_state(AdSessionPage *self, AdSessionStep step)
{
  g_return_val_if_fail(AD_IS_SESSION_PAGE(self) && step < AD_N_STEPS, AD_STEP_STATE_TODO);
  return self->step[step].state;
}

void ad_session_page_set_step_widget(AdSessionPage *self, AdSessionStep step, GtkWidget *widget)
{
  g_return_if_fail(AD_IS_SESSION_PAGE(self));
  g_return_if_fail(step < AD_N_STEPS && GTK_IS_WIDGET(widget));
  gboolean current = gtk_stack_get_visible_child(self->step_stack) == self->step[step].page;
  gtk_widget_destroy(self->step[step].page);
  gtk_stack_add_named(self->step_stack, widget, steps[step].id);
  self->step[step].page = widget;
  gtk_widget_show(widget);
  if (current)
    gtk_stack_set_visible_child(self->step_stack, widget);
}

void ad_session_page_show_step(AdSessionPage *self, AdSessionStep step)
{
  g_return_if_fail(AD_IS_SESSION_PAGE(self) && step < AD_N_STEPS);
  gtk_list_box_select_row(self->step_list, self->step[step].row);
  gtk_stack_set_visible_child(self->step_stack, self->step[step].page);
}

AdSessionStep ad_session_page_get_current_step(AdSessionPage *self)
{
  g_return_val_if_fail(AD_IS_SESSION_PAGE(self), AD_STEP_CALIBRATION);
  GtkWidget *visible = gtk_stack_get_visible_child(self->step_stack);
  for (int i = 0; i < AD_N_STEPS; i++)
    if (self->step[i].page == visible)
      return (AdSessionStep)i;
  return AD_STEP_CALIBRATION;
}

GtkWidget *ad_session_page_get_step_widget(AdSessionPage *self, AdSessionStep step)
{
  g_return_val_if_fail(AD_IS_SESSION_PAGE(self) && step < AD_N_STEPS, NULL);
  return self->step[step].page;
}

static void on_step_selected(AdSessionPage *self, GtkListBoxRow *row, GtkListBox *box)
{
  if (!row)
    return;
  for (int i = 0; i < AD_N_STEPS; i++)
    if (self->step[i].row == row)
      gtk_stack_set_visible_child(self->step_stack, self->step[i].page);
  g_signal_emit_by_name(self, "step-shown");
}

static void unload_screens(AdSessionPage *self)
{
  for (int i = 0; i < AD_N_STEPS; i++)
    if (AD_IS_STEP_SCREEN(self->step[i].page))
      ad_step_screen_unload(AD_STEP_SCREEN(self->step[i].page));
  self->db = NULL;
}

void ad_session_page_unload(AdSessionPage *self)
{
  g_return_if_fail(AD_IS_SESSION_PAGE(self));
  unload_screens(self);
}

/* Shows each step's state and reason read from the store, and frees them. */
static void show_states(AdSessionPage *self, AdStepStatus status[AD_N_STEPS])
{
  for (int i = 0; i < AD_N_STEPS; i++)
    ad_session_page_set_step_state(self, (AdSessionStep)i, status[i].state, status[i].reason);
  ad_step_status_clear(status);
}

gboolean ad_session_page_refresh_states(AdSessionPage *self, GError **error)
{
  g_return_val_if_fail(AD_IS_SESSION_PAGE(self), FALSE);
  if (!self->db || !self->session)
    return TRUE;
  AdStepStatus status[AD_N_STEPS] = {{AD_STEP_STATE_TODO, NULL}};
  if (!ad_session_state_compute(self->db, self->session->id, status, error))
    return FALSE;
  show_states(self, status);
  /* An analysis may have been added: the Results screen shows it. */
  if (AD_IS_RESULTS_SCREEN(self->step[AD_STEP_ANALYSIS].page))
    ad_results_screen_refresh(AD_RESULTS_SCREEN(self->step[AD_STEP_ANALYSIS].page));
  g_signal_emit(self, signals[SIG_STATES_CHANGED], 0);
  return TRUE;
}

static void on_store_changed(AdSessionPage *self, AdStepScreen *screen)
{
  g_autoptr(GError) error = NULL;
  if (!ad_session_page_refresh_states(self, &error))
    g_warning("cannot read the session's steps again: %s", error->message);
}

gboolean ad_session_page_load(AdSessionPage *self, AdDb *db, gint64 id, GError **error)
{
  g_return_val_if_fail(AD_IS_SESSION_PAGE(self), FALSE);
  AdSession *s = ad_session_get(db, id, error);
  if (!s)
    return FALSE;
  AdPatient *p = ad_patient_get(db, s->patient_id, error);
  if (!p) {
    ad_session_free(s);
    return FALSE;
  }
  AdStepStatus status[AD_N_STEPS] = {{AD_STEP_STATE_TODO, NULL}};
  if (!ad_session_state_compute(db, id, status, error)) {
    ad_session_free(s);
    ad_patient_free(p);
    return FALSE;
  }
  ad_session_free(self->session);
  ad_patient_free(self->patient);
  self->session = s;
  self->patient = p;
  show_states(self, status);
  unload_screens(self);
  self->db = db;
  for (int i = 0; i < AD_N_STEPS; i++)
    if (AD_IS_STEP_SCREEN(self->step[i].page) &&
        !ad_step_screen_load(AD_STEP_SCREEN(self->step[i].page), db, id, error))
      return FALSE;
  int first = 0;
  /* The first step that is not done is what to do next. */
  while (first < AD_N_STEPS - 1 && self->step[first].state == AD_STEP_STATE_DONE)
    first++;
  ad_session_page_show_step(self, (AdSessionStep)first);
  g_signal_emit(self, signals[SIG_STATES_CHANGED], 0);
  return TRUE;
}

const AdSession *ad_session_page_get_session(AdSessionPage *self)
{
  g_return_val_if_fail(AD_IS_SESSION_PAGE(self), NULL);
  return self->session;
}

const AdPatient *ad_session_page_get_patient(AdSessionPage *self)
{
  g_return_val_if_fail(AD_IS_SESSION_PAGE(self), NULL);
  return self->patient;
}

static void ad_session_page_dispose(GObject *object)
{
  unload_screens(AD_SESSION_PAGE(object));
  G_OBJECT_CLASS(ad_session_page_parent_class)->dispose(object);
}

static void ad_session_page_finalize(GObject *object)
{
  AdSessionPage *self = AD_SESSION_PAGE(object);
  ad_session_free(self->session);
  ad_patient_free(self->patient);
  G_OBJECT_CLASS(ad_session_page_parent_class)->finalize(object);
}

static void ad_session_page_class_init(AdSessionPageClass *klass)
{
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  G_OBJECT_CLASS(klass)->dispose = ad_session_page_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_session_page_finalize;
  /* Another step is shown (the header bar's primary action follows it). */
  g_signal_new("step-shown", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL,
               G_TYPE_NONE, 0);
  gtk_widget_class_set_template_from_resource(wc, APP_RESOURCE_PATH "/ui/ad-session-page.ui");
  gtk_widget_class_bind_template_child(wc, AdSessionPage, step_list);
  gtk_widget_class_bind_template_child(wc, AdSessionPage, step_stack);
  gtk_widget_class_bind_template_callback(wc, on_step_selected);
  /* The steps' states were read again (a screen wrote to the store). */
  signals[SIG_STATES_CHANGED] =
      g_signal_new("states-changed", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL, NULL,
                   NULL, G_TYPE_NONE, 0);
}

static void ad_session_page_init(AdSessionPage *self)
{
  gtk_widget_init_template(GTK_WIDGET(self));
  for (int i = 0; i < AD_N_STEPS; i++) {
    gtk_container_add(GTK_CONTAINER(self->step_list), make_row(self, (AdSessionStep)i));
    GtkWidget *screen = steps[i].screen_new ? steps[i].screen_new() : NULL;
    self->step[i].page = screen ? screen : make_placeholder((AdSessionStep)i);
    if (screen && AD_IS_STEP_SCREEN(screen))
      g_signal_connect_swapped(screen, "store-changed", G_CALLBACK(on_store_changed), self);
    gtk_stack_add_named(self->step_stack, self->step[i].page, steps[i].id);
    ad_session_page_set_step_state(self, (AdSessionStep)i, AD_STEP_STATE_TODO,
                                   _(steps[i].todo_reason));
  }
  /* The Results cursor and the digitiser's frame move together. */
  if (AD_IS_RESULTS_SCREEN(self->step[AD_STEP_ANALYSIS].page))
    ad_cursor_link_bind(G_OBJECT(self), AD_RESULTS_SCREEN(self->step[AD_STEP_ANALYSIS].page),
                        AD_DIGITISER_SCREEN(ad_trial_step_get_digitiser(
                            AD_TRIAL_STEP(self->step[AD_STEP_DYNAMIC_TRIALS].page))));
}

GtkWidget *ad_session_page_new(void)
{
  return g_object_new(AD_TYPE_SESSION_PAGE, NULL);
}
