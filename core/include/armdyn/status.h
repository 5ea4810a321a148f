/* status.h — result codes and error messages shared by every core stage.
 *
 * Core functions never print, exit or abort on bad data: they return an
 * AdStatus and, when the caller passes a non-NULL AdError, a sentence that
 * names the file, line, column or frame and the reason.
 */
#ifndef ARMDYN_STATUS_H
#define ARMDYN_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  AD_OK = 0,
  AD_ERR_BAD_INPUT,   /* a value is missing, not finite or out of range */
  AD_ERR_SINGULAR,    /* a matrix could not be factorised (rank deficient) */
  AD_ERR_NO_CONVERGE, /* an iterative method did not converge */
  AD_ERR_IO,          /* a file could not be opened, read or written */
  AD_ERR_PARSE,       /* a file was read but its content is malformed */
  AD_ERR_NOMEM,       /* an allocation failed */
  AD_ERR_DEGENERATE,  /* geometry too poor for the task (coplanar, collinear…) */
  AD_ERR_RANGE        /* an index or size outside what the object holds */
} AdStatus;

/* A static English name of the status ("bad input", …). Never NULL. */
const char *ad_status_str(AdStatus status);

#define AD_ERROR_MESSAGE_SIZE 512

/* Optional diagnostics out-parameter. `message` is a complete sentence;
 * `line`, `column` and `frame` are -1 when they do not apply. */
typedef struct {
  AdStatus status;
  char message[AD_ERROR_MESSAGE_SIZE];
  long line;   /* 1-based line of a text file */
  long column; /* 1-based column (field) of a text file */
  long frame;  /* 0-based frame of a trial */
} AdError;

/* Clears err (NULL accepted). */
void ad_error_clear(AdError *err);

/* Records status and a printf-style message in err (NULL accepted) and
 * returns status, so that `return ad_error_set(err, AD_ERR_…, "…")` reads
 * naturally. */
AdStatus ad_error_set(AdError *err, AdStatus status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Programmer errors (not bad data): on in debug builds and in CI. */
#ifdef NDEBUG
#define AD_ASSERT(cond) ((void)0)
#else
void ad_assert_fail(const char *expr, const char *file, int line);
#define AD_ASSERT(cond) ((cond) ? (void)0 : ad_assert_fail(#cond, __FILE__, __LINE__))
#endif

#ifdef __cplusplus
}
#endif
#endif
