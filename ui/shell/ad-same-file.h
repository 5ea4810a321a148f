/* ad-same-file.h — whether two paths name one file: the check the screens
 * that choose videos share (a camera's video refused for another camera,
 * a cube video refused as a trial's). */
#ifndef AD_SAME_FILE_H
#define AD_SAME_FILE_H

#include <glib.h>

G_BEGIN_DECLS

/* TRUE when a and b (either may be NULL: FALSE) are the same file, also
 * by another path (a link, ".."). */
gboolean ad_same_file(const char *a, const char *b);

G_END_DECLS

#endif
