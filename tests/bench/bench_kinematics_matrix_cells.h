/* bench_kinematics_matrix_cells.h — what the two files of the benchmark
 * bench-kinematics-matrix-cells share (bench_kinematics_matrix_cells.c:
 * the cells taken apart; bench_kinematics_matrix_experiments.c: --ends,
 * --cutoffs, --spread). Benchmark support, not part of the product. */
#ifndef BENCH_KINEMATICS_MATRIX_CELLS_H
#define BENCH_KINEMATICS_MATRIX_CELLS_H

#include "armdyn/vlab_trial.h"

/* Torque component names, eq. 27 order. */
extern const char *const mc_tnames[7];

/* Motion k of the matrix (20 lift, 21 reach, 22 sideways reach to 90°)
 * for dur seconds (bench_kinematics_motions.c, also used by
 * bench-kinematics-matrix), with pad seconds of rest added before and after it.
 * NULL on failure; freed with ad_vlab_trial_free. */
AdVlabTrial *mc_trial(const AdVlabSubject *s, int k, double dur, double pad);

/* The matrix's subject: the reference arm with its shoulder at
 * (0.3, 0.5, 0.9) m and marker clusters of radius_m on all three segments. */
void mc_subject(AdVlabSubject *s, double radius_m);

/* The experiments (each prints its table). */
void mc_ends_experiment(int draws);
void mc_cutoff_experiment(int draws);
void mc_spread_experiment(int draws);
/* bench_kinematics_static_length.c: --static [draws]. */
void mc_static_experiment(int draws);
/* bench_kinematics_rts_oracle.c: --rts-oracle, --rts-spread [draws]. */
void mc_rts_oracle_experiment(void);
void mc_rts_spread_experiment(int draws);

#endif
