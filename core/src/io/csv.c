/* csv.c — the header-and-rows tables every command reads (kinematics,
 * cube definitions, clicked points, tracks). See csv.h. */
#include "armdyn/csv.h"

#include "textfile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct AdCsv {
  char *name;     /* file name for messages */
  size_t n_cols;
  size_t n_rows;
  char **header;  /* n_cols */
  char **cells;   /* n_rows × n_cols, row-major; point into owned strings */
  long *lines;    /* n_rows: 1-based line numbers */
  long header_line;
  char *storage;  /* one buffer owning every cell */
};

/* Splits one line in place into fields; returns the count, or -1 for an
 * unterminated quote. fields may be NULL to count only (then the line is
 * not modified). */
static long split_line(char *line, char **fields, size_t max)
{
  long n = 0;
  char *p = line;
  for (;;) {
    while (*p == ' ' || *p == '\t')
      p++;
    char *start = p, *w = p;
    if (*p == '"') {
      p++;
      for (;;) {
        if (*p == '\0')
          return -1;
        if (*p == '"' && p[1] == '"') {
          if (fields) *w = '"';
          w++;
          p += 2;
        } else if (*p == '"') {
          p++;
          break;
        } else {
          if (fields) *w = *p;
          w++;
          p++;
        }
      }
      while (*p == ' ' || *p == '\t')
        p++;
      if (*p != ',' && *p != '\0')
        return -1;
    } else {
      while (*p != ',' && *p != '\0')
        p++;
      w = p;
      while (w > start && (w[-1] == ' ' || w[-1] == '\t'))
        w--;
    }
    char sep = *p;
    if (fields && (size_t)n < max) {
      fields[n] = start;
      *w = '\0';
    }
    n++;
    if (sep == '\0')
      break;
    p++;
  }
  return n;
}

static int skip_line(const char *s)
{
  while (*s == ' ' || *s == '\t')
    s++;
  return *s == '\0' || *s == '#';
}

AdStatus ad_csv_parse(const char *text, const char *name, AdCsv **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  AdCsv *csv = calloc(1, sizeof *csv);
  if (!csv)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
  csv->name = ad_io_copy_text(name);
  csv->storage = ad_io_copy_text(text);
  if (!csv->name || !csv->storage) {
    ad_csv_free(csv);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
  }

  /* Cut into lines, remembering their numbers; strip CR of CRLF files. */
  size_t cap = 64, n_lines = 0;
  char **lines = malloc(cap * sizeof *lines);
  long *numbers = malloc(cap * sizeof *numbers);
  AdStatus st = AD_OK;
  if (!lines || !numbers) {
    st = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
    goto done;
  }
  long lineno = 0;
  for (char *p = csv->storage; *p;) {
    char *eol = strchr(p, '\n');
    char *next = eol ? eol + 1 : p + strlen(p);
    if (eol)
      *eol = '\0';
    size_t len = strlen(p);
    if (len > 0 && p[len - 1] == '\r')
      p[len - 1] = '\0';
    lineno++;
    if (!skip_line(p)) {
      if (n_lines == cap) {
        cap *= 2;
        char **nl = realloc(lines, cap * sizeof *lines);
        long *nn = nl ? realloc(numbers, cap * sizeof *numbers) : NULL;
        if (nl) lines = nl;
        if (nn) numbers = nn;
        if (!nl || !nn) {
          st = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
          goto done;
        }
      }
      lines[n_lines] = p;
      numbers[n_lines] = lineno;
      n_lines++;
    }
    p = next;
  }
  if (n_lines == 0) {
    st = ad_error_set(err, AD_ERR_PARSE, "%s: the file is empty (no header line)", name);
    goto done;
  }
  long nc = split_line(lines[0], NULL, 0);
  if (nc <= 0) {
    st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: unterminated quote in the header", name, numbers[0]);
    goto done;
  }
  csv->n_cols = (size_t)nc;
  csv->header_line = numbers[0];
  csv->n_rows = n_lines - 1;
  csv->header = malloc(csv->n_cols * sizeof *csv->header);
  csv->cells = malloc((csv->n_rows * csv->n_cols + 1) * sizeof *csv->cells);
  csv->lines = malloc((csv->n_rows + 1) * sizeof *csv->lines);
  if (!csv->header || !csv->cells || !csv->lines) {
    st = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
    goto done;
  }
  split_line(lines[0], csv->header, csv->n_cols);
  for (size_t r = 0; r < csv->n_rows; r++) {
    char *line = lines[r + 1];
    long n = split_line(line, NULL, 0);
    if (n < 0) {
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: unterminated quote", name, numbers[r + 1]);
      if (err) err->line = numbers[r + 1];
      goto done;
    }
    if ((size_t)n != csv->n_cols) {
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: %ld fields where the header has %zu", name,
                        numbers[r + 1], n, csv->n_cols);
      if (err) err->line = numbers[r + 1];
      goto done;
    }
    split_line(line, csv->cells + r * csv->n_cols, csv->n_cols);
    csv->lines[r] = numbers[r + 1];
  }
