/* ad-patient-dialog.c — create or edit a patient with inline validation.
 *
 * The rules are the store's (db/ad-patient.h), so the dialog and
 * `armdyn-cli patient add` refuse the same values with the same sentence;
 * the dialog only adds the messages for text that is not a number at all
 * and for a sex not chosen yet. A field's message appears once the field
 * has been edited, so a fresh form is not a wall of red.
 */
#include "config.h"

#include "ad-patient-dialog.h"

#include "ad-date-field.h"
#include "ad-format.h"

#include <glib/gi18n.h>
#include <math.h>
#include <stdio.h>

typedef struct {
  AdPatientField field;
  GtkWidget *input;  /* the entry or combo the person edits */
  GtkLabel *error;   /* the line under it */
  gboolean touched;  /* edited since the dialog opened */
} Field;

enum { FIELD_NAME, FIELD_CODE, FIELD_BIRTH, FIELD_SEX, FIELD_MASS, FIELD_HEIGHT,
       FIELD_DIAGNOSIS, FIELD_CONSENT, N_FIELDS };

struct _AdPatientDialog {
  GtkDialog parent_instance;

  GtkEntry *name_entry, *code_entry, *birth_entry, *mass_entry, *height_entry;
  GtkEntry *diagnosis_entry, *consent_entry;
  GtkComboBoxText *sex_combo, *dominant_combo, *affected_combo;
  GtkTextView *notes_view;
  GtkCheckButton *consent_check;
  GtkLabel *name_error, *code_error, *birth_error, *sex_error, *mass_error, *height_error;
  GtkLabel *diagnosis_error, *consent_error;
  GtkWidget *save_button;
  GtkCalendar *birth_calendar;
  GtkPopover *birth_popover;

  Field fields[N_FIELDS];
  gint64 patient_id; /* 0 for a new patient */
  AdPatient *original; /* read-only fields kept for editing, may be NULL */
  gboolean valid;
  gchar *problem[N_FIELDS]; /* the store's message of each field, owned */
};

G_DEFINE_FINAL_TYPE(AdPatientDialog, ad_patient_dialog, GTK_TYPE_DIALOG)

static char *entry_text_or_null(GtkEntry *e)
{
  const char *t = gtk_entry_get_text(e);
  return t && *t ? g_strdup(t) : NULL;
}

/* The form as a patient. Numbers that do not parse are left NAN and
 * `*mass_ok`/`*height_ok` say so; `*sex_ok` is FALSE while no sex is chosen. */
static AdPatient *form_to_patient(AdPatientDialog *self, gboolean *mass_ok, gboolean *height_ok,
                                  gboolean *sex_ok)
{
  AdPatient *p = self->original ? ad_patient_copy(self->original) : ad_patient_new();
  p->id = self->patient_id;
  g_free(p->name);
  p->name = g_strdup(gtk_entry_get_text(self->name_entry));
  g_free(p->code);
  p->code = entry_text_or_null(self->code_entry);
  g_free(p->birth_date);
  p->birth_date = ad_date_field_value(self->birth_entry);

  const char *sex = gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->sex_combo));
  *sex_ok = sex != NULL;
  p->sex = g_strcmp0(sex, "M") == 0 ? AD_SEX_MALE : AD_SEX_FEMALE;

  *mass_ok = ad_parse_number(gtk_entry_get_text(self->mass_entry), &p->mass_kg);
  if (!*mass_ok)
    p->mass_kg = NAN;
  *height_ok = ad_parse_number(gtk_entry_get_text(self->height_entry), &p->height_m);
  if (!*height_ok)
    p->height_m = NAN;

  AdPatientSide side = AD_PATIENT_SIDE_UNSPECIFIED;
  if (!ad_side_from_string(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->dominant_combo)),
                           &side))
    side = AD_PATIENT_SIDE_UNSPECIFIED;
  p->dominant_side = side;
  side = AD_PATIENT_SIDE_UNSPECIFIED;
  if (!ad_side_from_string(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->affected_combo)),
                           &side))
    side = AD_PATIENT_SIDE_UNSPECIFIED;
  p->affected_side = side;

  g_free(p->diagnosis);
  p->diagnosis = entry_text_or_null(self->diagnosis_entry);
  GtkTextBuffer *buf = gtk_text_view_get_buffer(self->notes_view);
  GtkTextIter a, b;
  gtk_text_buffer_get_bounds(buf, &a, &b);
  g_free(p->notes);
  p->notes = gtk_text_buffer_get_text(buf, &a, &b, FALSE);
  if (p->notes && !*p->notes)
    g_clear_pointer(&p->notes, g_free);

  p->consent = gtk_toggle_button_get_active(GTK_TOGGLE_BUTTON(self->consent_check));
  g_free(p->consent_date);
  p->consent_date = p->consent ? ad_date_field_value(self->consent_entry) : NULL;
  if (p->consent_date && !*p->consent_date)
    g_clear_pointer(&p->consent_date, g_free);
  return p;
}

