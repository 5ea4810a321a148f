/* ad-text.c — text rules of the store: the accent-, case- and
 * punctuation-insensitive search key, side names, and the validation helpers that name the field
 * in their message. No SQL here.
 */
#include "ad-db-private.h"
#include "ad-patient.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Letters that Unicode does not decompose into a base letter + accent,
 * but that a person typing without accents writes as these (lower case:
 * they are looked up after case folding). */
static const char *fold_special(gunichar c)
{
  switch (c) {
  case 0x00E6: return "ae"; /* æ */
  case 0x00F0: return "d";  /* ð */
  case 0x00F8: return "o";  /* ø */
  case 0x00FE: return "th"; /* þ */
  case 0x0111: return "d";  /* đ */
  case 0x0127: return "h";  /* ħ */
  case 0x0131: return "i";  /* dotless ı */
  case 0x0142: return "l";  /* ł */
  case 0x0153: return "oe"; /* œ */
  case 0x0167: return "t";  /* ŧ */
  default: return NULL;
  }
}

gchar *ad_text_fold(const char *text)
{
  if (!text || !g_utf8_validate(text, -1, NULL))
    return g_strdup("");
  /* Fold case first (ß → ss, İ → i + dot), then decompose and drop every
   * combining mark, so "É", "é" and "e\u0301" all become "e". */
  gchar *folded = g_utf8_casefold(text, -1);
  gchar *nfkd = g_utf8_normalize(folded, -1, G_NORMALIZE_NFKD);
  g_free(folded);
  GString *out = g_string_sized_new(strlen(nfkd));
  for (const gchar *q = nfkd; *q; q = g_utf8_next_char(q)) {
    gunichar c = g_utf8_get_char(q);
    switch (g_unichar_type(c)) {
    case G_UNICODE_NON_SPACING_MARK:
    case G_UNICODE_SPACING_MARK:
    case G_UNICODE_ENCLOSING_MARK:
    /* Punctuation is typed or left out at will (O'Brien, O’Brien,
     * OBrien; Anna-Maria; R-77): the key has none. */
    case G_UNICODE_CONNECT_PUNCTUATION:
    case G_UNICODE_DASH_PUNCTUATION:
    case G_UNICODE_CLOSE_PUNCTUATION:
    case G_UNICODE_FINAL_PUNCTUATION:
    case G_UNICODE_INITIAL_PUNCTUATION:
    case G_UNICODE_OTHER_PUNCTUATION:
    case G_UNICODE_OPEN_PUNCTUATION:
      continue;
    default:
      break;
    }
    const char *rep = fold_special(c);
    if (rep)
      g_string_append(out, rep);
    else
      g_string_append_unichar(out, c);
  }
  g_free(nfkd);
  return g_string_free(out, FALSE);
}

const char *ad_sex_to_string(AdSex sex)
{
  return sex == AD_SEX_MALE ? "M" : "F";
}

gboolean ad_sex_from_string(const char *text, AdSex *sex)
{
  if (text && g_ascii_strcasecmp(text, "M") == 0)
    *sex = AD_SEX_MALE;
  else if (text && g_ascii_strcasecmp(text, "F") == 0)
    *sex = AD_SEX_FEMALE;
  else
    return FALSE;
  return TRUE;
}

const char *ad_side_to_string(AdPatientSide side)
{
  switch (side) {
  case AD_PATIENT_SIDE_LEFT: return "left";
  case AD_PATIENT_SIDE_RIGHT: return "right";
  case AD_PATIENT_SIDE_BOTH: return "both";
  case AD_PATIENT_SIDE_NONE: return "none";
  case AD_PATIENT_SIDE_UNSPECIFIED: break;
  }
  return "";
}

gboolean ad_side_from_string(const char *text, AdPatientSide *side)
{
  static const AdPatientSide all[] = {AD_PATIENT_SIDE_LEFT, AD_PATIENT_SIDE_RIGHT, AD_PATIENT_SIDE_BOTH, AD_PATIENT_SIDE_NONE};
  if (!text || !*text) {
    *side = AD_PATIENT_SIDE_UNSPECIFIED;
    return TRUE;
  }
  for (gsize i = 0; i < G_N_ELEMENTS(all); i++)
    if (g_ascii_strcasecmp(text, ad_side_to_string(all[i])) == 0) {
      *side = all[i];
      return TRUE;
    }
  return FALSE;
}

