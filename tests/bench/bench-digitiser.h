/* bench-digitiser.h — the parts of bench-digitiser (tests/bench): the
 * frame step with both 1080p views, in bench-digitiser-step.c. */
#ifndef BENCH_DIGITISER_H
#define BENCH_DIGITISER_H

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

#endif
