/* status.c — AdStatus names and the AdError helper (see status.h). */
#include "armdyn/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

const char *ad_status_str(AdStatus status)
{
  switch (status) {
  case AD_OK: return "ok";
  case AD_ERR_BAD_INPUT: return "bad input";
  case AD_ERR_SINGULAR: return "singular matrix";
  case AD_ERR_NO_CONVERGE: return "no convergence";
  case AD_ERR_IO: return "input/output error";
  case AD_ERR_PARSE: return "malformed file";
  case AD_ERR_NOMEM: return "out of memory";
  case AD_ERR_DEGENERATE: return "degenerate geometry";
  case AD_ERR_RANGE: return "out of range";
  }
  return "unknown status";
}

void ad_error_clear(AdError *err)
{
  if (!err)
    return;
  err->status = AD_OK;
  err->message[0] = '\0';
  err->line = -1;
  err->column = -1;
  err->frame = -1;
}

AdStatus ad_error_set(AdError *err, AdStatus status, const char *fmt, ...)
{
  if (!err)
    return status;
  err->status = status;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
  return status;
}

#ifndef NDEBUG
void ad_assert_fail(const char *expr, const char *file, int line)
{
  /* A violated precondition is a bug in the caller, not bad data. */
  fprintf(stderr, "%s:%d: assertion failed: %s\n", file, line, expr);
  abort();
}
#endif