done:
  free(lines);
  free(numbers);
  if (st != AD_OK) {
    ad_csv_free(csv);
    return st;
  }
  *out = csv;
  return AD_OK;
}

AdStatus ad_csv_read(const char *path, AdCsv **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  char *buf = NULL;
  AdStatus st = ad_io_read_text(path, &buf, NULL, err);
  if (st != AD_OK)
    return st;
  st = ad_csv_parse(buf, path, out, err);
  free(buf);
  return st;
}

void ad_csv_free(AdCsv *csv)
{
  if (!csv)
    return;
  free(csv->name);
  free(csv->header);
  free(csv->cells);
  free(csv->lines);
  free(csv->storage);
  free(csv);
}

size_t ad_csv_n_rows(const AdCsv *csv) { return csv->n_rows; }
size_t ad_csv_n_cols(const AdCsv *csv) { return csv->n_cols; }
const char *ad_csv_name(const AdCsv *csv) { return csv->name; }

const char *ad_csv_header(const AdCsv *csv, size_t col)
{
  AD_ASSERT(col < csv->n_cols);
  return csv->header[col];
}

int ad_csv_find(const AdCsv *csv, const char *name)
{
  for (size_t c = 0; c < csv->n_cols; c++)
    if (strcmp(csv->header[c], name) == 0)
      return (int)c;
  return -1;
}

AdStatus ad_csv_require(const AdCsv *csv, const char *name, int *col, AdError *err)
{
  *col = ad_csv_find(csv, name);
  if (*col < 0) {
    AdStatus st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: missing column '%s' in the header",
                               csv->name, csv->header_line, name);
    if (err) err->line = csv->header_line;
    return st;
  }
  return AD_OK;
}

long ad_csv_line(const AdCsv *csv, size_t row)
{
  AD_ASSERT(row < csv->n_rows);
  return csv->lines[row];
}

const char *ad_csv_text(const AdCsv *csv, size_t row, size_t col)
{
  AD_ASSERT(row < csv->n_rows && col < csv->n_cols);
  return csv->cells[row * csv->n_cols + col];
}

AdStatus ad_csv_cell_error(const AdCsv *csv, size_t row, size_t col, AdError *err,
                           const char *what)
{
  AdStatus st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: column %zu (%s): '%s' %s", csv->name,
                             csv->lines[row], col + 1, csv->header[col],
                             ad_csv_text(csv, row, col), what);
  if (err) {
    err->line = csv->lines[row];
    err->column = (long)col + 1;
  }
  return st;
}

AdStatus ad_csv_double(const AdCsv *csv, size_t row, size_t col, double *value, AdError *err)
{
  const char *s = ad_csv_text(csv, row, col);
  if (*s == '\0')
    return ad_csv_cell_error(csv, row, col, err, "is empty where a number is expected");
  char *end = NULL;
  errno = 0;
  double v = ad_io_strtod(s, &end);
  if (end == s || *end != '\0')
    return ad_csv_cell_error(csv, row, col, err, "is not a number");
  /* ERANGE with a finite result is an underflow to a tiny or subnormal
   * value, which is a valid number; only overflow (±HUGE_VAL) is refused. */
  if (!isfinite(v) || (errno == ERANGE && fabs(v) == HUGE_VAL))
    return ad_csv_cell_error(csv, row, col, err, "is not a finite number");
  *value = v;
  return AD_OK;
}

AdStatus ad_csv_long(const AdCsv *csv, size_t row, size_t col, long *value, AdError *err)
{
  const char *s = ad_csv_text(csv, row, col);
  char *end = NULL;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (*s == '\0' || end == s || *end != '\0' || errno == ERANGE)
    return ad_csv_cell_error(csv, row, col, err, "is not an integer");
  *value = v;
  return AD_OK;
}
