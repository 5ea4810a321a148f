/* ad-results-tables.c — the Results screen's tables (see
 * ad-results-tables.h). Numbers and their units go through one
 * translatable format each, so Italian gets its decimal comma.
 */
#include "config.h"

#include "ad-results-tables.h"

#include "ad-format.h"
#include "ad-report-control-band.h"
#include "ad-report-format.h"
#include "ad-report-norms.h"

#include <glib/gi18n.h>
#include <math.h>

enum { PEAK_QUANTITY, PEAK_VALUE, PEAK_TIME, PEAK_PERCENT, PEAK_NORM, PEAK_SOURCE, PEAK_N };
enum { CTL_NAME, CTL_REACH, CTL_MARGIN, CTL_RATIO, CTL_LIMIT, CTL_N };
enum { CMP_SESSION, CMP_TRIAL, CMP_PEAK, CMP_TIME, CMP_N };
enum { EXC_FROM, EXC_TO, EXC_FRAMES, EXC_SEGMENT, EXC_CAUSE, EXC_N };

/* numeric: bit c set when column c holds a number (right-aligned).
 * min_height 0: as tall as all its rows, never scrolled on its own, so
 * the mouse wheel over it scrolls the page (the peak table showed 7½ of
 * its 8 rows and kept the wheel). wrap_first > 0: the first column's text
 * wraps at that width (px) and the last is shown whole; else the last is
 * cut, whole in the tooltip. */
static GtkWidget *table(GtkListStore *store, const char *name, const char *const *titles, int n,
                        unsigned numeric, int min_height, int wrap_first)
{
  GtkWidget *view = gtk_tree_view_new_with_model(GTK_TREE_MODEL(store));
  for (int c = 0; c < n; c++) {
    GtkCellRenderer *r = gtk_cell_renderer_text_new();
    if (numeric & (1u << c))
      g_object_set(r, "xalign", 1.0, NULL);
    GtkTreeViewColumn *col =
        gtk_tree_view_column_new_with_attributes(_(titles[c]), r, "text", c, NULL);
    gtk_tree_view_column_set_expand(col, !(numeric & (1u << c))); /* text takes the room */
    if (c == 0 && wrap_first > 0)
      g_object_set(r, "wrap-mode", PANGO_WRAP_WORD_CHAR, "wrap-width", wrap_first, NULL);
    else if (c == n - 1 && wrap_first <= 0) /* long sources: cut, whole in the tooltip */
      g_object_set(r, "ellipsize", PANGO_ELLIPSIZE_END, NULL);
    gtk_tree_view_append_column(GTK_TREE_VIEW(view), col);
  }
  gtk_tree_view_set_tooltip_column(GTK_TREE_VIEW(view), wrap_first > 0 ? -1 : n - 1);
  atk_object_set_name(gtk_widget_get_accessible(view), name);
  GtkWidget *scroll = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_shadow_type(GTK_SCROLLED_WINDOW(scroll), GTK_SHADOW_IN);
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(scroll), GTK_POLICY_AUTOMATIC,
                                 min_height > 0 ? GTK_POLICY_AUTOMATIC : GTK_POLICY_NEVER);
  if (min_height > 0)
    gtk_scrolled_window_set_min_content_height(GTK_SCROLLED_WINDOW(scroll), min_height);
  gtk_scrolled_window_set_propagate_natural_height(GTK_SCROLLED_WINDOW(scroll), TRUE);
  gtk_container_add(GTK_CONTAINER(scroll), view);
  return scroll;
}

static GtkWidget *titled(const char *title, GtkWidget *child, gboolean expand)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 6);
  GtkWidget *l = gtk_label_new(NULL);
  g_autofree char *markup = g_markup_printf_escaped("<b>%s</b>", title);
  gtk_label_set_markup(GTK_LABEL(l), markup);
  gtk_label_set_xalign(GTK_LABEL(l), 0);
  gtk_container_add(GTK_CONTAINER(box), l);
  gtk_container_add(GTK_CONTAINER(box), child);
  gtk_widget_set_vexpand(child, expand);
  return box;
}