static void show_field_error(Field *f, const char *message)
{
  GtkStyleContext *ctx = gtk_widget_get_style_context(f->input);
  GtkStyleContext *label_ctx = gtk_widget_get_style_context(GTK_WIDGET(f->error));
  /* A blank choice has no placeholder text to say it is wanted: before it
   * is touched its reason shows as a quiet hint, not as an error. */
  gboolean hint = message && !f->touched && GTK_IS_COMBO_BOX(f->input) &&
                  f->field == AD_PATIENT_FIELD_SEX;
  if (hint) { /* not in the error colour: dimmed red still reads as an error */
    gtk_label_set_text(f->error, message);
    gtk_widget_show(GTK_WIDGET(f->error));
    gtk_style_context_remove_class(label_ctx, "ad-field-error");
    gtk_style_context_add_class(label_ctx, "dim-label");
    gtk_style_context_remove_class(ctx, "error");
    return;
  }
  gtk_style_context_remove_class(label_ctx, "dim-label");
  gtk_style_context_add_class(label_ctx, "ad-field-error");
  if (message && f->touched) {
    gtk_label_set_text(f->error, message);
    gtk_widget_show(GTK_WIDGET(f->error));
    gtk_style_context_add_class(ctx, "error");
    /* A screen reader reads the reason with the field. */
    AtkObject *acc = gtk_widget_get_accessible(f->input);
    if (acc)
      atk_object_set_description(acc, message);
  } else {
    gtk_label_set_text(f->error, "");
    gtk_widget_hide(GTK_WIDGET(f->error));
    gtk_style_context_remove_class(ctx, "error");
  }
}

/* What is wrong with field i of the form, or NULL. The text stays valid
 * until the next call (it may live in self->problem). */
static const char *first_problem(AdPatientDialog *self, const AdPatient *p, int i,
                                 gboolean mass_ok, gboolean height_ok, gboolean sex_ok)
{
  if (i == FIELD_MASS && !mass_ok)
    return _("Enter the body mass as a number of kilograms, e.g. 72.5.");
  if (i == FIELD_HEIGHT && !height_ok)
    return _("Enter the height as a number of metres, e.g. 1.68.");
  if (i == FIELD_SEX && !sex_ok)
    return _("Choose the sex: it selects the anthropometric tables.");
  GtkEntry *date = i == FIELD_BIRTH                   ? self->birth_entry
                   : i == FIELD_CONSENT && p->consent ? self->consent_entry
                                                      : NULL;
  /* a date the store would refuse in ISO words (the command line's) */
  g_autofree char *wrong =
      date ? ad_date_field_problem(date, i == FIELD_BIRTH ? _("Birth date") : _("Consent date"))
           : NULL;
  if (wrong) {
    g_free(self->problem[i]);
    self->problem[i] = g_steal_pointer(&wrong);
    return self->problem[i];
  }
  g_autoptr(GError) error = NULL;
  if (ad_patient_validate_field(p, self->fields[i].field, &error))
    return NULL;
  g_free(self->problem[i]);
  self->problem[i] = g_strdup(error ? error->message : _("This value is not valid."));
  return self->problem[i];
}

static void validate(AdPatientDialog *self)
{
  gboolean mass_ok, height_ok, sex_ok;
  g_autoptr(AdPatient) p = form_to_patient(self, &mass_ok, &height_ok, &sex_ok);
  gboolean all_valid = TRUE;
  g_autofree char *why = NULL; /* why Save is insensitive: the first problem */
  for (int i = 0; i < N_FIELDS; i++) {
    Field *f = &self->fields[i];
    const char *message = first_problem(self, p, i, mass_ok, height_ok, sex_ok);
    if (message && all_valid)
      /* Translators: tooltip of the insensitive Save button; %s is the
       * sentence that says what is missing or wrong. */
      why = g_strdup_printf(_("Not ready to save: %s"), message);
    if (message)
      all_valid = FALSE;
    show_field_error(f, message);
  }
  self->valid = all_valid;
  gtk_widget_set_sensitive(self->save_button, all_valid);
  /* Shown on hover of the insensitive button. */
  gtk_widget_set_tooltip_text(self->save_button, why);
}

