/* main.c — armdyn, the GTK application: sets up the locale and gettext
 * and runs AdApplication (ui/ad-application.c), which does everything
 * else. */
#include "config.h"

#include "ad-application.h"

#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <locale.h>

int main(int argc, char **argv)
{
  setlocale(LC_ALL, "");
  /* Numbers in the C locale, as in armdyn-cli: every file and text of the
   * store is written and read with a decimal point (under it_IT.UTF-8
   * printf would write "0,5" and strtod stop at the '.' of "0.5"). What
   * the window shows follows the language instead (ad_format_number, the
   * translation's decimal separator), and entries take either separator
   * (ad_parse_number). GTK must not set the locale again in gtk_init. */
  setlocale(LC_NUMERIC, "C");
  gtk_disable_setlocale();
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
