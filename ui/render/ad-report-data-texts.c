/* ad-report-data-texts.c — the shipped data files' words for people (the
 * car controls' labels of data/controls/compact-car.csv, the norms'
 * sources of data/norms/isometric.csv and factors.csv) in the report's
 * language. The files are read by the core, which has no gettext, and
 * they stay in English (their format is a contract); their texts are
 * listed here so that the catalogue translates them, and a text a user
 * wrote in a copy of the file is printed as written.
 * tests/ui/check-translations.sh fails when a file's text is missing
 * here. Part of the report renderer (ad-report-norms.h).
 */
#include "config.h"

#include "ad-report-norms.h"

#include <glib/gi18n.h>
#include <string.h>

static const char *const texts[] = {
    /* Translators: car controls of data/controls/compact-car.csv */
    N_("Steering rim with power assistance, right hand at 2 o'clock, turning right"),
    N_("Steering rim with power assistance, right hand at 2 o'clock, turning left"),
    N_("Steering rim with power assistance, left hand at 10 o'clock, turning right"),
    N_("Steering rim with power assistance, left hand at 10 o'clock, turning left"),
    N_("Steering rim without power assistance, right hand at 2 o'clock, turning right"),
    N_("Steering rim without power assistance, right hand at 2 o'clock, turning left"),
    N_("Steering rim without power assistance, left hand at 10 o'clock, turning right"),
    N_("Steering rim without power assistance, left hand at 10 o'clock, turning left"),
    N_("Push/pull hand control (right of the column): push forward to brake"),
    N_("Push/pull hand control (right of the column): pull back to accelerate"),
    N_("Parking brake lever between the seats: pull up"),
    N_("Automatic gear selector on the console: push forward"),
    N_("Automatic gear selector on the console: pull back"),
    N_("Indicator stalk left of the column: push down"),
    N_("Ignition key right of the column: turn clockwise"),
    /* Translators: sources of the norms, data/norms/isometric.csv; keep the
     * authors, journals and "REFERENCE §6" as they are */
    N_("Delp, Grierson & Buchanan 1996 (J Biomech 29:1371), 10 males, wrist flexion "
       "(REFERENCE §6); age of the sample taken as the reference"),
    N_("Delp, Grierson & Buchanan 1996 (J Biomech 29:1371), 10 males, wrist extension "
       "(REFERENCE §6); age of the sample taken as the reference"),
    N_("Delp, Grierson & Buchanan 1996 (J Biomech 29:1371), 10 males, radial deviation "
       "(REFERENCE §6); age of the sample taken as the reference"),
    N_("Delp, Grierson & Buchanan 1996 (J Biomech 29:1371), 10 males, ulnar deviation "
       "(REFERENCE §6); age of the sample taken as the reference"),
    N_("Forearm pronation, 500 adults, T-handle (REFERENCE §6; cf. Axelsson 2018); sexes "
       "pooled, age of the sample taken as the reference"),
    N_("Forearm supination, 500 adults, T-handle (REFERENCE §6; cf. Axelsson 2018); sexes "
       "pooled, age of the sample taken as the reference"),
    N_("Shoulder adductors, men (Clin Biomech 1989, REFERENCE §6); spread not given"),
    N_("Shoulder adductors, women (Clin Biomech 1989, REFERENCE §6); spread not given"),
    N_("Derived: adductors 48.0 N·m (men, Clin Biomech 1989) / the adduction:abduction ratio "
       "2:1 (REFERENCE §6)"),
    N_("Derived: adductors 28.8 N·m (women, Clin Biomech 1989) / the adduction:abduction ratio "
       "2:1 (REFERENCE §6)"),
    /* Translators: sources of the norms' factors, data/norms/factors.csv */
    /* xgettext:no-c-format */
    N_("Shoulder: women about 50 % of men (Clin Biomech 1989, REFERENCE §6)"),
    N_("Men 1.5-2 times women (REFERENCE §6): the middle, 1/1.75, taken"),
    N_("Danneskiold-Samsøe et al. 2009 (REFERENCE §6): reference at 25 y"),
    /* xgettext:no-c-format */
    N_("Danneskiold-Samsøe et al. 2009: at 75 y 54-89 % of the value at 25 (REFERENCE §6); the "
       "middle, 71.5 %, taken, linear from 25 y"),
};

/* The data files cite "REFERENCE §6", the project's own collection of
 * the figures (a document a patient or a clinician does not have): it is
 * left out, with the punctuation around it, the published source named
 * beside it kept ("(Clin Biomech 1989, REFERENCE §6)" → "(Clin Biomech
 * 1989)", "(REFERENCE §6; cf. Axelsson 2018)" → "(cf. Axelsson 2018)",
 * "women (REFERENCE §6): the middle" → "women: the middle"). */
static void drop_internal_citations(GString *s)
{
  static const char tag[] = "REFERENCE §";
  char *at;
  while ((at = strstr(s->str, tag)) != NULL) {
    gssize a = at - s->str, b = a + (gssize)strlen(tag);
    while (b < (gssize)s->len && (g_ascii_isdigit(s->str[b]) || s->str[b] == '.'))
      b++;
    if (a >= 1 && s->str[a - 1] == '(' && s->str[b] == ')') {
      a -= a >= 2 && s->str[a - 2] == ' ' ? 2 : 1; /* " (REFERENCE §6)" */
      b++;
    } else if (s->str[b] == ';' && s->str[b + 1] == ' ') {
      b += 2; /* "REFERENCE §6; " */
    } else if (a >= 2 && s->str[a - 2] == ',' && s->str[a - 1] == ' ') {
      a -= 2; /* ", REFERENCE §6" */
    }
    g_string_erase(s, a, b - a);
  }
}

gchar *ad_report_data_text(const char *text)
{
  if (!text)
    return NULL;
  /* A norm's source is its row's text and its factors' joined by "; ":
   * each whole text found is replaced by its translation. */
  GString *out = g_string_new(text);
  for (gsize k = 0; k < G_N_ELEMENTS(texts); k++) {
    const char *tr = _(texts[k]);
    if (strcmp(tr, texts[k]) != 0 && strstr(out->str, texts[k]))
      g_string_replace(out, texts[k], tr, 0);
  }
  drop_internal_citations(out);
  return g_string_free(out, FALSE);
}
