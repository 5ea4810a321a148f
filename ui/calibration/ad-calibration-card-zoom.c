/* ad-calibration-card-zoom.c — the calibration card's zoom hint
 * (ad-calibration-card.h): while the cube frame is shown smaller than 1:1
 * a line over the frame's corner says so and asks to zoom in. At 0.43× (a
 * 640 × 480 frame in a card of a 1366 px screen) one screen pixel covers
 * 2.3 image pixels: a click a pixel off on the screen put the rods'
 * markers, which do not snap, 3–6 px off and the 3D error at 10.7 mm
 * (look15's tour). From 1:1 on, a click is within a pixel of where it was
 * meant. */
#include "config.h"

#include "ad-calibration-card-private.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

#define ZOOM_ONE_TO_ONE 0.999 /* screen px per image px; rounding aside */

static gboolean update_hint(gpointer data)
{
  AdCalibrationCard *self = data;
  self->zoom_idle = 0;
  double s = ad_video_view_get_scale(self->view);
  gboolean show = self->video && ad_video_view_get_frame_surface(self->view) && s > 0 &&
                  s < ZOOM_ONE_TO_ONE;
  if (show) {
    /* Translators: %d is the zoom of the cube frame in per cent (43) */
    g_autofree char *t = g_strdup_printf(_("Shown at %d %%: zoom in with the mouse wheel to "
                                           "place each point within a pixel."),
                                         (int)lround(100 * s));
    if (strcmp(gtk_label_get_text(self->zoom_label), t) != 0)
      gtk_label_set_text(self->zoom_label, t);
  }
  if (gtk_widget_get_visible(GTK_WIDGET(self->zoom_label)) != show)
    gtk_widget_set_visible(GTK_WIDGET(self->zoom_label), show);
  return G_SOURCE_REMOVE;
}

/* After each drawing of the view (a zoom, a resize, a new frame): the hint
 * is brought up to date once the main loop is idle, outside the drawing. */
static gboolean on_view_drawn(GtkWidget *view, cairo_t *cr, AdCalibrationCard *self)
{
  (void)view, (void)cr;
  if (!self->zoom_idle)
    self->zoom_idle = g_idle_add(update_hint, self);
  return FALSE;
}

GtkLabel *ad_calibration_card_zoom_hint_new(AdCalibrationCard *self)
{
  self->zoom_label = GTK_LABEL(gtk_label_new(""));
  GtkWidget *w = GTK_WIDGET(self->zoom_label);
  gtk_style_context_add_class(gtk_widget_get_style_context(w), "ad-view-hint");
  gtk_label_set_line_wrap(self->zoom_label, TRUE);
  gtk_label_set_max_width_chars(self->zoom_label, 44);
  gtk_label_set_xalign(self->zoom_label, 0);
  gtk_widget_set_halign(w, GTK_ALIGN_START);
  gtk_widget_set_valign(w, GTK_ALIGN_START);
  gtk_widget_set_margin_start(w, 6);
  gtk_widget_set_margin_top(w, 6);
  gtk_widget_set_margin_end(w, 6);
  gtk_widget_set_no_show_all(GTK_WIDGET(self->zoom_label), TRUE);
  g_signal_connect_after(self->view, "draw", G_CALLBACK(on_view_drawn), self);
  return self->zoom_label;
}
