/* textfile.h — private helpers of core/src/io: whole-file reading and line
 * splitting shared by the TRC, calib.ini and point-table readers, and the
 * C-locale number reading and writing of every file. Not a public API. */
#ifndef ARMDYN_IO_TEXTFILE_H
#define ARMDYN_IO_TEXTFILE_H

#include <stddef.h>
#include <stdio.h>

#include "armdyn/status.h"

/* Reads the whole file into a NUL-terminated buffer *out (free()). A NUL
 * byte inside the file is an AD_ERR_PARSE; AD_ERR_IO, AD_ERR_NOMEM. */
AdStatus ad_io_read_text(const char *path, char **out, size_t *len, AdError *err);

/* Cuts the next line off *cursor in place (the '\n' and a trailing '\r'
 * are removed) and advances *cursor; returns NULL at the end of text. */
char *ad_io_next_line(char **cursor);

/* 1 when s holds nothing but spaces and tabs. */
int ad_io_is_blank(const char *s);

/* A malloc'ed copy of the NUL-terminated text (for the parsers, which cut
 * lines in place); NULL when out of memory. */
char *ad_io_copy_text(const char *text);

/* Sets err to AD_ERR_PARSE with "name:line: reason" (line > 0) or
 * "name: reason", and err->line to line (or -1); returns AD_ERR_PARSE. */
__attribute__((format(printf, 4, 5)))
AdStatus ad_io_parse_error(AdError *err, const char *name, long line, const char *fmt, ...);

/* strtod and fprintf in the C locale ('.' is the decimal point) whatever
 * the process' LC_NUMERIC: a file is read and written the same in every
 * language (the GUI runs under the user's locale, it_IT.UTF-8 has a
 * decimal comma). Thread-safe (uselocale is per thread); errno as strtod
 * leaves it. Every number of core/src/io goes through these two. */
double ad_io_strtod(const char *s, char **end);
__attribute__((format(printf, 2, 3)))
int ad_io_fprintf(FILE *f, const char *fmt, ...);

/* Parses the whole of s (leading and trailing blanks allowed) as a finite
 * double; returns 0 on success, -1 otherwise. */
int ad_io_parse_double(const char *s, double *value);

/* Same for a base-10 long. */
int ad_io_parse_long(const char *s, long *value);

/* Finds two equal strings among s[0..n): returns 1 with their indices in
 * *first < *second (the pair that sorts first), 0 when all differ or when
 * out of memory (*nomem then 1). O(n log n). */
int ad_io_find_duplicate(char *const *s, size_t n, size_t *first, size_t *second, int *nomem);

#endif
