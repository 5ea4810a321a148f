/* ad-dialog-fit.h — windows and file choosers kept within the screen.
 *
 * GTK sizes a file chooser from its font (about 1096 × 822 px here) and
 * leaves the rest to the window manager; where none limits it (a kiosk
 * session, Xvfb) a 768 px screen cut off its path bar, its name field and
 * its buttons (look15's tour). A window is made no smaller than its
 * content's minimum: the main window in Italian stays 1130 × 778 px with
 * its invisible 5 px borders (the session page's 704 px Calibration step
 * under the header bar). Main thread only. */
#ifndef AD_DIALOG_FIT_H
#define AD_DIALOG_FIT_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

/* From now on, every toplevel window of the process (the main window, a
 * dialog, a file chooser — GtkFileChooserNative's, a GtkFileChooserButton's
 * or one made directly) is brought within the work area of its monitor
 * once it is shown. Once per process; later calls do nothing. */
void ad_dialog_fit_install(void);

/* Resizes and moves `w` (mapped) to lie within `area` (screen px): smaller
 * where it is larger, moved in where it sticks out. */
void ad_window_fit_area(GtkWindow *w, const GdkRectangle *area);

G_END_DECLS

#endif