gboolean ad_db_check_text(const char *text, gboolean required, const char *field, GError **error)
{
  if (!text || !*text) {
    if (!required)
      return TRUE;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("%s is required."), field);
    return FALSE;
  }
  gsize n = strlen(text);
  if (n > AD_TEXT_MAX_BYTES) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("%s is too long (%zu bytes, at most %d)."), field, n, AD_TEXT_MAX_BYTES);
    return FALSE;
  }
  if (!g_utf8_validate(text, (gssize)n, NULL)) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("%s is not valid UTF-8 text."), field);
    return FALSE;
  }
  if (required) {
    /* A name made only of spaces is no name. */
    gboolean blank = TRUE;
    for (const gchar *q = text; *q && blank; q = g_utf8_next_char(q))
      blank = g_unichar_isspace(g_utf8_get_char(q));
    if (blank) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("%s is required."), field);
      return FALSE;
    }
  }
  return TRUE;
}

const char *ad_db_date_format(void)
{
  /* Translators: how a date is shown (strftime format), with the year in
   * four digits: "%d/%m/%Y" in Italian. Only %d, %m, %Y and the
   * characters between them: the forms read dates back in this format. */
  return _("%Y-%m-%d");
}

gboolean ad_db_parse_iso_day(const char *iso, GDate *date)
{
  gboolean shape = iso && strlen(iso) == 10 && iso[4] == '-' && iso[7] == '-';
  for (int i = 0; shape && i < 10; i++)
    if (i != 4 && i != 7)
      shape = g_ascii_isdigit(iso[i]);
  if (!shape)
    return FALSE;
  int y = atoi(iso), m = atoi(iso + 5), d = atoi(iso + 8);
  if (y < 1 || !g_date_valid_dmy((GDateDay)d, (GDateMonth)m, (GDateYear)y))
    return FALSE;
  /* A calendar day needs no time zone: GDate is much cheaper than
   * GDateTime, which matters when a list shows a thousand rows. */
  g_date_clear(date, 1);
  g_date_set_dmy(date, (GDateDay)d, (GDateMonth)m, (GDateYear)y);
  return TRUE;
}

gboolean ad_db_date_is_future(const char *iso, char today[11])
{
  GDateTime *now = g_date_time_new_now_local();
  g_autofree gchar *t = g_date_time_format(now, "%Y-%m-%d");
  g_date_time_unref(now);
  g_strlcpy(today, t, 11);
  GDate date;
  /* same fixed-width form: text order = date order */
  return ad_db_parse_iso_day(iso, &date) && strcmp(iso, today) > 0;
}

gchar *ad_db_format_date(const char *iso_date)
{
  GDate date;
  if (!ad_db_parse_iso_day(iso_date, &date))
    return g_strdup(iso_date ? iso_date : "");
  char buf[64];
  if (g_date_strftime(buf, sizeof buf, ad_db_date_format(), &date) == 0)
    return g_strdup(iso_date);
  return g_strdup(buf);
}

gboolean ad_db_check_date(const char *date, gboolean required, gboolean not_future,
                          const char *field, GError **error)
{
  if (!date || !*date) {
    if (!required)
      return TRUE;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("%s is required."), field);
    return FALSE;
  }
  GDate day;
  if (!ad_db_parse_iso_day(date, &day)) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("%s must be a calendar date written YYYY-MM-DD (got \"%s\")."), field, date);
    return FALSE;
  }
  char today[11];
  if (not_future && ad_db_date_is_future(date, today)) {
    /* both days as the store and the command line write them (ISO); the
     * window's forms say it in the window's format before the store does */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("%s cannot be in the future (%s is after today, %s)."), field, date, today);
    return FALSE;
  }
  return TRUE;
}

/* A limit in a message: "%g" with the language's decimal separator (the
 * translation's, as the window and the report show numbers: "0,5" in
 * Italian), whatever LC_NUMERIC. */
static gchar *number_text(double v)
{
  char buf[G_ASCII_DTOSTR_BUF_SIZE];
  g_ascii_formatd(buf, sizeof buf, "%g", v);
  /* Translators: the decimal separator of numbers in the printed report */
  const char *sep = C_("decimal separator", ".");
  GString *s = g_string_new(NULL);
  for (const char *p = buf; *p; p++) {
    if (*p == '.')
      g_string_append(s, sep);
    else
      g_string_append_c(s, *p);
  }
  return g_string_free(s, FALSE);
}

gboolean ad_db_check_finite_range(double v, double lo, double hi, const char *field,
                                  const char *unit, GError **error)
{
  if (isfinite(v) && v >= lo && v <= hi)
    return TRUE;
  g_autofree gchar *lo_s = number_text(lo), *hi_s = number_text(hi);
  /* Translators: "Body mass must be between 20 and 250 kg."; the limits
   * are already written with the decimal separator of the language */
  g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("%s must be between %s and %s %s."),
              field, lo_s, hi_s, unit);
  return FALSE;
}
