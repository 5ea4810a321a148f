/* main.c — armdyn, the GTK application: sets up gettext and runs
 * AdApplication (ui/ad-application.c), which does everything else. */
#include "config.h"

#include "ad-application.h"

#include <glib/gi18n.h>
#include <locale.h>

int main(int argc, char **argv)
{
  setlocale(LC_ALL, "");
  /* ARMDYN_LOCALEDIR lets the build tree's catalogues be used before an
   * install (tests and screenshots in Italian). */
  const char *localedir = g_getenv("ARMDYN_LOCALEDIR");
  bindtextdomain(GETTEXT_PACKAGE, localedir && *localedir ? localedir : LOCALEDIR);
  bind_textdomain_codeset(GETTEXT_PACKAGE, "UTF-8");
  textdomain(GETTEXT_PACKAGE);

  g_autoptr(AdApplication) app = ad_application_new();
  if (!app)
    return 1;
  return g_application_run(G_APPLICATION(app), argc, argv);
}
