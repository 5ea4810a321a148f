/* textfile.c — whole-file reading and number parsing for the text formats
 * of core/src/io (TRC, calib.ini). See textfile.h. */
#include "textfile.h"

#include <errno.h>
#include <math.h>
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

static int only_blanks(const char *s)
{
  while (*s == ' ' || *s == '\t')
    s++;
  return *s == '\0';
}

int ad_io_parse_double(const char *s, double *value)
{
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || !only_blanks(end) || errno == ERANGE || !isfinite(v))
    return -1;
  *value = v;
  return 0;
}

int ad_io_parse_long(const char *s, long *value)
{
  char *end = NULL;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (end == s || !only_blanks(end) || errno == ERANGE)
    return -1;
  *value = v;
  return 0;
}