/* The draw handler only hands the chart's data to the renderer. */
static gboolean draw_demand(GtkWidget *w, cairo_t *cr, AdResultsTables *t)
{
  static const AdBarSeries series[2] = {{N_("Demand"), AD_COLOR_VERMILION, AD_FILL_SOLID, false},
                                        {N_("Produced"), AD_COLOR_BLUE, AD_FILL_HATCHED, false}};
  AdBarSeries s[2] = {series[0], series[1]};
  s[0].label = _(series[0].label);
  s[1].label = _(series[1].label);
  AdBarChart b = ad_bar_chart_default();
  b.title = _("Demand of each control on its limiting joint, against what the arm produced");
  b.y_label = _("Moment (N·m)");
  b.categories = (const char *const *)t->demand_names->pdata;
  b.n_categories = t->demand_names->len;
  b.series = s;
  b.n_series = 2;
  b.values = (const double *)(void *)t->demand_values->data;
  b.na_text = _("never produced");
  ad_bar_chart_render(cr, &b, gtk_widget_get_allocated_width(w),
                      gtk_widget_get_allocated_height(w));
  return FALSE;
}

void ad_results_tables_free(AdResultsTables *t)
{
  g_clear_pointer(&t->demand_names, g_ptr_array_unref);
  g_clear_pointer(&t->demand_values, g_array_unref);
}

void ad_results_tables_init(AdResultsTables *t)
{
  t->demand_names = g_ptr_array_new_with_free_func(g_free);
  t->demand_values = g_array_new(FALSE, FALSE, sizeof(double));
  t->peaks = gtk_list_store_new(PEAK_N, G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING,
                                G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING);
  t->controls = gtk_list_store_new(CTL_N, G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING,
                                   G_TYPE_STRING, G_TYPE_STRING);
  t->compare = gtk_list_store_new(CMP_N, G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING,
                                  G_TYPE_STRING);
  static const char *const peak_titles[PEAK_N] = {N_("Quantity"), N_("Peak"), N_("At"),
                                                  /* xgettext:no-c-format */
                                                  N_("% of norm"), N_("Norm (mean ± SD)"),
                                                  N_("Source of the norm")};
  GtkWidget *peaks = table(t->peaks, _("Peak values"), peak_titles, PEAK_N, 0x1E, 0, 0);
  /* The quantity wraps past 220 px (the Italian names): the peaks' bands
   * widened their column (issue 16). */
  GtkTreeViewColumn *q = gtk_tree_view_get_column(GTK_TREE_VIEW(gtk_bin_get_child(GTK_BIN(peaks))), 0);
  g_autoptr(GList) cells = gtk_cell_layout_get_cells(GTK_CELL_LAYOUT(q));
  g_object_set(cells->data, "wrap-mode", PANGO_WRAP_WORD_CHAR, "wrap-width", 220, NULL);
  t->peak_widget = titled(_("Peak values"), peaks, FALSE);
  g_object_unref(t->peaks);

  static const char *const ctl_titles[CTL_N] = {N_("Control"), N_("Reach"), N_("Margin"),
                                                N_("Demand / capacity"), N_("Limiting joint")};
  t->control_stack = GTK_STACK(gtk_stack_new());
  gtk_stack_set_vhomogeneous(t->control_stack, FALSE);
  GtkWidget *none = gtk_label_new(
      _("No car control has been assessed for this trial. Controls are checked against the "
        "workspace and the strength measured when the analysis is given a vehicle's "
        "controls."));
  t->control_none = GTK_LABEL(none);
  gtk_label_set_line_wrap(GTK_LABEL(none), TRUE);
  gtk_label_set_xalign(GTK_LABEL(none), 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(none), "dim-label");
  gtk_stack_add_named(t->control_stack, none, "none");
  GtkWidget *with_chart = gtk_box_new(GTK_ORIENTATION_VERTICAL, 6);
  /* The controls' long names wrap, the limiting joint is read whole: at
   * 1366 px the names took the row and cut "shoulder abduc…" (look15). */
  gtk_container_add(GTK_CONTAINER(with_chart),
                    table(t->controls, _("Car controls"), ctl_titles, CTL_N, 0xC, 0, 360));
  /* The other hand's controls: not in the table nor on the workspace view
   * (this arm's reach says nothing of them), said once under the table. */
  GtkWidget *other = gtk_label_new(NULL);
  t->control_other = GTK_LABEL(other);
  gtk_label_set_line_wrap(GTK_LABEL(other), TRUE);
  gtk_label_set_xalign(GTK_LABEL(other), 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(other), "dim-label");
  gtk_widget_set_no_show_all(other, TRUE);
  gtk_container_add(GTK_CONTAINER(with_chart), other);
  t->demand_chart = gtk_drawing_area_new();
  gtk_widget_set_size_request(t->demand_chart, 380, 260);
  atk_object_set_name(gtk_widget_get_accessible(t->demand_chart), _("Demand against capacity"));
  g_signal_connect(t->demand_chart, "draw", G_CALLBACK(draw_demand), t);
  gtk_container_add(GTK_CONTAINER(with_chart), t->demand_chart);
  gtk_stack_add_named(t->control_stack, with_chart, "table");
  g_object_unref(t->controls);
  t->control_widget = titled(_("Car controls"), GTK_WIDGET(t->control_stack), FALSE);

  static const char *const cmp_titles[CMP_N] = {N_("Session"), N_("Trial"), N_("Peak"),
                                                N_("At")};
  t->compare_widget =
      titled(_("Peak of each trial"),
             table(t->compare, _("Peak of each trial"), cmp_titles, CMP_N, 0xC, 120, 0), FALSE);
  g_object_unref(t->compare);

  t->exclusions = gtk_list_store_new(EXC_N, G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING,
                                     G_TYPE_STRING, G_TYPE_STRING);
  static const char *const exc_titles[EXC_N] = {N_("From"), N_("To"), N_("Frames"),
                                                N_("Segment"), N_("Why they were left out")};
  t->exclusion_stack = GTK_STACK(gtk_stack_new());
  /* As tall as the page shown: the one-line "every frame…" left a gap the
   * height of the table under the heading. */
  gtk_stack_set_vhomogeneous(t->exclusion_stack, FALSE);
  GtkWidget *all = gtk_label_new(_("Every frame of the trial was analysed."));
  gtk_label_set_xalign(GTK_LABEL(all), 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(all), "dim-label");
  gtk_stack_add_named(t->exclusion_stack, all, "none");
  gtk_stack_add_named(t->exclusion_stack,
                      /* As tall as its rows: 80 px showed 3 of 6 and kept the wheel. */
                      table(t->exclusions, _("Frames not analysed"), exc_titles, EXC_N, 0x7, 0, 0),
                      "table");
  g_object_unref(t->exclusions);
  t->exclusion_widget = titled(_("Frames not analysed"), GTK_WIDGET(t->exclusion_stack), FALSE);
}

