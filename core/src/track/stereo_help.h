/* stereo_help.h — private to core/src/track: what the other camera tells
 * the tracker (epipolar.c implements it). */
#ifndef ARMDYN_TRACK_STEREO_HELP_H
#define ARMDYN_TRACK_STEREO_HELP_H

#include "armdyn/dlt.h"
#include "armdyn/vec.h"

/* The point of the other camera's ray through its observed pixel (uo, vo)
 * nearest to X_guess (m, lab), projected into camera self (observed px,
 * through its lens). Returns 0, or -1 when a projection fails. */
int ad_stereo_predict(double *u, double *v, const AdDltCamera *self, const AdDltCamera *other,
                      AdVec3 X_guess, double uo, double vo);

/* Camera cam's ray through its observed pixel (u, v): centre C and unit
 * direction d (m, lab), pointing into the scene: C + s d, s > 0, is in
 * front of the camera where R (ad_stereo_denominator) has the sign
 * `front` there, the sign it has at points the camera saw (> 0, < 0; 0:
 * not known, taken > 0: R = 1 at the lab origin, which the calibration
 * object usually defines). Any DLT: a left-handed lab frame, v up, a lab
 * origin behind the camera. Returns 0, or -1 when the camera has no
 * centre. */
int ad_stereo_ray(AdVec3 *C, AdVec3 *d, const AdDltCamera *cam, double u, double v, int front);

/* The denominator R = L9 X + L10 Y + L11 Z + 1 of cam's projection at X
 * (dlt.h): 0 on the camera's principal plane, one sign in front of it. */
double ad_stereo_denominator(const AdDltCamera *cam, AdVec3 X);

/* The point of line (corrected pixels of camera b, ad_dlt_epipolar_line)
 * nearest to b's observed pixel (u0, v0), as an observed pixel. Returns 0,
 * or -1 when the lens cannot be inverted there. */
int ad_epipolar_foot(double *u, double *v, const double line[3], const AdDltCamera *b, double u0,
                     double v0);

#endif
