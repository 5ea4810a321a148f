/* ad-digitiser-refresh.c — the Digitiser screen showing what its model
 * holds for the frame shown: each view's overlays (the points in their
 * states, the current marker's trail, its epipolar line from the other
 * view, its predicted position), the marker list's states and 3D
 * residuals, the timeline's strips and the review line; only what changed
 * is set again, so that a frame step redraws little besides the two
 * frames. Part of the screen (ad-digitiser-private.h); called by
 * ad-digitiser-screen.c on a step and by the actions after an edit. */
#include "config.h"

#include "ad-digitiser-private.h"
#include "ad-format.h"

#include "armdyn/track.h"

#include <glib/gi18n.h>
#include <math.h>

#define TRAIL_FRAMES 12
/* A marker's 3D residual (the gap between its two rays) at level 1
 * (ad_dig_residual_level) ⚠ orange, at level 2 ✕ vermilion: symbol and
 * colour, never colour alone (8–9 mm showed nothing). */
static void set_class(GtkStyleContext *ctx, const char *cls, gboolean on)
{
  if (on != gtk_style_context_has_class(ctx, cls)) {
    if (on)
      gtk_style_context_add_class(ctx, cls);
    else
      gtk_style_context_remove_class(ctx, cls);
  }
}

/* A label's text, only when it changes: setting even the same text makes
 * GTK lay the label out and draw it again (the list on every step). */
void ad_dig_set_text(GtkLabel *l, const char *text)
{
  if (g_strcmp0(gtk_label_get_text(l), text) != 0)
    gtk_label_set_text(l, text);
}

/* The list scrolled so that the current marker's row shows whole: at
 * 1366 × 768 the static trial's list shows 8 of its 16 rows, and a click
 * that went on to the ninth left the current marker out of sight (look20).
 * A row not laid out yet (a trial just opened) is left as it is. */
static void show_row(GtkListBox *list, GtkListBoxRow *row)
{
  GtkWidget *sc = gtk_widget_get_ancestor(GTK_WIDGET(list), GTK_TYPE_SCROLLED_WINDOW);
  int y = 0, h = gtk_widget_get_allocated_height(GTK_WIDGET(row));
  if (!sc || h <= 1 || !gtk_widget_translate_coordinates(GTK_WIDGET(row), GTK_WIDGET(list), 0, 0,
                                                         NULL, &y))
    return;
  gtk_adjustment_clamp_page(gtk_scrolled_window_get_vadjustment(GTK_SCROLLED_WINDOW(sc)), y,
                            y + h);
}

