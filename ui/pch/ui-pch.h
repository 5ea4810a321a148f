/* ui-pch.h — the precompiled header of the ui library (meson c_pch): GTK's
 * headers, which every file of the library includes and whose parsing was
 * most of each file's compile time. Only system headers belong here. */
#include <glib/gi18n.h>
#include <gtk/gtk.h>