static void on_field_changed(AdPatientDialog *self, GtkWidget *widget)
{
  for (int i = 0; i < N_FIELDS; i++)
    if (self->fields[i].input == widget)
      self->fields[i].touched = TRUE;
  validate(self);
}

static void on_consent_toggled(AdPatientDialog *self, GtkToggleButton *check)
{
  gboolean on = gtk_toggle_button_get_active(check);
  gtk_widget_set_sensitive(GTK_WIDGET(self->consent_entry), on);
  if (on)
    ad_date_field_propose_today(self->consent_entry);
  self->fields[FIELD_CONSENT].touched = TRUE;
  validate(self);
}

/* The calendar opens on the date typed so far (or 1960 when there is none:
 * most patients are adults), and a double click writes the day back. */
static void on_birth_button_toggled(AdPatientDialog *self, GtkToggleButton *button)
{
  if (gtk_toggle_button_get_active(button))
    ad_date_field_show_in_calendar(self->birth_entry, self->birth_calendar, 1960);
}

static void on_birth_day_chosen(AdPatientDialog *self, GtkCalendar *calendar)
{
  ad_date_field_set_from_calendar(self->birth_entry, calendar);
  gtk_popover_popdown(self->birth_popover);
}

static void ad_patient_dialog_finalize(GObject *object)
{
  AdPatientDialog *self = AD_PATIENT_DIALOG(object);
  ad_patient_free(self->original);
  for (int i = 0; i < N_FIELDS; i++)
    g_free(self->problem[i]);
  G_OBJECT_CLASS(ad_patient_dialog_parent_class)->finalize(object);
}

static void ad_patient_dialog_class_init(AdPatientDialogClass *klass)
{
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  G_OBJECT_CLASS(klass)->finalize = ad_patient_dialog_finalize;
  gtk_widget_class_set_template_from_resource(wc, APP_RESOURCE_PATH "/ui/ad-patient-dialog.ui");
#define BIND(name) gtk_widget_class_bind_template_child(wc, AdPatientDialog, name)
  BIND(name_entry);
  BIND(code_entry);
  BIND(birth_entry);
  BIND(mass_entry);
  BIND(height_entry);
  BIND(diagnosis_entry);
  BIND(consent_entry);
  BIND(sex_combo);
  BIND(dominant_combo);
  BIND(affected_combo);
  BIND(notes_view);
  BIND(consent_check);
  BIND(name_error);
  BIND(code_error);
  BIND(birth_error);
  BIND(sex_error);
  BIND(mass_error);
  BIND(height_error);
  BIND(diagnosis_error);
  BIND(consent_error);
  BIND(save_button);
  BIND(birth_calendar);
  BIND(birth_popover);
#undef BIND
  gtk_widget_class_bind_template_callback(wc, on_field_changed);
  gtk_widget_class_bind_template_callback(wc, on_consent_toggled);
  gtk_widget_class_bind_template_callback(wc, on_birth_button_toggled);
  gtk_widget_class_bind_template_callback(wc, on_birth_day_chosen);
}

static void ad_patient_dialog_init(AdPatientDialog *self)
{
  gtk_widget_init_template(GTK_WIDGET(self));
  const struct {
    AdPatientField field;
    GtkWidget *input;
    GtkLabel *error;
  } map[N_FIELDS] = {
      [FIELD_NAME] = {AD_PATIENT_FIELD_NAME, GTK_WIDGET(self->name_entry), self->name_error},
      [FIELD_CODE] = {AD_PATIENT_FIELD_CODE, GTK_WIDGET(self->code_entry), self->code_error},
      [FIELD_BIRTH] = {AD_PATIENT_FIELD_BIRTH_DATE, GTK_WIDGET(self->birth_entry),
                       self->birth_error},
      [FIELD_SEX] = {AD_PATIENT_FIELD_SEX, GTK_WIDGET(self->sex_combo), self->sex_error},
      [FIELD_MASS] = {AD_PATIENT_FIELD_MASS, GTK_WIDGET(self->mass_entry), self->mass_error},
      [FIELD_HEIGHT] = {AD_PATIENT_FIELD_HEIGHT, GTK_WIDGET(self->height_entry),
                        self->height_error},
      [FIELD_DIAGNOSIS] = {AD_PATIENT_FIELD_DIAGNOSIS, GTK_WIDGET(self->diagnosis_entry),
                           self->diagnosis_error},
      [FIELD_CONSENT] = {AD_PATIENT_FIELD_CONSENT, GTK_WIDGET(self->consent_entry),
                         self->consent_error},
  };
  for (int i = 0; i < N_FIELDS; i++)
    self->fields[i] = (Field){map[i].field, map[i].input, map[i].error, FALSE};
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->dominant_combo), "");
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->affected_combo), "");
  gtk_dialog_set_default_response(GTK_DIALOG(self), GTK_RESPONSE_ACCEPT);
  /* the dates' format, as the window writes dates ("GG/MM/AAAA") */
  g_autofree char *form = ad_date_placeholder();
  gtk_entry_set_placeholder_text(self->birth_entry, form);
  gtk_entry_set_placeholder_text(self->consent_entry, form);
}

