/* ad-same-file.c — whether two paths name one file (see the header). */
#include "config.h"

#include "ad-same-file.h"

#include <gio/gio.h>
#include <glib/gstdio.h>

gboolean ad_same_file(const char *a, const char *b)
{
  if (!a || !b)
    return FALSE;
  g_autoptr(GFile) fa = g_file_new_for_path(a);
  g_autoptr(GFile) fb = g_file_new_for_path(b);
  if (g_file_equal(fa, fb))
    return TRUE;
  GStatBuf sa, sb; /* the same file by another path (a link, "..") */
  return g_stat(a, &sa) == 0 && g_stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}
