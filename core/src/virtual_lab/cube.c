/* cube.c — the default calibration cube of the virtual lab (and of
 * data/cubes/cube-1m.csv): corners, edge midpoints and face centres of a
 * cube, 26 points spread over the whole volume where the arm moves, as
 * Chen et al. 1994 advise (REFERENCE §1: better from 8 to 24+ points,
 * evenly spread). */
#include "armdyn/vlab_cameras.h"

void ad_vlab_cube_points(AdVec3 X[AD_VLAB_CUBE_POINTS], int ids[AD_VLAB_CUBE_POINTS],
                         double side_m)
{
  int n = 0;
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 3; j++)
      for (int i = 0; i < 3; i++) {
        if (i == 1 && j == 1 && k == 1)
          continue; /* the centre is inside the frame, not on it */
        X[n] = ad_v3(0.5 * side_m * i, 0.5 * side_m * j, 0.5 * side_m * k);
        ids[n] = n + 1;
        n++;
      }
}