static void refresh_list(AdDigitiserScreen *self)
{
  for (int k = 0; k < self->n_markers; k++) {
    AdDigMarkerRow *r = &self->rows[k];
    const AdDigCell *a = ad_digitiser_model_get(self->model, 0, k, self->frame);
    const AdDigCell *b = ad_digitiser_model_get(self->model, 1, k, self->frame);
    /* Translators: a marker's state in the two cameras, e.g. "tracked · manual". */
    g_autofree char *st =
        g_strdup_printf(_("%s · %s"), ad_dig_state_text(a->state), ad_dig_state_text(b->state));
    ad_dig_set_text(r->state_label, a->state == b->state ? ad_dig_state_text(a->state) : st);
    double uv[4] = {a->u_px, a->v_px, b->u_px, b->v_px};
    double gap = NAN;
    if (self->calibrated && ad_dig_cell_has_position(a) && ad_dig_cell_has_position(b))
      gap = ad_dig_ray_gap_mm(self->cams, uv);
    GtkStyleContext *ctx = gtk_widget_get_style_context(GTK_WIDGET(r->residual_label));
    int level = ad_dig_residual_level(gap);
    gboolean bad = level == 2, check = level == 1;
    set_class(ctx, "ad-bad", bad);
    set_class(ctx, "ad-acceptable", check);
    g_autofree char *num = ad_format_number(gap, 1);
    /* Translators: the 3D residual of a marker in this frame, millimetres. */
    g_autofree char *mm = isfinite(gap) ? g_strdup_printf(_("%s mm"), num) : g_strdup("—");
    g_autofree char *res = bad ? g_strconcat("✕ ", mm, NULL)
                           : check ? g_strconcat("⚠ ", mm, NULL)
                                   : g_strdup(mm);
    ad_dig_set_text(r->residual_label, res);
    const char *tip = bad ? _("Over 10 mm: the two clicks are not the same point; check this "
                              "marker in both cameras.")
                      : check ? _("Over 5 mm: check this marker's position in both cameras.")
                              : NULL;
    g_autofree char *old_tip = gtk_widget_get_tooltip_text(GTK_WIDGET(r->residual_label));
    if (g_strcmp0(old_tip, tip) != 0)
      gtk_widget_set_tooltip_text(GTK_WIDGET(r->residual_label), tip);
    /* Translators: accessible name of a marker row: label, states, 3D residual. */
    g_autofree char *acc = g_strdup_printf(_("%s: %s, 3D residual %s"), self->labels[k], st, res);
    AtkObject *atk = gtk_widget_get_accessible(r->row);
    if (g_strcmp0(atk_object_get_name(atk), acc) != 0)
      atk_object_set_name(atk, acc);
    for (int c = 0; c < AD_DIG_N_CAMS; c++) {
      guint8 now = (c ? b : a)->state;
      if (r->drawn_state[c] != now) { /* the symbol drawn was another state's */
        r->drawn_state[c] = now;
        gtk_widget_queue_draw(r->symbol[c]);
      }
    }
  }
  GtkListBoxRow *row = gtk_list_box_get_row_at_index(self->marker_list, self->marker);
  if (row && gtk_list_box_get_selected_row(self->marker_list) != row) {
    self->updating = TRUE;
    gtk_list_box_select_row(self->marker_list, row);
    self->updating = FALSE;
    show_row(self->marker_list, row);
  }
}

static void refresh_overlays(AdDigitiserScreen *self, int c)
{
  AdVideoView *v = self->view[c];
  int o = 1 - c, f = self->frame, k0 = self->marker;
  ad_video_view_clear_overlays(v);
  g_array_set_size(self->point_marker[c], 0);
  /* The trail of the current marker: its positions in the frames before. */
  double trail[2 * TRAIL_FRAMES];
  gsize nt = 0;
  for (int g = f - self->direction * (TRAIL_FRAMES - 1); nt < TRAIL_FRAMES; g += self->direction) {
    const AdDigCell *cell = ad_digitiser_model_get(self->model, c, k0, g);
    if (ad_dig_cell_has_position(cell)) {
      trail[2 * nt] = cell->u_px;
      trail[2 * nt + 1] = cell->v_px;
      nt++;
    } else if (nt > 0 && g != f) {
      break;
    }
    if (g == f)
      break;
  }
  if (nt >= 2)
    ad_video_view_add_polyline(v, trail, nt, AD_LINE_TRAIL);
  /* The epipolar line of the current marker from the other view. */
  const AdDigCell *other = ad_digitiser_model_get(self->model, o, k0, f);
  AdFrameSource *src = ad_video_view_get_source(v);
  if (self->calibrated && src && ad_dig_cell_has_position(other)) {
    double uv[2 * 64];
    size_t n = 0;
    if (ad_epipolar_curve(uv, 64, &n, &self->cams[o], &self->cams[c], other->u_px, other->v_px,
                          ad_frame_source_get_width(src), ad_frame_source_get_height(src),
                          NULL) == AD_OK &&
        n >= 2)
      ad_video_view_add_polyline(v, uv, n, AD_LINE_EPIPOLAR);
  }
  for (int k = 0; k < self->n_markers; k++) {
    const AdDigCell *cell = ad_digitiser_model_get(self->model, c, k, f);
    if (!ad_dig_cell_has_position(cell))
      continue;
    ad_video_view_add_point(v, cell->u_px, cell->v_px, ad_dig_mark_state(cell->state),
                            self->labels[k], k == k0);
    g_array_append_val(self->point_marker[c], k);
  }
  /* Where the current marker is expected, when it has no position yet. */
  const AdDigCell *cur = ad_digitiser_model_get(self->model, c, k0, f);
  double pu, pv;
  if (cur->state == AD_DIG_EMPTY &&
      (ad_dig_predict(self->model, c, k0, f, self->direction, &pu, &pv) ||
       ad_dig_predict(self->model, c, k0, f, -self->direction, &pu, &pv))) {
    ad_video_view_add_point(v, pu, pv, AD_MARK_PREDICTED, self->labels[k0], TRUE);
    int none = -1;
    g_array_append_val(self->point_marker[c], none);
  }
}