static void fill_from(AdPatientDialog *self, const AdPatient *p)
{
  gtk_entry_set_text(self->name_entry, p->name ? p->name : "");
  gtk_entry_set_text(self->code_entry, p->code ? p->code : "");
  g_autofree char *birth = p->birth_date && *p->birth_date ? ad_format_date(p->birth_date) : NULL;
  gtk_entry_set_text(self->birth_entry, birth ? birth : "");
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->sex_combo),
                              p->sex == AD_SEX_MALE ? "M" : "F");
  /* %g keeps what was typed (72.5, not 72.500000), in the language's
   * notation (72,5 in Italian), which ad_parse_number reads back. */
  g_autofree char *mass = ad_format_number_g(p->mass_kg, 6);
  g_autofree char *height = ad_format_number_g(p->height_m, 6);
  gtk_entry_set_text(self->mass_entry, mass);
  gtk_entry_set_text(self->height_entry, height);
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->dominant_combo),
                              ad_side_to_string(p->dominant_side));
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->affected_combo),
                              ad_side_to_string(p->affected_side));
  gtk_entry_set_text(self->diagnosis_entry, p->diagnosis ? p->diagnosis : "");
  gtk_text_buffer_set_text(gtk_text_view_get_buffer(self->notes_view), p->notes ? p->notes : "",
                           -1);
  g_autofree char *consent =
      p->consent_date && *p->consent_date ? ad_format_date(p->consent_date) : NULL;
  gtk_entry_set_text(self->consent_entry, consent ? consent : "");
  gtk_toggle_button_set_active(GTK_TOGGLE_BUTTON(self->consent_check), p->consent);
}

AdPatientDialog *ad_patient_dialog_new(GtkWindow *parent, const AdPatient *patient)
{
  AdPatientDialog *self = g_object_new(AD_TYPE_PATIENT_DIALOG, "use-header-bar", TRUE,
                                       "transient-for", parent, NULL);
  if (patient) {
    gtk_window_set_title(GTK_WINDOW(self), _("Edit Patient"));
    self->original = ad_patient_copy(patient);
    self->patient_id = patient->id;
    fill_from(self, patient);
    for (int i = 0; i < N_FIELDS; i++)
      self->fields[i].touched = TRUE;
  } else {
    gtk_window_set_title(GTK_WINDOW(self), _("New Patient"));
  }
  validate(self);
  gtk_widget_grab_focus(GTK_WIDGET(self->name_entry));
  return self;
}

AdPatient *ad_patient_dialog_get_patient(AdPatientDialog *self)
{
  g_return_val_if_fail(AD_IS_PATIENT_DIALOG(self), NULL);
  gboolean a, b, c;
  return form_to_patient(self, &a, &b, &c);
}

gboolean ad_patient_dialog_is_valid(AdPatientDialog *self)
{
  g_return_val_if_fail(AD_IS_PATIENT_DIALOG(self), FALSE);
  return self->valid;
}

static Field *find_field(AdPatientDialog *self, AdPatientField field)
{
  for (int i = 0; i < N_FIELDS; i++)
    if (self->fields[i].field == field)
      return &self->fields[i];
  return NULL;
}

const char *ad_patient_dialog_get_field_error(AdPatientDialog *self, AdPatientField field)
{
  g_return_val_if_fail(AD_IS_PATIENT_DIALOG(self), NULL);
  Field *f = find_field(self, field);
  if (!f || !gtk_widget_get_visible(GTK_WIDGET(f->error)))
    return NULL;
  return gtk_label_get_text(f->error);
}

void ad_patient_dialog_set_field_error(AdPatientDialog *self, AdPatientField field,
                                       const char *message)
{
  g_return_if_fail(AD_IS_PATIENT_DIALOG(self));
  Field *f = find_field(self, field);
  if (!f)
    f = &self->fields[FIELD_NAME];
  f->touched = TRUE;
  show_field_error(f, message);
  gtk_widget_grab_focus(f->input);
}
