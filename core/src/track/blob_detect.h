/* blob_detect.h — private to core/src/track: blob detection into a
 * caller-owned scratch, so that the tracker finds blobs every frame
 * without allocating. blob.c implements it; the public ad_blob_find and
 * ad_blob_snap (blob_find.c) are wrappers that allocate a scratch per call. */
#ifndef ARMDYN_TRACK_BLOB_DETECT_H
#define ARMDYN_TRACK_BLOB_DETECT_H

#include <stddef.h>

#include "armdyn/track.h"

typedef struct {
  size_t cap;        /* region pixels the buffers hold */
  int *label;        /* cap: component stamp of each region pixel (0: none) */
  int *pixels;       /* 5 × cap: stack of component pixel lists (one per split level) */
  unsigned char *ring; /* cap: grey levels of a component's background ring */
} AdBlobScratch;

/* Region pixels a search of radius_px needs with these options (an upper
 * bound, whatever the position). */
size_t ad_blob_region_pixels(double radius_px, const AdBlobOptions *o);

/* Buffers for cap region pixels; AD_ERR_NOMEM. */
AdStatus ad_blob_scratch_init(AdBlobScratch *s, size_t cap);
void ad_blob_scratch_release(AdBlobScratch *s);

/* Blobs with centre within radius_px of (u, v) (unsorted), at most max_out
 * stored; returns how many were found. Options and position are trusted
 * (checked by the callers); the scratch must be large enough for
 * ad_blob_region_pixels(radius_px, o). */
size_t ad_blob_detect(AdBlob *out, size_t max_out, const AdImage8 *img, double u, double v,
                      double radius_px, const AdBlobOptions *o, AdBlobScratch *s);

/* blob_find.c: the options checked, with a message naming the bad value. */
AdStatus ad_blob_check_options(const AdBlobOptions *o, AdError *err);

#endif
