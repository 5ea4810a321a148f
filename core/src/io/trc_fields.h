/* trc_fields.h — private to core/src/io: the field splitting and header
 * look-ups of the TRC reader (trc_fields.c), used by trc_read.c. */
#ifndef ARMDYN_IO_TRC_FIELDS_H
#define ARMDYN_IO_TRC_FIELDS_H

#include <stddef.h>

/* Tab-separated fields of one line, trimmed of spaces, cut in place. */
typedef struct {
  char **f;
  size_t n, cap;
} Fields;

/* Fields of line separated by sep, each trimmed of spaces, cut in place
 * (the line is modified; fl->f points into it), trailing empty fields
 * dropped; -1 when out of memory. */
int ad_trc_split_tabs(Fields *fl, char *line, char sep);
/* Index of key among keys (case-insensitive), −1 when absent. */
long ad_trc_find_key(const Fields *keys, const char *key);
/* Metres per file unit (mm, cm, m), 0 for a unit not known. */
double ad_trc_unit_scale(const char *u);
/* The n_markers names of the Frame# line into names (pointers into fl);
 * -1 when the line does not hold exactly n_markers names. */
int ad_trc_collect_names(const Fields *fl, size_t n_markers, char **names);

#endif
