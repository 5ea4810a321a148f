/* ad-digitiser-parts.h — internal to the digitiser's tracking run
 * (ad-digitiser-track-step.c): the position offered for review at a stop,
 * refined on the image by fitting one disc per marker to a blob the marker
 * shares with its neighbours (ad-digitiser-parts.c). */
#ifndef AD_DIGITISER_PARTS_H
#define AD_DIGITISER_PARTS_H

#include "ad-digitiser-rigid.h"

#include "armdyn/image.h"

G_BEGIN_DECLS

/* Marker k of camera c at frame f, offered at (u, v): the discs of k and
 * of the markers whose points (known()) lie next to it are fitted to img
 * (ad_blob_fit_parts); TRUE with (u, v) replaced by k's fitted centre when
 * the fit is good, k's disc is as bright as its neighbours' and every disc
 * stayed near its start. */
gboolean ad_dig_parts_refine(const AdDigTrackJob *j, const AdImage8 *img,
                             const AdTrackPoint *const pts[2], AdDigKnownFunc known, int c, int k,
                             int f, double *u, double *v);

/* (u, v) moved onto the centre of the clean round ball of k's size it lies
 * on, when no other marker's point lies on that ball; TRUE when moved. */
gboolean ad_dig_parts_snap(const AdDigTrackJob *j, const AdImage8 *img,
                           const AdTrackPoint *const pts[2], AdDigKnownFunc known, int c, int k,
                           int f, double *u, double *v);

G_END_DECLS
#endif
