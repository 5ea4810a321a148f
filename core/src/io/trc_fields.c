/* trc_fields.c — the fields of a TRC file's lines (armdyn/trc.h): a line
 * cut in place at its separator (a tab, or a comma in files some
 * spreadsheets and scripts write), a header key looked up, a length unit
 * turned into metres, and the marker names of the Frame# line found in
 * either of the layouts writers use.
 *
 * Pipeline position: inside the TRC reader (trc_read.c), the door through
 * which reconstructed or imported 3D markers enter the analysis.
 */
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "trc_fields.h"

static char *trim(char *s)
{
  while (*s == ' ')
    s++;
  size_t n = strlen(s);
  while (n > 0 && s[n - 1] == ' ')
    s[--n] = '\0';
  return s;
}

/* Fields separated by sep: a tab, or a comma in files some spreadsheets and
 * scripts write (the separator after PathFileType decides). */
int ad_trc_split_tabs(Fields *fl, char *line, char sep)
{
  fl->n = 0;
  for (char *p = line;;) {
    char *tab = strchr(p, sep);
    if (tab)
      *tab = '\0';
    if (fl->n == fl->cap) {
      size_t cap = fl->cap ? fl->cap * 2 : 64;
      char **nf = realloc(fl->f, cap * sizeof *nf);
      if (!nf)
        return -1;
      fl->f = nf;
      fl->cap = cap;
    }
    fl->f[fl->n++] = trim(p);
    if (!tab)
      break;
    p = tab + 1;
  }
  /* Trailing empty fields (a tab at the end of the line) carry nothing. */
  while (fl->n > 0 && fl->f[fl->n - 1][0] == '\0')
    fl->n--;
  return 0;
}

long ad_trc_find_key(const Fields *keys, const char *key)
{
  for (size_t i = 0; i < keys->n; i++)
    if (strcasecmp(keys->f[i], key) == 0)
      return (long)i;
  return -1;
}

/* Metres per file unit, or 0 for a unit we do not know. */
double ad_trc_unit_scale(const char *u)
{
  if (strcasecmp(u, "mm") == 0)
    return 1e-3;
  if (strcasecmp(u, "cm") == 0)
    return 1e-2;
  if (strcasecmp(u, "m") == 0)
    return 1.0;
  return 0.0;
}


/* Marker names of the Frame# line: normally at fields 2, 5, 8 … with two
 * empty fields after each; some writers put them one per field. */
int ad_trc_collect_names(const Fields *fl, size_t n_markers, char **names)
{
  int positional = fl->n >= 2 + 3 * (n_markers - 1) + 1;
  for (size_t m = 0; positional && m < n_markers; m++)
    if (fl->f[2 + 3 * m][0] == '\0')
      positional = 0;
  if (positional) {
    for (size_t k = 2; k < fl->n; k++)
      if (fl->f[k][0] != '\0' && ((k - 2) % 3 != 0 || (k - 2) / 3 >= n_markers))
        positional = 0;
  }
  if (positional) {
    for (size_t m = 0; m < n_markers; m++)
      names[m] = fl->f[2 + 3 * m];
    return 0;
  }
  size_t m = 0;
  for (size_t k = 2; k < fl->n; k++) {
    if (fl->f[k][0] == '\0')
      continue;
    if (m == n_markers)
      return -1;
    names[m++] = fl->f[k];
  }
  return m == n_markers ? 0 : -1;
}