void ad_dig_refresh_timeline(AdDigitiserScreen *self)
{
  /* A marker's strip: the worse of its two cameras' states in each frame
   * (to review, then occluded, then the lesser source). */
  static const int rank[] = {[AD_DIG_EMPTY] = 0,    [AD_DIG_MANUAL] = 1,
                             [AD_DIG_TRACKED] = 2,  [AD_DIG_PREDICTED] = 3,
                             [AD_DIG_OCCLUDED] = 4, [AD_DIG_UNCERTAIN] = 5};
  for (int k = 0; k < self->n_markers; k++)
    for (int f = 0; f < self->n_frames; f++) {
      guint8 a = ad_digitiser_model_get(self->model, 0, k, f)->state;
      guint8 b = ad_digitiser_model_get(self->model, 1, k, f)->state;
      guint8 s = a == AD_DIG_EMPTY ? b : b == AD_DIG_EMPTY ? a : rank[a] >= rank[b] ? a : b;
      ad_timeline_set_state(self->timeline, k, f,
                            s == AD_DIG_EMPTY ? -1 : (int)ad_dig_mark_state(s));
    }
}

static void refresh_review(AdDigitiserScreen *self)
{
  g_autoptr(GArray) r = ad_digitiser_model_review_frames(self->model);
  gtk_widget_set_sensitive(self->review_button, r->len > 0);
  if (r->len == 0) {
    gtk_label_set_text(self->review_label, _("Nothing to review"));
    return;
  }
  GString *s = g_string_new(NULL);
  for (guint i = 0; i < r->len && i < 12; i++)
    g_string_append_printf(s, i ? ", %d" : "%d", g_array_index(r, int, i) + 1);
  if (r->len > 12)
    g_string_append(s, ", …");
  /* Translators: the frames where the tracker stopped, e.g. "To review: frames 34, 87". */
  g_autofree char *t = g_strdup_printf(
      g_dngettext(GETTEXT_PACKAGE, "To review: frame %s", "To review: frames %s", r->len),
      s->str);
  g_string_free(s, TRUE);
  gtk_label_set_text(self->review_label, t);
}

void ad_dig_refresh(AdDigitiserScreen *self)
{
  if (!self->model)
    return;
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    refresh_overlays(self, c);
  refresh_list(self);
  refresh_review(self);
  ad_timeline_set_frame(self->timeline, self->frame);
  ad_timeline_set_current_marker(self->timeline, self->marker);
  gboolean idle = self->track_cancel == NULL;
  gtk_widget_set_sensitive(self->undo_button, idle && ad_digitiser_model_can_undo(self->model));
  gtk_widget_set_sensitive(self->redo_button, idle && ad_digitiser_model_can_redo(self->model));
  gtk_widget_set_sensitive(self->track_fwd_button, idle);
  gtk_widget_set_sensitive(self->track_back_button, idle);
  gtk_widget_set_sensitive(self->occluded_button, idle);
  gtk_widget_set_sensitive(self->hold_button, idle);
  ad_dig_update_saved(self);
}
