/* dlt_refine.h — private to core/src/calibrate: the non-linear refinement
 * of the DLT with lens-distortion terms (dlt_refine.c), called by
 * ad_dlt_calibrate (dlt_calibrate.c) in normalised coordinates, where the
 * control points are centred and scaled to RMS distance √3 and the image
 * points to √2 (REFERENCE §1), so that every parameter is of order one. */
#ifndef ARMDYN_DLT_REFINE_H
#define ARMDYN_DLT_REFINE_H

#include <stddef.h>

#include "armdyn/dlt.h"
#include "armdyn/status.h"

typedef struct {
  const double *xn; /* n × 3 normalised control points */
  const double *un; /* n × 2 normalised observed pixels */
  size_t n;
  int n_radial, decentring; /* terms estimated: 0 … 3 radial, 0/1 decentring pair */
  int n_params;             /* 11 + n_radial + 2·decentring */
  double centre[2];         /* distortion centre, normalised px (fixed) */
  int follow;               /* 1: the centre is the principal point of θ instead */
} AdDltProblem;

/* θ (n_params): L1..L11 of the normalised camera (scaled so its L12 = 1),
 * then the radial terms, then the decentring pair, all in normalised
 * units. Unpacks θ into cam (centre and has_centre as pb says). */
void ad_dlt_unpack(const AdDltProblem *pb, const double *theta, AdDltCamera *cam);

/* Minimises Σ |corrected observation − linear projection|² over θ, from
 * the θ given (the linear solution and zero distortion), at most max_iter
 * iterations; *iterations receives those done. AD_OK at a minimum;
 * AD_ERR_NO_CONVERGE when max_iter is reached or the model cannot be
 * evaluated; AD_ERR_NOMEM. */
AdStatus ad_dlt_refine(const AdDltProblem *pb, double *theta, int max_iter, int *iterations);

#endif
