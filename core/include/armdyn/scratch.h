/* scratch.h — working memory that a thread keeps from one call to the next
 * (implemented in src/common/scratch.c; issue 9, 2026-12-18). A 10 s
 * analysis needs about 3.5 MB of temporaries; freed and taken again each
 * time, they came back from the kernel as fresh pages whenever glibc had
 * returned them (its heap trimmed, its large blocks unmapped): about 750
 * page faults per analysis, 6–11 ms on the virtual machine this was
 * measured on, against 2.3 ms of computation (doc/kinematics.md, "Speed,
 * twelfth round"). Each slot is one caller's buffer on each thread,
 * grown as needed and freed when the thread ends; a request above
 * AD_SCRATCH_MAX_BYTES is an ordinary malloc, freed by ad_scratch_free.
 * A slot must not be held by two callers at once on one thread: each
 * belongs to one function, which releases it before it returns. */
#ifndef ARMDYN_SCRATCH_H
#define ARMDYN_SCRATCH_H

#include <stddef.h>

typedef enum {
  AD_SCRATCH_RTS_MEAS,    /* rts_smoother.c: the per-frame pseudo-measurements */
  AD_SCRATCH_RTS_STATES,  /* rts_smoother.c: the smoothed states */
  AD_SCRATCH_RTS_QW,      /* rts_smoother.c: the varying noise's multipliers */
  AD_SCRATCH_RTS_FIT,     /* rts_measure.c: the fits' JᵀJ */
  AD_SCRATCH_RTS_POSE,    /* rts_measure.c: the fits' orientations */
  AD_SCRATCH_RTS_LOCAL,   /* rts_local_noise.c: the scalar filters' stores */
  AD_SCRATCH_RTS_ENERGY,  /* rts_local_noise.c: the energies */
  AD_SCRATCH_RTS_SUM,     /* rts_local_noise.c: their running sums */
  AD_SCRATCH_RTS_FRAMES,  /* rts_filter.c: the frames' stores */
  AD_SCRATCH_RTS_ANCHORS, /* rts_filter.c: the anchors */
  AD_SCRATCH_N
} AdScratchSlot;

/* Requests above this are not kept (a 10 min trial's 16 MB of pseudo-
 * measurements would otherwise stay with the thread). */
#define AD_SCRATCH_MAX_BYTES ((size_t)4 << 20)

/* At least bytes of memory for slot on this thread, contents undefined
 * (those of the slot's last use, or none); NULL when out of memory. */
void *ad_scratch_get(AdScratchSlot slot, size_t bytes);

/* Gives p (from ad_scratch_get(slot, …), or NULL) back: a kept buffer
 * stays with the thread, a larger one is freed. */
void ad_scratch_free(AdScratchSlot slot, void *p);

#endif
