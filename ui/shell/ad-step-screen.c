/* ad-step-screen.c — the interface between the session page and the
 * screens of the workflow steps (see ad-step-screen.h). */
#include "config.h"

#include "ad-step-screen.h"

G_DEFINE_INTERFACE(AdStepScreen, ad_step_screen, GTK_TYPE_WIDGET)

static void ad_step_screen_default_init(AdStepScreenInterface *iface)
{
  /* Emitted by a screen after it wrote to the store. */
  g_signal_new("store-changed", G_TYPE_FROM_INTERFACE(iface), G_SIGNAL_RUN_LAST, 0, NULL, NULL,
               NULL, G_TYPE_NONE, 0);
}

gboolean ad_step_screen_load(AdStepScreen *self, AdDb *db, gint64 session_id, GError **error)
{
  g_return_val_if_fail(AD_IS_STEP_SCREEN(self), FALSE);
  AdStepScreenInterface *iface = AD_STEP_SCREEN_GET_IFACE(self);
  g_return_val_if_fail(iface->load != NULL, FALSE);
  return iface->load(self, db, session_id, error);
}

void ad_step_screen_unload(AdStepScreen *self)
{
  g_return_if_fail(AD_IS_STEP_SCREEN(self));
  AdStepScreenInterface *iface = AD_STEP_SCREEN_GET_IFACE(self);
  if (iface->unload)
    iface->unload(self);
}

void ad_step_screen_store_changed(AdStepScreen *self)
{
  g_return_if_fail(AD_IS_STEP_SCREEN(self));
  g_signal_emit_by_name(self, "store-changed");
}