GtkWidget *ad_results_tables_exclusion_widget(AdResultsTables *t)
{
  return t->exclusion_widget;
}

GtkWidget *ad_results_tables_peak_widget(AdResultsTables *t)
{
  return t->peak_widget;
}

GtkWidget *ad_results_tables_control_widget(AdResultsTables *t)
{
  return t->control_widget;
}

GtkWidget *ad_results_tables_compare_widget(AdResultsTables *t)
{
  return t->compare_widget;
}

void ad_results_tables_clear(AdResultsTables *t)
{
  gtk_list_store_clear(t->peaks);
  gtk_list_store_clear(t->controls);
  gtk_list_store_clear(t->compare);
  gtk_list_store_clear(t->exclusions);
  gtk_stack_set_visible_child_name(t->exclusion_stack, "none");
  g_ptr_array_set_size(t->demand_names, 0);
  g_array_set_size(t->demand_values, 0);
  gtk_stack_set_visible_child_name(t->control_stack, "none");
}

/* v, or +0 when it shows as zero with `decimals` decimals: never "-0.0". */
static double unsigned_zero(double v, int decimals)
{
  return fabs(v) < 0.5 * pow(10.0, -decimals) ? 0.0 : v;
}

/* s with its leading hyphen-minus made a true minus (as the plots' ticks
 * and the report print it); takes s. */
static char *true_minus(char *s)
{
  if (!s || s[0] != '-')
    return s;
  char *t = g_strconcat("−", s + 1, NULL);
  g_free(s);
  return t;
}

/* The decimals a peak of that unit prints with. */
static int unit_decimals(const char *unit)
{
  return g_strcmp0(unit, "m/s") == 0 ? 2 : 1;
}

static char *format_value(double v, const char *unit)
{
  g_autofree char *n = ad_format_number(v, unit_decimals(unit));
  if (g_strcmp0(unit, "m/s") == 0)
    /* TRANSLATORS: a speed in metres per second; %s is the number with
     * the language's decimal separator */
    return g_strdup_printf(_("%s m/s"), n);
  if (g_strcmp0(unit, "°") == 0)
    /* TRANSLATORS: an angle in degrees; %s is the number */
    return g_strdup_printf(_("%s°"), n);
  /* TRANSLATORS: a moment in newton metres; %s is the number */
  return g_strdup_printf(_("%s N·m"), n);
}

