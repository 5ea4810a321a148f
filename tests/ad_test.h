/* ad_test.h — the tiny test harness of ArmDyn's C tests.
 *
 * Each test program is a set of `static void test_x(void)` functions run by
 * AD_TEST_RUN; a failed check prints file:line, the expression and the
 * numbers, and the program's exit status is the number of failed checks
 * (capped), so meson sees it. Exit code 77 tells meson a test was skipped
 * (used when the conformance data folder is absent).
 */
#ifndef AD_TEST_H
#define AD_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int ad_test_failed_checks;
static int ad_test_checks;

#define AD_CHECK(cond)                                                              \
  do {                                                                              \
    ad_test_checks++;                                                               \
    if (!(cond)) {                                                                  \
      ad_test_failed_checks++;                                                      \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);      \
    }                                                                               \
  } while (0)

#define AD_CHECK_MSG(cond, ...)                                                     \
  do {                                                                              \
    ad_test_checks++;                                                               \
    if (!(cond)) {                                                                  \
      ad_test_failed_checks++;                                                      \
      fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond);      \
      fprintf(stderr, __VA_ARGS__);                                                 \
      fputc('\n', stderr);                                                          \
    }                                                                               \
  } while (0)

/* |a - b| <= tol */
#define AD_CHECK_ABS(a, b, tol)                                                     \
  do {                                                                              \
    double ad_a_ = (a), ad_b_ = (b), ad_t_ = (tol);                                 \
    ad_test_checks++;                                                               \
    if (!(fabs(ad_a_ - ad_b_) <= ad_t_)) {                                          \
      ad_test_failed_checks++;                                                      \
      fprintf(stderr, "%s:%d: %s = %.17g, %s = %.17g, |diff| %.3g > %.3g\n",        \
              __FILE__, __LINE__, #a, ad_a_, #b, ad_b_, fabs(ad_a_ - ad_b_), ad_t_);\
    }                                                                               \
  } while (0)

/* |a - b| <= rel · max(|b|, floor): relative with an absolute floor */
#define AD_CHECK_REL(a, b, rel, floor)                                              \
  do {                                                                              \
    double ad_a_ = (a), ad_b_ = (b), ad_r_ = (rel), ad_f_ = (floor);                \
    double ad_s_ = fabs(ad_b_) > ad_f_ ? fabs(ad_b_) : ad_f_;                       \
    ad_test_checks++;                                                               \
    if (!(fabs(ad_a_ - ad_b_) <= ad_r_ * ad_s_)) {                                  \
      ad_test_failed_checks++;                                                      \
      fprintf(stderr, "%s:%d: %s = %.17g, %s = %.17g, rel diff %.3g > %.3g\n",      \
              __FILE__, __LINE__, #a, ad_a_, #b, ad_b_,                             \
              fabs(ad_a_ - ad_b_) / ad_s_, ad_r_);                                  \
    }                                                                               \
  } while (0)

#define AD_TEST_RUN(fn)                                                             \
  do {                                                                              \
    int ad_before_ = ad_test_failed_checks;                                         \
    fn();                                                                           \
    printf("%s %s\n", ad_test_failed_checks == ad_before_ ? "ok  " : "FAIL", #fn);  \
  } while (0)

#define AD_TEST_SKIP 77

/* Writes text to the file at path (a test's input file); 1 when it was
 * written whole. */
static inline int ad_test_write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  if (!f)
    return 0;
  int ok = fputs(text, f) >= 0;
  return fclose(f) == 0 && ok;
}

static inline int ad_test_finish(void)
{
  printf("%d checks, %d failed\n", ad_test_checks, ad_test_failed_checks);
  if (ad_test_checks == 0)
    return 1; /* a test that asserts nothing is a failure */
  return ad_test_failed_checks > 100 ? 100 : ad_test_failed_checks;
}

/* Folder of the public conformance data (shared/data), or NULL. */
static inline const char *ad_test_conformance_dir(void)
{
  const char *d = getenv("ARMDYN_CONFORMANCE_DATA");
  return d && *d ? d : NULL;
}

/* Joins the conformance folder and a relative path into buf; returns buf,
 * or NULL (after printing why) when the folder is not configured. */
static inline const char *ad_test_conformance_path(char *buf, size_t size, const char *rel)
{
  const char *d = ad_test_conformance_dir();
  if (!d) {
    printf("SKIP: ARMDYN_CONFORMANCE_DATA is not set; conformance data %s not checked\n", rel);
    return NULL;
  }
  snprintf(buf, size, "%s/%s", d, rel);
  return buf;
}

#endif
