/* bench-digitiser.h — the parts of bench-digitiser (tests/bench): the
 * frame step with both 1080p views, in bench-digitiser-step.c. */
#ifndef BENCH_DIGITISER_H
#define BENCH_DIGITISER_H

/* Runs the step benchmark with the scratch folder `dir` (which holds the
 * demo store "demo.db" made by part 1, or gets one); prints. 0: ran or
 * skipped (no display). */
int bench_digitiser_step(const char *dir);

#endif
