/* ad-trial-step.c — the trial list and the digitiser of one step (see the
 * header). */
#include "config.h"

#include "ad-trial-step.h"

#include "ad-digitiser-screen.h"
#include "ad-step-screen.h"
#include "ad-trials-screen.h"

#include <glib/gi18n.h>

struct _AdTrialStep {
  GtkStack parent_instance;
  GtkWidget *trials;    /* AdTrialsScreen */
  GtkWidget *digitiser; /* AdDigitiserScreen */
};

static void step_screen_iface_init(AdStepScreenInterface *iface);

G_DEFINE_FINAL_TYPE_WITH_CODE(AdTrialStep, ad_trial_step, GTK_TYPE_STACK,
                              G_IMPLEMENT_INTERFACE(AD_TYPE_STEP_SCREEN, step_screen_iface_init))

static gboolean screen_load(AdStepScreen *s, AdDb *db, gint64 session_id, GError **error)
{
  AdTrialStep *self = AD_TRIAL_STEP(s);
  gtk_stack_set_visible_child_name(GTK_STACK(self), "trials");
  return ad_step_screen_load(AD_STEP_SCREEN(self->trials), db, session_id, error) &&
         ad_step_screen_load(AD_STEP_SCREEN(self->digitiser), db, session_id, error);
}

static void screen_unload(AdStepScreen *s)
{
  AdTrialStep *self = AD_TRIAL_STEP(s);
  ad_step_screen_unload(AD_STEP_SCREEN(self->digitiser));
  ad_step_screen_unload(AD_STEP_SCREEN(self->trials));
}

static void step_screen_iface_init(AdStepScreenInterface *iface)
{
  iface->load = screen_load;
  iface->unload = screen_unload;
}

static void on_child_changed(AdTrialStep *self)
{
  ad_step_screen_store_changed(AD_STEP_SCREEN(self));
}

static void on_digitise(AdTrialStep *self, gint64 trial_id)
{
  GError *error = NULL;
  if (!ad_digitiser_screen_open_trial(AD_DIGITISER_SCREEN(self->digitiser), trial_id, &error)) {
    g_warning("cannot open trial %" G_GINT64_FORMAT ": %s", trial_id, error->message);
    g_error_free(error);
  }
  gtk_stack_set_visible_child_name(GTK_STACK(self), "digitiser");
}

static void on_back(AdTrialStep *self)
{
  gtk_stack_set_visible_child_name(GTK_STACK(self), "trials");
}

static void ad_trial_step_class_init(AdTrialStepClass *klass)
{
  (void)klass;
}

static void ad_trial_step_init(AdTrialStep *self)
{
  gtk_stack_set_transition_type(GTK_STACK(self), GTK_STACK_TRANSITION_TYPE_CROSSFADE);
}

GtkWidget *ad_trial_step_new(AdTrialKind kind)
{
  AdTrialStep *self = g_object_new(AD_TYPE_TRIAL_STEP, NULL);
  self->trials = ad_trials_screen_new(kind);
  self->digitiser = ad_digitiser_screen_new(kind);
  GtkWidget *back = gtk_button_new_with_mnemonic(_("A_ll Trials"));
  gtk_button_set_image(GTK_BUTTON(back),
                       gtk_image_new_from_icon_name("go-previous-symbolic", GTK_ICON_SIZE_BUTTON));
  gtk_button_set_always_show_image(GTK_BUTTON(back), TRUE);
  gtk_widget_set_tooltip_text(back, _("Back to the trial list: videos, relinking, Add Trial…"));
  gtk_widget_set_can_focus(back, FALSE);
  g_signal_connect_swapped(back, "clicked", G_CALLBACK(on_back), self);
  ad_digitiser_screen_add_to_header(AD_DIGITISER_SCREEN(self->digitiser), back);
  GtkWidget *box = self->digitiser;
  gtk_stack_add_named(GTK_STACK(self), self->trials, "trials");
  gtk_stack_add_named(GTK_STACK(self), box, "digitiser");
  g_signal_connect_swapped(self->trials, "store-changed", G_CALLBACK(on_child_changed), self);
  g_signal_connect_swapped(self->digitiser, "store-changed", G_CALLBACK(on_child_changed), self);
  g_signal_connect_swapped(self->trials, "digitise-trial", G_CALLBACK(on_digitise), self);
  gtk_widget_show(GTK_WIDGET(self));
  gtk_stack_set_visible_child_name(GTK_STACK(self), "trials");
  return GTK_WIDGET(self);
}

GtkWidget *ad_trial_step_new_static(void)
{
  return ad_trial_step_new(AD_TRIAL_STATIC);
}

GtkWidget *ad_trial_step_new_dynamic(void)
{
  return ad_trial_step_new(AD_TRIAL_DYNAMIC);
}

GtkWidget *ad_trial_step_get_digitiser(AdTrialStep *self)
{
  return self->digitiser;
}
