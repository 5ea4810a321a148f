/* cli-torques-csv.c — torques.csv (cli-torques-csv.h): t, the torque
 * columns of `invdyn` (T10x1 … T32z2, N·m, and rcond), valid,
 * near_singular, the joint angles, the hand's and the shoulder centre's
 * position and speed, the clinical moments, each segment's marker residual
 * (mm, empty in a filled gap), excluded_reason and the thorax angles;
 * excluded frames have empty cells and valid = 0. Then the bands. */
#include "cli.h"
#include "cli-exclusions.h"
#include "cli-torques-csv.h"
#include "cli-uncertainty.h"

#include "armdyn/forward_kinematics.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>

static const char *const angle_cols[AD_N_JOINT_ANGLES] = {AD_CLI_ANGLE_COLUMNS};
static const char *const moment_cols[7] = {AD_CLI_MOMENT_COLUMNS};

int ad_cli_torques_csv_write(const char *path, const AdAnalysis *a, const AdUncResult *u)
{
  FILE *f = fopen(path, "w");
  if (!f)
    return 0;
  fprintf(f, "t,T10x1,T10y1,T10z1,T12y1,T21x2,T32y2,T32z2,rcond,valid,near_singular");
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    fprintf(f, ",%s", angle_cols[j]);
  fprintf(f, ",hand_x_m,hand_y_m,hand_z_m,hand_speed_m_s");
  fprintf(f, ",shoulder_x_m,shoulder_y_m,shoulder_z_m,shoulder_speed_m_s");
  for (int j = 0; j < 7; j++)
    fprintf(f, ",%s", moment_cols[j]);
  fprintf(f, ",residual_arm_mm,residual_forearm_mm,residual_hand_mm,excluded_reason");
  ad_cli_thorax_cells(f, a, SIZE_MAX);
  if (u)
    ad_cli_unc_csv_header(f);
  fprintf(f, "\n");
  size_t cursor = 0;
  for (size_t i = 0; i < a->n_frames; i++) {
    fprintf(f, "%.6f", a->time_s[i]);
    if (a->valid[i]) {
      for (int j = 0; j < AD_NTORQUE; j++)
        fprintf(f, ",%.9g", a->torque[i * AD_NTORQUE + (size_t)j]);
      fprintf(f, ",%.6g,1,%d", a->id[i].rcond, a->near_singular[i]);
      for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
        fprintf(f, ",%.6f", a->angle[i * AD_N_JOINT_ANGLES + (size_t)j] * 180.0 / AD_PI);
      fprintf(f, ",%.6f,%.6f,%.6f,%.6f", a->hand_lab[i].x, a->hand_lab[i].y, a->hand_lab[i].z,
              a->hand_speed[i]);
      fprintf(f, ",%.6f,%.6f,%.6f,%.6f", a->shoulder_lab[i].x, a->shoulder_lab[i].y,
              a->shoulder_lab[i].z, a->shoulder_speed[i]);
      const AdJointMoments *mo = &a->moments[i];
      fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", mo->shoulder_flexion,
              mo->shoulder_abduction, mo->shoulder_int_rotation, mo->elbow_flexion,
              mo->elbow_pronation, mo->wrist_flexion, mo->wrist_radial_dev);
      /* The fit residual of the frame itself; a filled gap has none. */
      for (int s = 0; s < 3; s++) {
        double r = a->kin->residual_m[i * 3 + (size_t)s];
        if (isfinite(r))
          fprintf(f, ",%.4f", r * 1e3);
        else
          fprintf(f, ",");
      }
      fprintf(f, ",");
      ad_cli_thorax_cells(f, a, i);
    } else {
      char why[2 * AD_EXCLUSION_TEXT_MAX]; /* quoted: every quote doubled */
      ad_cli_exclusions_cell(why, sizeof why, a, i, &cursor);
      fprintf(f, ",,,,,,,,,0,0,,,,,,,,,,,,,,,,,,,,,,,,,,%s", why);
      ad_cli_thorax_cells(f, a, i);
    }
    if (u)
      ad_cli_unc_csv_row(f, u, i);
    fprintf(f, "\n");
  }
  return fclose(f) == 0;
}
