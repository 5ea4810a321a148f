/* csv.h — reading comma-separated tables with a header line.
 *
 * Columns are found by name, never by position. Every error names the file,
 * the 1-based line and column and the reason, e.g.
 *   "K.csv:14: column 5 (x_2): 'abc' is not a number".
 * Blank lines and lines starting with '#' are skipped. Fields may be
 * surrounded by double quotes (a doubled quote inside stands for one).
 */
#ifndef ARMDYN_CSV_H
#define ARMDYN_CSV_H

#include <stddef.h>

#include "armdyn/status.h"

typedef struct AdCsv AdCsv;

/* Reads the whole file. Rows with a number of fields different from the
 * header are an AD_ERR_PARSE naming the line. On success *out owns the
 * table (free with ad_csv_free). */
AdStatus ad_csv_read(const char *path, AdCsv **out, AdError *err);

/* Same, from a NUL-terminated buffer; `name` is used in messages. */
AdStatus ad_csv_parse(const char *text, const char *name, AdCsv **out, AdError *err);

void ad_csv_free(AdCsv *csv);

size_t ad_csv_n_rows(const AdCsv *csv);
size_t ad_csv_n_cols(const AdCsv *csv);
const char *ad_csv_name(const AdCsv *csv);           /* file name given at read */
const char *ad_csv_header(const AdCsv *csv, size_t col);
/* Column index of `name` (exact, after trimming blanks), or -1. */
int ad_csv_find(const AdCsv *csv, const char *name);
/* Like ad_csv_find, but a missing column is an error naming the file. */
AdStatus ad_csv_require(const AdCsv *csv, const char *name, int *col, AdError *err);
/* 1-based line number in the file of data row `row`. */
long ad_csv_line(const AdCsv *csv, size_t row);
/* Raw text of a cell (trimmed, unquoted). */
const char *ad_csv_text(const AdCsv *csv, size_t row, size_t col);
/* The cell as a finite double. 'nan', 'inf', empty cells and trailing
 * garbage are errors naming file, line and column (err->line, err->column
 * are set too). */
AdStatus ad_csv_double(const AdCsv *csv, size_t row, size_t col, double *value, AdError *err);
/* The cell as an integer (base 10, no fraction). */
AdStatus ad_csv_long(const AdCsv *csv, size_t row, size_t col, long *value, AdError *err);
/* AD_ERR_PARSE for a cell the caller refuses: "<file>:<line>: column <n>
 * (<header>): '<text>' <what>" (what: "is not 0 or 1"), with err->line
 * and err->column set too. */
AdStatus ad_csv_cell_error(const AdCsv *csv, size_t row, size_t col, AdError *err,
                           const char *what);

#endif