/* A peak's value with its 95 % band when it has one, "12.3 N·m
 * (11.1–13.5)", in the band form of the report (ad_report_band_text). */
static char *format_peak(const AdResultsPeak *p)
{
  char *value = format_value(p->value, p->unit);
  if (!isfinite(p->lo) || !isfinite(p->hi))
    return value;
  g_autofree char *band = ad_report_band_numbers(p->lo, p->hi, unit_decimals(p->unit),
                                                 ad_format_number);
  char *out = g_strdup_printf("%s %s", value, band);
  g_free(value);
  return out;
}

static char *format_time(double t_s)
{
  g_autofree char *n = ad_format_number(t_s, 2);
  /* TRANSLATORS: a time in seconds of the trial; %s is the number with
   * the language's decimal separator */
  return g_strdup_printf(_("%s s"), n);
}

void ad_results_tables_fill(AdResultsTables *t, const AdAnalysisRecord *r, AdSex sex,
                            int age_years)
{
  gtk_list_store_clear(t->peaks);
  g_autoptr(GArray) peaks = ad_results_peaks(r);
  for (guint i = 0; i < peaks->len; i++) {
    const AdResultsPeak *p = &g_array_index(peaks, AdResultsPeak, i);
    g_autofree char *value = format_peak(p);
    g_autofree char *at = format_time(p->at_s);
    /* One reading of the norms for the window and the report: the same
     * reasons ("not a strength" for the hand speed), the same floor. */
    AdReportNorm norm;
    g_autofree char *name = g_strdup_printf("peak %s", p->series);
    ad_report_norm_for_peak(&norm, name, p->value, sex, age_years);
    /* TRANSLATORS: a percentage of the normative strength */
    g_autofree char *pct = norm.below_floor ? g_strdup(ad_report_floor_text())
                           : norm.found && isfinite(norm.percent)
                               ? g_strdup_printf(_("%.0f %%"), norm.percent)
                               : g_strdup("—");
    /* the data file's source in the window's language (ad-report-norms.h) */
    g_autofree char *source = norm.found    ? ad_report_data_text(norm.source)
                              : norm.reason ? g_strdup(norm.reason)
                                            : g_strdup(_("no norm"));
    /* The norm's spread as its source gives it (data/norms), or that it
     * gives none: never a made-up one. */
    g_autofree char *mean = ad_format_number(norm.mean_Nm, 1);
    g_autofree char *sd = ad_format_number(norm.sd_Nm, 1);
    g_autofree char *spread =
        !norm.found || !isfinite(norm.mean_Nm) ? g_strdup("—")
        : isfinite(norm.sd_Nm)
            /* TRANSLATORS: a normative moment, mean ± standard deviation, newton
             * metres; the numbers already have the decimal separator */
            ? g_strdup_printf(_("%s ± %s N·m"), mean, sd)
            /* TRANSLATORS: a normative moment whose source gives no spread, newton metres */
            : g_strdup_printf(_("%s N·m (no SD published)"), mean);
    gtk_list_store_insert_with_values(t->peaks, NULL, -1, PEAK_QUANTITY, p->quantity,
                                      PEAK_VALUE, value, PEAK_TIME, at, PEAK_PERCENT, pct,
                                      PEAK_NORM, spread, PEAK_SOURCE, source, -1);
  }
}

void ad_results_tables_fill_exclusions(AdResultsTables *t, AdDb *db, const AdAnalysisRecord *r)
{
  gtk_list_store_clear(t->exclusions);
  g_autoptr(GError) error = NULL;
  g_autoptr(GArray) ex = db ? ad_analysis_exclusions_get(db, r->id, &error) : NULL;
  if (!ex && error)
    g_warning("results: %s", error->message);
  for (guint i = 0; ex && i < ex->len; i++) {
    const AdStoredExclusion *e = &g_array_index(ex, AdStoredExclusion, i);
    g_autofree char *from = format_time(e->t_first_s), *to = format_time(e->t_last_s);
    g_autofree char *frames = g_strdup_printf("%lld", (long long)(e->last_frame - e->first_frame + 1));
    g_autofree char *why = ad_stored_exclusion_describe(e);
    gtk_list_store_insert_with_values(t->exclusions, NULL, -1, EXC_FROM, from, EXC_TO, to,
                                      EXC_FRAMES, frames, EXC_SEGMENT,
                                      ad_stored_exclusion_segment_label(e), EXC_CAUSE, why, -1);
  }
  gtk_stack_set_visible_child_name(t->exclusion_stack, ex && ex->len ? "table" : "none");
}

