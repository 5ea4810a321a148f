/* cli-torques-csv.h — torques.csv, the table `analyse` writes (issue 4):
 * its column names, which the band columns of cli-uncertainty.c repeat
 * with _lo and _hi, and the writer. */
#ifndef ARMDYN_CLI_TORQUES_CSV_H
#define ARMDYN_CLI_TORQUES_CSV_H

#include "armdyn/analysis.h"
#include "armdyn/uncertainty.h"

/* The 7 joint angles (degrees), in the order of AdAnalysis.angle. */
#define AD_CLI_ANGLE_COLUMNS                                                        \
  "shoulder_flexion_deg", "shoulder_abduction_deg", "shoulder_rotation_deg",       \
      "elbow_flexion_deg", "pronation_deg", "wrist_flexion_deg",                   \
      "wrist_radial_deviation_deg"

/* The 7 clinical net joint moments (N·m), in the order of AdJointMoments. */
#define AD_CLI_MOMENT_COLUMNS                                                       \
  "shoulder_flexion_Nm", "shoulder_abduction_Nm", "shoulder_int_rotation_Nm",      \
      "elbow_flexion_Nm", "elbow_pronation_Nm", "wrist_flexion_Nm", "wrist_radial_dev_Nm"

/* Writes the analysis (and with u, its band columns) to path; 0 when the
 * file cannot be written. */
int ad_cli_torques_csv_write(const char *path, const AdAnalysis *a, const AdUncResult *u);

#endif
