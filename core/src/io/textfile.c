/* textfile.c — whole-file reading, number parsing and writing in the C
 * locale, and duplicate finding for the text formats of core/src/io (TRC,
 * calib.ini, point tables, CSV). See
 * textfile.h. */
#include "textfile.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

AdStatus ad_io_read_text(const char *path, char **out, size_t *len, AdError *err)
{
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (got == 0 || n < cap - 1)
      break;
    char *nb = realloc(buf, cap * 2);
    if (!nb) {
      free(buf);
      buf = NULL;
    } else {
      buf = nb;
      cap *= 2;
    }
  }
  int failed = ferror(f);
  fclose(f);
  if (!buf)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  if (failed) {
    free(buf);
    return ad_error_set(err, AD_ERR_IO, "%s: read error", path);
  }
  buf[n] = '\0';
  if (memchr(buf, '\0', n)) {
    free(buf);
    return ad_error_set(err, AD_ERR_PARSE, "%s: binary data (NUL byte) in a text file", path);
  }
  *out = buf;
  if (len)
    *len = n;
  return AD_OK;
}

char *ad_io_next_line(char **cursor)
{
  char *p = *cursor;
  if (!p || *p == '\0')
    return NULL;
  char *eol = strchr(p, '\n');
  if (eol) {
    *eol = '\0';
    *cursor = eol + 1;
  } else {
    *cursor = p + strlen(p);
  }
  size_t n = strlen(p);
  if (n > 0 && p[n - 1] == '\r')
    p[n - 1] = '\0';
  return p;
}

int ad_io_is_blank(const char *s)
{
  while (*s == ' ' || *s == '\t')
    s++;
  return *s == '\0';
}

char *ad_io_copy_text(const char *text)
{
  size_t n = strlen(text) + 1;
  char *copy = malloc(n);
  if (copy)
    memcpy(copy, text, n);
  return copy;
}

AdStatus ad_io_parse_error(AdError *err, const char *name, long line, const char *fmt, ...)
{
  char reason[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(reason, sizeof reason, fmt, ap);
  va_end(ap);
  AdStatus st = line > 0 ? ad_error_set(err, AD_ERR_PARSE, "%s:%ld: %s", name, line, reason)
                         : ad_error_set(err, AD_ERR_PARSE, "%s: %s", name, reason);
  if (err)
    err->line = line > 0 ? line : -1;
  return st;
}

/* The C locale for this thread, or (locale_t)0 when none could be made
 * (the process' locale is then used: C for the CLI). *old gets the
 * thread's locale to give back to uselocale. */
static locale_t c_numeric_begin(locale_t *old)
{
  locale_t c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
  *old = c ? uselocale(c) : (locale_t)0;
  return c;
}

static void c_numeric_end(locale_t c, locale_t old)
{
  if (!c)
    return;
  uselocale(old);
  freelocale(c);
}

double ad_io_strtod(const char *s, char **end)
{
  locale_t old;
  locale_t c = c_numeric_begin(&old);
  errno = 0;
  double v = strtod(s, end);
  int e = errno;
  c_numeric_end(c, old);
  errno = e;
  return v;
}

int ad_io_fprintf(FILE *f, const char *fmt, ...)
{
  locale_t old;
  locale_t c = c_numeric_begin(&old);
  va_list ap;
  va_start(ap, fmt);
  int n = vfprintf(f, fmt, ap);
  va_end(ap);
  c_numeric_end(c, old);
  return n;
}

int ad_io_parse_double(const char *s, double *value)
{
  char *end = NULL;
  errno = 0;
  double v = ad_io_strtod(s, &end);
  /* ERANGE with a finite result is an underflow to a tiny or subnormal
   * value, a valid number (as in csv.c); only overflow is refused. */
  if (end == s || !ad_io_is_blank(end) || !isfinite(v) || (errno == ERANGE && fabs(v) == HUGE_VAL))
    return -1;
  *value = v;
  return 0;
}

int ad_io_parse_long(const char *s, long *value)
{
  char *end = NULL;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (end == s || !ad_io_is_blank(end) || errno == ERANGE)
    return -1;
  *value = v;
  return 0;
}

/* Sort helper for duplicate detection: indices ordered by their string. */
typedef struct {
  char *const *s;
  size_t i;
} Keyed;

static int cmp_keyed(const void *a, const void *b)
{
  const Keyed *x = a, *y = b;
  int c = strcmp(x->s[x->i], y->s[y->i]);
  if (c)
    return c;
  return x->i < y->i ? -1 : x->i > y->i;
}

int ad_io_find_duplicate(char *const *s, size_t n, size_t *first, size_t *second, int *nomem)
{
  *nomem = 0;
  if (n < 2)
    return 0;
  Keyed *k = malloc(n * sizeof *k);
  if (!k) {
    *nomem = 1;
    return 0;
  }
  for (size_t i = 0; i < n; i++)
    k[i] = (Keyed){s, i};
  qsort(k, n, sizeof *k, cmp_keyed);
  int found = 0;
  for (size_t i = 1; i < n && !found; i++)
    if (strcmp(s[k[i - 1].i], s[k[i].i]) == 0) {
      *first = k[i - 1].i;
      *second = k[i].i;
      found = 1;
    }
  free(k);
  return found;
}
