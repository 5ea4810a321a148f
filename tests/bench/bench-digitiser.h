/* bench-digitiser.h — the parts of bench-digitiser (tests/bench): the
 * frame step with both 1080p views, in bench-digitiser-step.c. */
#ifndef BENCH_DIGITISER_H
#define BENCH_DIGITISER_H

#include "ad-digitiser-model.h"
#include "ad-digitiser-track.h"

#include "armdyn/media.h"

#include <glib.h>

/* Runs the step benchmark with the scratch folder `dir` (which holds the
 * demo store "demo.db" made by part 1, or gets one); prints. 0: ran or
 * skipped (no display). */
int bench_digitiser_step(const char *dir);

/* bench-digitiser-util.c: the Xvfb process serving $DISPLAY (0: none found); a
 * process's CPU time in ms (its threads' schedstat, else user + system from
 * /proc/PID/stat, in clock ticks); a 1920 × 1080 H.264
 * video of n frames at 60 Hz, GOP `gop`, 2 B-frames, unless `path` exists. */
long bench_xvfb_pid(void);
double bench_pid_cpu_ms(long pid);
gboolean bench_write_hd_video(const char *path, int n, int phase, int gop);

/* bench-digitiser-tech.c: where the simulated technician's click lands
 * (BENCH_CLICK_ERROR, BENCH_SEED, BENCH_NO_SNAP read by _init): the
 * reference (ref_u, ref_v) of trial frame `frame`, or a point A … B px
 * from it snapped to the blob there in camera video `cache`. */
void bench_tech_init(void);
gboolean bench_tech_noisy(void);
void bench_tech_describe(void);
void bench_tech_click(const AdDigitiserModel *m, AdFrameCache *cache, int sync_offset, int c,
                      int k, int frame, double ref_u, double ref_v, double *u, double *v);

/* bench-digitiser-why.c: the positions the runs offered (bench_why_offer
 * is a job's offer_func), and a line per review click saying why the
 * tracker stopped there, what was offered and how far off it was. */
void bench_why_reset(void);
void bench_why_offer(const AdDigOffer *o, gpointer user);
void bench_why_click(int c, int k, int f, double ref_u, double ref_v, const char *const *labels);

#endif
