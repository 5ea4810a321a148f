/* trc_write.c — writing TRC marker files (see armdyn/trc.h, a stable API):
 * the last step of `reconstruct`, in mm (the OpenSim habit) or m, gaps as
 * empty fields. */
#include "armdyn/trc.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "textfile.h"

AdStatus ad_trc_write(const char *path, const AdTrc *trc, const char *units, AdError *err)
{
  ad_error_clear(err);
  AD_ASSERT(path && trc && units);
  double scale; /* file units per metre */
  int decimals; /* nanometre resolution in either unit */
  if (strcmp(units, "mm") == 0) {
    scale = 1e3;
    decimals = 6;
  } else if (strcmp(units, "m") == 0) {
    scale = 1.0;
    decimals = 9;
  } else {
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: units '%s' must be mm or m", path, units);
  }
  if (!isfinite(trc->rate_hz) || trc->rate_hz <= 0.0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: the rate %g Hz is not positive", path,
                        trc->rate_hz);
  for (size_t m = 0; m < trc->n_markers; m++) {
    if (!trc->names[m] || !trc->names[m][0])
      return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: marker %zu has no name", path, m + 1);
  }
  size_t d1 = 0, d2 = 0;
  int nomem = 0;
  if (ad_io_find_duplicate(trc->names, trc->n_markers, &d1, &d2, &nomem))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: marker name '%s' is used twice", path,
                        trc->names[d1]);
  if (nomem)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  for (size_t f = 0; f < trc->n_frames; f++)
    if (!isfinite(trc->time_s[f])) {
      AdStatus st =
          ad_error_set(err, AD_ERR_BAD_INPUT, "%s: frame %zu has no finite time", path, f);
      if (err)
        err->frame = (long)f;
      return st;
    }

  FILE *out = fopen(path, "w");
  if (!out)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  double cam = isfinite(trc->camera_rate_hz) && trc->camera_rate_hz > 0 ? trc->camera_rate_hz
                                                                        : trc->rate_hz;
  long first = trc->n_frames ? trc->frame[0] : 1;
  fprintf(out, "PathFileType\t4\t(X/Y/Z)\t%s\n", base);
  fprintf(out, "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
               "OrigDataStartFrame\tOrigNumFrames\n");
  ad_io_fprintf(out, "%.10g\t%.10g\t%zu\t%zu\t%s\t%.10g\t%ld\t%zu\n", trc->rate_hz, cam,
                trc->n_frames, trc->n_markers, units, trc->rate_hz, first, trc->n_frames);
  fprintf(out, "Frame#\tTime");
  for (size_t m = 0; m < trc->n_markers; m++)
    fprintf(out, "\t%s\t\t", trc->names[m]);
  fprintf(out, "\n\t");
  for (size_t m = 0; m < trc->n_markers; m++)
    fprintf(out, "\tX%zu\tY%zu\tZ%zu", m + 1, m + 1, m + 1);
  fprintf(out, "\n\n");
  for (size_t f = 0; f < trc->n_frames; f++) {
    ad_io_fprintf(out, "%ld\t%.6f", trc->frame[f], trc->time_s[f]);
    for (size_t m = 0; m < trc->n_markers; m++) {
      const double *p = trc->xyz_m + (f * trc->n_markers + m) * 3;
      if (!trc->valid[f * trc->n_markers + m]) {
        fputs("\t\t\t", out);
        continue;
      }
      for (int a = 0; a < 3; a++)
        ad_io_fprintf(out, "\t%.*f", decimals, p[a] * scale);
    }
    fputc('\n', out);
  }
  int bad = ferror(out);
  if (fclose(out) != 0 || bad)
    return ad_error_set(err, AD_ERR_IO, "%s: write error (disk full?)", path);
  return AD_OK;
}