void ad_results_tables_fill_compare(AdResultsTables *t, const AdArmQuantity *q,
                                    GPtrArray *trials)
{
  gtk_list_store_clear(t->compare);
  const char *unit = "N·m";
  if (g_str_has_suffix(q->column, "_deg"))
    unit = "°";
  else if (g_str_has_suffix(q->column, "_m_s"))
    unit = "m/s";
  for (guint i = 0; trials && i < trials->len; i++) {
    const AdResultsTrial *tr = g_ptr_array_index(trials, i);
    double v = 0, at = 0;
    if (!ad_results_series_peak(tr->rec, q->series, q->series_scale, &v, &at))
      continue;
    g_autofree char *date = ad_format_date(tr->session_date);
    g_autofree char *value = format_value(v, unit);
    g_autofree char *when = format_time(at);
    gtk_list_store_insert_with_values(t->compare, NULL, -1, CMP_SESSION, date, CMP_TRIAL,
                                      tr->label, CMP_PEAK, value, CMP_TIME, when, -1);
  }
}

void ad_results_tables_fill_controls(AdResultsTables *t, GPtrArray *controls, const char *why)
{
  gtk_list_store_clear(t->controls);
  g_ptr_array_set_size(t->demand_names, 0);
  g_array_set_size(t->demand_values, 0);
  gtk_widget_queue_draw(t->demand_chart);
  if (!controls || controls->len == 0) {
    gtk_label_set_text(t->control_none,
                       why ? why : _("No car control has been assessed for this session."));
    gtk_stack_set_visible_child_name(t->control_stack, "none");
    return;
  }
  for (guint i = 0; i < controls->len; i++) {
    const AdReportControl *c = g_ptr_array_index(controls, i);
    if (c->other_arm) /* said under the table */
      continue;
    /* Symbol and word: never colour alone. */
    const char *reach = c->reachable                                ? _("● reachable")
                        : c->in_arm_range && isfinite(c->margin_mm) ? _("○ not reached yet")
                                                                    : _("✕ out of reach");
    /* TRANSLATORS: distance of a control inside (+) or outside (−) the workspace */
    g_autofree char *margin =
        isfinite(c->margin_mm)
            ? true_minus(g_strdup_printf(_("%+.0f mm"), unsigned_zero(c->margin_mm, 0)))
            : g_strdup("—");
    g_autofree char *ratio = NULL;
    if (c->failed)
      ratio = g_strdup(_("posture not found"));
    else if (isinf(c->ratio))
      ratio = g_strdup(_("never produced"));
    else if (isfinite(c->ratio))
    {
      /* TRANSLATORS: demand as a percentage of the capacity the patient showed */
      g_autofree char *pct = g_strdup_printf(_("%.0f %%"), 100 * c->ratio);
      g_autofree char *band = ad_report_control_band_text(c);
      ratio = band ? g_strdup_printf("%s %s", pct, band) : g_steal_pointer(&pct);
    } else
      ratio = g_strdup("—");
    const char *limit = c->limiting >= 0 ? ad_report_moment_label(c->limiting) : "—";
    gtk_list_store_insert_with_values(t->controls, NULL, -1, CTL_NAME, c->label, CTL_REACH,
                                      reach, CTL_MARGIN, margin, CTL_RATIO, ratio, CTL_LIMIT,
                                      limit, -1);
    if (!c->failed && c->limiting >= 0 && isfinite(c->demand_Nm)) {
      /* Produced: none where the table says "never produced" (a capacity
       * under core's counting floor, ratio ∞), not a sliver of a bar. */
      double v[2] = {c->demand_Nm,
                     !isinf(c->ratio) && c->capacity_Nm > 0 && isfinite(c->capacity_Nm)
                         ? c->capacity_Nm
                         : (double)NAN};
      g_ptr_array_add(t->demand_names, g_strdup(c->label));
      g_array_append_vals(t->demand_values, v, 2);
    }
  }
  gtk_widget_set_visible(t->demand_chart, t->demand_names->len > 0);
  g_autofree gchar *other = ad_report_controls_other_arm(controls);
  gtk_label_set_text(t->control_other, other ? other : "");
  gtk_widget_set_visible(GTK_WIDGET(t->control_other), other != NULL);
  gtk_stack_set_visible_child_name(t->control_stack, "table");
}
