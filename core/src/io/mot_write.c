/* mot_write.c — OpenSim Storage (.mot/.sto) writer (armdyn/mot.h): the
 * analysis' joint angles, torques and clinical moments for OpenSim. */
#include "armdyn/mot.h"

#include "textfile.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int bad_name(const char *s)
{
  return !s || !*s || strpbrk(s, " \t\r\n") != NULL;
}

AdStatus ad_mot_write(const char *path, const char *title, int in_degrees, const double *time,
                      size_t n_rows, const char *const *names, const double *data,
                      size_t n_cols, AdError *err)
{
  ad_error_clear(err);
  if (!title || !*title || strpbrk(title, "\r\n"))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: the title must be one non-empty line", path);
  for (size_t c = 0; c < n_cols; c++)
    if (bad_name(names[c]) || strcmp(names[c], "time") == 0)
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "%s: column %zu has no name, 'time', or one with spaces", path, c + 1);
  for (size_t r = 0; r < n_rows; r++)
    if (!isfinite(time[r]) || (r > 0 && !(time[r] > time[r - 1]))) {
      AdStatus st = ad_error_set(err, AD_ERR_BAD_INPUT,
                                 "%s: the time of row %zu is not finite or not increasing", path,
                                 r + 1);
      if (err)
        err->frame = (long)r;
      return st;
    }
  FILE *f = fopen(path, "w");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create the file", path);
  fprintf(f, "%s\nversion=1\nnRows=%zu\nnColumns=%zu\ninDegrees=%s\nendheader\ntime", title,
          n_rows, n_cols + 1, in_degrees ? "yes" : "no");
  for (size_t c = 0; c < n_cols; c++)
    fprintf(f, "\t%s", names[c]);
  fputc('\n', f);
  for (size_t r = 0; r < n_rows; r++) {
    ad_io_fprintf(f, "%.8f", time[r]);
    for (size_t c = 0; c < n_cols; c++) {
      double v = data[r * n_cols + c];
      if (isfinite(v))
        ad_io_fprintf(f, "\t%.10g", v);
      else
        fputs("\tNaN", f);
    }
    fputc('\n', f);
  }
  int bad = ferror(f) != 0;
  if (fclose(f) != 0 || bad)
    return ad_error_set(err, AD_ERR_IO, "%s: the file could not be written completely", path);
  return AD_OK;
}
