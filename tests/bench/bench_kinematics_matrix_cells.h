/* bench_kinematics_matrix_cells.h — what the two files of the benchmark
 * bench-kinematics-matrix-cells share (bench_kinematics_matrix_cells.c:
 * the cells taken apart; bench_kinematics_matrix_experiments.c: --ends,
 * --cutoffs, --spread). Benchmark support, not part of the product. */
#ifndef BENCH_KINEMATICS_MATRIX_CELLS_H
#define BENCH_KINEMATICS_MATRIX_CELLS_H

#include "armdyn/rng.h"
#include "armdyn/trc.h"
#include "armdyn/vlab_trial.h"

/* Torque component names, eq. 27 order (bench_kinematics_motions.c). */
extern const char *const mc_tnames[7];

/* Prints a Markdown table's head: lead (the first n_lead cells, "| a | b |"),
 * a cell per torque component, then the rule line under all of them. */
void mc_table_head(const char *lead, int n_lead);

/* Frames of the static trial of every trial made below (at 60 Hz; 120 =
 * 2 s, AD_STATIC_MIN_S; the matrix's option --static-frames sets it, 30 =
 * the 0.5 s used until 2026-12-17). */
extern size_t mc_static_frames;

/* t's static and dynamic trials as the matrix measures them (60 Hz), from
 * rng: pixels, through the two 640×480 cameras with `noise` px (and a cube
 * calibration under the same noise); else `noise` mm of isotropic 3D noise
 * on the dynamic markers, the static trial exact. NULL where that failed. */
void mc_measure(AdTrc **st, AdTrc **dy, const AdVlabTrial *t, double noise, int pixels,
                AdRng *rng);

/* Replaces t's static trial by its pose held for n frames; 0 when out of
 * memory (t unchanged). */
int mc_set_static(AdVlabTrial *t, size_t n);

/* Motion k of the matrix (20 lift, 21 reach, 22 sideways reach to 90°)
 * for dur seconds (bench_kinematics_motions.c, also used by
 * bench-kinematics-matrix), with pad seconds of rest added before and after it.
 * NULL on failure; freed with ad_vlab_trial_free. */
AdVlabTrial *mc_trial(const AdVlabSubject *s, int k, double dur, double pad);

/* Motion k of the whole matrix for dur seconds: 0–9 ArmDyn's random motions
 * (sines on its Cardan angles, seeds 1–10), 10–19 random motions with a
 * rotation-vector shoulder (seeds 11–20), 20–22 as mc_trial; *name says
 * which kind. mc_static_frames static frames. NULL on failure. */
AdVlabTrial *mc_matrix_trial(const AdVlabSubject *s, int k, double dur, const char **name);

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
/* bench_kinematics_loss_cause.c: --loss-cause [draws]. */
void mc_loss_cause_experiment(int draws);

/* bench_kinematics_matrix_means.c: bench-kinematics-matrix --means DRAWS
 * [--quick] (issue 9's bar on the means over noise draws). Returns the
 * exit status. */
int mc_means_experiment(int draws, int quick);

#endif
